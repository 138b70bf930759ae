"""Rule model_cube: gather the per-speed model RQA into results/rqa/model.nc (SPEC §10)."""

from bearingrqa.cube import model_cube, provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "model_cube")
cube = model_cube([read_cube(p) for p in snakemake.input])
cube.attrs.update(provenance_attrs(snakemake.config, data_source="model"))
write_cube(cube, snakemake.output[0])
log.info("cube %s: %s", snakemake.output[0], dict(cube.sizes))
