"""The model family's points read together (issue 29): the table of claims holding per point, the best point
against the max-over-design null, the Morris indices of each claim's margin per input, and the readings' default
points side by side. Reads the gathered dataset of :func:`bearingrqa.claims.model_family.gather`.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.claims.registry import anchor
from bearingrqa.claims.settings import FAMILY_INPUTS, ModelFamilySettings

HOLDING = "claims holding"  # the Morris indices of the count, beside those of each claim's margin


def best_point_null(null_met: np.ndarray, observed_best: float, level: float = 0.95) -> dict[str, float]:
    """Max-over-design null: per draw, the count of claims whose null draw meets the criterion at each point, then
    the best point's count. ``null_met`` (point, claim, draw). Mean, band and p of the observed best count."""
    best = np.nansum(null_met, axis=1).max(axis=0)
    tail = (1 - level) / 2
    lo, hi = np.quantile(best, [tail, 1 - tail])
    p = (1 + np.sum(best >= observed_best - 1e-9)) / (best.size + 1)
    return {"null_mean": float(best.mean()), "null_low": float(lo), "null_high": float(hi), "p": float(p),
            "draws": int(best.size)}


def family_table(ds: xr.Dataset) -> pd.DataFrame:
    """One row per point: reading, trajectory (−1: the reading's default point), inputs, claims assessed, holding
    (criterion met) and reproduced (beyond chance), then each claim's criterion (1/0/NaN)."""
    met, rep = ds["claim_met"].values, ds["claim_reproduced"].values
    t = pd.DataFrame({"reading": ds["reading"].values, "trajectory": ds["trajectory"].values,
                      **{a: ds[a].values for a in FAMILY_INPUTS}}, index=pd.Index(ds["point"].values, name="point"))
    t["claims_assessed"] = np.isfinite(met).sum(axis=1)
    t["claims_holding"] = np.nansum(met, axis=1).astype(int)
    t["claims_reproduced"] = np.nansum(rep, axis=1).astype(int)
    for k, cid in enumerate(ds["claim"].values):
        t[f"{cid}_met"] = met[:, k]
    return t


def morris_indices(ds: xr.Dataset, settings: ModelFamilySettings) -> pd.DataFrame:
    """Morris μ*, μ and σ (SALib) of each claim's relative margin, and of the count of claims holding, per input and
    reading (rows reading, target, input). NaN where a reading has no trajectories or a target is undefined at
    some point (a claim not assessed there); σ needs ≥ 2 trajectories."""
    from SALib.analyze import morris

    rows = []
    table = family_table(ds)
    for reading, r in settings.readings:
        sel = np.flatnonzero((ds["reading"].values == reading) & (ds["trajectory"].values >= 0))
        free = settings.free_inputs(reading)
        if r <= 0 or sel.size == 0:
            continue
        x = np.column_stack([ds[a].values[sel] for a in free])
        targets = {str(c): ds["claim_margin"].values[sel, k] for k, c in enumerate(ds["claim"].values)}
        targets[HOLDING] = table["claims_holding"].to_numpy(float)[sel]
        for target, y in targets.items():
            if np.isfinite(y).all():
                with warnings.catch_warnings():  # σ of a single trajectory: NaN, said in the docstring
                    warnings.simplefilter("ignore", RuntimeWarning)
                    si = morris.analyze(settings.problem(reading), x, np.asarray(y, dtype=float),
                                        num_levels=settings.levels, num_resamples=100, seed=settings.seed)
                values = {a: (float(si["mu_star"][i]), float(si["mu"][i]), float(si["sigma"][i]))
                          for i, a in enumerate(free)}
            else:
                values = {a: (np.nan, np.nan, np.nan) for a in free}
            for a, (mu_star, mu, sigma) in values.items():
                rows.append({"reading": reading, "target": target, "input": a, "mu_star": mu_star, "mu": mu,
                             "sigma": sigma})
    return pd.DataFrame(rows, columns=["reading", "target", "input", "mu_star", "mu", "sigma"])


def deciding_inputs(indices: pd.DataFrame, reading: str = "spec") -> pd.DataFrame:
    """Per claim of a reading, the input with the largest μ* of its margin (claims whose margin never moves, μ* = 0
    everywhere, have none), and the inputs ranked by how many claims they decide."""
    sel = indices[(indices["reading"] == reading) & (indices["target"] != HOLDING) & indices["mu_star"].notna()]
    sel = sel[sel.groupby("target")["mu_star"].transform("max") > 0]
    top = sel.loc[sel.groupby("target")["mu_star"].idxmax()] if len(sel) else sel
    return top[["target", "input", "mu_star", "sigma"]].reset_index(drop=True)


def family_summary(ds: xr.Dataset, settings: ModelFamilySettings, indices: pd.DataFrame) -> dict[str, Any]:
    """The best point (most claims holding; ties: most reproduced, then the first) against the max-over-design null,
    each reading's default point and the claims whose verdict it changes against SPEC's, and the deciding inputs."""
    ids = [str(c) for c in ds["claim"].values]
    table = family_table(ds)
    order = table.sort_values(["claims_holding", "claims_reproduced"], ascending=False, kind="stable")
    best = order.index[0]
    pos = list(ds["point"].values).index(best)
    null = best_point_null(ds["claim_null_met"].values.astype(float), float(table.loc[best, "claims_holding"]))
    verdicts = ds["claim_verdict"].values
    readings = {}
    spec = anchor(ds, "spec")
    for reading, r in settings.readings:
        k = anchor(ds, reading)
        if k is None:
            continue
        changed = [] if spec is None or k == spec else [
            {"claim": cid, "spec": str(verdicts[spec, j]), "reading": str(verdicts[k, j])}
            for j, cid in enumerate(ids) if verdicts[spec, j] != verdicts[k, j]]
        readings[reading] = {"trajectories": r, "points": int((ds["reading"].values == reading).sum()),
                             "default_holding": int(table["claims_holding"].iloc[k]),
                             "default_reproduced": int(table["claims_reproduced"].iloc[k]),
                             "holding_range": [int(table.loc[table["reading"] == reading, "claims_holding"].min()),
                                               int(table.loc[table["reading"] == reading, "claims_holding"].max())],
                             "verdicts_changed": changed}
    decide = deciding_inputs(indices)
    ranking = decide["input"].value_counts()
    return {
        "points": int(len(table)), "claims": ids, "readings": readings, "best_point": int(best),
        "best_reading": str(table.loc[best, "reading"]),
        "best_inputs": {a: float(table.loc[best, a]) for a in FAMILY_INPUTS},
        "best_holding": int(table.loc[best, "claims_holding"]),
        "best_reproduced": int(table.loc[best, "claims_reproduced"]),
        "best_assessed": int(table.loc[best, "claims_assessed"]),
        "best_claims_holding": [cid for cid, m in zip(ids, ds["claim_met"].values[pos], strict=True) if m == 1],
        "null_best_mean": null["null_mean"], "null_best_low": null["null_low"], "null_best_high": null["null_high"],
        "p_best": null["p"], "null_draws": null["draws"], "beyond_null": bool(null["p"] < settings.alpha),
        "holding_range": [int(table["claims_holding"].min()), int(table["claims_holding"].max())],
        "deciding_inputs": [{"input": str(a), "claims": int(n)} for a, n in ranking.items()],
        "decided_by": {str(r.target): str(r.input) for r in decide.itertuples()},
        "method": "max-over-design null: per draw, each claim's criterion on its own permuted data (claims without a "
                  "null keep their observed criterion; exact chances drawn as Bernoulli), counted per point, the "
                  "best point's count kept; p = (1 + #{best null count ≥ observed best}) / (B + 1)",
    }

