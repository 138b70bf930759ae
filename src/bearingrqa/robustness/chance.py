"""The chance levels of the report pages' verdicts (SPEC §13): one entry per finding (the statistic, its null,
p, the share of draws meeting its criterion), for the sensitivity, experiment and model pages, and the entry in
words for the verdict tables.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr
from scipy import stats

from bearingrqa.robustness.model_statistics import MODEL_STATISTICS, criterion_met, model_null, model_shares
from bearingrqa.robustness.nulls import NullSummary, summarise_null
from bearingrqa.robustness.significance import MEAN_TOLERANCE_PP, STUDY_TOP


def chance_entry(key: str, notebook: str, statistic: str, unit: str, summary: NullSummary | None = None,
                 interval: tuple[float, float] | None = None, interval_what: str = "", method: str = "",
                 criterion_met: bool | None = None, chance_pass: float | None = None,
                 status: str = "ok", **extra: Any) -> dict[str, Any]:
    """One verdict's chance level, p-value and interval for the report (JSON-safe; NaN → None)."""
    def clean(v):
        return None if v is None or (isinstance(v, float) and not np.isfinite(v)) else v

    entry = {"key": key, "notebook": notebook, "statistic": statistic, "unit": unit, "status": status,
             "method": method, "criterion_met": criterion_met, "interval": None, "interval_what": interval_what}
    if summary is not None:
        entry.update({k: clean(float(v)) if k != "n_null" else int(v) for k, v in summary.as_dict().items()})
    if chance_pass is not None:
        entry["chance_pass"] = clean(float(chance_pass))
    if interval is not None and all(np.isfinite(interval)):
        entry["interval"] = [float(interval[0]), float(interval[1])]
    entry.update({k: clean(v) if isinstance(v, float) else v for k, v in extra.items()})
    return entry


def sensitivity_chance(ds: xr.Dataset, study_mean_pct: float) -> dict[str, dict[str, Any]]:
    """Chance levels of the sensitivity page's two verdicts (headline fit, mounted clearance)."""
    status = ds.attrs.get("status", "ok")
    if status != "ok":
        return {key: chance_entry(key, "sensitivity", stat, unit, status=status) for key, stat, unit in (
            ("sensitivity_mean", "overall mean sensitivity", "%"),
            ("sensitivity_top3", "ENTR, TT, RPDE in the top-3 group", "1"))}
    sel = ds.sel(fit=ds.attrs["headline_fit"], basis="mounted")
    obs = float(sel["observed_pct"].sel(quantifier_row="mean", column="mean"))
    null = sel["null_pct"].sel(quantifier_row="mean", column="mean").values
    near = np.abs(null - study_mean_pct) <= MEAN_TOLERANCE_PP
    mean_entry = chance_entry(
        "sensitivity_mean", "sensitivity", "overall mean sensitivity (fit (b), mounted clearance)", "%",
        summarise_null(obs, null, near),
        interval=(float(sel["ci_low_pct"].sel(quantifier_row="mean", column="mean")),
                  float(sel["ci_high_pct"].sel(quantifier_row="mean", column="mean"))),
        interval_what="bootstrap 95 % interval (bearings, windows)",
        method=f"permutation null, B = {ds.attrs['permutations']}", criterion_met=bool(
            abs(obs - study_mean_pct) <= MEAN_TOLERANCE_PP),
        noise_chance=float(sel["noise_chance_pct"].sel(quantifier_row="mean", column="mean")))
    met = bool(sel["top3_observed"]) if np.isfinite(sel["top3_observed"]) else None
    chance = float(sel["top3_chance"])
    b = int(ds.attrs["permutations"])
    p = (1.0 + chance * b) / (b + 1.0) if met else 1.0
    top_entry = chance_entry(
        "sensitivity_top3", "sensitivity", "ENTR, TT and RPDE all in the top-3 group", "1",
        NullSummary(float(met) if met is not None else np.nan, chance, np.nan, np.nan, p, chance, b),
        method=f"share of the permutation draws (B = {b}) meeting the criterion", criterion_met=met,
        bootstrap_share=float(sel["top3_bootstrap"]),
        p_each={q: float(sel["p_permutation"].sel(quantifier_row=q, column="mean"))
                for q in STUDY_TOP if q in sel["quantifier_row"].values})
    return {"sensitivity_mean": mean_entry, "sensitivity_top3": top_entry}


def experiment_chance(cube: xr.Dataset) -> dict[str, dict[str, Any]]:
    """Chance levels of the experiment page's verdicts: the embedding shares (an estimate, no chance level: a
    Clopper–Pearson 95 % interval) and the ΔT peak at a middle clearance (exact permutation chance along the
    clearance axis: (n − 2)/n per speed, the speeds independent)."""
    out = {}
    key = "experiment_embedding"
    if cube.attrs.get("embedding_mode") == "fixed" or "tau" not in cube:
        out[key] = chance_entry(key, "experiment", "share of recordings with m = 3 and with τ in 7–10", "%",
                                status="not assessed: " + ("embedding fixed in the configuration" if "tau" in cube
                                                           else "the cube holds no embedding estimates"))
    else:
        tau = cube["tau"].values[np.isfinite(cube["tau"].values)].astype(int)
        m = cube["m"].values[np.isfinite(cube["m"].values)].astype(int)
        k_m, k_tau, n = int(np.sum(m == 3)), int(np.sum((tau >= 7) & (tau <= 10))), int(tau.size)
        ci = [stats.binomtest(kk, n).proportion_ci(0.95) for kk in (k_m, k_tau)] if n else []
        out[key] = chance_entry(
            key, "experiment", "share of recordings with m = 3; with τ in 7–10", "%",
            interval=(100 * ci[0].low, 100 * ci[0].high) if ci else None,
            interval_what="Clopper–Pearson 95 % interval of the share with m = 3",
            method="no chance level: an estimate of the embedding, not an association with the clearance",
            status="ok" if n else "not assessed: no embedding estimates",
            observed=100.0 * k_m / n if n else None, share_tau_pct=100.0 * k_tau / n if n else None,
            interval_tau=[100 * ci[1].low, 100 * ci[1].high] if ci else None, n_recordings=n)
    key = "experiment_delta_t"
    if "delta_t_c" not in cube or not np.isfinite(cube["delta_t_c"].values).any() or cube.sizes["ric"] < 3:
        out[key] = chance_entry(key, "experiment", "speeds with the ΔT peak at a middle clearance", "1",
                                status="not assessed: needs temperatures and ≥ 3 clearances")
    else:
        dt = cube["delta_t_c"].mean("bearing", skipna=True).transpose("ric", "speed").values
        n_ric = np.isfinite(dt).sum(axis=0)
        cols = n_ric > 0
        chance = float(np.prod(np.maximum(n_ric[cols] - 2, 0) / n_ric[cols]))
        order = np.argsort(cube["ric"].values)
        peak = [int(np.nanargmax(dt[order, j])) for j in np.flatnonzero(cols)]
        met = all(0 < p_ < n_ric[j] - 1 for p_, j in zip(peak, np.flatnonzero(cols), strict=True))
        out[key] = chance_entry(
            key, "experiment", "every speed's ΔT peak at neither end of the clearances", "1",
            NullSummary(float(met), chance, np.nan, np.nan, chance if met else 1.0, chance, 0),
            method="exact: a random order of the clearances puts the peak inside with chance (n − 2)/n per speed",
            criterion_met=met)
    return out


def model_chance(ric_um: np.ndarray, spread: np.ndarray, means: np.ndarray | None, n_perm: int,
                 rng: np.random.Generator) -> dict[str, dict[str, Any]]:
    """Chance levels of the model page's three verdicts (:mod:`model_verdicts`): permutation along the clearance
    axis, one permutation per speed. ``spread`` (speed, ric), ``means`` (quantifier, speed, ric)."""
    observed = model_shares(ric_um, spread, means)
    nulls = model_null(ric_um, spread, means, n_perm, rng)
    out = {}
    for key, (statistic, criterion) in MODEL_STATISTICS.items():
        share = observed.get(key)
        if key not in nulls or share is None or not np.isfinite(share):
            out[key] = chance_entry(key, "model", statistic, "share", status="not assessed: too few clearances "
                                    "on one side of 30 µm or ≥ 10 µm", criterion=criterion)
            continue
        out[key] = chance_entry(key, "model", statistic, "share", nulls[key],
                                method=f"permutation along the clearance axis, one per speed, B = {n_perm}",
                                criterion_met=bool(criterion_met(key, share)), criterion=criterion)
    return out


def chance_text(entry: dict[str, Any] | None) -> tuple[str, str]:
    """(chance-level text, p / interval text) of a chance entry, for the report's verdict tables."""
    if entry is None:
        return "none from the robustness stage (see the evidence)", "—"
    if entry.get("status", "ok") != "ok":
        return entry["status"], "—"
    unit = entry.get("unit", "1")
    parts, pi = [], []
    if entry.get("null_mean") is not None and unit in ("%", "share"):
        scale, digits = (1, 1) if unit == "%" else (100, 0)  # a share is shown as a whole percentage

        def pct(value: float) -> str:
            return f"{scale * value:.{digits}f}"

        band = (f" (95 % band {pct(entry['null_low'])}–{pct(entry['null_high'])} %)"
                if entry.get("null_low") is not None else "")
        parts.append(f"null mean {pct(entry['null_mean'])} %{band}")
        if unit == "%" and entry.get("noise_chance") is not None:
            parts.append(f"noise chance {entry['noise_chance']:.1f} %")
    if entry.get("chance_pass") is not None:
        parts.append(f"criterion met by chance {100 * entry['chance_pass']:.1f} %")
    if not parts:
        parts.append(entry.get("method") or "no chance level")
    if entry.get("p_value") is not None:
        pi.append(f"p = {entry['p_value']:.3g}")
    if entry.get("interval") is not None:
        lo, hi = entry["interval"]
        pi.append(f"{entry.get('interval_what') or '95 % interval'}: {lo:.1f}–{hi:.1f}{' %' if unit == '%' else ''}")
    return "; ".join(parts), "; ".join(pi) or "—"
