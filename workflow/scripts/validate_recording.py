"""Rule validate_recording: check one recording against the schema; summarise it and its thermal state."""

from bearingrqa.atomic import write_json
from bearingrqa.logs import setup_rule_logging
from bearingrqa.recordings import TRUTH_PREFIX, manifest_row, read_recording
from bearingrqa.signal import n_windows
from bearingrqa.thermal import operating_clearance

log = setup_rule_logging(snakemake.log[0], "validate")
meta = dict(snakemake.params.meta)
if "manifest" in snakemake.input.keys():  # virtual rig: the manifest row gives the measured mounted clearance
    row = manifest_row(snakemake.input.manifest, meta["bearing"], meta["ric_um"], meta["speed_hz"])
    meta.update({k: v for k, v in row.items() if k not in ("path",) and not k.startswith(TRUTH_PREFIX)})
thermal = snakemake.params.thermal
rec = read_recording(snakemake.input.recording, meta["fs_hz"], min_samples=snakemake.params.window,
                     analysis_rate_hz=snakemake.params.analysis_rate_hz,
                     supply_voltage_v=thermal["supply_voltage_V"])
clearance = operating_clearance(meta["mounted_ric_um"], rec.v_ir, rec.v_or, thermal,
                                snakemake.config["bearing"]["pitch_diameter_mm"])
n_analysis = int(len(rec.time_s) * snakemake.params.analysis_rate_hz / rec.fs_hz)
summary = {
    **meta, "n_samples": len(rec.time_s), "duration_s": float(rec.time_s[-1] - rec.time_s[0]),
    "has_horizontal": rec.acc_horizontal is not None, "has_temperatures": rec.has_temperatures,
    "n_windows": n_windows(n_analysis, snakemake.params.window,
                           snakemake.config["preprocessing"]["window_step_samples"]),
    **clearance,
}
write_json(summary, snakemake.output[0])
log.info("%s: valid, %d samples at %g Hz, ΔT %.3f °C, operating RIC %.2f µm", snakemake.input.recording,
         summary["n_samples"], rec.fs_hz, clearance["delta_t_c"], clearance["operating_ric_um"])
