"""Rule monitoring_table: gather the batches' per-window features into one row per recording (window mean and std of
every feature beside the manifest's columns): results/monitoring/features.csv and .nc."""

from bearingrqa.atomic import write_text
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.monitoring import feature_table, table_dataset

log = setup_rule_logging(snakemake.log[0], "monitoring_table")
table = feature_table(read_cube(path) for path in snakemake.input)
table = table.sort_index()
write_text(snakemake.output.csv, table.to_csv(float_format="%.10g"))
attrs = provenance_attrs(snakemake.config, data_source=snakemake.params.data_source)
attrs["description"] = "per recording: window mean and std of the RQA quantifiers and classical indicators (SPEC §14)"
write_cube(table_dataset(table, attrs), snakemake.output.nc)
log.info("%d recordings × %d columns (%d feature columns) -> %s", *table.shape,
         sum(c.endswith(("_mean", "_std")) for c in table.columns), snakemake.output.csv)
