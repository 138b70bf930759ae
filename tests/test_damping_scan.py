"""The damping-law scan (issue 13): its grid, job split and clearances from the config, the point configs, a real
two-point scan through the model branch's own simulation, preprocessing and RQA, the gathered dataset, the table
and the phase-diagram figure."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from bearingrqa.claims import (
    SCAN_AXES,
    DampingScanSettings,
    gather,
    point_config,
    region_text,
    revolutions_for,
    scan,
    scan_dataset,
    scan_table,
)
from bearingrqa.model import ModelParams
from bearingrqa.robustness import RobustnessSettings


def test_grid_parts_and_clearances(config):
    s = DampingScanSettings.from_config(config)
    grid = s.grid()
    assert list(grid.columns) == list(SCAN_AXES) and len(grid) == 9
    assert s.force_y_N == (config["model"]["force_y_N"],) and s.waviness_scale == (1.0,)
    assert s.speeds_hz == (10.0, 30.0, 50.0)
    parts = [s.part(k) for k in range(s.n_parts())]
    assert sorted(i for p in parts for i in p.index) == list(grid.index)  # every point once
    assert s.ric_um == tuple(config["robustness"]["damping_scan"]["ric_um"])  # the chosen clearances (issue 22)
    assert {0.5, 5.5, 16.0, 30.0, 48.0} <= set(s.ric_um) and len(s.ric_um) == 20
    config["robustness"]["damping_scan"]["ric_um"] = []  # none chosen: ric_points evenly from the sweep's grid
    s = DampingScanSettings.from_config(config)
    sweep = np.round(np.arange(0.5, 50.01, 0.5), 9)
    assert len(s.ric_um) == 20 and set(s.ric_um) <= set(sweep)  # a subset of the model sweep's own grid
    np.testing.assert_allclose(np.diff(s.ric_um), 2.5)
    config["robustness"]["damping_scan"]["speeds_hz"] = []
    assert DampingScanSettings.from_config(config).speeds_hz == tuple(config["model"]["sweep"]["speeds_hz"])


def test_bad_scan_values_name_the_key(config):
    from bearingrqa.config import ConfigError

    config["robustness"]["damping_scan"]["k_ric"] = [0.5, 1.5]  # c < 0 at RIC 48 µm
    with pytest.raises(ConfigError, match="robustness.damping_scan.k_ric"):
        DampingScanSettings.from_config(config)
    config["robustness"]["damping_scan"]["k_ric"] = [0.5]
    config["robustness"]["damping_scan"]["ric_um"] = [5.0, 30.0, 20.0]  # not increasing
    with pytest.raises(ConfigError, match="robustness.damping_scan.ric_um"):
        DampingScanSettings.from_config(config)
    config["robustness"]["damping_scan"].update(ric_um=[], ric_points=2)
    with pytest.raises(ConfigError, match="robustness.damping_scan.ric_points"):
        DampingScanSettings.from_config(config)


def test_point_config_changes_only_the_point(config):
    point = {"c0_Ns_per_m": 900.0, "k_ric": 0.0, "force_y_N": 80.0, "waviness_scale": 2.0}
    cfg = point_config(config, point, 123)
    p = ModelParams.from_config(cfg["model"], cfg["bearing"], 30.0, 30.0)
    assert p.damping_y == pytest.approx(900.0)  # k_ric = 0, f_s = f_ref: c = c0
    assert p.force_y_N == 80.0 and cfg["model"]["integration"]["revolutions"] == 123
    assert p.inner_amplitude_m == pytest.approx(2 * config["model"]["waviness"]["inner_amplitude_um"] * 1e-6)
    assert config["model"]["damping"]["c0_Ns_per_m"] == 300.0  # the original is untouched
    default = {"c0_Ns_per_m": 300.0, "k_ric": 0.5, "force_y_N": config["model"]["force_y_N"], "waviness_scale": 1.0}
    same = point_config(config, default, config["model"]["integration"]["revolutions"])
    assert same["model"] == config["model"]
    assert revolutions_for(config, 50.0, 10) == 96  # one 3000-sample window at 1562.5 Hz: 1.92 s = 96 revolutions
    assert revolutions_for(config, 10.0, 100) == 100


def test_two_point_scan_through_the_model_branch(config):
    config["model"]["sweep"].update(ric_start_um=10.0, ric_stop_um=50.0, ric_step_um=10.0)
    config["model"]["integration"].update(transient_s=0.1, revolutions=10)
    config["robustness"]["damping_scan"].update(c0_Ns_per_m=[50.0, 1000.0], k_ric=[0.0], speeds_hz=[50.0],
                                                ric_points=5, ric_um=[], permutations=50, jobs=2)
    s = DampingScanSettings.from_config(config)
    assert s.ric_um == (10.0, 20.0, 30.0, 40.0, 50.0)
    rob = RobustnessSettings.from_config(config)
    parts = [scan(config, s.part(k), s, lambda point: rob.rng("scan", point)) for k in range(s.n_parts())]
    ds = gather(parts)
    assert list(ds["point"].values) == [0, 1] and ds.sizes["statistic"] == 3 and ds.sizes["speed"] == 1
    assert set(ds["verdict"].values.ravel()) <= {"reproduced", "not reproduced", "indistinguishable from chance",
                                                 "not assessed"}
    assert np.isfinite(ds["share"].values).all() and np.isfinite(ds["step_um"].values).all()
    # the damping matters: the two laws give different responses
    assert not np.allclose(ds["spread_ratio"].values[0], ds["spread_ratio"].values[1])
    # a point's draws do not depend on the job split
    again = scan(config, s.grid().iloc[[1]], s, lambda point: rob.rng("scan", point))
    np.testing.assert_array_equal(again["p_value"].values, ds.sel(point=[1])["p_value"].values)
    table = scan_table(ds)
    assert {"model_quiet_band_share", "model_step_30um_p", "model_minima_30um_verdict", "all_three"} <= set(table)


def _synthetic_scan():
    c0, kr = [100.0, 300.0, 900.0], [0.0, 0.5, 0.9]
    points = pd.DataFrame([(a, b, 50.0, 1.0) for a in c0 for b in kr], columns=list(SCAN_AXES)).rename_axis("point")
    records = []
    for i, (a, b, *_) in enumerate(points.itertuples(index=False)):
        good = a >= 300 and b >= 0.5
        rec = {"ratio": np.array([3.0 if good else 1.0]), "step_um": np.array([30.0 if good else 12.0])}
        for key in ("model_quiet_band", "model_step_30um", "model_minima_30um"):
            rec[key] = {"share": 1.0 if good else 0.0, "criterion_met": good, "p_value": 0.01 if a > 300 else 0.3,
                        "null_mean": 0.3, "chance_pass": 0.2,
                        "verdict": ("reproduced" if a > 300 else "indistinguishable from chance") if good
                        else "not reproduced"}
        records.append((i, rec))
    settings = DampingScanSettings(tuple(c0), tuple(kr), (50.0,), (1.0,), (30.0,), (5.0, 30.0, 50.0), 100, 50, 1)
    return gather([scan_dataset(points, records, settings)])


def test_gathered_region_and_phase_figure(tmp_path):
    from bearingrqa.cube import read_cube, write_cube
    from bearingrqa.plots import FIGURE_STEMS, damping_phase_figure, save_figure

    ds = _synthetic_scan()
    short, long = ds.isel(point=[0]), ds.isel(point=slice(1, None))  # parts with verdict strings of other widths
    write_cube(short, tmp_path / "p0.nc")
    write_cube(long, tmp_path / "p1.nc")
    write_cube(gather([read_cube(tmp_path / "p0.nc"), read_cube(tmp_path / "p1.nc")]), tmp_path / "all.nc")
    np.testing.assert_array_equal(read_cube(tmp_path / "all.nc")["verdict"].values, ds["verdict"].values)
    assert int(ds["all_three"].sum()) == 4 and int(ds["all_three_beyond_chance"].sum()) == 2
    assert region_text(ds).startswith("4 of 9 points") and "c0_Ns_per_m=900" in region_text(ds, True)
    assert set(FIGURE_STEMS) == set(ds["statistic"].values)  # one phase diagram per model statistic
    fig = damping_phase_figure(ds, "model_step_30um", {"c0_Ns_per_m": 300.0, "k_ric": 0.5, "force_y_N": 50.0,
                                                       "waviness_scale": 1.0})
    out = save_figure(fig, [tmp_path / "phase.png"])
    assert out[0].stat().st_size > 10_000
