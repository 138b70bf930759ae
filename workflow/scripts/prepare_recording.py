"""Rule prepare_recording: resample, z-score, low-pass, cut windows (SPEC §6) and embed (SPEC §7)."""

import json

from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.embedding import EmbeddingSettings
from bearingrqa.logs import setup_rule_logging
from bearingrqa.pipeline import prepare_windows, windows_dataset
from bearingrqa.recordings import read_recording
from bearingrqa.signal import Preprocessing

log = setup_rule_logging(snakemake.log[0], "prepare")
summary = json.load(open(snakemake.input.validated))
rec = read_recording(snakemake.input.recording, summary["fs_hz"])
settings = Preprocessing.from_config(snakemake.config)
embedding = EmbeddingSettings.from_config(snakemake.config, "experiment")
windows, result = prepare_windows(rec.acc_vertical, rec.fs_hz, settings, embedding,
                                  snakemake.config["embedding"]["estimate_max_samples"])
ds = windows_dataset(windows, result, settings, summary)
ds.attrs.update(provenance_attrs(dict(snakemake.params.items())))
write_cube(ds, snakemake.output[0])
log.info("%s: %d windows, tau = %d, m = %d (%s)", snakemake.wildcards.rec, len(windows), result.tau, result.m,
         result.method)
