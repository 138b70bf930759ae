"""Clearance monitoring (SPEC §14, thesis §8): can the clearance of a bearing the models never saw be told from
its vibration, by the RQA quantifiers, by the classical indicators, by both?

From the per-recording feature table (:func:`bearingrqa.analysis.feature_table`), for each task — regression of a
numeric target (default: the operating clearance, µm), classification of a level column (default: the nominal
clearance) and of "normal class or not" — each scope (all recordings pooled with the speed as an input, and each
speed alone) and each feature set (RQA only, classical only, both, …):

- scikit-learn models in a Pipeline with a StandardScaler, cross-validated leave one group out (default group: the
  bearing), so no bearing is in a model's training and test data; a dummy (mean / majority) beside each;
- metrics on the out-of-fold predictions: MAE (the target's unit) and balanced accuracy, each with a percentile
  interval from resampling the groups with replacement (the out-of-fold predictions are kept, the models are not
  refitted); gains of one set over another (and over the dummy) with paired intervals from the same resamples;
- permutation importance on each held-out group, for one feature set of the pooled scope.

A task or scope with fewer than two groups or two target values is "not assessed", with the reason, in every table.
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


# -- data --------------------------------------------------------------------------------------------------------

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


# -- models ------------------------------------------------------------------------------------------------------

def make_model(kind: str, settings: MonitoringSettings):
    """The configured scikit-learn estimator: a Pipeline of StandardScaler and RidgeCV / LogisticRegression
    (class-balanced) / RandomForest (seeded, one thread)."""
    from sklearn.ensemble import RandomForestClassifier, RandomForestRegressor
    from sklearn.linear_model import LogisticRegression, RidgeCV
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    forest = {"n_estimators": settings.n_estimators, "random_state": settings.seed, "n_jobs": 1}
    choice = settings.regression if kind == "regression" else settings.classification
    learners = {
        ("regression", "ridge"): lambda: RidgeCV(alphas=settings.ridge_alphas),
        ("regression", "random_forest"): lambda: RandomForestRegressor(**forest),
        ("classification", "logistic"): lambda: LogisticRegression(C=settings.logistic_c, class_weight="balanced",
                                                                    solver="newton-cg", max_iter=1000),
        ("classification", "random_forest"): lambda: RandomForestClassifier(class_weight="balanced", **forest),
    }
    if (kind, choice) not in learners:
        raise ValueError(f"no {kind} model {choice!r}: choose one of "
                         f"{', '.join(c for k, c in learners if k == kind)}")
    return make_pipeline(StandardScaler(), learners[(kind, choice)]())


def make_dummy(kind: str, y: np.ndarray | None = None):
    """The baseline: the training fold's mean (regression), or the majority class of ``y`` (all rows of the scope)
    predicted in every fold (classification). A constant class has balanced accuracy 1/k, the chance level; a
    majority refitted per fold falls below it under leave-one-group-out, since the group left out is short in
    the training data of exactly the classes it holds."""
    from sklearn.dummy import DummyClassifier, DummyRegressor

    if kind == "regression":
        return DummyRegressor(strategy="mean")
    classes, counts = np.unique(y, return_counts=True)
    return DummyClassifier(strategy="constant", constant=classes[np.argmax(counts)])


def group_splits(groups: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Leave one group out: (train, test) row indices, one split per group."""
    from sklearn.model_selection import LeaveOneGroupOut

    return list(LeaveOneGroupOut().split(np.zeros(len(groups)), groups=groups))


def scorer(metric: str):
    """``score(estimator, X, y)`` for permutation importance, larger is better: −MAE or balanced accuracy
    (:func:`metric_draws`, much faster than sklearn's scorers for the thousands of calls)."""
    sign = -1.0 if LOWER_IS_BETTER[metric] else 1.0

    def score(estimator, X: np.ndarray, y: np.ndarray) -> float:
        return sign * float(metric_draws(metric, y, estimator.predict(X), np.zeros(len(y), dtype=int))[0])

    return score


def cross_validated(estimator, X: np.ndarray, y: np.ndarray, splits, scoring=None, repeats: int = 5,
                    seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Out-of-fold predictions of ``estimator`` over ``splits`` (sklearn ``cross_validate``), the fold of each row
    and, with ``scoring`` (a scorer), the permutation importances on each held-out fold, (n_features,
    folds × repeats)."""
    import sklearn
    from sklearn.inspection import permutation_importance
    from sklearn.model_selection import cross_validate

    predicted = np.empty(len(y), dtype=y.dtype)
    fold = np.empty(len(y), dtype=int)
    importances = []
    # X is finite (design() drops the rest): skip sklearn's per-call checks, thousands of them in the importance
    with sklearn.config_context(assume_finite=True, skip_parameter_validation=True):
        cv = cross_validate(estimator, X, y, cv=splits, return_estimator=True, return_indices=True, n_jobs=1)
        for k, (model, test) in enumerate(zip(cv["estimator"], cv["indices"]["test"], strict=True)):
            predicted[test] = model.predict(X[test])
            fold[test] = k
            if scoring is not None:  # on the scaled features: the same permutations, one validation less per call
                result = permutation_importance(model[-1], model[:-1].transform(X[test]), y[test], scoring=scoring,
                                                n_repeats=repeats, random_state=seed + k, n_jobs=1)
                importances.append(result.importances)
    return predicted, fold, (np.hstack(importances) if importances else None)


# -- metrics and their intervals -----------------------------------------------------------------------------------

def group_bootstrap(codes: np.ndarray, n_draws: int, rng: np.random.Generator) -> np.ndarray:
    """Resamples of the groups with replacement as counts, (n_draws, n_groups): how often each group is drawn."""
    n_groups = int(codes.max()) + 1
    draws = rng.integers(n_groups, size=(n_draws, n_groups))
    counts = np.zeros((n_draws, n_groups))
    np.add.at(counts, (np.repeat(np.arange(n_draws), n_groups), draws.ravel()), 1.0)
    return counts


def metric_draws(metric: str, y_true: np.ndarray, y_pred: np.ndarray, codes: np.ndarray,
                 counts: np.ndarray | None = None) -> np.ndarray:
    """``metric`` (MAE or balanced accuracy) of the predictions, once per row of ``counts`` (each group's rows
    weighted by its count); without ``counts`` the plain value (a 1-element array). Balanced accuracy: mean over
    the classes present of each class's recall, as sklearn's ``balanced_accuracy_score``."""
    n_groups = int(codes.max()) + 1
    counts = np.ones((1, n_groups)) if counts is None else counts
    if metric == "MAE":
        err = np.bincount(codes, np.abs(y_true.astype(float) - y_pred.astype(float)), n_groups)
        return counts @ err / (counts @ np.bincount(codes, minlength=n_groups))
    classes, cls = np.unique(y_true, return_inverse=True)
    total = np.zeros((n_groups, len(classes)))
    correct = np.zeros((n_groups, len(classes)))
    np.add.at(total, (codes, cls), 1.0)
    np.add.at(correct, (codes, cls), (y_true == y_pred).astype(float))
    with np.errstate(invalid="ignore", divide="ignore"):
        recall = (counts @ correct) / (counts @ total)
    return np.nanmean(recall, axis=1)


def interval(draws: np.ndarray, confidence: float) -> tuple[float, float]:
    """Percentile interval of bootstrap draws."""
    tail = 100 * (1 - confidence) / 2
    low, high = np.nanpercentile(draws, [tail, 100 - tail])
    return float(low), float(high)


def gain(metric: str, better: np.ndarray, worse: np.ndarray) -> np.ndarray:
    """How much ``better`` improves on ``worse``: MAE(worse) − MAE(better), or the balanced-accuracy difference."""
    return worse - better if LOWER_IS_BETTER[metric] else better - worse


# -- the assessment ------------------------------------------------------------------------------------------------

@dataclass
class MonitoringResult:
    """The tables of :func:`assess` (see its docstring); ``status`` 'ok' or 'not assessed: <reason>'."""

    scores: pd.DataFrame
    comparisons: pd.DataFrame
    predictions: pd.DataFrame
    importance: pd.DataFrame
    status: str


def _check(y: np.ndarray, groups: np.ndarray, task: Task, group_column: str) -> str:
    """'' or why a task cannot be assessed on these rows."""
    n_groups = len(np.unique(groups))
    if n_groups < 2:
        return f"{n_groups} value(s) of the group column {group_column!r} (needs ≥ 2 for a grouped split)"
    n_values = len(np.unique(y))
    if n_values < 2:
        return f"{task.column!r} takes {n_values} value(s) here (needs ≥ 2)"
    if task.kind == "classification":
        for train, _ in group_splits(groups):
            if len(np.unique(y[train])) < 2:
                return f"leaving out one {group_column} leaves training data of one class"
    return ""


@dataclass
class _Rows:
    """The rows of the four tables, gathered scope by scope."""

    scores: list = field(default_factory=list)
    comparisons: list = field(default_factory=list)
    predictions: list = field(default_factory=list)
    importance: list = field(default_factory=list)


def assess(table: pd.DataFrame, settings: MonitoringSettings, log=None) -> MonitoringResult:
    """Grouped cross-validation of every task × scope × feature set (and the dummy), with bootstrap intervals over
    the groups, paired gains, and permutation importance (pooled scope, ``settings.importance_set``).

    Tables (long format): ``scores`` (task, column, scope, feature_set, model, metric, value, low, high, counts,
    status, reason), ``comparisons`` (gain of set a over set b or over the dummy, with its interval and the share of
    resamples with a gain > 0), ``predictions`` (out-of-fold, one row per recording and model), ``importance``
    (mean and std of the drop in score when a feature is permuted, ranked).
    """
    rows = _Rows()
    if settings.group in table.columns:
        groups_all, reason = table[settings.group].astype(str).to_numpy(), ""
    else:
        groups_all, reason = None, f"group column {settings.group!r} is not in the features table"
    for t_index, task in enumerate(settings.tasks()):
        y_all, task_reason = task_target(table, task)
        for s_index, (scope, mask) in enumerate(scopes(table, settings.per_speed)):
            base = {"task": task.name, "description": task.description, "column": task.column, "scope": scope,
                    "metric": task.metric, "n_recordings": int(mask.sum())}
            why = reason or task_reason or _check(y_all[mask], groups_all[mask], task, settings.group)
            if why:
                rows.scores += [{**base, "feature_set": s, "model": m, "status": NOT_ASSESSED, "reason": why}
                                for s in settings.feature_sets for m in (_model_name(task, settings), DUMMY)]
                rows.comparisons += [{**base, "a": a, "b": b, "status": NOT_ASSESSED, "reason": why}
                                     for a, b in _pairs(settings)]
                if log:
                    log.info("%s, %s: %s: %s", task.name, scope, NOT_ASSESSED, why)
                continue
            seed = np.random.SeedSequence(settings.seed, spawn_key=(t_index, s_index))
            _assess_scope(rows, base, task, table[mask], y_all[mask], groups_all[mask], settings, seed, log)
    scores = pd.DataFrame(rows.scores)
    ok = (scores["status"] == "ok").any() if len(scores) else False
    status = "ok" if ok else f"{NOT_ASSESSED}: " + (scores["reason"].iloc[0] if len(scores) else "no task configured")
    return MonitoringResult(
        scores=scores, comparisons=pd.DataFrame(rows.comparisons),
        predictions=pd.concat(rows.predictions, ignore_index=True) if rows.predictions else pd.DataFrame(
            columns=["task", "scope", "feature_set", "model", "id", "group", "true", "predicted", "fold"]),
        importance=pd.DataFrame(rows.importance, columns=["task", "scope", "feature_set", "model", "rank",
                                                          "feature", "importance_mean", "importance_std"]),
        status=status,
    )


def _assess_scope(rows: _Rows, base: dict, task: Task, sub: pd.DataFrame, y: np.ndarray, groups: np.ndarray,
                  settings: MonitoringSettings, seed: np.random.SeedSequence, log=None) -> None:
    """One task on one scope: the dummy and each feature set's model, their scores, gains and predictions."""
    _, codes = np.unique(groups, return_inverse=True)
    splits = group_splits(groups)
    counts = group_bootstrap(codes, settings.bootstrap, np.random.default_rng(seed))
    base = {**base, "n_groups": int(codes.max()) + 1}
    model_name = _model_name(task, settings)
    predictions, draws, point = {}, {}, {}

    def score(key, pred):
        predictions[key] = pred
        draws[key] = metric_draws(task.metric, y, pred, codes, counts)
        point[key] = float(metric_draws(task.metric, y, pred, codes)[0])

    dummy, fold, _ = cross_validated(make_dummy(task.kind, y), np.zeros((len(y), 1)), y, splits)
    score(DUMMY, dummy)
    for set_name, groups_of_set in settings.feature_sets.items():
        X, names, dropped = design(sub, feature_columns(sub, groups_of_set, settings.statistics), base["scope"] ==
                                   POOLED)
        if X.shape[1] == 0:
            rows.scores.append({**base, "feature_set": set_name, "model": model_name, "status": NOT_ASSESSED,
                                "reason": "no finite feature of this set"})
            continue
        importance = base["scope"] == POOLED and set_name == settings.importance_set
        pred, _, imp = cross_validated(make_model(task.kind, settings), X, y, splits,
                                       scorer(task.metric) if importance else None, settings.importance_repeats,
                                       settings.seed)
        score(set_name, pred)
        if imp is not None:
            rows.importance += _importance_rows(task, base["scope"], set_name, model_name, names, imp,
                                                settings.importance_top)
        for key, model in ((set_name, model_name), (DUMMY, DUMMY)):
            low, high = interval(draws[key], settings.confidence)
            rows.scores.append({**base, "feature_set": set_name, "model": model, "value": point[key], "low": low,
                                "high": high, "n_features": len(names), "dropped_features": " ".join(dropped),
                                "status": "ok", "reason": ""})
        rows.comparisons.append(_comparison(base, set_name, DUMMY, draws, point, task.metric, settings.confidence))
        if log:
            log.info("%s, %s, %s: %s %.3f [%.3f, %.3f] (dummy %.3f)", task.name, base["scope"], set_name,
                     task.metric, point[set_name], *interval(draws[set_name], settings.confidence), point[DUMMY])
    for a, b in settings.comparisons:
        if a in draws and b in draws:
            rows.comparisons.append(_comparison(base, a, b, draws, point, task.metric, settings.confidence))
    speed = sub[SPEED_COLUMN].to_numpy() if SPEED_COLUMN in sub else np.nan
    for key, pred in predictions.items():
        rows.predictions.append(pd.DataFrame({
            "task": task.name, "scope": base["scope"], "feature_set": "" if key == DUMMY else key,
            "model": DUMMY if key == DUMMY else model_name, "id": sub.index.to_numpy(), "group": groups,
            SPEED_COLUMN: speed, "true": y, "predicted": pred, "fold": fold}))


def _model_name(task: Task, settings: MonitoringSettings) -> str:
    return settings.regression if task.kind == "regression" else settings.classification


def _pairs(settings: MonitoringSettings) -> list[tuple[str, str]]:
    return [(s, DUMMY) for s in settings.feature_sets] + list(settings.comparisons)


def _comparison(base: dict, a: str, b: str, draws: dict, point: dict, metric: str, confidence: float) -> dict:
    """The gain of ``a`` over ``b`` (set names or DUMMY), its paired interval and the share of resamples > 0."""
    paired = gain(metric, draws[a], draws[b])
    low, high = interval(paired, confidence)
    return {**base, "a": a, "b": b, "value_a": point[a], "value_b": point[b],
            "gain": float(gain(metric, np.array(point[a]), np.array(point[b]))), "low": low, "high": high,
            "share_positive": float(np.mean(paired > 0)), "status": "ok", "reason": ""}


def _importance_rows(task: Task, scope: str, set_name: str, model: str, names: list[str], importances: np.ndarray,
                     top: int) -> list[dict]:
    mean, std = importances.mean(axis=1), importances.std(axis=1)
    order = np.argsort(-mean, kind="stable")[:top]
    return [{"task": task.name, "scope": scope, "feature_set": set_name, "model": model, "rank": r + 1,
             "feature": names[i], "importance_mean": float(mean[i]), "importance_std": float(std[i])}
            for r, i in enumerate(order)]
