"""The claims of §7.5 and chapter 8, the synthesis (S1r, S1br, S2–S9): the study's conclusions, the model and
the experiment together, and clearance monitoring.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome, not_assessed
from bearingrqa.claims.experiment_claims import SENSITIVITY_GROUP, rms_minimum
from bearingrqa.claims.model_response import _step_in
from bearingrqa.claims.registry import (
    BEYOND,
    MODEL_OUT,
    MON_OUT,
    SENS_OUT,
    STUDY_BREAK_UM,
    Chapter,
    ClaimData,
    _rics,
    anchor,
)
from bearingrqa.claims.settings import ClaimSettings

VIBRATION_GROUP = "the smallest vibration over clearance, model (RMS of ÿ) and experiment (raw RMS)"
chapter = Chapter("§7.5 and chapter 8, the synthesis")
claim = chapter.claim


def _run_means(d: ClaimData):
    sig = d.significance
    if sig is None or sig.attrs.get("status", "ok") != "ok":
        return None
    return sig.sel(fit=sig.attrs["headline_fit"], basis="mounted", column="mean")


@claim("S1r", "7.5", "In this run ENTR, TT and RPDE identify the optimal clearance with about 80 %.", "experiment",
       "location", "the mean sensitivity of each of ENTR, TT, RPDE (headline table) at least 80 − {about_pp:g} %; "
       "p: the largest of their permutation p", SENS_OUT, figure="robustness_sensitivity_null",
       group=SENSITIVITY_GROUP)
def _s1r(d: ClaimData, s: ClaimSettings) -> Outcome:
    sel = _run_means(d)
    if sel is None:
        return not_assessed("needs the sensitivity significance (≥ 3 clearances, ≥ 2 bearings)")
    three = ["ENTR", "TT", "RPDE"]
    obs = sel["observed_pct"].sel(quantifier_row=three).values
    p = sel["p_permutation"].sel(quantifier_row=three).values
    out = Outcome(statistic=float(obs.min()), criterion_met=bool((obs >= 80 - s.about_pp).all()),
                  bound=80 - s.about_pp, relation="≥",
                  p_value=float(np.nanmax(p)), n_null=int(d.significance.attrs.get("permutations", 0)),
                  null_mean=float(sel["null_mean_pct"].sel(quantifier_row=three).mean()),
                  statistic_text=", ".join(f"{q} {v:.1f} %" for q, v in zip(three, obs, strict=True)),
                  chance_text="permutation null mean "
                              f"{float(sel['null_mean_pct'].sel(quantifier_row=three).mean()):.1f} %")
    return K.finish(out, s.alpha)


@claim("S1br", "8.3.3", "In this run every quantifier exceeds 70 %.", "experiment", "location",
       "every quantifier's mean sensitivity (headline table) above 70 %; p: the largest permutation p", SENS_OUT,
       figure="robustness_sensitivity_null",
       group=SENSITIVITY_GROUP)
def _s1br(d: ClaimData, s: ClaimSettings) -> Outcome:
    sel = _run_means(d)
    if sel is None:
        return not_assessed("needs the sensitivity significance (≥ 3 clearances, ≥ 2 bearings)")
    sel = sel.sel(quantifier_row=[q for q in sel["quantifier_row"].values if q != "mean"])
    obs = sel["observed_pct"].values
    out = Outcome(statistic=float(np.nanmin(obs)), criterion_met=bool((obs > 70.0).all()),
                  p_value=float(np.nanmax(sel["p_permutation"].values)),
                  n_null=int(d.significance.attrs.get("permutations", 0)),
                  null_mean=float(np.nanmean(sel["null_mean_pct"].values)),
                  statistic_text=f"quantifier means {np.nanmin(obs):.1f}–{np.nanmax(obs):.1f} %",
                  chance_text=f"permutation null mean {np.nanmean(sel['null_mean_pct'].values):.1f} %")
    return K.finish(K.bounded(out, 70.0, ">"), s.alpha)


@claim("S2", "8.1", "The model's bifurcation points mark the optimal operation (in the normal class).", "model",
       "location", "per speed the fitted step of the Poincaré spread (M4's statistic) lies in CN ({cn_low:g}–"
       "{cn_high:g} µm); at more than {majority} of the speeds", MODEL_OUT, figure="fig7_04_", needs=("model",),
       group="the fitted step of the Poincaré spread (M4)")
def _s2(d: ClaimData, s: ClaimSettings) -> Outcome:
    lo, hi = s.normal_um
    return _step_in(d, s, "S2", lo, hi)


@claim("S3", "8.3.1", "The damping depends on the clearance (stated as proven).", "model", "comparison",
       "needs measured damping", (), figure="fig7_01_")
def _s3(d: ClaimData, s: ClaimSettings) -> Outcome:
    return not_assessed("the study prints no damping data; testing it needs measured damping (e.g. logarithmic "
                        "decrement or half-power bandwidth of impact tests) of the mounted bearing at several "
                        "clearances and speeds")


FAMILY_OUT = ("results/claims/model_family.nc",)


def _anchors(d: ClaimData, reading: str) -> tuple[int, int] | None:
    """Positions of SPEC's and a reading's default points in the model family, None without both."""
    fam = d.family
    if fam is None:
        return None
    spec, other = anchor(fam, "spec"), anchor(fam, reading)
    return None if spec is None or other is None else (spec, other)


@claim("S4", "8.3.1", "The clearance-dependent damping removes unexplained fluctuations of the RQA.", "model",
       "comparison", "the model family's default points: the roughness (mean |second difference| over RIC of the "
       "model quantifiers' window means, relative to their mean) with the model's k_ric ≤ {smoother_ratio} × that "
       "of the constant-damping reading (k_ric = 0)", FAMILY_OUT, figure="claims_model_family")
def _s4(d: ClaimData, s: ClaimSettings) -> Outcome:
    pair = _anchors(d, "constant_damping")
    if pair is None:
        return not_assessed("needs the model family's default points of the readings spec and constant_damping")
    fam = d.family
    k = float(fam["k_ric"].values[pair[0]])
    if k == 0:
        return not_assessed("the model's own k_ric is 0: its damping is already constant in RIC")
    rough = fam["roughness"].values
    out = K.ratio_below(float(rough[pair[0]]), float(rough[pair[1]]), s.smoother_ratio, s.alpha,
                        text=f"roughness with k_ric = {k:g} / with k_ric = 0 at c0 = "
                             f"{float(fam['c0_Ns_per_m'].values[pair[0]]):g} N·s/m")
    out.chance_text = "deterministic model laws compared: no sampling chance; tolerance only"
    return out


@claim("S5", "5.3, 8.3.1", "The second row's ~10 % smaller clearance changes the response only slightly.", "model",
       "insensitivity", "the model family's default points with row 2 at model.row2_clearance_ratio and at 1.0: the "
       "median over speed and RIC of |ΔRMS(ÿ)| / RMS(ÿ) ≤ {slight_rel}", FAMILY_OUT, figure="claims_model_family")
def _s5(d: ClaimData, s: ClaimSettings) -> Outcome:
    pair = _anchors(d, "row2_equal")
    if pair is None:
        return not_assessed("needs the model family's default points of the readings spec and row2_equal (both "
                            "rows at one clearance)")
    rms = d.family["rms_ay"].values
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.abs(rms[pair[1]] - rms[pair[0]]) / rms[pair[0]]  # speed, ric
    out = K.ratio_below(float(np.nanmedian(rel)), 1.0, s.slight_rel, s.alpha,
                        text=f"median |ΔRMS(ÿ)|/RMS(ÿ) between row-2 ratios over {np.isfinite(rel).sum()} (speed, "
                             f"RIC) cases (largest {np.nanmax(rel):.3f})")
    K.sliced(out, np.nanmedian(rel, axis=1), np.nanmedian(rel, axis=1) <= s.slight_rel, line=s.slight_rel,
             what="speeds: median |ΔRMS(ÿ)|/RMS(ÿ)")
    out.chance_text = "two deterministic readings of the model compared: no sampling chance; tolerance only"
    return out


def _model_minimum_near(d: ClaimData, s: ClaimSettings, cid: str, low: float, high: float) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = rics >= 10.0
    return K.location(rics[keep], ev["rms_ay"].values[:, keep], low, high, s.majority, s.permutations,
                      s.rng(cid), s.alpha, what="speeds", strict=True)


def _both(model: Outcome, exp: Outcome, s: ClaimSettings) -> Outcome:
    if model.verdict == K.NOT_ASSESSED or exp.verdict == K.NOT_ASSESSED:
        return not_assessed("; ".join(o.reason for o in (model, exp) if o.reason))
    p = np.nanmax([model.p_value, exp.p_value])
    out = Outcome(statistic=float(min(model.statistic, exp.statistic)),
                  criterion_met=bool(model.criterion_met and exp.criterion_met), p_value=float(p),
                  n_null=int(min(model.n_null, exp.n_null)),
                  null_mean=float(np.nanmax([model.null_mean, exp.null_mean])),
                  statistic_text=f"model: {model.statistic_text}; experiment: {exp.statistic_text}",
                  chance_text=f"model: {model.chance_text}; experiment: {exp.chance_text}; p = the larger")
    if model.relation == exp.relation and model.bound == exp.bound:  # both shares against one bound: the smaller
        K.bounded(out, model.bound, model.relation)
    return K.finish(out, s.alpha)


@claim("S6", "8.1", "The optimal clearance, about 30 µm in the normal class, is found by model and experiment "
       "together.", "experiment", "location",
       "the model's smallest RMS of ÿ over RIC ≥ 10 µm lies in CN ({cn_low:g}–{cn_high:g} µm) at more than "
       "{majority} of the speeds, and the experiment's smallest raw RMS in CN for more than {majority} of the "
       "(bearing, speed) series", MODEL_OUT + ("results/monitoring/features.csv",), needs=("model",),
       group=VIBRATION_GROUP)
def _s6(d: ClaimData, s: ClaimSettings) -> Outcome:
    lo, hi = s.normal_um
    return _both(_model_minimum_near(d, s, "S6", lo, hi), rms_minimum(d, s, "S6e", lo, hi), s)


@claim("S7", "8.1", "The smallest vibration amplitude is at about 30 µm in both model and experiment.",
       "experiment", "location",
       "the model's smallest RMS of ÿ over RIC ≥ 10 µm within {near_low:g}–{near_high:g} µm at more than "
       "{majority} of the speeds, and the experiment's smallest raw RMS there for more than {majority} of the "
       "(bearing, speed) series", MODEL_OUT + ("results/monitoring/features.csv",), needs=("model",),
       group=VIBRATION_GROUP)
def _s7(d: ClaimData, s: ClaimSettings) -> Outcome:
    lo, hi = STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um
    exp = rms_minimum(d, s, "S7e", lo, hi)
    return _both(_model_minimum_near(d, s, "S7", lo, hi), exp, s)


MIN_GROUPS = 5   # fewer groups: a bootstrap over them gives no interval worth the name


MIN_GAIN = 0.10  # "estimates the clearance": an MAE at least 10 % below the dummy's


def _gain_row(d: ClaimData, a: str, b: str):
    c = d.comparisons
    if c is None:
        return None
    rows = c[(c["task"] == "regression") & (c["scope"] == "pooled") & (c["a"] == a) & (c["b"] == b)
             & (c["status"] == "ok")]
    return rows.iloc[0] if len(rows) else None


@claim("S8", "8, 8.4", "RQA can monitor the clearance online: it estimates the clearance of unseen bearings.",
       "experiment", "comparison",
       f"pooled regression, leave one bearing out, ≥ {MIN_GROUPS} bearings: the gain of the RQA-only model over the "
       f"dummy (MAE difference) has its 95 % bootstrap interval above 0 and the RQA MAE is ≥ {100 * MIN_GAIN:.0f} % "
       "below the dummy's", MON_OUT, page="monitoring", figure="monitoring_predicted_vs_true",
       standing=BEYOND)
def _s8(d: ClaimData, s: ClaimSettings) -> Outcome:
    r = _gain_row(d, "rqa", "dummy")
    if r is None or r["n_groups"] < MIN_GROUPS:
        return not_assessed(f"needs a pooled RQA regression over ≥ {MIN_GROUPS} bearings (monitoring stage)")
    ratio = float(r["value_a"] / r["value_b"])
    met = bool(ratio <= 1 - MIN_GAIN)
    out = Outcome(statistic=ratio, criterion_met=met, interval=(float(r["low"]), float(r["high"])),
                  interval_what="paired bootstrap 95 % interval of the gain (MAE) over bearings",
                  bound=1 - MIN_GAIN, relation="≤",
                  statistic_text=f"MAE {r['value_a']:.2f} (RQA) against {r['value_b']:.2f} (dummy): ratio "
                                 f"{ratio:.3f}",
                  chance_text=f"the dummy (training mean): MAE {r['value_b']:.2f}; chance = gain 0")
    out = K.finish(out, s.alpha)
    if r["low"] <= 0 <= r["high"]:  # the gain's interval holds 0: what the dummy (chance) gives
        out.verdict = K.CHANCE
    elif r["high"] < 0:  # worse than the dummy
        out.verdict = K.NOT_REPRODUCED
    return out


@claim("S9", "8", "RQA adds to the classical vibration indicators (implied by proposing it for monitoring).",
       "experiment", "comparison",
       f"pooled regression, ≥ {MIN_GROUPS} bearings: the gain of RQA + classical over classical alone has its 95 % "
       "bootstrap interval above 0 (an interval on 0: indistinguishable from chance)", MON_OUT, page="monitoring",
       figure="monitoring_predicted_vs_true",
       standing=BEYOND)
def _s9(d: ClaimData, s: ClaimSettings) -> Outcome:
    r = _gain_row(d, "both", "classical")
    if r is None or r["n_groups"] < MIN_GROUPS:
        return not_assessed(f"needs a pooled comparison over ≥ {MIN_GROUPS} bearings (monitoring stage)")
    # the verdict reads the interval: above 0 reproduced, on 0 indistinguishable from chance, below 0 not
    out = Outcome(statistic=float(r["low"]), criterion_met=bool(r["low"] > 0), bound=0.0, relation=">",
                  interval=(float(r["low"]), float(r["high"])),
                  interval_what="paired bootstrap 95 % interval of the gain (MAE) over bearings",
                  statistic_text=f"MAE {r['value_a']:.2f} (both) against {r['value_b']:.2f} (classical): gain "
                                 f"{float(r['gain']):.3g}, interval's lower end {float(r['low']):.3g}",
                  chance_text="gain 0: RQA adds nothing")
    out = K.finish(out, s.alpha)
    if r["low"] <= 0 <= r["high"]:
        out.verdict = K.CHANCE
    return out
