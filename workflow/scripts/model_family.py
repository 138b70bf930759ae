"""Rule model_family: the family's evidence gathered and every point's model claims judged by the ledger
(results/claims/model_family.nc), the design table with the claims
holding per point (model_family.{csv,md}), the Morris indices (model_family_morris.csv), the best point against
the max-over-design null (model_family.json) and the two figures (issue 29)."""

import json

from bearingrqa.atomic import write_text
from bearingrqa.claims import (
    ClaimSettings,
    ModelFamilySettings,
    family_summary,
    family_table,
    gather,
    judge_points,
    morris_indices,
)
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import family_counts_figure, morris_figure, save_figure
from bearingrqa.tables import write_table

log = setup_rule_logging(snakemake.log[0], "model_family")
cfg = dict(snakemake.params.items())
settings = ModelFamilySettings.from_config(cfg)
evidence = gather([read_cube(p) for p in snakemake.input])
ds = judge_points(evidence, settings, ClaimSettings.from_params(cfg["claims"]))
ds.attrs.update(provenance_attrs(snakemake.config, data_source="model"))
table = family_table(ds)
indices = morris_indices(ds, settings)
summary = family_summary(ds, settings, indices)
write_cube(ds, snakemake.output.nc)
write_table(table, snakemake.output.csv[: -len(".csv")], decimals=4, caption=(
    f"The model family (issue 29): per point its structural reading, Morris trajectory (−1: the reading's default "
    f"point) and inputs, the model claims assessed, holding and reproduced, and each claim's criterion. RIC "
    f"{ds.attrs['ric_um']} µm, speeds {' '.join(f'{s:g}' for s in ds['speed'].values)} Hz. Best point "
    f"{summary['best_point']}: {summary['best_holding']} holding; chance at the best of {summary['points']} points "
    f"{summary['null_best_mean']:.1f} (95 % band {summary['null_best_low']:.0f}–{summary['null_best_high']:.0f}), "
    f"p = {summary['p_best']:.3g}."))
write_table(indices, snakemake.output.morris[: -len(".csv")], decimals=4, caption=(
    "Morris screening (SALib) of the model family: μ*, μ and σ of each model claim's relative margin, and of the "
    "count of claims holding, per input and structural reading."))
write_text(snakemake.output.json, json.dumps(summary, indent=1) + "\n")
save_figure(family_counts_figure(table, summary), [snakemake.output.png, snakemake.output.pdf])
save_figure(morris_figure(indices), [snakemake.output.morris_png, snakemake.output.morris_pdf])
log.info("best point %d (%s): %d of %d claims holding; chance at the best of %d points %.1f (band %.0f-%.0f), "
         "p = %.3g", summary["best_point"], summary["best_reading"], summary["best_holding"], len(summary["claims"]),
         summary["points"], summary["null_best_mean"], summary["null_best_low"], summary["null_best_high"],
         summary["p_best"])
for name, r in summary["readings"].items():
    log.info("reading %s: default point holds %d; verdicts changed against spec: %s", name, r["default_holding"],
             "; ".join(f"{c['claim']} {c['spec']} -> {c['reading']}" for c in r["verdicts_changed"]) or "none")
log.info("deciding inputs: %s", ", ".join(f"{d['input']} ({d['claims']})" for d in summary["deciding_inputs"]))
