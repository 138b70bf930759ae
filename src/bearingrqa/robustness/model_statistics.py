"""The three statistics behind the model page's verdicts (thesis §7.2, §7.4.2; docs/report.md) and their chance
levels by permutation along the clearance axis (SPEC §13).

* **Quiet band**: per speed, the spread (max − min) of the Poincaré points of ÿ (m/s²); ratio = median spread over
  RIC ≥ 30 µm / median over 5 µm ≤ RIC < 30 µm. Statistic: the share of speeds with ratio ≥ 2; the study's
  reading holds when that share exceeds one half ("at most speeds").
* **Step near 30 µm**: per speed, a least-squares single step (two constant levels) fitted to the spread over
  RIC ≥ 5 µm, placed midway between the last RIC of the lower level and the first of the upper one. Statistic:
  the share of speeds with the step within 30 ± 5 µm; holds above one half.
* **Quantifier minima near 30 µm**: per (quantifier, speed), the RIC of the minimum of the window mean over
  RIC ≥ 10 µm (needs ≥ 3 finite clearances). Statistic: the share of pairs within 30 ± 5 µm; holds at ≥ 1/3.

Null: the values a statistic reads are permuted along the clearance axis, one permutation per speed (the
quantifiers of a speed share it, so their correlation is kept), B times from one seeded generator;
``p = (1 + #{null ≥ observed}) / (B + 1)`` and the chance of meeting the criterion = share of null draws that do.
Arrays have the clearance on their last axis; RIC in µm.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.robustness.nulls import NullSummary, summarise_null

STUDY_BREAK_UM = 30.0        # the study's bifurcation clearance


BAND_LOW_UM = 5.0            # spreads below this RIC are left out (the fluctuating small-clearance range)


TOL_UM = 5.0                 # "near 30 µm" = within 30 ± 5 µm


QUIET_RATIO = 2.0            # spread above 30 µm at least twice the spread below


MIN_FROM_UM = 10.0           # minima searched over RIC ≥ 10 µm


MINIMA_SHARE = 1.0 / 3.0     # "some quantifiers": at least a third of the (quantifier, speed) pairs


MIN_POINTS = 3               # clearances needed for a step or a minimum


#: verdict key → (statistic, criterion in words)
MODEL_STATISTICS = {
    "model_quiet_band": ("share of speeds with spread ratio ≥ 2",
                         "median spread for RIC ≥ 30 µm at least twice the median for 5 µm ≤ RIC < 30 µm, at "
                         "more than half of the speeds"),
    "model_step_30um": ("share of speeds with the single-step fit within 30 ± 5 µm",
                        "least-squares single-step fit of the spread over RIC ≥ 5 µm within 30 ± 5 µm, at more "
                        "than half of the speeds"),
    "model_minima_30um": ("share of (quantifier, speed) pairs with the minimum within 30 ± 5 µm",
                          "at least a third of the (quantifier, speed) pairs have their window-mean minimum over "
                          "RIC ≥ 10 µm within 30 ± 5 µm"),
}


def poincare_spread(poincare: np.ndarray) -> np.ndarray:
    """Spread max − min over the last axis (revolutions) of Poincaré points, ignoring NaN (NaN if none)."""
    p = np.asarray(poincare, dtype=float)
    ok = np.isfinite(p)
    hi = np.where(ok, p, -np.inf).max(axis=-1)
    lo = np.where(ok, p, np.inf).min(axis=-1)
    return np.where(ok.any(axis=-1), hi - lo, np.nan)


def _median_masked(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Median over the last axis of the entries where ``mask`` (1-D over that axis) holds; NaN if none."""
    if not mask.any():
        return np.full(values.shape[:-1], np.nan)
    return np.median(values[..., mask], axis=-1)


def quiet_band_ratio(ric_um: np.ndarray, spread: np.ndarray) -> np.ndarray:
    """Median spread over RIC ≥ 30 µm / median over 5 ≤ RIC < 30 µm, per row (inf when only the lower is 0)."""
    ric_um = np.asarray(ric_um, dtype=float)
    low = _median_masked(spread, (ric_um >= BAND_LOW_UM) & (ric_um < STUDY_BREAK_UM))
    high = _median_masked(spread, ric_um >= STUDY_BREAK_UM)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(low > 0, high / np.where(low > 0, low, 1.0), np.where(high > 0, np.inf, np.nan))


def step_location(ric_um: np.ndarray, spread: np.ndarray) -> np.ndarray:
    """RIC (µm) of the least-squares single step in the spread over RIC ≥ 5 µm, per row; NaN with < 3 points.

    The step between positions k−1 and k minimises SSE_k = Σ s² − S_k²/k − (S − S_k)²/(n − k) (S_k: sum of the
    first k values), computed from cumulative sums for every row and split at once; ties: the first split.
    """
    ric_um = np.asarray(ric_um, dtype=float)
    keep = ric_um >= BAND_LOW_UM
    r = ric_um[keep]
    s = np.asarray(spread, dtype=float)[..., keep]
    if r.size < MIN_POINTS:
        return np.full(s.shape[:-1], np.nan)
    s = s - s.mean(axis=-1, keepdims=True)
    n = r.size
    k = np.arange(1, n)
    head = np.cumsum(s, axis=-1)[..., :-1]
    total = s.sum(axis=-1, keepdims=True)
    sse = (s * s).sum(axis=-1, keepdims=True) - head**2 / k - (total - head) ** 2 / (n - k)
    best = np.argmin(sse, axis=-1)
    out = 0.5 * (r[best] + r[best + 1])
    return np.where(np.isfinite(s).all(axis=-1), out, np.nan)


def minimum_location(ric_um: np.ndarray, means: np.ndarray) -> np.ndarray:
    """RIC (µm) of the minimum over RIC ≥ 10 µm of each row of window means; NaN with < 3 finite clearances."""
    ric_um = np.asarray(ric_um, dtype=float)
    keep = ric_um >= MIN_FROM_UM
    v = np.asarray(means, dtype=float)[..., keep]
    if not keep.any():
        return np.full(v.shape[:-1], np.nan)
    ok = np.isfinite(v)
    at = ric_um[keep][np.where(ok, v, np.inf).argmin(axis=-1)]
    return np.where(ok.sum(axis=-1) >= MIN_POINTS, at, np.nan)


def share(hold: np.ndarray, valid: np.ndarray, axes: tuple[int, ...] | None = None) -> np.ndarray:
    """Share of ``valid`` entries where ``hold``, over ``axes`` (all by default); NaN with none valid."""
    n = valid.sum(axis=axes)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, (hold & valid).sum(axis=axes) / np.maximum(n, 1), np.nan)


def model_shares(ric_um: np.ndarray, spread: np.ndarray | None, means: np.ndarray | None) -> dict[str, np.ndarray]:
    """The three statistics of rows ``spread`` (..., speed, ric) and ``means`` (..., quantifier, speed, ric):
    ``{key: share}`` (NaN: not assessable), with the per-speed ratios, steps and per-pair minima."""
    out: dict[str, np.ndarray] = {}
    if spread is not None:
        ratio = quiet_band_ratio(ric_um, spread)
        step = step_location(ric_um, spread)
        out["ratio"], out["step_um"] = ratio, step
        out["model_quiet_band"] = share(ratio >= QUIET_RATIO, ~np.isnan(ratio), (-1,))
        out["model_step_30um"] = share(np.abs(step - STUDY_BREAK_UM) <= TOL_UM, np.isfinite(step), (-1,))
    if means is not None:
        minimum = minimum_location(ric_um, means)
        out["minimum_um"] = minimum
        out["model_minima_30um"] = share(np.abs(minimum - STUDY_BREAK_UM) <= TOL_UM, np.isfinite(minimum), (-2, -1))
    return out


def criterion_met(key: str, share: np.ndarray) -> np.ndarray:
    """The model verdict's criterion on its statistic (share): > 1/2 of the speeds, or ≥ 1/3 of the pairs."""
    share = np.asarray(share, dtype=float)
    with np.errstate(invalid="ignore"):
        return share >= MINIMA_SHARE - 1e-12 if key == "model_minima_30um" else share > 0.5


def permute_along_ric(values: np.ndarray, columns: np.ndarray, n_perm: int, rng: np.random.Generator,
                      shared_axes: int = 0) -> np.ndarray:
    """``n_perm`` copies of ``values`` (..., ric) with the entries at ``columns`` (bool over ric) permuted along
    the last axis; the ``shared_axes`` axes just before it (the speed is last of the rest) share one
    permutation, e.g. ``shared_axes = 1`` with (quantifier, speed, ric) gives one permutation per speed."""
    v = np.asarray(values, dtype=float)
    idx = np.flatnonzero(columns)
    lead = v.shape[:-1]
    # axes that get their own permutation: all but the `shared_axes` leading ones of the row axes
    own = lead[shared_axes:] if shared_axes else lead
    order = np.argsort(rng.random((n_perm, *own, idx.size)), axis=-1)
    order = order.reshape((n_perm,) + (1,) * shared_axes + own + (idx.size,))
    sub = np.take_along_axis(np.broadcast_to(v[..., idx], (n_perm, *lead, idx.size)),
                             np.broadcast_to(order, (n_perm, *lead, idx.size)), axis=-1)
    out = np.broadcast_to(v, (n_perm, *v.shape)).copy()
    out[..., idx] = sub
    return out


def model_null(ric_um: np.ndarray, spread: np.ndarray | None, means: np.ndarray | None, n_perm: int,
               rng: np.random.Generator) -> dict[str, NullSummary]:
    """Each model statistic against its permutation null (``spread`` (speed, ric), ``means`` (quantifier, speed,
    ric)): the spread's clearances ≥ 5 µm, and the means' ≥ 10 µm, are permuted, one permutation per speed."""
    ric_um = np.asarray(ric_um, dtype=float)
    observed = model_shares(ric_um, spread, means)
    out = {}
    if spread is not None:
        perm = permute_along_ric(spread, ric_um >= BAND_LOW_UM, n_perm, rng)
        null = model_shares(ric_um, perm, None)
        for key in ("model_quiet_band", "model_step_30um"):
            out[key] = summarise_null(float(observed[key]), null[key], criterion_met(key, null[key]))
    if means is not None:
        perm = permute_along_ric(means, ric_um >= MIN_FROM_UM, n_perm, rng, shared_axes=1)
        null = model_shares(ric_um, None, perm)
        key = "model_minima_30um"
        out[key] = summarise_null(float(observed[key]), null[key], criterion_met(key, null[key]))
    return out


#: Quantifiers searched for minima (the twelve of SPEC §9 except RR, which the threshold holds constant).
MINIMA_QUANTIFIERS = ("DET", "L", "L_max", "ENTR", "LAM", "TT", "V_max", "T1", "T2", "RPDE", "CLS", "TRANS")


def model_arrays(bifurcation, model_cube=None) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list[str]]:
    """(RIC µm, spread (speed, ric) of the Poincaré points of ÿ in m/s², window means (quantifier, speed, ric) or
    None, quantifier names) from the bifurcation cube (ric, speed, revolution) and the model RQA cube (ric,
    speed, window); both on the same RIC grid."""
    ric = bifurcation["ric"].values.astype(float)
    ay = bifurcation["poincare_acc_vertical"].transpose("speed", "ric", "revolution").values
    spread = poincare_spread(ay)
    if model_cube is None:
        return ric, spread, None, []
    quants = [q for q in MINIMA_QUANTIFIERS if q in model_cube]
    cube = model_cube.sel(ric=ric, speed=bifurcation["speed"].values)
    means = np.stack([cube[q].mean("window", skipna=True).transpose("speed", "ric").values for q in quants])
    return ric, spread, means, quants
