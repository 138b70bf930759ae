"""The sensitivity analysis of a cube against chance (SPEC §13): per fit and clearance basis, the observed
Table 7.10 analogue with its permutation null, noise chance level, bootstrap intervals and clearance effect sizes
in one dataset (:func:`sensitivity_significance`), and its tables. The methods are those of
:mod:`bearingrqa.robustness.nulls` and :mod:`bearingrqa.robustness.effects`; x and RIC in µm, sensitivities
in %.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.atomic import write_text
from bearingrqa.robustness.effects import bootstrap_means, eta_squared_null, eta_squared_tables
from bearingrqa.robustness.nulls import (
    hit_tables,
    nanmean,
    noise_chance_tables,
    p_values,
    percentile_band,
    permutation_null,
)
from bearingrqa.robustness.settings import RobustnessSettings
from bearingrqa.sensitivity import (
    BASES,
    TABLE_QUANTIFIERS,
    SensitivitySettings,
    clearance_x_with_notes,
    fit_names,
    middle_slice,
    skip_reason,
    speed_column,
    window_statistics,
    window_values,
)

#: SeedSequence spawn key of this stage (issue 13) and its independent streams.
MIN_BEARINGS = 2


#: The sensitivity page's criteria (docs/report.md), shared with notebooks/sensitivity.ipynb.
MEAN_TOLERANCE_PP = 10.0


STUDY_TOP = ("ENTR", "TT", "RPDE")


TOP_K, TOP_MAX_TIED = 3, 5


def top_group_meets(means: np.ndarray, names: Sequence[str], wanted: Sequence[str] = STUDY_TOP,
                    k: int = TOP_K, max_tied: int = TOP_MAX_TIED) -> np.ndarray:
    """The sensitivity page's top-3 criterion on quantifier means (..., quantifier): every ``wanted`` quantifier
    among the ``k`` highest (ties with the k-th included), with at most ``max_tied`` in that group."""
    v = np.where(np.isfinite(means), means, -np.inf)
    cut = -np.sort(-v, axis=-1)[..., min(k, v.shape[-1]) - 1]
    member = (v >= cut[..., None]) & np.isfinite(means)
    idx = [list(names).index(q) for q in wanted if q in names]
    if len(idx) < len(wanted):
        return np.zeros(v.shape[:-1], dtype=bool)
    return member[..., idx].all(axis=-1) & (member.sum(axis=-1) <= max_tied)


def assessment_reason(n_bearings: int, n_clearances: int) -> str | None:
    """None if the chance levels can be assessed, else why not."""
    reason = skip_reason(n_clearances)
    if reason is not None:
        return "not assessed: " + reason.removeprefix("skipped: ")
    if n_bearings < MIN_BEARINGS:
        return (f"not assessed: needs ≥ {MIN_BEARINGS} bearings for a bootstrap over bearings, the data have "
                f"{n_bearings}")
    return None


def sensitivity_significance(cube: xr.Dataset, settings: SensitivitySettings, robustness: RobustnessSettings,
                 quantifiers: Sequence[str] = TABLE_QUANTIFIERS) -> xr.Dataset:
    """Chance levels, p-values, bootstrap intervals and effect sizes of an experiment cube's sensitivity tables.

    Returns a dataset over (quantifier_row, column, fit, basis) — the Table 7.10 layout with its ``mean`` row
    and column — holding ``observed_pct``, ``null_mean_pct``, ``null_low_pct``, ``null_high_pct``,
    ``p_permutation``, ``noise_chance_pct``, ``ci_low_pct``, ``ci_high_pct``, the permutation draws ``null_pct``
    (draw, ...), ``noise_hit_rate_pct`` (bearing, speed, quantifier, fit, basis), the effect sizes ``eta2``,
    ``eta2_null_mean``, ``eta2_null_low``, ``eta2_null_high``, ``eta2_p`` (quantifier_row, column), and the top-3
    criterion's chance (``top3_*``). ``attrs['status']``: ``ok`` or why it is not assessed (NaN values).
    """
    quantifiers = [q for q in quantifiers if q in cube]
    if np.any(np.diff(cube["ric"].values.astype(float)) <= 0):
        cube = cube.sortby("ric")
    nb, n_ric, ns = cube.sizes["bearing"], cube.sizes["ric"], cube.sizes["speed"]
    fits = fit_names(n_ric, settings.middle_fit_clearances)
    positions = {fits[0]: middle_slice(n_ric, settings.middle_fit_clearances), fits[1]: slice(0, n_ric)}
    reason = assessment_reason(nb, n_ric)
    nq, nf, nbasis = len(quantifiers), len(fits), len(BASES)
    rows = [*quantifiers, "mean"]
    columns = [*(speed_column(s) for s in cube["speed"].values), "mean"]
    shape = (nf, nbasis, nq + 1, ns + 1)
    arrays = {name: np.full(shape, np.nan) for name in (
        "observed_pct", "null_mean_pct", "null_low_pct", "null_high_pct", "p_permutation", "noise_chance_pct",
        "ci_low_pct", "ci_high_pct")}
    null_all = np.full((robustness.permutations, *shape), np.nan)
    rate_all = np.full((nf, nb, ns, nq, nbasis), np.nan)
    eta = {name: np.full((nq + 1, ns + 1), np.nan) for name in ("eta2", "eta2_null_mean", "eta2_null_low",
                                                                "eta2_null_high", "eta2_p")}
    top3 = {"top3_observed": np.full((nf, nbasis), np.nan), "top3_chance": np.full((nf, nbasis), np.nan),
            "top3_bootstrap": np.full((nf, nbasis), np.nan)}
    eta_reason = None
    if reason is None:
        means = window_statistics(cube, quantifiers)["mean"].values  # bearing, ric, speed, q
        x, _ = clearance_x_with_notes(cube)  # bearing, ric, speed, basis
        values = window_values(cube, quantifiers)
        n_win = (cube["n_windows"].transpose("bearing", "ric", "speed").values if "n_windows" in cube
                 else np.isfinite(values).any(axis=3).sum(axis=-1))
        n_win = np.where(np.isfinite(n_win), n_win, 0).astype(int)
        perm_rng, noise_rng, boot_rng = (robustness.rng(s) for s in ("permutation", "noise", "bootstrap"))
        boot = np.full((robustness.bootstrap, *shape), np.nan)
        designs = {}
        for f, fit in enumerate(fits):
            sl = positions[fit]
            y_f = np.moveaxis(means[:, sl], 1, -1)  # bearing, speed, q, point
            x_f = np.moveaxis(x[:, sl], 1, -1)  # bearing, speed, basis, point
            designs[fit] = (sl, x_f)
            arrays["observed_pct"][f] = hit_tables(y_f, x_f, settings.normal_range_um)
            null_all[:, f] = permutation_null(y_f, x_f, settings.normal_range_um, robustness.permutations, perm_rng)
            rate, chance = noise_chance_tables(y_f, x_f, settings.normal_range_um, robustness.noise_draws, noise_rng)
            rate_all[f] = rate
            arrays["noise_chance_pct"][f] = chance
        done = 0
        for bi, bmeans in bootstrap_means(values, n_win, robustness.bootstrap, boot_rng):
            r = bi.shape[0]
            for f, fit in enumerate(fits):
                sl, x_f = designs[fit]
                boot[done:done + r, f] = hit_tables(np.moveaxis(bmeans[:, :, sl], 2, -1), x_f[bi],
                                                    settings.normal_range_um)
            done += r
        arrays["null_mean_pct"] = nanmean(null_all, 0)
        arrays["null_low_pct"], arrays["null_high_pct"] = percentile_band(null_all)
        arrays["p_permutation"] = p_values(null_all, arrays["observed_pct"])
        arrays["ci_low_pct"], arrays["ci_high_pct"] = percentile_band(boot)
        q_means = lambda t: t[..., :nq, -1]  # noqa: E731 — each quantifier's mean over the speeds
        top3["top3_observed"] = top_group_meets(q_means(arrays["observed_pct"]), quantifiers).astype(float)
        top3["top3_chance"] = top_group_meets(q_means(null_all), quantifiers).mean(axis=0)
        top3["top3_bootstrap"] = top_group_meets(q_means(boot), quantifiers).mean(axis=0)
        # effect size over all clearances
        if n_win.max() < 2:
            eta_reason = "not assessed: η² needs ≥ 2 windows per recording (with one, η² = 1 whatever the data)"
        else:
            eta["eta2"] = eta_squared_tables(values)
            null_eta = eta_squared_null(values, robustness.permutations, robustness.rng("effect_size"))
            eta["eta2_null_mean"] = nanmean(null_eta, 0)
            eta["eta2_null_low"], eta["eta2_null_high"] = percentile_band(null_eta)
            eta["eta2_p"] = p_values(null_eta, eta["eta2"])
    dims4 = ("fit", "basis", "quantifier_row", "column")
    pct = {"units": "%"}
    ds = xr.Dataset(
        {
            "observed_pct": (dims4, arrays["observed_pct"], {**pct, "long_name": "this run's sensitivity"}),
            "null_mean_pct": (dims4, arrays["null_mean_pct"], {**pct, "long_name": "permutation null mean"}),
            "null_low_pct": (dims4, arrays["null_low_pct"], {**pct, "long_name": "permutation null, 2.5 %"}),
            "null_high_pct": (dims4, arrays["null_high_pct"], {**pct, "long_name": "permutation null, 97.5 %"}),
            "p_permutation": (dims4, arrays["p_permutation"],
                              {"units": "1", "long_name": "one-sided p = (1 + #{null ≥ observed}) / (B + 1)"}),
            "noise_chance_pct": (dims4, arrays["noise_chance_pct"],
                                 {**pct, "long_name": "hit rate on exchangeable Gaussian noise at the bearings' x"}),
            "ci_low_pct": (dims4, arrays["ci_low_pct"], {**pct, "long_name": "bootstrap 95 % interval, low"}),
            "ci_high_pct": (dims4, arrays["ci_high_pct"], {**pct, "long_name": "bootstrap 95 % interval, high"}),
            "null_pct": (("draw", *dims4), null_all, {**pct, "long_name": "permutation null draws"}),
            "noise_hit_rate_pct": (("fit", "bearing", "speed", "quantifier", "basis"), rate_all,
                                   {**pct, "long_name": "noise hit rate of each bearing's fit at its own x"}),
            **{name: (("quantifier_row", "column"), v,
                      {"units": "1",
                       "long_name": {"eta2": "η² = SS_between clearances / SS_total of the windows, bearing mean",
                                     "eta2_null_mean": "η² permutation null mean",
                                     "eta2_null_low": "η² permutation null, 2.5 %",
                                     "eta2_null_high": "η² permutation null, 97.5 %",
                                     "eta2_p": "one-sided permutation p of η²"}[name]})
               for name, v in eta.items()},
            **{name: (("fit", "basis"), v,
                      {"units": "1", "long_name": {
                          "top3_observed": "1 if ENTR, TT, RPDE are all in the top-3 group (≤ 5 tied)",
                          "top3_chance": "share of permutation draws meeting the top-3 criterion",
                          "top3_bootstrap": "share of bootstrap draws meeting the top-3 criterion"}[name]})
               for name, v in top3.items()},
        },
        coords={"fit": list(fits), "basis": list(BASES), "quantifier_row": rows, "column": columns,
                "draw": np.arange(robustness.permutations), "bearing": cube["bearing"].values,
                "speed": ("speed", cube["speed"].values.astype(float), {"units": "Hz"}),
                "quantifier": quantifiers},
    )
    low, high = settings.normal_range_um
    ds.attrs.update({
        "status": reason or "ok",
        "effect_size_status": reason or eta_reason or "ok",
        "headline_fit": fits[0],
        "normal_class": settings.normal_class,
        "normal_range_um": f"{low:g} {high:g}",
        **{f"fit_{fit}_nominal_clearances_um": " ".join(f"{r:g}" for r in cube["ric"].values[positions[fit]])
           for fit in fits},
        "permutations": robustness.permutations, "noise_draws": robustness.noise_draws,
        "bootstrap": robustness.bootstrap, "seed": robustness.seed, "alpha": robustness.alpha,
        "null_definition": "window means permuted across the fit's clearances within each (bearing, speed), all "
                           "quantifiers alike; x stays the bearing's own; p = (1 + #{null >= observed}) / (B + 1)",
        "noise_definition": "the hit criterion on i.i.d. N(0, 1) values at each bearing's own x (design only)",
        "bootstrap_definition": "bearings with replacement, then the windows of each drawn recording with "
                                "replacement; 95 % percentile interval",
        "effect_size_definition": "eta2 = SS_between clearances / SS_total of the windows of one (bearing, speed), "
                                  "all clearances, averaged over bearings; null: windows permuted across the "
                                  "clearances within (bearing, speed)",
    })
    for key in ("data_source", "config_hash", "bearingrqa_version"):
        if key in cube.attrs:
            ds.attrs[f"cube_{key}"] = cube.attrs[key]
    return ds


def cells_table(ds: xr.Dataset) -> pd.DataFrame:
    """Long table, one row per (fit, basis, quantifier row, column): observed, null, p, noise chance, interval."""
    names = ["observed_pct", "null_mean_pct", "null_low_pct", "null_high_pct", "p_permutation", "noise_chance_pct",
             "ci_low_pct", "ci_high_pct"]
    df = ds[names].to_dataframe().reset_index()
    df = df.rename(columns={"quantifier_row": "quantifier", "column": "speed"})
    return df[["fit", "basis", "quantifier", "speed", *names]]


def headline_table(ds: xr.Dataset, basis: str = "mounted") -> pd.DataFrame:
    """The headline table in the Table 7.10 layout, each cell 'observed (null mean, p)' as text."""
    sel = ds.sel(fit=ds.attrs["headline_fit"], basis=basis)
    obs, null, p = (sel[v].values for v in ("observed_pct", "null_mean_pct", "p_permutation"))
    text = np.vectorize(lambda o, n, pp: "—" if not np.isfinite(o) else f"{o:.1f} ({n:.1f}; p={pp:.3f})")(obs, null, p)
    return pd.DataFrame(text, index=pd.Index(sel["quantifier_row"].values, name="quantifier"),
                        columns=sel["column"].values)


def effect_size_table(ds: xr.Dataset) -> pd.DataFrame:
    """η² per quantifier row and column with its null and p, long format."""
    names = ["eta2", "eta2_null_mean", "eta2_null_low", "eta2_null_high", "eta2_p"]
    df = ds[names].to_dataframe().reset_index()
    return df.rename(columns={"quantifier_row": "quantifier", "column": "speed"})


def largest_effects(ds: xr.Dataset, k: int = 3) -> list[tuple[str, float, float]]:
    """The ``k`` quantifiers of largest mean η² over the speeds: (name, η², p)."""
    eta = ds["eta2"].sel(column="mean").drop_sel(quantifier_row="mean")
    order = eta.fillna(-np.inf).argsort().values[::-1]
    out = []
    for i in order[:k]:
        q = str(eta["quantifier_row"].values[i])
        if np.isfinite(eta.values[i]):
            out.append((q, float(eta.values[i]), float(ds["eta2_p"].sel(quantifier_row=q, column="mean"))))
    return out


def write_significance_tables(ds: xr.Dataset, study: pd.DataFrame, study_summary: dict[str, Any],
                              tables_dir) -> dict[str, list]:
    """CSV + Markdown under ``tables_dir``: ``robustness_sensitivity_cells`` (long, every fit and basis; the
    Markdown shows the headline in the Table 7.10 layout), ``robustness_effect_size`` and
    ``robustness_study_table7_10``. Returns the paths per stem."""
    from bearingrqa.tables import write_table

    tables_dir = Path(tables_dir)
    status = ds.attrs.get("status", "ok")
    src = f"data source: {ds.attrs.get('cube_data_source', 'unknown')}"
    written = {}
    stem = tables_dir / "robustness_sensitivity_cells"
    cells = cells_table(ds)
    head = headline_table(ds)
    caption = (f"Sensitivity (%) of this run's headline table ({ds.attrs['headline_fit']}, mounted clearance) "
               f"against chance: each cell 'observed (permutation null mean; one-sided p)', B = "
               f"{ds.attrs['permutations']} permutations of the clearance labels within each (bearing, speed); "
               f"{src}. The CSV holds every fit and basis with the 95 % null band, the noise chance level and the "
               f"bootstrap 95 % interval." + ("" if status == "ok" else f" {status}."))
    written["cells"] = [*write_table(cells.set_index(["fit", "basis", "quantifier", "speed"]), stem, decimals=3)]
    write_text(stem.with_suffix(".md"), caption + "\n\n" + head.to_markdown() + "\n")
    stem = tables_dir / "robustness_effect_size"
    eff = effect_size_table(ds).set_index(["quantifier", "speed"])
    top = ", ".join(f"{q} η² = {e:.2f} (p = {p:.3f})" for q, e, p in largest_effects(ds)) or "none"
    caption = (f"Effect size of the clearance on each quantifier: η² = SS_between clearances / SS_total of the "
               f"windows of one (bearing, speed), averaged over the bearings, with its permutation null (windows "
               f"permuted across the clearances within (bearing, speed), B = {ds.attrs['permutations']}); {src}. "
               f"Largest (mean over speeds): {top}. {ds.attrs.get('effect_size_status', 'ok')}.")
    written["effect"] = write_table(eff, stem, decimals=3, caption=caption)
    stem = tables_dir / "robustness_study_table7_10"
    su = study_summary
    caption = (f"The study's printed Table 7.10 against the chance level of its own design ({su['n_bearings']} "
               f"bearings per cell, {su['fit']} at {su['fit_nominal_um']} µm + N(0, {su['mounted_ric_sd_um']:g} µm) "
               f"mounting scatter): chance {su['chance_pct']:.1f} % per bearing ({su['other_fit']}: "
               f"{su['chance_pct_other_fit']:.1f} %). One-sided binomial p per cell, Benjamini–Hochberg over "
               f"{su['n_cells']} cells: {su['cells_significant_bh']} significant at {su['alpha']:g}. Overall "
               f"{su['overall_pct']:.1f} % against the Monte Carlo null {su['null_mean_pct']:.1f} % (95 % band "
               f"{su['null_low_pct']:.1f}–{su['null_high_pct']:.1f} %), p = {su['p_monte_carlo']:.2g} "
               f"({su['n_null']} draws); exact: p = {su['p_independent_cells']:.2g} (independent cells, optimistic), "
               f"p = {su['p_identical_quantifiers']:.2g} (identical quantifiers, conservative). Note: "
               f"{su['note']}.")
    written["study"] = write_table(study.set_index(["quantifier", "speed"]), stem, decimals=4, caption=caption)
    return written
