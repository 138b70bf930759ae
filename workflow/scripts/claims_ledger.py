"""Rule claims_ledger: the claims ledger (SPEC §15): the claims of both branches (rules claims_model,
claims_experiment) merged with those that need both or the model family (scope ``cross``: E4, S3–S7), evaluated here
with the same per-claim streams: results/claims/claims.csv (one row per claim: id, section, evidence, criterion,
statistic, chance, p_or_interval, verdict, robustness, margin, …), .md (the counts, the groups of shared statistics,
then the claims by thesis section) and .json (every number); the claims at a glance
(results/figures/claims_at_a_glance.{png,pdf})."""

import json

import pandas as pd

from bearingrqa.claims import (
    REGISTRY,
    ClaimData,
    ClaimSettings,
    counts,
    evaluate,
    ledger_records,
    load_ledger,
    merge_records,
    write_ledger,
)
from bearingrqa.cube import provenance_attrs, read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import claims_glance_figure, save_figure

log = setup_rule_logging(snakemake.log[0], "claims_ledger")
settings = ClaimSettings.from_params(snakemake.params.claims)
inp = snakemake.input
data = ClaimData(model=read_cube(inp.evidence), experiment=read_cube(inp.cube), features=pd.read_csv(inp.features),
                 family=read_cube(inp.family), data_source=snakemake.params.data_source)
table, outcomes = evaluate(data, settings, [cid for cid, c in REGISTRY.items() if c.scope == "cross"],
                           judge_fragility=True)
records = merge_records(*(load_ledger(p)["claims"] for p in inp.scopes), ledger_records(table, outcomes))
missing = sorted(set(REGISTRY) - set(records))
if missing:
    raise RuntimeError(f"claims missing from the ledger jobs: {missing}")
meta = {"data_source": data.data_source, "alpha": settings.alpha,
        "config_hash": provenance_attrs(snakemake.params.claims)["config_hash"]}
write_ledger(records, snakemake.output.csv[: -len(".csv")], meta)
save_figure(claims_glance_figure(records, settings.alpha), [snakemake.output.glance, snakemake.output.glance_pdf])
for row in table.itertuples():
    log.info("%s (%s): %s — %s", row.id, row.evidence, row.verdict, row.statistic if row.statistic != "—"
             else row.reason)
log.info("verdicts per evidence class:\n%s",
         counts(pd.DataFrame([{"evidence": r["evidence"], "verdict": r["verdict"]} for r in records.values()])))
log.info("%s", json.dumps({"claims": len(records)}))
