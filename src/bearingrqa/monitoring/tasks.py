"""What the monitoring stage models (SPEC §14): its settings (config section ``monitoring``), the tasks
(regression of a numeric target, classification of a level column), their targets, the feature columns of a set,
the scopes (pooled, per speed) and the design matrix of a scope.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

NOT_ASSESSED = "not assessed"


POOLED = "pooled"


SPEED_COLUMN = "speed_hz"


FEATURE_GROUPS = ("rqa", "raw", "cond")


DUMMY = "dummy"


METRICS = {"regression": "MAE", "classification": "balanced_accuracy"}


LOWER_IS_BETTER = {"MAE": True, "balanced_accuracy": False}


@dataclass(frozen=True)
class Task:
    """One question: ``name`` (regression | level | normal), ``kind`` (regression | classification), the table
    ``column`` it is derived from, and for ``normal`` the class name and its [low, high] range."""

    name: str
    kind: str
    column: str
    normal_class: str | None = None
    normal_range: tuple[float, float] | None = None

    @property
    def metric(self) -> str:
        return METRICS[self.kind]

    @property
    def description(self) -> str:
        if self.name == "regression":
            return f"regression of {self.column}"
        if self.name == "level":
            return f"classification of the {self.column} level"
        low, high = self.normal_range
        return f"{self.normal_class} ({low:g}–{high:g}) or not, by {self.column}"


@dataclass(frozen=True)
class MonitoringSettings:
    """The ``monitoring`` config section (see config/config.yaml for every key's meaning and unit)."""

    target: str | None = "operating_ric_um"
    classes: str | None = "ric_um"
    normal_class: str | None = "CN"
    normal_range: tuple[float, float] | None = (22.0, 39.0)
    group: str = "bearing"
    feature_sets: dict[str, tuple[str, ...]] = field(default_factory=lambda: {
        "rqa": ("rqa",), "classical": ("raw", "cond"), "both": ("rqa", "raw", "cond")})
    comparisons: tuple[tuple[str, str], ...] = (("both", "classical"),)
    statistics: tuple[str, ...] = ("mean", "std")
    per_speed: bool = True
    regression: str = "ridge"
    classification: str = "logistic"
    ridge_alphas: tuple[float, ...] = tuple(10.0 ** np.arange(-2, 4.5, 0.5))
    logistic_c: float = 0.1
    n_estimators: int = 100
    bootstrap: int = 1000
    confidence: float = 0.95
    importance_set: str | None = "both"
    importance_repeats: int = 3
    importance_top: int = 15
    seed: int = 0

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> MonitoringSettings:
        mon = config["monitoring"]
        normal = mon["normal_class"]
        classes_um = config["bearing"]["clearance_classes_um"]
        if normal is not None and normal not in classes_um:
            raise ValueError(f"monitoring.normal_class = {normal!r} is not one of bearing.clearance_classes_um "
                             f"({', '.join(classes_um)})")
        sets = {name: tuple(groups) for name, groups in mon["feature_sets"].items()}
        for a, b in mon["comparisons"]:
            if a not in sets or b not in sets:
                raise ValueError(f"monitoring.comparisons [{a}, {b}] names a set not in monitoring.feature_sets")
        if mon["importance_set"] is not None and mon["importance_set"] not in sets:
            raise ValueError(f"monitoring.importance_set = {mon['importance_set']!r} is not a feature set")
        return cls(
            target=mon["target"], classes=mon["classes"], normal_class=normal,
            normal_range=None if normal is None else tuple(float(v) for v in classes_um[normal]),
            group=mon["group"], feature_sets=sets, comparisons=tuple(tuple(c) for c in mon["comparisons"]),
            statistics=tuple(mon["statistics"]), per_speed=bool(mon["per_speed"]),
            regression=mon["regression"], classification=mon["classification"],
            ridge_alphas=tuple(float(a) for a in mon["ridge_alphas"]), logistic_c=float(mon["logistic_c"]),
            n_estimators=int(mon["n_estimators"]), bootstrap=int(mon["bootstrap"]),
            confidence=float(mon["confidence"]), importance_set=mon["importance_set"],
            importance_repeats=int(mon["importance_repeats"]), importance_top=int(mon["importance_top"]),
            seed=int(config["seed"] if mon["seed"] is None else mon["seed"]),
        )

    def tasks(self) -> list[Task]:
        out = []
        if self.target is not None:
            out.append(Task("regression", "regression", self.target))
        if self.classes is not None:
            out.append(Task("level", "classification", self.classes))
            if self.normal_class is not None:
                out.append(Task("normal", "classification", self.classes, self.normal_class, self.normal_range))
        return out


def numeric(values: pd.Series) -> pd.Series | None:
    """The column as floats, or None if any cell is not a number (manifest columns arrive as text)."""
    converted = pd.to_numeric(values, errors="coerce")
    return None if converted.isna().any() else converted.astype(float)


def task_target(table: pd.DataFrame, task: Task) -> tuple[np.ndarray | None, str]:
    """The target of ``task`` for every row, and '' or the reason it cannot be assessed."""
    if task.column not in table.columns:
        return None, f"column {task.column!r} is not in the features table"
    values = table[task.column]
    as_number = numeric(values)
    if task.name == "regression":
        if as_number is None:
            return None, f"target column {task.column!r} is not numeric"
        return as_number.to_numpy(), ""
    if task.name == "level":
        return (values.astype(str) if as_number is None else as_number).to_numpy(), ""
    if as_number is None:
        return None, f"column {task.column!r} is not numeric, so it has no {task.normal_class} range"
    low, high = task.normal_range
    inside = (as_number >= low) & (as_number <= high)
    return np.where(inside, task.normal_class, f"not {task.normal_class}"), ""


def feature_columns(table: pd.DataFrame, groups: tuple[str, ...], statistics: tuple[str, ...]) -> list[str]:
    """The table's feature columns of the groups (rqa, raw, cond) and statistics (mean, std), in table order."""
    return [c for c in table.columns
            if c.split("_")[0] in groups and c.rsplit("_", 1)[-1] in statistics and c.count("_") >= 2]


def scopes(table: pd.DataFrame, per_speed: bool) -> list[tuple[str, np.ndarray]]:
    """(name, row mask): all recordings pooled, then each speed (if ``per_speed`` and there are several)."""
    out = [(POOLED, np.ones(len(table), dtype=bool))]
    if per_speed and SPEED_COLUMN in table.columns and table[SPEED_COLUMN].nunique() > 1:
        speed = table[SPEED_COLUMN].astype(float).to_numpy()
        out += [(f"{s:g} Hz", speed == s) for s in np.unique(speed)]
    return out


#: Indicators of amplitude or energy (m/s², (m/s²)²): they span decades across speeds and bearings, so they enter
#: the models as log10 (where positive in every row), as a vibration engineer reads them in dB.
LOG_INDICATORS = ("rms", "peak", "peak_to_peak", "band", "envelope")


def is_level(name: str) -> bool:
    """Whether a feature column (``raw_band_BPFO_h1_mean``) is an amplitude or energy indicator."""
    parts = name.split("_")
    return parts[0] in ("raw", "cond") and ("_".join(parts[1:-1]) in LOG_INDICATORS or parts[1] in LOG_INDICATORS)


def design(table: pd.DataFrame, columns: list[str], pooled: bool) -> tuple[np.ndarray, list[str], list[str]]:
    """Feature matrix of ``columns`` (plus the speed when pooled): amplitude and energy indicators as log10 where
    positive in every row (:data:`LOG_INDICATORS`), without the columns that are not finite in every row (a band
    above the Nyquist frequency at some speed); returns (X, names, dropped names)."""
    names = list(columns) + ([SPEED_COLUMN] if pooled and SPEED_COLUMN in table.columns else [])
    X = np.array(table[names], dtype=float)  # a copy (pandas may hand out a read-only view)
    with np.errstate(invalid="ignore"):
        log = np.array([is_level(n) for n in names], dtype=bool) & np.all(X > 0, axis=0)
    X[:, log] = np.log10(X[:, log])
    keep = np.all(np.isfinite(X), axis=0)
    return X[:, keep], [n for n, k in zip(names, keep, strict=True) if k], [n for n, k in zip(names, keep,
                                                                                            strict=True) if not k]
