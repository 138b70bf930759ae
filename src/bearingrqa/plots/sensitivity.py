"""Figures 7.39–7.43: one experiment quantifier's window means ± std over RIC for one bearing and speed, with
the quadratic fits of the sensitivity analysis (SPEC §11–§12). As in the study, red is fit (b) (the middle
clearances) and blue fit (a) (all clearances); the normal class is shaded. Two panels: x = mounted and
x = operating clearance. Drawn in the workflow style of :mod:`bearingrqa.plots.style`; save with
:func:`bearingrqa.plots.style.save_figure`."""

from __future__ import annotations

import numpy as np
import xarray as xr

from bearingrqa.plots.style import MEASUREMENT_SHADE, QUANTIFIER_LABELS, figure_title, new_figure, quantifier_label
from bearingrqa.sensitivity import BASES

STUDY_SPEED_HZ = 10.0
FIT_COLOURS = ("tab:red", "tab:blue")  # fit (b) = headline, fit (a)
BASIS_LABELS = {"mounted": "mounted RIC", "operating": "operating RIC (mounted − ΔRIC)"}


def figure_case(result: xr.Dataset) -> tuple[str, float]:
    """The study's case (Bearing 1, 10 Hz) or its nearest: the first bearing and the speed closest to 10 Hz."""
    speeds = result["speed"].values.astype(float)
    speed = float(speeds[np.argmin(np.abs(speeds - STUDY_SPEED_HZ))])
    return str(result["bearing"].values[0]), speed


def quantifier_fit_figure(result: xr.Dataset, quantifier: str, bearing: str | None = None,
                          speed_hz: float | None = None, figure_number: str | None = None):
    """Means ± std over windows at each clearance, the two quadratic fits and their vertices (µm in the
    legend, ``hit`` if the fit counts), one panel per clearance basis. ``result``: :func:`sensitivity.analyse`."""
    default_bearing, default_speed = figure_case(result)
    bearing = default_bearing if bearing is None else bearing
    speed_hz = default_speed if speed_hz is None else float(speed_hz)
    sel = result.sel(bearing=bearing, speed=speed_hz, quantifier=quantifier)
    low, high = (float(v) for v in str(result.attrs["normal_range_um"]).split())
    fits = [str(f) for f in result["fit"].values]
    nominal = result["ric"].values.astype(float)
    fig, axes = new_figure(1, len(BASES), figsize=(11.0, 4.4), sharey=True)
    for ax, basis in zip(np.atleast_1d(axes), BASES, strict=True):
        x = sel["x_um"].sel(basis=basis).values
        mean = sel["mean"].values
        std = sel["std"].values
        ax.axvspan(low, high, lw=0, **MEASUREMENT_SHADE,
                   label=f"{result.attrs['normal_class']} {low:g}–{high:g} µm")
        ax.errorbar(x, mean, yerr=np.nan_to_num(std), fmt="o", color="k", ms=4, capsize=3, lw=1,
                    label="mean ± std over windows")
        finite_x = x[np.isfinite(x)]
        span = np.array([low, high]) if finite_x.size == 0 else np.array([finite_x.min(), finite_x.max()])
        grid = np.linspace(span[0] - 2.0, span[1] + 2.0, 200)
        styles = list(zip(fits, FIT_COLOURS, ("--", "-"), strict=False))[::-1]  # fit (a) first, (b) on top
        for fit, colour, ls in styles:
            one = sel.sel(fit=fit, basis=basis)
            coef = one["coef"].values
            if not np.all(np.isfinite(coef)):
                continue
            positions = result.attrs[f"fit_{fit}_nominal_clearances_um"].split()
            kind = "fit (b)" if fit == result.attrs["headline_fit"] else "fit (a)"
            v = float(one["vertex_um"])
            hit = bool(one["hit"] == 1)
            ax.plot(grid, coef[0] + coef[1] * grid + coef[2] * grid**2, color=colour, lw=1.5, ls=ls,
                    label=f"{kind}: {len(positions)} clearances, vertex {v:.1f} µm"
                    + (" (hit)" if hit else " (opens downward)" if coef[2] < 0 else ""))
            if np.isfinite(v) and grid[0] <= v <= grid[-1]:
                ax.plot([v], [coef[0] + coef[1] * v + coef[2] * v**2], marker="v" if coef[2] > 0 else "^",
                        color=colour, ms=8, ls="none")
        ax.set_xlabel(f"{BASIS_LABELS[basis]} (µm)")
        ax.set_title(f"x = {BASIS_LABELS[basis]}")
        ax.legend(loc="best", fontsize=7)
        for r, xi, yi in zip(nominal, x, mean, strict=True):
            if np.isfinite(xi) and np.isfinite(yi):
                ax.annotate(f"{r:g}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=6,
                            color="0.4")
    np.atleast_1d(axes)[0].set_ylabel(quantifier_label(quantifier))
    source = result.attrs.get("data_source", "unknown data source")
    name = QUANTIFIER_LABELS.get(quantifier, (quantifier,))[0]
    title = f"{name}, bearing {bearing}, f_s = {speed_hz:g} Hz ({source})"
    status = result.attrs.get("status", "ok")
    if status != "ok":
        title += f"\n{status}"
    figure_title(fig, title, figure_number)
    return fig
