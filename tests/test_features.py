"""Classical vibration indicators (SPEC §14) against textbook values, and the raw windows at the positions of the
conditioned (RQA) windows."""

import math

import numpy as np
import pandas as pd
import pytest

from bearingrqa.cube import read_cube, write_cube
from bearingrqa.experiment import Preprocessing, condition, prepare_recording, resample, rqa_windows_file, windows
from bearingrqa.monitoring import (
    RQA_FEATURES,
    IndicatorSettings,
    characteristic_lines,
    feature_table,
    features_dataset,
    indicator_units,
    raw_windows,
    recording_features,
    time_indicators,
    window_indicators,
)
from bearingrqa.rqa import EmbeddingSettings, RQASettings

FS = 1562.5
N = 3000
T = np.arange(N) / FS
BEARING = {"pitch_diameter_mm": 71.81, "catalogue_ball_diameter_mm": 15.870, "ball_diameter_mm": 15.875,
           "contact_angle_deg": 15.52, "balls_per_row": 13}


@pytest.fixture(scope="module")
def settings():
    return IndicatorSettings(fs_hz=FS, lines=characteristic_lines(BEARING), envelope_band_hz=(250.0, 700.0))


def sine(amplitude=2.0, periods=96):
    return amplitude * np.sin(2 * np.pi * periods * np.arange(N) / N)


def test_a_sine_has_the_textbook_values():
    values = {k: float(v[0]) for k, v in time_indicators(sine()[None]).items()}
    assert values["rms"] == pytest.approx(2 / math.sqrt(2), rel=1e-12)
    assert values["crest"] == pytest.approx(math.sqrt(2), rel=1e-3)  # the samples miss the crest by < 0.1 %
    assert values["kurtosis"] == pytest.approx(1.5, rel=1e-9)
    assert values["shape_factor"] == pytest.approx(math.pi / (2 * math.sqrt(2)), rel=1e-3)
    assert values["impulse_factor"] == pytest.approx(math.pi / 2, rel=1e-3)
    assert values["skewness"] == pytest.approx(0.0, abs=1e-9)
    assert values["peak_to_peak"] == pytest.approx(2 * values["peak"], rel=1e-9)


def test_white_noise_has_kurtosis_3_and_a_flat_spectrum(settings):
    noise = np.random.default_rng(1).normal(0.0, 0.7, size=(24, N))
    values = window_indicators(noise, 30.0, settings)
    assert values["kurtosis"].mean() == pytest.approx(3.0, abs=0.06)  # standard error 0.018 over 24 windows
    assert abs(values["skewness"].mean()) < 0.03
    assert values["rms"].mean() == pytest.approx(0.7, rel=0.01)
    assert values["spectral_entropy"].min() > 0.95
    assert values["spectral_centroid"].mean() == pytest.approx(FS / 4, rel=0.02)
    tone = window_indicators(sine()[None], 30.0, settings)
    assert tone["spectral_entropy"][0] < 0.3 and tone["spectral_centroid"][0] == pytest.approx(96 * FS / N, rel=1e-6)


def test_the_conditioned_indicators_take_each_window_mean_off():
    shifted = sine()[None] + 5.0
    centred = time_indicators(shifted, centre=True)
    for name, value in time_indicators(sine()[None]).items():
        assert centred[name][0] == pytest.approx(value[0], rel=1e-9, abs=1e-12), name
    assert time_indicators(shifted)["rms"][0] > 5.0  # the raw RMS keeps the offset (SPEC §14: √mean(x²))


def test_band_energy_is_the_power_of_a_tone_at_its_line(settings):
    speed = 10.0
    bpfo = settings.line_frequencies(speed)["BPFO_h1"]
    assert bpfo == pytest.approx(51.16, abs=0.01)  # Table 6.7: 5.116 Hz per Hz of shaft speed
    values = window_indicators(3.0 * np.sin(2 * np.pi * bpfo * T)[None], speed, settings)
    assert values["band_BPFO_h1"][0] == pytest.approx(9.0 / 2, rel=0.01)  # Parseval: A²/2
    assert values["band_BPFI_h1"][0] < 1e-6 and values["band_shaft_h1"][0] < 1e-6
    fast = window_indicators(np.ones((1, N)), 50.0, settings)
    assert np.isnan(fast["band_BPFI_h2"][0]) and np.isnan(fast["envelope_BPFI_h2"][0])  # 788 Hz > Nyquist


def test_the_envelope_spectrum_finds_a_modulation_at_the_ball_pass_frequency(settings):
    speed, depth, amplitude = 10.0, 0.5, 2.0
    bpfo = settings.line_frequencies(speed)["BPFO_h1"]
    carrier = amplitude * (1 + depth * np.cos(2 * np.pi * bpfo * T)) * np.cos(2 * np.pi * 450.0 * T)
    values = window_indicators(carrier[None], speed, settings)
    assert values["envelope_BPFO_h1"][0] == pytest.approx(depth * amplitude, rel=0.02)
    assert values["envelope_BPFI_h1"][0] < 0.01 and values["envelope_FTF_h1"][0] < 0.01
    assert values["band_BPFO_h1"][0] < 1e-6  # the modulation is no line of the spectrum itself


def test_units():
    assert indicator_units("raw_rms") == "m/s²" and indicator_units("raw_band_FTF_h2") == "(m/s²)²"
    assert indicator_units("raw_envelope_BSF_h1") == "m/s²" and indicator_units("raw_spectral_centroid") == "Hz"
    assert indicator_units("cond_rms") == "1 (z-scored units)" and indicator_units("cond_kurtosis") == "1"


def test_raw_windows_sit_at_the_positions_of_the_conditioned_windows(tmp_path, settings):
    """Streamed CSV → raw windows (m/s²) and → the windows file: window k of both is the same stretch of the
    analysis-rate series; z-scoring and low-passing the raw series gives the conditioned windows."""
    fs_in = 3125.0  # resampled 2:1 to the analysis rate
    n = 2 * (4 * 2000 + 1000) + 37
    rng = np.random.default_rng(3)
    t = np.arange(n) / fs_in
    acc = 0.4 + np.sin(2 * np.pi * 37 * t) + 0.3 * rng.normal(size=n)
    pd.DataFrame({"time_s": t, "acc_vertical": acc}).to_csv(tmp_path / "r.csv", index=False, float_format="%.10g")
    pre = Preprocessing(window_samples=3000, window_step_samples=2000)  # overlapping: positions matter
    acc = pd.read_csv(tmp_path / "r.csv")["acc_vertical"].to_numpy()
    raw = raw_windows(tmp_path / "r.csv", fs_in, pre, chunk_rows=1000)
    np.testing.assert_allclose(raw, windows(resample(acc, fs_in, FS), 3000, 2000), rtol=0, atol=1e-12)
    prepare_recording(tmp_path / "r.csv", fs_in, pre, EmbeddingSettings(max_tau=10, max_dim=4), 3000,
                      tmp_path / "w.nc", {}, chunk_rows=1000)
    conditioned = read_cube(tmp_path / "w.nc")["acc_vertical"].values
    assert raw.shape == conditioned.shape == (4, 3000)
    np.testing.assert_allclose(conditioned, windows(condition(acc, fs_in, pre), 3000, 2000), atol=1e-10)

    rqa, _ = rqa_windows_file(tmp_path / "w.nc", RQASettings())
    write_cube(rqa, tmp_path / "q.nc")
    cond_settings = IndicatorSettings(fs_hz=FS, lines=settings.lines, envelope_band_hz=(20.0, 95.0))
    features = recording_features(tmp_path / "r.csv", tmp_path / "w.nc", tmp_path / "q.nc", fs_in, 30.0, pre,
                                  settings, cond_settings)
    assert {f"rqa_{q}" for q in RQA_FEATURES} <= set(features) and "rqa_RR" not in features
    np.testing.assert_allclose(features["raw_rms"], np.sqrt(np.mean(raw**2, axis=1)))
    np.testing.assert_allclose(features["rqa_DET"], rqa["DET"].values)
    assert all(v.shape == (4,) for v in features.values())

    summary = {"bearing": "B07", "ric_um": 25.0, "speed_hz": 30.0, "load_n": "120", "has_temperatures": False}
    ds = features_dataset({"B07_ric25um_30Hz": (summary, features)}, {"config_hash": "x"})
    table = feature_table([ds])
    row = table.loc["B07_ric25um_30Hz"]
    assert row["bearing"] == "B07" and row["load_n"] == "120" and row["n_windows"] == 4
    assert row["raw_rms_mean"] == pytest.approx(features["raw_rms"].mean())
    assert row["cond_kurtosis_std"] == pytest.approx(features["cond_kurtosis"].std())
    with pytest.raises(ValueError, match="other settings"):
        recording_features(tmp_path / "r.csv", tmp_path / "w.nc", tmp_path / "q.nc", fs_in, 30.0,
                           Preprocessing(window_samples=3000, window_step_samples=3000), settings, cond_settings)


def test_the_envelope_band_must_lie_below_the_nyquist_frequency():
    with pytest.raises(ValueError, match="Nyquist"):
        IndicatorSettings(fs_hz=FS, lines=(("shaft", 1.0),), envelope_band_hz=(300.0, 800.0))
