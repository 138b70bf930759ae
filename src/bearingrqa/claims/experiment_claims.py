"""The claims of §7.3 and §7.4.3, the experiment (E1–E15 but the printed E8, E10): ring temperatures and the
clearance reduction, the embedding, the sensitivity table, the fits' vertices and errors, the vibration level.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome, not_assessed
from bearingrqa.claims.model_response import _step_in
from bearingrqa.claims.printed import _in_range
from bearingrqa.claims.registry import (
    BEYOND,
    EXP_OUT,
    MODEL_OUT,
    SENS_OUT,
    STUDY_BREAK_UM,
    Chapter,
    ClaimData,
    _cube,
    _entry,
    from_entry,
)
from bearingrqa.claims.settings import ClaimSettings

SENSITIVITY_GROUP = "the headline sensitivity table and its fits (fit (b), mounted clearance)"
chapter = Chapter("§7.3 and §7.4.3 the experiment")
claim = chapter.claim


def _temperatures(d: ClaimData, rows: str, columns: str) -> tuple[np.ndarray, np.ndarray] | None:
    """Mean ring temperature (°C, mean of inner and outer) per recording from the features table, as a
    (bearing × ``rows``, ``columns``) array and the ``columns`` values."""
    f = d.features
    if f is None or "t_inner_c" not in f or not np.isfinite(f["t_inner_c"]).any():
        return None
    f = f.assign(t_mean_c=0.5 * (f["t_inner_c"] + f["t_outer_c"]))
    t = f.pivot_table(index=["bearing", rows], columns=columns, values="t_mean_c", aggfunc="mean")
    return t.to_numpy(float), t.columns.to_numpy(float)


TEMPERATURE_OUT = ("results/monitoring/features.csv",)


NO_TEMPERATURES = "needs ring temperatures (thermistor voltages v_ir, v_or; t_inner_c, t_outer_c of features.csv)"


@claim("E1", "7.3.2", "The ring temperatures rise with the speed.", "experiment", "trend",
       "mean over (bearing, clearance) of Spearman ρ of the mean ring temperature against speed at least {min_rho}",
       TEMPERATURE_OUT, figure="fig7_16_",
       reads=("t_inner_c", "t_outer_c"))
def _e1(d: ClaimData, s: ClaimSettings) -> Outcome:
    got = _temperatures(d, "ric_um", "speed_hz")
    if got is None:
        return not_assessed(NO_TEMPERATURES)
    t, speeds = got
    if speeds.size < 3:
        return not_assessed("needs ≥ 3 speeds")
    return K.trend(speeds, t, +1, s.min_rho, s.permutations, s.rng("E1"), s.alpha, "(bearing, clearance) series")


@claim("E2", "7.3.2", "The smaller the clearance, the higher the mean temperature.", "experiment", "trend",
       "mean over (bearing, speed) of Spearman ρ of the mean ring temperature against the nominal clearance at "
       "most −{min_rho}", TEMPERATURE_OUT, figure="fig7_16_",
       reads=("t_inner_c", "t_outer_c"))
def _e2(d: ClaimData, s: ClaimSettings) -> Outcome:
    got = _temperatures(d, "speed_hz", "ric_um")
    if got is None:
        return not_assessed(NO_TEMPERATURES)
    t, rics = got
    if rics.size < 3:
        return not_assessed("needs ≥ 3 clearances")
    return K.trend(rics, t, -1, s.min_rho, s.permutations, s.rng("E2"), s.alpha, "(bearing, speed) series")


@claim("E3", "7.3.2", "The largest ring temperature difference is at the middle clearances.", "experiment",
       "location", "pooled over the (bearing, speed) series: the clearance of the largest ΔT (inner − outer ring) is "
       "a middle one (neither the smallest nor the largest) for more than {majority} of them; null: the clearances "
       "permuted per series (finer than every speed's bearing-mean peak, whose best outcome has chance (2/3)^5 = "
       "0.13 ≥ α)", EXP_OUT, page="experiment", figure="fig7_16_", reads=("delta_t_c",))
def _e3(d: ClaimData, s: ClaimSettings) -> Outcome:
    c = _cube(d, "delta_t_c")
    if c is None or not np.isfinite(c["delta_t_c"].values).any():
        return not_assessed("needs temperatures")
    c = c.sortby("ric")
    rics = c["ric"].values.astype(float)
    if rics.size < 3:
        return not_assessed("needs ≥ 3 clearances")
    dt = c["delta_t_c"].transpose("bearing", "speed", "ric").values
    return K.location(rics, dt, rics[1], rics[-2], s.majority, s.permutations, s.rng("E3"), s.alpha, how="max",
                      what="(bearing, speed) series", strict=True)


@claim("E4", "7.3.2", "That temperature anomaly coincides with the model's bifurcation near 30 µm.", "experiment",
       "location", "the bearing-mean ΔT peaks within {near_low:g}–{near_high:g} µm at more than {majority} of the "
       "speeds, and the model's step (M4) holds", EXP_OUT + MODEL_OUT, page="summary", figure="fig7_16_",
       reads=("delta_t_c",), group="the fitted step of the Poincaré spread (M4)",
       needs=("model",))
def _e4(d: ClaimData, s: ClaimSettings) -> Outcome:
    c = _cube(d, "delta_t_c")
    if c is None or not np.isfinite(c["delta_t_c"].values).any():
        return not_assessed("needs temperatures")
    from scipy import stats

    dt = c["delta_t_c"].mean("bearing", skipna=True).transpose("speed", "ric").values
    rics = c["ric"].values.astype(float)
    at = K.extremum_at(rics, dt, lowest=False, min_points=3)
    lo, hi = STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um
    inside = ((at >= lo) & (at <= hi))[np.isfinite(at)]
    n, k_obs = int(inside.size), int(inside.sum())
    frac = k_obs / n
    has_dt = np.isfinite(dt).any(axis=0)  # clearances with a ΔT: the peak of a random order is one of them
    q = float(np.mean(((rics >= lo) & (rics <= hi))[has_dt]))
    k_need = int(np.floor(s.majority * n)) + 1
    model = _step_in(d, s, "M4", lo, hi)
    met = bool(frac > s.majority) and bool(model.criterion_met)
    text = (f"ΔT peak at {K._listing(at)} µm ({100 * frac:.0f} % of {n} speeds in range); model step: "
            f"{model.statistic_text}")
    out = K.exact_chance(met, float(stats.binom.sf(k_need - 1, n, q)), frac, text, s.alpha,
                         "the peaks of random clearance orders in range at most speeds (binomial)",
                         p_value=float(stats.binom.sf(k_obs - 1, n, q)), best_chance=float(q ** n),
                         bound=s.majority, relation=">")
    out.extra["other_parts_met"] = bool(model.criterion_met)
    return out


@claim("E5", "7.3.1", "The normalised series differ only in amplitude and in how their peaks are distributed.",
       "experiment", "insensitivity", "a statement on the look of Figs 7.33–7.35", EXP_OUT, figure="fig7_33_")
def _e5(d: ClaimData, s: ClaimSettings) -> Outcome:
    return not_assessed("a visual statement on Figs 7.33–7.35; an operational test would need a stated measure of "
                        "'differ only in amplitude' (e.g. equal spectra after scaling) that the study does not give; "
                        "the figures are built for the reader")


@claim("E6", "7.4.1", "The experiment's recurrence plots look homogeneous, with no visible period.", "experiment",
       "periodicity", "a statement on the look of Figs 7.36–7.38", EXP_OUT, figure="fig7_36_")
def _e6(d: ClaimData, s: ClaimSettings) -> Outcome:
    return not_assessed("a visual statement on Figs 7.36–7.38; testing it needs a stated measure of homogeneity "
                        "(e.g. the spread of the local recurrence rate) that the study does not give")


@claim("E7", "7.4.1", "The experiment's embedding is m = 3 with τ = 7–10 samples (Table 7.9).", "experiment",
       "constancy", "at least 80 % of the recordings have m = 3 and at least 80 % have 7 ≤ τ ≤ 10", EXP_OUT,
       page="experiment")
def _e7(d: ClaimData, s: ClaimSettings) -> Outcome:
    e = _entry(d, "experiment", "experiment_embedding")
    if e is None or e.get("status", "ok") != "ok":
        return from_entry(e, s)
    met = e["observed"] >= 80.0 and e["share_tau_pct"] >= 80.0
    out = from_entry(e, s, met=met, text=f"m = 3 in {e['observed']:.0f} %, τ in 7–10 in {e['share_tau_pct']:.0f} % "
                                         f"of {e['n_recordings']} recordings")
    out.chance_text = "an estimate of the embedding, not an association: no chance level"
    if out.interval is not None:
        out.interval_what = f"{out.interval_what or '95 % interval'}, in % of the recordings"
    out.statistic = float(min(e["observed"], e["share_tau_pct"]))
    return K.bounded(out, 80.0, "≥")


@claim("E8r", "7.3.2", "This run's clearance reduction at 25 and 32 µm is about 2–3.5 µm.", "experiment",
       "constancy", "every bearing-mean ΔRIC at 25 and 32 µm within 2–3.5 µm ± {about_um:g}", EXP_OUT,
       reads=("delta_ric_um",))
def _e8r(d: ClaimData, s: ClaimSettings) -> Outcome:
    c = _cube(d, "delta_ric_um")
    if c is None or not np.isfinite(c["delta_ric_um"].values).any():
        return not_assessed("needs temperatures")
    rics = c["ric"].values.astype(float)
    pick = [r for r in (25.0, 32.0) if r in rics]
    if not pick:
        return not_assessed("the run has neither 25 nor 32 µm")
    v = c["delta_ric_um"].sel(ric=pick).mean("bearing", skipna=True).values.ravel()
    out = _in_range(v[np.isfinite(v)], "bearing-mean ΔRIC of this run", s)
    out.chance_text = "a level statement: no chance level"
    return out


@claim("E9", "7.4.3", "The mean sensitivity of the quantifiers is 73.3 % (Table 7.10).", "experiment", "location",
       "the headline table's overall mean (fit (b), mounted clearance) within ± {mean_tol_pp:g} percentage points "
       "of 73.3 %", SENS_OUT, page="sensitivity", figure="robustness_sensitivity_null",
       group=SENSITIVITY_GROUP)
def _e9(d: ClaimData, s: ClaimSettings) -> Outcome:
    return K.bounded(from_entry(_entry(d, "sensitivity", "sensitivity_mean"), s), 73.3, "≈", s.mean_tol_pp)


@claim("E10r", "7.4.3", "This run's sensitivity by speed is near the study's 73.5 % at every speed.", "experiment",
       "location", "every speed's mean sensitivity (headline table) within ± {mean_tol_pp:g} percentage points of "
       "73.5 %; p: the largest per-speed permutation p", SENS_OUT, figure="robustness_sensitivity_null",
       group=SENSITIVITY_GROUP, standing=BEYOND)
def _e10r(d: ClaimData, s: ClaimSettings) -> Outcome:
    sig = d.significance
    if sig is None or sig.attrs.get("status", "ok") != "ok":
        return not_assessed("needs the sensitivity significance (≥ 3 clearances, ≥ 2 bearings)")
    sel = sig.sel(fit=sig.attrs["headline_fit"], basis="mounted", quantifier_row="mean")
    cols = [c for c in sel["column"].values if c != "mean"]
    obs = sel["observed_pct"].sel(column=cols).values
    p = sel["p_permutation"].sel(column=cols).values
    met = bool(np.all(np.abs(obs - 73.5) <= s.mean_tol_pp))
    out = Outcome(statistic=float(np.nanmax(np.abs(obs - 73.5))), criterion_met=met, p_value=float(np.nanmax(p)),
                  bound=s.mean_tol_pp, relation="≤",
                  null_mean=float(np.nanmean(sel["null_mean_pct"].sel(column=cols).values)),
                  n_null=int(sig.attrs.get("permutations", 0)),
                  statistic_text=f"per-speed mean sensitivity {K._listing(obs, '.1f')} %: at most "
                                 f"{np.nanmax(np.abs(obs - 73.5)):.1f} pp from 73.5 %",
                  chance_text="permutation null per speed, mean "
                              f"{np.nanmean(sel['null_mean_pct'].sel(column=cols)):.1f} %")
    return K.finish(out, s.alpha)


@claim("E11", "7.4.3", "ENTR, TT and RPDE are the most accurate quantifiers.", "experiment", "location",
       "ENTR, TT and RPDE all among the three highest mean sensitivities (ties included), at most five in that "
       "group", SENS_OUT, page="sensitivity", figure="fig7_39_",
       group=SENSITIVITY_GROUP)
def _e11(d: ClaimData, s: ClaimSettings) -> Outcome:
    out = from_entry(_entry(d, "sensitivity", "sensitivity_top3"), s)
    return K.bounded(out, 1.0, "≥") if out.verdict != K.NOT_ASSESSED else out  # 1: all three in the group


def _vertex_claim(d: ClaimData, s: ClaimSettings, cid: str, parts) -> Outcome:
    """Share of (bearing, speed) fits of each named quantifier with the vertex in a range (parts: (q, low, high,
    upward)), all parts at more than ``majority``; null: window means permuted across the clearances within each
    (bearing, speed), refitted (fit (b), mounted clearance)."""
    c = d.experiment
    if c is None or d.vertices is None:
        return not_assessed("needs the experiment cube and the sensitivity fits")
    from bearingrqa.sensitivity import middle_slice, quadratic_fits, window_statistics

    quants = [p[0] for p in parts]
    if any(q not in c for q in quants) or c.sizes["ric"] < 3:
        return not_assessed("needs the quantifiers at ≥ 3 clearances")
    c = c.sortby("ric")
    y = window_statistics(c, quants)["mean"].transpose("bearing", "speed", "quantifier", "ric").values
    x = (c["mounted_ric_um"] if "mounted_ric_um" in c else c["ric"].broadcast_like(c["delta_t_c"])).transpose(
        "bearing", "speed", "ric").values.astype(float)
    mid = middle_slice(c.sizes["ric"], d.vertices.attrs.get("middle_fit_clearances", 4) if d.vertices is not None
                       else 4)
    y, x = y[..., mid], x[..., mid]

    def shares(yy):
        coef = quadratic_fits(x[..., None, :], yy)  # (..., bearing, speed, q, 3)
        up = coef[..., 2] > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            v = -coef[..., 1] / (2 * coef[..., 2])
        out = []
        for k, (_, low, high, upward) in enumerate(parts):
            hold = (v[..., k] >= low) & (v[..., k] <= high) & (up[..., k] if upward else True)
            out.append(K.share(hold, np.isfinite(v[..., k]), (-2, -1)))
        return np.stack(out, -1)

    obs = shares(y)
    rng = s.rng(cid)
    order = np.argsort(rng.random((s.permutations, *y.shape[:2], 1, y.shape[-1])), axis=-1)
    null = shares(np.take_along_axis(np.broadcast_to(y, (s.permutations, *y.shape)),
                                     np.broadcast_to(order, (s.permutations, *y.shape)), axis=-1))
    met_null = (null > s.majority).all(-1)
    stat = float(obs.min())
    out = Outcome(statistic=stat, criterion_met=bool((obs > s.majority).all()),
                  statistic_text="; ".join(f"{q} vertex in {lo:g}–{hi:g} µm for {100 * o:.0f} % of fits"
                                           for (q, lo, hi, _), o in zip(parts, obs, strict=True)))
    K.bounded(out, s.majority, ">")
    return K.finish(K.with_null(out, null.min(-1), met_null, best=1.0), s.alpha)


@claim("E12", "7.4.3", "ENTR has minima at about 30 µm and TT minima in the normal class (the study shows bearing 1).",
       "experiment", "location",
       "fit (b) on the mounted clearance: ENTR's upward vertex within {near_low:g}–{near_high:g} µm and TT's in CN "
       "({cn_low:g}–{cn_high:g} µm), each for more than {majority} of the (bearing, speed) fits", EXP_OUT + SENS_OUT,
       figure="fig7_40_",
       group=SENSITIVITY_GROUP)
def _e12(d: ClaimData, s: ClaimSettings) -> Outcome:
    lo, hi = s.normal_um
    return _vertex_claim(d, s, "E12", [("ENTR", STUDY_BREAK_UM - s.near_um, STUDY_BREAK_UM + s.near_um, True),
                                       ("TT", lo, hi, True)])


@claim("E13", "7.4.3", "RPDE's minima lie mostly in 27–32 µm.", "experiment", "location",
       "fit (b) on the mounted clearance: RPDE's upward vertex within 27–32 µm for more than {majority} of the "
       "(bearing, speed) fits", EXP_OUT + SENS_OUT, figure="fig7_43_",
       group=SENSITIVITY_GROUP)
def _e13(d: ClaimData, s: ClaimSettings) -> Outcome:
    return _vertex_claim(d, s, "E13", [("RPDE", 27.0, 32.0, True)])


@claim("E14", "7.4.3", "The error range of the quantifiers is smallest in the normal class.", "experiment",
       "location", "per (bearing, speed, quantifier): the clearance with the smallest ± std of the window values (the "
       "error bars of Figs 7.39–7.43, line 1452) lies in CN ({cn_low:g}–{cn_high:g} µm); for more than {majority} "
       "of them; null: the clearances permuted per (bearing, speed), one order for all its quantifiers", EXP_OUT,
       figure="fig7_39_")
def _e14(d: ClaimData, s: ClaimSettings) -> Outcome:
    c = d.experiment
    if c is None or c.sizes.get("ric", 0) < 3:
        return not_assessed("needs the experiment cube with ≥ 3 clearances")
    from bearingrqa.sensitivity import TABLE_QUANTIFIERS, window_statistics

    c = c.sortby("ric")
    quants = [q for q in TABLE_QUANTIFIERS if q in c]
    sd = window_statistics(c, quants)["std"].transpose("bearing", "speed", "quantifier", "ric").values
    lo, hi = s.normal_um
    return K.location(c["ric"].values.astype(float), sd, lo, hi, s.majority, s.permutations, s.rng("E14"), s.alpha,
                      shared=(2,), what="(bearing, speed, quantifier) error ranges", strict=True)


def rms_minimum(d: ClaimData, s: ClaimSettings, cid: str, low: float, high: float) -> Outcome:
    """Per (bearing, speed): the clearance of the smallest raw RMS acceleration in [low, high] µm, for more than
    ``majority`` of them (the experiment's half of S6 and S7)."""
    got = _rms_table(d)
    if got is None:
        return not_assessed("needs the monitoring features (raw RMS per recording)")
    v, rics = got
    return K.location(rics, v, low, high, s.majority, s.permutations, s.rng(cid), s.alpha,
                      what="(bearing, speed) series", strict=True)


def _rms_table(d: ClaimData) -> tuple[np.ndarray, np.ndarray] | None:
    """Raw RMS of the vertical acceleration per recording (features.csv): (bearing, speed, ric) and the RICs."""
    f = d.features
    col = next((c for c in ("raw_rms_mean", "raw_rms") if f is not None and c in f), None)
    if col is None:
        return None
    t = f.pivot_table(index=["bearing", "speed_hz"], columns="ric_um", values=col, aggfunc="mean")
    return t.to_numpy(float), t.columns.to_numpy(float)


@claim("E15", "7.4.3", "The sensitivity identifies the normal clearance class as the optimal working range.",
       "experiment", "location",
       "the headline table's overall mean sensitivity (the share of fits whose minimum lies in CN, line 1406) above "
       "what chance gives: above its permutation null's mean, with p < α", SENS_OUT, page="sensitivity",
       figure="robustness_sensitivity_null", group=SENSITIVITY_GROUP)
def _e15(d: ClaimData, s: ClaimSettings) -> Outcome:
    e = _entry(d, "sensitivity", "sensitivity_mean")
    if e is None or e.get("status", "ok") != "ok" or e.get("null_mean") is None:
        return from_entry(e, s)
    out = from_entry(e, s, met=float(e["observed"]) > float(e["null_mean"]),
                     text=f"overall mean sensitivity {float(e['observed']):.1f} % against its null mean "
                          f"{float(e['null_mean']):.1f} %")
    return K.bounded(out, float(e["null_mean"]), ">")
