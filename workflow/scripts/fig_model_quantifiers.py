"""Rule fig_model_quantifiers: Figs 7.21–7.32, each model quantifier (window mean) against RIC, one line per
speed, from results/rqa/model.nc."""

from bearingrqa.cube import read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import model_quantifier_figure, save_figure

log = setup_rule_logging(snakemake.log[0], "fig_model_quantifiers")
cube = read_cube(snakemake.input[0])
first = int(snakemake.params.first_figure)
for k, name in enumerate(snakemake.params.quantifiers):
    fig = model_quantifier_figure(cube, name, figure_number=f"7.{first + k}")
    save_figure(fig, [snakemake.output.png[k], snakemake.output.pdf[k]])
    log.info("%s -> %s", name, snakemake.output.png[k])
