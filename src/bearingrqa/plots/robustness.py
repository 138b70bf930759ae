"""Figures of the robustness stage (issue 13, SPEC §13): the sensitivity against its permutation null and the
study's design null and the clearance effect sizes against theirs (the model family's figures are the claims
stage's, :mod:`bearingrqa.plots.claims`). Save with :func:`bearingrqa.plots.style.save_figure`."""

from __future__ import annotations

import numpy as np
import xarray as xr

from bearingrqa.plots.style import figure_title, new_figure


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
