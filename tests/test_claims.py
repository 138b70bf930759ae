"""The claims ledger's verdict mechanism (bearingrqa.claims.criteria) against planted truths, one or more per kind of
criterion: a synthetic case where the claim holds by construction gives 'reproduced', one where it fails gives 'not
reproduced', and pure noise meets an effect claim's criterion only at chance level, so 'reproduced' comes out at about
the nominal rate α (the rest 'indistinguishable from chance' or 'not reproduced'). For absence claims (insensitivity)
noise is a true case: it is 'reproduced', and wrongly rejected ('not reproduced') at about α. Constancy and printed
numbers have no chance level (a level is not changed by reordering); their tests plant holds / fails only. Plus the
study's printed numbers (Table 7.10, Tables 7.3–7.7) and the registry's completeness against SPEC §15 and
docs/claims.md."""

import re

import numpy as np
import pandas as pd
import pytest

from bearingrqa.claims import REGISTRY, ClaimData, ClaimSettings, best_point_null, counts, evaluate
from bearingrqa.claims import criteria as K

ALPHA = 0.05
RIC = np.array([8.0, 16.0, 25.0, 32.0, 40.0, 48.0])
SETTINGS = ClaimSettings(permutations=199)


def _rate(verdicts, which):
    return float(np.mean([v == which for v in verdicts]))


# ---- the verdict rule ------------------------------------------------------------------------------------------------


def test_verdict_rule():
    assert K.verdict_of(True, 0.01, ALPHA) == K.REPRODUCED
    assert K.verdict_of(True, 0.2, ALPHA) == K.CHANCE
    assert K.verdict_of(False, 0.01, ALPHA) == K.NOT_REPRODUCED
    assert K.verdict_of(True, np.nan, ALPHA) == K.REPRODUCED  # no null: the tolerance alone
    assert K.verdict_of(None, 0.01, ALPHA) == K.NOT_ASSESSED
    assert K.verdict_of(True, 0.5, ALPHA, absence=True) == K.REPRODUCED
    assert K.verdict_of(True, 0.01, ALPHA, absence=True) == K.NOT_REPRODUCED  # an effect beyond chance
    assert K.verdict_of(False, 0.5, ALPHA, absence=True, null_exceeds=True) == K.CHANCE
    assert K.verdict_of(False, 0.5, ALPHA, absence=True) == K.NOT_REPRODUCED


def test_p_value_by_hand():
    out = K.with_null(K.Outcome(statistic=3.0), np.array([1.0, 2.0, 3.0, 4.0]), None)
    assert out.p_value == pytest.approx((1 + 2) / (4 + 1))
    low = K.with_null(K.Outcome(statistic=2.0), np.array([1.0, 2.0, 3.0, 4.0]), None, lower_is_extreme=True)
    assert low.p_value == pytest.approx((1 + 2) / (4 + 1)) and low.null_low < low.null_high


# ---- location (minimum near a clearance) -----------------------------------------------------------------------------


def _curves(rng, n, vertex, curvature=1.0, noise=0.05):
    return curvature * ((RIC - vertex) / 20.0) ** 2 + noise * rng.standard_normal((n, RIC.size))


def test_location_planted_minimum_and_its_absence():
    rng = np.random.default_rng(1)
    holds = K.location(RIC, _curves(rng, 10, 30.0), 25.0, 35.0, 0.5, 199, rng, ALPHA)
    fails = K.location(RIC, _curves(rng, 10, 8.0), 25.0, 35.0, 0.5, 199, rng, ALPHA)
    assert holds.verdict == K.REPRODUCED and holds.statistic == 1.0 and holds.p_value < 0.01
    assert fails.verdict == K.NOT_REPRODUCED and fails.statistic == 0.0


def test_location_on_noise_is_reproduced_only_at_the_nominal_rate():
    rng = np.random.default_rng(2)
    verdicts = [K.location(RIC, rng.standard_normal((5, RIC.size)), 25.0, 35.0, 0.3, 199, rng, ALPHA).verdict
                for _ in range(300)]
    assert _rate(verdicts, K.REPRODUCED) <= 0.09  # nominal α = 0.05 (the test is conservative: discrete shares)
    assert _rate(verdicts, K.CHANCE) > 0.2  # the loose criterion is met by chance often: read as chance


# ---- trend -----------------------------------------------------------------------------------------------------------


def test_trend_planted_and_reversed():
    rng = np.random.default_rng(3)
    up = RIC / 10 + 0.2 * rng.standard_normal((8, RIC.size))
    assert K.trend(RIC, up, +1, 0.5, 199, rng, ALPHA).verdict == K.REPRODUCED
    assert K.trend(RIC, up, -1, 0.5, 199, rng, ALPHA).verdict == K.NOT_REPRODUCED


def test_spearman_is_scipys_with_ties_and_gaps():
    """The rank correlation of each row against the levels is scipy.stats.spearmanr's on the row's finite points,
    with tied values and NaN gaps; NaN below 3 finite points."""
    from scipy import stats

    rng = np.random.default_rng(11)
    y = np.round(rng.standard_normal((3, 40, RIC.size)), 1)  # rounded: many ties
    y[rng.random(y.shape) < 0.15] = np.nan
    y[0, 0, 2:] = np.nan  # two points left
    rho = K.spearman(RIC, y)
    for idx in np.ndindex(y.shape[:-1]):
        ok = np.isfinite(y[idx])
        if ok.sum() < 3:
            assert np.isnan(rho[idx])
        elif np.ptp(y[idx][ok]) > 0:
            assert rho[idx] == pytest.approx(stats.spearmanr(RIC[ok], y[idx][ok]).statistic, abs=1e-12), idx
    assert np.isnan(rho[0, 0])


def test_trend_on_noise_at_the_nominal_rate():
    rng = np.random.default_rng(4)
    verdicts = [K.trend(RIC, rng.standard_normal((2, RIC.size)), +1, 0.3, 199, rng, ALPHA).verdict
                for _ in range(300)]
    assert 0.01 <= _rate(verdicts, K.REPRODUCED) <= 0.09
    assert _rate(verdicts, K.CHANCE) > 0.05


# ---- insensitivity (an absence claim) --------------------------------------------------------------------------------


def test_insensitivity_holds_and_fails():
    rng = np.random.default_rng(5)
    flat = 1.0 + 0.01 * rng.standard_normal((5, RIC.size, 6))
    steep = flat + (RIC / 48.0)[None, :, None]
    assert K.insensitivity(flat, 0.05, 199, rng, ALPHA).verdict == K.REPRODUCED
    out = K.insensitivity(steep, 0.05, 199, rng, ALPHA)
    assert out.verdict == K.NOT_REPRODUCED and out.p_value < 0.01


def test_insensitivity_on_noise_is_rejected_at_the_nominal_rate():
    rng = np.random.default_rng(6)
    verdicts = [K.insensitivity(1.0 + 0.05 * rng.standard_normal((3, RIC.size, 6)), 0.05, 199, rng, ALPHA).verdict
                for _ in range(300)]
    assert 0.01 <= _rate(verdicts, K.NOT_REPRODUCED) <= 0.09
    assert _rate(verdicts, K.REPRODUCED) >= 0.9


def test_insensitivity_with_too_much_noise_is_chance():
    rng = np.random.default_rng(7)
    out = K.insensitivity(1.0 + 2.0 * rng.standard_normal((3, RIC.size, 2)), 0.05, 199, rng, ALPHA)
    assert out.verdict == K.CHANCE  # the null itself is beyond the bound: absence cannot be shown


# ---- constancy (no chance level) -------------------------------------------------------------------------------------


def test_constancy_near_a_value():
    rng = np.random.default_rng(8)
    near = 0.99 + 0.005 * rng.standard_normal((RIC.size, 4))
    assert K.constancy(near, 1.0, 0.05, ALPHA, 200, rng).verdict == K.REPRODUCED
    assert K.constancy(near - 0.2, 1.0, 0.05, ALPHA).verdict == K.NOT_REPRODUCED
    noisy = 1.0 + 0.3 * rng.standard_normal((RIC.size, 4))
    assert K.constancy(noisy, 1.0, 0.05, ALPHA).verdict == K.NOT_REPRODUCED
    out = K.constancy(near, 1.0, 0.05, ALPHA, 200, rng)
    assert out.interval is not None and out.interval[0] <= out.statistic + 1e-9 and "no chance level" in out.chance_text


# ---- periodicity (closed orbits) -------------------------------------------------------------------------------------


def _section_case(signal, rng, n_draws=199, revolutions=60, per_rev=50):
    """Spread once per revolution, peak-to-peak and the random-instant null of ``signal(t)`` (t in revolutions)."""
    t = np.arange(revolutions * per_rev) / per_rev
    x = signal(t)
    section = x[::per_rev]
    rand = np.stack([x[rng.integers(0, x.size, section.size)] for _ in range(n_draws)])
    return (np.array([np.ptp(section)]), np.array([np.ptp(x)]), (rand.max(-1) - rand.min(-1))[:, None])


def test_periodicity_closed_and_open_orbits():
    rng = np.random.default_rng(9)
    closed = K.periodicity(*_section_case(lambda t: np.sin(2 * np.pi * t) + 0.3 * np.sin(6 * np.pi * t), rng), 0.05,
                           ALPHA)
    open_ = K.periodicity(*_section_case(lambda t: np.sin(2 * np.pi * t) + np.sin(2 * np.pi * np.sqrt(2) * t), rng),
                          0.05, ALPHA)
    assert closed.verdict == K.REPRODUCED and closed.statistic < 1e-9
    assert open_.verdict == K.NOT_REPRODUCED and open_.statistic > 0.3


def test_periodicity_on_noise_is_never_reproduced():
    rng = np.random.default_rng(10)
    verdicts = [K.periodicity(*_section_case(lambda t: rng.standard_normal(t.size), rng, n_draws=99), 0.05,
                              ALPHA).verdict for _ in range(100)]
    assert _rate(verdicts, K.REPRODUCED) <= ALPHA


# ---- the max-over-design null ----------------------------------------------------------------------------------------


def test_best_point_null_is_calibrated_on_noise():
    """Points whose claims hold only by chance: the best point's count exceeds its 95 % band in about 5 % of runs."""
    rng = np.random.default_rng(11)
    exceed = []
    for _ in range(200):
        chance = rng.uniform(0.05, 0.5, 20)  # per-claim chance of meeting the criterion
        null = rng.random((9, 20, 400)) < chance[None, :, None]  # point, claim, draw
        observed = (rng.random((9, 20)) < chance[None, :]).sum(axis=1).max()
        res = best_point_null(null.astype(float), float(observed))
        exceed.append(res["p"] < ALPHA)
    assert 0.005 <= np.mean(exceed) <= 0.1


# ---- the study's printed numbers -------------------------------------------------------------------------------------


def _printed(cid):
    _, outs = evaluate(ClaimData(), SETTINGS, [cid])
    return outs[cid]


def test_printed_table_7_10_row_and_overall_means():
    from bearingrqa.sensitivity import study_table_7_10

    t = study_table_7_10()
    speeds = t.drop(columns="mean")
    assert np.allclose(speeds.mean(axis=1), t["mean"], atol=0.5)  # the printed row means, DET 58 among them
    assert t.loc["DET", "mean"] == 58
    assert speeds.to_numpy().mean() == pytest.approx(73.333, abs=1e-3)  # the text's 73.33 %
    e10 = _printed("E10")  # "by speed 73.50 %": the per-speed means give 73.33 however they are averaged
    assert e10.verdict == K.INCONSISTENT and e10.statistic == pytest.approx(73.333, abs=1e-3)
    assert e10.extra["inconsistency_pp"] == pytest.approx(0.167, abs=1e-3) and "0.17 pp" in e10.reason
    assert "80.00, 63.33, 60.00, 82.50, 80.83" in e10.statistic_text


def test_printed_over_70_and_about_80():
    """Line 1497, one sentence read two ways: pooled means (S1: the three's 82 % > 80, all twelve's 73.33 % > 70)
    and per quantifier (S1b: ENTR 78 % is not over 80, DET 58 % not over 70); the tighter part is the statistic."""
    s1 = _printed("S1")
    assert s1.verdict == K.REPRODUCED and s1.statistic == pytest.approx(82.0) and s1.bound == 80.0
    assert "73.33 %" in s1.statistic_text and "pooled" in s1.statistic_text
    s1b = _printed("S1b")
    assert s1b.verdict == K.NOT_REPRODUCED and s1b.statistic == 58.0 and s1b.bound == 70.0
    assert "ENTR" in s1b.statistic_text and "78.00 %" in s1b.statistic_text and "DET" in s1b.statistic_text
    assert K.margin(s1b)[0] == pytest.approx(-12.0) and K.margin(s1)[0] == pytest.approx(2.0)


def test_printed_clearance_reduction_at_25_and_32_um():
    from bearingrqa.experiment import clearance_reduction_tables

    t = clearance_reduction_tables(71.81, 12e-6)
    dr = t[t["ric_um"].isin([25.0, 32.0])]["delta_ric_um"]
    e8 = _printed("E8")
    assert e8.statistic == pytest.approx(dr.min()) and (e8.verdict == K.REPRODUCED) == bool(
        dr.between(2.0 - SETTINGS.about_um, 3.5 + SETTINGS.about_um).all())
    assert e8.bound == pytest.approx(1.75) and K.margin(e8)[0] == pytest.approx(dr.min() - 1.75)


# ---- the registry ----------------------------------------------------------------------------------------------------


def test_registry_holds_every_claim_of_spec_section_15(repo):
    spec = (repo.parent / "shared" / "SPEC.md")
    ids = {f"M{k}" for k in range(1, 9)} | {f"R{k}" for k in range(1, 18)} | {f"E{k}" for k in range(1, 16)} | {
        f"S{k}" for k in range(1, 9)}
    if spec.exists():
        section = spec.read_text().split("## 15.")[1].split("## 16.")[0]
        ids = set(re.findall(r"\b([MRES]\d{1,2})\*?\s", section))
    assert ids <= set(REGISTRY), sorted(ids - set(REGISTRY))
    for c in REGISTRY.values():
        assert c.evidence in ("model", "experiment", "printed") and c.kind in K.KINDS and c.paraphrase
        assert c.standing in ("study", "beyond the study")
        assert "{" not in c.criterion_text(SETTINGS)


def test_docs_list_every_claim_with_its_criterion(repo):
    text = (repo / "docs" / "claims.md").read_text()
    for cid, c in REGISTRY.items():
        line = next((ln for ln in text.splitlines() if ln.startswith(f"| {cid} |")), None)
        assert line is not None, cid
        assert c.criterion_text(SETTINGS) in line.replace("\\|", "|"), cid


def test_empty_run_is_not_assessed_with_reasons():
    table, _ = evaluate(ClaimData(), SETTINGS)
    assessed = table[table["verdict"] != K.NOT_ASSESSED]
    assert set(assessed["evidence"]) == {"printed"}  # nothing but the printed tables without outputs
    assert (table.loc[table["verdict"] == K.NOT_ASSESSED, "reason"].str.len() > 10).all()
    c = counts(table)
    beyond = [cid for cid, claim in REGISTRY.items() if claim.standing != "study"]
    assert set(beyond) == {"E10r", "S8", "S9"}  # what the study does not claim is counted apart
    assert c.loc["all", "all"] == len(REGISTRY) - len(beyond)
    assert isinstance(c, pd.DataFrame)


def test_infinite_statistics_count_and_nulls_reach_the_family():
    """A ratio that is infinite (nothing below, something above) is the most extreme case, not a missing one; and
    every kind with a null hands its per-draw criterion to the model family's count."""
    rng = np.random.default_rng(12)
    flat_then_up = np.tile(np.r_[np.zeros(3), 1.0, 2.0, 3.0], (4, 1))  # 4 curves: flat (0), then rising

    def ratio(v):
        with np.errstate(invalid="ignore", divide="ignore"):
            return v[..., 3:].std(-1) / v[..., :3].std(-1)  # inf for the flat start

    out = K.curve_share(flat_then_up, ratio, lambda r: r >= 2.0, 0.5, 99, rng, ALPHA, lambda st, sh: "")
    assert out.statistic == 1.0 and out.criterion_met
    ins = K.insensitivity(1.0 + 0.01 * rng.standard_normal((3, RIC.size, 4)), 0.05, 99, rng, ALPHA)
    assert ins.null_met is not None and ins.null_met.size == 99


def test_exact_chance_p_is_the_tail_of_the_observed():
    from scipy import stats

    chance = float(stats.binom.sf(2, 5, 1 / 3))  # ≥ 3 of 5 by chance
    out = K.exact_chance(True, chance, 1.0, "", ALPHA, "x", p_value=float(stats.binom.sf(4, 5, 1 / 3)))
    assert out.p_value == pytest.approx((1 / 3) ** 5) and out.chance_pass == pytest.approx(chance)
    assert out.verdict == K.REPRODUCED  # 5 of 5 is beyond chance, though meeting the bar (3 of 5) is not
