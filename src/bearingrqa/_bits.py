"""Bit intrinsics shared by the numba kernels (private): LLVM ``ctpop`` and ``cttz`` on uint64 words.

The RQA kernels count and walk bit-packed recurrence rows with them; the model kernel walks the set of balls in
contact (one bit per ball) with ``cttz``.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

U0 = np.uint64(0)
U1 = np.uint64(1)


@intrinsic
def popcount(typingctx, x):
    """LLVM ``ctpop`` on a uint64 (POPCNT; vectorised by LLVM inside loops)."""
    if x != types.uint64:
        return None

    def codegen(context, builder, signature, args):
        return builder.ctpop(args[0])

    return types.uint64(types.uint64), codegen


@intrinsic
def cttz(typingctx, x):
    """LLVM ``cttz``: index of the lowest set bit of a non-zero uint64."""
    if x != types.uint64:
        return None

    def codegen(context, builder, signature, args):
        return builder.cttz(args[0], ir.Constant(ir.IntType(1), 0))

    return types.uint64(types.uint64), codegen
