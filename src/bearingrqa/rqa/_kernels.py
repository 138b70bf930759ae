"""Numba kernels behind :mod:`bearingrqa.rqa.recurrence` and :mod:`bearingrqa.rqa.quantifiers` (private).

Layout: the embedded trajectory is ``x[k, j]`` (coordinate k of state j), padded with +inf to a whole number
of 64-column words, so that every distance to a padding column is +inf and never a recurrence. The
recurrence matrix lives as bit-packed rows: ``bits[i, j >> 6] >> (j & 63) & 1`` is ``A_ij``.

Working memory of one window: the bit matrix (N²/8 bytes), at a fixed rate the threshold's candidate pairs
(16 bytes each, at most about 0.7 of a bit matrix, see ``threshold_and_pack``), and O(N). Threads (``n_chunks``
> 1) split rows into interleaved chunks, so that every chunk gets the same share of the triangle.

No kernel uses ``fastmath``: distances, comparisons and sums are evaluated in a fixed order, so that a plain
numpy oracle that accumulates in the same order reproduces them bit for bit (``_simd``).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from bearingrqa.rqa._network import row_bounds, trajectory_triangles, triangles
from bearingrqa.rqa._simd import (
    NORM_EUCLIDEAN,
    NORM_MAX,
    TILE,
    U0,
    U1,
    accumulator_distance,
    accumulator_threshold,
    column_mask,
    cttz,
    leq_mask,
    pair_distance,
    popcount,
    row_distances,
)

__all__ = ["NORM_EUCLIDEAN", "NORM_MAX"]

ENTR_LOG_LINES = 0
ENTR_NONE = 1
RPDE_T_MAX = 0
RPDE_N = 1
TRANS_TRIPLES = 0
TRANS_A2 = 1
MEASURES_ALL = 0  # all 13 values
MEASURES_LINES = 1  # the line and recurrence-time measures; CLS and TRANS (the network) are NaN

N_OUT = 14  # RR, DET, L, L_max, ENTR, LAM, TT, V_max, T1, T2, RPDE, CLS, TRANS, epsilon


# --------------------------------------------------------------------------------------------- embedding


@nb.njit(cache=True)
def padded_embedding(series, tau, m):
    """``x[k, j] = s[j + k tau]`` for j < N = n - (m-1) tau, +inf in the padding columns up to 64*W."""
    n = series.shape[0]
    N = n - (m - 1) * tau
    W = (N + 63) >> 6
    x = np.full((m, W * 64), np.inf)
    for k in range(m):
        off = k * tau
        for j in range(N):
            x[k, j] = series[j + off]
    return x


# ------------------------------------------------------------------------------------ distances and bits


@nb.njit(cache=True)
def n_upper(N, theiler):
    """Upper-triangle pairs (i, j), j >= i + theiler."""
    n_up = 0
    for i in range(N):
        if N - i - theiler > 0:
            n_up += N - i - theiler
    return n_up


@nb.njit(cache=True)
def upper_distances(x, N, theiler, norm):
    """All distances d_ij, j >= i + theiler, in row-major order (the exact path of small windows)."""
    out = np.empty(n_upper(N, theiler))
    p = 0
    for i in range(N):
        for j in range(i + theiler, N):
            out[p] = pair_distance(x, i, j, norm)
            p += 1
    return out


@nb.njit(cache=True)
def pack_rows(x, N, theiler, norm, t_below, t_inside, bits, chunk, n_chunks, cand_d, cand_i, cand_j, c0, cap):
    """Upper-triangle rows i = chunk, chunk + n_chunks, … (columns j >= i + theiler): bit (i, j) where the
    accumulator is <= t_below; the pairs with t_below < accumulator <= t_inside are candidates, stored (distance,
    i, j) from index c0 on, at most ``cap`` of them. Returns (bits set, candidates seen)."""
    W = bits.shape[1]
    acc = np.empty(TILE)
    want = t_inside > t_below
    n_set = 0
    nc = 0
    for i in range(chunk, N, n_chunks):
        j0 = i + theiler
        if j0 >= N:
            break
        for t0 in range((j0 >> 6) << 6, W << 6, TILE):
            t1 = min(t0 + TILE, W << 6)
            row_distances(x, i, t0, t1, acc, norm)
            for off in range(0, t1 - t0, 64):
                base = t0 + off
                keep = column_mask(base, j0, N)
                below = leq_mask(acc, off, t_below) & keep
                bits[i, base >> 6] = below
                n_set += popcount(below)
                if want:
                    inside = leq_mask(acc, off, t_inside) & keep & ~below
                    while inside != U0:
                        b = np.int64(cttz(inside))
                        inside &= inside - U1
                        if nc < cap:
                            cand_d[c0 + nc] = accumulator_distance(acc[off + b], norm)
                            cand_i[c0 + nc] = i
                            cand_j[c0 + nc] = base + b
                        nc += 1
    return n_set, nc


@nb.njit(cache=True, parallel=True)
def _pack_rows_parallel(x, N, theiler, norm, t_below, t_inside, bits, cand_d, cand_i, cand_j, cap, counts):
    n_chunks = counts.shape[0]
    for c in nb.prange(n_chunks):
        counts[c, 0], counts[c, 1] = pack_rows(x, N, theiler, norm, t_below, t_inside, bits, c, n_chunks, cand_d,
                                               cand_i, cand_j, c * cap, cap)


@nb.njit(cache=True)
def pack(x, N, theiler, norm, t_below, t_inside, bits, cand_d, cand_i, cand_j, cap, n_chunks):
    """:func:`pack_rows` over all rows in ``n_chunks`` chunks (threads if > 1), chunk c storing its candidates
    from c·cap on; returns (n_chunks, 2) counts (bits set, candidates seen)."""
    counts = np.zeros((n_chunks, 2), np.int64)
    if n_chunks == 1:
        counts[0, 0], counts[0, 1] = pack_rows(x, N, theiler, norm, t_below, t_inside, bits, 0, 1, cand_d,
                                               cand_i, cand_j, 0, cap)
    else:
        _pack_rows_parallel(x, N, theiler, norm, t_below, t_inside, bits, cand_d, cand_i, cand_j, cap, counts)
    return counts


@nb.njit(cache=True)
def pack_leq(x, N, theiler, norm, eps, bits, n_chunks):
    """Set bit (i, j), j >= i + theiler, where d_ij <= eps. Returns the number of set bits."""
    no_i = np.empty(0, np.int32)
    counts = pack(x, N, theiler, norm, accumulator_threshold(eps, norm), -1.0, bits, np.empty(0), no_i, no_i, 0,
                  n_chunks)
    return counts[:, 0].sum()


@nb.njit(cache=True)
def _sample_distances(x, N, theiler, norm, n_sample):
    """Distances of ``n_sample`` pseudo-random pairs with j >= i + theiler (fixed-seed LCG: reproducible)."""
    out = np.empty(n_sample)
    state = np.uint64(0x9E3779B97F4A7C15)
    a = np.uint64(6364136223846793005)
    c = np.uint64(1442695040888963407)
    span = np.uint64(N)
    for s in range(n_sample):
        while True:
            state = state * a + c
            i = np.int64((state >> np.uint64(33)) % span)
            state = state * a + c
            j = np.int64((state >> np.uint64(33)) % span)
            if j < i:
                i, j = j, i
            if j - i >= theiler:
                break
        out[s] = pair_distance(x, i, j, norm)
    return out


@nb.njit(cache=True)
def _select_by_counting(x, N, theiler, norm, rank, lo, hi, bits, n_chunks):
    """The rank-th smallest upper-triangle distance, known to lie in [lo, hi] (both >= 0), by bisection over
    the doubles between them, one counting pass each (no memory beyond ``bits``, used as scratch)."""
    view = np.empty(1)
    as_int = view.view(np.int64)
    view[0] = lo
    a = as_int[0]
    view[0] = hi
    b = as_int[0]
    while a < b:  # non-negative doubles sort as their bit patterns
        as_int[0] = a + (b - a) // 2
        if pack_leq(x, N, theiler, norm, view[0], bits, n_chunks) >= rank:
            b = as_int[0]
        else:
            a = as_int[0] + 1
    as_int[0] = a
    return view[0]


@nb.njit(cache=True)
def threshold_and_pack(x, N, theiler, norm, rank, bits, n_chunks):
    """Exact fixed-rate threshold and the upper-triangle recurrence bits in (usually) one distance pass.

    ``rank`` is the 1-based rank, among the upper-triangle distances (j >= i + theiler), of the threshold:
    eps = the rank-th smallest of them. A sample of S distances (S = n_up/32 within 2^16 … 2^20) brackets eps
    in [lo, hi] at ±6σ of its binomial spread; one pass sets the bits with d < lo, counts them and collects the
    pairs in [lo, hi] (at most 4·(6σ + 2/S)·n_up of them, 16 bytes each); eps is then selected exactly among the
    candidates and their bits with d <= eps are set. If the bracket missed or overflowed (ties), eps is found
    by counting passes instead; windows with at most 8 S pairs keep all their distances. The result never
    depends on the sample. Returns (eps, number of upper-triangle bits set).
    """
    n_up = n_upper(N, theiler)
    n_sample = min(max(n_up >> 5, 1 << 16), 1 << 20)
    if n_up <= 8 * n_sample:
        d = upper_distances(x, N, theiler, norm)
        eps = np.partition(d, rank - 1)[rank - 1]
        return eps, pack_leq(x, N, theiler, norm, eps, bits, n_chunks)
    smp = _sample_distances(x, N, theiler, norm, n_sample)
    p = rank / n_up
    delta = 6.0 * math.sqrt(p * (1.0 - p) / n_sample) + 2.0 / n_sample
    ilo = int(math.floor((p - delta) * n_sample))
    ihi = int(math.ceil((p + delta) * n_sample))
    lo = -1.0 if ilo < 0 else np.partition(smp, ilo)[ilo]
    hi = np.inf if ihi >= n_sample else np.partition(smp, ihi)[ihi]
    cap = (int((min(p + delta, 1.0) - max(p - delta, 0.0)) * n_up * 2.0) + 1024) // n_chunks + 1
    cand_d = np.empty(cap * n_chunks)
    cand_i = np.empty(cap * n_chunks, np.int32)
    cand_j = np.empty(cap * n_chunks, np.int32)
    t_below = accumulator_threshold(np.nextafter(lo, -np.inf), norm)  # d < lo
    counts = pack(x, N, theiler, norm, t_below, accumulator_threshold(hi, norm), bits, cand_d, cand_i, cand_j,
                  cap, n_chunks)
    n_below = counts[:, 0].sum()
    nc = counts[:, 1].sum()
    r = rank - n_below
    if 1 <= r <= nc and counts[:, 1].max() <= cap:
        k = 0
        for c in range(n_chunks):  # the chunks' candidates, moved together
            for t in range(c * cap, c * cap + counts[c, 1]):
                cand_d[k] = cand_d[t]
                cand_i[k] = cand_i[t]
                cand_j[k] = cand_j[t]
                k += 1
        eps = np.partition(cand_d[:nc], r - 1)[r - 1]
        n_set = n_below
        for c in range(nc):
            if cand_d[c] <= eps:
                i = cand_i[c]
                j = cand_j[c]
                bits[i, j >> 6] |= U1 << np.uint64(j & 63)
                n_set += 1
        return eps, n_set
    if r < 1:
        lo, hi = 0.0, np.nextafter(max(lo, 0.0), -np.inf)
    elif r > nc:
        lo, hi = np.nextafter(hi, np.inf), np.inf
    eps = _select_by_counting(x, N, theiler, norm, rank, max(lo, 0.0), hi, bits, n_chunks)
    return eps, pack_leq(x, N, theiler, norm, eps, bits, n_chunks)


@nb.njit(cache=True)
def mirror_upper(bits, N):
    """Symmetrise upper-triangle bits in place: A = U | U^T."""
    W = bits.shape[1]
    for i in range(N):
        for wd in range(W):
            word = bits[i, wd]
            while word != U0:
                b = cttz(word)
                word &= word - U1
                j = (wd << 6) + np.int64(b)
                if j > i:
                    bits[j, i >> 6] |= U1 << np.uint64(i & 63)


# --------------------------------------------------------------------------------------------- quantifiers


@nb.njit(cache=True)
def _entropy(hist, start):
    """-sum p ln p over hist[start:], p = hist / sum(hist[start:]); 0 for an empty histogram."""
    tot = 0.0
    for v in range(start, hist.shape[0]):
        tot += hist[v]
    if tot == 0.0:
        return 0.0
    h = 0.0
    for v in range(start, hist.shape[0]):
        if hist[v] > 0:
            p = hist[v] / tot
            h -= p * math.log(p)
    return h


@nb.njit(cache=True)
def _line_stats(hist, lmin, n_rec):
    """(fraction of points on lines >= lmin, mean length, longest) of a line-length histogram."""
    pts = 0.0
    cnt = 0.0
    longest = 0
    for v in range(lmin, hist.shape[0]):
        if hist[v] > 0:
            pts += v * hist[v]
            cnt += hist[v]
            longest = v
    frac = np.nan if n_rec == 0 else pts / n_rec
    mean = 0.0 if cnt == 0 else pts / cnt
    return frac, mean, longest


@nb.njit(cache=True)
def line_measures(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, out, deg):
    """RR, DET, L, L_max, ENTR, LAM, TT, V_max, T1, T2, RPDE into out[0:11] and the degrees into ``deg``, in one
    pass over the set bits of the symmetric bit-packed matrix A (Theiler band already removed).

    Row i of A is also column i (symmetry), so every column statistic is read along rows.
    """
    diag = np.zeros(N + 1, np.int64)  # upper-triangle diagonal line lengths
    vert = np.zeros(N + 1, np.int64)  # vertical (column) line lengths
    white = np.zeros(N + 1, np.int64)  # bounded white vertical line lengths
    last_row = np.full(N, -2, np.int64)  # per diagonal q = j - i: last row with a point on it
    cur = np.zeros(N, np.int64)  # per diagonal: length of the open line
    lo, hi = row_bounds(bits, N)
    t1_num = 0
    t1_den = 0
    t2_num = 0
    t2_den = 0
    for i in range(N):
        prev = -2
        run = 0
        first = -1
        cnt = 0
        first_start = -1
        last_start = -1
        n_start = 0
        for wd in range(lo[i], hi[i]):
            word = bits[i, wd]
            while word != U0:
                j = (wd << 6) + np.int64(cttz(word))
                word &= word - U1
                cnt += 1
                if j == prev + 1:
                    run += 1
                else:
                    if run > 0:
                        vert[run] += 1
                    if prev >= 0 and not (prev < i < j):  # a gap across the Theiler band is no white line
                        white[j - prev - 1] += 1
                    run = 1
                    if j != 0 and j != i + theiler:  # a run starting at the top edge or at the band: no return
                        if first_start < 0:
                            first_start = j
                        last_start = j
                        n_start += 1
                if first < 0:
                    first = j
                prev = j
                if j > i:
                    q = j - i
                    if last_row[q] == i - 1:
                        cur[q] += 1
                    else:
                        if cur[q] > 0:
                            diag[cur[q]] += 1
                        cur[q] = 1
                    last_row[q] = i
        if run > 0:
            vert[run] += 1
        deg[i] = cnt
        if cnt >= 2:
            t1_num += prev - first
            t1_den += cnt - 1
        if n_start >= 2:
            t2_num += last_start - first_start
            t2_den += n_start - 1
    for q in range(N):
        if cur[q] > 0:
            diag[cur[q]] += 1

    n_rec = 0
    for i in range(N):
        n_rec += deg[i]
    # both triangles: every upper-triangle line has its mirror image
    diag2 = 2 * diag
    out[0] = np.nan if n_all == 0 else n_rec / n_all
    det, mean_l, lmax = _line_stats(diag2, l_min, n_rec)
    out[1] = det
    out[2] = mean_l
    out[3] = lmax
    e = _entropy(diag2, l_min)
    if entr_mode == ENTR_LOG_LINES:
        nl = N - l_min + 1
        e = e / math.log(nl) if nl > 1 else 0.0
    out[4] = e
    lam, mean_v, vmax = _line_stats(vert, v_min, n_rec)
    out[5] = lam
    out[6] = mean_v
    out[7] = vmax
    out[8] = np.nan if t1_den == 0 else t1_num / t1_den
    out[9] = np.nan if t2_den == 0 else t2_num / t2_den
    n_white = 0
    t_max = 0
    for t in range(N + 1):
        if white[t] > 0:
            n_white += white[t]
            t_max = t
    if n_white == 0:
        out[10] = np.nan
    else:
        h = _entropy(white, 1)
        scale = t_max if rpde_mode == RPDE_T_MAX else N - 2
        out[10] = h / math.log(scale) if scale > 1 else 0.0


@nb.njit(cache=True)
def network_measures(deg, tri, trans_mode, out):
    """CLS and TRANS into out[11:13] from the degrees and (A³)_ii."""
    N = deg.shape[0]
    cls_sum = 0.0
    cls_n = 0
    triples = 0
    sq = 0
    tri_sum = 0
    for i in range(N):
        k = deg[i]
        triples += k * (k - 1)
        sq += k * k
        tri_sum += tri[i]
        if k >= 2:
            cls_sum += tri[i] / (k * (k - 1))
            cls_n += 1
    out[11] = np.nan if cls_n == 0 else cls_sum / cls_n
    den = triples if trans_mode == TRANS_TRIPLES else sq
    out[12] = np.nan if den == 0 else tri_sum / den


@nb.njit(cache=True)
def quantify(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, trans_mode, out):
    """All 13 values of a symmetric bit-packed matrix A (Theiler band already removed) into out[0:13]."""
    deg = np.zeros(N, np.int64)
    line_measures(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, out, deg)
    network_measures(deg, triangles(bits, N, 1), trans_mode, out)


@nb.njit(cache=True)
def n_pairs(N, theiler):
    """N_all = N^2 - N - 2((w-1)N - sum_{q<w} q): ordered pairs (i, j) with |i - j| >= w (SPEC §8)."""
    if theiler >= N:
        return 0
    s = 0
    for q in range(theiler):
        s += q
    return N * N - N - 2 * ((theiler - 1) * N - s)


@nb.njit(cache=True)
def threshold_rank(n_all, rate):
    """(k, upper-triangle rank): k = round(RR N_all) half away from zero, clipped to [1, N_all]; rank=ceil(k/2).

    The k-th smallest of the ordered-pair multiset (each distance twice) is the ceil(k/2)-th smallest of the
    upper-triangle distances, whatever the ties.
    """
    k = int(math.floor(rate * n_all + 0.5))
    if k < 1:
        k = 1
    if k > n_all:
        k = n_all
    return k, (k + 1) // 2


THRESHOLD_RATE = 0  # ε from the fixed recurrence rate (SPEC §8)
THRESHOLD_EPSILON = 1  # ε given, in the units of the series
THRESHOLD_EPSILON_STD = 2  # ε given as a fraction of the window's standard deviation (ddof 0)


@nb.njit(cache=True, nogil=True)
def window_rqa(series, tau, m, norm, threshold_mode, threshold, theiler, l_min, v_min, entr_mode, rpde_mode,
               trans_mode, measures, n_chunks, out):
    """Threshold + matrix + quantifiers for one window; NaN everywhere for a window with a NaN.

    ``threshold`` is the recurrence rate (``THRESHOLD_RATE``) or ε (``THRESHOLD_EPSILON``, or a fraction of
    the series' standard deviation with ``THRESHOLD_EPSILON_STD``). ``measures``: ``MEASURES_ALL`` or
    ``MEASURES_LINES`` (CLS and TRANS left NaN). ``n_chunks`` > 1 runs the distance and network passes on that
    many threads (never from inside another parallel region)."""
    for t in range(series.shape[0]):
        if not np.isfinite(series[t]):
            out[:] = np.nan
            return
    N = series.shape[0] - (m - 1) * tau
    n_all = n_pairs(N, theiler) if N > 0 else 0
    if n_all == 0:
        out[:] = np.nan
        return
    x = padded_embedding(series, tau, m)
    W = x.shape[1] >> 6
    bits = np.zeros((N, W), np.uint64)
    if threshold_mode == THRESHOLD_RATE:
        _, rank = threshold_rank(n_all, threshold)
        eps, _ = threshold_and_pack(x, N, theiler, norm, rank, bits, n_chunks)
    else:
        eps = threshold * np.std(series) if threshold_mode == THRESHOLD_EPSILON_STD else threshold
        pack_leq(x, N, theiler, norm, eps, bits, n_chunks)
    mirror_upper(bits, N)
    deg = np.zeros(N, np.int64)
    line_measures(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, out, deg)
    if measures == MEASURES_ALL:
        network_measures(deg, trajectory_triangles(x, N, theiler, norm, eps, bits, n_chunks), trans_mode, out)
    else:
        out[11] = np.nan
        out[12] = np.nan
    out[13] = eps
