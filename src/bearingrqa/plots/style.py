"""One look for every figure of the workflow: Matplotlib Agg backend, sizes, fonts, grid, colours and the
quantifier labels with their units. Figures are saved at 150 dpi as PNG and, for the thesis-style figures,
as PDF too (:func:`save_figure`)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bearingrqa.plots.pdf_fonts import fonts_without_layout_tables  # noqa: E402

DPI = 150
RC = {
    "figure.dpi": 100,
    "savefig.dpi": DPI,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.0,
    "figure.titlesize": 10,
    "pdf.fonttype": 42,  # TrueType in PDFs (editable text)
}
RING_COLOURS = {"inner": "tab:red", "outer": "tab:blue"}  # as the study's Fig 7.16 (IR red, OR blue)
MEASUREMENT_SHADE = {"color": "tab:green", "alpha": 0.12}  # the study's "green transparent blocks"

# Quantifier -> (axis label, unit). Units "samples" are multiples of the sampling interval of the analysis rate.
QUANTIFIER_LABELS = {
    "RR": ("recurrence rate RR", "1"),
    "DET": ("determinism DET", "1"),
    "L": ("mean diagonal line length L", "samples"),
    "L_max": ("longest diagonal line L_max", "samples"),
    "ENTR": ("normalised diagonal line entropy ENTR", "1"),
    "LAM": ("laminarity LAM", "1"),
    "TT": ("trapping time TT", "samples"),
    "V_max": ("longest vertical line V_max", "samples"),
    "T1": ("recurrence time of the 1st type T1", "samples"),
    "T2": ("recurrence time of the 2nd type T2", "samples"),
    "RPDE": ("recurrence period density entropy RPDE", "1"),
    "CLS": ("clustering coefficient CLS", "1"),
    "TRANS": ("transitivity TRANS", "1"),
    "epsilon": ("threshold ε", "z-scored units"),
}


def apply_style() -> None:
    """Set the workflow's rcParams (idempotent)."""
    plt.rcParams.update(RC)


def quantifier_label(name: str) -> str:
    """'determinism DET (1)' — the axis label of a quantifier with its unit."""
    label, unit = QUANTIFIER_LABELS.get(name, (name, "1"))
    return f"{label} ({unit})"


def speed_colours(speeds: Sequence[float]) -> dict[float, tuple]:
    """One colour per shaft speed, ordered slow (dark) to fast (bright), stable for a given speed list."""
    speeds = sorted(float(s) for s in speeds)
    cmap = plt.get_cmap("viridis")
    n = max(len(speeds) - 1, 1)
    return {s: cmap(0.9 * k / n) for k, s in enumerate(speeds)}


def new_figure(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] = (7.0, 4.2), **kw):
    """``plt.subplots`` under the workflow style with constrained layout."""
    apply_style()
    kw.setdefault("constrained_layout", True)
    return plt.subplots(nrows, ncols, figsize=figsize, **kw)


def figure_title(fig, text: str, figure_number: str | None = None) -> None:
    """Suptitle 'Fig. 7.21. text' (or just text)."""
    fig.suptitle(f"Fig. {figure_number}. {text}" if figure_number else text)


def save_figure(fig, paths: Sequence[str | os.PathLike]) -> list[Path]:
    """Save one figure to every path (PNG, PDF), creating folders, then close it; returns the paths. The first save
    lays the figure out (constrained layout) and the others keep its positions: ~8 % less time for the workflow's
    PNG + PDF figures, the PNG unchanged, the PDF's positions within ~1 pt of a layout of its own. PDFs embed their
    fonts without the layout tables no PDF reader uses (:mod:`bearingrqa.plots.pdf_fonts`)."""
    written = []
    with fonts_without_layout_tables():  # PDFs: the same but for the fonts' unused layout tables, 0.1-0.3 s less
        for p in paths:
            p = Path(p)
            p.parent.mkdir(parents=True, exist_ok=True)
            fig.savefig(p, dpi=DPI)
            fig.set_layout_engine("none")  # laid out by the first save: the next formats keep its positions
            written.append(p)
    plt.close(fig)
    return written


def nanmean_std(values: np.ndarray, axis: int = -1) -> tuple[np.ndarray, np.ndarray]:
    """Mean and standard deviation ignoring NaN (all-NaN slices give NaN without warnings)."""
    v = np.asarray(values, dtype=float)
    count = np.sum(np.isfinite(v), axis=axis)
    total = np.nansum(v, axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
        dev = np.where(np.isfinite(v), v - np.expand_dims(mean, axis), 0.0)
        std = np.where(count > 0, np.sqrt(np.sum(dev**2, axis=axis) / np.maximum(count, 1)), np.nan)
    return mean, std
