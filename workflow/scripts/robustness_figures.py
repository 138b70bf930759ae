"""Rule fig_robustness: the sensitivity against its permutation null and the study's design null, and the clearance
effect sizes against their null (issue 13)."""

import json

from bearingrqa.cube import read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import effect_size_figure, save_figure, sensitivity_null_figure

log = setup_rule_logging(snakemake.log[0], "fig_robustness")
sig = read_cube(snakemake.input.nc)
study = json.loads(open(snakemake.input.study_summary).read())
save_figure(sensitivity_null_figure(sig, study), [snakemake.output.null_png, snakemake.output.null_pdf])
save_figure(effect_size_figure(sig), [snakemake.output.eta_png, snakemake.output.eta_pdf])
log.info("wrote %s, %s", snakemake.output.null_png, snakemake.output.eta_png)
