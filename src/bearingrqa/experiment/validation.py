"""Validation of one recording: the schema checks and its summary in a single streamed pass (SPEC §4–§5, §16).

Kept apart from :mod:`bearingrqa.experiment.pipeline` so a validation job imports the readers and the thermal
chain only (no xarray, netCDF4 or numba): it runs before any analysis, for every recording.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from bearingrqa.experiment.readers import scan_source
from bearingrqa.experiment.recordings import Chunk
from bearingrqa.experiment.resampling import check_rate, resampled_length
from bearingrqa.experiment.schema import CHUNK_ROWS, SUMMARY_FIELDS, RecordingError
from bearingrqa.experiment.signal import Preprocessing, n_windows
from bearingrqa.experiment.sources import Source, recording_source
from bearingrqa.experiment.thermal import RingTemperatureMeans, Thermistor, operating_clearance


def recording_summary(
    path: str | Path | Source, fs_hz: float | None, settings: Preprocessing, thermal_cfg: dict[str, Any],
    pitch_diameter_mm: float, mounted_ric_um: float, chunk_rows: int = CHUNK_ROWS,
) -> dict[str, Any]:
    """Validate one recording of any format in a single streamed pass (:func:`scan_source`) and summarise it: its
    sampling rate (``fs_hz``, or where None or NaN the source's: given, stored in the file), samples, duration,
    columns present, windows it will give, and its thermal state (ΔT, ΔRIC, operating RIC). A rate the resamplers
    cannot take is refused naming the file and the rate."""
    source = recording_source(path)
    if fs_hz is not None and not math.isnan(fs_hz):
        source = replace(source, fs_hz=float(fs_hz))
    temperatures = RingTemperatureMeans(Thermistor.from_config(thermal_cfg))

    def reduce(chunk: Chunk) -> None:
        if "v_ir" in chunk.columns and "v_or" in chunk.columns:
            temperatures.add(chunk.columns["v_ir"], chunk.columns["v_or"])

    info = scan_source(source, min_samples=settings.window_samples, analysis_rate_hz=settings.analysis_rate_hz,
                       supply_voltage_v=thermal_cfg["supply_voltage_V"], on_chunk=reduce, chunk_rows=chunk_rows)
    try:
        check_rate(info.fs_hz, settings.analysis_rate_hz)
    except ValueError as err:
        raise RecordingError(source.path, f"sampling rate {info.fs_hz:g} Hz cannot be analysed: {err}", "fs_hz") \
            from None
    n_analysis = resampled_length(info.n_samples, info.fs_hz, settings.analysis_rate_hz)
    clearance = operating_clearance(mounted_ric_um, temperatures.delta_t_c if info.has_temperatures else None,
                                    thermal_cfg, pitch_diameter_mm)
    summary = {
        "fs_hz": info.fs_hz, "n_samples": info.n_samples, "recorded_duration_s": info.duration_s,
        "measured_fs_hz": info.measured_fs_hz, "has_horizontal": "acc_horizontal" in info.columns,
        "has_temperatures": info.has_temperatures,
        "n_windows": n_windows(n_analysis, settings.window_samples, settings.window_step_samples),
        **clearance,
        # mean ring temperatures (°C; NaN without thermistor voltages): the claims on temperature (E1, E2)
        "t_inner_c": temperatures.inner_c if info.has_temperatures else float("nan"),
        "t_outer_c": temperatures.outer_c if info.has_temperatures else float("nan"),
    }
    assert tuple(summary) == SUMMARY_FIELDS, "SUMMARY_FIELDS out of date"
    return summary
