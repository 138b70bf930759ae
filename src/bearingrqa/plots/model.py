"""Figures of the model branch: the damping law (Fig 7.1) and the waviness profiles (Fig 5.2) it assumes,
bifurcation diagrams (Figs 7.2–7.6), orbits and phase portraits (Figs 7.7–7.10), FFT and time series of y
(Figs 7.11–7.14). Matplotlib Agg, axes labelled with units."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from bearingrqa.plots.style import apply_style, figure_title, plt

if TYPE_CHECKING:  # an annotation only: the figures of saved results load no integrator (numba, scipy.signal)
    from bearingrqa.model import SimulationResult

UM = 1e6  # µm per metre
apply_style()  # the workflow-wide figure style


def bifurcation_figure(bif: xr.Dataset, speed_hz: float, figure_number: str | None = None):
    """Two panels: RIC vs Poincaré points of ÿ (m/s²) and of y − ⟨y⟩ (µm), one speed."""
    sel = bif.sel(speed=speed_hz)
    ric = sel["ric"].values
    ay = sel["poincare_acc_vertical"].values
    y = sel["poincare_y"].values
    y_dev = y - np.nanmean(y, axis=1, keepdims=True)
    rr = np.repeat(ric[:, None], ay.shape[1], axis=1)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 7.0), sharex=True, constrained_layout=True)
    axes[0].scatter(rr.ravel(), ay.ravel(), s=0.6, color="k", linewidths=0)
    axes[0].set_ylabel("vertical acceleration ÿ at t_tr + k/f_s (m/s²)")
    axes[1].scatter(rr.ravel(), y_dev.ravel(), s=0.6, color="tab:blue", linewidths=0)
    axes[1].set_ylabel("vertical displacement y − ⟨y⟩_RIC (µm)")
    axes[1].set_xlabel("radial internal clearance RIC (µm)")
    figure_title(fig, f"Bifurcation diagram, f_s = {speed_hz:g} Hz (model; damping law is an assumption)",
                 figure_number)
    return fig


def _case(res: SimulationResult) -> str:
    return f"RIC = {res.params.ric_m * UM:g} µm, f_s = {res.params.speed_hz:g} Hz"


def orbit_figure(res: SimulationResult, figure_number: str | None = None, last_revolutions: int = 10):
    """Orbit (x vs y, µm) and phase portrait (y vs ẏ) over the last revolutions, with all Poincaré points."""
    t = res.dense_time
    keep = t >= t[-1] - last_revolutions / res.params.speed_hz
    x = res.dense_var("x")[keep] * UM
    y = res.dense_var("y")[keep] * UM
    vy = res.dense_var("vy")[keep] * 1e3
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.4), constrained_layout=True)
    axes[0].plot(x, y, lw=0.3, color="k")
    axes[0].set_xlabel("horizontal displacement x (µm)")
    axes[0].set_ylabel("vertical displacement y (µm)")
    axes[0].set_title(f"orbit (last {last_revolutions} revolutions)")
    axes[1].plot(y, vy, lw=0.3, color="k")
    axes[1].plot(res.poincare_var("y") * UM, res.poincare_var("vy") * 1e3, "o", ms=3, color="tab:red",
                 label="Poincaré points (once per revolution)")
    axes[1].set_xlabel("vertical displacement y (µm)")
    axes[1].set_ylabel("vertical velocity ẏ (mm/s)")
    axes[1].set_title(f"phase portrait (last {last_revolutions} revolutions)")
    axes[1].legend(loc="upper right", fontsize=8)
    figure_title(fig, f"Orbit and phase plot, {_case(res)}", figure_number)
    return fig


def fft_figure(res: SimulationResult, figure_number: str | None = None, f_max_hz: float = 2000.0,
               t_show_s: float = 0.2):
    """Single-sided amplitude spectrum of y − mean (µm, Hann window) and a stretch of y(t)."""
    y = res.dense_var("y") * UM
    dt = res.dense_time[1] - res.dense_time[0]
    win = np.hanning(y.size)
    spec = np.abs(np.fft.rfft((y - y.mean()) * win)) * 2.0 / win.sum()
    f = np.fft.rfftfreq(y.size, dt)
    keep = f <= f_max_hz
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.2), constrained_layout=True)
    axes[0].plot(f[keep], spec[keep], lw=0.6, color="k")
    axes[0].axvline(res.params.speed_hz, color="tab:red", lw=0.6, ls="--", label="f_s")
    axes[0].set_xlabel("frequency (Hz)")
    axes[0].set_ylabel("amplitude of y (µm)")
    axes[0].set_title("FFT of y")
    axes[0].legend(fontsize=8)
    show = res.dense_time - res.dense_time[0] <= t_show_s
    axes[1].plot(res.dense_time[show], y[show], lw=0.5, color="k")
    axes[1].set_xlabel("time t (s)")
    axes[1].set_ylabel("vertical displacement y (µm)")
    axes[1].set_title("time series of y")
    figure_title(fig, f"FFT and time series, {_case(res)}", figure_number)
    return fig


def damping_figure(damping_cfg: dict, rics_um: np.ndarray, speeds_hz, figure_number: str | None = "7.1"):
    """Fig 7.1: the damping law as the model uses it, c(RIC, f_s) in N·s/m against RIC, one line per speed (the
    law is the model's one assumption without numbers, SPEC §2)."""
    from bearingrqa.model import damping_coefficient
    from bearingrqa.plots.style import speed_colours

    fig, ax = plt.subplots(figsize=(7.0, 4.2), constrained_layout=True)
    colours = speed_colours(speeds_hz)
    for s in speeds_hz:
        ax.plot(rics_um, [damping_coefficient(damping_cfg, float(r), float(s)) for r in rics_um],
                color=colours[float(s)], label=f"{s:g} Hz")
    ax.set_xlabel("radial internal clearance RIC (µm)")
    ax.set_ylabel("damping c_x = c_y (N·s/m)")
    ax.set_ylim(bottom=0)
    ax.legend(title="shaft speed", fontsize=8)
    d = damping_cfg
    ax.set_title(f"c = c0 (1 − k_ric RIC/{d['ric_ref_um']:g} µm)(1 + k_f (f_s − {d['speed_ref_hz']:g} Hz)/"
                 f"{d['speed_span_hz']:g} Hz); c0 = {d['c0_Ns_per_m']:g}, k_ric = {d['k_ric']:g}, k_f = {d['k_f']:g}",
                 fontsize=8)
    figure_title(fig, "Damping law of the model (ASSUMPTION: the study prints no numbers)", figure_number)
    return fig


def waviness_figure(waviness_cfg: dict, figure_number: str | None = "5.2"):
    """Fig 5.2: the inner and outer ring's waviness profiles w = U sin(N θ + φ) (µm) over the circumference, as
    polar deviations from a nominal circle and unrolled against the angle."""
    w = waviness_cfg
    theta = np.linspace(0.0, 2 * np.pi, 2000)
    rings = {"inner ring": (w["inner_amplitude_um"], w["inner_count"], w["inner_phase_rad"], "tab:red"),
             "outer ring": (w["outer_amplitude_um"], w["outer_count"], w["outer_phase_rad"], "tab:blue")}
    fig = plt.figure(figsize=(9.0, 4.2), constrained_layout=True)
    polar = fig.add_subplot(1, 2, 1, projection="polar")
    flat = fig.add_subplot(1, 2, 2)
    for k, (name, (u, n, phase, colour)) in enumerate(rings.items()):
        profile = u * np.sin(n * theta + phase)
        base = 2.0 + 2.0 * k  # nominal radii of the drawing (not to scale): the undulations are exaggerated
        polar.plot(theta, base + profile / max(u, 1e-12) * 0.4, color=colour, label=f"{name}: N = {n}, U = {u:g} µm")
        flat.plot(np.degrees(theta), profile, color=colour, label=f"{name}: N = {n}, U = {u:g} µm")
    polar.set_yticklabels([])
    polar.set_title("profiles, undulations exaggerated", fontsize=8)
    flat.set_xlabel("angle θ (°)")
    flat.set_ylabel("waviness w (µm)")
    flat.legend(fontsize=8)
    figure_title(fig, "Shape errors of the inner and outer raceway (model waviness)", figure_number)
    return fig
