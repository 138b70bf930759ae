"""Figures of the claims ledger: the claims at a glance (issue 28: every claim's margin to its bound with its null
band, coloured by verdict, fragile ones marked) and how many of the model-class claims hold at each damping law of
the scan (issue 22). Save with :func:`bearingrqa.plots.style.save_figure`."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.claims import VERDICT_COLOURS, margin_of
from bearingrqa.plots.style import figure_title, new_figure

GLANCE_LIMIT = 3.0  # relative margins beyond ± this are drawn at the edge, with an arrow


def normalised(value: float, bound: float, relation: str, tolerance: float = np.nan) -> float:
    """A value of a claim's statistic as its relative margin to the bound (positive on the passing side)."""
    return margin_of(value, bound, relation, tolerance)[1]


def claims_glance_figure(records: dict[str, dict[str, Any]], alpha: float = 0.05):
    """Every claim with a bound: its relative margin (statistic − bound over |bound|, positive = the criterion
    holds), the 95 % band of its null on the same scale (grey), coloured by verdict; a hollow marker is a fragile
    verdict. Claims without a single bound are listed on the right with their verdict."""
    rows = [r for r in records.values() if r.get("relation") and np.isfinite(_num(r.get("margin_rel")))]
    others = [r for r in records.values() if r not in rows]
    fig, ax = new_figure(1, 1, figsize=(9.0, 0.22 * max(len(rows), 12) + 1.6))
    for y, r in enumerate(reversed(rows)):
        lo = normalised(_num(r.get("null_low")), _num(r["bound"]), r["relation"], _num(r.get("tolerance")))
        hi = normalised(_num(r.get("null_high")), _num(r["bound"]), r["relation"], _num(r.get("tolerance")))
        if np.isfinite(lo) and np.isfinite(hi):
            a, b = np.clip(sorted((lo, hi)), -GLANCE_LIMIT, GLANCE_LIMIT)
            ax.plot([a, b], [y, y], color="0.75", lw=5, solid_capstyle="butt", zorder=1)
        x = float(np.clip(_num(r["margin_rel"]), -GLANCE_LIMIT, GLANCE_LIMIT))
        colour = VERDICT_COLOURS.get(r["verdict"], "k")
        fragile = r.get("robustness") == "fragile"
        marker = ">" if x >= GLANCE_LIMIT else "<" if x <= -GLANCE_LIMIT else "o"
        ax.plot(x, y, marker, ms=7, mec=colour, mfc="white" if fragile else colour, mew=1.6, zorder=3)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(range(len(rows)), [r["id"] for r in reversed(rows)], fontsize=7)
    ax.set_xlim(-GLANCE_LIMIT - 0.2, GLANCE_LIMIT + 0.2)
    ax.set_xlabel("margin to the bound, relative to |bound| (> 0: the criterion holds); grey: the null's 95 % band")
    for verdict, colour in VERDICT_COLOURS.items():
        ax.plot([], [], "o", color=colour, label=verdict)
    ax.plot([], [], "o", mfc="white", mec="k", label="fragile (flips on a halved or doubled tolerance)")
    ax.legend(loc="lower right", fontsize=6.5, framealpha=0.9)
    if others:
        text = "\n".join(f"{r['id']}: {r['verdict']}" for r in others)
        ax.text(1.02, 1.0, "no single bound:\n" + text, transform=ax.transAxes, va="top", fontsize=6)
    figure_title(fig, f"The study's claims at a glance (α = {alpha:g})")
    return fig


def _num(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return np.nan


def family_counts_figure(table: pd.DataFrame, summary: dict[str, Any]):
    """The model family: claims holding at every point, by reading (default points as stars, the best circled),
    against the max-over-design null's 95 % band of the best count (grey) and its mean (dashed)."""
    n = len(summary["claims"])
    fig, ax = new_figure(figsize=(9.0, 3.6))
    ax.axhspan(summary["null_best_low"], summary["null_best_high"], color="0.85", zorder=0,
               label=f"chance: best of {summary['points']} points (95 % band)")
    ax.axhline(summary["null_best_mean"], color="0.4", ls="--", lw=1)
    for k, (reading, rows) in enumerate(table.groupby("reading", sort=False)):
        x = rows.index.to_numpy()
        design = rows["trajectory"].to_numpy() >= 0
        ax.scatter(x[design], rows["claims_holding"].to_numpy()[design], s=16, color=f"C{k}", label=reading)
        ax.scatter(x[~design], rows["claims_holding"].to_numpy()[~design], s=90, marker="*", color=f"C{k}",
                   edgecolor="k", zorder=3)
    best = summary["best_point"]
    ax.plot([best], [summary["best_holding"]], "o", mfc="none", mec="r", ms=14, mew=2, label="best point")
    ax.set_xlabel("design point (★: a reading's default point)")
    ax.set_ylabel(f"model claims holding (of {n})")
    ax.set_ylim(0, n)
    ax.legend(loc="upper left", fontsize=7, ncol=3)
    ax.set_title(f"best {summary['best_holding']} vs chance {summary['null_best_mean']:.1f} "
                 f"(p = {summary['p_best']:.3g})", fontsize=9)
    figure_title(fig, "The model family: the study's model claims at every plausible reading (issue 29)")
    return fig


def morris_figure(indices: pd.DataFrame, reading: str = "spec", columns: int = 6):
    """Morris μ*–σ of each claim's relative margin (one panel per claim, one point per input) in one reading; the
    count of claims holding in the first panel."""
    sel = indices[(indices["reading"] == reading) & indices["mu_star"].notna()]
    targets = list(dict.fromkeys(sel["target"]))
    if not targets:
        fig, ax = new_figure(figsize=(6.0, 2.0))
        ax.text(0.5, 0.5, f"no Morris indices in the reading {reading} (r = 0 or margins undefined)",
                ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        return fig
    targets = sorted(targets, key=lambda t: t != "claims holding")
    rows = -(-len(targets) // columns)
    fig, axes = new_figure(rows, columns, figsize=(2.1 * columns, 1.9 * rows), squeeze=False)
    inputs = list(dict.fromkeys(indices["input"]))
    for ax, target in zip(axes.ravel(), targets, strict=False):
        t = sel[sel["target"] == target]
        for i, name in enumerate(inputs):
            r = t[t["input"] == name]
            if len(r):
                ax.scatter(r["mu_star"], r["sigma"].fillna(0.0), s=18, color=f"C{i % 10}",
                           label=name if target == targets[0] else None)
        ax.set_title(target, fontsize=8)
        ax.tick_params(labelsize=6)
    for ax in axes.ravel()[len(targets):]:
        ax.set_axis_off()
    fig.legend(loc="lower center", ncol=len(inputs), fontsize=7)
    fig.supxlabel("μ* (mean |elementary effect| of the margin)", fontsize=8)
    fig.supylabel("σ", fontsize=8)
    figure_title(fig, f"Which input decides each model claim: Morris μ*–σ of its margin (reading {reading})")
    return fig


def claim_evidence_figure(rec: dict[str, Any]):
    """One claim's own evidence: left, every slice it judges (each curve's, speed's or case's statistic, in the
    order of its array), green where the per-slice criterion holds, with the criterion's range or bound; right, the
    statistic the verdict reads against its bound, with the null's 95 % band. A claim without slices shows its
    statistic alone."""
    slices = (rec.get("extra") or {}).get("slices") or {}
    values = np.array([np.nan if v is None else v for v in slices.get("values", [])], dtype=float)
    held = np.array(slices.get("held", [False] * values.size), dtype=bool)
    fig, (ax, bx) = new_figure(1, 2, figsize=(8.0, 2.8), gridspec_kw={"width_ratios": [2.4, 1.0]})
    if values.size:
        x = np.arange(values.size)
        finite = np.isfinite(values)
        shown = np.where(np.isinf(values), np.nan, values)
        ax.scatter(x[finite & held], shown[finite & held], s=14, color=VERDICT_COLOURS["reproduced"],
                   label="slice meets its criterion")
        ax.scatter(x[finite & ~held], shown[finite & ~held], s=14, color=VERDICT_COLOURS["not reproduced"],
                   label="slice does not")
        band = slices.get("band")
        if band and len(band) == 2:
            lo, hi = (np.nan if b is None else b for b in band)
            ax.axhspan(lo if np.isfinite(lo) else np.nanmin(shown), hi if np.isfinite(hi) else np.nanmax(shown),
                       color="0.85", zorder=0, label="criterion per slice")
        elif slices.get("line") is not None:
            ax.axhline(slices["line"], color="k", lw=0.8, ls="--", label="criterion per slice")
        ax.set_xlabel(f"slice ({slices.get('what') or 'in the order of the claim’s array'})")
        ax.set_ylabel("per-slice statistic")
        ax.legend(fontsize=6.5, loc="best")
    else:
        ax.text(0.5, 0.5, "one statistic: no slices", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
    stat, bound = _num(rec.get("statistic_value")), _num(rec.get("bound"))
    lo, hi = _num(rec.get("null_low")), _num(rec.get("null_high"))
    if np.isfinite(lo) and np.isfinite(hi):
        bx.plot([0, 0], [lo, hi], color="0.6", lw=8, solid_capstyle="butt", label="null 95 % band")
    if np.isfinite(stat):
        bx.plot(0, stat, "o", ms=8, color=VERDICT_COLOURS.get(rec.get("verdict"), "k"), label="statistic")
    if np.isfinite(bound):
        bx.axhline(bound, color="k", lw=1.0, ls="--", label=f"bound ({rec.get('relation', '')} {bound:.3g})")
    bx.set_xticks([])
    bx.set_title(str(rec.get("verdict", "")), fontsize=8)
    bx.legend(fontsize=6.5, loc="best")
    figure_title(fig, f"{rec.get('id', '')}: {rec.get('claim', '')}"[:110])
    return fig
