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
    """Every value within 2–3.5 µm widened by ``about_um``; the statistic is the value nearest to leaving the range
    (the smallest, against the lower end, or the largest, against the upper), so its margin is the criterion's."""
    lo, hi = 2.0 - s.about_um, 3.5 + s.about_um
    low_side = (np.min(values) - lo) <= (hi - np.max(values))
    stat, bound, relation = (float(np.min(values)), lo, "≥") if low_side else (float(np.max(values)), hi, "≤")
    out = K.printed_check(stat, bound, 0.0, f"{what} at 25 and 32 µm: {np.min(values):.3f}–{np.max(values):.3f} µm "
                          f"({values.size} values; judged: the {'smallest' if low_side else 'largest'} against "
                          f"{bound:g} µm)", s.alpha, relation if relation == "≥" else "<")
    out.criterion_met = bool(np.all((values >= lo - 1e-12) & (values <= hi + 1e-12)))
    out.chance_text = "arithmetic: no chance level"
    K.bounded(out, bound, relation)
    return K.finish(out, s.alpha)


@claim("E10", "7.4.3", "Averaged by speed, the sensitivity is at a similar level, 73.50 % (printed).", "printed",
       "printed", "the mean over the speeds of the printed Table 7.10's per-speed means equals 73.50 % within the "
       "printed rounding ± {printed_tol_pp:g}; for a complete table it is the overall mean (73.33 %, printed beside "
       "it), so a difference is the study's arithmetic slip (a printed inconsistency), not a failed finding",
       PRINTED_10)
def _e10(d: ClaimData, s: ClaimSettings) -> Outcome:
    from bearingrqa.sensitivity import study_table_7_10

    t = study_table_7_10().drop(columns="mean")
    per_speed = t.mean(axis=0)
    v = float(per_speed.mean())
    out = K.printed_check(v, 73.50, s.printed_tol_pp, f"per-speed means {K._listing(per_speed.values, '.2f')} %; "
                          f"their mean {v:.2f} %", s.alpha)
    if not out.criterion_met:
        out.verdict = K.INCONSISTENT
        out.reason = (f"the study prints 73.50 % for a mean that its own table gives as {v:.2f} % (a slip of "
                      f"{abs(v - 73.50):.2f} pp; the overall mean beside it, 73.33 %, is the same mean)")
        out.extra["inconsistency_pp"] = abs(v - 73.50)
    return out


def _printed_top(s: ClaimSettings) -> pd.Series:
    from bearingrqa.sensitivity import study_table_7_10

    return study_table_7_10().drop(index="mean", errors="ignore")["mean"]


@claim("S1", "7.5, 8.3.3", "ENTR, TT and RPDE identify the optimal clearance with over 80 %, and all quantifiers "
       "with over 70 % (printed).", "printed", "printed",
       "line 1497 read as pooled means: the mean of the three printed row means of Table 7.10 above 80 % and the "
       "mean of all twelve above 70 %; the tighter part is judged", PRINTED_10,
       reading="pooled: the sentence's 'sensitivity of mentioned quantifiers' as their mean (S1b: each of them)")
def _s1(d: ClaimData, s: ClaimSettings) -> Outcome:
    m = _printed_top(s)
    parts = [("mean of ENTR, TT, RPDE", float(m[["ENTR", "TT", "RPDE"]].mean()), 80.0),
             ("mean of all twelve", float(m.mean()), 70.0)]
    return _tightest(parts, s, "pooled")


@claim("S1b", "7.5, 8.3.3", "Each of ENTR, TT and RPDE identifies the optimal clearance with over 80 %, and every "
       "quantifier with over 70 % (printed).", "printed", "printed",
       "line 1497 read per quantifier: each of the three printed row means of Table 7.10 above 80 % and every "
       "quantifier's above 70 %; the tighter part is judged", PRINTED_10,
       reading="per quantifier: each quantifier's row mean (S1: their pooled mean)")
def _s1b(d: ClaimData, s: ClaimSettings) -> Outcome:
    m = _printed_top(s)
    three = m[["ENTR", "TT", "RPDE"]]
    parts = [(f"lowest of ENTR, TT, RPDE ({three.idxmin()})", float(three.min()), 80.0),
             (f"lowest of all twelve ({m.idxmin()})", float(m.min()), 70.0)]
    return _tightest(parts, s, "per quantifier")


def _tightest(parts: list[tuple[str, float, float]], s: ClaimSettings, reading: str) -> Outcome:
    """The printed 'over X %' parts of one sentence (name, value, X): all must hold; the part with the smallest
    margin is the statistic, so the printed number is the one that decides."""
    name, value, bound = min(parts, key=lambda p: p[1] - p[2])
    text = "; ".join(f"{n} {v:.2f} % (> {b:g} %: {'yes' if v > b else 'no'})" for n, v, b in parts)
    out = K.printed_check(value, bound, 0.0, f"{reading} reading: {text}; judged: {name}", s.alpha, ">")
    out.criterion_met = all(v > b for _, v, b in parts)
    return K.finish(out, s.alpha)
