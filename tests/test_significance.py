"""Findings against chance (SPEC §13, issue 13) with planted truths: batched fits equal the single fit, the noise
chance level reproduces SPEC §13's reference figures, a planted minimum at 30 µm is far above its permutation null,
pure-noise cubes keep the false-positive rate at α, a linear trend never hits, bootstrap intervals cover a known
rate, η² finds a planted clearance effect and sits at (g − 1)/(N − 1) on noise, the study's printed table is tested
binomially with BH, the model statistics' nulls, the three-way verdict and the "not assessed" paths."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from bearingrqa.robustness import (
    MINIMA_SHARE,
    RobustnessSettings,
    chance_text,
    experiment_chance,
    hit_tables,
    model_null,
    model_shares,
    noise_hit_rate,
    p_values,
    percentile_band,
    permutation_null,
    permute_along_ric,
    sensitivity_chance,
    sensitivity_significance,
    step_location,
    study_table_test,
    study_test,
    summarise_null,
    three_way_verdict,
    top_group_meets,
)
from bearingrqa.sensitivity import (
    SensitivitySettings,
    analyse,
    hit_mask,
    is_hit,
    quadratic_fit,
    quadratic_fits,
    study_table_7_10,
)

CN = (22.0, 39.0)
SETTINGS = SensitivitySettings("CN", CN, 4)
RICS = np.array([8.0, 16.0, 25.0, 32.0, 40.0, 48.0])
QUANTS = ("DET", "ENTR", "TT")
FAST = RobustnessSettings(seed=7, permutations=200, noise_draws=400, bootstrap=200, model_permutations=200,
                          study_draws=200)


def make_cube(truth, n_bearings=10, rics=RICS, speeds=(10.0, 30.0), n_windows=3, noise_sd=1.0, seed=0,
              quantifiers=QUANTS, mounted_sd=1.0):
    """A cube (bearing, ric, speed, window) whose quantifiers are ``truth(x, rng, shape)`` at each recording's
    mounted clearance x (nominal + N(0, mounted_sd)) plus N(0, noise_sd) window noise."""
    rng = np.random.default_rng(seed)
    shape = (n_bearings, len(rics), len(speeds))
    x = np.asarray(rics)[None, :, None] + mounted_sd * rng.standard_normal(shape)
    dims = ("bearing", "ric", "speed", "window")
    data = {q: (dims, truth(x, rng, shape)[..., None] + noise_sd * rng.standard_normal((*shape, n_windows)),
                {"units": "1"}) for q in quantifiers}
    return xr.Dataset(
        {**data, "mounted_ric_um": (dims[:3], x), "operating_ric_um": (dims[:3], x - 1.0),
         "n_windows": (dims[:3], np.full(shape, n_windows))},
        coords={"bearing": [f"B{i:02d}" for i in range(n_bearings)], "ric": np.asarray(rics, float),
                "speed": np.asarray(speeds, float), "window": np.arange(n_windows)},
        attrs={"data_source": "virtual-rig"})


def overall(ds, fit=None, basis="mounted"):
    sel = ds.sel(fit=fit or ds.attrs["headline_fit"], basis=basis, quantifier_row="mean", column="mean")
    return {v: float(sel[v]) for v in ("observed_pct", "null_mean_pct", "null_low_pct", "null_high_pct",
                                        "p_permutation", "noise_chance_pct", "ci_low_pct", "ci_high_pct")}


def test_batched_fits_equal_the_single_fit():
    rng = np.random.default_rng(1)
    x = np.sort(rng.uniform(5, 50, (500, 6)), axis=1)
    y = rng.normal(size=(500, 6)) * rng.uniform(0.01, 50, (500, 1)) + rng.uniform(-100, 100, (500, 1))
    y[::7, 2] = np.nan
    y[::11, :4] = np.nan  # two points left: not fitted
    x[::13, 1] = x[::13, 0]  # a repeated x
    x[::17, :] = 20.0  # one distinct x: not fitted
    batch = quadratic_fits(x, y)
    single = np.array([quadratic_fit(a, b) for a, b in zip(x, y, strict=True)])
    assert (np.isnan(batch) == np.isnan(single)).all()
    np.testing.assert_allclose(batch, single, rtol=1e-7, atol=1e-9)
    np.testing.assert_array_equal(hit_mask(batch, CN), [is_hit(c, CN) for c in single])


def _quadratic_fits_numpy(x, y):
    """The vectorised numpy formulation the numba kernel of ``quadratic_fits`` replaced: its bitwise oracle."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    ok = np.isfinite(x) & np.isfinite(y)
    lo = np.where(ok, x, np.inf).min(axis=-1, keepdims=True)
    hi = np.where(ok, x, -np.inf).max(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore"):
        centre = np.where(np.isfinite(lo), 0.5 * (lo + hi), 0.0)
        half = np.where(np.isfinite(lo) & (hi > lo), 0.5 * (hi - lo), 1.0)
    t = np.where(ok, (x - centre) / half, 0.0)
    w = ok.astype(float)
    yw = np.where(ok, y, 0.0)
    t2 = t * t
    s0, s1, s2, s3, s4 = (w.sum(-1), (w * t).sum(-1), (w * t2).sum(-1), (w * t2 * t).sum(-1), (w * t2 * t2).sum(-1))
    b0, b1, b2 = yw.sum(-1), (yw * t).sum(-1), (yw * t2).sum(-1)
    a00, a01, a02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
    a11, a12, a22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
    det = s0 * a00 + s1 * a01 + s2 * a02
    xs = np.sort(np.where(ok, x, np.nan), axis=-1)
    distinct = ok.any(axis=-1) + (np.diff(xs, axis=-1) > 0).sum(axis=-1)
    good = (distinct >= 3) & (det > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        det = np.where(good, det, np.nan)
        k0 = (a00 * b0 + a01 * b1 + a02 * b2) / det
        k1 = (a01 * b0 + a11 * b1 + a12 * b2) / det
        k2 = (a02 * b0 + a12 * b1 + a22 * b2) / det
    c, h = centre[..., 0], half[..., 0]
    return np.stack([k0 - k1 * c / h + k2 * c * c / (h * h), k1 / h - 2.0 * k2 * c / (h * h), k2 / (h * h)],
                    axis=-1)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6, 7, 8, 9, 16, 17, 130, 300])
def test_batched_fits_are_the_bits_of_the_numpy_formulation(n):
    """The kernel's sums are numpy's pairwise sums (sequential below 8 points, eight running sums up to 128, halves
    above): the same coefficients bit for bit, with NaNs, repeated and single x. Failed once with the row's first
    point added after the sum of the others, once with a plain sequential sum (n >= 9)."""
    rng = np.random.default_rng(n)
    x = rng.choice(RICS, size=(400, n)) + rng.normal(0, 1, (400, n)) * rng.integers(0, 2, (400, 1))
    y = rng.normal(0, 1, (400, n)) * 10 ** rng.uniform(-3, 3, (400, 1)) + rng.uniform(-50, 50, (400, 1))
    y[rng.random((400, n)) < 0.1] = np.nan
    x[rng.random((400, n)) < 0.05] = np.nan
    x[::9] = 20.0  # one distinct x
    got = quadratic_fits(x.reshape(20, 20, n), y.reshape(20, 20, n))
    assert got.shape == (20, 20, 3)
    np.testing.assert_array_equal(got.reshape(400, 3), _quadratic_fits_numpy(x, y))
    assert np.isfinite(got).any() or n < 3


def test_noise_chance_reproduces_spec_reference_figures():
    rng = np.random.default_rng(2)
    middle = noise_hit_rate(np.array([16.0, 25.0, 32.0, 40.0]), CN, 40_000, rng, scatter_sd_um=1.0)
    all_six = noise_hit_rate(RICS, CN, 40_000, rng, scatter_sd_um=1.0)
    assert middle == pytest.approx(0.36, abs=0.015)  # SPEC §13: ≈ 36 %
    assert all_six == pytest.approx(0.30, abs=0.015)  # ≈ 30 %


def test_planted_minimum_at_30um_is_far_above_its_null():
    cube = make_cube(lambda x, rng, shape: 0.05 * (x - 30.0) ** 2, noise_sd=0.3)
    ds = sensitivity_significance(cube, SETTINGS, FAST)
    head = overall(ds)
    assert ds.attrs["status"] == "ok"
    assert head["observed_pct"] >= 90.0
    assert head["null_high_pct"] < head["observed_pct"] - 30.0
    assert head["p_permutation"] < 0.01
    assert 25.0 < head["null_mean_pct"] < 50.0 and 25.0 < head["noise_chance_pct"] < 45.0
    assert head["ci_low_pct"] > 80.0
    # the observed tables are the sensitivity analysis's own
    res = analyse(cube, SETTINGS)
    obs = ds["observed_pct"].values[:, :, :-1, :-1]
    np.testing.assert_allclose(obs, res["sensitivity_pct"].transpose("fit", "basis", "quantifier", "speed").values)
    assert (ds["p_permutation"].sel(column="mean").values < 0.01).all()
    # its p-values are (1 + #{null ≥ observed}) / (B + 1) of its own null draws
    ge = (ds["null_pct"] >= ds["observed_pct"] - 1e-9 * np.maximum(1.0, abs(ds["observed_pct"]))).sum("draw")
    np.testing.assert_allclose(ds["p_permutation"], (1.0 + ge) / (ds.sizes["draw"] + 1.0))


def test_pure_noise_false_positive_rate_is_alpha():
    """200 seeded pure-noise cubes (10 bearings × 4 clearances × 2 speeds × 4 quantifiers) in one batch: the
    permutation p of the overall mean is below 0.05 in 2–8 % of them, and the observed value lies in its 95 %
    null band in about 95 %."""
    rng = np.random.default_rng(3)
    n_cubes, nb, ns, nq = 200, 10, 2, 4
    nominal = np.array([16.0, 25.0, 32.0, 40.0])
    x = nominal + rng.standard_normal((n_cubes, nb, ns, 1, 4))
    y = rng.standard_normal((n_cubes, nb, ns, nq, 4))
    observed = hit_tables(y, x, CN)[..., 0, -1, -1]  # (cube,) overall mean, one basis
    null = permutation_null(y, x, CN, 200, rng)[..., 0, -1, -1]  # (draw, cube)
    p = p_values(null, observed)
    low, high = percentile_band(null)
    fpr = float(np.mean(p < 0.05))
    assert 0.02 <= fpr <= 0.08, fpr
    assert np.mean((observed >= low) & (observed <= high)) >= 0.9
    assert float(np.mean(observed)) == pytest.approx(36.0, abs=2.0)  # the noise chance level of this design


def test_p_values_by_hand():
    """p = (1 + #{null ≥ observed}) / (B + 1), never #/B (issue 24): null 1, 2, 3, 4 and observed 3 give
    (1 + 2) / (4 + 1) = 0.6 from every p function of the robustness stage."""
    null = np.array([1.0, 2.0, 3.0, 4.0])
    assert p_values(null, np.array(3.0)) == pytest.approx(0.6)
    two = np.stack([null, 10.0 * null], axis=1)  # draws first; two cells
    np.testing.assert_allclose(p_values(two, np.array([3.0, 45.0])), [0.6, 0.2])
    np.testing.assert_allclose(p_values(np.append(null, np.nan)[:, None], np.array([3.0, 0.0, 5.0, np.nan])),
                               [0.6, 1.0, 0.2, np.nan])  # NaN draws left out: B = 4
    s = summarise_null(3.0, null)
    assert (s.p_value, s.n_null, s.null_mean) == (pytest.approx(0.6), 4, 2.5)
    assert summarise_null(3.0, np.append(null, np.nan)).p_value == pytest.approx(0.6)
    assert summarise_null(5.0, null).p_value == pytest.approx(0.2)
    # the study's overall mean against its Monte Carlo null: every cell 3 of 10 bearings, 30 %
    flat = study_table_7_10().drop(columns="mean") * 0 + 30.0
    _, summary = study_table_test(flat, 0.36, 10, np.array([10.0, 20.0, 30.0, 40.0]))
    assert summary["overall_pct"] == pytest.approx(30.0) and summary["p_monte_carlo"] == pytest.approx(0.6)
    # the sensitivity page: the mean against its draws, the top-3 criterion met by 2 of 4 draws
    one = {"fit": ["middle4"], "basis": ["mounted"], "quantifier_row": ["mean"], "column": ["mean"]}
    cell = (tuple(one), np.full((1, 1, 1, 1), 3.0))
    ds = xr.Dataset(
        {"observed_pct": cell, "ci_low_pct": cell, "ci_high_pct": cell, "noise_chance_pct": cell,
         "p_permutation": cell, "null_pct": (("draw", *one), null.reshape(4, 1, 1, 1, 1)),
         "top3_observed": (("fit", "basis"), [[1.0]]), "top3_chance": (("fit", "basis"), [[0.5]]),
         "top3_bootstrap": (("fit", "basis"), [[0.5]])},
        coords=one, attrs={"status": "ok", "headline_fit": "middle4", "permutations": 4})
    entries = sensitivity_chance(ds, 73.33)
    assert entries["sensitivity_mean"]["p_value"] == pytest.approx(0.6)
    assert entries["sensitivity_top3"]["p_value"] == pytest.approx(0.6)


def test_linear_trend_gives_no_hits():
    def trend(x, rng, shape):  # a straight line per (bearing, speed), rising or falling
        return 2.0 + 0.3 * x * rng.choice([-1.0, 1.0], (shape[0], 1, shape[2]))

    cube = make_cube(trend, noise_sd=0.02)
    ds = sensitivity_significance(cube, SETTINGS, FAST)
    assert np.nanmax(ds["observed_pct"].values) == 0.0
    assert (ds["p_permutation"].values[np.isfinite(ds["p_permutation"].values)] > 0.5).all()
    assert 25.0 < overall(ds)["noise_chance_pct"] < 45.0  # the chance level does not depend on the data


def test_bootstrap_intervals_cover_a_known_rate():
    """Each (bearing, speed, quantifier) is a true parabola with its minimum at 30 µm with probability 0.4, else a
    straight line: every cell's true sensitivity is 40 %. The bootstrap 95 % intervals of 120 cells cover it at
    least 90 % of the time."""
    rate = 0.4
    quants = ("DET", "L", "ENTR", "LAM", "TT", "RPDE")

    def truth(x, rng, shape):
        hit = rng.random((*shape[:1], 1, *shape[2:])) < rate
        return np.where(hit, 0.05 * (x - 30.0) ** 2, 0.5 * x)

    cube = make_cube(truth, n_bearings=40, rics=[16.0, 25.0, 32.0, 40.0], speeds=np.arange(10.0, 30.0), n_windows=2,
                     noise_sd=0.01, seed=10, quantifiers=quants)
    ds = sensitivity_significance(cube, SETTINGS, RobustnessSettings(seed=5, permutations=2, noise_draws=2,
                                                                     bootstrap=200))
    sel = ds.sel(fit=ds.attrs["headline_fit"], basis="mounted").drop_sel(quantifier_row="mean", column="mean")
    covered = (sel["ci_low_pct"] <= 100 * rate) & (100 * rate <= sel["ci_high_pct"])
    assert covered.size == 120
    assert float(covered.mean()) >= 0.90, float(covered.mean())


def test_effect_size_finds_a_planted_effect_and_sits_at_chance_on_noise():
    step = make_cube(lambda x, rng, shape: np.where(x > 30.0, 3.0, 0.0), n_windows=4, noise_sd=1.0, seed=4)
    noise = make_cube(lambda x, rng, shape: np.zeros(shape), n_windows=4, noise_sd=1.0, seed=5)
    ds_step = sensitivity_significance(step, SETTINGS, FAST)
    ds_noise = sensitivity_significance(noise, SETTINGS, FAST)
    g, n = 6, 6 * 4
    assert float(ds_step["eta2"].sel(quantifier_row="mean", column="mean")) > 0.5
    assert (ds_step["eta2_p"].values < 0.01).all()  # every cell: B = 200 gives p = 1/201
    chance = (g - 1) / (n - 1)  # E[η²] of i.i.d. windows
    assert float(ds_noise["eta2_null_mean"].sel(quantifier_row="mean", column="mean")) == pytest.approx(chance,
                                                                                                      abs=0.01)
    assert float(ds_noise["eta2"].sel(quantifier_row="mean", column="mean")) == pytest.approx(chance, abs=0.06)
    assert float(ds_noise["eta2_p"].sel(quantifier_row="mean", column="mean")) > 0.01


def test_study_table_is_tested_binomially_with_bh():
    study = study_test(SETTINGS, RobustnessSettings(study_draws=300))
    table, summary = study
    cells = table[table.speed != "mean"]
    assert len(cells) == 60 and set(cells.bearings) == {10}
    p0 = summary["chance_pct"] / 100
    assert p0 == pytest.approx(0.36, abs=0.02)
    row = cells.iloc[0]
    assert row.p_binomial == pytest.approx(stats.binomtest(int(row.hits), 10, p0, alternative="greater").pvalue)
    np.testing.assert_allclose(cells.p_bh, stats.false_discovery_control(cells.p_binomial, method="bh"))
    assert (cells.p_bh >= cells.p_binomial - 1e-12).all()
    assert summary["overall_pct"] == pytest.approx(73.33, abs=0.01)
    assert summary["p_identical_quantifiers"] > summary["p_independent_cells"]
    assert summary["null_high_pct"] < 50.0 and summary["p_monte_carlo"] == pytest.approx(1 / 301)
    # a table of chance-level counts is not significant
    flat = study_table_7_10().drop(columns="mean") * 0 + 40.0
    _, chance = study_table_test(flat, p0, 10, np.full(100, 36.0))
    assert chance["cells_significant_bh"] == 0 and chance["p_independent_cells"] > 0.01


def test_model_statistics_and_their_permutation_nulls():
    rics = np.arange(1.0, 50.5, 1.0)
    rng = np.random.default_rng(6)
    quiet = np.where(rics < 30.0, 1.0, 5.0) + 0.1 * rng.random((5, rics.size))  # (speed, ric)
    means = rng.random((12, 5, rics.size))  # random curves
    shares = model_shares(rics, quiet, means)
    assert shares["model_quiet_band"] == 1.0 and shares["model_step_30um"] == 1.0
    np.testing.assert_allclose(shares["step_um"], 29.5)
    nulls = model_null(rics, quiet, means, 300, rng)
    assert nulls["model_quiet_band"].p_value < 0.01 and nulls["model_step_30um"].p_value < 0.01
    window = np.mean(np.abs(rics[rics >= 10.0] - 30.0) <= 5.0)  # argmin of a random curve: uniform over the grid
    assert nulls["model_minima_30um"].null_mean == pytest.approx(window, abs=0.02)
    assert MINIMA_SHARE > window  # a third is above chance, but not by far

    def best_step(r, s):  # the model page's former loop
        best = (np.inf, np.nan)
        for k in range(1, r.size):
            sse = ((s[:k] - s[:k].mean()) ** 2).sum() + ((s[k:] - s[k:].mean()) ** 2).sum()
            if sse < best[0]:
                best = (sse, 0.5 * (r[k - 1] + r[k]))
        return best[1]

    series = rng.random((20, rics.size)) + np.where(rics > rng.uniform(10, 45, (20, 1)), 1.0, 0.0)
    keep = rics >= 5.0
    np.testing.assert_allclose(step_location(rics, series), [best_step(rics[keep], s[keep]) for s in series])


def test_permutation_along_ric_keeps_values_and_shares_a_speed():
    rng = np.random.default_rng(8)
    base = rng.random((1, 2, 10))  # (quantifier, speed, ric): every quantifier = base + 100 q
    v = base + 100.0 * np.arange(4)[:, None, None]
    cols = np.arange(10) >= 3
    perm = permute_along_ric(v, cols, 5, rng, shared_axes=1)
    np.testing.assert_array_equal(perm[..., ~cols], np.broadcast_to(v[..., ~cols], perm[..., ~cols].shape))
    np.testing.assert_allclose(np.sort(perm, -1), np.broadcast_to(np.sort(v, -1), perm.shape))
    shifted = perm - 100.0 * np.arange(4)[None, :, None, None]
    np.testing.assert_allclose(shifted, np.broadcast_to(shifted[:, :1], shifted.shape))  # one permutation per speed
    assert not np.allclose(shifted[:, :, 0], shifted[:, :, 1])  # the speeds get their own


def test_three_way_verdict():
    assert three_way_verdict("reproduced", 0.01, 0.05) == "reproduced"
    assert three_way_verdict("reproduced", 0.2, 0.05) == "indistinguishable from chance"
    assert three_way_verdict("reproduced", None, 0.05) == "reproduced"  # no null for the finding
    assert three_way_verdict("not reproduced", 0.9, 0.05) == "not reproduced"
    assert three_way_verdict("not assessed", 0.01, 0.05) == "not assessed"
    assert chance_text(None)[1] == "—"


def test_top_group_matches_top_quantifiers():
    import pandas as pd

    from bearingrqa.sensitivity import top_quantifiers

    names = ["DET", "L", "ENTR", "TT", "RPDE", "V_max"]
    rng = np.random.default_rng(9)
    for values in rng.choice([40.0, 60.0, 80.0, np.nan], (200, len(names))):
        top = [q for q, _ in top_quantifiers(pd.Series(values, index=names))]
        expected = all(q in top for q in ("ENTR", "TT", "RPDE")) and len(top) <= 5
        assert bool(top_group_meets(values, names)) == expected


def test_chance_entries_of_the_pages():
    cube = make_cube(lambda x, rng, shape: 0.05 * (x - 30.0) ** 2, noise_sd=0.3)
    ds = sensitivity_significance(cube, SETTINGS, FAST)
    entries = sensitivity_chance(ds, 73.33)
    mean = entries["sensitivity_mean"]
    assert mean["observed"] > 90.0 and mean["criterion_met"] is False  # criterion: |run − 73.3| ≤ 10 pp
    assert mean["p_value"] < 0.01 and mean["interval"][0] <= mean["observed"] <= mean["interval"][1]
    assert entries["sensitivity_top3"]["criterion_met"] is not None
    # ΔT: exact chance of an interior peak at every speed, (n − 2)/n per speed
    dt = np.broadcast_to(-(RICS[None, :, None] - 25.0) ** 2, (10, 6, 2))
    cube = cube.assign(delta_t_c=(("bearing", "ric", "speed"), dt.copy()), tau=(("bearing", "ric", "speed"),
                       np.full((10, 6, 2), 8.0)), m=(("bearing", "ric", "speed"), np.full((10, 6, 2), 3.0)))
    cube.attrs["embedding_mode"] = "auto"
    exp = experiment_chance(cube)
    assert exp["experiment_delta_t"]["criterion_met"] is True
    assert exp["experiment_delta_t"]["p_value"] == pytest.approx((4 / 6) ** 2)
    assert exp["experiment_embedding"]["observed"] == 100.0 and exp["experiment_embedding"]["interval"][0] > 70.0


def test_too_few_clearances_or_bearings_are_not_assessed():
    two = make_cube(lambda x, rng, shape: x, rics=[16.0, 32.0])
    ds = sensitivity_significance(two, SETTINGS, FAST)
    assert ds.attrs["status"].startswith("not assessed: needs ≥ 3 clearances")
    assert np.isnan(ds["observed_pct"].values).all() and np.isnan(ds["eta2"].values).all()
    assert sensitivity_chance(ds, 73.3)["sensitivity_mean"]["status"] == ds.attrs["status"]
    one = make_cube(lambda x, rng, shape: x, n_bearings=1)
    assert "needs ≥ 2 bearings" in sensitivity_significance(one, SETTINGS, FAST).attrs["status"]
    single_window = make_cube(lambda x, rng, shape: x, n_windows=1)
    ds = sensitivity_significance(single_window, SETTINGS, FAST)
    assert ds.attrs["status"] == "ok" and ds.attrs["effect_size_status"].startswith("not assessed")


def test_settings_errors_name_the_key(config):
    from bearingrqa.config import ConfigError

    settings = RobustnessSettings.from_config(config)
    assert settings.seed == config["seed"] and settings.permutations == config["robustness"]["permutations"]
    config["robustness"]["study_design"]["ric_um"] = [16.0, 8.0, 25.0]
    with pytest.raises(ConfigError, match="robustness.study_design.ric_um"):
        RobustnessSettings.from_config(config)
    config["robustness"]["study_design"]["ric_um"] = [8.0, 16.0, 25.0]
    config["robustness"]["alpha"] = 0.9
    with pytest.raises(ConfigError, match="robustness.alpha"):
        RobustnessSettings.from_config(config)
