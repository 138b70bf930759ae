"""Figures of the robustness stage (issue 13, SPEC §13): the sensitivity against its permutation null and the
study's design null, the clearance effect sizes against theirs, and the damping-law phase diagrams (one per model
verdict statistic: the share, the region meeting the study's reading outlined, points indistinguishable from chance
hatched, the config's default law marked). Save with :func:`bearingrqa.plots.style.save_figure`."""

from __future__ import annotations

import numpy as np
import xarray as xr

from bearingrqa.claims import SCAN_AXES, SCAN_AXIS_LABELS
from bearingrqa.plots.style import figure_title, new_figure
from bearingrqa.robustness import MODEL_STATISTICS

STATISTIC_TITLES = {"model_quiet_band": "quiet band up to 30 µm", "model_step_30um": "step of the spread near 30 µm",
                    "model_minima_30um": "quantifier minima near 30 µm"}


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around sorted grid values (geometric midpoints on a log axis); one value ⇒ ± 10 %."""
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if v[0] else np.array([-0.5, 0.5])
    t = np.log(v) if log else v
    mid = 0.5 * (t[1:] + t[:-1])
    e = np.concatenate([[t[0] - (mid[0] - t[0])], mid, [t[-1] + (t[-1] - mid[-1])]])
    return np.exp(e) if log else e


def _outline(ax, mask: np.ndarray, xe: np.ndarray, ye: np.ndarray, **kw) -> None:
    """Draw the border of the cells where ``mask`` (ny, nx) holds."""
    ny, nx = mask.shape
    pad = np.pad(mask, 1)
    for j in range(ny):
        for i in range(nx):
            if not mask[j, i]:
                continue
            if not pad[j + 1, i]:
                ax.plot([xe[i], xe[i]], [ye[j], ye[j + 1]], **kw)
            if not pad[j + 1, i + 2]:
                ax.plot([xe[i + 1], xe[i + 1]], [ye[j], ye[j + 1]], **kw)
            if not pad[j, i + 1]:
                ax.plot([xe[i], xe[i + 1]], [ye[j], ye[j]], **kw)
            if not pad[j + 2, i + 1]:
                ax.plot([xe[i], xe[i + 1]], [ye[j + 1], ye[j + 1]], **kw)


def damping_phase_figure(scan: xr.Dataset, statistic: str, default: dict[str, float] | None = None,
                         figure_title_text: str | None = None):
    """Phase diagram of one model verdict statistic over c0 (log axis) × k_ric: colour = the share (0–1), solid
    outline = criterion met, hatching = indistinguishable from chance (met but p ≥ α), dotted outline = all three
    criteria met, star = ``default`` (the config's damping law). One panel per (F_y, waviness factor)."""
    c0 = np.unique(scan["c0_Ns_per_m"].values)
    kr = np.unique(scan["k_ric"].values)
    others = sorted({(float(f), float(w)) for f, w in zip(scan["force_y_N"].values, scan["waviness_scale"].values,
                                                          strict=True)})
    ncols = min(3, len(others))
    nrows = int(np.ceil(len(others) / ncols))
    fig, axes = new_figure(nrows, ncols, figsize=(max(7.0, 4.6 * ncols + 1.0), 4.2 * nrows), squeeze=False)
    xe, ye = _edges(c0, log=True), _edges(kr, log=False)
    sel = scan.sel(statistic=statistic)
    mesh = None
    for k, (force, wav) in enumerate(others):
        ax = axes.flat[k]
        grid = np.full((kr.size, c0.size), np.nan)
        met = np.zeros_like(grid, dtype=bool)
        chance = np.zeros_like(met)
        all3 = np.zeros_like(met)
        for p in range(scan.sizes["point"]):
            if scan["force_y_N"].values[p] != force or scan["waviness_scale"].values[p] != wav:
                continue
            i = int(np.searchsorted(c0, scan["c0_Ns_per_m"].values[p]))
            j = int(np.searchsorted(kr, scan["k_ric"].values[p]))
            grid[j, i] = sel["share"].values[p]
            met[j, i] = sel["criterion_met"].values[p] == 1
            chance[j, i] = str(sel["verdict"].values[p]) == "indistinguishable from chance"
            all3[j, i] = bool(scan["all_three"].values[p])
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(grid), cmap="viridis", vmin=0.0, vmax=1.0)
        for j in range(kr.size):
            for i in range(c0.size):
                if chance[j, i]:
                    ax.fill_between([xe[i], xe[i + 1]], ye[j], ye[j + 1], facecolor="none", hatch="///",
                                    edgecolor="white", linewidth=0)
                if np.isfinite(grid[j, i]):
                    ax.text(np.sqrt(xe[i] * xe[i + 1]), ye[j] + 0.75 * (ye[j + 1] - ye[j]), f"{grid[j, i]:.2f}",
                            ha="center", va="center", fontsize=7, color="white" if grid[j, i] < 0.6 else "black")
        _outline(ax, met, xe, ye, color="black", linewidth=2.0)
        _outline(ax, all3, xe, ye, color="red", linewidth=1.2, linestyle=":")
        if default is not None and default.get("force_y_N", force) == force and default.get(
                "waviness_scale", 1.0) == wav:
            ax.plot(default["c0_Ns_per_m"], default["k_ric"], marker="*", markersize=14, color="red",
                    markeredgecolor="white", linestyle="none")
        ax.set_xscale("log")
        ax.set_xticks(c0, [f"{v:g}" for v in c0])
        ax.minorticks_off()
        ax.set_yticks(kr)
        ax.set_xlabel(SCAN_AXIS_LABELS[SCAN_AXES[0]])
        ax.set_ylabel(SCAN_AXIS_LABELS[SCAN_AXES[1]])
        ax.grid(False)
        if len(others) > 1:
            ax.set_title(f"F_y = {force:g} N, waviness × {wav:g}")
    for ax in list(axes.flat)[len(others):]:
        ax.set_visible(False)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="share (1)", shrink=0.9)
    title = figure_title_text or (
        f"Damping-law scan: {STATISTIC_TITLES.get(statistic, statistic)}\ncolour: {MODEL_STATISTICS[statistic][0]}"
        "\noutline: criterion met; hatched: within chance; dotted red: all three met; star: default law")
    figure_title(fig, title)
    return fig


def sensitivity_null_figure(sig: xr.Dataset, study_summary: dict | None = None, basis: str = "mounted"):
    """Left: the permutation null of the overall mean sensitivity (headline fit) with this run's value, the noise
    chance level and, if given, the study's 73.3 % with its design's null band. Right: each quantifier's mean
    sensitivity with its 95 % null band and bootstrap interval."""
    fig, (ax1, ax2) = new_figure(1, 2, figsize=(11.0, 4.2))
    fit = sig.attrs["headline_fit"]
    status = sig.attrs.get("status", "ok")
    sel = sig.sel(fit=fit, basis=basis)
    if status != "ok":
        for ax in (ax1, ax2):
            ax.text(0.5, 0.5, status, ha="center", va="center", wrap=True, transform=ax.transAxes)
        figure_title(fig, f"Sensitivity against chance: {status}")
        return fig
    null = sel["null_pct"].sel(quantifier_row="mean", column="mean").values
    obs = float(sel["observed_pct"].sel(quantifier_row="mean", column="mean"))
    ax1.hist(null[np.isfinite(null)], bins=30, color="0.7", label=f"permutation null (B = {null.size})")
    ax1.axvline(obs, color="tab:blue", linewidth=2, label=f"this run {obs:.1f} %")
    noise = float(sel["noise_chance_pct"].sel(quantifier_row="mean", column="mean"))
    ax1.axvline(noise, color="0.3", linestyle="--", label=f"noise chance {noise:.1f} %")
    if study_summary:
        ax1.axvspan(study_summary["null_low_pct"], study_summary["null_high_pct"], color="tab:orange", alpha=0.2,
                    label="study design null, 95 %")
        ax1.axvline(study_summary["overall_pct"], color="tab:orange", linewidth=2,
                    label=f"study {study_summary['overall_pct']:.1f} %")
    ax1.set_xlabel(f"overall mean sensitivity, {fit}, {basis} clearance (%)")
    ax1.set_ylabel("permutations (1)")
    ax1.legend(fontsize=7)
    rows = [q for q in sel["quantifier_row"].values if q != "mean"]
    xs = np.arange(len(rows))
    col = sel.sel(column="mean")
    lo, hi = col["null_low_pct"].sel(quantifier_row=rows).values, col["null_high_pct"].sel(quantifier_row=rows).values
    ax2.bar(xs, hi - lo, bottom=lo, color="0.85", width=0.7, label="95 % null band")
    o = col["observed_pct"].sel(quantifier_row=rows).values
    ci = np.vstack([o - col["ci_low_pct"].sel(quantifier_row=rows).values,
                    col["ci_high_pct"].sel(quantifier_row=rows).values - o])
    ax2.errorbar(xs, o, yerr=np.clip(ci, 0, None), fmt="o", color="tab:blue", capsize=3,
                 label="this run, bootstrap 95 %")
    ax2.set_xticks(xs, rows, rotation=45)
    ax2.set_ylabel("mean sensitivity over the speeds (%)")
    ax2.set_ylim(0, 100)
    ax2.legend(fontsize=7)
    figure_title(fig, "Sensitivity (Table 7.10) against chance: permutation of the clearance labels within each "
                      "(bearing, speed)")
    return fig


def effect_size_figure(sig: xr.Dataset):
    """η² of the clearance per quantifier and speed (colour, '*' where p < α) and its mean over the speeds against
    the 95 % permutation null band."""
    fig, (ax1, ax2) = new_figure(1, 2, figsize=(11.0, 4.2))
    status = sig.attrs.get("effect_size_status", "ok")
    if status != "ok":
        for ax in (ax1, ax2):
            ax.text(0.5, 0.5, status, ha="center", va="center", wrap=True, transform=ax.transAxes)
        figure_title(fig, f"Clearance effect size: {status}")
        return fig
    rows = [q for q in sig["quantifier_row"].values if q != "mean"]
    cols = [c for c in sig["column"].values if c != "mean"]
    eta = sig["eta2"].sel(quantifier_row=rows, column=cols).values
    p = sig["eta2_p"].sel(quantifier_row=rows, column=cols).values
    alpha = float(sig.attrs.get("alpha", 0.05))
    mesh = ax1.imshow(eta, aspect="auto", cmap="magma", vmin=0, vmax=1)
    for j in range(len(rows)):
        for i in range(len(cols)):
            if np.isfinite(eta[j, i]):
                ax1.text(i, j, f"{eta[j, i]:.2f}{'*' if p[j, i] < alpha else ''}", ha="center", va="center",
                         fontsize=6, color="white" if eta[j, i] < 0.6 else "black")
    ax1.set_xticks(range(len(cols)), cols)
    ax1.set_yticks(range(len(rows)), rows)
    ax1.grid(False)
    fig.colorbar(mesh, ax=ax1, label="η² (1); * p < α")
    col = sig.sel(column="mean", quantifier_row=rows)
    xs = np.arange(len(rows))
    ax2.bar(xs, col["eta2_null_high"].values - col["eta2_null_low"].values, bottom=col["eta2_null_low"].values,
            color="0.85", width=0.7, label="95 % null band")
    ax2.plot(xs, col["eta2"].values, "o", color="tab:red", label="this run")
    ax2.set_xticks(xs, rows, rotation=45)
    ax2.set_ylabel("η², mean over the speeds (1)")
    ax2.set_ylim(0, 1)
    ax2.legend(fontsize=7)
    figure_title(fig, "Does the quantifier respond to the clearance? η² = SS_between clearances / SS_total of the "
                      "windows, per (bearing, speed), bearing mean")
    return fig
