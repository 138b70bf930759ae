"""Snakemake script: bifurcation cube and Figs 7.2–7.6 from the per-speed simulation cubes."""

from bearingrqa.cube import read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.model import bifurcation_dataset
from bearingrqa.plots import bifurcation_figure, save_figure

log = setup_rule_logging(snakemake.log[0], "bifurcation")

sims = [read_cube(p) for p in snakemake.input.sims]
bif = bifurcation_dataset(sims, snakemake.config)
write_cube(bif, snakemake.output.cube)
log.info("wrote %s", snakemake.output.cube)
speeds = [float(s) for s in bif["speed"].values]
for k, speed in enumerate(speeds):
    fig = bifurcation_figure(bif, speed, figure_number=f"7.{2 + k}")
    save_figure(fig, [snakemake.output.png[k], snakemake.output.pdf[k]])
    log.info("speed %g Hz: %s", speed, snakemake.output.png[k])
