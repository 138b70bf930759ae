"""Cross-check against pyunicorn 1.0 (RecurrencePlot, RecurrenceNetwork) on an N ~ 1000 window.

Same embedding, same maximum norm, same matrix. Every convention difference is named and corrected:

0. Precision: pyunicorn stores the series (and distances) as float32. Correction: the series is quantised
   to multiples of 2^-12 (|s| < 8), so every coordinate difference is exact in float32 and float64 and
   both libraries see identical distances.
1. Threshold selection: pyunicorn sorts all N^2 distances (zeros of the LOI included), takes
   index int(RR (N^2 - 1)) and keeps d < threshold (strict). We take the ceil(k/2)-th upper-triangle
   distance outside the Theiler band and keep d <= eps. Correction: build pyunicorn's RP with
   ``threshold = eps + 2^-13`` (half a quantum) so that its R equals ours; its own fixed-rate eps is only compared
   loosely (and shown to differ).
2. RR: pyunicorn counts the LOI (R.sum() / N^2); ours excludes it (N_rec / (N^2 - N)).
3. Diagonal lines: both exclude the main diagonal and count both triangles: no correction. pyunicorn adds
   1e-8 to denominators (relative effect < 1e-11 here).
4. ENTR: pyunicorn is unnormalised; ours divides by ln(N - l_min + 1).
5. Vertical lines: pyunicorn counts them in R (LOI included, so runs crossing the diagonal merge);
   ours in A. Correction: give pyunicorn A as its matrix.
6. L_max / V_max: pyunicorn takes the longest line of any length; ours the longest of length >= l_min
   (equal whenever a line >= l_min exists, as here).
7. White lines (RPDE): pyunicorn counts all white vertical runs of its matrix, those touching the top and
   bottom edges included; ours only runs bounded by recurrences that do not cross the Theiler band.
   Correction: feed pyunicorn A, then subtract the edge-touching runs and the band-crossing runs
   (computed here with numpy from A) from its histogram; ours is then its entropy / ln t_max.
8. T1, T2: pyunicorn has no such measure (its mean_recurrence_time is the mean white line length):
   not compared.
9. CLS: pyunicorn's global_clustering averages local clustering over all nodes, nodes with k < 2
   counting 0; ours averages over nodes with k >= 2. Correction: average its local_clustering() over k >= 2.
10. TRANS: igraph's transitivity_undirected = trace(A^3) / sum k(k - 1) = ours (triples): no correction.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pyunicorn = pytest.importorskip("pyunicorn")
from pyunicorn.timeseries import RecurrenceNetwork, RecurrencePlot  # noqa: E402

from bearingrqa.rqa import RQASettings, delay_embed, recurrence_bits, rqa_window, unpack_rows  # noqa: E402

TAU, M, RATE = 6, 3, 0.05


@pytest.fixture(scope="module")
def case():
    rng = np.random.default_rng(11)
    t = np.arange(1012)
    s = np.sin(2 * np.pi * t / 47) + 0.6 * np.sin(2 * np.pi * t / 47 * 1.618) + 0.15 * rng.standard_normal(t.size)
    s = np.round(s * 4096) / 4096  # 0. exact in float32
    st = RQASettings(rate=RATE, norm="max", theiler=1)
    ours = rqa_window(s, st, TAU, M)
    emb = delay_embed(s, M, TAU)
    bits, eps = recurrence_bits(emb, RATE, "max", 1)
    A = unpack_rows(bits, len(emb))
    thr = eps + 2.0**-13  # 1. pyunicorn keeps d < threshold; distances are multiples of 2^-12
    rp = RecurrencePlot(s, dim=M, tau=TAU, metric="supremum", threshold=thr, silence_level=3)
    return s, st, ours, emb, A, eps, thr, rp


def test_same_matrix(case):
    s, st, ours, emb, A, eps, thr, rp = case
    R = rp.recurrence_matrix().astype(bool)
    assert np.array_equal(R & ~np.eye(len(R), dtype=bool), A)
    assert R.diagonal().all()
    assert ours["epsilon"] == eps
    # pyunicorn's own fixed-rate threshold: quantile of all N^2 distances (LOI zeros included), strict <
    rp_rr = RecurrencePlot(s, dim=M, tau=TAU, metric="supremum", recurrence_rate=RATE, silence_level=3)
    N = len(A)
    d_sorted = np.sort(np.abs(emb[:, None, :] - emb[None, :, :]).max(axis=2).ravel())
    assert np.array_equal(rp_rr.recurrence_matrix(), (np.abs(emb[:, None, :] - emb[None, :, :]).max(axis=2)
                                                      < d_sorted[int(RATE * (N * N - 1))]))
    assert d_sorted[int(RATE * (N * N - 1))] != eps


def test_rr_and_diagonal_measures(case):
    s, st, ours, emb, A, eps, thr, rp = case
    N = len(A)
    rr_pyu = rp.recurrence_rate()
    assert math.isclose(ours["RR"], (rr_pyu * N * N - N) / (N * N - N), rel_tol=1e-12)  # 2. LOI
    assert math.isclose(ours["DET"], rp.determinism(st.l_min), rel_tol=1e-9)
    assert math.isclose(ours["L"], rp.average_diaglength(st.l_min), rel_tol=1e-9)
    assert ours["L_max"] == rp.max_diaglength()
    assert math.isclose(ours["ENTR"] * math.log(N - st.l_min + 1), rp.diag_entropy(st.l_min), rel_tol=1e-7)


def _rp_from_matrix(s, thr, A):
    rp = RecurrencePlot(s, dim=M, tau=TAU, metric="supremum", threshold=thr, silence_level=3)
    rp.R = A.astype(np.int8)  # 5./7. pyunicorn's line statistics of A instead of R
    return rp


def test_vertical_measures(case):
    s, st, ours, emb, A, eps, thr, rp = case
    on_r = rp.laminarity(st.v_min)
    rpa = _rp_from_matrix(s, thr, A)
    assert math.isclose(ours["LAM"], rpa.laminarity(st.v_min), rel_tol=1e-9)
    assert math.isclose(ours["TT"], rpa.trapping_time(st.v_min), rel_tol=1e-9)
    assert ours["V_max"] == rpa.max_vertlength()
    assert on_r != rpa.laminarity(st.v_min)  # the LOI does change vertical lines


def test_rpde(case):
    s, st, ours, emb, A, eps, thr, rp = case
    N = len(A)
    hist = _rp_from_matrix(s, thr, A).white_vertline_dist().astype(np.int64)  # hist[t-1]: length t
    for j in range(N):
        rows = np.nonzero(A[:, j])[0]
        if rows.size == 0:
            hist[N - 1] -= 1  # an all-white column
            continue
        if rows[0] > 0:
            hist[rows[0] - 1] -= 1  # touches the top edge
        if rows[-1] < N - 1:
            hist[N - 1 - rows[-1] - 1] -= 1  # touches the bottom edge
        for a, b in zip(rows[:-1], rows[1:], strict=True):
            if a < j < b:
                hist[b - a - 2] -= 1  # crosses the excluded main diagonal
    assert hist.min() >= 0
    p = hist[hist > 0] / hist.sum()
    t_max = np.nonzero(hist)[0].max() + 1
    assert math.isclose(ours["RPDE"], -(p * np.log(p)).sum() / math.log(t_max), rel_tol=1e-12)


def test_network_measures(case):
    s, st, ours, emb, A, eps, thr, rp = case
    net = RecurrenceNetwork(s, dim=M, tau=TAU, metric="supremum", threshold=thr, silence_level=3)
    assert np.array_equal(net.adjacency.astype(bool), A)
    assert math.isclose(ours["TRANS"], net.transitivity(), rel_tol=1e-12)
    k = A.sum(axis=1)
    local = net.local_clustering()
    assert math.isclose(ours["CLS"], local[k >= 2].mean(), rel_tol=1e-12)  # 9.
    if (k < 2).any():
        assert net.global_clustering() < ours["CLS"]
