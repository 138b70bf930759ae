"""Fixed-rate threshold and recurrence matrix (SPEC §8) against brute force (sort of all pair distances)."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest

from bearingrqa.rqa import (
    RecurrenceSettings,
    delay_embed,
    distance_matrix,
    fixed_rate_threshold,
    n_pairs,
    pack_rows,
    recurrence_bits,
    recurrence_matrix,
    theiler_mask,
    threshold_rank,
    unpack_rows,
)

matplotlib.use("Agg")


def _dist(emb, norm):
    """Independent dense distances (Euclidean: coordinates summed left to right, then sqrt)."""
    diff = emb[:, None, :] - emb[None, :, :]
    if norm == "max":
        return np.abs(diff).max(axis=2)
    acc = np.zeros(diff.shape[:2])
    for k in range(emb.shape[1]):
        acc = acc + diff[:, :, k] ** 2
    return np.sqrt(acc)


def _brute_eps(emb, rate, norm, w):
    N = emb.shape[0]
    keep = theiler_mask(N, w)
    flat = np.sort(_dist(emb, norm)[keep])  # ordered pairs: every distance twice
    k = min(max(int(math.floor(rate * flat.size + 0.5)), 1), flat.size)
    return float(flat[k - 1]), k


def _series(n, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return np.sin(0.13 * t) + 0.7 * np.sin(0.13 * 2.2 * t) + 0.3 * rng.standard_normal(n)


def test_n_pairs_formula():
    for N in (1, 2, 5, 20, 101):
        for w in (1, 2, 3, 7, 150):
            idx = np.arange(N)
            assert n_pairs(N, w) == int((np.abs(idx[:, None] - idx[None, :]) >= w).sum())


@pytest.mark.parametrize("norm", ["max", "euclidean"])
@pytest.mark.parametrize("w", [1, 2, 5])
@pytest.mark.parametrize("rate", [0.01, 0.05, 0.3])
def test_threshold_matches_sort(norm, w, rate):
    for N, seed in ((20, 1), (97, 2), (300, 3)):
        emb = delay_embed(_series(N + 6, seed), 3, 3)
        eps = fixed_rate_threshold(emb, rate, norm, w)
        want, k = _brute_eps(emb, rate, norm, w)
        assert eps == want
        D = _dist(emb, norm)
        up = D[np.triu_indices(len(emb), w)]
        r = (k + 1) // 2
        assert (up < eps).sum() < r <= (up <= eps).sum()  # eps is the ceil(k/2)-th upper distance
        A = (D <= eps) & theiler_mask(len(emb), w)
        ties = int((up == eps).sum())
        # 2 ceil(k/2) in {k, k+1} recurrences plus the ties at eps: without ties RR is within one pair of
        # the target (max-norm delay vectors share coordinates, so exact ties do happen)
        assert 2 * r - k in (0, 1)
        assert 0 <= A.sum() - 2 * r <= 2 * (ties - 1)
        if ties == 1:
            assert abs(A.sum() - rate * n_pairs(len(emb), w)) <= 2


def test_rank_parity():
    # N_all = 90: RR N_all = 4.5 rounds half away from zero to k = 5 (not to even, as numpy would)
    assert threshold_rank(10, 0.05, 1) == (5, 3)
    assert threshold_rank(10, 1e-6, 1) == (1, 1)  # k clipped to >= 1
    for N, rate in ((100, 0.05), (101, 0.05), (57, 0.123)):
        k, r = threshold_rank(N, rate, 1)
        assert k == math.floor(rate * (N * N - N) + 0.5) and r == (k + 1) // 2


@pytest.mark.parametrize("norm", ["max", "euclidean"])
def test_bracketed_path_large_n(norm):
    """N = 1200 (> 2^19 upper pairs) takes the sampled-bracket path: still exact, bits exact."""
    emb = delay_embed(_series(1216, 9), 3, 8)
    bits, eps = recurrence_bits(emb, 0.05, norm, 1)
    D = _dist(emb, norm)
    iu = np.triu_indices(len(emb), 1)
    up = D[iu]
    k = math.floor(0.05 * n_pairs(len(emb), 1) + 0.5)
    assert eps == np.partition(up, (k + 1) // 2 - 1)[(k + 1) // 2 - 1]
    assert np.array_equal(unpack_rows(bits, len(emb)), (D <= eps) & theiler_mask(len(emb), 1))


def test_ties_fall_back_exactly():
    """Quantised data: massive ties overflow the bracket; the exact fallback gives the same answer."""
    rng = np.random.default_rng(4)
    emb = delay_embed(rng.integers(0, 4, 1210).astype(float), 2, 5)
    bits, eps = recurrence_bits(emb, 0.05, "max", 2)
    D = _dist(emb, "max")
    want, _ = _brute_eps(emb, 0.05, "max", 2)
    assert eps == want
    A = unpack_rows(bits, len(emb))
    assert np.array_equal(A, (D <= eps) & theiler_mask(len(emb), 2))
    assert A.sum() > 0.05 * n_pairs(len(emb), 2)  # ties at eps are all included


def test_dense_matrix_and_packing():
    emb = delay_embed(_series(150, 5), 2, 4)
    R = recurrence_matrix(emb, rate=0.1)
    eps = fixed_rate_threshold(emb, 0.1)
    assert np.array_equal(R, _dist(emb, "max") <= eps)
    assert R.diagonal().all()  # the line of identity is in R (removed in A)
    assert np.array_equal(recurrence_matrix(emb, eps), R)
    assert np.array_equal(unpack_rows(pack_rows(R), len(R)), R)
    np.testing.assert_array_equal(distance_matrix(emb, "euclidean"), _dist(emb, "euclidean"))
    with pytest.raises(ValueError):
        recurrence_matrix(emb)


def test_settings_validation():
    assert RecurrenceSettings.from_config({"recurrence": {"rate": 0.1, "norm": "euclidean", "theiler": 3}}) \
        == RecurrenceSettings(0.1, "euclidean", 3)
    for bad in ({"rate": 0.0}, {"rate": 1.5}, {"norm": "l1"}, {"theiler": 0}):
        with pytest.raises(ValueError):
            RecurrenceSettings(**bad)
    with pytest.raises(ValueError):
        fixed_rate_threshold(np.array([[0.0], [np.nan], [1.0]]))


def test_plot_helper(tmp_path):
    from bearingrqa.plots import plot_recurrence, plot_recurrence_panels

    emb = delay_embed(_series(300, 6), 3, 5)
    R = recurrence_matrix(emb, rate=0.05)
    ax = plot_recurrence(R, dt=1 / 1562.5, title="test")
    assert ax.get_title() == "test"
    fig = plot_recurrence_panels([R, R], ["a", "b"], dt=1 / 1562.5)
    fig.savefig(tmp_path / "rp.png")
    assert (tmp_path / "rp.png").stat().st_size > 0
