"""The claims across damping laws: every model-class claim at every point of the damping-law scan, and the
max-over-laws null of the best law's count.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.claims import criteria as K
from bearingrqa.claims.catalogue import MODEL_CLAIMS
from bearingrqa.claims.ledger import evaluate
from bearingrqa.claims.registry import ClaimData
from bearingrqa.claims.settings import SCAN_AXES, ClaimSettings


def point_claims(data: ClaimData, settings: ClaimSettings, key: int = 0) -> dict[str, np.ndarray]:
    """The model-class claims at one scan point: ``met`` (claim; 1/0/NaN), ``reproduced`` (claim; 1/0), ``p``
    (claim) and ``null_met`` (claim, draw; a claim without a null repeats its observed criterion)."""
    _, outs = evaluate(data, settings, MODEL_CLAIMS)
    b = settings.permutations
    met = np.array([np.nan if o.criterion_met is None else float(o.criterion_met) for o in outs.values()])
    null = np.empty((len(outs), b))
    rng = settings.rng("scan-exact", key)  # the exact chances' Bernoulli draws, each scan point its own
    for k, o in enumerate(outs.values()):
        if o.null_met is not None and o.null_met.size == b:
            null[k] = o.null_met
        elif np.isfinite(o.chance_pass) and o.n_null == 0:  # exact chance: Bernoulli draws
            null[k] = rng.random(b) < o.chance_pass
        else:
            null[k] = 0.0 if np.isnan(met[k]) else met[k]
    return {"met": met, "reproduced": np.array([float(o.verdict == K.REPRODUCED) for o in outs.values()]),
            "p": np.array([o.p_value for o in outs.values()]), "null_met": null,
            "verdict": np.array([o.verdict for o in outs.values()], dtype=object)}


def best_law_null(null_met: np.ndarray, observed_best: float, level: float = 0.95) -> dict[str, float]:
    """Max-over-laws null: per draw, the count of claims whose null draw meets the criterion at each law, then the
    best law's count. ``null_met`` (law, claim, draw). Returns mean, band and p of the observed best count."""
    counts_ = np.nansum(null_met, axis=1)  # law, draw
    best = counts_.max(axis=0)
    tail = (1 - level) / 2
    lo, hi = np.quantile(best, [tail, 1 - tail])
    p = (1 + np.sum(best >= observed_best - 1e-9)) / (best.size + 1)
    return {"null_mean": float(best.mean()), "null_low": float(lo), "null_high": float(hi), "p": float(p),
            "draws": int(best.size)}


def laws_table(points: pd.DataFrame, met: np.ndarray, reproduced: np.ndarray, claim_ids: Sequence[str]
               ) -> pd.DataFrame:
    """One row per law (the scan point's axes): claims assessed, holding (criterion met) and reproduced."""
    t = points.copy()
    t["claims_assessed"] = np.isfinite(met).sum(axis=1)
    t["claims_holding"] = np.nansum(met, axis=1).astype(int)
    t["claims_reproduced"] = np.nansum(reproduced, axis=1).astype(int)
    for k, cid in enumerate(claim_ids):
        t[f"{cid}_met"] = met[:, k]
    return t


def damping_laws(scan) -> tuple[pd.DataFrame, dict[str, Any]]:
    """The claims across damping laws from the gathered scan (``claim_met``, ``claim_reproduced``,
    ``claim_null_met`` per point): the table of :func:`laws_table` and a summary with the best law (most claims
    holding; ties: most reproduced, then the first) read against the max-over-laws null."""
    ids = [str(c) for c in scan["claim"].values]
    points = pd.DataFrame({a: scan[a].values for a in SCAN_AXES}, index=pd.Index(scan["point"].values, name="point"))
    met, rep = scan["claim_met"].values, scan["claim_reproduced"].values
    table = laws_table(points, met, rep, ids)
    order = table.sort_values(["claims_holding", "claims_reproduced"], ascending=False, kind="stable")
    best = order.index[0]
    null = best_law_null(scan["claim_null_met"].values.astype(float), float(table.loc[best, "claims_holding"]))
    holding = [cid for cid, m in zip(ids, met[list(scan["point"].values).index(best)], strict=True) if m == 1]
    summary = {
        "laws": int(len(table)), "claims": ids, "best_point": int(best),
        "best_law": {a: float(table.loc[best, a]) for a in SCAN_AXES},
        "best_holding": int(table.loc[best, "claims_holding"]),
        "best_reproduced": int(table.loc[best, "claims_reproduced"]),
        "best_assessed": int(table.loc[best, "claims_assessed"]), "best_claims_holding": holding,
        "null_best_mean": null["null_mean"], "null_best_low": null["null_low"], "null_best_high": null["null_high"],
        "p_best": null["p"], "null_draws": null["draws"],
        "holding_range": [int(table["claims_holding"].min()), int(table["claims_holding"].max())],
        "method": "max-over-laws null: per draw, each claim's criterion on its own permuted data (claims without a "
                  "null keep their observed criterion; exact chances drawn as Bernoulli), counted per law, the "
                  "best law's count kept; p = (1 + #{best null count ≥ observed best}) / (B + 1)",
    }
    return table, summary
