"""RQA quantifiers against a plain-numpy brute-force reference written from SPEC §9 (no library kernels).

The reference (``oracle_rqa``) loops over diagonals and columns of a dense matrix; ε comes from sorting
all ordered-pair distances (``brute_threshold``). Random, structured and degenerate matrices, N = 20…300.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from bearingrqa.rqa import (
    NORMS,
    OUTPUTS,
    QUANTIFIERS,
    RQASettings,
    pack_rows,
    rqa_from_matrix,
    rqa_window,
    rqa_windows,
    settings_attrs,
)


def pair_count(N: int, w: int) -> int:
    """Ordered pairs (i, j) with |i − j| >= w, by counting."""
    idx = np.arange(N)
    return int((np.abs(idx[:, None] - idx[None, :]) >= w).sum())


def distances(emb: np.ndarray, norm: str) -> np.ndarray:
    """Dense distance matrix; Euclidean accumulates coordinates left to right, then one sqrt."""
    N, m = emb.shape
    D = np.zeros((N, N))
    for i in range(N):
        diff = emb[i][None, :] - emb
        if norm == "max":
            D[i] = np.abs(diff).max(axis=1)
        else:
            acc = np.zeros(N)
            for k in range(m):
                acc = acc + diff[:, k] ** 2
            D[i] = np.sqrt(acc)
    return D


def brute_threshold(emb: np.ndarray, rate: float, norm: str, w: int) -> float:
    """Sort the distances of all ordered pairs with |i − j| >= w and take the k-th, k = round(RR N_all)."""
    N = emb.shape[0]
    D = distances(emb, norm)
    idx = np.arange(N)
    keep = np.abs(idx[:, None] - idx[None, :]) >= w
    flat = np.sort(D[keep])  # every unordered pair twice
    n_all = flat.size
    k = int(math.floor(rate * n_all + 0.5))
    k = min(max(k, 1), n_all)
    return float(flat[k - 1])


def embed(series: np.ndarray, m: int, tau: int) -> np.ndarray:
    N = series.size - (m - 1) * tau
    return np.array([[series[i + k * tau] for k in range(m)] for i in range(N)])


def _runs(v: np.ndarray) -> list[int]:
    """Lengths of the runs of True in a 1-D boolean vector."""
    out, n = [], 0
    for x in v:
        if x:
            n += 1
        elif n:
            out.append(n)
            n = 0
    if n:
        out.append(n)
    return out


def _entropy(counts: dict[int, int]) -> float:
    tot = sum(counts.values())
    if tot == 0:
        return 0.0
    return -sum(c / tot * math.log(c / tot) for c in counts.values() if c)


def _hist(lengths: list[int]) -> dict[int, int]:
    h: dict[int, int] = {}
    for v in lengths:
        h[v] = h.get(v, 0) + 1
    return h


def oracle_rqa(R: np.ndarray, w: int = 1, l_min: int = 2, v_min: int = 2, entr: str = "log_lines",
               rpde: str = "t_max", trans: str = "triples") -> dict[str, float]:
    """RR and the 12 quantifiers of SPEC §9, literally."""
    R = np.asarray(R, dtype=bool)
    N = R.shape[0]
    idx = np.arange(N)
    A = R & (np.abs(idx[:, None] - idx[None, :]) >= w)
    n_all = N * N - N - 2 * ((w - 1) * N - sum(range(w)))
    n_rec = int(A.sum())
    res: dict[str, float] = {"RR": n_rec / n_all if n_all else math.nan}

    diag = [v for q in range(-(N - 1), N) for v in _runs(np.diagonal(A, q))]
    vert = [v for j in range(N) for v in _runs(A[:, j])]
    for key, lines, lmin in (("D", diag, l_min), ("V", vert, v_min)):
        long = [v for v in lines if v >= lmin]
        frac = math.nan if n_rec == 0 else sum(long) / n_rec
        mean = sum(long) / len(long) if long else 0.0
        res[key] = (frac, mean, max(long) if long else 0, _entropy(_hist(long)))
    det, mean_l, lmax, ent = res.pop("D")
    lam, tt, vmax, _ = res.pop("V")
    if entr == "log_lines":
        ent = ent / math.log(N - l_min + 1) if N - l_min + 1 > 1 else 0.0
    res.update(DET=det, L=mean_l, L_max=lmax, ENTR=ent, LAM=lam, TT=tt, V_max=vmax)

    t1, t2, white = [], [], []
    for j in range(N):
        rows = np.nonzero(A[:, j])[0]
        t1 += list(np.diff(rows))
        # SPEC §9 + docs/rqa.md: the Theiler band bounds the plot like its edges: a run starting at the top
        # row or right after the band is no return, a gap across the band is no white line
        starts = [int(r) for r in rows if r != 0 and r != j + w and not A[r - 1, j]]
        t2 += list(np.diff(starts))
        white += [int(b - a - 1) for a, b in zip(rows[:-1], rows[1:], strict=True)
                  if b - a > 1 and not (a < j < b)]
    res["T1"] = float(np.mean(t1)) if t1 else math.nan
    res["T2"] = float(np.mean(t2)) if t2 else math.nan
    if white:
        t_max = max(white)
        scale = t_max if rpde == "t_max" else N - 2
        res["RPDE"] = _entropy(_hist(white)) / math.log(scale) if scale > 1 else 0.0
    else:
        res["RPDE"] = math.nan

    Ai = A.astype(np.int64)
    Af = A.astype(float)  # BLAS; exact, every count is an integer far below 2**53
    a3 = np.einsum("ij,ji->i", Af @ Af, Af).round().astype(np.int64)
    k = Ai.sum(axis=1)
    sel = k >= 2
    res["CLS"] = float(np.mean(a3[sel] / (k[sel] * (k[sel] - 1)))) if sel.any() else math.nan
    den = (k * (k - 1)).sum() if trans == "triples" else (Ai @ Ai).sum()
    res["TRANS"] = float(a3.sum() / den) if den else math.nan
    return res


# ------------------------------------------------------------------------------------------------- helpers

def _assert_same(got: dict, want: dict, rtol: float = 1e-12) -> None:
    for key in QUANTIFIERS:
        g, w = got[key], want[key]
        assert (math.isnan(g) and math.isnan(w)) or math.isclose(g, w, rel_tol=rtol, abs_tol=1e-14), \
            f"{key}: library {g!r} != oracle {w!r}"


def _random_symmetric(rng, N, p, loi=True):
    U = np.triu(rng.random((N, N)) < p, 1)
    R = U | U.T
    np.fill_diagonal(R, loi)
    return R


SETTINGS_GRID = [
    RQASettings(),
    RQASettings(theiler=3, l_min=3, v_min=2, entropy_normalisation="none"),
    RQASettings(theiler=2, l_min=1, v_min=3, rpde_normalisation="n", trans_denominator="a2"),
    RQASettings(theiler=7, l_min=2, v_min=1),
]


# ------------------------------------------------------------------------------------------------- matrices

@pytest.mark.parametrize("seed", range(12))
def test_random_matrices_match_oracle(seed):
    rng = np.random.default_rng(seed)
    N = int(rng.integers(20, 160))
    R = _random_symmetric(rng, N, float(rng.choice([0.01, 0.05, 0.2, 0.6, 0.95])))
    for st in SETTINGS_GRID:
        _assert_same(rqa_from_matrix(R, st), oracle_rqa(R, st.theiler, st.l_min, st.v_min,
                                                        st.entropy_normalisation, st.rpde_normalisation,
                                                        st.trans_denominator))


def _structured():
    N = 90
    idx = np.arange(N)
    yield "empty", np.zeros((N, N), bool)
    yield "loi_only", np.eye(N, dtype=bool)
    yield "full", np.ones((N, N), bool)
    one = np.eye(N, dtype=bool)
    one[10:40, 15:45] |= np.eye(30, dtype=bool)
    yield "single_line", one | one.T
    vert = np.eye(N, dtype=bool)
    vert[20:33, 60] = True
    yield "single_vertical", vert | vert.T
    band = np.abs(idx[:, None] - idx[None, :]) <= 3
    yield "band", band
    periodic = (np.abs(idx[:, None] - idx[None, :]) % 17) <= 1
    yield "periodic", periodic
    blocks = (idx[:, None] // 9) == (idx[None, :] // 9)
    yield "blocks", blocks
    s = np.sin(idx * 0.37) + 0.1 * np.cos(idx * 1.3)
    yield "sine_rp", np.abs(s[:, None] - s[None, :]) <= 0.1
    edge = np.zeros((N, N), bool)
    edge[0, :] = edge[:, 0] = edge[N - 1, :] = edge[:, N - 1] = True
    yield "edges", edge


@pytest.mark.parametrize("name,R", list(_structured()))
def test_structured_matrices_match_oracle(name, R):
    for st in SETTINGS_GRID:
        _assert_same(rqa_from_matrix(R, st), oracle_rqa(R, st.theiler, st.l_min, st.v_min,
                                                        st.entropy_normalisation, st.rpde_normalisation,
                                                        st.trans_denominator))


def test_sizes_around_word_boundaries():
    rng = np.random.default_rng(7)
    for N in (20, 63, 64, 65, 127, 128, 129, 300):
        R = _random_symmetric(rng, N, 0.08)
        _assert_same(rqa_from_matrix(R), oracle_rqa(R))


def test_edge_conventions():
    empty = rqa_from_matrix(np.zeros((50, 50), bool))
    assert empty["RR"] == 0.0
    assert math.isnan(empty["DET"]) and math.isnan(empty["LAM"])  # fraction of no recurrence points
    for key in ("L", "L_max", "ENTR", "TT", "V_max"):  # statistics of an empty set of lines
        assert empty[key] == 0.0
    for key in ("T1", "T2", "RPDE", "CLS", "TRANS"):  # nothing to average
        assert math.isnan(empty[key])
    # isolated points only: recurrences but no line >= 2
    iso = np.eye(50, dtype=bool)
    iso[5, 30] = iso[30, 5] = True
    r = rqa_from_matrix(iso)
    assert r["DET"] == 0.0 and r["L"] == 0.0 and r["L_max"] == 0.0 and r["LAM"] == 0.0 and r["ENTR"] == 0.0
    with pytest.raises(ValueError):
        rqa_from_matrix(np.triu(np.ones((5, 5), bool)))


def test_t1_identity():
    rng = np.random.default_rng(3)
    for w in (1, 4):
        R = _random_symmetric(rng, 150, 0.07)
        idx = np.arange(150)
        A = R & (np.abs(idx[:, None] - idx[None, :]) >= w)
        num = den = 0
        for j in range(150):
            rows = np.nonzero(A[:, j])[0]
            if rows.size:
                num += rows[-1] - rows[0]
                den += rows.size - 1
        assert math.isclose(rqa_from_matrix(R, RQASettings(theiler=w))["T1"], num / den, rel_tol=1e-14)


# ------------------------------------------------------------------------------------------------- series

@pytest.mark.parametrize("norm", ["max", "euclidean"])
@pytest.mark.parametrize("theiler", [1, 3])
@pytest.mark.parametrize("n,m,tau", [(24, 2, 1), (120, 3, 4), (316, 3, 8), (90, 1, 1), (150, 5, 2), (170, 7, 3)])
def test_window_matches_brute_force(norm, theiler, n, m, tau):
    rng = np.random.default_rng(n + theiler)
    t = np.arange(n)
    s = np.sin(0.21 * t) + 0.5 * np.sin(0.21 * 1.618 * t) + 0.2 * rng.standard_normal(n)
    st = RQASettings(norm=norm, theiler=theiler, rate=0.05)
    got = rqa_window(s, st, tau, m)
    emb = embed(s, m, tau)
    eps = brute_threshold(emb, st.rate, norm, theiler)
    assert got["epsilon"] == eps
    _assert_same(got, oracle_rqa(distances(emb, norm) <= eps, theiler))


def test_pure_sine():
    # DET, LAM ~ 1; T2 = the period; T1 on the 1/RR scale
    P = 200
    r = rqa_window(np.sin(2 * np.pi * np.arange(1500) / P), RQASettings(), P // 4, 2)
    assert r["DET"] > 0.99 and r["LAM"] > 0.99
    assert abs(r["T2"] - P) < 0.5
    assert 0.5 / 0.05 < r["T1"] < 2 / 0.05
    noise = rqa_window(np.random.default_rng(0).standard_normal(1500), RQASettings(), 1, 3)
    # white lines of a sampled sine vary by a few samples with the phase (sojourns in a max-norm box),
    # so white-line RPDE is small, not 0; it is far below that of noise
    assert r["RPDE"] < 0.5 * noise["RPDE"]


def test_strictly_periodic_rpde_zero():
    # bitwise-exact repeats: recurrences exactly at lags k*P, every white line P - 1 long
    P = 23
    one = np.sin(2 * np.pi * np.arange(P) / P) + 0.3 * np.cos(6 * np.pi * np.arange(P) / P)
    r = rqa_window(np.tile(one, 40), RQASettings(rate=0.02), 3, 3)
    assert r["epsilon"] == 0.0
    assert r["RPDE"] == 0.0
    # T1 pools every successive difference of a column (SPEC identity), the one across the excluded
    # main diagonal (2P) included, so it lies between P and 2P; runs are single points, so T2 ~ T1
    assert P < r["T1"] < 2 * P and abs(r["T2"] - r["T1"]) < 1e-3  # T2: no start at row 0
    assert r["DET"] == 1.0


def test_white_noise_det_small():
    # unembedded (m = 1) white noise: chance diagonals only, DET and LAM of the order of 2 RR
    # (embedding noise with tau = 1 raises DET: overlapping delay vectors make spurious diagonals)
    s = np.random.default_rng(1).standard_normal(2000)
    r = rqa_window(s, RQASettings(), 1, 1)
    assert r["DET"] < 0.15 and r["LAM"] < 0.15
    assert abs(r["RR"] - 0.05) < 1e-6


def test_windows_batch_equals_single_and_threads():
    rng = np.random.default_rng(5)
    win = rng.standard_normal((5, 400)).cumsum(axis=1)
    win[2, 17] = np.nan
    st = RQASettings()
    one = [rqa_window(w, st, 3, 3) for w in win]
    for threads in (1, 2):
        batch = rqa_windows(win, st, 3, 3, threads=threads)
        assert set(batch) == set(OUTPUTS)
        for i, single in enumerate(one):
            for key in OUTPUTS:
                a, b = batch[key][i], single[key]
                assert (math.isnan(a) and math.isnan(b)) or a == b
    assert all(math.isnan(v) for v in one[2].values())
    short = rqa_window(np.ones(5), st, 3, 3)  # too short to embed
    assert all(math.isnan(v) for v in short.values())


def test_settings_from_config_and_attrs():
    cfg_path = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
    cfg = yaml.safe_load(cfg_path.read_text())
    st = RQASettings.from_config(cfg)
    assert st.rate == cfg["recurrence"]["rate"] and st.norm == cfg["recurrence"]["norm"]
    assert st.l_min == cfg["rqa"]["l_min"] and st.trans_denominator == cfg["rqa"]["trans_denominator"]
    attrs = settings_attrs(st)
    assert attrs["rqa_norm"] == st.norm and attrs["rqa_theiler"] == st.theiler
    assert attrs["rqa_entropy_normalisation"] == st.entropy_normalisation
    with pytest.raises(ValueError):
        RQASettings(norm="manhattan")
    with pytest.raises(ValueError):
        RQASettings(theiler=0)


# ------------------------------------------------------------------------------------------ fixed epsilon

@pytest.mark.parametrize("norm", ["max", "euclidean"])
@pytest.mark.parametrize("theiler", [1, 3])
@pytest.mark.parametrize("scale", ["absolute", "std"])
@pytest.mark.parametrize("n,m,tau", [(24, 2, 1), (120, 3, 4), (316, 3, 8)])
def test_fixed_epsilon_window_matches_brute_force(norm, theiler, scale, n, m, tau):
    """All 13 values at a fixed ε (absolute, or × the window's std) against the dense oracle, R = d <= ε."""
    rng = np.random.default_rng(3 * n + theiler)
    t = np.arange(n)
    s = 2.5 * (np.sin(0.21 * t) + 0.5 * np.sin(0.21 * 1.618 * t) + 0.2 * rng.standard_normal(n))
    st = RQASettings(norm=norm, theiler=theiler, threshold="epsilon", epsilon=0.4, epsilon_scale=scale)
    got = rqa_window(s, st, tau, m)
    eps = 0.4 * np.std(s) if scale == "std" else 0.4
    assert got["epsilon"] == pytest.approx(eps, rel=1e-15)
    emb = embed(s, m, tau)
    R = distances(emb, norm) <= got["epsilon"]
    _assert_same(got, oracle_rqa(R, theiler))
    assert got["RR"] == pytest.approx((R & (np.abs(t[:len(emb), None] - t[None, :len(emb)]) >= theiler)).sum()
                                      / pair_count(len(emb), theiler), rel=1e-12)


def test_fixed_epsilon_at_the_rate_threshold_equals_the_fixed_rate():
    """ε set to the fixed-rate threshold of a window gives the fixed-rate result, value for value."""
    s = np.random.default_rng(11).standard_normal(600).cumsum()
    at_rate = rqa_window(s, RQASettings(rate=0.07), 4, 3)
    at_eps = rqa_window(s, RQASettings(threshold="epsilon", epsilon=at_rate["epsilon"]), 4, 3)
    for key in OUTPUTS:
        assert at_eps[key] == at_rate[key] or (math.isnan(at_eps[key]) and math.isnan(at_rate[key])), key
    batch = rqa_windows(np.stack([s, s[::-1]]), RQASettings(threshold="epsilon", epsilon=at_rate["epsilon"]), 4, 3,
                        threads=2)
    assert batch["DET"][0] == at_rate["DET"]


def test_fixed_epsilon_settings_config_and_attrs():
    st = RQASettings.from_config({"recurrence": {"threshold": "epsilon", "epsilon": 1.2, "epsilon_scale": "std"}})
    assert (st.threshold, st.epsilon, st.epsilon_scale) == ("epsilon", 1.2, "std")
    attrs = settings_attrs(st)
    assert attrs["rqa_threshold"] == "epsilon" and attrs["rqa_epsilon"] == 1.2 and "rqa_rate" not in attrs
    assert "standard deviation" in attrs["rqa_threshold_method"]
    assert "rqa_epsilon" not in settings_attrs(RQASettings()) and settings_attrs(RQASettings())["rqa_rate"] == 0.05
    assert st.window_epsilon(np.array([0.0, 2.0])) == pytest.approx(1.2)  # std of [0, 2] is 1
    assert RQASettings().window_epsilon(np.ones(3)) is None
    for bad in ({"threshold": "radius"}, {"epsilon": -1.0}, {"epsilon_scale": "percent"}):
        with pytest.raises(ValueError):
            RQASettings(**bad)


# ------------------------------------------------------------------------------------------- long windows

def _long_series(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return np.sin(0.05 * t) + 0.6 * np.sin(0.05 * 2.718 * t) + 0.15 * rng.standard_normal(n)


@pytest.mark.parametrize("norm", ["max", "euclidean"])
@pytest.mark.parametrize("threshold", ["rate", "epsilon"])
def test_long_window_matches_brute_force_on_one_and_two_threads(norm, threshold):
    """N = 1400: the sampled-bracket threshold and the sorted band network, against the dense oracle; two
    threads give the same numbers bit for bit."""
    s = _long_series(1408, 4)
    st = RQASettings(norm=norm, theiler=2, threshold=threshold, epsilon=0.3)
    one = rqa_window(s, st, 4, 3)
    two = rqa_window(s, st, 4, 3, threads=2)
    assert one == two
    emb = embed(s, 3, 4)
    eps = brute_threshold(emb, st.rate, norm, 2) if threshold == "rate" else 0.3
    assert one["epsilon"] == eps
    _assert_same(one, oracle_rqa(distances(emb, norm) <= eps, 2))


def test_tied_distances_fall_back_to_counting_passes():
    """Four-level data (an ADC's steps): the sampled bracket overflows with tied distances and the exact
    threshold comes from counting passes; ε and all 13 values still equal the dense oracle's."""
    s = np.random.default_rng(8).integers(0, 4, 1300).astype(float)
    for rate in (0.05, 0.3):
        st = RQASettings(rate=rate)
        got = rqa_window(s, st, 1, 2)
        emb = embed(s, 2, 1)
        eps = brute_threshold(emb, rate, "max", 1)
        assert got["epsilon"] == eps
        _assert_same(got, oracle_rqa(distances(emb, "max") <= eps, 1))


def test_selection_by_counting_equals_sorting():
    from bearingrqa.rqa import _kernels as K
    from bearingrqa.rqa._engine import _select_by_counting

    s = _long_series(300, 2)
    x = K.padded_embedding(s, 3, 3)
    N = 300 - 6
    bits = np.zeros((N, x.shape[1] >> 6), np.uint64)
    for norm, name in ((K.NORM_MAX, "max"), (K.NORM_EUCLIDEAN, "euclidean")):
        d = distances(embed(s, 3, 3), name)[np.triu_indices(N, 1)]
        for rank in (1, 17, 2000, d.size):
            assert _select_by_counting(x, N, 1, norm, rank, 0.0, np.inf, bits, 1) == np.sort(d)[rank - 1]


def test_squared_threshold_is_exact():
    """acc <= accumulator_threshold(ε) selects exactly the squared distances whose sqrt is <= ε."""
    from bearingrqa.rqa._simd import NORM_EUCLIDEAN, accumulator_threshold

    rng = np.random.default_rng(0)
    for eps in np.concatenate([rng.random(200) * 10, [0.0, 1e-300, 1.2, 2.0, 3.0, 1e150]]):
        S = accumulator_threshold(float(eps), NORM_EUCLIDEAN)
        assert math.sqrt(S) <= eps and not math.sqrt(np.nextafter(S, np.inf)) <= eps
    assert accumulator_threshold(np.inf, NORM_EUCLIDEAN) == np.inf


@pytest.mark.parametrize("norm", ["max", "euclidean"])
@pytest.mark.parametrize("theiler", [1, 4])
@pytest.mark.parametrize("m", [1, 2, 4])
def test_band_network_matches_dense_closed_walks(norm, theiler, m):
    """(A³)_ii from the sorted band matrix, and from the time-ordered one, equals diag(A³) of the dense matrix,
    duplicate states included, on one chunk and three."""
    from bearingrqa.rqa import _kernels as K
    from bearingrqa.rqa._engine import closed_walks

    rng = np.random.default_rng(m + theiler)
    s = np.round(rng.standard_normal(700).cumsum() * 0.3, 1)  # coarse steps: many equal keys and distances
    tau = 2
    emb = embed(s, m, tau)
    N = len(emb)
    D = distances(emb, norm)
    eps = float(np.quantile(D, 0.06))
    idx = np.arange(N)
    A = ((D <= eps) & (np.abs(idx[:, None] - idx[None, :]) >= theiler)).astype(float)
    want = np.einsum("ij,ji->i", A @ A, A).round().astype(np.int64)
    x = K.padded_embedding(s, tau, m)
    for chunks in (1, 3):
        for band_max_fraction in (1.0, 0.0):  # the sorted band matrix; the time-ordered one
            bits = pack_rows(A.astype(bool))
            got = closed_walks(x, N, theiler, NORMS[norm], eps, bits, chunks, band_max_fraction)
            np.testing.assert_array_equal(got, want)


def test_line_measures_mode_skips_the_network_only():
    s = _long_series(900, 1)
    full = rqa_window(s, RQASettings(), 3, 3)
    lines = rqa_window(s, RQASettings(measures="lines"), 3, 3)
    for key in OUTPUTS:
        if key in ("CLS", "TRANS"):
            assert math.isnan(lines[key]) and not math.isnan(full[key])
        else:
            assert lines[key] == full[key], key
    st = RQASettings.from_config({"rqa": {"measures": "lines"}})
    assert st.measures == "lines" and "CLS" not in settings_attrs(st)["rqa_quantifiers"].split()
    with pytest.raises(ValueError):
        RQASettings(measures="network")
