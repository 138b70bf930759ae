"""The claims ledger as a table: evaluate the registry (:mod:`bearingrqa.claims.catalogue`) on a run's outputs, each
claim's needs checked first; write ``claims.csv`` / ``.md`` / ``.json`` and count the verdicts per evidence class.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.claims import criteria as K
from bearingrqa.claims.catalogue import REGISTRY
from bearingrqa.claims.registry import Claim, ClaimData, unmet_need
from bearingrqa.claims.settings import ClaimSettings

COLUMNS = ("id", "section", "evidence", "claim", "criterion", "statistic", "chance", "p_or_interval", "verdict",
           "kind", "reason", "outputs", "figure", "page")


def evidence_class(claim: Claim, data: ClaimData) -> str:
    return data.experiment_class if claim.evidence == "experiment" else claim.evidence


def p_or_interval(out: K.Outcome) -> str:
    parts = []
    if np.isfinite(out.p_value):
        parts.append(f"p = {out.p_value:.3g}")
    if out.interval is not None:
        lo, hi = out.interval
        parts.append(f"{out.interval_what or '95 % interval'}: [{lo:.3g}, {hi:.3g}]")
    return "; ".join(parts) or "—"


def evaluate(data: ClaimData, settings: ClaimSettings, ids: Iterable[str] | None = None
             ) -> tuple[pd.DataFrame, dict[str, K.Outcome]]:
    """Every claim (or ``ids``) on ``data``: the ledger table (one row per claim, :data:`COLUMNS`) and the
    outcomes. A claim whose evaluation fails on this run's data is 'not assessed' with the error as the reason."""
    rows, outcomes = [], {}
    for cid in ids or REGISTRY:
        c = REGISTRY[cid]
        reason = unmet_need(c, data)
        try:
            out = K.not_assessed(reason) if reason else c.evaluate(data, settings)
        except (KeyError, ValueError, IndexError, TypeError, ZeroDivisionError) as err:  # a layout it cannot read
            out = K.not_assessed(f"cannot be evaluated on this run's outputs ({type(err).__name__}: {err})")
        outcomes[cid] = out
        rows.append({
            "id": cid, "section": c.section, "evidence": evidence_class(c, data), "claim": c.paraphrase,
            "criterion": c.criterion_text(settings),
            "statistic": out.statistic_text if out.verdict != K.NOT_ASSESSED else "—",
            "chance": out.chance_text if out.verdict != K.NOT_ASSESSED else "—",
            "p_or_interval": p_or_interval(out) if out.verdict != K.NOT_ASSESSED else "—",
            "verdict": out.verdict, "kind": c.kind, "reason": out.reason, "outputs": " ".join(c.outputs),
            "figure": c.figure, "page": c.page,
        })
    return pd.DataFrame(rows, columns=list(COLUMNS)), outcomes


def counts(table: pd.DataFrame) -> pd.DataFrame:
    """Verdicts (columns, in :data:`criteria.VERDICTS` order, plus ``all``) per evidence class (rows, plus
    ``all``)."""
    t = pd.crosstab(table["evidence"], table["verdict"], margins=True, margins_name="all")
    cols = [v for v in K.VERDICTS if v in t.columns] + ["all"]
    return t.reindex(columns=cols, fill_value=0)


def section_key(section: str) -> tuple:
    first = section.split(",")[0].strip()
    return tuple(int(p) if p.isdigit() else 0 for p in first.split("."))


def ledger_records(table: pd.DataFrame, outcomes: dict[str, K.Outcome]) -> dict[str, dict[str, Any]]:
    """Every claim's ledger row and its outcome's numbers as one JSON-safe record, by id (the row's words win:
    ``statistic`` is the statistic in words, ``statistic_value`` its number)."""
    rows = table.set_index("id")
    return {cid: _jsonable({**o.as_dict(), "statistic_value": o.statistic, "id": cid, **rows.loc[cid].to_dict()})
            for cid, o in outcomes.items()}


def merge_records(*parts: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """The records of several ledger jobs as one ledger, in the registry's order."""
    merged = {cid: rec for part in parts for cid, rec in part.items()}
    return {cid: merged[cid] for cid in REGISTRY if cid in merged}


def write_ledger(records: dict[str, dict[str, Any]], stem: Path, meta: dict[str, Any]) -> list[Path]:
    """``stem``.csv (the ledger: :data:`COLUMNS`), .md (counts, then the claims grouped by section) and .json (the
    records with ``counts`` and ``meta``)."""
    from bearingrqa.atomic import write_text

    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame([{c: rec.get(c, "") for c in COLUMNS} for rec in records.values()], columns=list(COLUMNS))
    csv = stem.with_suffix(".csv")
    write_text(csv, table.to_csv(index=False))
    cnt = counts(table)
    md = [f"# The study's claims: {len(table)} entries ({meta.get('data_source', '?')} data)", "",
          cnt.to_markdown(), ""]
    for section, grp in sorted(table.groupby("section"), key=lambda kv: section_key(kv[0])):
        md += [f"## §{section}", "", grp[["id", "evidence", "claim", "criterion", "statistic", "chance",
                                          "p_or_interval", "verdict"]].to_markdown(index=False), ""]
    write_text(stem.with_suffix(".md"), "\n".join(md))
    doc = {**meta, "counts": json.loads(cnt.to_json()), "claims": records}
    write_text(stem.with_suffix(".json"), json.dumps(doc, indent=1, default=float))
    return [csv, stem.with_suffix(".md"), stem.with_suffix(".json")]


def _jsonable(d: dict) -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, float) and not np.isfinite(v):
            v = None
        elif isinstance(v, np.generic):
            v = v.item()
        elif isinstance(v, tuple):
            v = list(v)
        out[k] = v
    return out


def load_ledger(path) -> dict[str, Any]:
    """The ledger's JSON (rule claims); an empty one if there is none."""
    p = Path(path) if path else None
    if p is None or not p.exists():
        return {"claims": {}, "counts": {}, "status": "no claims ledger"}
    return json.loads(p.read_text())


def registry_markdown(settings: ClaimSettings) -> str:
    """One Markdown table line per claim of the registry (id, section, evidence, kind, claim, criterion with this
    configuration's tolerances): the body of docs/claims.md."""
    def cell(text: str) -> str:
        return str(text).replace("|", "\\|")

    lines = ["| id | § | evidence | kind | claim (paraphrased) | criterion (written before the result) |",
             "|---|---|---|---|---|---|"]
    for cid, c in REGISTRY.items():
        lines.append(f"| {cid} | {c.section} | {c.evidence} | {c.kind} | {cell(c.paraphrase)} | "
                     f"{cell(c.criterion_text(settings))} |")
    return "\n".join(lines)
