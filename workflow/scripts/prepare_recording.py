"""Rule prepare_recording: stream the recording through resampling, z-score, low-pass and windows (SPEC §6),
writing each window as it completes, and embed (SPEC §7)."""

import json

from bearingrqa.cube import provenance_attrs
from bearingrqa.experiment import Preprocessing, prepare_recording
from bearingrqa.logs import setup_rule_logging
from bearingrqa.rqa import EmbeddingSettings

log = setup_rule_logging(snakemake.log[0], "prepare")
summary = json.load(open(snakemake.input.validated))
attrs = {f"meta_{k}": v for k, v in summary.items() if isinstance(v, (int, float, str))}
attrs.update(provenance_attrs(dict(snakemake.params.items())))
n_windows, result = prepare_recording(
    snakemake.input.recording, summary["fs_hz"], Preprocessing.from_config(snakemake.config),
    EmbeddingSettings.from_config(snakemake.config, "experiment"),
    snakemake.config["embedding"]["estimate_max_samples"], snakemake.output[0], attrs,
)
log.info("%s: %d windows, tau = %d, m = %d (%s)", snakemake.wildcards.rec, n_windows, result.tau, result.m,
         result.method)
