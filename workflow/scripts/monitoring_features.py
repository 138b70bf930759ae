"""Rule monitoring_features: per-window features of one batch's recordings (SPEC §14) — the 12 RQA quantifiers of
each window, and the classical indicators of the raw acceleration (m/s², the recording streamed again without
z-score and low-pass) and of the conditioned window — into results/monitoring/features/{batch}.nc."""

from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.experiment import Preprocessing, read_summaries, recording_file, recording_source
from bearingrqa.logs import setup_rule_logging
from bearingrqa.monitoring import IndicatorSettings, features_dataset, recording_features

log = setup_rule_logging(snakemake.log[0], "monitoring_features")
summaries = read_summaries([snakemake.input.validated])
preprocessing = Preprocessing.from_config(snakemake.config)
raw_settings = IndicatorSettings.from_config(snakemake.config, "raw")
cond_settings = IndicatorSettings.from_config(snakemake.config, "cond")
records = {}
recordings = list(snakemake.params.recordings)
for k, (rec, path) in enumerate(zip(recordings, snakemake.input.recordings, strict=True), 1):
    summary = summaries[rec]
    features = recording_features(recording_source(path, summary), recording_file(snakemake.input.windows, rec),
                                  recording_file(snakemake.input.rqa, rec), float(summary["fs_hz"]),
                                  float(summary["speed_hz"]), preprocessing, raw_settings, cond_settings)
    records[rec] = (summary, features)
    log.info("[%d/%d] %s: %d windows, raw RMS %.3g m/s², conditioned RMS %.3g, DET %.3f (window means)", k,
             len(recordings), rec, len(features["raw_rms"]), features["raw_rms"].mean(),
             features["cond_rms"].mean(), features["rqa_DET"].mean())
attrs = provenance_attrs(dict(snakemake.params.items()))
attrs.update({"raw_envelope_band_hz": list(raw_settings.envelope_band_hz),
              "cond_envelope_band_hz": list(cond_settings.envelope_band_hz),
              "lines_per_hz": ", ".join(f"{n} {v:.4f}" for n, v in raw_settings.lines)})
write_cube(features_dataset(records, attrs), snakemake.output[0])
