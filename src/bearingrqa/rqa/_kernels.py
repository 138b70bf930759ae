"""Numba kernels behind :mod:`bearingrqa.rqa.recurrence` and :mod:`bearingrqa.rqa.quantifiers` (private).

Layout: the embedded trajectory is ``x[k, j]`` (coordinate k of state j), padded with +inf to a whole number
of 64-column words, so that every distance to a padding column is +inf and never a recurrence. The
recurrence matrix lives as bit-packed rows: ``bits[i, j >> 6] >> (j & 63) & 1`` is ``A_ij``.

No kernel uses ``fastmath``: distances, comparisons and sums are evaluated in a fixed order, so that a plain
numpy oracle that accumulates in the same order reproduces them bit for bit.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

NORM_MAX = 0
NORM_EUCLIDEAN = 1

ENTR_LOG_LINES = 0
ENTR_NONE = 1
RPDE_T_MAX = 0
RPDE_N = 1
TRANS_TRIPLES = 0
TRANS_A2 = 1

N_OUT = 14  # RR, DET, L, L_max, ENTR, LAM, TT, V_max, T1, T2, RPDE, CLS, TRANS, epsilon

_U1 = np.uint64(1)
_U0 = np.uint64(0)
_U6 = np.uint64(6)
_U63 = np.uint64(63)
_SAMPLE = 1 << 16  # distances sampled to bracket the threshold


@intrinsic
def _popcount(typingctx, x):
    """LLVM ``ctpop`` on a uint64 (a single POPCNT / VPOPCNTQ instruction)."""
    if x != types.uint64:
        return None

    def codegen(context, builder, signature, args):
        return builder.ctpop(args[0])

    return types.uint64(types.uint64), codegen


@intrinsic
def _cttz(typingctx, x):
    """LLVM ``cttz``: index of the lowest set bit of a non-zero uint64."""
    if x != types.uint64:
        return None

    def codegen(context, builder, signature, args):
        return builder.cttz(args[0], ir.Constant(ir.IntType(1), 0))

    return types.uint64(types.uint64), codegen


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


# --------------------------------------------------------------------------------------------- distances


@nb.njit(cache=True, inline="always")
def _row_mask(base, j0, N):
    """Bits of word ``base // 64`` that lie in the upper triangle beyond the Theiler band (j >= j0) and
    inside the matrix (j < N)."""
    keep = ~_U0
    if base < j0:  # clear columns left of the Theiler band
        keep &= ~((_U1 << np.uint64(j0 - base)) - _U1)
    if base + 64 > N:  # and the padding columns
        keep &= (_U1 << np.uint64(N - base)) - _U1
    return keep


@nb.njit(cache=True, inline="always")
def _row_block(x, i, base, norm, buf):
    """Distances from state i to states base .. base+63 into ``buf`` (coordinates accumulated in order)."""
    m = x.shape[0]
    for b in range(64):
        buf[b] = 0.0
    if norm == NORM_MAX:
        for k in range(m):
            xi = x[k, i]
            for b in range(64):
                t = abs(xi - x[k, base + b])
                if t > buf[b]:
                    buf[b] = t
    else:
        for k in range(m):
            xi = x[k, i]
            for b in range(64):
                t = xi - x[k, base + b]
                buf[b] += t * t
        for b in range(64):
            buf[b] = math.sqrt(buf[b])


@nb.njit(cache=True)
def pair_distance(x, i, j, norm):
    """Distance between states i and j, evaluated exactly as the row kernels do."""
    m = x.shape[0]
    d = 0.0
    if norm == NORM_MAX:
        for k in range(m):
            t = abs(x[k, i] - x[k, j])
            if t > d:
                d = t
    else:
        for k in range(m):
            t = x[k, i] - x[k, j]
            d += t * t
        d = math.sqrt(d)
    return d


@nb.njit(cache=True)
def upper_distances(x, N, theiler, norm):
    """All distances d_ij, j >= i + theiler, in row-major order (the exact, memory-hungry path)."""
    n_up = 0
    for i in range(N):
        if N - i - theiler > 0:
            n_up += N - i - theiler
    out = np.empty(n_up)
    p = 0
    for i in range(N):
        for j in range(i + theiler, N):
            out[p] = pair_distance(x, i, j, norm)
            p += 1
    return out


@nb.njit(cache=True)
def _pack_upper(x, N, theiler, norm, lo, hi, bits, cap, cand_d, cand_i, cand_j):
    """Set bit (i, j), j >= i + theiler, where d_ij < lo; store pairs with lo <= d_ij <= hi as candidates.

    Returns (number of set bits, number of candidates); the candidate count exceeds ``cap`` on overflow
    (the caller then falls back to the exact path).
    """
    W = bits.shape[1]
    buf = np.empty(64)
    n_below = 0
    nc = 0
    for i in range(N):
        j0 = i + theiler
        if j0 >= N:
            break
        for wd in range(j0 >> 6, W):
            base = wd << 6
            _row_block(x, i, base, norm, buf)
            below = _U0
            inside = _U0
            for b in range(64):
                d = buf[b]
                below |= np.uint64(d < lo) << np.uint64(b)
                inside |= np.uint64(d <= hi) << np.uint64(b)
            keep = _row_mask(base, j0, N)
            below &= keep
            inside &= keep & ~below
            bits[i, wd] = below
            n_below += _popcount(below)
            while inside != _U0:
                b = _cttz(inside)
                inside &= inside - _U1
                if nc < cap:
                    cand_d[nc] = buf[b]
                    cand_i[nc] = i
                    cand_j[nc] = base + np.int64(b)
                nc += 1
    return n_below, nc


@nb.njit(cache=True)
def _pack_upper_leq(x, N, theiler, norm, eps, bits):
    """Set bit (i, j), j >= i + theiler, where d_ij <= eps. Returns the number of set bits."""
    W = bits.shape[1]
    buf = np.empty(64)
    n = 0
    for i in range(N):
        j0 = i + theiler
        if j0 >= N:
            break
        for wd in range(j0 >> 6, W):
            base = wd << 6
            _row_block(x, i, base, norm, buf)
            word = _U0
            for b in range(64):
                word |= np.uint64(buf[b] <= eps) << np.uint64(b)
            word &= _row_mask(base, j0, N)
            bits[i, wd] = word
            n += _popcount(word)
    return n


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
def threshold_and_pack(x, N, theiler, norm, rank, bits):
    """Exact fixed-rate threshold and the upper-triangle recurrence bits in (usually) one distance pass.

    ``rank`` is the 1-based rank, among the upper-triangle distances (j >= i + theiler), of the threshold:
    eps = the rank-th smallest of them. A sample of distances brackets eps in [lo, hi]; one pass sets the
    bits with d < lo, counts them and collects the pairs in [lo, hi]; eps is then selected exactly among the
    candidates and their bits with d <= eps are set. If the bracket missed (or overflowed) the exact path
    is taken: all distances, a partition, a second packing pass. The result never depends on the sample.
    Returns (eps, number of upper-triangle bits set).
    """
    n_up = 0
    for i in range(N):
        if N - i - theiler > 0:
            n_up += N - i - theiler
    if n_up > 8 * _SAMPLE:
        smp = np.sort(_sample_distances(x, N, theiler, norm, _SAMPLE))
        p = rank / n_up
        delta = 6.0 * math.sqrt(p * (1.0 - p) / _SAMPLE) + 2.0 / _SAMPLE
        ilo = int(math.floor((p - delta) * _SAMPLE))
        ihi = int(math.ceil((p + delta) * _SAMPLE))
        lo = -1.0 if ilo < 0 else smp[ilo]
        hi = np.inf if ihi >= _SAMPLE else smp[ihi]
        cap = int((min(p + delta, 1.0) - max(p - delta, 0.0)) * n_up * 2.0) + 1024
        cand_d = np.empty(cap)
        cand_i = np.empty(cap, np.int64)
        cand_j = np.empty(cap, np.int64)
        n_below, nc = _pack_upper(x, N, theiler, norm, lo, hi, bits, cap, cand_d, cand_i, cand_j)
        r = rank - n_below
        if nc <= cap and 1 <= r <= nc:
            eps = np.partition(cand_d[:nc], r - 1)[r - 1]
            n_set = n_below
            for c in range(nc):
                if cand_d[c] <= eps:
                    i = cand_i[c]
                    j = cand_j[c]
                    bits[i, j >> 6] |= _U1 << np.uint64(j & 63)
                    n_set += 1
            return eps, n_set
    d = upper_distances(x, N, theiler, norm)
    eps = np.partition(d, rank - 1)[rank - 1]
    return eps, _pack_upper_leq(x, N, theiler, norm, eps, bits)


@nb.njit(cache=True)
def mirror_upper(bits, N):
    """Symmetrise upper-triangle bits in place: A = U | U^T."""
    W = bits.shape[1]
    for i in range(N):
        for wd in range(W):
            word = bits[i, wd]
            while word != _U0:
                b = _cttz(word)
                word &= word - _U1
                j = (wd << 6) + np.int64(b)
                if j > i:
                    bits[j, i >> 6] |= _U1 << np.uint64(i & 63)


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
def quantify(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, trans_mode, out):
    """All quantifiers from the symmetric bit-packed matrix A (Theiler band already removed), one pass.

    Writes RR, DET, L, L_max, ENTR, LAM, TT, V_max, T1, T2, RPDE, CLS, TRANS to out[0:13].
    Row i of A is also column i (symmetry), so every column statistic is read along rows.
    """
    W = bits.shape[1]
    diag = np.zeros(N + 1, np.int64)  # upper-triangle diagonal line lengths
    vert = np.zeros(N + 1, np.int64)  # vertical (column) line lengths
    white = np.zeros(N + 1, np.int64)  # bounded white vertical line lengths
    last_row = np.full(N, -2, np.int64)  # per diagonal q = j - i: last row with a point on it
    cur = np.zeros(N, np.int64)  # per diagonal: length of the open line
    deg = np.zeros(N, np.int64)
    tri = np.zeros(N, np.int64)  # (A^3)_ii
    lo = np.zeros(N, np.int64)
    hi = np.zeros(N, np.int64)
    for i in range(N):
        a = W
        b = -1
        for wd in range(W):
            if bits[i, wd] != _U0:
                if a == W:
                    a = wd
                b = wd
        lo[i] = a
        hi[i] = b + 1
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
            while word != _U0:
                j = (wd << 6) + np.int64(_cttz(word))
                word &= word - _U1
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
                    # (A^2)_ij = |N(i) & N(j)|; (A^3)_ii = sum_j A_ij (A^2)_ij, shared by i and j
                    w0 = max(lo[i], lo[j])
                    w1 = min(hi[i], hi[j])
                    c = _U0
                    for ww in range(w0, w1):
                        c += _popcount(bits[i, ww] & bits[j, ww])
                    tri[i] += np.int64(c)
                    tri[j] += np.int64(c)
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


@nb.njit(cache=True)
def window_rqa(series, tau, m, norm, threshold_mode, threshold, theiler, l_min, v_min, entr_mode, rpde_mode,
               trans_mode, out):
    """Threshold + matrix + all quantifiers for one window; NaN everywhere for a window with a NaN.

    ``threshold`` is the recurrence rate (``THRESHOLD_RATE``) or ε (``THRESHOLD_EPSILON``, or a fraction of
    the series' standard deviation with ``THRESHOLD_EPSILON_STD``)."""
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
        eps, _ = threshold_and_pack(x, N, theiler, norm, rank, bits)
    else:
        eps = threshold * np.std(series) if threshold_mode == THRESHOLD_EPSILON_STD else threshold
        _pack_upper_leq(x, N, theiler, norm, eps, bits)
    mirror_upper(bits, N)
    quantify(bits, N, n_all, theiler, l_min, v_min, entr_mode, rpde_mode, trans_mode, out)
    out[13] = eps


@nb.njit(cache=True, parallel=True)
def windows_rqa(windows, tau, m, norm, threshold_mode, threshold, theiler, l_min, v_min, entr_mode, rpde_mode,
                trans_mode):
    """``window_rqa`` over the rows of ``windows`` (prange: as many threads as numba's current setting)."""
    n_win = windows.shape[0]
    out = np.empty((n_win, N_OUT))
    for w in nb.prange(n_win):
        window_rqa(windows[w], tau, m, norm, threshold_mode, threshold, theiler, l_min, v_min, entr_mode,
                   rpde_mode, trans_mode, out[w])
    return out
