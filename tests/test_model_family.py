"""The model family (issue 29, SPEC §17): its Morris design per structural reading from the config, the point
configs, the displacement evidence of the orbit and spectrum claims, a real family through the model branch and
the ledger, and two toy families with known answers: one where a region of the inputs makes planted claims true
(the best point lands there, and the Morris ranking puts the deciding input first), and one where nothing does (the
best count sits within its max-over-design null in about 1 − α of seeded runs)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from bearingrqa.claims import (
    FAMILY_INPUTS,
    HOLDING,
    MODEL_CLAIMS,
    ClaimData,
    ClaimSettings,
    ModelFamilySettings,
    anchor,
    evaluate,
    family_summary,
    family_table,
    gather,
    line_amplitudes,
    model_evidence,
    morris_indices,
    point_config,
    points_dataset,
    revolutions_for,
    run_points,
)
from bearingrqa.claims import criteria as K
from bearingrqa.model import ModelParams

ALPHA = 0.05


def _tiny(config, readings=None, speeds=(30.0,), rics=(2.0, 5.5, 16.0, 30.0, 48.0)):
    config["robustness"]["model_family"].update(
        readings=readings or {"spec": 0, "printed_waviness": 0, "constant_damping": 0, "row2_equal": 0},
        speeds_hz=list(speeds), ric_um=list(rics), jobs=2)
    return ModelFamilySettings.from_config(config)


# ---- the design --------------------------------------------------------------------------------------------------


def test_design_has_a_morris_design_per_reading(config):
    s = ModelFamilySettings.from_config(config)
    d = s.design()
    assert list(d.columns) == ["reading", "trajectory", *FAMILY_INPUTS]
    r = dict(s.readings)
    for reading, rows in d.groupby("reading"):
        k = len(s.free_inputs(reading))
        assert len(rows) == 1 + r[reading] * (k + 1)  # its default point, then r trajectories of k + 1 points
        assert rows["trajectory"].iloc[0] == -1
    assert len(d) == 22  # the default: 2 trajectories x 9 points in SPEC's reading + 4 default points
    box = {n: (lo, hi) for n, lo, hi in s.inputs}
    design = d[d["trajectory"] >= 0]
    for name in FAMILY_INPUTS:  # within the documented ranges, and on the Morris grid of 4 levels
        lo, hi = box[name]
        assert design[name].between(lo - 1e-9, hi + 1e-9).all()
        np.testing.assert_allclose(((design[name] - lo) / (hi - lo) * 3) % 1, 0, atol=1e-9)
    traj = design[(design["reading"] == "spec") & (design["trajectory"] == 0)][list(FAMILY_INPUTS)].to_numpy()
    assert (np.count_nonzero(np.diff(traj, axis=0), axis=1) == 1).all()  # one input moves per step
    assert (d[d["reading"] == "constant_damping"]["k_ric"] == 0).all()
    pd.testing.assert_frame_equal(d, ModelFamilySettings.from_config(config).design())  # seeded
    parts = [s.part(k) for k in range(s.n_parts())]
    assert sorted(i for p in parts for i in p.index) == list(d.index)
    assert s.size() == len(d) and [s.part_size(k) for k in range(s.n_parts())] == [len(p) for p in parts]


def test_bad_family_values_name_the_key(config):
    from bearingrqa.config import ConfigError

    bad = dict(config["robustness"]["model_family"]["inputs"], k_ric=[0.0, 1.5])  # c < 0 at 50 µm
    config["robustness"]["model_family"]["inputs"] = bad
    with pytest.raises(ConfigError, match="robustness.model_family.inputs"):
        ModelFamilySettings.from_config(config)
    config["robustness"]["model_family"]["inputs"]["k_ric"] = [0.0, 0.9]
    config["robustness"]["model_family"]["readings"] = {"spec": 1, "psi0": 1}
    with pytest.raises(ConfigError, match="robustness.model_family.readings"):
        ModelFamilySettings.from_config(config)


def test_point_config_changes_only_the_point(config):
    point = {"reading": "printed_waviness", "c0_Ns_per_m": 900.0, "k_ric": 0.0, "k_f": 0.0, "mass_kg": 2.0,
             "force_y_N": 80.0, "waviness_scale": 2.0, "unbalance_scale": 0.5, "stiffness_scale": 1.3}
    cfg = point_config(config, point, 123)
    p = ModelParams.from_config(cfg["model"], cfg["bearing"], 30.0, 30.0)
    assert p.damping_y == pytest.approx(900.0) and p.mass_kg == 2.0 and p.force_y_N == 80.0
    assert p.waviness_angle == "printed" and cfg["model"]["integration"]["revolutions"] == 123
    assert p.inner_amplitude_m == pytest.approx(2 * config["model"]["waviness"]["inner_amplitude_um"] * 1e-6)
    assert p.eccentricity_m == pytest.approx(0.5 * 0.71e-6) and p.stiffness == pytest.approx(1.3 * 5.928e10)
    assert config["model"]["damping"]["c0_Ns_per_m"] == 300.0  # the original is untouched
    row2 = point_config(config, {**point, "reading": "row2_equal"}, 1)
    assert ModelParams.from_config(row2["model"], row2["bearing"], 30.0, 30.0).row2_ratio == 1.0
    s = ModelFamilySettings.from_config(config)
    default = s.design().iloc[0].to_dict()  # spec's default point: the model config itself
    same = point_config(config, default, config["model"]["integration"]["revolutions"])
    assert same["model"] == config["model"]
    assert revolutions_for(config, 50.0, 1) == 96  # one 3000-sample window at 1562.5 Hz: 1.92 s = 96 revolutions


# ---- the displacement evidence ------------------------------------------------------------------------------------


def _sim(speed, rics, x, y, t):
    """A simulation cube of planted displacements x, y (ric, time; m) with exact once-per-revolution samples."""
    k = np.arange(0, t.size, int(round(1562.5 / speed)))  # the samples at whole revolutions
    zeros = np.zeros_like(x)
    return xr.Dataset(
        {"acc_vertical": (("ric", "time"), y * 1e3 + 1.0), "acc_horizontal": (("ric", "time"), x * 1e3),
         "disp_vertical": (("ric", "time"), y), "disp_horizontal": (("ric", "time"), x),
         "poincare_x": (("ric", "revolution"), x[:, k]), "poincare_y": (("ric", "revolution"), y[:, k]),
         "poincare_ax": (("ric", "revolution"), zeros[:, k]), "poincare_ay": (("ric", "revolution"), y[:, k]),
         "damping": (("ric",), np.full(len(rics), 100.0))},
        coords={"ric": list(rics), "time": t, "revolution": np.arange(k.size)},
        attrs={"speed_hz": speed, "model_omega_c_rad_s": 2 * np.pi * 12.0, "model_n_balls": 26})


def test_line_amplitudes_recover_planted_lines():
    t = np.arange(6000) / 1562.5
    series = np.stack([3.0 * np.sin(2 * np.pi * 30.0 * t + 0.4) + 0.5 * np.cos(2 * np.pi * 156.0 * t) + 7.0,
                       np.zeros_like(t)])
    amp = line_amplitudes(t, series, np.array([30.0, 156.0, 312.0]))
    np.testing.assert_allclose(amp[0], [3.0, 0.5, 0.0], atol=2e-3)
    np.testing.assert_allclose(amp[1], 0.0)


def test_orbit_claims_read_the_displacement():
    """A closed orbit (periodic at the shaft speed) meets M7 beyond chance; the same amplitudes at random phases
    (no period) do not; M7b reads the displacements' standard deviations, M8 the spectrum's main lines."""
    rng = np.random.default_rng(29)
    speed, rics = 31.25, (5.5, 16.0, 30.0, 48.0)  # 50 samples per revolution: exact Poincaré samples
    t = np.arange(9000) / 1562.5
    amp = np.array([1.0, 3.0, 1.5, 4.0])[:, None] * 1e-6  # 5.5 and 30 µm smaller than 16 and 48 µm
    y = amp * np.sin(2 * np.pi * speed * t) + 20e-6
    x = 0.05 * amp * np.cos(2 * np.pi * speed * t)
    ev = model_evidence([_sim(speed, rics, x, y, t)], None, 199, rng)
    assert ev["harmonic_y"].sel(harmonic="1x shaft").values[0] == pytest.approx(amp[:, 0] * 1e6, rel=1e-3)
    _, outs = evaluate(ClaimData(model=ev), ClaimSettings(permutations=199), ["M7", "M7b", "M8", "M7acc"])
    assert outs["M7"].criterion_met and outs["M7"].verdict == K.REPRODUCED
    assert outs["M7"].statistic < 1e-3
    assert outs["M7b"].criterion_met and outs["M7b"].statistic == pytest.approx(0.05, rel=1e-6)
    assert outs["M8"].criterion_met  # the two named cases are the two smallest (an exact chance of 1/6)
    noisy = amp * rng.standard_normal((4, t.size)) + 20e-6
    ev = model_evidence([_sim(speed, rics, 0.05 * noisy, noisy, t)], None, 199, rng)
    _, outs = evaluate(ClaimData(model=ev), ClaimSettings(permutations=199), ["M7"])
    assert not outs["M7"].criterion_met


# ---- toy families with known answers -----------------------------------------------------------------------------


def _toy(config, margin_of, null_chance=None, seed=0, n_claims=8, draws=400):
    """A family over the real design whose claims' margins are ``margin_of(points)`` (point, claim) and whose null
    draws meet each criterion with ``null_chance`` (default: the observed criterion, no chance)."""
    rng = np.random.default_rng(seed)
    config["robustness"]["model_family"]["readings"] = {"spec": 4, "printed_waviness": 0, "constant_damping": 0,
                                                         "row2_equal": 0}
    s = ModelFamilySettings.from_config(config)
    points = s.design()
    margins = margin_of(points, rng)
    met = (margins > 0).astype(float)
    records = []
    for k in range(len(points)):
        null = (np.repeat(met[k][:, None], draws, axis=1) if null_chance is None
                else (rng.random((n_claims, draws)) < null_chance).astype(float))
        records.append({"met": met[k], "reproduced": met[k], "p": np.full(n_claims, 0.5), "margin": margins[k],
                        "verdict": np.where(met[k] > 0, K.REPRODUCED, K.NOT_REPRODUCED), "null_met": null,
                        "rms_ay": np.ones((len(s.speeds_hz), len(s.ric_um))), "roughness": 0.0})
    ds = points_dataset(points, records, s, claims=[f"C{k}" for k in range(n_claims)])
    return s, gather([ds.isel(point=slice(0, None, 2)), ds.isel(point=slice(1, None, 2))])


def test_toy_family_finds_the_planted_region_and_its_deciding_input(config):
    """Claims C0–C4 hold where the mass is above 1.5 kg (margin linear in the mass, other inputs add a little);
    C5–C7 never hold. The best point is in that region, and μ* ranks the mass first for each planted claim."""
    def margins(points, rng):
        m = points["mass_kg"].to_numpy()[:, None] - 1.5 + 0.01 * points["k_f"].to_numpy()[:, None]
        return np.hstack([m + 0.001 * np.arange(5), -np.ones((len(points), 3))])

    s, ds = _toy(config, margins, null_chance=0.1)  # by chance each criterion holds with probability 0.1
    indices = morris_indices(ds, s)
    summary = family_summary(ds, s, indices)
    assert summary["best_inputs"]["mass_kg"] > 1.5 and summary["best_holding"] == 5
    assert {"C0", "C1", "C2", "C3", "C4"} == set(summary["best_claims_holding"])
    assert summary["deciding_inputs"][0] == {"input": "mass_kg", "claims": 5}
    for cid in ("C0", "C4"):
        ranked = indices[(indices["target"] == cid)].sort_values("mu_star", ascending=False)
        # SALib's elementary effect is per unit of the scaled input: slope 1 /kg x the 1.5 kg range
        assert ranked["input"].iloc[0] == "mass_kg" and ranked["mu_star"].iloc[0] == pytest.approx(1.5)
        assert ranked["input"].iloc[1] == "k_f" and ranked["mu_star"].iloc[1] == pytest.approx(0.01)
        assert ranked["mu_star"].iloc[2:].max() == 0.0  # inputs that do not move the margin: μ* = 0
    holding = indices[indices["target"] == HOLDING].set_index("input")["mu_star"]
    assert holding.idxmax() == "mass_kg"
    assert summary["p_best"] < ALPHA and summary["beyond_null"]  # 5 of 8 at the best of 37 points: beyond chance
    table = family_table(ds)
    assert (table.loc[table["mass_kg"] > 1.5, "claims_holding"] == 5).all()
    assert (table.loc[table["mass_kg"] < 1.5, "claims_holding"] == 0).all()


def test_toy_family_without_a_region_stays_within_its_null(config):
    """Every claim holds at every point by chance alone (probability 0.3, independently): the best count is within
    its max-over-design null (p ≥ α) in about 1 − α of seeded runs."""
    beyond = []
    for seed in range(60):
        def margins(points, rng):
            return np.where(rng.random((len(points), 8)) < 0.3, 1.0, -1.0)

        s, ds = _toy(config, margins, null_chance=0.3, seed=seed)
        summary = family_summary(ds, s, morris_indices(ds, s))
        beyond.append(summary["beyond_null"])
    assert np.mean(beyond) <= 0.15  # ≈ α = 0.05: at most 9 of 60


# ---- a real family through the model branch and the ledger -----------------------------------------------------------


def test_family_through_the_model_branch_and_the_ledger(config):
    """Each reading's default point: a model sweep through the model's preprocessing and RQA judged by the ledger;
    a point's draws do not depend on the job split; S4 and S5 read the readings' default points."""
    from bearingrqa.robustness import RobustnessSettings

    s = _tiny(config)
    rob = RobustnessSettings.from_config(config)
    cs = ClaimSettings.from_config(config)
    cs = ClaimSettings(**{**cs.__dict__, "permutations": 50})
    ds = gather([run_points(config, s.part(k), s, cs, lambda i: rob.rng("family", i)) for k in range(s.n_parts())])
    assert list(ds["reading"].values) == ["spec", "printed_waviness", "constant_damping", "row2_equal"]
    assert list(ds["claim"].values) == list(MODEL_CLAIMS)
    verdicts = set(ds["claim_verdict"].values.ravel())
    assert verdicts <= {K.REPRODUCED, K.NOT_REPRODUCED, "indistinguishable from chance", K.NOT_ASSESSED,
                        "untestable at α"}
    assert not np.allclose(ds["rms_ay"].values[0], ds["rms_ay"].values[1])  # the printed waviness differs
    again = run_points(config, s.design().iloc[[2]], s, cs, lambda i: rob.rng("family", i))
    np.testing.assert_array_equal(again["claim_null_met"].values, ds.sel(point=[2])["claim_null_met"].values)
    assert anchor(ds, "row2_equal") == 3
    _, outs = evaluate(ClaimData(family=ds), cs, ["S4", "S5"])
    assert outs["S5"].verdict != K.NOT_ASSESSED and np.isfinite(outs["S5"].statistic)
    rel = np.abs(ds["rms_ay"].values[3] - ds["rms_ay"].values[0]) / ds["rms_ay"].values[0]
    assert outs["S5"].statistic == pytest.approx(float(np.median(rel)))
    assert outs["S4"].verdict != K.NOT_ASSESSED
    assert outs["S4"].statistic == pytest.approx(float(ds["roughness"].values[0] / ds["roughness"].values[2]))


def test_calibrated_model_is_the_best_point_on_the_main_sweep(config):
    """The calibrated model (target `calibrated`): the best point's reading and inputs on the main sweep's
    clearances, speeds and revolutions."""
    from bearingrqa.claims import calibrated_point, calibrated_settings

    s = ModelFamilySettings.from_config(config)
    best = s.design().iloc[12]
    summary = {"best_reading": best["reading"], "best_inputs": {a: best[a] for a in FAMILY_INPUTS}}
    point = calibrated_point(summary)
    assert point == {"reading": best["reading"], **{a: float(best[a]) for a in FAMILY_INPUTS}}
    wide = calibrated_settings(config, s)
    assert len(wide.ric_um) == 100 and wide.speeds_hz == (10.0, 20.0, 30.0, 40.0, 50.0) and wide.revolutions == 100
    cfg = point_config(config, point, wide.revolutions)
    assert cfg["model"]["mass_kg"] == float(best["mass_kg"])


def test_calibrated_model_is_judged_by_the_ledger(config):
    """The calibrated model's ledger: the best point's reading on the main sweep (here a short one), every model
    claim judged with its fragility."""
    from bearingrqa.claims import calibrated_model

    config["model"]["sweep"].update(ric_start_um=10.0, ric_stop_um=50.0, ric_step_um=20.0, speeds_hz=[30.0])
    config["model"]["integration"]["revolutions"] = 60  # one analysis window at 30 Hz
    cs = ClaimSettings(**{**ClaimSettings.from_config(config).__dict__, "permutations": 50})
    summary = {"best_reading": "printed_waviness",
               "best_inputs": {**ModelFamilySettings.from_config(config).design().iloc[0][list(FAMILY_INPUTS)]}}
    table, outcomes = calibrated_model(config, summary, cs)
    assert list(table["id"]) == list(MODEL_CLAIMS)
    assert set(table["robustness"]) <= {"robust", "fragile", "—"}
    assert outcomes["M7"].verdict in {K.REPRODUCED, K.NOT_REPRODUCED, "indistinguishable from chance"}
