"""Rule claims_damping_laws: every model-class claim of the ledger at every damping law of the scan: the table
(results/claims/damping_laws.{csv,md}), the best law against the max-over-laws null (damping_laws.json) and the
figure (results/figures/claims_damping_laws.{png,pdf})."""

import json

from bearingrqa.atomic import write_text
from bearingrqa.claims import damping_laws
from bearingrqa.cube import read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import damping_laws_figure, save_figure
from bearingrqa.tables import write_table

log = setup_rule_logging(snakemake.log[0], "claims_damping_laws")
scan = read_cube(snakemake.input.scan)
table, summary = damping_laws(scan)
law = snakemake.params.damping
default = {"c0_Ns_per_m": float(law["c0_Ns_per_m"]), "k_ric": float(law["k_ric"])}
summary["model_law"] = default
write_text(snakemake.output.json, json.dumps(summary, indent=1, default=float))
best = ", ".join(f"{k} = {v:g}" for k, v in summary["best_law"].items())
write_table(table, snakemake.output.csv[: -len(".csv")], decimals=3, caption=(
    f"Model-class claims of the study (SPEC §15) at each of the {summary['laws']} damping laws of the scan: assessed, "
    f"holding (criterion met) and reproduced (met beyond chance), and each claim's criterion (1 / 0 / NaN). Best "
    f"law: {best} with {summary['best_holding']} of {len(summary['claims'])} claims holding; chance alone, at the "
    f"best of {summary['laws']} laws: {summary['null_best_mean']:.1f} (95 % band {summary['null_best_low']:.0f}–"
    f"{summary['null_best_high']:.0f}), p = {summary['p_best']:.3g}. Model data, not measurements."))
save_figure(damping_laws_figure(table, summary, default), [snakemake.output.png, snakemake.output.pdf])
log.info("best law %s: %d of %d claims hold (null best %.1f, band %.0f–%.0f, p = %.3g)", best,
         summary["best_holding"], len(summary["claims"]), summary["null_best_mean"], summary["null_best_low"],
         summary["null_best_high"], summary["p_best"])
