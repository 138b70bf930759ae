"""Permutation and noise nulls of the sensitivity table and their summaries (SPEC §13).

Sensitivity null (per fit and clearance basis of :mod:`bearingrqa.sensitivity`): within each (bearing,
speed) the window means are permuted across the fit's clearances, one permutation for all quantifiers of that
recording set (their correlation is kept), the x positions stay the bearing's own; refit, recount. B permutations
from one seeded generator; ``p = (1 + #{null ≥ observed}) / (B + 1)``, one-sided, for every Table 7.10 cell, every
quantifier's mean over the speeds and the overall mean. The *noise chance level* is the hit rate of the criterion
on exchangeable Gaussian noise at each bearing's own x (it depends on the design only).

:func:`summarise_null` reads any statistic against its null draws (mean, 95 % band, one-sided p, the share of
draws meeting a criterion); :func:`nanmean` is the warning-free mean over finite values all stages share.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from bearingrqa.sensitivity import hit_mask, quadratic_fits


def nanmean(a: np.ndarray, axis=None) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    ok = np.isfinite(a)
    n = ok.sum(axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, np.where(ok, a, 0.0).sum(axis=axis) / np.maximum(n, 1), np.nan)


def table_array(pct: np.ndarray) -> np.ndarray:
    """Table 7.10 layout of cells (..., quantifier, speed): a ``mean`` column (over the speeds) and a ``mean``
    row (over the quantifiers) appended, as :func:`sensitivity.sensitivity_table`: (..., nq + 1, ns + 1)."""
    with_mean = np.concatenate([pct, nanmean(pct, -1)[..., None]], axis=-1)
    return np.concatenate([with_mean, nanmean(with_mean, -2)[..., None, :]], axis=-2)


def hit_counts(y: np.ndarray, x: np.ndarray, normal_range_um: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Hits and fitted bearings of quadratic fits: y (..., bearing, speed, quantifier, point), x (..., bearing,
    speed, basis, point) → two (..., bearing, speed, quantifier, basis) bool arrays."""
    coef = quadratic_fits(x[..., None, :, :], y[..., :, None, :])
    return hit_mask(coef, normal_range_um), np.isfinite(coef[..., 2])


def hit_tables(y: np.ndarray, x: np.ndarray, normal_range_um: tuple[float, float]) -> np.ndarray:
    """Sensitivity tables (%) of the fits of :func:`hit_counts`: (..., basis, quantifier + 1, speed + 1)."""
    hits, fitted = hit_counts(y, x, normal_range_um)
    n = fitted.sum(axis=-4)
    with np.errstate(invalid="ignore", divide="ignore"):
        pct = np.where(n > 0, 100.0 * hits.sum(axis=-4) / np.maximum(n, 1), np.nan)  # (..., speed, q, basis)
    return table_array(np.moveaxis(pct, -1, -3).swapaxes(-1, -2))


def _chunks(total: int, size: int):
    for start in range(0, total, size):
        yield min(size, total - start)


def _chunk_size(elements_per_draw: int, budget: int = 1_000_000) -> int:
    return max(1, budget // max(1, elements_per_draw))


def permutation_null(y: np.ndarray, x: np.ndarray, normal_range_um: tuple[float, float], n_perm: int,
                     rng: np.random.Generator) -> np.ndarray:
    """Sensitivity tables of ``n_perm`` permutations: within each (..., bearing, speed) the points of y are
    permuted (all quantifiers alike), x stays. y (..., bearing, speed, quantifier, point), x (..., bearing, speed,
    basis, point) → (n_perm, ..., basis, quantifier + 1, speed + 1)."""
    lead = y.shape[:-2]  # (..., bearing, speed)
    k = y.shape[-1]
    out = []
    for r in _chunks(n_perm, _chunk_size(y.size * x.shape[-2])):
        order = np.argsort(rng.random((r, *lead, k)), axis=-1)
        out.append(hit_tables(np.take_along_axis(y[None], order[..., None, :], axis=-1), x[None], normal_range_um))
    return np.concatenate(out)


def noise_hit_rate(x: np.ndarray, normal_range_um: tuple[float, float], n_draws: int, rng: np.random.Generator,
                   scatter_sd_um: float = 0.0) -> np.ndarray:
    """Chance that the criterion hits on exchangeable Gaussian noise at the points x (..., point) (+ N(0, sd)
    scatter of x drawn anew each time, sd in µm): the hit rate over ``n_draws`` draws, shape (...)."""
    x = np.asarray(x, dtype=float)
    hits = np.zeros(x.shape[:-1])
    for r in _chunks(n_draws, _chunk_size(x.size)):
        xs = x + scatter_sd_um * rng.standard_normal((r, *x.shape)) if scatter_sd_um else x[None]
        coef = quadratic_fits(xs, rng.standard_normal((r, *x.shape)))
        hits += hit_mask(coef, normal_range_um).sum(axis=0)
    return hits / n_draws


def noise_chance_tables(y: np.ndarray, x: np.ndarray, normal_range_um: tuple[float, float], n_draws: int,
                        rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Noise chance level of every cell: the mean over the fitted bearings of each bearing's noise hit rate at
    its own x (NaN points of y kept out as in the data). Returns (per-bearing rate (bearing, speed, quantifier,
    basis), tables (basis, quantifier + 1, speed + 1), both in %)."""
    nq = y.shape[-2]
    finite = np.isfinite(y)
    if finite.all():
        rate = noise_hit_rate(x, normal_range_um, n_draws, rng)[..., None, :]  # bearing, speed, 1, basis
        rate = np.broadcast_to(rate, (*rate.shape[:-2], nq, rate.shape[-1]))
    else:
        xq = np.where(finite[..., :, None, :], x[..., None, :, :], np.nan)  # bearing, speed, q, basis, point
        rate = noise_hit_rate(xq, normal_range_um, n_draws, rng)
    _, fitted = hit_counts(y, x, normal_range_um)
    n = fitted.sum(axis=-4)
    with np.errstate(invalid="ignore", divide="ignore"):
        pct = np.where(n > 0, 100.0 * np.where(fitted, rate, 0.0).sum(axis=-4) / np.maximum(n, 1), np.nan)
    return 100.0 * np.where(fitted, rate, np.nan), table_array(np.moveaxis(pct, -1, -3).swapaxes(-1, -2))


def p_values(null: np.ndarray, observed: np.ndarray) -> np.ndarray:
    """One-sided permutation p = (1 + #{null ≥ observed}) / (B + 1) per element (null's first axis = draws;
    NaN draws left out); NaN where the observed value is NaN."""
    finite = np.isfinite(null)
    b = finite.sum(axis=0)
    scale = np.maximum(1.0, np.abs(np.nan_to_num(observed)))
    with np.errstate(invalid="ignore"):
        ge = (null >= observed - 1e-9 * scale) & finite
        return np.where(np.isfinite(observed) & (b > 0), (1.0 + ge.sum(axis=0)) / (b + 1.0), np.nan)


def percentile_band(draws: np.ndarray, level: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
    """Central ``level`` percentile band over the first axis, ignoring NaN draws."""
    tail = 100.0 * (1.0 - level) / 2.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN cells stay NaN
        return np.nanpercentile(draws, tail, axis=0), np.nanpercentile(draws, 100.0 - tail, axis=0)


@dataclass(frozen=True)
class NullSummary:
    """A statistic against its null: observed, null mean, 95 % band, one-sided p, chance of the criterion."""

    observed: float
    null_mean: float
    null_low: float
    null_high: float
    p_value: float
    chance_pass: float
    n_null: int

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def summarise_null(observed: float, null: np.ndarray, passed: np.ndarray | None = None,
                   level: float = 0.95) -> NullSummary:
    """Null mean, central ``level`` band, p = (1 + #{null ≥ observed}) / (B + 1) (NaN draws left out) and the
    share of null draws meeting the criterion (``passed``, bool per draw)."""
    null = np.asarray(null, dtype=float).ravel()
    finite = np.isfinite(null)
    b = int(finite.sum())
    if not np.isfinite(observed) or b == 0:
        return NullSummary(float(observed), np.nan, np.nan, np.nan, np.nan, np.nan, b)
    tail = (1.0 - level) / 2.0
    lo, hi = np.quantile(null[finite], [tail, 1.0 - tail])
    scale = max(1.0, abs(float(observed)))
    p = (1.0 + np.sum(null[finite] >= observed - 1e-9 * scale)) / (b + 1.0)
    chance = float(np.mean(np.asarray(passed).ravel()[finite])) if passed is not None else np.nan
    return NullSummary(float(observed), float(null[finite].mean()), float(lo), float(hi), float(p), chance, b)
