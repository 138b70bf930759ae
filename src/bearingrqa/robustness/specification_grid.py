"""The grid of the specification curve (issue 24): the analysis choices of the headline sensitivity and their values,
config section ``robustness.specifications``. Light on purpose (numpy and pandas only), so that the workflow can lay
out its jobs from it while it parses; the curve itself is :mod:`bearingrqa.specification`.

A *specification* is one value of every choice. The choices split in two:

* the RQA choices — recurrence ``rate``, ``threshold`` (a fixed recurrence rate, the study's, or a fixed
  ε = ``epsilon_std`` × the window's standard deviation), ``embedding`` and ``norm`` — change the recurrence plots:
  each distinct combination (an :class:`RQASpec`) is one RQA of every conditioned window; the one equal to the run's
  own RQA reuses the experiment cube;
* the fit choices — ``fit`` (middle clearances, fit (b); all clearances, fit (a)), ``basis`` (mounted, operating
  clearance) and ``aggregation`` (a recording's value: the mean or the median of its windows) — are recomputed
  from the windows' values, no new RQA.

A fixed ε does not read the rate: the grid holds one fixed-ε RQA per embedding and norm, whatever the rates.
Embeddings: ``estimated`` (each recording's own τ and m, as its windows file holds them: estimated in
``embedding.mode: auto``), ``study`` (the study's τ = ``study_tau``, m = ``study_m`` for every recording, Table 7.9),
``estimated_tau_m3`` (the recording's own τ with m = ``study_m``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd

from bearingrqa.config_keys import config_error
from bearingrqa.sensitivity import BASES

#: Every choice, the order of the table's columns and of the figure's dot matrix (RQA choices first).
SPEC_CHOICES = ("threshold", "rate", "embedding", "norm", "fit", "basis", "aggregation")
RQA_CHOICES = ("threshold", "rate", "embedding", "norm")
THRESHOLDS = ("rate", "epsilon")
EMBEDDINGS = ("estimated", "study", "estimated_tau_m3")
NORMS = ("max", "euclidean")
FITS = ("middle", "all")
AGGREGATIONS = ("mean", "median")
ALLOWED = {"threshold": THRESHOLDS, "embedding": EMBEDDINGS, "norm": NORMS, "fit": FITS, "basis": BASES,
           "aggregation": AGGREGATIONS}
SECTION = "robustness.specifications"


@dataclass(frozen=True)
class RQASpec:
    """One combination of the RQA choices: what one RQA of every window computes."""

    threshold: str
    rate: float | None  # None for a fixed ε
    epsilon_std: float | None  # None for a fixed rate
    embedding: str
    norm: str

    @property
    def id(self) -> str:
        """The ``{rqa_spec}`` wildcard, e.g. ``rr0.05-max-estimated``, ``eps0.5sd-euclidean-study``."""
        level = f"rr{self.rate:g}" if self.threshold == "rate" else f"eps{self.epsilon_std:g}sd"
        return f"{level}-{self.norm}-{self.embedding}"

    def recurrence(self, theiler: int) -> dict[str, Any]:
        """The ``recurrence`` section of this RQA (only the keys it reads: the rate or the ε, not both)."""
        if self.threshold == "rate":
            return {"threshold": "rate", "rate": float(self.rate), "norm": self.norm, "theiler": int(theiler)}
        return {"threshold": "epsilon", "epsilon": float(self.epsilon_std), "epsilon_scale": "std",
                "norm": self.norm, "theiler": int(theiler)}

    def embedding_params(self, study_tau: int, study_m: int) -> dict[str, Any]:
        """What the embedding choice reads: nothing (the windows' own τ, m), m, or τ and m."""
        if self.embedding == "study":
            return {"choice": "study", "tau": int(study_tau), "m": int(study_m)}
        if self.embedding == "estimated_tau_m3":
            return {"choice": "estimated_tau_m3", "m": int(study_m)}
        return {"choice": "estimated"}

    def is_run(self, recurrence: dict[str, Any]) -> bool:
        """Whether this RQA is the run's own (section ``recurrence`` of the config, estimated embedding): then the
        experiment cube holds its values and no RQA job runs."""
        if self.embedding != "estimated" or recurrence.get("norm", "max") != self.norm:
            return False
        threshold = recurrence.get("threshold", "rate")
        if threshold != self.threshold:
            return False
        if threshold == "rate":
            return float(recurrence.get("rate", 0.05)) == float(self.rate)
        return (recurrence.get("epsilon_scale", "absolute") == "std"
                and float(recurrence.get("epsilon", 1.0)) == float(self.epsilon_std))


def _values(sec: dict[str, Any], key: str) -> tuple:
    if key not in sec:
        raise config_error(f"config section '{SECTION}' lacks the key '{key}'")
    values = tuple(sec[key])
    if not values:
        raise config_error(f"config key '{SECTION}.{key}' must list at least one value")
    if len(set(values)) != len(values):
        raise config_error(f"config key '{SECTION}.{key}' = {list(values)} has duplicates")
    for v in values:
        if key in ALLOWED and v not in ALLOWED[key]:
            raise config_error(f"config key '{SECTION}.{key}' = {list(values)}: {v!r} is not one of "
                                f"{list(ALLOWED[key])}")
    return values


@dataclass(frozen=True)
class SpecificationSettings:
    """Config section ``robustness.specifications`` (the grid, the study's embedding, jobs per RQA) and the
    recurrence keys it does not vary (``recurrence.theiler``)."""

    rate: tuple[float, ...] = (0.05,)
    threshold: tuple[str, ...] = ("rate",)
    epsilon_std: float = 0.5
    embedding: tuple[str, ...] = EMBEDDINGS
    norm: tuple[str, ...] = ("max",)
    fit: tuple[str, ...] = FITS
    basis: tuple[str, ...] = BASES
    aggregation: tuple[str, ...] = AGGREGATIONS
    study_tau: int = 8
    study_m: int = 3
    jobs: int = 1
    theiler: int = 1

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> SpecificationSettings:
        sec = config["robustness"]["specifications"]
        rates = tuple(float(r) for r in _values(sec, "rate"))
        if any(not 0.0 < r < 1.0 for r in rates):
            raise config_error(f"config key '{SECTION}.rate' = {list(rates)}: every rate must lie in (0, 1)")
        return cls(
            rate=rates, threshold=_values(sec, "threshold"), epsilon_std=float(sec["epsilon_std"]),
            embedding=_values(sec, "embedding"), norm=_values(sec, "norm"), fit=_values(sec, "fit"),
            basis=_values(sec, "basis"), aggregation=_values(sec, "aggregation"),
            study_tau=int(sec["study_tau"]), study_m=int(sec["study_m"]), jobs=int(sec["jobs"]),
            theiler=int(config["recurrence"]["theiler"]),
        )

    def rqa_specs(self) -> list[RQASpec]:
        """The distinct RQAs of the grid, in grid order (a fixed ε once per embedding and norm)."""
        out: dict[str, RQASpec] = {}
        for threshold, rate, embedding, norm in itertools.product(self.threshold, self.rate, self.embedding,
                                                                  self.norm):
            spec = (RQASpec("rate", rate, None, embedding, norm) if threshold == "rate"
                    else RQASpec("epsilon", None, self.epsilon_std, embedding, norm))
            out.setdefault(spec.id, spec)
        return list(out.values())

    def table(self) -> pd.DataFrame:
        """One row per specification (index ``spec``: 1, 2, …): ``rqa_spec`` and a column per choice (the rate
        NaN for a fixed ε, ``epsilon_std`` NaN for a fixed rate)."""
        rows = []
        for rqa, fit, basis, aggregation in itertools.product(self.rqa_specs(), self.fit, self.basis,
                                                              self.aggregation):
            rows.append({"rqa_spec": rqa.id, "threshold": rqa.threshold,
                         "rate": float("nan") if rqa.rate is None else rqa.rate,
                         "epsilon_std": float("nan") if rqa.epsilon_std is None else rqa.epsilon_std,
                         "embedding": rqa.embedding, "norm": rqa.norm, "fit": fit, "basis": basis,
                         "aggregation": aggregation})
        table = pd.DataFrame(rows)
        table.index = pd.RangeIndex(1, len(table) + 1, name="spec")
        return table

    def parts(self, batches: Sequence[str]) -> list[list[str]]:
        """The batches of each of the ``jobs`` jobs of one RQA (round robin; never an empty job)."""
        n = max(1, min(self.jobs, len(batches)))
        return [list(batches[k::n]) for k in range(n)]
