"""The claims on the study's printed numbers (E8, E10, S1, S1b): arithmetic on its tables against its own text,
within the printed rounding.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome
from bearingrqa.claims.registry import (
    PRINTED_10,
    PRINTED_DT,
    Chapter,
    ClaimData,
)
from bearingrqa.claims.settings import ClaimSettings

chapter = Chapter("the study's printed numbers")
claim = chapter.claim


@claim("E8", "7.3.2", "At 25 and 32 µm the clearance is reduced by about 2–3.5 µm (Tables 7.3–7.7, printed).",
       "printed", "printed", "every ΔRIC of Tables 7.3–7.7 (from the printed ΔT, SPEC §5) at 25 and 32 µm within "
       "2–3.5 µm ± {about_um:g}", PRINTED_DT)
def _e8(d: ClaimData, s: ClaimSettings) -> Outcome:
    from bearingrqa.experiment import clearance_reduction_um, study_delta_t

    t = study_delta_t()
    t = t[t["ric_um"].isin([25.0, 32.0])]
    dr = clearance_reduction_um(t["delta_t_c"].to_numpy(float), 71.81, 12e-6)
    return _in_range(dr, "printed ΔRIC", s)


def _in_range(values: np.ndarray, what: str, s: ClaimSettings) -> Outcome:
    lo, hi = 2.0 - s.about_um, 3.5 + s.about_um
    ok = bool(np.all((values >= lo) & (values <= hi)))
    return K.printed_check(float(np.min(values)), lo, 0.0, f"{what} at 25 and 32 µm: {np.min(values):.2f}–"
                           f"{np.max(values):.2f} µm ({values.size} values)", s.alpha, "≥") if ok else K.finish(
        Outcome(statistic=float(np.min(values)), criterion_met=False,
                statistic_text=f"{what} at 25 and 32 µm: {np.min(values):.2f}–{np.max(values):.2f} µm",
                chance_text="arithmetic: no chance level"), s.alpha)


@claim("E10", "7.4.3", "Averaged by speed, the sensitivity is at a similar level, 73.50 % (printed).", "printed",
       "printed", "the mean over the speeds of the printed Table 7.10's per-speed means equals 73.50 % within the "
       "printed rounding ± {printed_tol_pp:g}", PRINTED_10)
def _e10(d: ClaimData, s: ClaimSettings) -> Outcome:
    from bearingrqa.sensitivity import study_table_7_10

    t = study_table_7_10().drop(columns="mean")
    per_speed = t.mean(axis=0)
    v = float(per_speed.mean())
    return K.printed_check(v, 73.50, s.printed_tol_pp, f"per-speed means {K._listing(per_speed.values, '.2f')} %; "
                           f"their mean {v:.2f} %", s.alpha)


def _printed_top(s: ClaimSettings) -> pd.Series:
    from bearingrqa.sensitivity import study_table_7_10

    return study_table_7_10().drop(index="mean", errors="ignore")["mean"]


@claim("S1", "7.5, 8.3.3", "ENTR, TT and RPDE identify the optimal clearance with about (over) 80 % (printed).",
       "printed", "printed", "the mean of the three printed row means of Table 7.10 above 80 % and within ± "
       "{about_pp:g} pp of 80 %", PRINTED_10)
def _s1(d: ClaimData, s: ClaimSettings) -> Outcome:
    m = _printed_top(s)
    three = m[["ENTR", "TT", "RPDE"]]
    v = float(three.mean())
    out = K.printed_check(v, 80.0, s.about_pp, f"ENTR {three['ENTR']:g}, TT {three['TT']:g}, RPDE {three['RPDE']:g} %: "
                          f"mean {v:.1f} % (ENTR alone is below 80 %)", s.alpha)
    out.criterion_met = bool(v > 80.0 and abs(v - 80.0) <= s.about_pp)
    return K.finish(out, s.alpha)


@claim("S1b", "8.3.3", "Every quantifier exceeds 70 % (printed).", "printed", "printed",
       "every printed row mean of Table 7.10 above 70 %", PRINTED_10)
def _s1b(d: ClaimData, s: ClaimSettings) -> Outcome:
    m = _printed_top(s)
    low = m[m <= 70.0]
    out = K.printed_check(float(m.min()), 70.0, 0.0, f"row means {m.min():g}–{m.max():g} %; at or below 70 %: "
                          + (", ".join(f"{q} {v:g}" for q, v in low.items()) or "none"), s.alpha, ">")
    out.criterion_met = bool((m > 70.0).all())
    return K.finish(out, s.alpha)
