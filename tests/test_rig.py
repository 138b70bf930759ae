"""Virtual test rig [SPEC §4]: deterministic, in the input schema, with a recoverable thermal truth."""

import copy

import numpy as np
import pandas as pd
import pytest

from bearingrqa.experiment import (
    Thermistor,
    draw_bearing,
    generate_recording,
    housing_transfer,
    plan,
    read_recording,
    recording_csv_text,
    recording_filename,
    ring_temperature_difference,
    study_delta_t_at,
    write_recording_csv,
)


@pytest.fixture()
def small_config(config):
    cfg = copy.deepcopy(config)
    cfg["rig"]["n_samples"] = 3200
    cfg["model"]["integration"]["transient_s"] = 0.2
    return cfg


def test_plan_is_the_studys(config):
    recs = plan(config["rig"])
    assert len(recs) == 300
    assert {r.bearing for r in recs} == {f"B{i:02d}" for i in range(1, 11)}
    assert len({r.filename for r in recs}) == 300
    assert recording_filename("B03", 8.0, 30.0) == "B03_ric08um_30Hz.csv"
    assert recording_filename("B03", 12.5, 30.0) == "B03_ric12.5um_30Hz.csv"


def test_bearing_draws_within_ranges(config):
    draws = [draw_bearing(2309, b, config["rig"]) for b in range(50)]
    assert all(26 <= d.inner_count <= 30 and 17 <= d.outer_count <= 21 for d in draws)
    assert all(0.7 <= d.inner_amplitude_factor <= 1.3 for d in draws)
    assert len({d.inner_count for d in draws}) > 1  # bearings differ
    assert draws[3] == draw_bearing(2309, 3, config["rig"])


def test_same_seed_identical_files_other_seed_differs(small_config, tmp_path):
    rec = plan(small_config["rig"])[37]
    frame1, truth1 = generate_recording(rec, small_config)
    frame2, truth2 = generate_recording(rec, small_config)
    write_recording_csv(frame1, tmp_path / "a.csv")
    write_recording_csv(frame2, tmp_path / "b.csv")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert truth1 == truth2
    other = copy.deepcopy(small_config)
    other["seed"] = 1
    frame3, _ = generate_recording(rec, other)
    assert not np.allclose(frame3["acc_vertical"], frame1["acc_vertical"])


def test_recording_passes_schema_and_thermal_chain_recovers_truth(small_config, tmp_path):
    therm = Thermistor.from_config(small_config["thermal"])
    for rec in plan(small_config["rig"])[:60:7]:
        frame, truth = generate_recording(rec, small_config)
        path = write_recording_csv(frame, tmp_path / rec.filename)
        got = read_recording(path, truth["fs_hz"], min_samples=3000, supply_voltage_v=5.0)
        assert np.all(np.isfinite(got.acc_vertical)) and got.acc_vertical.std() > 0
        delta_t = ring_temperature_difference(got.v_ir, got.v_or, therm)
        assert delta_t == pytest.approx(truth["true_delta_t_c"], abs=0.05)
        assert truth["true_delta_t_c"] == pytest.approx(study_delta_t_at(rec.speed_hz, truth["true_mounted_ric_um"]))
        assert truth["true_operating_ric_um"] < truth["true_mounted_ric_um"]
        assert truth["data_source"] == "virtual-rig"


def test_housing_transfer_resonance():
    fs = 1562.5
    t = np.arange(int(fs * 20)) / fs
    gains = {}
    for f in (5.0, 450.0):
        out = housing_transfer(np.sin(2 * np.pi * f * t), fs, 450.0, 0.2)
        gains[f] = np.std(out[len(t) // 2:]) / np.std(np.sin(2 * np.pi * f * t))
    assert gains[5.0] == pytest.approx(1.0, abs=0.01)
    # |H(jω_n)| = sqrt(1 + 4ζ²)/(2ζ) = 2.69 for ζ = 0.2
    assert gains[450.0] == pytest.approx(np.sqrt(1 + 4 * 0.04) / 0.4, rel=0.03)


def test_rqa_of_rig_windows_is_finite_everywhere(small_config):
    """Every quantifier of every window of rig recordings across the plan's clearances and speeds is finite."""
    from bearingrqa.experiment import Preprocessing, prepare_windows, rqa_dataset
    from bearingrqa.rqa import QUANTIFIERS, EmbeddingSettings, RQASettings

    settings = Preprocessing.from_config(small_config)
    embedding = EmbeddingSettings.from_config(small_config)
    recs = plan(small_config["rig"])
    for rec in (recs[0], recs[13], recs[29], recs[-1]):  # 8 µm/10 Hz, 25 µm/40 Hz, 48 µm/50 Hz, bearing 10
        frame, _ = generate_recording(rec, small_config)
        cut, result = prepare_windows(frame["acc_vertical"].to_numpy(), 1562.5, settings, embedding, 3200)
        ds = rqa_dataset(cut, result.tau, result.m, RQASettings.from_config(small_config))
        for q in QUANTIFIERS:
            assert np.all(np.isfinite(ds[q].values)), (rec.filename, q)
        np.testing.assert_allclose(ds["RR"].values, 0.05, atol=1e-3)


def test_recording_csv_text_is_pandas_to_csv_byte_for_byte():
    rng = np.random.default_rng(4)
    values = rng.normal(size=(500, 4)) * np.logspace(-12, 8, 500)[:, None]
    values[0] = [-0.0, 0.0, 1e300, -1e-300]
    values[1] = [1.0, 123456789012.0, 0.1, 2.0 / 3.0]
    frame = pd.DataFrame(values, columns=["time_s", "acc_vertical", "acc_horizontal", "v_ir"])
    assert recording_csv_text(frame) == frame.to_csv(index=False, float_format="%.10g")
    assert recording_csv_text(frame, 6) == frame.to_csv(index=False, float_format="%.6g")
    frame.iloc[3, 2] = np.nan
    with pytest.raises(ValueError, match="finite"):
        recording_csv_text(frame)
