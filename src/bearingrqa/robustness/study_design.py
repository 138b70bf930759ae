"""The study's printed Table 7.10 against the chance level of its own design (SPEC §13): the design's
clearances and fits, the null of its table under exchangeable noise at the bearings' mounted clearances, and the
test of every printed cell, row mean and the overall mean.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from bearingrqa.robustness.nulls import (
    _chunk_size,
    _chunks,
)
from bearingrqa.robustness.settings import RobustnessSettings
from bearingrqa.sensitivity import (
    SensitivitySettings,
    fit_names,
    hit_mask,
    middle_slice,
    quadratic_fits,
    speed_column,
    study_table_7_10,
)


def design_points(ric_um: Sequence[float], middle: int) -> dict[str, np.ndarray]:
    """The nominal x (µm) of fit (b) (``middle{k}``) and fit (a) (``all{n}``) of a clearance plan."""
    ric = np.asarray(ric_um, dtype=float)
    fits = fit_names(ric.size, middle)
    return {fits[0]: ric[middle_slice(ric.size, middle)], fits[1]: ric}


def study_design_null(settings: RobustnessSettings, normal_range_um: tuple[float, float], middle: int,
                      n_quantifiers: int, n_speeds: int) -> dict[str, Any]:
    """Noise chance of a hit at the study's design (nominal clearances + N(0, sd) mounting scatter per
    recording, shared by the quantifiers) for both fits, and the Monte Carlo null of the overall mean (%) of a
    table of ``n_quantifiers`` × ``n_speeds`` cells of ``study_bearings`` bearings each."""
    rng = settings.rng("study")
    out: dict[str, Any] = {}
    nb = settings.study_bearings
    for fit, nominal in design_points(settings.study_ric_um, middle).items():
        means = np.empty(settings.study_draws)
        done = 0
        for r in _chunks(settings.study_draws, _chunk_size(nb * n_speeds * n_quantifiers * nominal.size)):
            x = nominal + settings.study_mounted_sd_um * rng.standard_normal((r, nb, n_speeds, 1, nominal.size))
            y = rng.standard_normal((r, nb, n_speeds, n_quantifiers, nominal.size))
            hits = hit_mask(quadratic_fits(x, y), normal_range_um)  # r, bearing, speed, q
            means[done:done + r] = 100.0 * hits.mean(axis=(1, 2, 3))
            done += r
        out[fit] = {"nominal_um": nominal, "p0": float(means.mean() / 100.0), "null_overall_pct": means}
    return out


def study_table_test(study: pd.DataFrame, p0: float, n_bearings: int, null_overall_pct: np.ndarray,
                     alpha: float = 0.05) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The printed Table 7.10 (%) against chance p0: each cell is k of ``n_bearings``; one-sided binomial p
    (``scipy.stats.binomtest``), Benjamini–Hochberg over all cells (``scipy.stats.false_discovery_control``);
    each quantifier's mean (Σk of n·speeds, independent speeds) binomially too. The overall mean against
    ``null_overall_pct`` (Monte Carlo, quantifiers independent) and the two exact extremes: all cells
    independent (optimistic: correlated quantifiers make a pooled test too small) and all quantifiers identical
    (conservative). Returns the long table and a summary."""
    speeds = [c for c in study.columns if c != "mean"]
    cells = study.loc[:, speeds]
    counts = cells.to_numpy(float) * n_bearings / 100.0
    k = np.rint(counts).astype(int)
    if np.any(np.abs(counts - k) > 1e-6):
        raise ValueError(f"the printed percentages are not counts of {n_bearings} bearings")
    p = np.vectorize(lambda kk: stats.binomtest(int(kk), n_bearings, p0, alternative="greater").pvalue)(k)
    p_bh = stats.false_discovery_control(p.ravel(), method="bh").reshape(p.shape)
    rows = []
    for i, q in enumerate(cells.index):
        for j, s in enumerate(speeds):
            rows.append({"quantifier": q, "speed": speed_column(s), "printed_pct": float(cells.iloc[i, j]),
                         "hits": int(k[i, j]), "bearings": n_bearings, "chance_pct": 100.0 * p0,
                         "p_binomial": float(p[i, j]), "p_bh": float(p_bh[i, j]),
                         "significant_bh": bool(p_bh[i, j] < alpha)})
        n_row = n_bearings * len(speeds)
        rows.append({"quantifier": q, "speed": "mean", "printed_pct": float(100.0 * k[i].sum() / n_row),
                     "hits": int(k[i].sum()), "bearings": n_row, "chance_pct": 100.0 * p0,
                     "p_binomial": float(stats.binomtest(int(k[i].sum()), n_row, p0, alternative="greater").pvalue),
                     "p_bh": np.nan, "significant_bh": False})
    total, n_cells = int(k.sum()), k.size
    overall = 100.0 * total / (n_bearings * n_cells)
    n_corr = n_bearings * len(speeds)
    hits_corr = math.ceil(overall / 100.0 * n_corr - 1e-9)
    band = np.percentile(null_overall_pct, [2.5, 97.5])
    summary = {
        "overall_pct": overall, "chance_pct": 100.0 * p0, "n_cells": n_cells, "n_bearings": n_bearings,
        "null_mean_pct": float(np.mean(null_overall_pct)), "null_low_pct": float(band[0]),
        "null_high_pct": float(band[1]),
        "p_monte_carlo": float((1 + np.sum(null_overall_pct >= overall - 1e-9)) / (null_overall_pct.size + 1)),
        "n_null": int(null_overall_pct.size),
        "p_independent_cells": float(stats.binom.sf(total - 1, n_bearings * n_cells, p0)),
        "p_identical_quantifiers": float(stats.binom.sf(hits_corr - 1, n_corr, p0)),
        "cells_significant_bh": int((p_bh < alpha).sum()),
        "cells_significant_raw": int((p < alpha).sum()),
    }
    rows.append({"quantifier": "mean", "speed": "mean", "printed_pct": overall, "hits": total,
                 "bearings": n_bearings * n_cells, "chance_pct": 100.0 * p0,
                 "p_binomial": summary["p_independent_cells"], "p_bh": np.nan, "significant_bh": False})
    return pd.DataFrame(rows), summary


def study_test(settings: SensitivitySettings, robustness: RobustnessSettings,
               study: pd.DataFrame | None = None) -> tuple[pd.DataFrame, dict[str, Any]]:
    """:func:`study_table_test` of the printed Table 7.10 against the noise chance of its design's fit (b) (the
    middle clearances, as SPEC §11 compares it); the chance of fit (a) is reported beside it."""
    study = study_table_7_10() if study is None else study
    cells = study.drop(index="mean", errors="ignore")
    speeds = [c for c in cells.columns if c != "mean"]
    null = study_design_null(robustness, settings.normal_range_um, settings.middle_fit_clearances,
                             len(cells.index), len(speeds))
    fits = list(null)
    head = null[fits[0]]
    table, summary = study_table_test(cells, head["p0"], robustness.study_bearings, head["null_overall_pct"],
                                      robustness.alpha)
    summary.update({
        "fit": fits[0], "fit_nominal_um": " ".join(f"{v:g}" for v in head["nominal_um"]),
        "chance_pct_other_fit": 100.0 * null[fits[1]]["p0"], "other_fit": fits[1],
        "mounted_ric_sd_um": robustness.study_mounted_sd_um, "draws": robustness.study_draws,
        "alpha": robustness.alpha,
        "note": "only the printed counts (k of 10 bearings per cell) can be tested, not the study's data; "
                "correlated quantifiers make the pooled test of the overall mean optimistic (p of independent "
                "cells), the p of identical quantifiers is the conservative extreme",
    })
    return table, summary
