"""The specification curve (issue 24; Simonsohn, Simmons & Nelson 2020, Figs 2–3): the specifications sorted by their
headline sensitivity with bootstrap intervals, their permutation null band beneath, the study's value and the 95 %
band of the max-over-specifications null; under it the choices as a dot matrix (one row per value of every choice
the grid varies, a dot where the specification takes it). Save with :func:`bearingrqa.plots.style.save_figure`."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.plots.style import figure_title, new_figure
from bearingrqa.robustness import SPEC_CHOICES

CHOICE_LABELS = {"threshold": "threshold", "rate": "rate RR", "embedding": "embedding", "norm": "norm",
                 "fit": "fit", "basis": "clearance", "aggregation": "windows"}
VALUE_LABELS = {"estimated": "estimated τ, m", "study": "the study's τ, m", "estimated_tau_m3": "estimated τ, study m",
                "rate": "fixed rate", "epsilon": "fixed ε × σ", "max": "maximum", "euclidean": "Euclidean"}


def _value_text(choice: str, value: Any) -> str:
    if choice == "rate":
        return f"{float(value):g}"
    return VALUE_LABELS.get(str(value), str(value))


def choice_rows(table: pd.DataFrame) -> list[tuple[str, Any]]:
    """The (choice, value) rows of the dot matrix: every value of each choice that takes more than one (the rate of
    the fixed-rate specifications only), in grid order."""
    rows = []
    for choice in SPEC_CHOICES:
        values = [v for v in dict.fromkeys(table[choice]) if not (isinstance(v, float) and np.isnan(v))]
        if len(values) > 1:
            rows += [(choice, v) for v in values]
    return rows


def specification_curve_figure(table: pd.DataFrame, summary: dict[str, Any], title: str | None = None):
    """The curve of :func:`bearingrqa.robustness.specification_curve`'s table (one row per specification) and
    summary. Filled markers: beyond chance (p < α); open: within chance. Grey band: each specification's 95 %
    permutation band (its mean as a line); dotted: the 95 % band of the best of k on permuted data."""
    t = table.sort_values("headline_pct", kind="stable").reset_index()
    k = len(t)
    rows = choice_rows(t)
    fig, (ax, mx) = new_figure(2, 1, figsize=(max(7.0, min(16.0, 3.0 + 0.09 * k)), 4.0 + 0.22 * max(len(rows), 2)),
                               sharex=True, gridspec_kw={"height_ratios": [3.0, max(1.0, 0.22 * len(rows))]})
    xs = np.arange(k)
    ax.fill_between(xs, t["null_low_pct"], t["null_high_pct"], step="mid", color="0.8", alpha=0.8, lw=0,
                    label="permutation null, 95 % band")
    ax.step(xs, t["null_mean_pct"], where="mid", color="0.45", lw=1.0, label="null mean")
    beyond = t["beyond_chance"].astype(bool).to_numpy()
    err = np.vstack([t["headline_pct"] - t["ci_low"], t["ci_high"] - t["headline_pct"]])
    err = np.where(np.isfinite(err), np.maximum(err, 0.0), 0.0)
    ax.errorbar(xs, t["headline_pct"], yerr=err, fmt="none", ecolor="tab:blue", alpha=0.5, lw=0.8,
                label="bootstrap 95 % interval")
    size = 30 if k <= 60 else 12
    ax.scatter(xs[beyond], t["headline_pct"][beyond], s=size, color="tab:blue", zorder=3,
               label=f"beyond chance (p < {summary.get('alpha', 0.05):g})")
    ax.scatter(xs[~beyond], t["headline_pct"][~beyond], s=size, facecolor="white", edgecolor="tab:blue", zorder=3,
               label="within chance")
    study = summary.get("study_pct")
    if study is not None:
        ax.axhline(study, color="tab:red", ls="--", lw=1.0, label=f"study {study:.1f} %")
    if summary.get("status") == "ok":
        ax.axhspan(summary["best_null_low_pct"], summary["best_null_high_pct"], fill=False, ls=":", ec="k", lw=1.0,
                   label=f"best of {summary['assessed']} on permuted data, 95 % band")
        ax.set_title(f"share beyond chance {100 * summary['share_beyond_chance']:.0f} % "
                     f"(chance {100 * summary['share_null_mean']:.0f} %); best {summary['best_pct']:.1f} %, "
                     f"max-null p = {summary['p_best']:.3g}", fontsize=9)
    ax.set_ylabel("headline sensitivity (%)")
    ax.set_ylim(0, 100)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    for j, (choice, value) in enumerate(rows):
        on = (t[choice] == value).to_numpy()
        mx.scatter(xs[on], np.full(on.sum(), j), s=size * 0.6, color="k", marker="o")
    mx.set_yticks(range(len(rows)))
    mx.set_yticklabels([f"{CHOICE_LABELS[c]}: {_value_text(c, v)}" for c, v in rows], fontsize=7)
    mx.set_ylim(len(rows) - 0.5, -0.5)
    mx.set_xlim(-0.7, k - 0.3)
    mx.set_xlabel("specification, sorted by headline")
    for j in range(1, len(rows)):
        if rows[j][0] != rows[j - 1][0]:
            mx.axhline(j - 0.5, color="0.85", lw=0.6)
    fixed = [f"{CHOICE_LABELS[c]} {_value_text(c, t[c].dropna().iloc[0])}" for c in SPEC_CHOICES
             if t[c].dropna().nunique() == 1]
    figure_title(fig, title or ("Specification curve of the headline sensitivity"
                                + (f"\nfixed: {', '.join(fixed)}" if fixed else "")))
    return fig
