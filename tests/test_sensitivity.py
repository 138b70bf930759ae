"""Sensitivity analysis (SPEC §11): quadratic fits, hits, the Table 7.10 analogue on a hand-made cube whose
hits are worked out by hand, NaN windows, too few clearances, the study's printed table, and the figures."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from bearingrqa.sensitivity import (
    TABLE_QUANTIFIERS,
    SensitivitySettings,
    analyse,
    comparison_table,
    fit_names,
    is_hit,
    middle_slice,
    quadratic_fit,
    sensitivity_table,
    study_table_7_10,
    top_quantifiers,
    vertex,
    write_tables,
)

CN = (22.0, 39.0)
RICS = np.array([8.0, 16.0, 25.0, 32.0, 40.0, 48.0])
SPEEDS = np.array([10.0, 30.0])
BEARINGS = ["B01", "B02", "B03"]
MOUNT_OFFSET = {"B01": 0.0, "B02": 1.0, "B03": -1.0}  # mounted = nominal + offset (µm)
DELTA_RIC = 5.0  # operating = mounted − 5 µm everywhere
# DET: an exact upward parabola in the mounted clearance, vertex (µm) per (bearing, speed):
DET_VERTEX = {("B01", 10.0): 30.0, ("B01", 30.0): 24.0, ("B02", 10.0): 42.0, ("B02", 30.0): 30.0,
              ("B03", 10.0): 60.0, ("B03", 30.0): 39.0}
SETTINGS = SensitivitySettings("CN", CN, 4)


def make_cube(window_spread: float = 0.5) -> xr.Dataset:
    """3 bearings × 6 clearances × 2 speeds × 3 windows; windows = value − d, value, value + d (mean exact).

    DET = (x − v)² (vertex v of DET_VERTEX, x mounted); ENTR = −(x − 30)² (downward: never a hit);
    TT = (x − 30)² at the middle four clearances, −1000 at 8 and 48 µm (fit (b) hits, fit (a) opens downward).
    """
    shape = (len(BEARINGS), len(RICS), len(SPEEDS), 3)
    spread = np.array([-window_spread, 0.0, window_spread])
    data = {q: np.zeros(shape) for q in ("DET", "ENTR", "TT")}
    mounted = np.zeros(shape[:3])
    for b, name in enumerate(BEARINGS):
        for r, ric in enumerate(RICS):
            for s, speed in enumerate(SPEEDS):
                x = ric + MOUNT_OFFSET[name]
                mounted[b, r, s] = x
                data["DET"][b, r, s] = (x - DET_VERTEX[name, speed]) ** 2 + spread
                data["ENTR"][b, r, s] = -((x - 30.0) ** 2) + spread
                tt = (x - 30.0) ** 2 if 0 < r < len(RICS) - 1 else -1000.0
                data["TT"][b, r, s] = tt + spread
    dims = ("bearing", "ric", "speed", "window")
    cube = xr.Dataset(
        {q: (dims, v, {"units": "samples" if q == "TT" else "1"}) for q, v in data.items()},
        coords={"bearing": BEARINGS, "ric": ("ric", RICS, {"units": "µm"}),
                "speed": ("speed", SPEEDS, {"units": "Hz"}), "window": np.arange(3)},
    )
    cube["mounted_ric_um"] = (dims[:3], mounted)
    cube["operating_ric_um"] = (dims[:3], mounted - DELTA_RIC)
    cube["delta_ric_um"] = (dims[:3], np.full(shape[:3], DELTA_RIC))
    cube["delta_t_c"] = (dims[:3], np.full(shape[:3], 1.5))
    cube.attrs["data_source"] = "virtual-rig"
    return cube


# ---- one fit ---------------------------------------------------------------------------------------------


def test_fit_recovers_vertex_of_noisy_parabolas():
    errors = []
    for seed in range(300):
        rng = np.random.default_rng(seed)
        x = RICS + rng.normal(0.0, 1.0, RICS.size)  # mounted clearances scatter about the nominal ones
        y = 0.3 + 0.002 * (x - 30.0) ** 2 + rng.normal(0.0, 0.01, x.size)
        coef = quadratic_fit(x, y)
        assert coef[2] > 0
        errors.append(abs(vertex(coef) - 30.0))
        assert is_hit(coef, CN)
    assert max(errors) < 1.0
    assert np.median(errors) < 0.3


def test_exact_parabola_and_bounds_inclusive():
    for v in (22.0, 30.0, 39.0):
        coef = quadratic_fit(RICS, 2.0 + 0.5 * (RICS - v) ** 2)
        np.testing.assert_allclose(coef, [2.0 + 0.5 * v * v, -v, 0.5], rtol=1e-9, atol=1e-9)
        assert vertex(coef) == pytest.approx(v, abs=1e-9)
        assert is_hit(coef, CN)
    for v in (21.9, 39.1, 8.0, 60.0):
        assert not is_hit(quadratic_fit(RICS, (RICS - v) ** 2), CN)  # vertex outside CN


def test_downward_parabola_is_never_a_hit():
    rng = np.random.default_rng(1)
    for v in np.linspace(0.0, 60.0, 61):
        y = -((RICS - v) ** 2) + rng.normal(0.0, 0.1, RICS.size)
        coef = quadratic_fit(RICS, y)
        assert coef[2] < 0
        assert not is_hit(coef, CN)
    assert not is_hit(quadratic_fit(RICS, 3.0 * RICS + 1.0), CN)  # a straight line has no vertex


def test_fit_ignores_nan_and_needs_three_points():
    y = (RICS - 30.0) ** 2
    y_nan = y.copy()
    y_nan[[0, 4]] = np.nan
    assert vertex(quadratic_fit(RICS, y_nan)) == pytest.approx(30.0)
    assert np.isnan(quadratic_fit(RICS[:2], y[:2])).all()
    assert np.isnan(quadratic_fit([20.0, 20.0, 30.0], [1.0, 2.0, 3.0])).all()  # two distinct x
    assert not is_hit(quadratic_fit(RICS[:2], y[:2]), CN)


def test_middle_fit_positions_and_names():
    assert middle_slice(6, 4) == slice(1, 5)
    assert middle_slice(7, 4) == slice(1, 5)
    assert middle_slice(3, 4) == slice(0, 3)
    assert fit_names(6, 4) == ("middle4", "all6")
    assert fit_names(3, 4) == ("middle3", "all3")


def test_settings_from_config(config):
    st = SensitivitySettings.from_config(config)
    assert st.normal_class == "CN" and st.normal_range_um == (22.0, 39.0) and st.middle_fit_clearances == 4


# ---- the hand-made cube ----------------------------------------------------------------------------------

# Worked out by hand from DET_VERTEX (mounted) and vertex − 5 µm (operating), CN = [22, 39]:
# mounted:   10 Hz: B01 30 hit, B02 42 no, B03 60 no -> 33.3 %;  30 Hz: 24, 30, 39 all hit -> 100 %
# operating: 10 Hz: 25 hit, 37 hit, 55 no -> 66.7 %;            30 Hz: 19 no, 25 hit, 34 hit -> 66.7 %
EXPECTED_DET = {"mounted": [100 / 3, 100.0], "operating": [200 / 3, 200 / 3]}


@pytest.mark.parametrize("basis", ["mounted", "operating"])
def test_table_on_hand_made_cube(basis):
    result = analyse(make_cube(), SETTINGS)
    assert result.attrs["status"] == "ok"
    assert list(result["fit"].values) == ["middle4", "all6"]
    assert list(result["quantifier"].values) == ["DET", "ENTR", "TT"]  # the quantifiers the cube holds
    for fit in ("middle4", "all6"):
        table = sensitivity_table(result, fit, basis)
        assert list(table.index) == ["DET", "ENTR", "TT", "mean"]
        assert list(table.columns) == ["10 Hz", "30 Hz", "mean"]
        np.testing.assert_allclose(table.loc["DET", ["10 Hz", "30 Hz"]], EXPECTED_DET[basis])
        np.testing.assert_allclose(table.loc["DET", "mean"], np.mean(EXPECTED_DET[basis]))
        np.testing.assert_array_equal(table.loc["ENTR"], 0.0)
        tt = 100.0 if fit == "middle4" else 0.0
        np.testing.assert_array_equal(table.loc["TT"], tt)
        col_means = [(EXPECTED_DET[basis][k] + tt) / 3 for k in range(2)]
        np.testing.assert_allclose(table.loc["mean", ["10 Hz", "30 Hz"]], col_means)
        np.testing.assert_allclose(table.loc["mean", "mean"], np.mean(col_means))
    shift = 0.0 if basis == "mounted" else DELTA_RIC
    for (bearing, speed), v in DET_VERTEX.items():  # x is the mounted / operating clearance, not nominal
        got = result["vertex_um"].sel(bearing=bearing, speed=speed, quantifier="DET", basis=basis).values
        np.testing.assert_allclose(got, v - shift, atol=1e-7)
    assert (result["n_fitted"] == 3).all() and (result["n_excluded"] == 0).all()


def test_statistics_and_nan_windows_are_ignored():
    cube = make_cube(window_spread=0.5)
    result = analyse(cube, SETTINGS)
    np.testing.assert_allclose(result["std"], 0.5)
    assert (result["n_windows_used"] == 3).all()
    holed = cube.copy(deep=True)
    for q in ("DET", "ENTR", "TT"):  # drop the middle window everywhere: mean is unchanged, std becomes d√2
        holed[q][dict(window=1)] = np.nan
    one = cube["DET"][dict(bearing=0, ric=2, speed=0, window=1)].item()  # one recording down to 1 window
    holed["DET"][dict(bearing=0, ric=2, speed=0)] = [np.nan, one, np.nan]
    res2 = analyse(holed, SETTINGS)
    np.testing.assert_allclose(res2["mean"], result["mean"], atol=1e-12)
    assert np.isnan(res2["std"].sel(bearing="B01", ric=25.0, speed=10.0, quantifier="DET"))
    np.testing.assert_allclose(res2["std"].sel(quantifier="TT"), 0.5 * np.sqrt(2))
    for fit in ("middle4", "all6"):
        for basis in ("mounted", "operating"):
            pd.testing.assert_frame_equal(sensitivity_table(res2, fit, basis), sensitivity_table(result, fit, basis))


def test_bearing_with_too_few_clearances_is_excluded_and_counted():
    cube = make_cube()
    for q in ("DET", "ENTR", "TT"):  # B03 loses 25 and 32 µm: 2 of the middle four left, 4 of all six
        cube[q][dict(bearing=2, ric=[2, 3])] = np.nan
    result = analyse(cube, SETTINGS)
    n_fit = result["n_fitted"].sel(basis="mounted", quantifier="DET")
    assert list(n_fit.sel(fit="middle4").values) == [2, 2]
    assert list(n_fit.sel(fit="all6").values) == [3, 3]
    assert (result["n_excluded"].sel(fit="middle4") == 1).all()
    assert np.isnan(result["hit"].sel(bearing="B03", fit="middle4")).all()
    table = sensitivity_table(result, "middle4", "mounted")
    np.testing.assert_allclose(table.loc["DET", ["10 Hz", "30 Hz"]], [50.0, 100.0])  # B01 hit, B02 no; both hit
    np.testing.assert_allclose(sensitivity_table(result, "all6", "mounted").loc["DET", ["10 Hz", "30 Hz"]],
                               EXPECTED_DET["mounted"])


@pytest.mark.parametrize("n_ric", [1, 2])
def test_too_few_clearances_is_skipped_with_a_reason(n_ric, tmp_path):
    cube = make_cube().isel(ric=slice(0, n_ric))
    result = analyse(cube, SETTINGS)
    assert result.attrs["status"].startswith("skipped: needs ≥ 3 clearances")
    assert f"have {n_ric}" in result.attrs["status"]
    assert np.isnan(result["sensitivity_pct"]).all() and np.isnan(result["vertex_um"]).all()
    assert np.isfinite(result["mean"]).all()  # the window statistics are still there
    table = sensitivity_table(result, *result["fit"].values[:1], "mounted")
    assert table.shape == (4, 3) and table.isna().all().all()
    written = write_tables(result, tmp_path)
    assert len(written) == 2 * 2 * 3 + 2
    assert "skipped: needs ≥ 3 clearances" in (tmp_path / f"table7_10_sensitivity_middle{n_ric}_mounted.md").read_text()


def test_write_tables_names_and_netcdf_roundtrip(tmp_path):
    from bearingrqa.cube import read_cube, write_cube

    result = analyse(make_cube(), SETTINGS)
    written = write_tables(result, tmp_path)
    names = {p.name for p in written}
    for fit in ("middle4", "all6"):
        for basis in ("mounted", "operating"):
            assert {f"table7_10_sensitivity_{fit}_{basis}.{ext}" for ext in ("csv", "md", "tex")} <= names
    assert {"table7_10_study_vs_run.csv", "table7_10_study_vs_run.md"} <= names
    tex = (tmp_path / "table7_10_sensitivity_middle4_mounted.tex").read_text()
    assert r"sensitivity (\%)" in tex and "(%)" not in tex.replace(r"\%", "")  # an unescaped % is a comment
    assert "sensitivity (%)" in (tmp_path / "table7_10_sensitivity_middle4_mounted.md").read_text()
    back = pd.read_csv(tmp_path / "table7_10_sensitivity_middle4_mounted.csv", index_col=0)
    pd.testing.assert_frame_equal(back, sensitivity_table(result, "middle4", "mounted"), check_names=False)
    write_cube(result, tmp_path / "vertices.nc")
    again = read_cube(tmp_path / "vertices.nc")
    assert dict(again["vertex_um"].sizes) == {"bearing": 3, "speed": 2, "quantifier": 3, "fit": 2, "basis": 2}
    assert again["vertex_um"].attrs["units"] == "µm"
    xr.testing.assert_allclose(again["sensitivity_pct"], result["sensitivity_pct"])


# ---- the study's table and the comparison ----------------------------------------------------------------


def test_study_table_as_printed():
    study = study_table_7_10()
    assert list(study.index) == list(TABLE_QUANTIFIERS)
    assert list(study.columns) == [10.0, 20.0, 30.0, 40.0, 50.0, "mean"]
    np.testing.assert_allclose(study[[10.0, 20.0, 30.0, 40.0, 50.0]].mean(axis=1), study["mean"])
    assert study["mean"].mean() == pytest.approx(73.33, abs=0.01)  # the text's 73.33 %
    assert study.loc["RPDE", "mean"] == 86 and study.loc["DET", 30.0] == 20
    top = [q for q, _ in top_quantifiers(study["mean"])]
    assert top == ["RPDE", "TT", "ENTR", "V_max"]  # ENTR and V_max tie at 78 %


def test_comparison_table_against_itself_and_a_partial_run():
    study = study_table_7_10()
    as_run = study.rename(columns={c: f"{c:g} Hz" for c in study.columns if c != "mean"})
    cmp_self = comparison_table(as_run)
    diffs = cmp_self[[c for c in cmp_self.columns if c.startswith("run - study")]]
    assert (diffs == 0).all().all()
    assert cmp_self.loc["RPDE", "study rank"] == 1 and cmp_self.loc["ENTR", "run rank"] == 3
    assert cmp_self.loc["mean", "study mean"] == pytest.approx(73.33, abs=0.01)
    result = analyse(make_cube(), SETTINGS)
    cmp_run = comparison_table(sensitivity_table(result, "middle4", "mounted"))
    assert cmp_run.shape[0] == 13
    assert cmp_run.loc["DET", "run 10 Hz"] == pytest.approx(100 / 3)
    assert cmp_run.loc["DET", "run - study 10 Hz"] == pytest.approx(100 / 3 - 80)
    assert np.isnan(cmp_run.loc["DET", "run 20 Hz"]) and np.isnan(cmp_run.loc["LAM", "run mean"])


def test_figure_renders(tmp_path):
    from bearingrqa.plots import figure_case, quantifier_fit_figure, save_figure

    result = analyse(make_cube(), SETTINGS)
    assert figure_case(result) == ("B01", 10.0)
    fig = quantifier_fit_figure(result, "TT", figure_number="7.42")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("fit (b)" in t and "vertex 30.0 µm (hit)" in t for t in labels)
    assert fig.axes[0].get_xlabel() == "mounted RIC (µm)"
    assert fig.axes[0].get_ylabel() == "trapping time TT (samples)"
    save_figure(fig, [tmp_path / "f.png"])
    assert (tmp_path / "f.png").stat().st_size > 10_000
    skipped = analyse(make_cube().isel(ric=[0]), SETTINGS)
    save_figure(quantifier_fit_figure(skipped, "TT"), [tmp_path / "s.png"])  # no fits, still a figure
