"""The claims of §7.2, the model's response (M1–M8): the Poincaré spread over clearance and speed, the orbits
and spectra at 30 Hz. They read only :func:`bearingrqa.claims.evidence.model_evidence`, so the model family
evaluates them at every law exactly as on the main sweep.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome, not_assessed
from bearingrqa.claims.registry import (
    MODEL_OUT,
    STUDY_BREAK_UM,
    Chapter,
    ClaimData,
    _orbit_cases,
    _range_mask,
    _rics,
    _speed_words,
)
from bearingrqa.claims.settings import ClaimSettings
from bearingrqa.robustness import quiet_band_ratio, step_location

chapter = Chapter("§7.2 the model's response")
claim = chapter.claim


@claim("M1", "7.2", "Below about 5 µm the vertical acceleration stays within a very small range (strong damping).",
       "model", "comparison",
       "per speed: median Poincaré spread of ÿ over RIC < 5 µm ≤ {small_ratio} × the median over RIC ≥ 5 µm; "
       "holds at more than {majority} of the speeds", MODEL_OUT, figure="fig7_02_", needs=("model",))
def _m1(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    low, high = rics < 5.0, rics >= 5.0
    if not low.any() or not high.any():
        return not_assessed("needs clearances both below and above 5 µm")

    def ratio(v):
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.median(v[..., low], -1) / np.median(v[..., high], -1)

    return K.curve_share(ev["spread_ay"].values, ratio, lambda r: r <= s.small_ratio, s.majority, s.permutations,
                         s.rng("M1"), s.alpha, lambda st, sh: f"spread ratio {K._listing(st, '.3f')}: "
                         f"≤ {s.small_ratio:g} at {_speed_words(st, sh)}", strict=True)


@claim("M2", "7.2", "For C2 and CN clearances, up to about 30 µm, the response has small amplitudes.",
       "model", "comparison",
       "per speed: median Poincaré spread of ÿ over RIC ≥ 30 µm at least {quiet_ratio} × the median over 5 ≤ RIC < "
       "30 µm; "
       "at more than {majority} of the speeds", MODEL_OUT, figure="fig7_04_", needs=("model",))
def _m2(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = rics >= 5.0
    return K.curve_share(ev["spread_ay"].values[:, keep], lambda v: quiet_band_ratio(rics[keep], v),
                         lambda r: r >= s.quiet_ratio, s.majority, s.permutations, s.rng("M2"), s.alpha,
                         lambda st, sh: f"ratio above/below 30 µm {K._listing(st, '.2f')}: ≥ {s.quiet_ratio:g} at "
                         f"{_speed_words(st, sh)}",
                         strict=True,
                         line=s.quiet_ratio, what="speeds, lowest first: spread above / below 30 µm")


@claim("M3", "7.2", "A slight discontinuity of the response appears at 16 µm.", "model", "location",
       "per speed: the largest step of the Poincaré spread of ÿ between neighbouring clearances in 5–30 µm lies "
       "within {jump_low:g}–{jump_high:g} µm; at more than {majority} of the speeds", MODEL_OUT,
       figure="fig7_04_", needs=("model",))
def _m3(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = _range_mask(rics, 5.0, 30.0)
    lo, hi = 16 - s.jump_tol_um, 16 + s.jump_tol_um
    return K.curve_share(ev["spread_ay"].values[:, keep], lambda v: K.jump_at(rics[keep], v),
                         lambda a: (a >= lo) & (a <= hi), s.majority, s.permutations, s.rng("M3"), s.alpha,
                         lambda st, sh: f"largest step at {K._listing(st)} µm: in range at {_speed_words(st, sh)}",
                         strict=True,
                         band=(lo, hi), what="speeds, lowest first: the largest step (µm)")


@claim("M4", "7.2", "The response changes qualitatively (a bifurcation) at about 30 µm.", "model", "location",
       "per speed: a least-squares single step fitted to the Poincaré spread of ÿ over RIC ≥ 5 µm lies within "
       "{near_low:g}–{near_high:g} µm; at more than {majority} of the speeds", MODEL_OUT,
       figure="fig7_04_", needs=("model",), group="the fitted step of the Poincaré spread (M4)")
def _m4(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _step_in(d, s, "M4", STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um)


def _step_in(d: ClaimData, s: ClaimSettings, cid: str, low: float, high: float) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = rics >= 5.0
    return K.curve_share(ev["spread_ay"].values[:, keep], lambda v: step_location(rics[keep], v),
                         lambda a: (a >= low) & (a <= high), s.majority, s.permutations, s.rng(cid), s.alpha,
                         lambda st, sh: f"step at {K._listing(st)} µm: in {low:g}–{high:g} µm at "
                         f"{_speed_words(st, sh)}",
                         strict=True,
                         band=(low, high), what="speeds, lowest first: the fitted step (µm)")


@claim("M5", "7.2", "For C3 and C4 clearances the number of solutions (the Poincaré spread) grows steadily with "
       "the clearance.", "model", "trend",
       "mean Spearman ρ of the Poincaré spread of ÿ against RIC over RIC ≥ {large_ric_um:g} µm, over the speeds, "
       "at least {min_rho}", MODEL_OUT, figure="fig7_06_", needs=("model",))
def _m5(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    rics = _rics(ev)
    keep = rics >= s.large_ric_um
    return K.trend(rics[keep], ev["spread_ay"].values[:, keep], +1, s.min_rho, s.permutations, s.rng("M5"), s.alpha,
                   "speeds")


@claim("M6", "7.2", "As the speed rises the number of solutions falls.", "model", "trend",
       "mean Spearman ρ, against speed, of the Poincaré spread of ÿ relative to the series' peak-to-peak range, "
       "over the clearances ≥ 30 µm, at most −{min_rho}", MODEL_OUT, figure="fig7_02_",
       needs=("model", "3 model speeds"))
def _m6(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    keep = _rics(ev) >= STUDY_BREAK_UM
    rel = (ev["spread_ay"] / ev["range_ay"]).values[:, keep].T  # ric, speed
    return K.trend(ev["speed"].values, rel, -1, s.min_rho, s.permutations, s.rng("M6"), s.alpha, "clearances")


ORBITS = "the orbits and spectra at 30 Hz, in displacement and in acceleration (M7, M7b, M8)"


@claim("M7", "7.2", "At 30 Hz the orbits at 5.5, 16, 30 and 48 µm are closed: the response is periodic.", "model",
       "periodicity",
       "at each case, the orbit's closure in displacement: the larger of the x and y spreads of its once-per-"
       "revolution Poincaré points ≤ {closed_ratio} × the orbit's larger peak-to-peak extent; the largest ratio is "
       "judged; null: as many instants at random", MODEL_OUT, figure="fig7_07_", needs=("model",), group=ORBITS,
       reading="displacement: the orbit x–y of line 1039 (M7acc: the acceleration ÿ)")
def _m7(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _periodic(d, s, ("closure_xy", "extent_xy", "random_closure_xy"), "orbits")


def _periodic(d: ClaimData, s: ClaimSettings, names: tuple[str, str, str], what: str) -> Outcome:
    """M7's criterion on the evidence variables ``names`` (spread once per revolution, extent, random-instant
    spreads) at the four orbit cases."""
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    spread, extent, null = (ev[n].values for n in names)
    return K.periodicity(spread[js, ri], extent[js, ri], null[:, js, ri], s.closed_ratio, s.alpha, f"{what} ({words})")


@claim("M7acc", "7.2", "At 30 Hz the acceleration at 5.5, 16, 30 and 48 µm repeats each revolution (periodic).",
       "model", "periodicity",
       "at each case, the spread of the sensor series ÿ sampled once per revolution ≤ {closed_ratio} × its "
       "peak-to-peak range (a closed orbit repeats each revolution); the largest ratio is judged; null: as many "
       "values at random instants", MODEL_OUT, figure="fig7_09_", needs=("model",), group=ORBITS,
       reading="acceleration: the sensor's quantity (M7: the displacement orbit the text describes)")
def _m7acc(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _periodic(d, s, ("section_spread_ay", "range_ay", "random_spread_ay"), "cases")


def _negligible(a: np.ndarray, b: np.ndarray, s: ClaimSettings, what: str, words: str) -> Outcome:
    out = K.ratio_below(np.max(a / b), 1.0, s.negligible_ratio, s.alpha,
                        text=f"largest {what} over {words}: {K._listing(a / b, '.3f')}; judged")
    out.chance_text = "a physical ratio of a deterministic model: no chance level"
    return out


@claim("M7b", "7.2", "At 30 Hz the horizontal amplitude is negligible beside the vertical one.", "model",
       "comparison", "standard deviation of x ≤ {negligible_ratio} × that of y (displacement about its mean) at each "
       "of the four orbit cases", MODEL_OUT, figure="fig7_07_", needs=("model",), group=ORBITS,
       reading="displacement: the elastic deformations of line 1039 (M7bacc: the accelerations)")
def _m7b(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    return _negligible(ev["std_x"].values[js, ri], ev["std_y"].values[js, ri], s, "std(x)/std(y)", words)


@claim("M7bacc", "7.2", "At 30 Hz the horizontal acceleration is negligible beside the vertical one.", "model",
       "comparison", "RMS of ẍ ≤ {negligible_ratio} × RMS of ÿ at each of the four orbit cases", MODEL_OUT,
       figure="fig7_09_", needs=("model",), group=ORBITS,
       reading="acceleration: the sensor's quantity (M7b: the displacement)")
def _m7bacc(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    return _negligible(ev["rms_ax"].values[js, ri], ev["rms_ay"].values[js, ri], s, "RMS(ẍ)/RMS(ÿ)", words)


def _two_smallest(values: np.ndarray, s: ClaimSettings, text: str) -> Outcome:
    met = bool(max(values[0], values[2]) < min(values[1], values[3]))
    return K.exact_chance(met, 1 / 6, float(max(values[0], values[2]) / min(values[1], values[3])), text, s.alpha,
                          "two named cases are the two smallest of four", bound=1.0, relation="<")


@claim("M8", "7.2", "At 30 Hz the spectra at 5.5 and 30 µm are smaller than those at 16 and 48 µm.", "model",
       "comparison", "the summed amplitude of the vertical displacement spectrum's main lines (1× shaft, Z f_c, "
       "2Z f_c) at both 5.5 and 30 µm below both 16 and 48 µm", MODEL_OUT, figure="fig7_11_", needs=("model",),
       group=ORBITS, reading="displacement: the main harmonics of line 1046 (M8acc: the RMS of ÿ)")
def _m8(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    lines = ev["harmonic_y"].values[js, ri].sum(-1)
    return _two_smallest(lines, s, f"main-line amplitude of y {K._listing(lines, '.3g')} µm at {words}; "
                                   "max(5.5, 30)/min(16, 48) judged")


@claim("M8acc", "7.2", "At 30 Hz the acceleration spectra at 5.5 and 30 µm are smaller than at 16 and 48 µm.",
       "model", "comparison", "RMS of ÿ (the spectrum's total magnitude, Parseval) at both 5.5 and 30 µm below both "
       "16 and 48 µm", MODEL_OUT, figure="fig7_13_", needs=("model",), group=ORBITS,
       reading="acceleration: the sensor's quantity (M8: the displacement's main lines)")
def _m8acc(d: ClaimData, s: ClaimSettings) -> Outcome:
    ev = d.model
    js, ri, words = _orbit_cases(ev)
    rms = ev["rms_ay"].values[js, ri]
    return _two_smallest(rms, s, f"RMS of ÿ {K._listing(rms, '.3g')} m/s² at {words}; max(5.5, 30)/min(16, 48) judged")
