"""The claims of §7.4.1–7.4.2, the model's RQA (R1–R17): how each quantifier of the model's recurrence plots
responds to the clearance and the speed.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome, not_assessed
from bearingrqa.claims.registry import (
    MODEL_RQA_OUT,
    STUDY_BREAK_UM,
    Chapter,
    ClaimData,
    _means,
    _orbit_cases,
    _range_mask,
    _rics,
    _speed_words,
    _windows,
)
from bearingrqa.claims.settings import ClaimSettings

#: The study's bifurcation points (µm): 5.5 and 30 µm (line 1352) and the slight discontinuity at 16 µm (§7.2).
BIFURCATION_POINTS_UM = (5.5, 16.0, 30.0)

chapter = Chapter("§7.4.1–7.4.2 the model's RQA")
claim = chapter.claim


@claim("R1", "7.4.1", "The four model recurrence plots (30 Hz; 5.5, 16, 30, 48 µm) differ only slightly.",
       "model", "insensitivity",
       "median over the quantifiers of the relative range (max − min) / mean of the four cases' window means ≤ "
       "{slight_rel}", MODEL_RQA_OUT, figure="fig7_17_", needs=("model RQA",))
def _r1(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    means = K.nanmean(ev["rqa"].values[:, js][:, ri], axis=-1)  # quantifier, case
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = (means.max(-1) - means.min(-1)) / np.abs(means.mean(-1))
    out = K.ratio_below(np.nanmedian(rel), 1.0, s.slight_rel, s.alpha,
                        text=f"median relative range over {np.isfinite(rel).sum()} quantifiers at {words}")
    out.absence = True
    out.chance_text = "deterministic model cases: no sampling chance; tolerance only"
    return K.finish(out, s.alpha)


@claim("R2", "7.4.2", "Above 16 µm DET is about constant near 1.", "model", "constancy",
       "every window mean of DET over RIC ≥ 16 µm, at every speed, within ± {constancy_tol} of 1", MODEL_RQA_OUT,
       figure="fig7_21_", needs=("model RQA",))
def _r2(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    keep = _rics(ev) >= 16.0
    v = _windows(ev, "DET")[:, keep]
    return K.constancy(v.reshape(-1, v.shape[-1]), 1.0, s.constancy_tol, s.alpha, what="(speed, RIC) cases")


@claim("R2a", "7.4.2", "DET fluctuates widely at small clearance.", "model", "comparison",
       "per speed: the coefficient of variation of DET over RIC < 16 µm at least {fluctuation_ratio} × that over "
       "RIC ≥ 16 µm; at more than {majority} of the speeds", MODEL_RQA_OUT, figure="fig7_21_", needs=("model RQA",))
def _r2a(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _fluctuates(d, s, "R2a", ("DET",), 16.0 - 1e-6)


def _fluctuates(d: ClaimData, s: ClaimSettings, cid: str, quants, split_um: float) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    low, high = rics <= split_um, rics > split_um
    if low.sum() < 2 or high.sum() < 2:
        return not_assessed(f"needs ≥ 2 clearances on each side of {split_um:g} µm")
    quants = [q for q in quants if q in ev["quantifier"].values]
    means = np.stack([_means(ev, q) for q in quants])  # q, speed, ric

    def ratio(v):
        with np.errstate(invalid="ignore", divide="ignore"):
            return K.variation(v[..., low]) / K.variation(v[..., high])

    what = "speeds" if len(quants) == 1 else "(quantifier, speed) pairs"
    return K.curve_share(means, ratio, lambda r: r >= s.fluctuation_ratio, s.majority, s.permutations, s.rng(cid),
                         s.alpha, lambda st, sh: f"variation ratio (small / rest) median {np.nanmedian(st):.2f}: "
                         f"≥ {s.fluctuation_ratio:g} for {_speed_words(st, sh, what)}", shared=(0,), strict=True)


@claim("R2b", "7.4.2", "DET is insensitive to the speed.", "model", "insensitivity",
       "mean over the clearances of the coefficient of variation of DET's window means across the speeds ≤ "
       "{cv_bound}; a permutation null (windows permuted across speeds) only where every speed has several windows, "
       "otherwise the tolerance alone (deterministic one-window curves)", MODEL_RQA_OUT,
       figure="fig7_21_", needs=("model RQA",))
def _r2b(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _insensitive(d, s, "R2b", "DET", over="speed")


def _insensitive(d: ClaimData, s: ClaimSettings, cid: str, q: str, over: str, mask=None) -> Outcome:
    ev = d.model
    v = _windows(ev, q)  # speed, ric, window
    if mask is not None:
        v = v[:, mask]
    if over == "speed":
        if ev.sizes["speed"] < 2:
            return not_assessed("needs ≥ 2 speeds")
        v = v.transpose(1, 0, 2)  # ric, speed, window
    return K.insensitivity(v, s.cv_bound, s.permutations, s.rng(cid), s.alpha,
                           "clearances" if over == "speed" else "speeds")


@claim("R3", "7.4.2", "L responds to the clearance, with minima at about 30 µm.", "model", "location",
       "per speed: the minimum of L's window mean over RIC ≥ 10 µm lies within {near_low:g}–{near_high:g} µm; at "
       "more than {majority} of the speeds", MODEL_RQA_OUT, figure="fig7_22_", needs=("model RQA",))
def _r3(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _minimum_near(d, s, "R3", ("L",), STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um)


def _minimum_near(d: ClaimData, s: ClaimSettings, cid: str, quants, low: float, high: float, start_um: float = 10.0,
                  how: str = "min", stop_um: float = np.inf) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = _range_mask(rics, start_um, stop_um)
    quants = [q for q in quants if q in ev["quantifier"].values]
    means = np.stack([_means(ev, q)[:, keep] for q in quants])
    what = "speeds" if len(quants) == 1 else "(quantifier, speed) pairs"
    return K.location(rics[keep], means, low, high, s.majority, s.permutations, s.rng(cid), s.alpha, how=how,
                      shared=(0,), what=what, strict=True)  # "at most speeds": more than the share


@claim("R4", "7.4.2", "L_max is insensitive to the clearance.", "model", "insensitivity",
       "mean over the speeds of the coefficient of variation of L_max's window means across RIC ≤ {cv_bound}, and "
       "not beyond its permutation null", MODEL_RQA_OUT, figure="fig7_23_", needs=("model RQA",))
def _r4(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _insensitive(d, s, "R4", "L_max", over="ric")


@claim("R4b", "7.4.2", "L_max is insensitive to the speed.", "model", "insensitivity",
       "mean over the clearances of the coefficient of variation of L_max's window means across the speeds ≤ "
       "{cv_bound}, and not beyond its permutation null", MODEL_RQA_OUT, figure="fig7_23_", needs=("model RQA",))
def _r4b(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _insensitive(d, s, "R4b", "L_max", over="speed")


def _ric_variation(ev: xr.Dataset) -> pd.Series:
    """Coefficient of variation over RIC of each quantifier's window means, averaged over the speeds."""
    return pd.Series({q: float(K.nanmean(K.variation(_means(ev, q)))) for q in ev["quantifier"].values})


@claim("R5", "7.4.2", "ENTR is the quantifier most sensitive to the clearance.", "model", "comparison",
       "ENTR has the largest coefficient of variation over RIC (averaged over the speeds) of all quantifiers",
       MODEL_RQA_OUT, figure="fig7_24_", needs=("model RQA",))
def _r5(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    cv = _ric_variation(ev).dropna().sort_values(ascending=False)
    if "ENTR" not in cv:
        return not_assessed("ENTR not in the model cube")
    rank = int(list(cv.index).index("ENTR")) + 1
    top = ", ".join(f"{q} {v:.3f}" for q, v in cv.head(3).items())
    return K.exact_chance(rank == 1, 1 / cv.size, float(rank), f"ENTR ranks {rank} of {cv.size} (top: {top})",
                          s.alpha, "a named quantifier ranks first", bound=1.0, relation="≤")


@claim("R6", "7.4.2", "LAM approaches 1 as the speed rises.", "model", "trend",
       "mean over the clearances of Spearman ρ of LAM's window mean against speed at least {min_rho}", MODEL_RQA_OUT,
       figure="fig7_25_", needs=("model RQA", "3 model speeds"))
def _r6(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    return K.trend(ev["speed"].values, _means(ev, "LAM").T, +1, s.min_rho, s.permutations, s.rng("R6"), s.alpha,
                   "clearances")


@claim("R7", "7.4.2", "TT is smallest at small clearance.", "model", "location",
       "per speed: the minimum of TT's window mean over all clearances lies at RIC ≤ {small_ric_um:g} µm; at more "
       "than {majority} of the speeds", MODEL_RQA_OUT, figure="fig7_26_", needs=("model RQA",))
def _r7(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _minimum_near(d, s, "R7", ("TT",), 0.0, s.small_ric_um, start_um=0.0)


@claim("R8", "7.4.2", "V_max keeps a constant minimum from 16 to about 40 µm.", "model", "constancy",
       "per speed: at least {most} of the clearances in 16–40 µm have V_max's window mean within {constancy_tol} "
       "(relative) of the curve's minimum; at more than {majority} of the speeds", MODEL_RQA_OUT,
       figure="fig7_27_", needs=("model RQA",))
def _r8(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    band = _range_mask(rics, 16.0, 40.0)
    if band.sum() < 2:
        return not_assessed("needs ≥ 2 clearances in 16–40 µm")

    def at_min(v):
        lowest = np.nanmin(v, -1, keepdims=True)
        with np.errstate(invalid="ignore"):
            return np.mean(v[..., band] <= lowest + s.constancy_tol * np.abs(lowest), -1)

    return K.curve_share(_means(ev, "V_max"), at_min, lambda f: f >= s.most, s.majority, s.permutations,
                         s.rng("R8"), s.alpha, lambda st, sh: f"share of 16–40 µm at the minimum "
                         f"{K._listing(st, '.2f')}: ≥ {s.most:g} at {_speed_words(st, sh)}", strict=True)


@claim("R9", "7.4.2", "T1 shows transitions at clearances up to 12 µm.", "model", "location",
       "per speed: the largest step of T1's window mean between neighbouring clearances lies at RIC ≤ "
       "{small_ric_um:g} µm; at more than {majority} of the speeds", MODEL_RQA_OUT, figure="fig7_28_",
       needs=("model RQA",))
def _r9(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _minimum_near(d, s, "R9", ("T1",), 0.0, s.small_ric_um, start_um=0.0, how="jump")


@claim("R10", "7.4.2", "T2 has minima at 16 and at 30 µm.", "model", "location",
       "per speed: the minimum of T2's window mean over 12–20 µm lies within {jump_low:g}–{jump_high:g} µm and the "
       "minimum over 23–37 µm within 30 ± {jump_tol_um:g} µm; at more than {majority} of the speeds",
       MODEL_RQA_OUT, figure="fig7_29_", needs=("model RQA",))
def _r10(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    first, second = _range_mask(rics, 12.0, 20.0), _range_mask(rics, 23.0, 37.0)
    if first.sum() < 3 or second.sum() < 3:
        return not_assessed("needs ≥ 3 clearances in 12–20 and in 23–37 µm")
    t = s.jump_tol_um

    def both(v):
        a = K.extremum_at(rics[first], v[..., first])
        b = K.extremum_at(rics[second], v[..., second])
        return np.where(np.isfinite(a) & np.isfinite(b), (np.abs(a - 16) <= t) & (np.abs(b - 30) <= t), np.nan)

    return K.curve_share(_means(ev, "T2"), both, lambda x: x == 1, s.majority, s.permutations, s.rng("R10"), s.alpha,
                         lambda st, sh: f"both minima in place at {_speed_words(st, sh)}", strict=True)


@claim("R11", "7.4.2", "RPDE is less sensitive to the clearance but separates the speeds.", "model", "comparison",
       "RPDE's coefficient of variation over RIC below ENTR's (the study's 'less sensitive' is relative to the "
       "entropy, line 1336), and the speeds "
       "explain at least half of the variance of RPDE's window means (SS between speeds / SS total ≥ 0.5, beyond "
       "its null: speeds permuted within each clearance)", MODEL_RQA_OUT, figure="fig7_30_", needs=("model RQA",))
def _r11(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    if ev.sizes["speed"] < 2 or "RPDE" not in ev["quantifier"].values:
        return not_assessed("needs RPDE at ≥ 2 speeds")
    cv = _ric_variation(ev).dropna()
    if "ENTR" not in cv:
        return not_assessed("needs ENTR beside RPDE")
    less = bool(cv["RPDE"] < cv["ENTR"])
    m = _means(ev, "RPDE")  # speed, ric

    def separation(v):  # v (..., ric, speed): share of the variance between speeds
        grand = np.nanmean(v, axis=(-2, -1), keepdims=True)
        between = v.shape[-2] * np.nansum((np.nanmean(v, -2, keepdims=True) - grand) ** 2, axis=(-2, -1))
        total = np.nansum((v - grand) ** 2, axis=(-2, -1))
        with np.errstate(invalid="ignore", divide="ignore"):
            return between / total

    obs = float(separation(m.T))
    null = separation(K.permuted(m.T, s.permutations, s.rng("R11")))
    out = Outcome(statistic=obs, criterion_met=bool(less and obs >= 0.5),
                  statistic_text=f"speed share of RPDE's variance {obs:.2f} (≥ 0.5); RPDE's RIC variation "
                                 f"{cv['RPDE']:.3f} against ENTR's {cv['ENTR']:.3f}: "
                                 f"{'less' if less else 'not less (this part fails)'}")
    out.extra["other_parts_met"] = less
    K.bounded(out, 0.5, "≥")
    return K.finish(K.with_null(out, null, less & (null >= 0.5), best=1.0), s.alpha)


@claim("R12", "7.4.2", "CLS and TRANS have minima near the bifurcation points.", "model", "location",
       "per (quantifier, speed): the minimum of the window mean over all clearances lies within ± {near_um:g} µm of "
       "one of the study's bifurcation points, 5.5, 16 and 30 µm (line 1352); at more than {majority} of the pairs",
       MODEL_RQA_OUT, figure="fig7_31_", needs=("model RQA",))
def _r12(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    points = np.array(BIFURCATION_POINTS_UM)
    means = np.stack([_means(ev, q) for q in ("CLS", "TRANS") if q in ev["quantifier"].values])

    def off(v):
        at = K.extremum_at(rics, v)
        return np.min(np.abs(at[..., None] - points), axis=-1)

    return K.curve_share(means, off, lambda x: x <= s.near_um, s.majority, s.permutations, s.rng("R12"), s.alpha,
                         lambda st, sh: f"distance of the minimum to the nearest of 5.5, 16, 30 µm "
                         f"{K._listing(st, '.1f')} µm: within ± {s.near_um:g} for {_speed_words(st, sh, 'pairs')}",
                         shared=(0,), strict=True)


@claim("R13", "7.4.2", "The quantifiers fluctuate at clearances of 0–12 µm.", "model", "comparison",
       "per (quantifier, speed): the coefficient of variation over RIC ≤ {small_ric_um:g} µm at least "
       "{fluctuation_ratio} × that over the larger clearances; at more than {majority} of the pairs", MODEL_RQA_OUT,
       figure="fig7_21_", needs=("model RQA",))
def _r13(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    return _fluctuates(d, s, "R13", list(ev["quantifier"].values), s.small_ric_um)


def _flat_share(d: ClaimData, s: ClaimSettings, low: float, high: float, what: str) -> Outcome:
    ev = d.model
    mask = _range_mask(_rics(ev), low, high)
    if mask.sum() < 2:
        return not_assessed(f"needs ≥ 2 clearances in {what}")
    cv = np.stack([K.variation(_means(ev, q)[:, mask]) for q in ev["quantifier"].values])  # q, speed
    flat = K.nanmean(cv, axis=1) <= s.cv_bound
    got = float(np.mean(flat))
    names = [q for q, f in zip(ev["quantifier"].values, flat, strict=True) if f]
    out = Outcome(statistic=got, criterion_met=bool(got >= s.most), absence=True,
                  statistic_text=f"{100 * got:.0f} % of {flat.size} quantifiers with variation ≤ {s.cv_bound:g} over "
                                 f"{what} ({', '.join(names) or 'none'})",
                  chance_text="deterministic model curves: no sampling chance; tolerance only")
    return K.finish(K.bounded(out, s.most, "≥"), s.alpha)


@claim("R14", "7.4.2", "Up to 30 µm (beyond the fluctuating 0–12 µm) nearly all quantifiers are about constant.",
       "model", "insensitivity",
       "at least {most} of the quantifiers have a mean (over the speeds) coefficient of variation over "
       "{small_ric_um:g} < RIC ≤ 30 µm ≤ {cv_bound}", MODEL_RQA_OUT, figure="fig7_21_", needs=("model RQA",))
def _r14(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _flat_share(d, s, s.small_ric_um + 1e-6, 30.0, f"{s.small_ric_um:g}–30 µm")


@claim("R15", "7.4.2", "Some quantifiers have minima near 30 µm.", "model", "location",
       "at least a third of the (quantifier, speed) pairs have the minimum of their window mean over RIC ≥ 10 µm "
       "within {near_low:g}–{near_high:g} µm", MODEL_RQA_OUT, figure="fig7_22_", needs=("model RQA",))
def _r15(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = rics >= 10.0
    means = np.stack([_means(ev, q)[:, keep] for q in ev["quantifier"].values])
    return K.location(rics[keep], means, STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um, 1 / 3,
                      s.permutations, s.rng("R15"), s.alpha, shared=(0,), what="(quantifier, speed) pairs")


@claim("R16", "7.4.2", "Most quantifiers are sensitive to the clearance.", "model", "comparison",
       "more than {majority} of the quantifiers have a mean (over the speeds) coefficient of variation over RIC "
       "above {cv_bound}", MODEL_RQA_OUT, figure="fig7_21_", needs=("model RQA",))
def _r16(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    cv = _ric_variation(ev).dropna()
    got = float(np.mean(cv > s.cv_bound))
    out = Outcome(statistic=got, criterion_met=bool(got > s.majority),
                  statistic_text=f"{100 * got:.0f} % of {cv.size} quantifiers above {s.cv_bound:g} "
                                 f"({', '.join(f'{q} {v:.2f}' for q, v in cv.items())})",
                  chance_text="deterministic model curves: no sampling chance; tolerance only")
    return K.finish(K.bounded(out, s.majority, ">"), s.alpha)


@claim("R17", "7.4.2", "Operation at large clearance is smooth.", "model", "insensitivity",
       "at least {most} of the quantifiers have a mean coefficient of variation over RIC ≥ 40 µm ≤ {cv_bound}",
       MODEL_RQA_OUT, figure="fig7_21_", needs=("model RQA",))
def _r17(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _flat_share(d, s, 40.0, np.inf, "RIC ≥ 40 µm")
