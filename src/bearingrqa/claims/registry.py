"""What a claim of the study is (SPEC §15): a :class:`Claim` names its id (SPEC §15's M…, R…, E…, S…; a letter
suffix marks a part or a check on this run of a printed claim), the thesis section, a paraphrase, its evidence
class, the outputs it reads, the kind of criterion (:mod:`bearingrqa.claims.criteria`), the criterion in words with
its tolerances (:class:`~bearingrqa.claims.settings.ClaimSettings`), the report figure that carries the evidence,
what it needs of the data (:data:`NEEDS`, checked once by the ledger) and the function that evaluates it on a
:class:`ClaimData`. Each chapter module declares its claims on a :class:`Chapter`; the pieces they share are here.
"""

from __future__ import annotations

import string
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.claims import criteria as K
from bearingrqa.claims.criteria import Outcome, not_assessed
from bearingrqa.claims.settings import ClaimSettings

STUDY, BEYOND = "study", "beyond the study"
#: What a claim's evaluation raises on outputs whose layout it cannot read: the claim is then 'not assessed'.
EVALUATION_ERRORS = (KeyError, ValueError, IndexError, TypeError, ZeroDivisionError)
EVIDENCE = ("model", "virtual rig", "measured", "rig input", "printed")


STUDY_BREAK_UM = 30.0


@dataclass
class ClaimData:
    """What the claims read. Missing parts (None) make the claims that need them 'not assessed'."""

    model: xr.Dataset | None = None             # model_evidence of the sweep (or of one family point)
    experiment: xr.Dataset | None = None        # the experiment cube (bearing, ric, speed, window)
    vertices: xr.Dataset | None = None          # the sensitivity analysis (vertices.nc)
    significance: xr.Dataset | None = None      # sensitivity_significance.nc
    chance: dict[str, dict] = field(default_factory=dict)  # page -> chance file (experiment, sensitivity)
    features: pd.DataFrame | None = None        # results/monitoring/features.csv
    comparisons: pd.DataFrame | None = None     # results/monitoring/comparisons.csv
    family: xr.Dataset | None = None            # the model family's judged points (model_family.nc)
    data_source: str = "virtual-rig"
    headline_fit: str | None = None

    @property
    def experiment_class(self) -> str:
        return "measured" if self.data_source == "measured" else "virtual rig"


@dataclass(frozen=True)
class Claim:
    id: str
    section: str
    paraphrase: str
    evidence: str                   # model | experiment (→ virtual rig / measured) | printed
    kind: str
    criterion: str                  # with {placeholders} of ClaimSettings
    outputs: tuple[str, ...]
    evaluate: Callable[[ClaimData, ClaimSettings], Outcome]
    page: str = ""
    figure: str = ""
    needs: tuple[str, ...] = ()  # keys of NEEDS, checked by the ledger
    reads: tuple[str, ...] = ()  # the recorded quantities the statistic reads (their provenance decides circularity)
    group: str = ""              # the statistic it shares with other claims ("" = its own)
    standing: str = STUDY        # STUDY, or BEYOND: a statement the study does not make (counted apart)
    reading: str = ""            # which reading of the study's sentence is judged, where it has several

    @property
    def finding(self) -> str:
        """The independent finding it belongs to: its group, or itself."""
        return self.group or self.id

    def tolerances_used(self) -> tuple[str, ...]:
        """The tolerances (ClaimSettings fields) its criterion text names."""
        names = {field_name for _, field_name, _, _ in string.Formatter().parse(self.criterion) if field_name}
        return tuple(sorted({PLACEHOLDER_TOLERANCE.get(n, n) for n in names}))

    @property
    def scope(self) -> str:
        """Which ledger job evaluates it: ``model`` (model evidence only), ``experiment`` (the experiment's outputs
        and the printed tables) or ``cross`` (both, or the model family): so a change of one branch reruns only its
        claims, and the report pages of the other branch stay."""
        if self.id in CROSS_CLAIMS:
            return "cross"
        return "model" if self.evidence == "model" else "experiment"

    def criterion_text(self, s: ClaimSettings) -> str:
        lo, hi = s.normal_um
        return self.criterion.format(**{k: getattr(s, k) for k in s.__dataclass_fields__}, cn_low=lo, cn_high=hi,
                                     near_low=STUDY_BREAK_UM - s.near_um, near_high=STUDY_BREAK_UM + s.near_um,
                                     jump_low=16 - s.jump_tol_um, jump_high=16 + s.jump_tol_um)


SCOPES = ("model", "experiment", "cross")
#: Placeholders of a criterion text that stand for a tolerance of another name.
PLACEHOLDER_TOLERANCE = {"near_low": "near_um", "near_high": "near_um", "jump_low": "jump_tol_um",
                         "jump_high": "jump_tol_um"}


CROSS_CLAIMS = frozenset({"E4", "S3", "S4", "S5", "S6", "S7"})  # model and experiment together, or laws compared


MODEL_OUT = ("results/model/simulation_{speed}Hz.nc",)


MODEL_RQA_OUT = ("results/rqa/model.nc",)


EXP_OUT = ("results/rqa/experiment.nc",)


SENS_OUT = ("results/sensitivity/vertices.nc", "results/robustness/sensitivity_significance.nc")


MON_OUT = ("results/monitoring/comparisons.csv",)


PRINTED_10 = ("bearingrqa/data/study_table_7_10.csv",)


PRINTED_DT = ("bearingrqa/data/study_delta_t.csv",)


NO_MODEL = "needs the model sweep (results/model/simulation_*.nc)"


NO_MODEL_RQA = "needs the model RQA (results/rqa/model.nc)"


#: What a claim may declare it needs (``needs=``): key -> (test on the data, the 'not assessed' reason otherwise).
NEEDS: dict[str, tuple[Callable[[ClaimData], bool], str]] = {
    "model": (lambda d: d.model is not None, NO_MODEL),
    "model RQA": (lambda d: d.model is not None and "rqa" in d.model, NO_MODEL_RQA),
    "3 model speeds": (lambda d: d.model is not None and d.model.sizes["speed"] >= 3, "needs at least 3 speeds"),
}


def unmet_need(claim: Claim, data: ClaimData) -> str | None:
    """The reason a claim cannot be evaluated on ``data`` (its first unmet need), or None."""
    for need in claim.needs:
        holds, reason = NEEDS[need]
        if not holds(data):
            return reason
    return None


class Chapter:
    """The claims of one chapter of the study, in the order they are declared (:mod:`bearingrqa.claims.catalogue`
    gathers the chapters into the registry)."""

    def __init__(self, title: str):
        self.title = title
        self.claims: dict[str, Claim] = {}

    def claim(self, id: str, section: str, paraphrase: str, evidence: str, kind: str, criterion: str,
              outputs: tuple[str, ...], page: str = "", figure: str = "", needs: tuple[str, ...] = (),
              reads: tuple[str, ...] = (), group: str = "", standing: str = STUDY, reading: str = ""):
        """Declare the decorated function as the evaluation of one claim; ``needs`` (keys of :data:`NEEDS`) are
        checked by the ledger before it is called, so the function may assume them."""
        unknown = set(needs) - set(NEEDS)
        if unknown:
            raise ValueError(f"claim {id}: unknown needs {sorted(unknown)} (known: {sorted(NEEDS)})")

        def wrap(fn):
            self.claims[id] = Claim(id, section, paraphrase, evidence, kind, criterion, outputs, fn,
                                    page or {"M": "model", "R": "model", "E": "experiment", "S": "summary"}[id[0]],
                                    figure, tuple(needs), tuple(reads), group, standing, reading)
            return fn
        return wrap


def _rics(ev: xr.Dataset) -> np.ndarray:
    return ev["ric"].values.astype(float)


def _means(ev: xr.Dataset, q: str) -> np.ndarray:
    """Window means of quantifier q: (speed, ric)."""
    return K.nanmean(ev["rqa"].sel(quantifier=q).values, axis=-1)


def _windows(ev: xr.Dataset, q: str) -> np.ndarray:
    return ev["rqa"].sel(quantifier=q).values  # speed, ric, window


def _nearest(values: np.ndarray, wanted) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    return np.array([int(np.argmin(np.abs(values - w))) for w in np.atleast_1d(wanted)])


def _orbit_cases(ev: xr.Dataset) -> tuple[int, np.ndarray, str]:
    """(speed index nearest 30 Hz, RIC indices nearest 5.5/16/30/48 µm, words)."""
    js = int(_nearest(ev["speed"].values, 30.0)[0])
    ri = _nearest(_rics(ev), (5.5, 16.0, 30.0, 48.0))
    rics = ", ".join(f"{r:g}" for r in _rics(ev)[ri])
    return js, ri, f"{float(ev['speed'].values[js]):g} Hz, RIC {rics} µm"


def _speed_words(stat: np.ndarray, share: float, what: str = "speeds") -> str:
    return f"{100 * share:.0f} % of {int((~np.isnan(stat)).sum())} {what}"


def _range_mask(rics: np.ndarray, low: float = -np.inf, high: float = np.inf) -> np.ndarray:
    return (rics >= low - 1e-9) & (rics <= high + 1e-9)


def _cube(d: ClaimData, *names: str) -> xr.Dataset | None:
    c = d.experiment
    if c is None or any(n not in c for n in names):
        return None
    return c


def _entry(d: ClaimData, page: str, key: str) -> dict | None:
    return (d.chance.get(page) or {}).get("entries", {}).get(key)


def from_entry(entry: dict | None, s: ClaimSettings, met: bool | None = None, text: str = "") -> Outcome:
    """An Outcome from a chance entry of the robustness stage (``significance.chance_entry``)."""
    if entry is None:
        return not_assessed("needs the robustness stage's chance levels (results/robustness/chance_*.json)")
    if entry.get("status", "ok") != "ok":
        return not_assessed(str(entry["status"]).removeprefix("not assessed: "))
    from bearingrqa.robustness import chance_text

    met = entry.get("criterion_met") if met is None else met
    level, pi = chance_text(entry)
    def num(k):
        v = entry.get(k)
        return np.nan if v is None else float(v)
    out = Outcome(statistic=num("observed"), criterion_met=None if met is None else bool(met),
                  null_mean=num("null_mean"), null_low=num("null_low"), null_high=num("null_high"),
                  chance_pass=num("chance_pass"), p_value=num("p_value"), n_null=int(entry.get("n_null") or 0),
                  interval=tuple(entry["interval"]) if entry.get("interval") else None,
                  interval_what=entry.get("interval_what", ""), chance_text=level,
                  statistic_text=text or f"{entry.get('statistic', '')}: {num('observed'):.3g}")
    return K.finish(out, s.alpha)


def anchor(ds: xr.Dataset, reading: str) -> int | None:
    """Position of a reading's default point (trajectory −1) in ``ds``, None if the design has none."""
    hit = np.flatnonzero((ds["reading"].values == reading) & (ds["trajectory"].values == -1))
    return int(hit[0]) if hit.size else None
