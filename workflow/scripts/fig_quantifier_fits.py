"""Rule fig_quantifier_fits: Figs 7.39–7.43, quantifier means ± std over RIC with both quadratic fits (SPEC §12)."""

from bearingrqa.cube import read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import figure_case, quantifier_fit_figure, save_figure

log = setup_rule_logging(snakemake.log[0], "fig_quantifier_fits")
result = read_cube(snakemake.input.vertices)
bearing, speed = figure_case(result)
log.info("case: bearing %s, %g Hz (the study's: Bearing 1, 10 Hz); status %s", bearing, speed,
         result.attrs.get("status"))
for k, (number, quantifier) in enumerate(snakemake.params.figures.items()):
    fig = quantifier_fit_figure(result, quantifier, bearing, speed, figure_number=number)
    save_figure(fig, [snakemake.output.png[k], snakemake.output.pdf[k]])
    log.info("Fig. %s (%s): %s", number, quantifier, snakemake.output.png[k])
