"""Rule calibrated (target `snakemake -j2 calibrated`, issue 29): where the model family's best point holds more
model claims than the max-over-design null allows, the full model sweep and model RQA at that point (the
calibrated model), its model claims judged by the ledger beside the default model's
(results/claims/calibrated.{csv,md,json}); where it does not, the files say so and nothing is simulated."""

import json
from pathlib import Path

from bearingrqa.atomic import write_text
from bearingrqa.claims import ClaimSettings, calibrated_model, calibrated_point, ledger_records, write_ledger
from bearingrqa.cube import provenance_attrs
from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "calibrated")
cfg = dict(snakemake.params.items())
family = json.loads(Path(snakemake.input.family).read_text())
default = json.loads(Path(snakemake.input.default).read_text())["claims"]
stem = snakemake.output.json[: -len(".json")]
meta = {"data_source": "model", "scope": "model", "config_hash": provenance_attrs(cfg)["config_hash"],
        "best_point": family["best_point"], "best_reading": family["best_reading"],
        "best_inputs": family["best_inputs"], "p_best": family["p_best"], "beyond_null": family["beyond_null"]}
if not family["beyond_null"]:
    why = (f"the family's best point ({family['best_holding']} of {len(family['claims'])} model claims) is within "
           f"the max-over-design null (chance {family['null_best_mean']:.1f}, p = {family['p_best']:.3g}): no "
           "calibrated model is run")
    write_text(Path(stem + ".json"), json.dumps({**meta, "run": False, "reason": why, "claims": {}}, indent=1) + "\n")
    write_text(Path(stem + ".csv"), "id,default_verdict,calibrated_verdict\n")
    write_text(Path(stem + ".md"), f"# The calibrated model\n\nNot run: {why}.\n")
    log.info("not run: %s", why)
else:
    log.info("calibrated model at point %d: %s", family["best_point"], calibrated_point(family))
    table, outcomes = calibrated_model(cfg, family, ClaimSettings.from_params(cfg["claims"]))
    write_ledger(ledger_records(table, outcomes), Path(stem), {**meta, "run": True})
    doc = json.loads(Path(stem + ".json").read_text())
    rows = [(cid, default.get(cid, {}).get("verdict", "—"), rec["verdict"]) for cid, rec in doc["claims"].items()]
    side = "\n".join(f"| {c} | {a} | {b} |" for c, a, b in rows)
    text = Path(stem + ".md").read_text()
    write_text(Path(stem + ".md"), f"# The calibrated model beside the default\n\n| claim | default | calibrated |\n"
                                   f"|---|---|---|\n{side}\n\n{text}")
    log.info("calibrated: %d of %d model claims reproduced (default: %d)", sum(r[2] == "reproduced" for r in rows),
             len(rows), sum(r[1] == "reproduced" for r in rows))
