"""The verdict mechanism of the claims ledger (SPEC §15): criterion kinds, their chance levels and the verdict rule.

Every claim of the study is judged by one of a few *kinds* of criterion, each a statistic of arrays with a stated
tolerance and, where chance alone can meet the criterion, a null distribution of the same statistic:

* ``location`` — the share of curves whose extremum (or largest jump) lies in a stated clearance range; null:
  the values permuted along the clearance axis.
* ``trend`` — the mean signed Spearman ρ of curves against a level axis; null: the levels permuted per curve.
* ``insensitivity`` — the mean coefficient of variation of the level means (how much a curve moves over the
  levels, relative to its size) below a bound; null: the windows permuted across the levels (where a level has
  several windows; a deterministic one-window curve has no sampling chance).
* ``constancy`` — every level mean within a tolerance of a stated value; no permutation chance (a level is not
  changed by reordering), a bootstrap interval over the windows instead.
* ``periodicity`` — the Poincaré spread relative to the series' peak-to-peak range below a bound (a closed
  orbit); null: the same ratio of as many samples taken at random instants of the series.
* ``comparison`` — a ratio of two groups of cases below a bound, or one group below another; null: the cases
  permuted along their axis, or an exact count of orderings.
* ``printed`` — arithmetic on the study's printed numbers against its text, within the printed rounding.

The verdict rule is :func:`bearingrqa.robustness.verdict_of` (its docstring); p-values:
``(1 + #{null at least as extreme}) / (B + 1)``; the verdict reads p (the share of null draws that meet the criterion
is shown beside it, for reference). Every outcome records its statistic in the criterion's own convention, the bound
and the relation (≥, >, ≤, <, ≈), so its *margin* — the signed distance of the statistic from the bound, positive on
the passing side — reads the way it is judged (:func:`margin`). "More than" a share is strict and "at least" is not,
in every kind (``strict``). Where chance alone meets even the most extreme possible outcome with a probability of at
least α (``best_chance``), the claim is *untestable at α*: no data could show it beyond chance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd

from bearingrqa.robustness import (  # noqa: F401 (the verdict vocabulary and nanmean: the chapters read them as K.*)
    CHANCE,
    NOT_ASSESSED,
    NOT_REPRODUCED,
    REPRODUCED,
    VERDICTS,
    nanmean,
    share,
    summarise_null,
    verdict_of,
)

UNTESTABLE = "untestable at α"      # even the best possible outcome is met by chance with probability ≥ α
CIRCULAR = "circular"               # the statistic reads what the virtual rig was given (a configured or printed input)
INCONSISTENT = "printed inconsistency"  # the study's own printed numbers disagree (an arithmetic slip, with its size)
#: Every verdict the ledger writes, in the order it counts them.
LEDGER_VERDICTS = (*VERDICTS, UNTESTABLE, CIRCULAR, INCONSISTENT)
RELATIONS = ("≥", ">", "≤", "<", "≈")
#: The colour of each verdict on the report's pages and figures.
VERDICT_COLOURS = {REPRODUCED: "#1a7f37", NOT_REPRODUCED: "#cf222e", CHANCE: "#9a6700", NOT_ASSESSED: "#6e7781",
                   UNTESTABLE: "#8250df", CIRCULAR: "#0969da", INCONSISTENT: "#bc4c00"}
KINDS = ("location", "trend", "insensitivity", "constancy", "periodicity", "comparison", "printed", "composite",
         "chance entry")


@dataclass
class Outcome:
    """A claim's result: its statistic, whether the criterion holds, the chance level and the verdict."""

    statistic: float = np.nan
    statistic_text: str = ""
    criterion_met: bool | None = None
    absence: bool = False
    null_mean: float = np.nan
    null_low: float = np.nan
    null_high: float = np.nan
    chance_pass: float = np.nan
    p_value: float = np.nan
    n_null: int = 0
    interval: tuple[float, float] | None = None
    interval_what: str = ""
    chance_text: str = ""
    reason: str = ""
    verdict: str = NOT_ASSESSED
    extra: dict = field(default_factory=dict)
    bound: float = np.nan           # the criterion's bound, in the statistic's own convention
    relation: str = ""              # how the statistic must stand to the bound (RELATIONS); "" = no single bound
    tolerance: float = np.nan       # for relation '≈': the allowed |statistic − bound|
    best_chance: float = np.nan     # the chance of the most extreme possible outcome (untestable when ≥ α)
    null_degenerate: bool = False   # every null draw gives the same value
    null_met: np.ndarray | None = field(default=None, repr=False)  # per null draw: criterion met (not saved)

    def as_dict(self) -> dict:
        out = asdict(self)
        out.pop("null_met")
        return out


def meets(statistic: float, relation: str, bound: float, tolerance: float = np.nan) -> bool:
    """Whether ``statistic`` stands to ``bound`` as ``relation`` says (a 1e-12 guard against rounding)."""
    if relation == "≈":
        return bool(abs(statistic - bound) <= tolerance + 1e-12)
    return bool({"≥": statistic >= bound - 1e-12, ">": statistic > bound + 1e-12, "≤": statistic <= bound + 1e-12,
                 "<": statistic < bound - 1e-12}[relation])


def margin_of(value: float, bound: float, relation: str, tolerance: float = np.nan) -> tuple[float, float]:
    """(absolute, relative) signed distance of ``value`` from ``bound``, positive on the passing side of
    ``relation``; the relative one is over |bound| (over the tolerance for '≈'). NaN without a single bound."""
    if not relation or np.isnan(value) or not np.isfinite(bound):
        return np.nan, np.nan
    if relation == "≈":
        m, scale = tolerance - abs(value - bound), tolerance
    else:
        m = value - bound if relation in ("≥", ">") else bound - value
        scale = abs(bound)
    with np.errstate(invalid="ignore", divide="ignore"):
        return float(m), (float(m / scale) if scale > 0 else np.nan)


def margin(out: Outcome) -> tuple[float, float]:
    """The margin of an outcome's statistic to its criterion's bound (:func:`margin_of`)."""
    return margin_of(out.statistic, out.bound, out.relation, out.tolerance)


def bounded(out: Outcome, bound: float, relation: str, tolerance: float = np.nan) -> Outcome:
    """Record the bound and relation of ``out``'s criterion (see :func:`margin`)."""
    out.bound, out.relation, out.tolerance = float(bound), relation, float(tolerance)
    return out


def sliced(out: Outcome, values, held, band: tuple[float, float] | None = None, line: float | None = None,
           what: str = "") -> Outcome:
    """Record the per-slice statistics an outcome aggregates (each curve's, speed's or case's), whether each meets its
    per-slice criterion, and that criterion's range (``band``) or bound (``line``): the claim's evidence figure."""
    v = np.asarray(values, dtype=float).ravel()
    out.extra["slices"] = {"values": [None if np.isnan(x) else float(x) for x in v],
                           "held": [bool(h) for h in np.broadcast_to(np.asarray(held, dtype=bool), np.shape(values)
                                                                      ).ravel()],
                           "band": None if band is None else [float(b) if np.isfinite(b) else None for b in band],
                           "line": None if line is None else float(line), "what": what}
    return out


def not_assessed(reason: str, **extra) -> Outcome:
    return Outcome(reason=reason, verdict=NOT_ASSESSED, extra=extra)


def finish(out: Outcome, alpha: float, bound: float | None = None) -> Outcome:
    """Set the verdict and the chance text of an outcome from its fields."""
    null_exceeds = bound is not None and np.isfinite(out.null_mean) and out.null_mean > bound
    out.verdict = verdict_of(out.criterion_met, out.p_value, alpha, out.absence, null_exceeds)
    if (out.verdict != NOT_ASSESSED and not out.absence and np.isfinite(out.best_chance)
            and out.best_chance >= alpha):
        out.verdict = UNTESTABLE
        out.reason = (f"even the most extreme possible outcome is met by chance with probability "
                      f"{out.best_chance:.3g} ≥ α = {alpha:g}")
    if not out.chance_text:
        out.chance_text = chance_words(out)
    return out


def chance_words(out: Outcome) -> str:
    """The chance level of an outcome in words (null mean and band, share of draws meeting the criterion)."""
    if out.n_null == 0 or not np.isfinite(out.null_mean):
        return "no chance level (see criterion)"
    if out.null_degenerate:
        return (f"no sampling chance: every one of the B = {out.n_null} permutations gives {out.null_mean:.3g} "
                "(reordering the levels cannot change this statistic here); p reads the observed value against "
                "that one value")
    band = f" (95 % band {out.null_low:.3g}–{out.null_high:.3g})" if np.isfinite(out.null_low) else ""
    passed = (f"; criterion met by chance in {100 * out.chance_pass:.1f} % of draws (for reference: the verdict "
              "reads p)" if np.isfinite(out.chance_pass) else "")
    return f"null mean {out.null_mean:.3g}{band}, B = {out.n_null}{passed}"


def with_null(out: Outcome, null: np.ndarray, passed: np.ndarray | None, lower_is_extreme: bool = False,
              best: float | None = None) -> Outcome:
    """Fill the null fields of ``out`` from the null draws of its statistic (p one-sided: draws ≥ observed, or ≤
    observed when ``lower_is_extreme``); ``best``: the most extreme value the statistic can take (a share's 1, a
    correlation's ±1), whose p is the chance of the best possible outcome (``best_chance``)."""
    sign = -1.0 if lower_is_extreme else 1.0
    draws = np.asarray(null, dtype=float).ravel()
    finite = draws[np.isfinite(draws)]
    out.null_degenerate = bool(finite.size > 1 and np.all(finite == finite[0]))
    if best is not None and finite.size:
        out.best_chance = float(summarise_null(sign * best, sign * finite).p_value)
    s = summarise_null(sign * out.statistic, sign * np.asarray(null, dtype=float), passed)
    if passed is not None:
        out.null_met = np.asarray(passed, dtype=bool).ravel()
    out.p_value, out.n_null, out.chance_pass = s.p_value, s.n_null, s.chance_pass
    lo, hi = sorted((sign * s.null_low, sign * s.null_high))
    out.null_mean, out.null_low, out.null_high = sign * s.null_mean, lo, hi
    return out


def permuted(values: np.ndarray, n_perm: int, rng: np.random.Generator, axis: int = -1,
             shared: Sequence[int] = ()) -> np.ndarray:
    """``n_perm`` copies of ``values`` permuted along ``axis``, independently per row of the other axes except
    those in ``shared`` (one permutation for all their entries): (n_perm, *values.shape)."""
    if shared and axis not in (-1, np.ndim(values) - 1):
        raise ValueError("shared axes are only supported when permuting along the last axis")
    v = np.moveaxis(np.asarray(values, dtype=float), axis, -1)
    shape = [1 if k in {a % (v.ndim) for a in shared} else n for k, n in enumerate(v.shape[:-1])]
    order = np.argsort(rng.random((n_perm, *shape, v.shape[-1])), axis=-1)
    order = np.broadcast_to(order, (n_perm, *v.shape))
    out = np.take_along_axis(np.broadcast_to(v, (n_perm, *v.shape)), order, axis=-1)
    return np.moveaxis(out, -1, axis if axis < 0 else axis + 1)


def _ranks(a: np.ndarray) -> np.ndarray:
    """Average ranks along the last axis (ties share their mean rank), NaN kept NaN: scipy.stats.rankdata's, from
    pandas (which every job has imported; scipy.stats costs the jobs that rank ~1 s to import)."""
    a = np.asarray(a, dtype=float)
    rows = pd.DataFrame(a.reshape(-1, a.shape[-1]) if a.size else np.empty((0, a.shape[-1])))
    return rows.rank(axis=1, method="average", na_option="keep").to_numpy(dtype=float).reshape(a.shape)


def spearman(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Spearman ρ of y (..., level) against x (level) per row; NaN where a row has < 3 finite points or no
    spread."""
    y = np.asarray(y, dtype=float)
    x = np.broadcast_to(np.asarray(x, dtype=float), y.shape)
    ok = np.isfinite(y) & np.isfinite(x)
    rx = _ranks(np.where(ok, x, np.nan))
    ry = _ranks(np.where(ok, y, np.nan))
    n = ok.sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mx = np.nansum(np.where(ok, rx, 0.0), -1) / n
        my = np.nansum(np.where(ok, ry, 0.0), -1) / n
        dx = np.where(ok, rx - mx[..., None], 0.0)
        dy = np.where(ok, ry - my[..., None], 0.0)
        rho = (dx * dy).sum(-1) / np.sqrt((dx * dx).sum(-1) * (dy * dy).sum(-1))
    return np.where(n >= 3, rho, np.nan)


def extremum_at(levels: np.ndarray, values: np.ndarray, lowest: bool = True, min_points: int = 3) -> np.ndarray:
    """The level (e.g. RIC, µm) of the minimum (or maximum) of each row of ``values`` (..., level); NaN with
    fewer than ``min_points`` finite values. Ties: the first."""
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v)
    fill = np.inf if lowest else -np.inf
    idx = (np.where(ok, v, fill).argmin if lowest else np.where(ok, v, fill).argmax)(axis=-1)
    return np.where(ok.sum(-1) >= min_points, np.asarray(levels, dtype=float)[idx], np.nan)


def jump_at(levels: np.ndarray, values: np.ndarray, min_points: int = 3) -> np.ndarray:
    """Midpoint (level units) of the largest absolute step between neighbouring levels of each row; NaN with
    fewer than ``min_points`` finite values."""
    levels = np.asarray(levels, dtype=float)
    v = np.asarray(values, dtype=float)
    d = np.abs(np.diff(v, axis=-1))
    idx = np.where(np.isfinite(d), d, -np.inf).argmax(axis=-1)
    mid = 0.5 * (levels[:-1] + levels[1:])
    return np.where(np.isfinite(v).sum(-1) >= min_points, mid[idx], np.nan)


def variation(means: np.ndarray) -> np.ndarray:
    """Coefficient of variation over the last axis (levels): std / |mean| of the finite level means per row; 0
    for a constant row, inf for a zero mean with spread, NaN with < 2 finite levels."""
    m = np.asarray(means, dtype=float)
    ok = np.isfinite(m)
    n = ok.sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mu = np.where(ok, m, 0.0).sum(-1) / n
        sd = np.sqrt(np.where(ok, (m - mu[..., None]) ** 2, 0.0).sum(-1) / n)
        cv = np.where(sd == 0, 0.0, sd / np.abs(mu))
    return np.where(n >= 2, cv, np.nan)


def curve_share(values: np.ndarray, curve_stat, hold, min_share: float, n_perm: int, rng: np.random.Generator,
                alpha: float, describe, shared: Sequence[int] = (), strict: bool = False,
                band: tuple[float, float] | None = None, line: float | None = None, what: str = "") -> Outcome:
    """Share of curves (rows of ``values`` (..., level)) for which ``hold(curve_stat(v))`` is true; criterion: share
    ≥ ``min_share`` (> with ``strict``). Null: the rows permuted along the levels (``shared`` axes alike).
    ``curve_stat`` maps (..., level) to (...) and must accept a leading draw axis; ``describe(stat, share)`` words
    the statistic; ``band`` / ``line``, ``what``: the per-slice criterion and the slices, for the evidence figure."""
    stat = np.asarray(curve_stat(values), dtype=float)
    observed = float(share(hold(stat), ~np.isnan(stat)))  # an infinite ratio is a valid (extreme) statistic
    if not np.isfinite(observed):
        return not_assessed("too few finite values along the levels")
    null_stat = np.asarray(curve_stat(permuted(values, n_perm, rng, shared=shared)), dtype=float)
    null = share(hold(null_stat), ~np.isnan(null_stat), tuple(range(1, null_stat.ndim)))
    crit = (lambda x: x > min_share + 1e-12) if strict else (lambda x: x >= min_share - 1e-12)
    out = Outcome(statistic=observed, criterion_met=bool(crit(observed)), statistic_text=describe(stat, observed))
    bounded(out, min_share, ">" if strict else "≥")
    sliced(out, stat, hold(stat), band=band, line=line, what=what)
    return finish(with_null(out, null, crit(null), best=1.0), alpha)


def location(levels: np.ndarray, values: np.ndarray, low: float, high: float, min_share: float, n_perm: int,
             rng: np.random.Generator, alpha: float, how: str = "min", shared: Sequence[int] = (),
             what: str = "curves", strict: bool = False) -> Outcome:
    """Share of rows of ``values`` (..., level) whose minimum (``how='min'``), maximum (``'max'``) or largest
    jump (``'jump'``) lies in [low, high] (level units); criterion: share ≥ ``min_share`` (> with ``strict``: "more
    than"). Null: each row permuted along the levels (rows of the ``shared`` axes alike), B = ``n_perm``."""
    def stat(v, draws=False):
        at = jump_at(levels, v) if how == "jump" else extremum_at(levels, v, lowest=how == "min")
        hold = (at >= low - 1e-9) & (at <= high + 1e-9)
        return share(hold, np.isfinite(at), tuple(range(1, at.ndim)) if draws else None), at

    observed, at = stat(values)
    if not np.isfinite(observed):
        return not_assessed(f"too few finite values along the levels for a {how} location")
    null, _ = stat(permuted(values, n_perm, rng, shared=shared), draws=True)
    word = {"min": "minimum", "max": "maximum", "jump": "largest jump"}[how]
    found = np.asarray(at)[np.isfinite(at)]
    relation = ">" if strict else "≥"
    out = Outcome(statistic=float(observed), criterion_met=meets(observed, relation, min_share),
                  statistic_text=f"{word} in [{low:g}, {high:g}] for {100 * observed:.0f} % of {found.size} {what} "
                                 f"(at {_listing(found)})")
    bounded(out, min_share, relation)
    sliced(out, at, (at >= low - 1e-9) & (at <= high + 1e-9), band=(low, high), what=f"{what}: the {word}'s level")
    passed = null > min_share + 1e-12 if strict else null >= min_share - 1e-12
    return finish(with_null(out, null, passed, best=1.0), alpha)


def trend(levels: np.ndarray, values: np.ndarray, sign: int, min_rho: float, n_perm: int, rng: np.random.Generator,
          alpha: float, what: str = "curves") -> Outcome:
    """Mean over rows of the Spearman ρ(values (..., level), levels), raw (its own sign); criterion: ρ ≥ ``min_rho``
    for a claimed rise (``sign`` +1), ρ ≤ −``min_rho`` for a claimed fall (−1). Null: levels permuted per row."""
    rho = spearman(levels, values)
    observed = float(nanmean(rho))
    if not np.isfinite(observed):
        return not_assessed("fewer than 3 finite levels per curve for a rank correlation")
    null = nanmean(spearman(levels, permuted(values, n_perm, rng)).reshape(n_perm, -1), axis=1)
    bound, relation = sign * min_rho, "≥" if sign > 0 else "≤"
    claimed = "rise" if sign > 0 else "fall"
    direction = "as claimed" if sign * observed > 0 else ("none" if observed == 0 else "opposite")
    out = Outcome(statistic=observed, criterion_met=meets(observed, relation, bound),
                  statistic_text=f"mean Spearman ρ {observed:+.2f} over {np.isfinite(rho).sum()} {what} (claimed: a "
                                 f"{claimed}, ρ {relation} {bound:+.2f}; direction: {direction})")
    bounded(out, bound, relation)
    sliced(out, rho, sign * rho >= min_rho, line=bound, what=f"{what}: Spearman ρ")
    return finish(with_null(out, null, sign * null >= min_rho, lower_is_extreme=sign < 0, best=float(sign)), alpha)


def insensitivity(values: np.ndarray, bound: float, n_perm: int, rng: np.random.Generator, alpha: float,
                  what: str = "curves") -> Outcome:
    """Mean coefficient of variation of the level means of ``values`` (..., level, window); criterion ≤
    ``bound`` and not beyond chance. Null: the windows of a row permuted across its levels (rows whose levels
    have one window each are deterministic: no null from them)."""
    v = np.asarray(values, dtype=float)
    means = nanmean(v, axis=-1)
    cv = variation(means)
    observed = float(nanmean(cv))
    if not np.isfinite(observed):
        return not_assessed("fewer than 2 levels with values")
    out = Outcome(statistic=observed, criterion_met=bool(observed <= bound), absence=True,
                  statistic_text=f"mean coefficient of variation over the levels {observed:.3f} "
                                 f"({np.isfinite(cv).sum()} {what})")
    bounded(out, bound, "≤")
    sliced(out, cv, cv <= bound, line=bound, what=f"{what}: coefficient of variation")
    replicated = (np.isfinite(v).sum(-1) >= 2).all(-1)
    if replicated.any():
        rows = v[replicated]
        flat = rows.reshape(rows.shape[0], -1)
        perm = permuted(flat, n_perm, rng).reshape(n_perm, *rows.shape)
        null = nanmean(variation(nanmean(perm, axis=-1)), axis=1)
        obs_rep = float(nanmean(cv[replicated]))
        rep = Outcome(statistic=obs_rep)
        with_null(rep, null, null <= bound)
        out.p_value, out.n_null, out.chance_pass = rep.p_value, rep.n_null, rep.chance_pass
        out.null_mean, out.null_low, out.null_high = rep.null_mean, rep.null_low, rep.null_high
        out.null_met, out.null_degenerate = rep.null_met, rep.null_degenerate
        out.extra["replicated_rows"] = int(replicated.sum())
        if not replicated.all():  # the null covers only these rows: say which statistic it is compared with
            out.extra["null_statistic"] = obs_rep
            out.statistic_text += (f"; over the {int(replicated.sum())} {what} with several windows per level (what "
                                   f"the null permutes and p compares) {obs_rep:.3f}")
    else:
        out.chance_text = "deterministic curves with one window per level: no sampling chance; tolerance only"
    return finish(out, alpha, bound)


def constancy(values: np.ndarray, target: float, tol: float, alpha: float, n_boot: int = 0,
              rng: np.random.Generator | None = None, what: str = "levels") -> Outcome:
    """Largest |level mean − target| of ``values`` (..., level, window); criterion ≤ ``tol``. No permutation
    chance (reordering leaves it); a bootstrap interval over the windows when they are replicated."""
    v = np.asarray(values, dtype=float)
    means = nanmean(v, axis=-1)
    dev = np.abs(means - target)
    if not np.isfinite(dev).any():
        return not_assessed("no level means")
    observed = float(np.nanmax(dev))
    out = Outcome(statistic=observed, criterion_met=bool(observed <= tol),
                  statistic_text=f"largest |mean − {target:g}| = {observed:.3g} over {np.isfinite(dev).sum()} {what}; "
                                 f"means {np.nanmin(means):.3g}–{np.nanmax(means):.3g}",
                  chance_text="a level statement: permuting the clearances leaves it unchanged, no chance level")
    bounded(out, tol, "≤")
    sliced(out, dev, dev <= tol, line=tol, what=f"{what}: |mean − {target:g}|")
    nw = np.isfinite(v).sum(-1)
    if n_boot and rng is not None and (nw >= 2).all():
        draws = np.empty(n_boot)
        for b in range(n_boot):
            idx = (rng.random(v.shape) * nw[..., None]).astype(int)
            order = np.argsort(~np.isfinite(v), axis=-1, kind="stable")
            packed = np.take_along_axis(v, order, axis=-1)
            draws[b] = np.nanmax(np.abs(nanmean(np.take_along_axis(packed, idx, axis=-1), axis=-1) - target))
        out.interval = tuple(float(q) for q in np.percentile(draws, [2.5, 97.5]))
        out.interval_what = "bootstrap 95 % interval over windows"
    return finish(out, alpha)


def periodicity(spread: np.ndarray, peak_to_peak: np.ndarray, random_spread: np.ndarray, bound: float,
                alpha: float, what: str = "cases") -> Outcome:
    """Largest ratio over cases of the Poincaré spread to the peak-to-peak range of the series (both (case,)),
    criterion ≤ ``bound`` (closed orbits: one point per revolution). Null: the same ratio of as many samples
    drawn at random instants of each series, ``random_spread`` (draw, case); p = share of draws as small."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.asarray(spread, dtype=float) / np.asarray(peak_to_peak, dtype=float)
        null = np.nanmax(np.asarray(random_spread, dtype=float) / np.asarray(peak_to_peak, dtype=float), axis=-1)
    if not np.isfinite(ratio).any():
        return not_assessed("no Poincaré points or series")
    observed = float(np.nanmax(ratio))
    out = Outcome(statistic=observed, criterion_met=bool(observed <= bound),
                  statistic_text=f"largest Poincaré spread / peak-to-peak {observed:.3f} over "
                                 f"{int(np.isfinite(ratio).sum())} {what} "
                                 f"({_listing(ratio, '.3f')})")
    bounded(out, bound, "≤")
    sliced(out, ratio, ratio <= bound, line=bound, what=f"{what}: spread / peak-to-peak")
    return finish(with_null(out, null, null <= bound, lower_is_extreme=True), alpha)


def ratio_below(a: np.ndarray, b: np.ndarray, bound: float, alpha: float, null: np.ndarray | None = None,
                passed: np.ndarray | None = None, text: str = "ratio") -> Outcome:
    """Statistic a / b (scalars) ≤ ``bound``; an optional null of the ratio (small = extreme)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        observed = float(np.asarray(a, dtype=float) / np.asarray(b, dtype=float))
    if not np.isfinite(observed):
        return not_assessed(f"{text} undefined")
    out = Outcome(statistic=observed, criterion_met=bool(observed <= bound), statistic_text=f"{text} {observed:.3g}")
    bounded(out, bound, "≤")
    if null is not None:
        with_null(out, null, passed if passed is not None else null <= bound, lower_is_extreme=True)
    return finish(out, alpha)


def exact_chance(met: bool, chance: float, statistic: float, text: str, alpha: float, what: str,
                 p_value: float | None = None, best_chance: float | None = None, bound: float = np.nan,
                 relation: str = "") -> Outcome:
    """A criterion whose chance is known exactly (e.g. 1/6 for two named cases being the two smallest of four): the
    chance of meeting it, and p = the exact chance of a result at least as extreme as the observed (``p_value``;
    by default the chance itself, right where meeting the criterion is the most extreme result); ``best_chance``: that
    of the most extreme possible result (by default ``chance`` when meeting the criterion is that result, i.e. without
    a graded ``p_value``; unknown otherwise); ``bound``, ``relation``: the statistic's bound."""
    p = chance if p_value is None else float(p_value)
    out = Outcome(statistic=float(statistic), criterion_met=bool(met), statistic_text=text, chance_pass=chance,
                  p_value=p if met else 1.0, null_mean=chance, n_null=0,
                  best_chance=float(best_chance if best_chance is not None else chance if p_value is None else np.nan),
                  chance_text=f"exact: {what} by chance with probability {chance:.3g}")
    if relation:
        bounded(out, bound, relation)
    return finish(out, alpha)


def printed_check(value: float, stated: float, tol: float, text: str, alpha: float, relation: str = "≈") -> Outcome:
    """The study's printed numbers against its own text: ``value`` (computed from its tables) against ``stated``
    within ``tol``; relation '≈' (|value − stated| ≤ tol), '>' (value > stated − tol), '≥', '<'."""
    bound = {"≈": stated, ">": stated - tol, "≥": stated - tol, "<": stated + tol}[relation]
    out = Outcome(statistic=float(value), criterion_met=meets(value, relation, bound, tol), statistic_text=text,
                  chance_text="arithmetic on the printed tables: no chance level")
    bounded(out, bound, relation, tol if relation == "≈" else np.nan)
    return finish(out, alpha)


def _listing(values, fmt: str = "g", limit: int = 8) -> str:
    vals = [format(float(v), fmt) for v in np.ravel(values) if np.isfinite(v)]
    return ", ".join(vals[:limit]) + (f", … ({len(vals)} in all)" if len(vals) > limit else "")
