"""Clearance monitoring (SPEC §14, thesis §8): can the clearance of a bearing the models never saw be told from
its vibration, by the RQA quantifiers, by the classical indicators, by both?

From the per-recording feature table (:func:`bearingrqa.monitoring.feature_table`), for each task — regression of a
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

import numpy as np
import pandas as pd

from bearingrqa.monitoring.cross_validation import (
    cross_validated,
    gain,
    group_bootstrap,
    group_splits,
    interval,
    make_dummy,
    make_model,
    metric_draws,
    scorer,
)
from bearingrqa.monitoring.tasks import (
    DUMMY,
    NOT_ASSESSED,
    POOLED,
    SPEED_COLUMN,
    MonitoringSettings,
    Task,
    design,
    feature_columns,
    scopes,
    task_target,
)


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
