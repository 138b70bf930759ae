"""Rule model_significance: chance levels of the model page's three verdicts (quiet band, step near 30 µm,
quantifier minima near 30 µm) by permutation along the clearance axis (SPEC §13, issue 13)."""

import json

import pandas as pd

from bearingrqa.atomic import write_text
from bearingrqa.cube import config_hash, read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import RobustnessSettings, chance_text, model_arrays, model_chance
from bearingrqa.tables import write_table

log = setup_rule_logging(snakemake.log[0], "model_significance")
robustness = RobustnessSettings(seed=int(snakemake.params.seed), alpha=float(snakemake.params.robustness["alpha"]),
                                model_permutations=int(snakemake.params.robustness["model_permutations"]))
ric, spread, means, quants = model_arrays(read_cube(snakemake.input.bifurcation), read_cube(snakemake.input.model_cube))
entries = model_chance(ric, spread, means, robustness.model_permutations, robustness.rng("model"))
doc = {"page": "model", "alpha": robustness.alpha, "status": "ok", "config_hash": config_hash(snakemake.config),
       "entries": entries}
write_text(snakemake.output.chance, json.dumps(doc, indent=1, default=float))
rows = []
for key, e in entries.items():
    chance, p = chance_text(e)
    rows.append({"verdict": key, "statistic": e["statistic"], "observed": e.get("observed"),
                 "null_mean": e.get("null_mean"), "null_low": e.get("null_low"), "null_high": e.get("null_high"),
                 "p_value": e.get("p_value"), "chance_pass": e.get("chance_pass"),
                 "criterion_met": e.get("criterion_met"), "status": e["status"]})
    log.info("%s: %s; %s (%s)", key, chance, p, e["status"])
table = pd.DataFrame(rows).set_index("verdict")
write_table(table, snakemake.output.table[: -len(".csv")], decimals=3, caption=(
    f"Chance levels of the model verdicts: each statistic (a share) against {robustness.model_permutations} "
    f"permutations along the clearance axis (one per speed, all quantifiers alike); RIC {ric.min():g}–{ric.max():g} µm "
    f"({ric.size} values), {len(quants)} quantifiers. observed, null mean and band are shares (0–1); chance_pass: "
    "share of null draws meeting the criterion."))
