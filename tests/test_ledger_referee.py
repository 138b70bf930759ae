"""The claims ledger a referee would sign (issue 28): circular evidence is named, printed numbers read the way they are
judged, verdicts carry margins and fragility, untestable claims are named, and every rig quantity declares where it
comes from. Planted cases: a fragile verdict, a circular one, an untestable one; each comes out as named."""

import copy
from dataclasses import replace

import numpy as np
import pytest

from bearingrqa.claims import REGISTRY, Claim, ClaimData, ClaimSettings, evaluate, margin, tolerance_fragility
from bearingrqa.claims import criteria as K
from bearingrqa.experiment import PROVENANCE, SOURCES, generate_recording, plan

ALPHA = 0.05
STRICT = {"cv_bound": 0.025, "near_um": 2.5}
LENIENT = {"cv_bound": 0.1, "near_um": 10.0}
SETTINGS = ClaimSettings(permutations=199, strict=tuple(STRICT.items()), lenient=tuple(LENIENT.items()))


def reads_as_judged(statistic, relation, bound, tolerance, criterion_met, other_parts_met=True, text=None) -> bool:
    """The invariant of item 2: the statistic against its bound says what the verdict's criterion says, and the text
    prints that statistic (in the criterion's convention)."""
    holds = K.meets(statistic, relation, bound, tolerance) and other_parts_met is not False
    if holds != bool(criterion_met):
        return False
    if text is None:
        return True
    forms = {f"{statistic:.2f}", f"{statistic:+.2f}", f"{statistic:.3f}", f"{statistic:.3g}", f"{statistic:g}",
             f"{statistic:.1f}", f"{statistic:.4g}", f"{100 * statistic:.0f} %", f"{statistic:.0f} %"}
    return any(form in text for form in forms)


def _claim(cid, fn, criterion="ratio ≤ {cv_bound}", evidence="model", reads=()):
    return Claim(cid, "7.2", "a planted claim", evidence, "comparison", criterion, (), fn, "model", "", (), reads)


# ---- item 2: numbers that read the way they are judged ---------------------------------------------------------------


@pytest.mark.parametrize("sign", [+1, -1])
def test_a_trend_prints_its_raw_rho_and_its_direction(sign):
    rng = np.random.default_rng(5)
    levels = np.arange(6.0)
    rising = levels + 0.1 * rng.standard_normal((4, 6))  # ρ ≈ +1 whatever is claimed
    out = K.trend(levels, rising, sign, 0.5, 199, rng, ALPHA)
    assert out.statistic > 0.9 and out.bound == pytest.approx(sign * 0.5)
    assert f"{out.statistic:+.2f}" in out.statistic_text
    assert ("direction: as claimed" if sign > 0 else "direction: opposite") in out.statistic_text
    assert out.verdict == (K.REPRODUCED if sign > 0 else K.NOT_REPRODUCED)
    assert reads_as_judged(out.statistic, out.relation, out.bound, out.tolerance, out.criterion_met,
                           text=out.statistic_text)
    assert (margin(out)[0] > 0) == (sign > 0)


def test_every_kind_records_a_bound_that_reads_as_its_criterion():
    rng = np.random.default_rng(9)
    ric = np.linspace(5, 50, 10)
    curves = (ric - 30) ** 2 + rng.standard_normal((5, ric.size))
    outs = [
        K.location(ric, curves, 25, 35, 0.5, 199, rng, ALPHA, strict=True),
        K.trend(ric, curves, -1, 0.5, 199, rng, ALPHA),
        K.insensitivity(1 + 0.01 * rng.standard_normal((3, ric.size, 4)), 0.05, 199, rng, ALPHA),
        K.constancy(np.ones((3, 4, 2)), 1.0, 0.05, ALPHA),
        K.ratio_below(0.2, 1.0, 0.1, ALPHA),
        K.printed_check(73.33, 73.50, 0.005, "73.33", ALPHA),
        K.exact_chance(False, 1 / 6, 1.03, "", ALPHA, "x", bound=1.0, relation="<"),
    ]
    for out in outs:
        assert out.relation in K.RELATIONS and np.isfinite(out.bound), out
        assert reads_as_judged(out.statistic, out.relation, out.bound, out.tolerance, out.criterion_met), out


# ---- item 3: margins and fragility -------------------------------------------------------------------------------


def test_a_statistic_just_past_its_bound_is_fragile_and_names_where_it_flips():
    def just_past(d, s):
        return K.ratio_below(0.055, 1.0, s.cv_bound, s.alpha, text="planted ratio")

    claim = _claim("X1", just_past)
    out = claim.evaluate(ClaimData(), SETTINGS)
    assert out.verdict == K.NOT_REPRODUCED and margin(out)[0] == pytest.approx(-0.005)
    assert margin(out)[1] == pytest.approx(-0.1)
    got = tolerance_fragility(claim, ClaimData(), SETTINGS, out.verdict)
    assert got["robustness"] == "fragile"
    (flip,) = got["flips"]
    assert flip["tolerance"] == "cv_bound" and flip["reading"] == "lenient" and flip["verdict"] == K.REPRODUCED
    assert flip["flips_at"] == pytest.approx(0.055, abs=0.05 / 2**7)


def test_a_statistic_far_from_its_bound_is_robust():
    claim = _claim("X2", lambda d, s: K.ratio_below(0.5, 1.0, s.cv_bound, s.alpha))
    assert tolerance_fragility(claim, ClaimData(), SETTINGS, K.NOT_REPRODUCED) == {"robustness": "robust", "flips": []}


def test_tolerances_a_criterion_names_are_those_rejudged():
    assert REGISTRY["M4"].tolerances_used() == ("majority", "near_um")  # near_low/near_high stand for near_um
    s = ClaimSettings.from_config(_default_config())
    assert {"majority", "small_ric_um"}.isdisjoint(s.tolerances())  # the study's own words are not re-judged
    for name in s.tolerances():
        strict, lenient, base = s.reading("strict")[name], s.reading("lenient")[name], getattr(s, name)
        assert strict != base and lenient != base and (strict - base) * (lenient - base) < 0, name


# ---- item 4: testable at α -----------------------------------------------------------------------------------------


def test_four_levels_two_named_is_untestable_at_alpha():
    """One curve over four levels whose minimum must lie at one of two named levels: even a perfect outcome is met by
    chance half the time, so no data can show it beyond chance."""
    rng = np.random.default_rng(3)
    out = K.location(np.array([1.0, 2.0, 3.0, 4.0]), np.array([[5.0, 1.0, 3.0, 4.0]]), 1.5, 3.5, 0.5, 999, rng,
                     ALPHA)
    assert out.criterion_met and out.best_chance == pytest.approx(0.5, abs=0.05)
    assert out.verdict == K.UNTESTABLE and f"{out.best_chance:.3g}" in out.reason
    exact = K.exact_chance(True, 1 / 6, 0.9, "two named of four are the smallest", ALPHA, "x")
    assert exact.verdict == K.UNTESTABLE and exact.best_chance == pytest.approx(1 / 6)


def test_many_curves_make_the_same_criterion_testable():
    rng = np.random.default_rng(4)
    curves = np.tile([5.0, 1.0, 3.0, 4.0], (12, 1))
    out = K.location(np.array([1.0, 2.0, 3.0, 4.0]), curves, 1.5, 3.5, 0.5, 999, rng, ALPHA, shared=())
    assert out.best_chance < ALPHA and out.verdict == K.REPRODUCED


# ---- item 5: one chance rule -------------------------------------------------------------------------------------


def test_a_degenerate_null_says_there_is_no_sampling_chance():
    rng = np.random.default_rng(1)
    flat = np.ones((3, 6))  # every permutation gives the same curves
    out = K.curve_share(flat, lambda v: v.max(-1) - v.min(-1), lambda r: r > 0.5, 0.5, 99, rng, ALPHA,
                        lambda st, sh: "", strict=True)
    assert out.null_degenerate and "no sampling chance" in out.chance_text and "95 % band" not in out.chance_text
    rising = np.arange(6.0) + 0.01 * rng.standard_normal((3, 6))
    shared = K.curve_share(rising, lambda v: v[..., -1] - v[..., 0], lambda r: r > 2, 0.5, 99, rng, ALPHA,
                           lambda st, sh: "", strict=True)
    assert not shared.null_degenerate and "the verdict reads p" in shared.chance_text


# ---- item 1: provenance and circular evidence ----------------------------------------------------------------------


def _default_config():
    from pathlib import Path

    from bearingrqa.config import load_config

    return load_config(Path(__file__).resolve().parents[1] / "config" / "config.yaml")


def test_every_quantity_the_rig_writes_declares_its_provenance():
    cfg = copy.deepcopy(_default_config())
    cfg["rig"]["n_samples"] = 1600
    cfg["model"]["integration"]["transient_s"] = 0.1
    frame, truth = generate_recording(plan(cfg["rig"])[0], cfg)
    derived = ("t_inner_c", "t_outer_c", "delta_t_c", "delta_ric_um", "operating_ric_um", "mounted_ric_um")
    written = [*frame.columns, *truth, *derived]
    assert [q for q in written if q not in PROVENANCE] == []
    assert set(PROVENANCE.values()) <= set(SOURCES)
    assert PROVENANCE["acc_vertical"] == "model" and PROVENANCE["delta_t_c"] == "printed"
    assert [q for c in REGISTRY.values() for q in c.reads if q not in PROVENANCE] == []


def test_a_claim_reading_a_configured_rig_quantity_is_circular_and_judged_on_measured_data(monkeypatch):
    from bearingrqa.claims import ledger

    rising = np.tile(np.arange(5.0), (6, 1))

    def temperature_rises(d, s):
        return K.trend(np.arange(5.0), rising, +1, s.min_rho, s.permutations, s.rng("X3"), s.alpha)

    monkeypatch.setitem(ledger.REGISTRY, "X3", _claim("X3", temperature_rises, "ρ ≥ {min_rho}", "experiment",
                                                      reads=("t_outer_c",)))
    monkeypatch.setitem(ledger.REGISTRY, "X4", _claim("X4", temperature_rises, "ρ ≥ {min_rho}", "experiment",
                                                      reads=("acc_vertical",)))
    table, outs = evaluate(ClaimData(data_source="virtual-rig"), SETTINGS, ["X3", "X4"])
    rows = table.set_index("id")
    assert rows.loc["X3", "evidence"] == "rig input" and rows.loc["X3", "verdict"] == K.CIRCULAR
    assert "t_outer_c (configured)" in rows.loc["X3", "reason"] and "measured" in rows.loc["X3", "reason"]
    assert rows.loc["X4", "evidence"] == "virtual rig" and rows.loc["X4", "verdict"] == K.REPRODUCED
    measured, _ = evaluate(ClaimData(data_source="measured"), SETTINGS, ["X3"])
    assert measured.loc[0, "evidence"] == "measured" and measured.loc[0, "verdict"] == K.REPRODUCED


def test_the_rig_claims_of_the_registry_are_those_that_read_its_inputs():
    circular = {cid for cid, c in REGISTRY.items() if any(PROVENANCE.get(q) != "model" for q in c.reads)}
    assert circular == {"E1", "E2", "E3", "E4", "E8r"}


# ---- items 6, 7: shared statistics and the study's own words --------------------------------------------------------


def test_claims_that_read_one_statistic_form_one_finding():
    groups = {}
    for cid, c in REGISTRY.items():
        groups.setdefault(c.finding, []).append(cid)
    shared = {tuple(v) for v in groups.values() if len(v) > 1}
    assert ("M4", "E4", "S2") in shared and ("S6", "S7") in shared
    assert any({"E9", "E11", "E15", "S1r", "S1br"} <= set(v) for v in shared)
    assert REGISTRY["S1"].reading and REGISTRY["S1b"].reading  # one sentence, two readings, both judged


def test_the_settings_replace_one_tolerance_at_a_time():
    s = replace(SETTINGS, cv_bound=0.2)
    assert s.cv_bound == 0.2 and s.near_um == SETTINGS.near_um and s.reading("lenient") == LENIENT
