"""Recurrence-plot figures (Figs 7.17–7.20, 7.36–7.38): black dots for R_ij = 1, time on both axes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def plot_recurrence(R: np.ndarray, ax=None, *, dt: float | None = None, title: str | None = None,
                    max_pixels: int = 1500):
    """Draw the boolean recurrence matrix ``R`` on ``ax`` (new figure if None); returns the axes.

    ``dt``: sampling interval in s (axes in s, else in state index). Matrices larger than ``max_pixels``
    are reduced by block-OR (a pixel is black if any recurrence falls in it), so thin lines survive.
    """
    import matplotlib.pyplot as plt

    R = np.asarray(R, dtype=bool)
    N = R.shape[0]
    if ax is None:
        _, ax = plt.subplots(figsize=(4.2, 4.0))
    f = max(1, int(np.ceil(N / max_pixels)))
    if f > 1:
        n = (N + f - 1) // f * f
        pad = np.zeros((n, n), dtype=bool)
        pad[:N, :N] = R
        R = pad.reshape(n // f, f, n // f, f).any(axis=(1, 3))
    scale = (dt if dt else 1.0) * f
    extent = (0, R.shape[1] * scale, 0, R.shape[0] * scale)
    ax.imshow(R, cmap="Greys", origin="lower", interpolation="nearest", extent=extent, vmin=0, vmax=1)
    unit = "time [s]" if dt else "state index"
    ax.set_xlabel(unit)
    ax.set_ylabel(unit)
    if title:
        ax.set_title(title)
    return ax


def plot_recurrence_panels(matrices: Sequence[np.ndarray], titles: Sequence[str], *, ncols: int = 2,
                           dt: float | None = None):
    """One panel per matrix (e.g. the four clearances of Figs 7.17–7.20); returns the figure."""
    import matplotlib.pyplot as plt

    n = len(matrices)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 4.0 * nrows), squeeze=False)
    for ax, R, title in zip(axes.flat, matrices, titles, strict=False):
        plot_recurrence(R, ax, dt=dt, title=title)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig
