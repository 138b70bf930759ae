"""Figures of the recurrence analysis and the experiment branch (SPEC §12):

* Fig 7.16 — ring temperatures of one bearing, from the thermistor divider voltages (SPEC §5);
* Figs 7.17–7.20 and 7.36–7.38 — recurrence plots of one window (model / experiment);
* Figs 7.21–7.32 — model quantifiers (window mean) against RIC, one line per speed;
* Figs 7.33–7.35 — normalised acceleration series of one recording with its analysis windows.

Every function returns a Matplotlib figure drawn in the style of :mod:`bearingrqa.plots.style`; saving is
:func:`bearingrqa.plots.style.save_figure`. Axes carry units.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.experiment import Thermistor
from bearingrqa.plots.recurrence import plot_recurrence
from bearingrqa.plots.style import (
    MEASUREMENT_SHADE,
    RING_COLOURS,
    figure_title,
    nanmean_std,
    new_figure,
    quantifier_label,
    speed_colours,
)


# ---- Fig 7.16: ring temperatures ------------------------------------------------------------------------
@dataclass(frozen=True)
class RingTemperatures:
    """Inner- and outer-ring temperature traces (°C) of one recording: means over blocks of
    ``block_samples`` samples, time (s) of each block's mean from the recording's start."""

    speed_hz: float
    ric_um: float
    time_s: np.ndarray
    inner_c: np.ndarray
    outer_c: np.ndarray
    block_samples: int = 1

    @classmethod
    def from_voltages(cls, speed_hz: float, ric_um: float, time_s, v_ir, v_or, thermistor: Thermistor,
                      block_samples: int = 1) -> RingTemperatures:
        trace = TemperatureTrace(block_samples)
        trace.add(np.asarray(time_s, dtype=float), thermistor.temperature_c(v_ir), thermistor.temperature_c(v_or))
        return trace.finish(speed_hz, ric_um)


class TemperatureTrace:
    """Block means of a recording's ring temperatures, built chunk by chunk (memory O(chunk + blocks))."""

    def __init__(self, block_samples: int):
        if block_samples < 1:
            raise ValueError("block_samples must be ≥ 1")
        self.block = int(block_samples)
        self._means: list[np.ndarray] = []
        self._rest = np.empty((3, 0))

    def add(self, time_s: np.ndarray, inner_c: np.ndarray, outer_c: np.ndarray) -> None:
        data = np.concatenate((self._rest, np.vstack((time_s, inner_c, outer_c))), axis=1)
        full = data.shape[1] // self.block * self.block
        if full:
            self._means.append(data[:, :full].reshape(3, -1, self.block).mean(axis=2))
        self._rest = data[:, full:]

    def finish(self, speed_hz: float, ric_um: float) -> RingTemperatures:
        parts = self._means + ([self._rest.mean(axis=1, keepdims=True)] if self._rest.shape[1] else [])
        if not parts:
            raise ValueError("no temperature samples")
        t, inner, outer = np.concatenate(parts, axis=1)
        return RingTemperatures(float(speed_hz), float(ric_um), t - t[0], inner, outer, self.block)


def temperature_figure(series: Sequence[RingTemperatures], means: pd.DataFrame | None = None, *,
                       bearing: str = "", figure_number: str | None = "7.16", data_source: str = ""):
    """(a) ring temperatures of one bearing at one clearance, the recordings of all speeds laid end to end
    in speed order (green blocks: the acceleration recordings); (b) mean ring temperatures against speed for
    every clearance of the bearing (``means``: columns ric_um, speed_hz, inner_c, outer_c).

    With no series (recordings without thermistor voltages) the figure says so instead of plotting.
    """
    fig, axes = new_figure(1, 2, figsize=(11.0, 4.2), gridspec_kw={"width_ratios": [2.2, 1.0]})
    ax, ax_mean = axes
    if not series:
        for a in axes:
            a.text(0.5, 0.5, "no thermistor voltages in these recordings:\noperating RIC = mounted RIC",
                   ha="center", va="center", transform=a.transAxes)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("ring temperature (°C)")
        ax_mean.set_xlabel("shaft speed f_s (Hz)")
        ax_mean.set_ylabel("mean ring temperature (°C)")
        figure_title(fig, f"Ring temperatures, bearing {bearing}: not recorded", figure_number)
        return fig
    ordered = sorted(series, key=lambda s: s.speed_hz)
    gap = 0.15 * max(float(s.time_s[-1]) for s in ordered)
    start = 0.0
    for k, s in enumerate(ordered):
        t = start + s.time_s
        ax.axvspan(t[0], t[-1], **MEASUREMENT_SHADE, label="acceleration recorded" if k == 0 else None)
        ax.plot(t, s.inner_c, color=RING_COLOURS["inner"], label="inner ring (IR)" if k == 0 else None)
        ax.plot(t, s.outer_c, color=RING_COLOURS["outer"],
                label="outer ring (OR)" if k == 0 else None)
        ax.annotate(f"{s.speed_hz:g} Hz", (0.5 * (t[0] + t[-1]), 1.0), xycoords=("data", "axes fraction"),
                    ha="center", va="bottom", fontsize=8)
        start = t[-1] + gap
    ax.set_xlabel("time on the rig (s); recordings in speed order, gaps not recorded")
    block = ordered[0].block_samples
    ax.set_ylabel("ring temperature (°C)" + (f", means of {block} samples" if block > 1 else ""))
    ax.legend(loc="upper left")
    if means is not None and len(means):
        rics = sorted(means["ric_um"].unique())
        markers = "osD^v<>p*h"
        for k, ric in enumerate(rics):
            sub = means[means["ric_um"] == ric].sort_values("speed_hz")
            mk = markers[k % len(markers)]
            ax_mean.plot(sub["speed_hz"], sub["inner_c"], mk + "-", color=RING_COLOURS["inner"], ms=4, lw=0.6,
                         label=f"IR, {ric:g} µm")
            ax_mean.plot(sub["speed_hz"], sub["outer_c"], mk + "--", color=RING_COLOURS["outer"], ms=4, lw=0.6,
                         mfc="none", label=f"OR, {ric:g} µm")
        ax_mean.legend(fontsize=6, ncol=2, loc="best")
    ax_mean.set_xlabel("shaft speed f_s (Hz)")
    ax_mean.set_ylabel("mean ring temperature (°C)")
    ax_mean.set_title("recording means, all clearances")
    text = f"Ring temperatures, bearing {bearing}, nominal RIC {ordered[0].ric_um:g} µm"
    if data_source == "virtual-rig":
        text += " (virtual rig: generated, not measured)"
    figure_title(fig, text, figure_number)
    return fig


# ---- recurrence plots ----------------------------------------------------------------------------------
def recurrence_of_window(window: np.ndarray, tau: int, m: int, rate: float = 0.05, norm: str = "max",
                         theiler: int = 1, epsilon: float | None = None) -> tuple[np.ndarray, float]:
    """(R, ε): the dense recurrence matrix of one window at the fixed recurrence rate (SPEC §8) or at a fixed
    ``epsilon``, the same ε as the RQA, with the Theiler band filled back in (pairs |i − j| < w with d_ij <= ε)
    for display."""
    from bearingrqa.rqa import delay_embed, recurrence_bits, unpack_rows  # numba: only the recurrence figures

    emb = delay_embed(np.asarray(window, dtype=float), int(m), int(tau))
    bits, eps = recurrence_bits(emb, rate, norm, theiler, epsilon)
    R = unpack_rows(bits, emb.shape[0])
    N = emb.shape[0]
    for q in range(int(theiler)):
        d = np.abs(emb[q:] - emb[: N - q])
        d = d.max(axis=1) if norm == "max" else np.sqrt((d**2).sum(axis=1))
        idx = np.arange(N - q)
        hit = d <= eps
        R[idx[hit], idx[hit] + q] = True
        R[idx[hit] + q, idx[hit]] = True
    return R, float(eps)


def recurrence_figure(R: np.ndarray, *, dt_s: float | None = None, title: str = "", figure_number: str | None = None,
                      info: str = ""):
    """One recurrence plot: black = recurrence (R_ij = 1); both axes time in s (or state index)."""
    fig, ax = new_figure(figsize=(5.6, 6.0))
    plot_recurrence(R, ax, dt=dt_s)
    ax.set_xlabel("time of state j, t_j (s)" if dt_s else "state index j")
    ax.set_ylabel("time of state i, t_i (s)" if dt_s else "state index i")
    ax.grid(False)
    if info:
        ax.set_title(textwrap.fill(info, 80), fontsize=7)
    figure_title(fig, textwrap.fill(f"Fig. {figure_number}. {title}" if figure_number else title, 62))
    return fig


# ---- Figs 7.21–7.32: model quantifiers against RIC ------------------------------------------------------
def quantifier_vs_ric(cube: xr.Dataset, name: str) -> pd.DataFrame:
    """Window mean and std of quantifier ``name`` per (ric, speed): long table ric, speed, mean, std, n."""
    da = cube[name].transpose("ric", "speed", "window")
    mean, std = nanmean_std(da.values, axis=-1)
    n = np.sum(np.isfinite(da.values), axis=-1)
    rows = []
    for i, ric in enumerate(cube["ric"].values):
        for j, speed in enumerate(cube["speed"].values):
            rows.append({"ric": float(ric), "speed": float(speed), "mean": mean[i, j], "std": std[i, j],
                         "n": int(n[i, j])})
    return pd.DataFrame(rows)


def model_quantifier_figure(cube: xr.Dataset, name: str, *, figure_number: str | None = None,
                            show_std: bool = True):
    """Quantifier ``name`` (mean over the windows) against RIC, one line per speed (± 1 std shaded)."""
    table = quantifier_vs_ric(cube, name)
    colours = speed_colours(table["speed"].unique())
    fig, ax = new_figure(figsize=(7.0, 4.2))
    for speed, sub in table.groupby("speed"):
        sub = sub.sort_values("ric")
        ax.plot(sub["ric"], sub["mean"], "-", marker="." if len(sub) < 30 else None, color=colours[speed],
                label=f"{speed:g} Hz")
        if show_std and np.any(sub["n"] > 1):
            ax.fill_between(sub["ric"], sub["mean"] - sub["std"], sub["mean"] + sub["std"],
                            color=colours[speed], alpha=0.12, linewidth=0)
    ax.set_xlabel("radial internal clearance RIC (µm)")
    ax.set_ylabel(quantifier_label(name) + ", window mean")
    ax.legend(title="shaft speed", ncol=min(5, table["speed"].nunique()))
    figure_title(fig, f"{name} of the model response against clearance (band: ± 1 std over windows)",
                 figure_number)
    return fig


# ---- Figs 7.33–7.35: normalised series -------------------------------------------------------------------
def normalised_series_figure(normalised: np.ndarray, fs_hz: float, *, filtered: np.ndarray | None = None,
                             window_samples: int = 3000, n_show: int = 12000, title: str = "",
                             figure_number: str | None = None):
    """The first ``n_show`` samples of the z-scored acceleration with the boundaries of the analysis windows;
    if ``filtered`` is given, a second panel shows the low-passed series the windows are cut from."""
    z = np.asarray(normalised, dtype=float)[:n_show]
    t = np.arange(z.size) / fs_hz
    panels = 2 if filtered is not None else 1
    fig, axes = new_figure(panels, 1, figsize=(10.0, 2.6 + 1.9 * panels), sharex=True, squeeze=False)
    axes = axes[:, 0]
    axes[0].plot(t, z, color="k", lw=0.3)
    axes[0].set_ylabel("normalised ÿ (z-score, 1)")
    if filtered is not None:
        f = np.asarray(filtered, dtype=float)[: z.size]
        axes[1].plot(t[: f.size], f, color="k", lw=0.5)
        axes[1].set_ylabel("normalised, low-passed ÿ (1)")
        edge = max(1, f.size // 100)  # scale to the body of the series, not to the filter's edge transient
        body = np.abs(f[edge:-edge]) if f.size > 2 * edge else np.abs(f)
        if body.size and np.isfinite(body).any():
            axes[1].set_ylim(-1.15 * np.nanmax(body), 1.15 * np.nanmax(body))
    for ax in axes:
        for k in range(window_samples, z.size, window_samples):
            ax.axvline(k / fs_hz, color="tab:red", lw=0.7, ls="--",
                       label=f"window boundary ({window_samples} samples)" if k == window_samples else None)
    axes[-1].set_xlabel("time t (s)")
    axes[-1].set_xlim(0, z.size / fs_hz)
    if z.size > window_samples:
        axes[0].legend(loc="upper right")
    figure_title(fig, title, figure_number)
    return fig


def one_window_table(values: Mapping[str, float], study: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Table 4.1 layout: one row per quantifier (this run's value, and the study's where given)."""
    from bearingrqa.rqa import QUANTIFIERS

    names = [q for q in QUANTIFIERS if q != "RR"]
    table = pd.DataFrame({"this_run": [float(values[q]) for q in names]}, index=pd.Index(names, name="quantifier"))
    if study is not None:
        table["study_table_4_1"] = [study.get(q, np.nan) for q in names]
    return table




def window_series_figure(conditioned: np.ndarray, raw: np.ndarray, fs_hz: float, title: str,
                         figure_number: str = "4.3"):
    """Fig 4.3: one analysis window, the raw acceleration (m/s², top) and the conditioned series (z-scored and
    low-passed, as analysed, bottom), against time in s."""
    t = np.arange(len(conditioned)) / fs_hz
    fig, axes = new_figure(2, 1, figsize=(7.5, 5.0), sharex=True)
    axes[0].plot(t, raw, lw=0.5, color="0.4")
    axes[0].set_ylabel("raw acceleration (m/s²)")
    axes[1].plot(t, conditioned, lw=0.6, color="k")
    axes[1].set_ylabel("conditioned (z-score, low-pass)")
    axes[1].set_xlabel("time in the window (s)")
    figure_title(fig, textwrap.fill(title, 70), figure_number)
    return fig


def spectrum_figure(series: np.ndarray, fs_hz: float, what: str, unit: str, title: str, lowpass_hz: float | None,
                    figure_number: str = "4.4"):
    """Fig 4.4: the single-sided amplitude spectrum |FFT| · 2/N of one window (Hann window, amplitude-corrected),
    with the low-pass cut-off marked."""
    x = np.asarray(series, dtype=float)
    x = x - x.mean()
    w = np.hanning(x.size)
    amp = 2.0 * np.abs(np.fft.rfft(x * w)) / w.sum()
    f = np.fft.rfftfreq(x.size, 1.0 / fs_hz)
    fig, ax = new_figure(figsize=(7.5, 4.0))
    ax.plot(f, amp, lw=0.7, color="k")
    if lowpass_hz:
        ax.axvline(lowpass_hz, color="tab:red", ls="--", lw=0.8, label=f"low-pass {lowpass_hz:g} Hz")
        ax.legend(fontsize=8)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"amplitude of the {what} ({unit})")
    figure_title(fig, textwrap.fill(title, 70), figure_number)
    return fig
