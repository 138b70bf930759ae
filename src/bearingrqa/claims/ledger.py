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
from bearingrqa.claims.fragility import flips_text, tolerance_fragility
from bearingrqa.claims.registry import EVALUATION_ERRORS, STUDY, Claim, ClaimData, unmet_need
from bearingrqa.claims.settings import ClaimSettings
from bearingrqa.experiment import PROVENANCE, REAL_DATA_NEEDED

COLUMNS = ("id", "section", "evidence", "claim", "criterion", "statistic", "chance", "p_or_interval", "verdict",
           "robustness", "margin", "margin_rel", "flips_at", "best_chance", "standing", "finding", "reading", "kind",
           "reason", "outputs", "figure", "page")
RIG_INPUT = "rig input"


def rig_inputs(claim: Claim, data: ClaimData) -> list[str]:
    """The configured or printed rig quantities the claim's statistic reads, on the virtual rig's data (none on
    measured data, or for a claim that reads only the model's response)."""
    if claim.evidence != "experiment" or data.experiment_class == "measured":
        return []
    return [q for q in claim.reads if PROVENANCE.get(q, "undeclared") != "model"]  # undeclared: an error below


def evidence_class(claim: Claim, data: ClaimData) -> str:
    if rig_inputs(claim, data):
        return RIG_INPUT
    return data.experiment_class if claim.evidence == "experiment" else claim.evidence


def circular(out: K.Outcome, inputs: list[str]) -> K.Outcome:
    """The outcome of a claim that reads what the rig was given: its statistic stays, its verdict is 'circular'."""
    undeclared = [q for q in inputs if q not in PROVENANCE]
    if undeclared:
        raise KeyError(f"rig quantities without a declared provenance: {undeclared}")
    given = ", ".join(f"{q} ({PROVENANCE[q]})" for q in inputs)
    needed = "; ".join(sorted({REAL_DATA_NEEDED.get(q, q) for q in inputs}))
    out.verdict = K.CIRCULAR
    out.reason = f"circular: the rig was given this ({given}); judging it needs {needed}"
    return out


def p_or_interval(out: K.Outcome) -> str:
    parts = []
    if np.isfinite(out.p_value):
        parts.append(f"p = {out.p_value:.3g}")
    if out.interval is not None:
        lo, hi = out.interval
        parts.append(f"{out.interval_what or '95 % interval'}: [{lo:.3g}, {hi:.3g}]")
    return "; ".join(parts) or "—"


def evaluate(data: ClaimData, settings: ClaimSettings, ids: Iterable[str] | None = None,
             judge_fragility: bool = False) -> tuple[pd.DataFrame, dict[str, K.Outcome]]:
    """Every claim (or ``ids``) on ``data``: the ledger table (one row per claim, :data:`COLUMNS`) and the
    outcomes. A claim whose evaluation fails on this run's data is 'not assessed' with the error as the reason; one
    whose statistic reads a configured or printed rig quantity is 'circular'. With ``judge_fragility`` every
    computed verdict is re-judged under the strict and lenient tolerances (:mod:`bearingrqa.claims.fragility`)."""
    rows, outcomes = [], {}
    for cid in ids or REGISTRY:
        c = REGISTRY[cid]
        reason = unmet_need(c, data)
        try:
            out = K.not_assessed(reason) if reason else c.evaluate(data, settings)
        except EVALUATION_ERRORS as err:  # a layout it cannot read
            out = K.not_assessed(f"cannot be evaluated on this run's outputs ({type(err).__name__}: {err})")
        inputs = rig_inputs(c, data)
        if inputs and out.verdict != K.NOT_ASSESSED:
            circular(out, inputs)
        fragile = (tolerance_fragility(c, data, settings, out.verdict) if judge_fragility
                   else {"robustness": "—", "flips": []})
        out.extra["flips"] = fragile["flips"]
        outcomes[cid] = out
        shown = out.verdict != K.NOT_ASSESSED
        m_abs, m_rel = K.margin(out)
        rows.append({
            "id": cid, "section": c.section, "evidence": evidence_class(c, data), "claim": c.paraphrase,
            "criterion": c.criterion_text(settings),
            "statistic": out.statistic_text if shown else "—",
            "chance": out.chance_text if shown else "—",
            "p_or_interval": p_or_interval(out) if shown else "—",
            "verdict": out.verdict, "robustness": fragile["robustness"],
            "margin": _rounded(m_abs), "margin_rel": _rounded(m_rel), "flips_at": flips_text(fragile["flips"]),
            "best_chance": _rounded(out.best_chance), "standing": c.standing, "finding": c.finding,
            "reading": c.reading, "kind": c.kind, "reason": out.reason, "outputs": " ".join(c.outputs),
            "figure": c.figure, "page": c.page,
        })
    return pd.DataFrame(rows, columns=list(COLUMNS)), outcomes


def _rounded(value: float) -> float:
    """A number of the table to 4 significant digits (NaN kept): what a reader compares."""
    return float(f"{value:.4g}") if np.isfinite(value) else value


def counts(table: pd.DataFrame) -> pd.DataFrame:
    """The study's claims (``standing`` study): verdicts (columns, in :data:`criteria.LEDGER_VERDICTS` order, plus
    ``all``) per evidence class (rows, plus ``all``). Claims beyond the study are counted apart
    (:func:`standing_counts`)."""
    if "standing" in table:
        table = table[table["standing"] == STUDY]
    t = pd.crosstab(table["evidence"], table["verdict"], margins=True, margins_name="all")
    cols = [v for v in K.LEDGER_VERDICTS if v in t.columns] + ["all"]
    return t.reindex(columns=cols, fill_value=0)


def robustness_counts(table: pd.DataFrame) -> pd.DataFrame:
    """The study's computed verdicts per evidence class, robust and fragile apart."""
    t = table[(table["standing"] == STUDY) & table["robustness"].isin(["robust", "fragile"])]
    out = pd.crosstab(t["evidence"], t["robustness"], margins=True, margins_name="all")
    return out.reindex(columns=[c for c in ("robust", "fragile", "all") if c in out.columns], fill_value=0)


def standing_counts(table: pd.DataFrame) -> pd.DataFrame:
    """Verdicts of the claims beyond the study (what the report adds), apart from the study's counts."""
    t = table[table["standing"] != STUDY]
    return pd.crosstab(t["standing"], t["verdict"]) if len(t) else pd.DataFrame()


def findings(table: pd.DataFrame) -> pd.DataFrame:
    """One row per independent finding of the study (claims that read one statistic form one): its claims, their
    verdicts, and the finding's verdict (theirs where they agree, else 'mixed')."""
    t = table[table["standing"] == STUDY]
    rows = []
    for finding, grp in t.groupby("finding", sort=False):
        verdicts = list(dict.fromkeys(grp["verdict"]))
        rows.append({"finding": finding, "claims": " ".join(grp["id"]), "n_claims": len(grp),
                     "verdicts": "; ".join(f"{r.id}: {r.verdict}" for r in grp.itertuples()),
                     "verdict": verdicts[0] if len(verdicts) == 1 else "mixed"})
    return pd.DataFrame(rows, columns=["finding", "claims", "n_claims", "verdicts", "verdict"])


def finding_counts(table: pd.DataFrame) -> pd.Series:
    """The independent findings per verdict."""
    return findings(table)["verdict"].value_counts().reindex([*K.LEDGER_VERDICTS, "mixed"], fill_value=0)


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
    """``stem``.csv (the ledger: :data:`COLUMNS`), .md (the counts — per evidence class, robust and fragile, per
    independent finding, beyond the study — the groups of shared statistics, then the claims by section) and .json
    (the records with the counts and ``meta``)."""
    from bearingrqa.atomic import write_text

    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame([{c: rec.get(c, "") for c in COLUMNS} for rec in records.values()], columns=list(COLUMNS))
    csv = stem.with_suffix(".csv")
    write_text(csv, table.to_csv(index=False))
    cnt, rob, beyond, found = counts(table), robustness_counts(table), standing_counts(table), findings(table)
    shared = found[found["n_claims"] > 1]
    md = [f"# The study's claims: {len(table)} entries ({meta.get('data_source', '?')} data)", "",
          "## Verdicts per evidence class (the study's claims)", "", cnt.to_markdown(), "",
          "## Robust and fragile verdicts (re-judged with every tolerance's strict and lenient value)", "",
          rob.to_markdown() if len(rob) else "none", "",
          f"## Independent findings: {len(found)} (claims that read one statistic count once)", "",
          finding_counts(table).to_frame("findings").to_markdown(), "",
          "## Claims that share a statistic", "",
          shared[["finding", "claims", "verdicts"]].to_markdown(index=False) if len(shared) else "none", "",
          "## Beyond the study (counted apart)", "", beyond.to_markdown() if len(beyond) else "none", ""]
    for section, grp in sorted(table.groupby("section"), key=lambda kv: section_key(kv[0])):
        md += [f"## §{section}", "", grp[["id", "evidence", "claim", "criterion", "statistic", "chance",
                                          "p_or_interval", "verdict", "robustness", "margin"]].to_markdown(index=False),
               ""]
    write_text(stem.with_suffix(".md"), "\n".join(md))
    doc = {**meta, "counts": json.loads(cnt.to_json()), "robustness_counts": json.loads(rob.to_json()),
           "finding_counts": {k: int(v) for k, v in finding_counts(table).items()},
           "findings": found.to_dict(orient="records"),
           "beyond_counts": json.loads(beyond.to_json()) if len(beyond) else {}, "claims": records}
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
    configuration's tolerances, and notes: beyond the study, the rig quantities it reads, the statistic it shares,
    the reading judged): the body of docs/claims.md."""
    def cell(text: str) -> str:
        return str(text).replace("|", "\\|")

    lines = ["| id | § | evidence | kind | claim (paraphrased) | criterion (written before the result) | notes |",
             "|---|---|---|---|---|---|---|"]
    for cid, c in REGISTRY.items():
        notes = [c.standing] if c.standing != STUDY else []
        notes += [f"reads {', '.join(c.reads)} (rig: {', '.join(PROVENANCE.get(q, '?') for q in c.reads)})"] * bool(
            c.reads)
        notes += [f"shares: {c.group}"] * bool(c.group) + [f"reading: {c.reading}"] * bool(c.reading)
        lines.append(f"| {cid} | {c.section} | {c.evidence} | {c.kind} | {cell(c.paraphrase)} | "
                     f"{cell(c.criterion_text(settings))} | {cell('; '.join(notes))} |")
    return "\n".join(lines)
