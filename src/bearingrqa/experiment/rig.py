"""Virtual test rig [SPEC §4]: generated recordings in the documented CSV schema — never measurements.

For each (bearing, clearance, speed) of the plan it draws the bearing's own waviness, damping and mounted
clearance, reduces the clearance by the thermal ΔRIC of SPEC §5 (ΔT interpolated in Tables 7.3–7.7), runs
the 2-DOF model at a jittered speed, passes the acceleration through a housing transfer path, adds sensor
noise, and writes thermistor divider voltages from ring temperatures. The truth goes into the manifest.
Randomness comes from ``numpy.random.SeedSequence(seed, spawn_key=...)`` keyed by bearing and recording,
so a recording does not depend on which other recordings are generated: same seed ⇒ identical files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import signal as sps

from bearingrqa.atomic import write_text
from bearingrqa.experiment.design import PlannedRecording
from bearingrqa.experiment.schema import TRUTH_PREFIX
from bearingrqa.experiment.thermal import Thermistor, clearance_reduction_um, study_delta_t_at
from bearingrqa.model import ModelParams, simulate

DATA_SOURCE = "virtual-rig"



@dataclass(frozen=True)
class BearingDraw:
    """The per-bearing variation drawn once for each bearing."""

    inner_amplitude_factor: float
    outer_amplitude_factor: float
    inner_count: int
    outer_count: int
    inner_phase_rad: float
    outer_phase_rad: float
    damping_factor: float


def draw_bearing(seed: int, bearing_index: int, rig_cfg: dict[str, Any]) -> BearingDraw:
    """Waviness amplitudes ×U(1±s), N_i, N_o uniform in their ranges, random phases, damping ×N(1, sd)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(bearing_index,)))
    s = rig_cfg["waviness_amplitude_spread"]
    lo_i, hi_i = rig_cfg["inner_count_range"]
    lo_o, hi_o = rig_cfg["outer_count_range"]
    return BearingDraw(
        inner_amplitude_factor=float(rng.uniform(1 - s, 1 + s)),
        outer_amplitude_factor=float(rng.uniform(1 - s, 1 + s)),
        inner_count=int(rng.integers(lo_i, hi_i + 1)),
        outer_count=int(rng.integers(lo_o, hi_o + 1)),
        inner_phase_rad=float(rng.uniform(0, 2 * math.pi)),
        outer_phase_rad=float(rng.uniform(0, 2 * math.pi)),
        damping_factor=float(max(rng.normal(1.0, rig_cfg["damping_sd"]), 0.1)),
    )


def housing_transfer(acc: np.ndarray, fs_hz: float, resonance_hz: float, damping_ratio: float) -> np.ndarray:
    """Housing transfer path: base-excitation transmissibility H(s) = (2ζω s + ω²)/(s² + 2ζω s + ω²),
    discretised by the bilinear transform with ω pre-warped so the resonance stays at ``resonance_hz``
    (unit gain at DC)."""
    if not 0 < resonance_hz < fs_hz / 2:
        raise ValueError(f"transfer resonance {resonance_hz} Hz must lie below the Nyquist frequency {fs_hz / 2} Hz")
    w = 2 * fs_hz * math.tan(math.pi * resonance_hz / fs_hz)
    b, a = sps.bilinear([2 * damping_ratio * w, w * w], [1.0, 2 * damping_ratio * w, w * w], fs=fs_hz)
    return sps.lfilter(b, a, acc)


def ring_temperatures(
    n: int, fs_hz: float, speed_hz: float, delta_t_c: float, temp_cfg: dict[str, Any], rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Inner- and outer-ring temperature series in °C whose mean difference is ``delta_t_c``.

    The outer ring sits at ambient + a speed-dependent rise with a slow drift; the inner ring follows it
    at ``delta_t_c`` above; both get thermistor noise.
    """
    t = np.arange(n) / fs_hz
    duration = max(t[-1], 1e-9)
    base = temp_cfg["ambient_c"] + temp_cfg["outer_rise_c_per_10hz"] * speed_hz / 10.0
    drift = 0.05 * np.sin(np.pi * t / duration)  # slow warming within the recording, °C
    t_or = base + drift + rng.normal(0.0, temp_cfg["noise_sd_c"], n)
    t_ir = base + drift + delta_t_c + rng.normal(0.0, temp_cfg["noise_sd_c"], n)
    return t_ir, t_or


def generate_recording(
    rec: PlannedRecording, config: dict[str, Any]
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One recording in the CSV schema and its truth row (manifest columns + ``true_*`` parameters)."""
    rig, model_cfg = config["rig"], config["model"]
    seed = int(config["seed"])
    draw = draw_bearing(seed, rec.bearing_index, rig)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(rec.bearing_index, rec.ric_index,
                                                                         rec.speed_index)))
    mounted_ric = rec.ric_um + rng.normal(0.0, rig["mounted_ric_sd_um"])
    speed = rec.speed_hz * (1.0 + rng.normal(0.0, rig["speed_jitter_sd"]))
    delta_t = study_delta_t_at(rec.speed_hz, mounted_ric)
    delta_ric = float(clearance_reduction_um(delta_t, config["bearing"]["pitch_diameter_mm"],
                                             config["thermal"]["expansion_per_K"]))
    operating_ric = max(mounted_ric - delta_ric, 0.1)
    base = ModelParams.from_config(model_cfg, config["bearing"], operating_ric, speed)
    w = model_cfg["waviness"]
    params = base.replace(
        inner_amplitude_m=base.inner_amplitude_m * draw.inner_amplitude_factor,
        outer_amplitude_m=base.outer_amplitude_m * draw.outer_amplitude_factor,
        inner_count=draw.inner_count,
        outer_count=draw.outer_count,
        inner_phase_rad=w["inner_phase_rad"] + draw.inner_phase_rad,
        outer_phase_rad=w["outer_phase_rad"] + draw.outer_phase_rad,
        damping_x=base.damping_x * draw.damping_factor,
        damping_y=base.damping_y * draw.damping_factor,
    )
    fs = float(rig["fs_hz"])
    n = int(rig["n_samples"])
    sim = simulate(params, transient_s=model_cfg["integration"]["transient_s"], n_sensor=n, sensor_rate_hz=fs,
                   max_step_s=model_cfg["integration"]["max_step_us"] * 1e-6)
    transfer = rig["transfer"]
    columns: dict[str, np.ndarray] = {"time_s": np.arange(n) / fs}
    for name, acc in (("acc_vertical", sim.acc_vertical), ("acc_horizontal", sim.acc_horizontal)):
        housed = housing_transfer(acc, fs, transfer["resonance_hz"], transfer["damping_ratio"])
        columns[name] = housed + rng.normal(0.0, rig["noise_sd"] * max(np.std(housed), 1e-12), n)
    t_ir, t_or = ring_temperatures(n, fs, rec.speed_hz, delta_t, rig["temperature"], rng)
    therm = Thermistor.from_config(config["thermal"])
    adc = rig["temperature"]["adc_noise_v"]
    columns["v_ir"] = therm.voltage(t_ir) + rng.normal(0.0, adc, n)
    columns["v_or"] = therm.voltage(t_or) + rng.normal(0.0, adc, n)
    truth = {
        "bearing": rec.bearing, "ric_um": rec.ric_um, "speed_hz": rec.speed_hz, "path": rec.filename,
        "fs_hz": fs, "data_source": DATA_SOURCE,
        # what the experimenter would measure at mounting (dial gauge, 0.1 µm resolution)
        "mounted_ric_um": round(mounted_ric, 1),
        f"{TRUTH_PREFIX}mounted_ric_um": mounted_ric, f"{TRUTH_PREFIX}operating_ric_um": operating_ric,
        f"{TRUTH_PREFIX}delta_t_c": delta_t, f"{TRUTH_PREFIX}delta_ric_um": delta_ric,
        f"{TRUTH_PREFIX}speed_hz": speed, f"{TRUTH_PREFIX}inner_count": draw.inner_count,
        f"{TRUTH_PREFIX}outer_count": draw.outer_count,
        f"{TRUTH_PREFIX}inner_amplitude_um": params.inner_amplitude_m * 1e6,
        f"{TRUTH_PREFIX}outer_amplitude_um": params.outer_amplitude_m * 1e6,
        f"{TRUTH_PREFIX}inner_phase_rad": params.inner_phase_rad,
        f"{TRUTH_PREFIX}outer_phase_rad": params.outer_phase_rad,
        f"{TRUTH_PREFIX}damping_Ns_per_m": params.damping_y,
    }
    return pd.DataFrame(columns), truth


def recording_csv_text(frame: pd.DataFrame, digits: int = 10) -> str:
    """The text of ``frame.to_csv(index=False, float_format="%.<digits>g")`` for a frame of finite floats,
    formatted by one C-level ``%`` over all values: the same bytes, ~5× faster than pandas' per-value
    formatting (0.13 → 0.02 s for a 12 000-row recording)."""
    values = frame.to_numpy(dtype=float)
    if not np.all(np.isfinite(values)):
        raise ValueError("recording_csv_text expects finite values (pandas would write NaN as an empty field)")
    header = ",".join(map(str, frame.columns)) + "\n"
    row = ",".join([f"%.{int(digits)}g"] * values.shape[1]) + "\n"
    return header + (row * values.shape[0]) % tuple(values.ravel().tolist())


def write_recording_csv(frame: pd.DataFrame, path: str | Path) -> Path:
    """Write one recording atomically with 10 significant digits (bitwise reproducible); returns the path."""
    return write_text(path, recording_csv_text(frame))
