"""Numba kernels behind :mod:`bearingrqa.rqa.recurrence` and :mod:`bearingrqa.rqa.quantifiers` (private).

Layout: the embedded trajectory is ``x[k, j]`` (coordinate k of state j), padded with +inf to a whole number
of 64-column words, so that every distance to a padding column is +inf and never a recurrence. The
recurrence matrix lives as bit-packed rows: ``bits[i, j >> 6] >> (j & 63) & 1`` is ``A_ij``.

The kernels release the GIL; :mod:`bearingrqa.rqa._engine` composes them into a window and runs the row
kernels (``chunk`` of ``n_chunks`` interleaved rows) on threads.

No kernel uses ``fastmath``: distances, comparisons and sums are evaluated in a fixed order, so that a plain
numpy oracle that accumulates in the same order reproduces them bit for bit (``_simd``).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from bearingrqa.rqa._network import row_bounds, triangles
from bearingrqa.rqa._simd import (
    NORM_EUCLIDEAN,
    NORM_MAX,
    TILE,
    U0,
    U1,
    accumulator_distance,
    column_mask,
    cttz,
    leq_mask,
    pair_distance,
    popcount,
    row_distances,
)

__all__ = ["NORM_EUCLIDEAN", "NORM_MAX"]  # re-exported: the norm codes of the kernels

ENTR_LOG_LINES = 0
ENTR_NONE = 1
RPDE_T_MAX = 0
RPDE_N = 1
TRANS_TRIPLES = 0
TRANS_A2 = 1
MEASURES_ALL = 0  # all 13 values
MEASURES_LINES = 1  # the line and recurrence-time measures; CLS and TRANS (the network) are NaN
THRESHOLD_RATE = 0  # ε from the fixed recurrence rate (SPEC §8)
THRESHOLD_EPSILON = 1  # ε given, in the units of the series
THRESHOLD_EPSILON_STD = 2  # ε given as a fraction of the window's standard deviation (ddof 0)

N_OUT = 14  # RR, DET, L, L_max, ENTR, LAM, TT, V_max, T1, T2, RPDE, CLS, TRANS, epsilon


# --------------------------------------------------------------------------------------------- embedding


@nb.njit(cache=True, nogil=True)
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


@nb.njit(cache=True, nogil=True)
def upper_distances(x, N, theiler, norm):
    """All distances d_ij, j >= i + theiler, in row-major order (the exact path of small windows)."""
    out = np.empty(n_upper(N, theiler))
    p = 0
    for i in range(N):
        for j in range(i + theiler, N):
            out[p] = pair_distance(x, i, j, norm)
            p += 1
    return out


@nb.njit(cache=True, nogil=True)
def pack_rows(x, N, theiler, norm, t_below, t_inside, bits, chunk, n_chunks, cand_d, cand_i, cand_j, c0, cap):
    """Upper-triangle rows i = chunk, chunk + n_chunks, … (columns j >= i + theiler): bit (i, j) where the
    accumulator is <= t_below; the pairs with t_below < accumulator <= t_inside are candidates, stored (distance,
    i, j) from index c0 on, at most ``cap`` of them. Returns (bits set, candidates seen).

    Interleaved chunks get even shares of the triangle; chunks write disjoint rows (threads may run them)."""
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


@nb.njit(cache=True, nogil=True)
def compact_candidates(cand_d, cand_i, cand_j, n_cand, cap):
    """Move chunk c's ``n_cand[c]`` candidates (stored from c·cap on) to the front; returns how many."""
    k = 0
    for c in range(n_cand.shape[0]):
        for t in range(c * cap, c * cap + n_cand[c]):
            cand_d[k] = cand_d[t]
            cand_i[k] = cand_i[t]
            cand_j[k] = cand_j[t]
            k += 1
    return k


@nb.njit(cache=True, nogil=True)
def set_candidate_bits(cand_d, cand_i, cand_j, k, eps, bits):
    """Set the bits of the first k candidates with d <= eps; returns how many."""
    n_set = 0
    for c in range(k):
        if cand_d[c] <= eps:
            i = cand_i[c]
            j = cand_j[c]
            bits[i, j >> 6] |= U1 << np.uint64(j & 63)
            n_set += 1
    return n_set


@nb.njit(cache=True, nogil=True)
def sample_distances(x, N, theiler, norm, n_sample):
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


@nb.njit(cache=True, nogil=True)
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


@nb.njit(cache=True, nogil=True)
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


@nb.njit(cache=True, nogil=True)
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
    network_measures(deg, triangles(bits, N), trans_mode, out)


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

