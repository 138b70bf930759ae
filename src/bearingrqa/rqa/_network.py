"""Recurrence-network kernels (private): the closed walks (A³)_ii behind CLS and TRANS.

(A³)_ii = Σ_j A_ij |N(i) ∩ N(j)| is a popcount of row-bitset intersections for every recurrence: in time
order the neighbours of a state are spread over the whole window, so that work grows with RR·N³/64 and the
rows leave the caches. The count does not depend on how the states are numbered, so for a trajectory it is
taken on the recurrence matrix of the states sorted by a key: two states closer than ε differ in their first
coordinate by at most ε (maximum norm) or in the sum of their coordinates by at most √m·ε (Euclidean), so
each row's neighbours lie in one band of columns, which is all the distances that are evaluated and all the
words that are intersected. The band matrix reuses the time-ordered matrix's memory once the line measures
are taken. Where the band covers most of the window (a large ε, as at a 5 % rate in 8 dimensions), the
time-ordered matrix is intersected as it is (``_engine.closed_walks`` chooses; the count is the same).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from bearingrqa.rqa._simd import (
    NORM_MAX,
    TILE,
    U0,
    U1,
    column_mask,
    cttz,
    leq_mask,
    popcount,
    row_distances,
)


@nb.njit(cache=True, nogil=True)
def row_bounds(bits, N):
    """(lo, hi): the first non-zero word of each row and one past its last (lo = W, hi = 0 for an empty row)."""
    W = bits.shape[1]
    lo = np.full(N, W, np.int64)
    hi = np.zeros(N, np.int64)
    for i in range(N):
        for wd in range(W):
            if bits[i, wd] != U0:
                if lo[i] == W:
                    lo[i] = wd
                hi[i] = wd + 1
    return lo, hi


@nb.njit(cache=True, nogil=True)
def triangle_rows(bits, lo, hi, chunk, n_chunks, part):
    """part[p] += |N(p) ∩ N(q)| and part[q] += the same, for every recurrence (p, q), q > p, of the rows
    p = chunk, chunk + n_chunks, … of the symmetric matrix ``bits``.

    Every word outside [lo[q], hi[q]) of row q is zero, so each intersection runs over row p's span alone,
    four neighbours q at a time (one load of row p's word for four popcounts).
    """
    N = bits.shape[0]
    nbr = np.empty(N, np.int64)
    for p in range(chunk, N, n_chunks):
        wp = p >> 6
        k = 0
        for wd in range(max(lo[p], wp), hi[p]):
            word = bits[p, wd]
            if wd == wp:  # only q > p
                word &= (~U0 << np.uint64(p & 63)) << U1
            while word != U0:
                nbr[k] = (wd << 6) + np.int64(cttz(word))
                word &= word - U1
                k += 1
        a = lo[p]
        b = hi[p]
        t = 0
        while t < k:
            q0 = nbr[t]
            q1 = nbr[min(t + 1, k - 1)]  # a short last group repeats its last neighbour, counted once
            q2 = nbr[min(t + 2, k - 1)]
            q3 = nbr[min(t + 3, k - 1)]
            c0 = U0
            c1 = U0
            c2 = U0
            c3 = U0
            for w in range(a, b):
                r = bits[p, w]
                c0 += popcount(r & bits[q0, w])
                c1 += popcount(r & bits[q1, w])
                c2 += popcount(r & bits[q2, w])
                c3 += popcount(r & bits[q3, w])
            for g, c in ((0, c0), (1, c1), (2, c2), (3, c3)):
                if t + g < k:
                    part[nbr[t + g]] += np.int64(c)
                    part[p] += np.int64(c)
            t += 4


@nb.njit(cache=True)
def triangles(bits, N):
    """(A³)_ii of a symmetric bit-packed matrix (any numbering of the states)."""
    lo, hi = row_bounds(bits, N)
    tri = np.zeros(N, np.int64)
    triangle_rows(bits, lo, hi, 0, 1, tri)
    return tri


@nb.njit(cache=True, nogil=True)
def band_rows(xs, order, pos, q_lo, q_hi, theiler, norm, thr, bits, chunk, n_chunks):
    """Rows p = chunk, chunk + n_chunks, … of the recurrence matrix of the sorted states ``xs``: bit (p, q)
    where the accumulator is <= thr, evaluated over the words of the band [q_lo[p], q_hi[p]) and zero
    elsewhere; then the pairs closer than the Theiler window in time are cleared."""
    N = order.shape[0]
    W = bits.shape[1]
    acc = np.empty(TILE)
    for p in range(chunk, N, n_chunks):
        w0 = q_lo[p] >> 6
        w1 = (q_hi[p] + 63) >> 6
        for wd in range(w0):
            bits[p, wd] = U0
        for wd in range(w1, W):
            bits[p, wd] = U0
        for t0 in range(w0 << 6, w1 << 6, TILE):
            t1 = min(t0 + TILE, w1 << 6)
            row_distances(xs, p, t0, t1, acc, norm)
            for off in range(0, t1 - t0, 64):
                base = t0 + off
                bits[p, base >> 6] = leq_mask(acc, off, thr) & column_mask(base, 0, N)
        i = order[p]
        for t in range(max(0, i - theiler + 1), min(N, i + theiler)):
            q = pos[t]
            bits[p, q >> 6] &= ~(U1 << np.uint64(q & 63))


def band_setup(x, N, norm, eps):
    """The sorted order for :func:`band_rows` (numpy): (order, pos, q_lo, q_hi).

    States sorted by a key (``order``, stable; ``pos`` its inverse); row p's neighbours lie in columns
    [q_lo[p], q_hi[p]) of the sorted states. The key is the first coordinate for the maximum
    norm (|Δx_0| <= max|Δx_k| <= ε) and the sum of the coordinates for the Euclidean norm (|Σ_k Δx_k| <=
    √m·|Δx|₂ <= √m·ε, narrower than one coordinate's band when the coordinates are correlated); the band is
    widened by a 1e-9 relative margin for the rounding of the sums.
    """
    m = x.shape[0]
    if norm == NORM_MAX:
        key, half = x[0, :N].copy(), eps
    else:
        key, half = x[:, :N].sum(axis=0), eps * math.sqrt(m)
    order = np.argsort(key, kind="stable")
    pos = np.empty(N, np.int64)
    pos[order] = np.arange(N)
    ks = key[order]
    half = half * (1.0 + 1e-9) + 1e-9 * (float(np.abs(ks).max()) + 1e-300)
    return (order.astype(np.int64), pos, np.searchsorted(ks, ks - half, side="left").astype(np.int64),
            np.searchsorted(ks, ks + half, side="right").astype(np.int64))
