"""Validation of one recording: the schema checks and its summary in a single streamed pass (SPEC §4–§5).

Kept apart from :mod:`bearingrqa.experiment.pipeline` so a validation job imports the CSV reader and the
thermal chain only (no xarray, netCDF4 or numba): it runs before any analysis, for every recording.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bearingrqa.experiment.recordings import CHUNK_ROWS, Chunk, scan_recording
from bearingrqa.experiment.signal import Preprocessing, n_windows, resampled_length
from bearingrqa.experiment.thermal import RingTemperatureMeans, Thermistor, operating_clearance


def recording_summary(
    path: str | Path, fs_hz: float, settings: Preprocessing, thermal_cfg: dict[str, Any], pitch_diameter_mm: float,
    mounted_ric_um: float, chunk_rows: int = CHUNK_ROWS,
) -> dict[str, Any]:
    """Validate one recording in a single streamed pass (:func:`scan_recording`) and summarise it: samples,
    duration, columns present, windows it will give, and its thermal state (ΔT, ΔRIC, operating RIC)."""
    temperatures = RingTemperatureMeans(Thermistor.from_config(thermal_cfg))

    def reduce(chunk: Chunk) -> None:
        if "v_ir" in chunk.columns and "v_or" in chunk.columns:
            temperatures.add(chunk.columns["v_ir"], chunk.columns["v_or"])

    info = scan_recording(path, fs_hz, min_samples=settings.window_samples,
                          analysis_rate_hz=settings.analysis_rate_hz, supply_voltage_v=thermal_cfg["supply_voltage_V"],
                          on_chunk=reduce, chunk_rows=chunk_rows)
    n_analysis = resampled_length(info.n_samples, fs_hz, settings.analysis_rate_hz)
    clearance = operating_clearance(mounted_ric_um, temperatures.delta_t_c if info.has_temperatures else None,
                                    thermal_cfg, pitch_diameter_mm)
    return {
        "n_samples": info.n_samples, "duration_s": info.duration_s, "measured_fs_hz": info.measured_fs_hz,
        "has_horizontal": "acc_horizontal" in info.columns, "has_temperatures": info.has_temperatures,
        "n_windows": n_windows(n_analysis, settings.window_samples, settings.window_step_samples),
        **clearance,
    }
