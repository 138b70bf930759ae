"""Rule rqa_recording: fixed-rate recurrence plot and RQA of every window of one recording (SPEC §8–§9)."""

from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.pipeline import rqa_dataset
from bearingrqa.rqa import RQASettings

log = setup_rule_logging(snakemake.log[0], "rqa")
windows = read_cube(snakemake.input[0])
settings = RQASettings.from_config(snakemake.config)
ds = rqa_dataset(windows["acc_vertical"].values, windows.attrs["tau"], windows.attrs["m"], settings,
                 snakemake.threads)
ds.attrs.update({k: v for k, v in windows.attrs.items() if k.startswith("meta_") or k == "embedding_method"})
ds.attrs.update(provenance_attrs(dict(snakemake.params.items())))
write_cube(ds, snakemake.output[0])
log.info("%s: %d windows, DET %.3f, ENTR %.3f (window means)", snakemake.wildcards.rec, ds.sizes["window"],
         float(ds["DET"].mean()), float(ds["ENTR"].mean()))
