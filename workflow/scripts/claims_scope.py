"""Rules claims_model and claims_experiment: the claims of one branch (SPEC §15; bearingrqa.claims, scope
``model`` or ``experiment``) evaluated on that branch's outputs alone, so a change of the other branch reruns neither
them nor the report pages that show them: results/claims/scope_{model,experiment}.{csv,md,json} (the model's also
writes the evidence it read, results/claims/model_evidence.nc)."""

import json

import pandas as pd

from bearingrqa.claims import REGISTRY, ClaimData, ClaimSettings, evaluate, ledger_records, model_evidence, write_ledger
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging

scope = snakemake.params.scope
log = setup_rule_logging(snakemake.log[0], f"claims_{scope}")
settings = ClaimSettings.from_params(snakemake.params.claims)
inp = snakemake.input
if scope == "model":
    evidence = model_evidence([read_cube(p) for p in inp.sims], read_cube(inp.model_cube), settings.permutations,
                              settings.rng("model-evidence"))
    evidence.attrs.update(provenance_attrs(snakemake.params.claims, data_source="model"))
    write_cube(evidence, snakemake.output.evidence)
    data = ClaimData(model=evidence)
else:
    data = ClaimData(
        experiment=read_cube(inp.cube), vertices=read_cube(inp.vertices), significance=read_cube(inp.significance),
        chance={doc["page"]: doc for doc in (json.loads(open(p).read()) for p in inp.chance)},
        features=pd.read_csv(inp.features), comparisons=pd.read_csv(inp.comparisons),
        data_source=snakemake.params.data_source)
source = "model" if scope == "model" else snakemake.params.data_source
ids = [cid for cid, c in REGISTRY.items() if c.scope == scope]
table, outcomes = evaluate(data, settings, ids, judge_fragility=True)
meta = {"data_source": source, "alpha": settings.alpha, "scope": scope,
        "config_hash": provenance_attrs(snakemake.params.claims)["config_hash"]}
write_ledger(ledger_records(table, outcomes), snakemake.output.json[: -len(".json")], meta)
for row in table.itertuples():
    log.info("%s (%s): %s — %s", row.id, row.evidence, row.verdict, row.statistic if row.statistic != "—"
             else row.reason)
