"""The streamed per-recording steps against in-memory oracles, and their memory bound."""

import tracemalloc

import numpy as np
import pandas as pd
import pytest

from bearingrqa.cube import read_cube
from bearingrqa.experiment import (
    Preprocessing,
    RecordingError,
    Thermistor,
    condition,
    prepare_recording,
    read_recording,
    recording_head,
    recording_summary,
    ring_temperature_difference,
    rqa_dataset,
    rqa_windows_file,
    windows,
    write_recording_csv,
)
from bearingrqa.plots import TemperatureTrace
from bearingrqa.rqa import OUTPUTS, EmbeddingSettings, RQASettings, estimate_embedding

THERMAL = {"supply_voltage_V": 5.0, "divider_resistance_ohm": 10_000.0, "r0_ohm": 10_000.0, "t0_K": 298.15,
           "beta_K": 3455.0, "expansion_per_K": 12e-6}
EMBEDDING = EmbeddingSettings(max_tau=20, max_dim=6)


def write_csv(path, n, fs, seed=0, temperatures=True):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    frame = pd.DataFrame({"time_s": t, "acc_vertical": 0.5 + np.sin(2 * np.pi * 31 * t) * np.sin(2 * np.pi * 3 * t)
                          + 0.3 * rng.normal(size=n)})
    if temperatures:
        therm = Thermistor()
        frame["v_ir"] = therm.voltage(33.0 + 0.01 * rng.normal(size=n) + t / t[-1])
        frame["v_or"] = therm.voltage(30.5 + 0.01 * rng.normal(size=n))
    return write_recording_csv(frame, path)  # the rig's writer: the bytes of to_csv(float_format="%.10g")


def test_prepare_recording_equals_the_in_memory_chain(tmp_path):
    fs, settings = 20_000.0, Preprocessing()
    path = write_csv(tmp_path / "r.csv", 5 * 38_400 + 777, fs)
    n, result = prepare_recording(path, fs, settings, EMBEDDING, 8000, tmp_path / "w.nc", {"meta_bearing": "B01"},
                                  chunk_rows=10_000)
    acc = read_recording(path, fs).acc_vertical
    conditioned = condition(acc, fs, settings)
    expected = windows(conditioned, 3000, 3000)
    ds = read_cube(tmp_path / "w.nc")
    assert n == 5 and ds["acc_vertical"].shape == expected.shape
    np.testing.assert_allclose(ds["acc_vertical"].values, expected, rtol=0, atol=1e-11)
    reference = estimate_embedding(conditioned[:8000], EMBEDDING)
    assert (ds.attrs["tau"], ds.attrs["m"]) == (reference.tau, reference.m) == (result.tau, result.m)
    np.testing.assert_allclose(ds["mutual_information"].values, reference.mi_curve, rtol=1e-9)
    assert ds.attrs["meta_bearing"] == "B01" and ds["acc_vertical"].attrs["units"] == "1"
    summary = recording_summary(path, fs, settings, THERMAL, 71.81, mounted_ric_um=20.0, chunk_rows=10_000)
    full = read_recording(path, fs)
    assert summary["n_windows"] == n and summary["n_samples"] == len(full.time_s)
    assert summary["delta_t_c"] == pytest.approx(ring_temperature_difference(full.v_ir, full.v_or, Thermistor()),
                                                 abs=1e-12)
    assert summary["operating_ric_um"] == pytest.approx(20.0 - 12e-6 * summary["delta_t_c"] * 71.81e3)
    normalised, head = recording_head(path, fs, settings, 4000, chunk_rows=7000)
    np.testing.assert_allclose(head, conditioned[:4000], atol=1e-11)
    resampled_z = condition(acc, fs, Preprocessing(lowpass_hz=None))
    np.testing.assert_allclose(normalised, resampled_z[:4000], atol=1e-11)


def test_bad_cell_late_in_the_recording_leaves_no_windows_file(tmp_path):
    path = write_csv(tmp_path / "r.csv", 20_000, 1562.5, temperatures=False)
    lines = path.read_text().splitlines()
    lines[15_001] = lines[15_001].split(",")[0] + ",nan"
    path.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(RecordingError, match=r"column 'acc_vertical', line 15002"):
        prepare_recording(path, 1562.5, Preprocessing(), EMBEDDING, 6000, out / "w.nc", {}, chunk_rows=4096)
    assert list(out.iterdir()) == []


def test_rqa_by_blocks_equals_all_windows_at_once(tmp_path):
    path = write_csv(tmp_path / "r.csv", 4 * 3000 + 50, 1562.5, temperatures=False)
    prepare_recording(path, 1562.5, Preprocessing(), EmbeddingSettings(mode="fixed", tau=6, m=3), 6000,
                      tmp_path / "w.nc", {})
    settings = RQASettings()
    by_blocks, attrs = rqa_windows_file(tmp_path / "w.nc", settings, block_windows=3)
    cut = read_cube(tmp_path / "w.nc")["acc_vertical"].values
    at_once = rqa_dataset(cut, 6, 3, settings)
    assert attrs["tau"] == 6 and by_blocks.sizes["window"] == 4
    for name in OUTPUTS:
        np.testing.assert_array_equal(by_blocks[name].values, at_once[name].values)


def traced_peak_mb(function):
    tracemalloc.start()
    try:
        function()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def test_memory_does_not_grow_with_the_recording(tmp_path):
    """Peak traced memory of validate + prepare on a 20 kHz recording 4× longer stays the same (within
    0.5 MB), below the 8 bytes per raw sample that the in-memory chain needs for the series alone."""
    fs, settings = 20_000.0, Preprocessing()

    def validate_and_prepare(n):
        path = write_csv(tmp_path / f"r{n}.csv", n, fs)
        return lambda: (recording_summary(path, fs, settings, THERMAL, 71.81, 20.0, chunk_rows=20_000),
                        prepare_recording(path, fs, settings, EMBEDDING, 6000, tmp_path / f"w{n}.nc", {},
                                          chunk_rows=20_000, block_windows=8))

    validate_and_prepare(100_000)()  # first calls allocate caches (numba, scipy) once
    peaks = {n: traced_peak_mb(validate_and_prepare(n)) for n in (400_000, 1_600_000)}
    assert peaks[1_600_000] < peaks[400_000] + 0.5, peaks
    assert peaks[1_600_000] < 8 * 1_600_000 / 2**20 / 2, peaks


def test_temperature_trace_block_means():
    rng = np.random.default_rng(1)
    t, inner, outer = np.arange(1050) / 10.0, rng.normal(size=1050), rng.normal(size=1050)
    trace = TemperatureTrace(100)
    for lo in range(0, 1050, 77):
        trace.add(t[lo:lo + 77], inner[lo:lo + 77], outer[lo:lo + 77])
    series = trace.finish(30.0, 25.0)
    assert len(series.inner_c) == 11 and series.block_samples == 100
    np.testing.assert_allclose(series.inner_c[:10], inner[:1000].reshape(10, 100).mean(axis=1))
    assert series.outer_c[10] == pytest.approx(outer[1000:].mean())
    assert series.time_s[0] == 0 and series.time_s[1] == pytest.approx(10.0)
