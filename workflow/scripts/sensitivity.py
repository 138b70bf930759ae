"""Rule sensitivity: Table 7.10 analogues and results/sensitivity/vertices.nc from the experiment cube (SPEC §11)."""

from pathlib import Path

from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.sensitivity import SensitivitySettings, analyse, sensitivity_table, write_tables

log = setup_rule_logging(snakemake.log[0], "sensitivity")
settings = SensitivitySettings.from_sections(snakemake.params.sensitivity, snakemake.params.clearance_classes)
cube = read_cube(snakemake.input.cube)
result = analyse(cube, settings)
if result.attrs["status"] != "ok":
    log.warning("%s (the tables and vertices.nc are written, NaN-valued)", result.attrs["status"])
if result.attrs["notes"]:
    log.info("notes: %s", result.attrs["notes"])
result.attrs.update(provenance_attrs(snakemake.config, data_source=cube.attrs.get("data_source")))
write_cube(result, snakemake.output.vertices)
written = write_tables(result, Path(snakemake.output.comparison_csv).parent)
expected = {Path(p) for p in snakemake.output}
missing = expected - set(written) - {Path(snakemake.output.vertices)}
if missing:
    raise RuntimeError(f"declared outputs not written: {sorted(map(str, missing))}")
headline = sensitivity_table(result, result.attrs["headline_fit"], "mounted")
log.info("headline (%s, mounted) overall mean %.1f %%\n%s", result.attrs["headline_fit"],
         headline.loc["mean", "mean"], headline.round(1).to_string())
