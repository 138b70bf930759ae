"""Rule rqa_recording: fixed-rate recurrence plot and RQA of every window of one recording (SPEC §8–§9),
reading the windows a block at a time."""

from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.experiment import rqa_windows_file
from bearingrqa.logs import setup_rule_logging
from bearingrqa.rqa import RQASettings

log = setup_rule_logging(snakemake.log[0], "rqa")
ds, windows_attrs = rqa_windows_file(snakemake.input[0], RQASettings.from_config(snakemake.config), snakemake.threads)
ds.attrs.update({k: v for k, v in windows_attrs.items() if k.startswith("meta_") or k == "embedding_method"})
ds.attrs.update(provenance_attrs(dict(snakemake.params.items())))
write_cube(ds, snakemake.output[0])
log.info("%s: %d windows, DET %.3f, ENTR %.3f (window means)", snakemake.wildcards.rec, ds.sizes["window"],
         float(ds["DET"].mean()), float(ds["ENTR"].mean()))
