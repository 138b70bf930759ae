"""Rule validate_batch: check each recording of a batch against the schema in one streamed pass; summarise it
and its thermal state. Writes {recording id: summary}."""

from bearingrqa.atomic import write_json
from bearingrqa.experiment import TRUTH_PREFIX, Preprocessing, manifest_row, recording_summary
from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "validate")
settings = Preprocessing(analysis_rate_hz=snakemake.params.analysis_rate_hz, window_samples=snakemake.params.window,
                         window_step_samples=snakemake.params.window_step)
summaries = {}
batch = dict(snakemake.params.meta)
for k, (path, (rec, meta)) in enumerate(zip(snakemake.input.recordings, batch.items(), strict=True), 1):
    meta = dict(meta)
    if "manifest" in snakemake.input.keys():  # virtual rig: the manifest row gives the measured mounted clearance
        row = manifest_row(snakemake.input.manifest, meta["bearing"], meta["ric_um"], meta["speed_hz"])
        meta.update({k: v for k, v in row.items() if k not in ("path",) and not k.startswith(TRUTH_PREFIX)})
    summary = {**meta, **recording_summary(path, meta["fs_hz"], settings, snakemake.params.thermal,
                                           snakemake.config["bearing"]["pitch_diameter_mm"], meta["mounted_ric_um"])}
    summaries[rec] = summary
    log.info("[%d/%d] %s: valid, %d samples at %g Hz, %d windows, ΔT %.3f °C, operating RIC %.2f µm", k, len(batch),
             path, summary["n_samples"], meta["fs_hz"], summary["n_windows"], summary["delta_t_c"],
             summary["operating_ric_um"])
write_json(summaries, snakemake.output[0])
