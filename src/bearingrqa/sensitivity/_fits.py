"""Numba kernel (private): the quadratic fits of :func:`bearingrqa.sensitivity.fits.quadratic_fits`, row by row.

The same floating-point operations in the same order as the closed-form numpy formulation it replaces (kept in
the tests as the reference): every elementwise expression is written as numpy evaluates it, and each sum over a
row's points is numpy's ``add.reduce`` over a contiguous last axis, its pairwise sum of the row
(:func:`_numpy_row_sum`: sequential from 0 below 8 points, eight running sums up to 128, halves above). So the
coefficients are the same bits, without the temporaries of the vectorised form: a permutation or bootstrap null
of millions of fits runs ~9x faster.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_PW_BLOCK = 128  # numpy's PW_BLOCKSIZE


@njit(cache=True, inline="always")
def _pairwise_block(a, lo, n):
    """numpy's ``pairwise_sum`` of a[lo:lo + n] for n <= 128 (numpy/_core/src/umath/loops_utils.h.src)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0 = a[lo]
    r1 = a[lo + 1]
    r2 = a[lo + 2]
    r3 = a[lo + 3]
    r4 = a[lo + 4]
    r5 = a[lo + 5]
    r6 = a[lo + 6]
    r7 = a[lo + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def _pairwise(a, lo, n):
    """numpy's ``pairwise_sum`` of a[lo:lo + n]: blocks of at most 128, and above that the sum of the two halves
    (the first a multiple of 8), evaluated with an explicit stack (a recursive function does not load from numba's
    cache)."""
    if n <= _PW_BLOCK:
        return _pairwise_block(a, lo, n)
    f_lo = np.empty(64, np.int64)     # frames: a range, whether its left half is done, and that half's sum
    f_n = np.empty(64, np.int64)
    f_left_done = np.zeros(64, np.bool_)
    f_left = np.empty(64)
    top = 0
    f_lo[0] = lo
    f_n[0] = n
    f_left_done[0] = False
    value = 0.0
    have = False                      # a finished child's sum in ``value``
    while top >= 0:
        if have:
            if not f_left_done[top]:
                f_left[top] = value
                f_left_done[top] = True
                have = False
                n2 = f_n[top] // 2
                n2 -= n2 % 8
                top += 1              # the right half
                f_lo[top] = f_lo[top - 1] + n2
                f_n[top] = f_n[top - 1] - n2
                f_left_done[top] = False
            else:
                value = f_left[top] + value
                top -= 1
            continue
        m = f_n[top]
        if m <= _PW_BLOCK:
            value = _pairwise_block(a, f_lo[top], m)
            have = True
            top -= 1
            continue
        n2 = m // 2
        n2 -= n2 % 8
        top += 1                      # the left half
        f_lo[top] = f_lo[top - 1]
        f_n[top] = n2
        f_left_done[top] = False
    return value


@njit(cache=True, inline="always")
def _numpy_row_sum(a):
    """``a.sum()`` of a 1-D contiguous row as numpy's reduction computes it: the pairwise sum of the row."""
    return _pairwise(a, 0, a.shape[0])


@njit(cache=True)
def fit_rows(x, y, min_distinct):
    """Coefficients (c0, c1, c2) of the least-squares quadratic through the finite (x, y) pairs of each row of the
    (rows, n) arrays; NaN where fewer than ``min_distinct`` distinct finite x remain or the system is singular."""
    rows, n = x.shape
    out = np.empty((rows, 3))
    terms = np.empty((8, n))
    xs = np.empty(n)
    for r in range(rows):
        lo = np.inf
        hi = -np.inf
        m = 0
        for k in range(n):
            if np.isfinite(x[r, k]) and np.isfinite(y[r, k]):
                v = x[r, k]
                lo = min(lo, v)
                hi = max(hi, v)
                p = m                       # insertion into the sorted finite x
                while p > 0 and xs[p - 1] > v:
                    xs[p] = xs[p - 1]
                    p -= 1
                xs[p] = v
                m += 1
        centre = 0.5 * (lo + hi) if np.isfinite(lo) else 0.0
        half = 0.5 * (hi - lo) if np.isfinite(lo) and hi > lo else 1.0
        for k in range(n):
            ok = np.isfinite(x[r, k]) and np.isfinite(y[r, k])
            t = (x[r, k] - centre) / half if ok else 0.0
            w = 1.0 if ok else 0.0
            yw = y[r, k] if ok else 0.0
            t2 = t * t
            terms[0, k] = w
            terms[1, k] = w * t
            terms[2, k] = w * t2
            terms[3, k] = w * t2 * t
            terms[4, k] = w * t2 * t2
            terms[5, k] = yw
            terms[6, k] = yw * t
            terms[7, k] = yw * t2
        s0 = _numpy_row_sum(terms[0])
        s1 = _numpy_row_sum(terms[1])
        s2 = _numpy_row_sum(terms[2])
        s3 = _numpy_row_sum(terms[3])
        s4 = _numpy_row_sum(terms[4])
        b0 = _numpy_row_sum(terms[5])
        b1 = _numpy_row_sum(terms[6])
        b2 = _numpy_row_sum(terms[7])
        a00, a01, a02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
        a11, a12, a22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
        det = s0 * a00 + s1 * a01 + s2 * a02
        distinct = 1 if m > 0 else 0
        for k in range(1, m):
            if xs[k] > xs[k - 1]:
                distinct += 1
        if distinct < min_distinct or not det > 0:
            out[r, 0] = np.nan
            out[r, 1] = np.nan
            out[r, 2] = np.nan
            continue
        k0 = (a00 * b0 + a01 * b1 + a02 * b2) / det
        k1 = (a01 * b0 + a11 * b1 + a12 * b2) / det
        k2 = (a02 * b0 + a12 * b1 + a22 * b2) / det
        c = centre
        h = half
        out[r, 0] = k0 - k1 * c / h + k2 * c * c / (h * h)
        out[r, 1] = k1 / h - 2.0 * k2 * c / (h * h)
        out[r, 2] = k2 / (h * h)
    return out
