"""The specification curve of the headline sensitivity (issue 24): planted truths on synthetic arrays — a clearance
minimum that holds under every specification makes them all beyond chance; pure noise makes about α of them beyond
chance; the best of k specifications exceeds its max-over-specifications null in about α of seeded runs (and its own
single-specification null far more often); the specifications share one permutation per draw; the run's own
specification is the sensitivity stage's headline; the RQA of a choice is that of the RQA engine; the grid and its
jobs in the workflow."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from snakemake_runs import checkout, snakemake

from bearingrqa.config import ConfigError
from bearingrqa.robustness import (
    RQASpec,
    SpecificationSettings,
    aggregate_windows,
    curve_arrays,
    null_ranks_p,
    place,
    read_curve,
    specification_curve,
    specification_rqa,
)
from bearingrqa.sensitivity import TABLE_QUANTIFIERS, SensitivitySettings, analyse, sensitivity_table

RIC = np.array([8.0, 16.0, 25.0, 32.0, 40.0, 48.0])
FITS = [slice(1, 5), slice(0, 6)]  # middle 4, all 6
NORMAL = (22.0, 39.0)
STUDY = 73.3


def _design(rng, nb, ns):
    """x (bearing, ric, speed, basis): mounted = nominal + N(0, 1 µm); operating = mounted − 1 µm."""
    mounted = RIC[None, :, None] + rng.standard_normal((nb, RIC.size, ns))
    return np.stack([mounted, mounted - 1.0], axis=-1)


def _noise(rng, n_rqa, nb, ns, nq, nw, rho=0.7):
    """Window values of ``n_rqa`` RQA choices, correlated (ρ) as RQAs of the same windows are, independent of x."""
    common = rng.standard_normal((1, nb, RIC.size, ns, nq, nw))
    return rho * common + np.sqrt(1 - rho ** 2) * rng.standard_normal((n_rqa, nb, RIC.size, ns, nq, nw))


def _curve(values, x, n_perm, n_boot, seed):
    a = curve_arrays(values, np.full(values.shape[1:4], values.shape[-1]), x, FITS, ["mean", "median"], NORMAL,
                     n_perm, n_boot, np.random.default_rng(seed), np.random.default_rng(seed + 1))
    k = a.observed.size
    return a, read_curve(a.observed.reshape(k), a.null.reshape(n_perm, k), a.boot.reshape(n_boot, k), 0.05, STUDY)


def test_planted_minimum_under_every_specification_is_beyond_chance():
    rng = np.random.default_rng(1)
    nb, ns, nq, nw = 6, 2, 3, 3
    x = _design(rng, nb, ns)
    mounted = x[..., 0]
    # every RQA choice sees the minimum at 30 µm, with its own scale and noise
    values = np.stack([s * (mounted[..., None, None] - 30.0) ** 2 + 8.0 * rng.standard_normal((nb, RIC.size, ns, nq,
                                                                                              nw))
                       for s in (1.0, 0.5, 2.0)])
    arrays, (cols, summary) = _curve(values, x, n_perm=199, n_boot=50, seed=3)
    assert arrays.observed.shape == (2, 2, 3, 2)  # fit, basis, rqa, aggregation
    assert cols["beyond_chance"].all() and (cols["p"] < 0.05).all()
    assert (cols["headline_pct"] > cols["null_high_pct"]).all() and (cols["ci_low"] > cols["null_mean_pct"]).all()
    assert summary["share_beyond_chance"] == 1.0 and summary["p_share"] < 0.05
    assert summary["p_best"] < 0.05 and summary["best_pct"] > summary["best_null_high_pct"]
    # far from the study's 73.3 % (all hit: 100 %): beyond chance, but not the study's value
    assert set(cols["verdict"]) == {"not reproduced"} and summary["best_verdict"] == "not reproduced"


@pytest.fixture(scope="module")
def noise_runs():
    """100 seeded runs on pure noise (10 bearings, 6 quantifiers, 2 RQA choices: 8 specifications, B = 99): per run
    the share beyond chance, its null mean, the mean of the specifications' p, the best's max-null p, whether the
    best exceeds its max-null band, and whether it exceeds its own specification's band."""
    out = []
    for run in range(100):
        rng = np.random.default_rng(1000 + run)
        x = _design(rng, 10, 1)[..., :1]
        _, (cols, s) = _curve(_noise(rng, 2, 10, 1, 6, 3), x, n_perm=99, n_boot=0, seed=run)
        own = cols.loc[cols["headline_pct"].idxmax()]
        out.append((s["share_beyond_chance"], s["share_null_mean"], cols["p"].mean(), s["p_best"],
                    s["best_pct"] > s["best_null_high_pct"], own["headline_pct"] > own["null_high_pct"]))
    return np.array(out, dtype=float)


def test_pure_noise_puts_about_alpha_of_the_specifications_beyond_chance(noise_runs):
    share, share_null, mean_p = noise_runs[:, :3].mean(axis=0)
    # the headline is a share of 60 fits: the permutation p is slightly conservative (ties), ≈ 3 % instead of 5 %
    assert 0.01 <= share <= 0.08, share
    assert abs(share - share_null) < 0.02, (share, share_null)  # the share's own null sees the same discreteness
    assert 0.44 <= mean_p <= 0.62, mean_p  # the p of a specification is uniform on noise


def test_max_over_specifications_null_is_right_on_noise(noise_runs):
    p_best = noise_runs[:, 3]
    assert 0.01 <= np.mean(p_best < 0.05) <= 0.10, np.mean(p_best < 0.05)  # about α
    above_band = np.mean(noise_runs[:, 4])
    assert above_band <= 0.06  # above the band's 97.5 % point: about 2.5 %
    assert 0.42 <= p_best.mean() <= 0.60 and 0.15 <= np.mean(p_best < 0.25) <= 0.35  # uniform
    # the best specification read against its own single-specification band: the multiplicity the max null removes
    naive = noise_runs[:, 5].mean()
    assert naive >= 0.08 and naive > 3 * above_band, (naive, above_band)
    print(f"noise: p_best < 0.05 in {np.mean(p_best < 0.05):.3f}, above the max band {above_band:.3f}, "
          f"above the best's own band {naive:.3f}, mean p_best {p_best.mean():.3f}")


def test_every_specification_shares_one_permutation_per_draw():
    rng = np.random.default_rng(5)
    x = _design(rng, 6, 2)
    one = _noise(rng, 1, 6, 2, 3, 3)
    arrays, _ = _curve(np.concatenate([one, one]), x, n_perm=50, n_boot=20, seed=9)
    # two identical RQA choices: identical null and bootstrap draws, draw by draw
    np.testing.assert_array_equal(arrays.null[..., 0, :], arrays.null[..., 1, :])
    np.testing.assert_array_equal(arrays.boot[..., 0, :], arrays.boot[..., 1, :])
    assert np.isfinite(arrays.null).all() and arrays.null.std(axis=0).min() > 0
    # fit (b)'s draw is the order of its middle clearances' keys in fit (a)'s draw: the two fits' null headlines
    # of one draw come from one relabelling, so they are correlated (independent draws: ρ ≈ 0)
    rho = np.corrcoef(arrays.null[:, 0, 0, 0, 0], arrays.null[:, 1, 0, 0, 0])[0, 1]
    assert rho > 0.3, rho


def test_null_ranks_p_is_each_draw_against_the_others():
    null = np.array([[1.0, 5.0], [2.0, 5.0], [3.0, 4.0], [4.0, 5.0]])
    p = null_ranks_p(null)
    # column 0: the draw 3.0 against the others {1, 2, 4}: (1 + 1) / 4
    np.testing.assert_allclose(p[:, 0], [4 / 4, 3 / 4, 2 / 4, 1 / 4])
    np.testing.assert_allclose(p[:, 1], [3 / 4, 3 / 4, 4 / 4, 3 / 4])


def test_median_aggregation_and_missing_windows():
    v = np.array([[1.0, 2.0, 10.0], [np.nan, 3.0, 5.0], [np.nan, np.nan, np.nan]])
    np.testing.assert_allclose(aggregate_windows(v, "mean"), [13 / 3, 4.0, np.nan])
    np.testing.assert_allclose(aggregate_windows(v, "median"), [2.0, 4.0, np.nan])
    with pytest.raises(ValueError, match="mean or median"):
        aggregate_windows(v, "mode")


def _cube(rng, nb=5, ns=2, nw=3):
    shape = (nb, RIC.size, ns, nw)
    mounted = RIC[None, :, None] + rng.standard_normal(shape[:3])
    data = {q: (("bearing", "ric", "speed", "window"), rng.standard_normal(shape)) for q in TABLE_QUANTIFIERS}
    data["mounted_ric_um"] = (("bearing", "ric", "speed"), mounted)
    data["operating_ric_um"] = (("bearing", "ric", "speed"), mounted - 1.0)
    data["n_windows"] = (("bearing", "ric", "speed"), np.full(shape[:3], nw))
    return xr.Dataset(data, coords={"bearing": [f"B{i:02d}" for i in range(1, nb + 1)], "ric": RIC,
                                    "speed": [10.0, 30.0][:ns], "window": np.arange(nw)},
                      attrs={"data_source": "virtual-rig"})


def _grid(**kw):
    base = {"rate": [0.05], "threshold": ["rate"], "epsilon_std": 0.5, "embedding": ["estimated", "study"],
            "norm": ["max"], "fit": ["middle", "all"], "basis": ["mounted", "operating"],
            "aggregation": ["mean", "median"], "study_tau": 8, "study_m": 3, "jobs": 1}
    base.update(kw)
    return {"robustness": {"specifications": base}, "recurrence": {"theiler": 1}}


def test_the_runs_own_specification_is_the_sensitivity_stages_headline():
    rng = np.random.default_rng(11)
    cube = _cube(rng)
    sens = SensitivitySettings()
    grid = SpecificationSettings.from_config(_grid())
    other = {"rr0.05-max-study": rng.standard_normal((5, RIC.size, 2, len(TABLE_QUANTIFIERS), 3))}
    table, draws, summary = specification_curve(cube, {"rr0.05-max-estimated": None, **other}, grid, sens, 0.05,
                                                40, 30, seed=7)
    assert len(table) == 16 and summary["status"] == "ok" and summary["reused_rqa"] == ["rr0.05-max-estimated"]
    result = analyse(cube, sens)
    for fit in ("middle4", "all6"):
        for basis in ("mounted", "operating"):
            row = table[(table.rqa_spec == "rr0.05-max-estimated") & (table.fit == fit) & (table.basis == basis)
                        & (table.aggregation == "mean")]
            assert row["headline_pct"].item() == pytest.approx(
                sensitivity_table(result, fit, basis).loc["mean", "mean"])
    for col in ("threshold", "rate", "embedding", "norm", "fit", "basis", "aggregation", "headline_pct",
                "null_mean_pct", "null_low_pct", "null_high_pct", "p", "ci_low", "ci_high", "verdict"):
        assert col in table.columns
    assert draws["null_pct"].shape == (40, 16) and np.isfinite(draws["best_null_pct"]).all()
    assert summary["best_choices"]["embedding"] in ("estimated", "study")


def test_too_few_bearings_is_not_assessed():
    rng = np.random.default_rng(2)
    cube = _cube(rng, nb=1)
    table, _, summary = specification_curve(cube, {}, SpecificationSettings.from_config(_grid(embedding=["estimated"])),
                                            SensitivitySettings(), 0.05, 10, 10, seed=1)
    assert summary["status"].startswith("not assessed") and set(table["verdict"]) == {"not assessed"}


def test_grid_rqa_choices_and_config_errors():
    grid = SpecificationSettings.from_config(_grid(rate=[0.02, 0.05], threshold=["rate", "epsilon"],
                                                   embedding=["estimated", "study", "estimated_tau_m3"],
                                                   norm=["max", "euclidean"]))
    ids = [s.id for s in grid.rqa_specs()]
    assert len(ids) == (2 + 1) * 3 * 2 and "eps0.5sd-euclidean-estimated_tau_m3" in ids  # one ε whatever the rates
    assert len(grid.table()) == len(ids) * 8
    run = {"rate": 0.05, "norm": "max", "threshold": "rate", "theiler": 1}
    assert [s.id for s in grid.rqa_specs() if s.is_run(run)] == ["rr0.05-max-estimated"]
    eps = RQASpec("epsilon", None, 0.5, "study", "max")
    assert eps.recurrence(1) == {"threshold": "epsilon", "epsilon": 0.5, "epsilon_scale": "std", "norm": "max",
                                 "theiler": 1}
    assert eps.embedding_params(8, 3) == {"choice": "study", "tau": 8, "m": 3}
    assert grid.parts(["B1", "B2", "B3"]) == [["B1", "B2", "B3"]]
    with pytest.raises(ConfigError, match="robustness.specifications.norm"):
        SpecificationSettings.from_config(_grid(norm=["max", "max"]))
    with pytest.raises(ConfigError, match="robustness.specifications.embedding"):
        SpecificationSettings.from_config(_grid(embedding=["guessed"]))


def test_rqa_of_a_choice_is_the_engines_and_lands_in_the_cube_layout(tmp_path):
    from bearingrqa.rqa import RQASettings, rqa_windows

    rng = np.random.default_rng(4)
    t = np.arange(600)
    paths = []
    for k, (bearing, ric) in enumerate((("B01", 8.0), ("B02", 25.0))):
        w = np.sin(2 * np.pi * t / (17 + k))[None, :] + 0.1 * rng.standard_normal((2, t.size))
        ds = xr.Dataset({"acc_vertical": (("window", "sample"), w)},
                        attrs={"tau": 4 + k, "m": 5, "meta_bearing": bearing, "meta_ric_um": ric,
                               "meta_speed_hz": 30.0})
        path = tmp_path / f"{bearing}_ric{ric:02.0f}um_30Hz.nc"
        ds.to_netcdf(path, engine="netcdf4")
        paths.append(path)
    settings = RQASettings(rate=0.05)
    out = {}
    for choice in ({"choice": "estimated"}, {"choice": "study", "tau": 8, "m": 3},
                   {"choice": "estimated_tau_m3", "m": 3}):
        out[choice["choice"]] = specification_rqa(paths, settings, choice)
    assert list(out["study"]["tau"].values) == [8, 8] and list(out["estimated_tau_m3"]["tau"].values) == [4, 5]
    assert list(out["estimated"]["m"].values) == [5, 5] and list(out["estimated_tau_m3"]["m"].values) == [3, 3]
    w1 = xr.open_dataset(paths[1])["acc_vertical"].values
    direct = rqa_windows(w1, settings, 5, 3)
    np.testing.assert_allclose(out["estimated_tau_m3"]["DET"].values[1], direct["DET"])
    cube = xr.Dataset(coords={"bearing": ["B01", "B02"], "ric": [8.0, 25.0, 40.0], "speed": [30.0],
                              "window": np.arange(3)})
    placed = place([out["estimated_tau_m3"]], cube, ["DET", "TT"])
    assert placed.shape == (2, 3, 1, 2, 3)
    np.testing.assert_allclose(placed[1, 1, 0, 0, :2], direct["DET"])
    assert np.isnan(placed[0, 1]).all() and np.isnan(placed[..., 2]).all()  # absent recordings and windows


def test_workflow_computes_only_the_rqa_choices_that_are_not_the_runs(repo, tmp_path):
    """A dry run of the robustness target on config/test.yaml: one RQA job per extra choice (the run's own is the
    cube's), and a change of a fit choice reruns no RQA."""
    checkout(tmp_path, ("Snakefile", "workflow", "config", "notebooks"))

    def dry(*extra):
        proc = snakemake(["-n", "--nolock", "robustness", "--configfile", "config/test.yaml", *extra], tmp_path,
                         timeout=300)
        assert proc.returncode == 0, proc.stderr[-3000:]
        return proc.stdout

    out = dry()
    assert "rqa_spec=rr0.05-max-study" in out and "rqa_spec=rr0.05-max-estimated," not in out
    assert out.count("rule specification_rqa:") == 1 and "rule specification_curve:" in out
    out = dry("--config", "recurrence={'rate': 0.06}")  # the grid's 0.05 is no longer the run's own RQA
    assert out.count("rule specification_rqa:") == 2
