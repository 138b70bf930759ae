"""Quadratic fits of a quantifier over clearance and their hits (SPEC §11): one fit, many fits at once, the
vertex, and whether it lies in the normal clearance class (bounds inclusive). x in µm.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from bearingrqa.sensitivity.settings import MIN_CLEARANCES

#: A quadratic needs three points: fewer clearances overall ⇒ the analysis is skipped, fewer for one
#: bearing ⇒ that bearing is left out of the share (and counted).
#: Vertices within this distance (µm) of a class bound count as inside (the bounds are inclusive).
BOUND_TOLERANCE_UM = 1e-9


def middle_slice(n_clearances: int, middle: int) -> slice:
    """Positions (in the sorted nominal clearances) of the middle ``middle``: as many dropped at each end;
    an odd surplus drops one more at the top. Fewer clearances than ``middle`` ⇒ all of them."""
    k = min(middle, n_clearances)
    start = (n_clearances - k) // 2
    return slice(start, start + k)


def skip_reason(n_clearances: int) -> str | None:
    """None if a quadratic can be fitted, else why the analysis is skipped."""
    if n_clearances < MIN_CLEARANCES:
        return (f"skipped: needs ≥ {MIN_CLEARANCES} clearances for a quadratic fit, the data have "
                f"{n_clearances}")
    return None


def quadratic_fit(x: Sequence[float], y: Sequence[float]) -> np.ndarray:
    """Least-squares quadratic y ≈ c0 + c1 x + c2 x² through the finite (x, y) pairs; returns (c0, c1, c2).

    NaN coefficients if fewer than three distinct finite x remain. Fitted on a scaled domain
    (``numpy.polynomial.Polynomial.fit``) and converted back to x in its own units.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if np.unique(x[ok]).size < MIN_CLEARANCES:
        return np.full(3, np.nan)
    coef = np.polynomial.Polynomial.fit(x[ok], y[ok], 2).convert().coef
    out = np.zeros(3)
    out[: coef.size] = coef
    return out


def vertex(coef: Sequence[float]) -> float:
    """x of the parabola's extremum, −c1 / (2 c2); NaN for a straight line or missing fit."""
    c0, c1, c2 = (float(c) for c in coef)
    if not np.isfinite(c2) or c2 == 0.0:
        return float("nan")
    return -c1 / (2.0 * c2)


def is_hit(coef: Sequence[float], normal_range_um: tuple[float, float]) -> bool:
    """Upward parabola (c2 > 0) whose vertex lies in [low, high] (inclusive)."""
    return bool(hit_mask(np.asarray(coef, dtype=float), normal_range_um))


def quadratic_fits(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """:func:`quadratic_fit` of every row at once: x and y broadcast to (..., n points); returns (..., 3)
    coefficients (c0, c1, c2), x in its own units, NaN where fewer than three distinct finite x remain.

    Closed-form normal equations (Cramer's rule) on x centred and scaled to [−1, 1] per row, row by row in a numba
    kernel (:mod:`bearingrqa.sensitivity._fits`), so a permutation or bootstrap null of millions of 4- and 6-point
    fits needs no Python loop and no temporaries.
    """
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    n = x.shape[-1] if x.ndim else 0
    if n == 0:
        return np.full((*x.shape[:-1], 3), np.nan)
    from bearingrqa.sensitivity._fits import fit_rows  # numba (~0.4 s): here, for the jobs that only read fits

    coef = fit_rows(np.ascontiguousarray(x).reshape(-1, n), np.ascontiguousarray(y).reshape(-1, n), MIN_CLEARANCES)
    return coef.reshape(*x.shape[:-1], 3)


def hit_mask(coef: np.ndarray, normal_range_um: tuple[float, float]) -> np.ndarray:
    """:func:`is_hit` of every row of (..., 3) coefficients: c2 > 0 and vertex −c1 / (2 c2) in [low, high]
    (inclusive, ± BOUND_TOLERANCE_UM); False where not fitted."""
    c1, c2 = coef[..., 1], coef[..., 2]
    low, high = normal_range_um
    up = np.isfinite(c2) & (c2 > 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        vert = np.where(up, -c1 / (2.0 * np.where(up, c2, 1.0)), np.nan)
    return up & (vert >= low - BOUND_TOLERANCE_UM) & (vert <= high + BOUND_TOLERANCE_UM)
