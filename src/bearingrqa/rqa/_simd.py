"""Low-level numba primitives of the RQA kernels (private): bit intrinsics and the distance tile.

Distances are evaluated tile by tile, from one state to a run of up to ``TILE`` consecutive states, in loops
that LLVM vectorises; the Euclidean norm is compared as its square (``accumulator_threshold`` gives the
squared threshold that selects exactly the pairs with ``sqrt(d²) <= ε`` as a correctly rounded sqrt would),
so no square root is taken per pair. Coordinates are accumulated in order k = 0, 1, …, m − 1 and no kernel
uses ``fastmath``: a plain numpy oracle that accumulates in the same order reproduces every distance bit for
bit, and the distance from i to j equals the one from j to i.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from bearingrqa._bits import U0, U1, cttz, popcount  # noqa: F401  (the kernels' bit primitives, re-exported)

NORM_MAX = 0
NORM_EUCLIDEAN = 1
TILE = 512  # columns per distance tile: 4 KiB of accumulators, in L1

@intrinsic
def leq_mask(typingctx, acc, offset, threshold):
    """uint64 whose bit b is ``acc[offset + b] <= threshold``, b = 0 … 63 (vector compares + movemask).

    The caller guarantees ``offset + 64 <= acc.size``; a NaN compares false.
    """
    if not (isinstance(acc, types.Array) and acc.dtype == types.float64 and isinstance(offset, types.Integer)
            and threshold == types.float64):
        return None

    def codegen(context, builder, signature, args):
        arr = context.make_array(signature.args[0])(context, builder, args[0])
        vec = ir.VectorType(ir.DoubleType(), 64)
        ptr = builder.bitcast(builder.gep(arr.data, [args[1]]), vec.as_pointer())
        values = builder.load(ptr, align=8)
        one = builder.insert_element(ir.Constant(vec, ir.Undefined), args[2], ir.Constant(ir.IntType(32), 0))
        splat = builder.shuffle_vector(one, ir.Constant(vec, ir.Undefined),
                                       ir.Constant(ir.VectorType(ir.IntType(32), 64), [0] * 64))
        return builder.bitcast(builder.fcmp_ordered("<=", values, splat), ir.IntType(64))

    return types.uint64(acc, offset, threshold), codegen


@nb.njit(cache=True, inline="always")
def column_mask(base, j0, N):
    """Bits of the word of columns base … base + 63 with j >= j0 and j < N."""
    keep = ~U0
    if base < j0:
        keep &= ~((U1 << np.uint64(j0 - base)) - U1)
    if base + 64 > N:
        keep &= (U1 << np.uint64(N - base)) - U1
    return keep


@nb.njit(cache=True)
def accumulator_threshold(eps, norm):
    """The threshold on the tile accumulator equivalent to ``d <= eps``: eps itself for the maximum norm,
    for the Euclidean norm the largest s with sqrt(s) <= eps (exact, correctly rounded sqrt)."""
    if norm == NORM_MAX or not (eps > 0.0) or eps == np.inf:
        return eps
    s = eps * eps
    while s > 0.0 and math.sqrt(s) > eps:
        s = np.nextafter(s, -np.inf)
    while math.sqrt(np.nextafter(s, np.inf)) <= eps:
        s = np.nextafter(s, np.inf)
    return s


@nb.njit(cache=True, inline="always")
def accumulator_distance(a, norm):
    """The distance from a tile accumulator (its square root for the Euclidean norm)."""
    return a if norm == NORM_MAX else math.sqrt(a)


@nb.njit(cache=True, inline="always")
def row_distances(x, i, c0, c1, acc, norm):
    """acc[j − c0] = the accumulator of the distance from state i to state j, c0 <= j < c1 <= c0 + TILE:
    max |x_k,i − x_k,j| (maximum norm) or Σ_k (x_k,i − x_k,j)² (Euclidean), k in order.

    Coordinates are taken three at a time in fused loops; a padding column (+inf) gives +inf.
    """
    m = x.shape[0]
    k = 0
    if m >= 3:  # the first three coordinates write the accumulator
        a = x[0, i]
        b = x[1, i]
        c = x[2, i]
        if norm == NORM_MAX:
            for j in range(c0, c1):
                acc[j - c0] = max(max(abs(a - x[0, j]), abs(b - x[1, j])), abs(c - x[2, j]))
        else:
            for j in range(c0, c1):
                t = a - x[0, j]
                u = b - x[1, j]
                v = c - x[2, j]
                acc[j - c0] = t * t + u * u + v * v
        k = 3
    else:
        for j in range(c0, c1):
            acc[j - c0] = 0.0
    while k < m:  # the rest add to it, up to three at a time
        g = min(3, m - k)
        a = x[k, i]
        if g == 3:
            b = x[k + 1, i]
            c = x[k + 2, i]
            if norm == NORM_MAX:
                for j in range(c0, c1):
                    acc[j - c0] = max(max(max(acc[j - c0], abs(a - x[k, j])), abs(b - x[k + 1, j])),
                                      abs(c - x[k + 2, j]))
            else:
                for j in range(c0, c1):
                    t = a - x[k, j]
                    u = b - x[k + 1, j]
                    v = c - x[k + 2, j]
                    acc[j - c0] = acc[j - c0] + t * t + u * u + v * v
        elif g == 2:
            b = x[k + 1, i]
            if norm == NORM_MAX:
                for j in range(c0, c1):
                    acc[j - c0] = max(max(acc[j - c0], abs(a - x[k, j])), abs(b - x[k + 1, j]))
            else:
                for j in range(c0, c1):
                    t = a - x[k, j]
                    u = b - x[k + 1, j]
                    acc[j - c0] = acc[j - c0] + t * t + u * u
        else:
            if norm == NORM_MAX:
                for j in range(c0, c1):
                    acc[j - c0] = max(acc[j - c0], abs(a - x[k, j]))
            else:
                for j in range(c0, c1):
                    t = a - x[k, j]
                    acc[j - c0] = acc[j - c0] + t * t
        k += g
    return acc


@nb.njit(cache=True)
def pair_distance(x, i, j, norm):
    """Distance between states i and j, evaluated exactly as the tile does (then its square root)."""
    m = x.shape[0]
    d = 0.0
    if norm == NORM_MAX:
        for k in range(m):
            d = max(d, abs(x[k, i] - x[k, j]))
        return d
    for k in range(m):
        t = x[k, i] - x[k, j]
        d = d + t * t
    return math.sqrt(d)
