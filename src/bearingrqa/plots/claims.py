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


def damping_laws_figure(table: pd.DataFrame, summary: dict[str, Any], default: dict[str, float] | None = None):
    """Left: claims holding (colour and number) over c0 × k_ric (first load and waviness factor of the grid; the
    others share the colour scale in the table), star = the config's law, circle = the best law. Right: the best
    law's count against the max-over-laws null band."""
    t = table[(table["force_y_N"] == table["force_y_N"].iloc[0])
              & (table["waviness_scale"] == table["waviness_scale"].iloc[0])]
    c0 = np.unique(t["c0_Ns_per_m"].to_numpy(float))
    kr = np.unique(t["k_ric"].to_numpy(float))
    grid = np.full((kr.size, c0.size), np.nan)
    for _, row in t.iterrows():
        grid[np.searchsorted(kr, row["k_ric"]), np.searchsorted(c0, row["c0_Ns_per_m"])] = row["claims_holding"]
    n = len(summary["claims"])
    fig, (ax, bx) = new_figure(1, 2, figsize=(10.5, 4.2), gridspec_kw={"width_ratios": [2.2, 1.0]})
    im = ax.imshow(grid, origin="lower", aspect="auto", vmin=0, vmax=n, cmap="viridis")
    for j in range(kr.size):
        for i in range(c0.size):
            if np.isfinite(grid[j, i]):
                ax.text(i, j, f"{grid[j, i]:.0f}", ha="center", va="center", color="w" if grid[j, i] < n / 2 else "k")
    ax.set_xticks(range(c0.size), [f"{v:g}" for v in c0])
    ax.set_yticks(range(kr.size), [f"{v:g}" for v in kr])
    ax.set_xlabel("damping c0 (N·s/m)")
    ax.set_ylabel("clearance slope k_ric (1)")
    best = summary["best_law"]
    if best["c0_Ns_per_m"] in c0 and best["k_ric"] in kr:
        ax.plot(np.searchsorted(c0, best["c0_Ns_per_m"]), np.searchsorted(kr, best["k_ric"]), "o", mfc="none",
                mec="r", ms=26, mew=2, label="best law")
    if default and default.get("c0_Ns_per_m") in c0 and default.get("k_ric") in kr:
        ax.plot(np.searchsorted(c0, default["c0_Ns_per_m"]), np.searchsorted(kr, default["k_ric"]), "*", color="r",
                ms=12, label="the model's law")
    ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(im, ax=ax, label=f"claims holding (of {n})")
    bx.bar([0], [summary["best_holding"]], color="C0", width=0.5, label="best law")
    bx.errorbar([0], [summary["null_best_mean"]],
                yerr=[[summary["null_best_mean"] - summary["null_best_low"]],
                      [summary["null_best_high"] - summary["null_best_mean"]]],
                fmt="s", color="k", capsize=6, label="chance: best of the laws (95 % band)")
    bx.set_xticks([0], [f"{summary['laws']} laws"])
    bx.set_ylim(0, n)
    bx.set_ylabel("claims holding")
    bx.legend(loc="upper right", fontsize=8)
    bx.set_title(f"p = {summary['p_best']:.3g}", fontsize=9)
    figure_title(fig, "Model-class claims of the study across damping laws (issue 22)")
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
