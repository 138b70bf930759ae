"""One window from series to the 13 values, composed of the numba kernels (private).

The kernels release the GIL; the row kernels (distances and bits, the sorted band matrix, its intersections)
take a ``chunk`` of ``n_chunks`` interleaved rows, which run here on as many threads. With one chunk they
are called directly. No numba ``parallel=True`` code is involved, so nothing nests and nothing extra is
compiled when one thread is used.

Working memory of one window: the bit matrix (N²/8 bytes), at a fixed rate the threshold's candidate pairs
(16 bytes each; 14 MB, a quarter of a bit matrix, measured at N = 21 185), and O(N).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from bearingrqa.rqa import _kernels as K
from bearingrqa.rqa import _network as Nw
from bearingrqa.rqa._simd import accumulator_threshold


def run_chunks(work: Callable[[int, int], object], n_chunks: int) -> list:
    """[work(c, n_chunks) for c < n_chunks], on n_chunks threads when > 1."""
    if n_chunks == 1:
        return [work(0, 1)]
    with ThreadPoolExecutor(n_chunks) as pool:
        return list(pool.map(lambda c: work(c, n_chunks), range(n_chunks)))


def pack(x, N, theiler, norm, t_below, t_inside, bits, cand, cap, n_chunks) -> np.ndarray:
    """:func:`K.pack_rows` over all rows; chunk c stores its candidates from c·cap on. (n_chunks, 2) counts."""
    cand_d, cand_i, cand_j = cand
    return np.array(run_chunks(lambda c, n: K.pack_rows(x, N, theiler, norm, t_below, t_inside, bits, c, n, cand_d,
                                                        cand_i, cand_j, c * cap, cap), n_chunks), dtype=np.int64)


_NO_CANDIDATES = (np.empty(0), np.empty(0, np.int32), np.empty(0, np.int32))


def pack_leq(x, N, theiler, norm, eps, bits, n_chunks) -> int:
    """Set bit (i, j), j >= i + theiler, where d_ij <= eps; the number of bits set."""
    thr = accumulator_threshold(float(eps), norm)
    return int(pack(x, N, theiler, norm, thr, -1.0, bits, _NO_CANDIDATES, 0, n_chunks)[:, 0].sum())


def _select_by_counting(x, N, theiler, norm, rank, lo, hi, bits, n_chunks) -> float:
    """The rank-th smallest upper-triangle distance, known to lie in [lo, hi] (>= 0), by bisection over the
    doubles between them (non-negative doubles sort as their bit patterns), one counting pass each."""
    a, b = (int(np.float64(v).view(np.int64)) for v in (lo, hi))
    while a < b:
        mid = a + (b - a) // 2
        if pack_leq(x, N, theiler, norm, np.int64(mid).view(np.float64), bits, n_chunks) >= rank:
            b = mid
        else:
            a = mid + 1
    return float(np.int64(a).view(np.float64))


def sample_size(n_up: int) -> int:
    """Pairs sampled to bracket a fixed-rate threshold: n_up / 32 within 2^16 … 2^20."""
    return min(max(n_up >> 5, 1 << 16), 1 << 20)


def _sampled_bracket(x, N, theiler, norm, rank, n_up) -> tuple[float, float, int]:
    """(lo, hi, cap): S sampled distances (``sample_size``, fixed-seed LCG pairs) bracket the rank-th smallest
    upper-triangle distance at ±(6σ + 2/S) of its binomial rank spread; ``cap`` bounds the pairs expected in
    [lo, hi] twice over. lo = −1 or hi = +inf where the bracket reaches past the ends."""
    n_sample = sample_size(n_up)
    smp = K.sample_distances(x, N, theiler, norm, n_sample)
    p = rank / n_up
    delta = 6.0 * math.sqrt(p * (1.0 - p) / n_sample) + 2.0 / n_sample
    ilo = math.floor((p - delta) * n_sample)
    ihi = math.ceil((p + delta) * n_sample)
    lo = -1.0 if ilo < 0 else float(np.partition(smp, ilo)[ilo])
    hi = np.inf if ihi >= n_sample else float(np.partition(smp, ihi)[ihi])
    return lo, hi, int((min(p + delta, 1.0) - max(p - delta, 0.0)) * n_up * 2.0) + 1024


def fixed_rate_bits(x, N, theiler, norm, rank, bits, n_chunks) -> tuple[float, int]:
    """Exact fixed-rate threshold ε (the rank-th smallest upper-triangle distance) and the upper-triangle bits
    d_ij <= ε, in (usually) one distance pass. Returns (ε, bits set).

    A sample brackets ε in [lo, hi]; one pass sets the bits with d < lo, counts them and collects the pairs in
    [lo, hi] (distance, int32 i and j); ε is selected exactly among the candidates (``np.partition``) and their
    bits are set. If the bracket missed or overflowed (ties), ε comes from counting passes instead (no memory
    beyond the matrix); windows of at most 8·2^16 pairs keep all their distances. The result never depends on
    the sample.
    """
    n_up = int(K.n_upper(N, theiler))
    if n_up <= 8 * sample_size(n_up):
        d = K.upper_distances(x, N, theiler, norm)
        eps = float(np.partition(d, rank - 1)[rank - 1])
        del d
        return eps, pack_leq(x, N, theiler, norm, eps, bits, n_chunks)
    lo, hi, cap = _sampled_bracket(x, N, theiler, norm, rank, n_up)
    cap = cap // n_chunks + 1
    cand = (np.empty(cap * n_chunks), np.empty(cap * n_chunks, np.int32), np.empty(cap * n_chunks, np.int32))
    t_below = accumulator_threshold(float(np.nextafter(lo, -np.inf)), norm)  # d < lo
    counts = pack(x, N, theiler, norm, t_below, accumulator_threshold(float(hi), norm), bits, cand, cap, n_chunks)
    n_below = int(counts[:, 0].sum())
    n_cand = int(counts[:, 1].sum())
    r = rank - n_below
    if 1 <= r <= n_cand and counts[:, 1].max() <= cap:
        k = K.compact_candidates(*cand, counts[:, 1].copy(), cap)
        eps = float(np.partition(cand[0][:k], r - 1)[r - 1])
        return eps, n_below + int(K.set_candidate_bits(*cand, k, eps, bits))
    del cand
    if r < 1:
        lo, hi = 0.0, float(np.nextafter(max(lo, 0.0), -np.inf))
    elif r > n_cand:
        lo, hi = float(np.nextafter(hi, np.inf)), np.inf
    eps = _select_by_counting(x, N, theiler, norm, rank, max(lo, 0.0), hi, bits, n_chunks)
    return eps, pack_leq(x, N, theiler, norm, eps, bits, n_chunks)


BAND_MAX_FRACTION = 0.3  # sorted band wider than this share of the window: intersect the time-ordered rows


def _row_intersections(bits, N, n_chunks) -> np.ndarray:
    """(A³)_ii of the symmetric matrix ``bits``, in its own numbering, over ``n_chunks`` row chunks."""
    lo, hi = Nw.row_bounds(bits, N)
    parts = np.zeros((n_chunks, N), np.int64)
    run_chunks(lambda c, n: Nw.triangle_rows(bits, lo, hi, c, n, parts[c]), n_chunks)
    return parts.sum(axis=0)


def closed_walks(x, N, theiler, norm, eps, bits, n_chunks, band_max_fraction=BAND_MAX_FRACTION) -> np.ndarray:
    """(A³)_ii in time order of A_ij = (d_ij <= ε, |i − j| >= theiler); ``bits`` holds that symmetric matrix.

    With a sorted band narrower than ``band_max_fraction`` of the window the intersections run on the band
    matrix, built in ``bits`` (overwritten): RP_Speed_Test at N = 21 185, 34 of 332 words a row, 0.35 s
    against 3.4 s. Otherwise on ``bits`` as it is: a 5 % rate in 8 dimensions (maximum norm, N ≈ 2950) has a
    band of 99.7 % of the window, 9 ms in time order against 27 ms for the band.
    """
    order, pos, q_lo, q_hi = Nw.band_setup(x, N, norm, float(eps))
    if float(np.mean(q_hi - q_lo)) > band_max_fraction * N:
        return _row_intersections(bits, N, n_chunks)
    xs = np.full(x.shape, np.inf)  # the states in sorted order, padded like x
    xs[:, :N] = x[:, order]
    thr = accumulator_threshold(float(eps), norm)
    run_chunks(lambda c, n: Nw.band_rows(xs, order, pos, q_lo, q_hi, theiler, norm, thr, bits, c, n), n_chunks)
    return _row_intersections(bits, N, n_chunks)[pos]


def window_values(series: np.ndarray, args: tuple, n_chunks: int = 1) -> np.ndarray:
    """Threshold + matrix + quantifiers of one window: the ``K.N_OUT`` outputs; NaN everywhere for a window with
    a NaN or too short to embed.

    ``args`` = (tau, m, norm, threshold mode, rate or ε, theiler, l_min, v_min, entr, rpde, trans, measures) as
    kernel codes; the ε of ``THRESHOLD_EPSILON_STD`` is ε × the window's standard deviation (ddof 0).
    """
    tau, m, norm, mode, threshold, theiler, l_min, v_min, entr, rpde, trans, measures = args
    out = np.full(K.N_OUT, np.nan)
    N = series.shape[0] - (m - 1) * tau
    n_all = int(K.n_pairs(N, theiler)) if N > 0 else 0
    if n_all == 0 or not np.all(np.isfinite(series)):
        return out
    x = K.padded_embedding(series, tau, m)
    bits = np.zeros((N, x.shape[1] >> 6), np.uint64)
    if mode == K.THRESHOLD_RATE:
        _, rank = K.threshold_rank(n_all, threshold)
        eps, _ = fixed_rate_bits(x, N, theiler, norm, int(rank), bits, n_chunks)
    else:
        eps = float(threshold * np.std(series)) if mode == K.THRESHOLD_EPSILON_STD else float(threshold)
        pack_leq(x, N, theiler, norm, eps, bits, n_chunks)
    K.mirror_upper(bits, N)
    deg = np.zeros(N, np.int64)
    K.line_measures(bits, N, n_all, theiler, l_min, v_min, entr, rpde, out, deg)
    if measures == K.MEASURES_ALL:
        K.network_measures(deg, closed_walks(x, N, theiler, norm, eps, bits, n_chunks), trans, out)
    out[13] = eps
    return out
