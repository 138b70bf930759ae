"""Recurrence matrix at a fixed recurrence rate (SPEC §8).

Distances: maximum norm (default, as the CRP Toolbox's fixed-rate method) or Euclidean. Theiler window w:
pairs with |i − j| < w are excluded (w = 1: only the main diagonal). The threshold ε is the k-th smallest
distance over the N_all ordered pairs with |i − j| >= w,

    k = round(RR · N_all)   (half away from zero, clipped to 1 … N_all),
    N_all = N² − N − 2((w − 1)N − Σ_{q<w} q).

Ordered pairs list every distance twice (d_ij = d_ji), so the k-th smallest of them is exactly the
⌈k/2⌉-th smallest upper-triangle distance (j >= i + w), whatever the ties; that is what is selected.
R_ij = 1 if d_ij <= ε. Without ties the matrix then holds 2⌈k/2⌉ ∈ {k, k + 1} recurrences outside the
Theiler band: RR within one pair of the target. Ties at ε are all included (RR can then exceed it).

Embedded trajectories are (N, m) arrays, rows = states (``bearingrqa.rqa.embedding.delay_embed``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from bearingrqa.rqa import _kernels as K
from bearingrqa.rqa._engine import fixed_rate_bits, pack_leq

NORMS = {"max": K.NORM_MAX, "euclidean": K.NORM_EUCLIDEAN}


@dataclass(frozen=True)
class RecurrenceSettings:
    """Config section ``recurrence``: ``rate`` (RR), ``norm`` (max | euclidean), ``theiler`` (w >= 1)."""

    rate: float = 0.05
    norm: str = "max"
    theiler: int = 1

    def __post_init__(self):
        _check(self.rate, self.norm, self.theiler)

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> RecurrenceSettings:
        sec = cfg.get("recurrence", cfg)
        return cls(float(sec.get("rate", 0.05)), str(sec.get("norm", "max")), int(sec.get("theiler", 1)))


def _check(rate: float, norm: str, theiler: int) -> None:
    if not 0.0 < rate <= 1.0:
        raise ValueError(f"recurrence rate must be in (0, 1], not {rate}")
    if norm not in NORMS:
        raise ValueError(f"norm must be one of {sorted(NORMS)}, not {norm!r}")
    if int(theiler) != theiler or theiler < 1:
        raise ValueError(f"Theiler window must be an integer >= 1, not {theiler}")


def n_pairs(N: int, theiler: int = 1) -> int:
    """N_all: the number of ordered pairs (i, j) with |i − j| >= w (SPEC §8)."""
    return int(K.n_pairs(int(N), int(theiler)))


def threshold_rank(N: int, rate: float, theiler: int = 1) -> tuple[int, int]:
    """(k, r): k = round(RR N_all) of SPEC §8 and r = ⌈k/2⌉, the rank of ε among upper-triangle distances."""
    k, r = K.threshold_rank(n_pairs(N, theiler), float(rate))
    return int(k), int(r)


def _padded(emb: np.ndarray) -> np.ndarray:
    e = np.asarray(emb, dtype=float)
    if e.ndim == 1:
        e = e[:, None]
    if not np.all(np.isfinite(e)):
        raise ValueError("embedded trajectory contains NaN or inf")
    N, m = e.shape
    x = np.full((m, ((N + 63) >> 6) * 64), np.inf)
    x[:, :N] = e.T
    return x


def distance_matrix(emb: np.ndarray, norm: str = "max") -> np.ndarray:
    """Dense (N, N) distance matrix under ``norm`` (coordinates accumulated in order, as the kernels do)."""
    e = np.asarray(emb, dtype=float)
    if e.ndim == 1:
        e = e[:, None]
    diff = e[:, None, :] - e[None, :, :]
    if norm == "max":
        return np.abs(diff).max(axis=2)
    if norm == "euclidean":
        acc = diff[:, :, 0] ** 2
        for k in range(1, e.shape[1]):
            acc = acc + diff[:, :, k] ** 2
        return np.sqrt(acc)
    raise ValueError(f"norm must be one of {sorted(NORMS)}, not {norm!r}")


def recurrence_bits(emb: np.ndarray, rate: float = 0.05, norm: str = "max",
                    theiler: int = 1, epsilon: float | None = None) -> tuple[np.ndarray, float]:
    """(bits, ε): A = R with the Theiler band removed, bit-packed by rows, and the threshold: the fixed-rate
    one of SPEC §8, or ``epsilon`` when given (R_ij = d_ij <= ε).

    ``bits`` has shape (N, ⌈N/64⌉), dtype uint64; ``A_ij = bits[i, j // 64] >> (j % 64) & 1``.
    """
    _check(rate, norm, theiler)
    x = _padded(emb)
    N = np.asarray(emb).shape[0]
    bits = np.zeros((N, x.shape[1] >> 6), np.uint64)
    n_all = n_pairs(N, theiler)
    if n_all == 0:
        return bits, float("nan")
    if epsilon is not None:
        pack_leq(x, N, int(theiler), NORMS[norm], float(epsilon), bits, 1)
        K.mirror_upper(bits, N)
        return bits, float(epsilon)
    _, rank = threshold_rank(N, rate, theiler)
    eps, _ = fixed_rate_bits(x, N, int(theiler), NORMS[norm], rank, bits, 1)
    K.mirror_upper(bits, N)
    return bits, float(eps)


def fixed_rate_threshold(emb: np.ndarray, rate: float = 0.05, norm: str = "max", theiler: int = 1) -> float:
    """ε of SPEC §8 for an embedded trajectory (exact; NaN when no pair lies outside the Theiler band)."""
    return recurrence_bits(emb, rate, norm, theiler)[1]


def recurrence_matrix(emb: np.ndarray, epsilon: float | None = None, *, rate: float | None = None,
                      norm: str = "max") -> np.ndarray:
    """Dense boolean R_ij = (d_ij <= ε), line of identity included; ε given, or from ``rate`` (w = 1)."""
    if (epsilon is None) == (rate is None):
        raise ValueError("give exactly one of epsilon and rate")
    if epsilon is None:
        epsilon = fixed_rate_threshold(emb, rate, norm, 1)
    return distance_matrix(emb, norm) <= epsilon


def theiler_mask(N: int, theiler: int = 1) -> np.ndarray:
    """Boolean (N, N) mask of the pairs kept, |i − j| >= w."""
    idx = np.arange(N)
    return np.abs(idx[:, None] - idx[None, :]) >= theiler


def pack_rows(matrix: np.ndarray) -> np.ndarray:
    """Bit-pack a boolean (N, N) matrix by rows into (N, ⌈N/64⌉) uint64, bit j % 64 of word j // 64."""
    mat = np.asarray(matrix, dtype=bool)
    N = mat.shape[0]
    W = (N + 63) >> 6
    padded = np.zeros((N, W * 64), dtype=bool)
    padded[:, : mat.shape[1]] = mat
    return np.packbits(padded, axis=1, bitorder="little").view("<u8").reshape(N, W).astype(np.uint64)


def unpack_rows(bits: np.ndarray, N: int) -> np.ndarray:
    """Inverse of :func:`pack_rows`: boolean (N, N)."""
    b = np.ascontiguousarray(bits, dtype="<u8").view(np.uint8)
    return np.unpackbits(b, axis=1, bitorder="little")[:, :N].astype(bool)
