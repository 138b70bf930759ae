"""Figures of the clearance-monitoring stage (SPEC §14): out-of-fold predictions against the truth, confusion
matrices, the permutation-importance ranking and the amplitude the RQA cannot see (raw against conditioned RMS).
Each takes the stage's tables (:func:`bearingrqa.monitoring.assess`, :func:`bearingrqa.monitoring.feature_table`); a
task that was not assessed gives a figure that says why."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.patches import Patch

from bearingrqa.monitoring import DUMMY, POOLED
from bearingrqa.plots.style import figure_title, new_figure, speed_colours

GROUP_COLOURS = {"rqa": "tab:purple", "raw": "tab:orange", "cond": "tab:blue", "speed": "0.5"}


def _model_rows(frame: pd.DataFrame, task: str, scope: str) -> pd.DataFrame:
    return frame[(frame["task"] == task) & (frame["scope"] == scope) & (frame["model"] != DUMMY)]


def not_assessed_figure(title: str, reason: str):
    """A figure that states why there is nothing to draw."""
    fig, ax = new_figure(figsize=(7.0, 2.5))
    ax.axis("off")
    ax.text(0.5, 0.5, f"not assessed: {reason}", ha="center", va="center", wrap=True)
    figure_title(fig, title)
    return fig


def _score_label(scores: pd.DataFrame, task: str, scope: str, feature_set: str) -> str:
    rows = scores[(scores["task"] == task) & (scores["scope"] == scope) & (scores["feature_set"] == feature_set)]
    model, dummy = rows[rows["model"] != DUMMY], rows[rows["model"] == DUMMY]
    if model.empty or model["status"].iloc[0] != "ok":
        return f"{feature_set}: not assessed"
    m, d = model.iloc[0], dummy.iloc[0]
    name = "MAE" if m["metric"] == "MAE" else "bal. acc."
    return (f"{feature_set} ({m['model']}): {name} {m['value']:.3g} [{m['low']:.3g}, {m['high']:.3g}]\n"
            f"dummy {d['value']:.3g} [{d['low']:.3g}, {d['high']:.3g}]")


def predicted_vs_true_figure(predictions: pd.DataFrame, scores: pd.DataFrame, feature_sets: list[str],
                             task: str = "regression", scope: str = POOLED, target: str = "target",
                             unit: str = "µm", reason: str = ""):
    """Out-of-fold prediction against the truth, one panel per feature set, coloured by speed; the identity line
    and the metric with its interval (and the dummy's) in each title."""
    rows = _model_rows(predictions, task, scope)
    title = f"Clearance of unseen bearings: {task}, {scope}, leave one group out"
    if rows.empty:
        return not_assessed_figure(title, reason or "no predictions")
    fig, axes = new_figure(1, len(feature_sets), figsize=(3.6 * len(feature_sets), 3.8), sharex=True, sharey=True,
                           squeeze=False)
    colours = speed_colours(rows["speed_hz"].dropna().unique()) if rows["speed_hz"].notna().any() else {}
    truth = rows["true"].astype(float)
    span = [float(truth.min()), float(truth.max())]
    for ax, feature_set in zip(axes[0], feature_sets, strict=True):
        one = rows[rows["feature_set"] == feature_set]
        ax.plot(span, span, color="0.6", lw=1, ls="--", label="predicted = true")
        for speed, part in one.groupby("speed_hz") if colours else [(None, one)]:
            ax.scatter(part["true"].astype(float), part["predicted"].astype(float), s=9, alpha=0.7,
                       color=colours.get(speed, "k"), label=None if speed is None else f"{speed:g} Hz")
        ax.set_title(_score_label(scores, task, scope, feature_set), fontsize=7)
        ax.set_xlabel(f"true {target} ({unit})")
    axes[0][0].set_ylabel(f"predicted, out of fold ({unit})")
    axes[0][-1].legend(fontsize=6, loc="upper left")
    figure_title(fig, title)
    return fig


def confusion_figure(predictions: pd.DataFrame, scores: pd.DataFrame, feature_sets: list[str],
                     task: str = "level", scope: str = POOLED, reason: str = ""):
    """Confusion matrices of the out-of-fold classes, one per feature set: counts, shaded by the share of each
    true class (its recall on the diagonal)."""
    from sklearn.metrics import confusion_matrix

    rows = _model_rows(predictions, task, scope)
    title = f"Classes of unseen bearings: {task}, {scope}, leave one group out"
    if rows.empty:
        return not_assessed_figure(title, reason or "no predictions")
    labels = _sorted_labels(rows["true"])
    fig, axes = new_figure(1, len(feature_sets), figsize=(3.6 * len(feature_sets), 4.3), squeeze=False)
    for ax, feature_set in zip(axes[0], feature_sets, strict=True):
        one = rows[rows["feature_set"] == feature_set]
        counts = confusion_matrix(_labels(one["true"]), _labels(one["predicted"]), labels=labels)
        share = counts / np.maximum(counts.sum(axis=1, keepdims=True), 1)
        ax.imshow(share, cmap="Blues", vmin=0, vmax=1)
        for (i, j), n in np.ndenumerate(counts):
            ax.text(j, i, str(n), ha="center", va="center", fontsize=7, color="white" if share[i, j] > 0.6 else "k")
        ax.set_xticks(range(len(labels)), labels, rotation=45, fontsize=7)
        ax.set_yticks(range(len(labels)), labels, fontsize=7)
        ax.set_xlabel("predicted")
        ax.grid(False)
        ax.set_title(_score_label(scores, task, scope, feature_set), fontsize=7)
    axes[0][0].set_ylabel("true")
    figure_title(fig, title)
    return fig


def _labels(values: pd.Series) -> pd.Series:
    """Class labels as text: numbers without trailing zeros (8.0 → 8), anything else as it is."""
    as_number = pd.to_numeric(values, errors="coerce")
    if as_number.notna().all():
        return as_number.map(lambda v: f"{v:g}")
    return values.astype(str)


def _sorted_labels(values: pd.Series) -> list[str]:
    """The classes in order: numerically where they are numbers, else alphabetically."""
    as_number = pd.to_numeric(pd.Series(pd.unique(values)), errors="coerce")
    if as_number.notna().all():
        return [f"{v:g}" for v in np.sort(as_number.to_numpy())]
    return sorted(pd.unique(values.astype(str)))


def importance_figure(importance: pd.DataFrame, reason: str = ""):
    """Permutation importance of the strongest features, one panel per task: mean drop of the score (MAE in the
    target's unit, balanced accuracy) when the feature is shuffled on the held-out group, ± std over groups and
    repeats; bars coloured by feature group."""
    title = "Permutation importance on held-out groups (pooled)"
    if importance.empty:
        return not_assessed_figure(title, reason or "no importance computed")
    tasks = list(dict.fromkeys(importance["task"]))
    top = int(importance.groupby("task").size().max())
    fig, axes = new_figure(1, len(tasks), figsize=(4.4 * len(tasks), 0.9 + 0.24 * top), squeeze=False)
    for ax, task in zip(axes[0], tasks, strict=True):
        one = importance[importance["task"] == task].sort_values("rank", ascending=False)
        colours = [GROUP_COLOURS.get(str(f).split("_")[0], GROUP_COLOURS["speed"]) for f in one["feature"]]
        ax.barh(range(len(one)), one["importance_mean"], xerr=one["importance_std"], color=colours, ecolor="0.4",
                capsize=2)
        ax.set_yticks(range(len(one)), one["feature"], fontsize=6)
        unit = "MAE increase" if task == "regression" else "balanced-accuracy drop"
        ax.set_xlabel(unit)
        ax.set_title(f"{task} ({one['feature_set'].iloc[0]}, {one['model'].iloc[0]})")
    handles = [Patch(color=c, label=g) for g, c in GROUP_COLOURS.items()]
    axes[0][-1].legend(handles=handles, fontsize=6, loc="lower right")
    figure_title(fig, title)
    return fig


def amplitude_figure(features: pd.DataFrame, target: str, quantifier: str = "rqa_DET_mean", unit: str = "µm"):
    """What the z-score hides: the raw RMS (m/s²) against the target, beside the conditioned RMS (≈ the share of
    the recording's variance below the low-pass, whatever the amplitude) and an RQA quantifier, by speed."""
    columns = [("raw_rms_mean", "raw RMS (m/s²)"), ("cond_rms_mean", "conditioned RMS (z-scored units)"),
               (quantifier, f"{quantifier.removesuffix('_mean').removeprefix('rqa_')} (window mean)")]
    columns = [(c, label) for c, label in columns if c in features.columns]
    title = "Amplitude the RQA cannot see: raw against conditioned signal"
    if target not in features.columns or not columns:
        return not_assessed_figure(title, f"no column {target!r} or no features")
    x = pd.to_numeric(features[target], errors="coerce")
    fig, axes = new_figure(1, len(columns), figsize=(3.6 * len(columns), 3.4), squeeze=False)
    speeds = features["speed_hz"].unique() if "speed_hz" in features else [None]
    colours = speed_colours(speeds) if speeds[0] is not None else {None: "k"}
    for ax, (column, label) in zip(axes[0], columns, strict=True):
        for speed in speeds:
            mask = features["speed_hz"] == speed if speed is not None else np.ones(len(features), bool)
            ax.scatter(x[mask], features.loc[mask, column], s=9, alpha=0.7, color=colours[speed],
                       label=None if speed is None else f"{speed:g} Hz")
        ax.set_xlabel(f"{target} ({unit})")
        ax.set_ylabel(label)
    axes[0][0].set_yscale("log")
    axes[0][-1].legend(fontsize=6)
    figure_title(fig, title)
    return fig
