"""The specification curve of the headline sensitivity (issue 24; Simonsohn, Simmons & Nelson 2020, *Nature Human
Behaviour* 4, 1208–1214): the overall mean of the Table 7.10 analogue under every combination of the analysis
choices of :mod:`bearingrqa.specification_grid`, each against its permutation null, with its bootstrap
interval, and the best of them against the max-over-specifications null.

The statistics are those of :mod:`bearingrqa.significance` (SPEC §13), computed for all specifications at
once, so that their correlation is kept:

* one RQA choice (an :class:`~bearingrqa.specification_grid.RQASpec`) gives the windows' values
  (rqa, bearing, ric, speed, quantifier, window); each aggregation turns them into a recording's value; all
  (RQA, aggregation) pairs are stacked on the quantifier axis of :func:`significance.hit_tables`, the bases are its
  basis axis, so one call scores every specification of a fit;
* **permutation null**: per draw and (bearing, speed) one set of random keys over the clearances; the clearance
  labels of every specification are permuted by the same keys (fit (b) by the order of its middle clearances' keys:
  a uniform permutation of those, as in :func:`significance.permutation_null`, but the same draw as fit (a)'s). The
  specifications' null headlines of one draw are therefore those of one relabelled data set; p = (1 + #{null ≥
  observed}) / (B + 1) (:func:`significance.p_values`), the 95 % band :func:`significance.percentile_band`;
* **bootstrap**: :func:`significance.bootstrap_means` (bearings, then windows within recordings), the same draw for
  every specification;
* **max-over-specifications null**: per permutation draw the best of the k specifications' null headlines; the best
  observed specification is read against it (p and band), so "the best choice gives x %" is judged against the
  chance of the best of k choices;
* **share beyond chance** (p < α), with its null: per draw, the share of the specifications whose null headline is
  beyond chance against the other draws (each draw's p from the ranks of the null), so the observed share is
  read against what chance gives when every specification is tried;
* **verdict** of each specification through the claims ledger's :func:`criteria.verdict_of`: the sensitivity
  page's criterion (within ``MEAN_TOLERANCE_PP`` of the study's 73.3 %) and the specification's p.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.robustness.effects import bootstrap_means
from bearingrqa.robustness.nulls import _chunk_size, _chunks, hit_tables, nanmean, p_values, percentile_band
from bearingrqa.robustness.settings import SPAWN_KEY
from bearingrqa.robustness.significance import MEAN_TOLERANCE_PP, assessment_reason
from bearingrqa.robustness.specification_grid import SPEC_CHOICES, SpecificationSettings
from bearingrqa.robustness.verdicts import NOT_ASSESSED, verdict_of
from bearingrqa.sensitivity import (
    BASES,
    TABLE_QUANTIFIERS,
    SensitivitySettings,
    clearance_x,
    fit_names,
    middle_slice,
    study_table_7_10,
    window_values,
)

#: SeedSequence stream of the curve (spawn key (13013, 24, 1): permutations, (13013, 24, 2): bootstrap).
STREAM = 24
SPEC_BLOCK_WINDOWS = 256  # windows read and analysed at a time


def rng(seed: int, sub: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(SPAWN_KEY, STREAM, int(sub))))


# ---- a recording's value ---------------------------------------------------------------------------------------


def aggregate_windows(values: np.ndarray, how: str, axis: int = -1) -> np.ndarray:
    """A recording's value from its windows along ``axis``: ``mean`` or ``median`` of the finite ones (NaN if
    none)."""
    if how == "mean":
        return nanmean(values, axis)
    if how == "median":
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a recording without windows stays NaN
            return np.nanmedian(values, axis=axis)
    raise ValueError(f"aggregation must be mean or median, not {how!r}")


def _stacked(windows: np.ndarray, aggregations: Sequence[str], axis: int) -> np.ndarray:
    """The aggregations of windows (..., rqa, quantifier) with the windows on ``axis``, stacked to (..., rqa ·
    aggregation · quantifier) — the order of the specification groups."""
    per = np.stack([aggregate_windows(windows, a, axis) for a in aggregations], axis=-2)  # (..., rqa, agg, q)
    return per.reshape(*per.shape[:-3], -1)


def spec_headlines(tables: np.ndarray, n_groups: int, n_quantifiers: int) -> np.ndarray:
    """The overall mean (the corner of Table 7.10: the quantifiers' means over the speeds, averaged) of each group
    of ``n_quantifiers`` rows of stacked tables (..., basis, groups · quantifiers + 1, speed + 1) → (..., basis,
    group)."""
    cells = tables[..., : n_groups * n_quantifiers, :-1]
    cells = cells.reshape(*cells.shape[:-2], n_groups, n_quantifiers, cells.shape[-1])
    return nanmean(nanmean(cells, -1), -1)


# ---- the arrays of the curve ----------------------------------------------------------------------------------


@dataclass
class CurveArrays:
    """Headlines (%) of every (fit, basis, rqa, aggregation): observed (fit, basis, rqa, agg), the permutation
    null (draw, fit, basis, rqa, agg) and the bootstrap (draw, fit, basis, rqa, agg)."""

    observed: np.ndarray
    null: np.ndarray
    boot: np.ndarray


def curve_arrays(values: np.ndarray, n_windows: np.ndarray, x: np.ndarray, fits: Sequence[slice],
                 aggregations: Sequence[str], normal_range_um: tuple[float, float], n_perm: int, n_boot: int,
                 perm_rng: np.random.Generator, boot_rng: np.random.Generator) -> CurveArrays:
    """The headline of every specification, its permutation null and bootstrap (module docstring).

    ``values`` (rqa, bearing, ric, speed, quantifier, window), the clearances sorted; ``n_windows`` (bearing, ric,
    speed); ``x`` (bearing, ric, speed, basis), µm; ``fits``: the clearance positions of each fit.
    """
    n_rqa, nb, n_ric, ns, nq, nw = values.shape
    n_groups = n_rqa * len(aggregations)
    nbasis = x.shape[-1]
    ordered = np.moveaxis(values, 0, 3)  # bearing, ric, speed, rqa, q, window
    y = _stacked(ordered, aggregations, -1)  # bearing, ric, speed, groups · q
    designs = [(sl, np.moveaxis(y[:, sl], 1, -1), np.moveaxis(x[:, sl], 1, -1)) for sl in fits]
    shape = (len(fits), nbasis, n_rqa, len(aggregations))
    observed = np.stack([spec_headlines(hit_tables(y_f, x_f, normal_range_um), n_groups, nq)
                         for _, y_f, x_f in designs]).reshape(shape)
    null = np.full((n_perm, *shape), np.nan)
    done = 0
    for r in _chunks(n_perm, _chunk_size(y.size * nbasis)):
        keys = perm_rng.random((r, nb, ns, n_ric))  # one draw for every specification
        for f, (sl, y_f, x_f) in enumerate(designs):
            order = np.argsort(keys[..., sl], axis=-1)
            permuted = np.take_along_axis(y_f[None], order[..., None, :], axis=-1)
            null[done:done + r, f] = spec_headlines(hit_tables(permuted, x_f[None], normal_range_um), n_groups,
                                                    nq).reshape(r, *shape[1:])
        done += r
    boot = np.full((n_boot, *shape), np.nan)
    if n_boot:
        stacked = ordered.reshape(nb, n_ric, ns, n_rqa * nq, nw)

        def reduce(drawn):  # (r, bearing, ric, speed, window, rqa · q) → (r, bearing, ric, speed, groups · q)
            return _stacked(drawn.reshape(*drawn.shape[:-1], n_rqa, nq), aggregations, -3)

        done = 0
        for bi, means in bootstrap_means(stacked, n_windows, n_boot, boot_rng, reduce=reduce):
            r = bi.shape[0]
            for f, (sl, _, x_f) in enumerate(designs):
                tables = hit_tables(np.moveaxis(means[:, :, sl], 2, -1), x_f[bi], normal_range_um)
                boot[done:done + r, f] = spec_headlines(tables, n_groups, nq).reshape(r, *shape[1:])
            done += r
    return CurveArrays(observed, null, boot)


# ---- reading the curve -----------------------------------------------------------------------------------------


def null_ranks_p(null: np.ndarray) -> np.ndarray:
    """Each null draw's own permutation p against all draws of its column: (1 + #{draws ≥ it}) / (B + 1), the
    p a data set like that draw would get (null (draw, spec); the draw itself counted, as the observed is)."""
    out = np.full(null.shape, np.nan)
    for k in range(null.shape[1]):
        col = null[:, k]
        ok = np.isfinite(col)
        b = int(ok.sum())
        if not b:
            continue
        srt = np.sort(col[ok])
        scale = np.maximum(1.0, np.abs(col[ok]))
        ge = b - np.searchsorted(srt, col[ok] - 1e-9 * scale, side="left")
        out[ok, k] = ge / b  # against the b − 1 other draws: (1 + #{others ≥}) / b, the draw itself among the ≥
    return out


def best_of(null: np.ndarray) -> np.ndarray:
    """The max-over-specifications null: per draw the best of the specifications' null headlines (draw, spec) →
    (draw,); NaN specifications left out."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a draw where every specification is NaN
        return np.nanmax(null, axis=1) if null.shape[1] else np.full(null.shape[0], np.nan)


def read_curve(observed: np.ndarray, null: np.ndarray, boot: np.ndarray, alpha: float,
               study_pct: float, tol_pp: float = MEAN_TOLERANCE_PP) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Columns per specification (observed (spec,), null (draw, spec), boot (draw, spec)): headline_pct,
    null_mean_pct, null_low_pct, null_high_pct, p, ci_low, ci_high, beyond_chance (p < α), criterion_met (within
    ``tol_pp`` of ``study_pct``) and verdict (:func:`criteria.verdict_of`); and the summary: the share beyond
    chance with its null, the best specification against the max-over-specifications null."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        null_mean = np.nanmean(null, axis=0)
    lo, hi = percentile_band(null)
    p = p_values(null, observed)
    ci_lo, ci_hi = percentile_band(boot) if boot.shape[0] else (np.full_like(observed, np.nan),) * 2
    finite = np.isfinite(observed)
    met = np.abs(observed - study_pct) <= tol_pp
    verdicts = [verdict_of(bool(m) if ok else None, float(pp), alpha) for m, ok, pp in zip(met, finite, p,
                                                                                             strict=True)]
    cols = pd.DataFrame({
        "headline_pct": observed, "null_mean_pct": null_mean, "null_low_pct": lo, "null_high_pct": hi, "p": p,
        "ci_low": ci_lo, "ci_high": ci_hi, "beyond_chance": np.where(finite, p < alpha, False),
        "criterion_met": np.where(finite, met, False), "verdict": verdicts})
    summary: dict[str, Any] = {"specifications": int(observed.size), "assessed": int(finite.sum()),
                               "alpha": float(alpha), "study_pct": float(study_pct), "tolerance_pp": float(tol_pp),
                               "permutations": int(null.shape[0]), "bootstrap": int(boot.shape[0])}
    if not finite.any():
        return cols, {**summary, "status": "not assessed: no specification has a headline"}
    if not null.shape[0]:
        return cols, {**summary, "status": "not assessed: no permutation draws"}
    share = float(np.mean(p[finite] < alpha))
    draw_share = np.mean(null_ranks_p(null[:, finite]) < alpha, axis=1)
    best_null = best_of(null[:, finite])
    best = int(np.flatnonzero(finite)[np.argmax(observed[finite])])
    best_lo, best_hi = percentile_band(best_null[:, None])
    p_best = float(p_values(best_null[:, None], observed[best:best + 1])[0])
    summary.update({
        "status": "ok",
        "headline_min_pct": float(np.nanmin(observed)), "headline_max_pct": float(np.nanmax(observed)),
        "headline_median_pct": float(np.nanmedian(observed)),
        "share_beyond_chance": share, "n_beyond_chance": int(np.sum(p[finite] < alpha)),
        "share_null_mean": float(np.mean(draw_share)),
        "share_null_high": float(np.percentile(draw_share, 95.0)),
        "p_share": float(p_values(draw_share[:, None], np.array([share]))[0]),
        "best_index": best, "best_pct": float(observed[best]),
        "best_null_mean_pct": float(np.nanmean(best_null)), "best_null_low_pct": float(best_lo[0]),
        "best_null_high_pct": float(best_hi[0]), "p_best": p_best,
        "best_criterion_met": bool(met[best]),
        "best_verdict": verdict_of(bool(met[best]), p_best, alpha),
        "n_criterion_met": int(np.sum(met & finite)),
        "n_reproduced": int(sum(v == "reproduced" for v in verdicts)),
    })
    return cols, summary


# ---- the windows under each RQA choice -----------------------------------------------------------------------


def windows_embedding(attrs: dict[str, Any], embedding: dict[str, Any]) -> tuple[int, int]:
    """(τ, m) of a recording under an embedding choice (``RQASpec.embedding_params``), from its windows file's
    attributes (its own τ and m)."""
    choice = embedding["choice"]
    if choice == "study":
        return int(embedding["tau"]), int(embedding["m"])
    if choice == "estimated_tau_m3":
        return int(attrs["tau"]), int(embedding["m"])
    if choice == "estimated":
        return int(attrs["tau"]), int(attrs["m"])
    raise ValueError(f"unknown embedding choice {choice!r}")


def specification_rqa(paths: Sequence[str | Path], settings, embedding: dict[str, Any], threads: int = 1,
                      log=None) -> xr.Dataset:
    """RQA of every window of the windows files ``paths`` (rule prepare_batch) under one RQA choice: ``settings``
    (an :class:`~bearingrqa.rqa.RQASettings`) and the embedding choice. Returns a dataset over (recording, window)
    with RR, the 12 quantifiers and ε, and per recording its bearing, ric_um, speed_hz (coordinates), τ, m and
    window count. Read ``SPEC_BLOCK_WINDOWS`` windows at a time."""
    from bearingrqa.cube import iter_row_blocks
    from bearingrqa.rqa import OUTPUTS, rqa_windows

    per, meta = [], []
    for k, path in enumerate(paths, 1):
        with xr.open_dataset(path, engine="netcdf4") as ds:
            attrs = dict(ds.attrs)
        tau, m = windows_embedding(attrs, embedding)
        blocks = [rqa_windows(block, settings, tau, m, threads)
                  for block in iter_row_blocks(path, "acc_vertical", SPEC_BLOCK_WINDOWS)]
        per.append({name: np.concatenate([b[name] for b in blocks]) for name in OUTPUTS})
        meta.append({"recording": Path(path).stem, "bearing": str(attrs["meta_bearing"]),
                     "ric_um": float(attrs["meta_ric_um"]), "speed_hz": float(attrs["meta_speed_hz"]),
                     "tau": tau, "m": m, "n_windows": len(per[-1][OUTPUTS[0]])})
        if log is not None:
            log.info("[%d/%d] %s: %d windows, tau = %d, m = %d", k, len(paths), meta[-1]["recording"],
                     meta[-1]["n_windows"], tau, m)
    n_win = max((r["n_windows"] for r in meta), default=0)
    data = {}
    for name in OUTPUTS:
        arr = np.full((len(meta), n_win), np.nan)
        for i, values in enumerate(per):
            arr[i, : values[name].size] = values[name]
        data[name] = (("recording", "window"), arr)
    for key in ("tau", "m", "n_windows"):
        data[key] = (("recording",), np.array([r[key] for r in meta], dtype=np.int32))
    return xr.Dataset(data, coords={
        "recording": [r["recording"] for r in meta], "window": np.arange(n_win),
        "bearing": ("recording", [r["bearing"] for r in meta]),
        "ric_um": ("recording", [r["ric_um"] for r in meta]),
        "speed_hz": ("recording", [r["speed_hz"] for r in meta])})


def place(parts: Sequence[xr.Dataset], cube: xr.Dataset, quantifiers: Sequence[str]) -> np.ndarray:
    """The windows' values of :func:`specification_rqa` parts in the cube's layout (bearing, ric, speed,
    quantifier, window); recordings the parts lack stay NaN."""
    bearings = [str(b) for b in cube["bearing"].values]
    rics = [float(r) for r in cube["ric"].values]
    speeds = [float(s) for s in cube["speed"].values]
    nw = cube.sizes["window"]
    out = np.full((len(bearings), len(rics), len(speeds), len(quantifiers), nw), np.nan)
    for ds in parts:
        stack = np.stack([ds[q].values for q in quantifiers], axis=1)  # recording, q, window
        k = min(nw, ds.sizes["window"])
        for i in range(ds.sizes["recording"]):
            idx = (bearings.index(str(ds["bearing"].values[i])), rics.index(float(ds["ric_um"].values[i])),
                   speeds.index(float(ds["speed_hz"].values[i])))
            out[idx][:, :k] = stack[i, :, :k]
    return out


# ---- the whole curve -----------------------------------------------------------------------------------------


def specification_curve(cube: xr.Dataset, rqa_values: dict[str, np.ndarray | None], grid: SpecificationSettings,
                        sensitivity: SensitivitySettings, alpha: float, n_perm: int, n_boot: int, seed: int,
                        quantifiers: Sequence[str] = TABLE_QUANTIFIERS) -> tuple[pd.DataFrame, xr.Dataset,
                                                                                 dict[str, Any]]:
    """The specification curve of an experiment cube. ``rqa_values``: per RQA choice id its windows' values
    (bearing, ric, speed, quantifier, window; :func:`place`), or None for the run's own RQA (the cube's values).

    Returns the table (one row per specification: its choices, headline_pct, null_mean_pct, null_low_pct,
    null_high_pct, p, ci_low, ci_high, beyond_chance, criterion_met, verdict), a dataset of the draws (``null_pct``,
    ``bootstrap_pct`` (draw, spec), ``best_null_pct`` (draw)) and the summary (:func:`read_curve`, with the best
    specification's choices)."""
    quantifiers = [q for q in quantifiers if q in cube]
    if np.any(np.diff(cube["ric"].values.astype(float)) <= 0):
        cube = cube.sortby("ric")
    table = grid.table()
    nb, n_ric = cube.sizes["bearing"], cube.sizes["ric"]
    fit_b, fit_a = fit_names(n_ric, sensitivity.middle_fit_clearances)
    table["fit"] = table["fit"].map({"middle": fit_b, "all": fit_a})
    reason = assessment_reason(nb, n_ric)
    rqa_ids = list(dict.fromkeys(table["rqa_spec"]))
    fits = list(dict.fromkeys(table["fit"]))
    bases = list(dict.fromkeys(table["basis"]))
    aggs = list(dict.fromkeys(table["aggregation"]))
    k = len(table)
    observed = np.full(k, np.nan)
    null = np.full((n_perm, k), np.nan)
    boot = np.full((n_boot, k), np.nan)
    if reason is None:
        own = window_values(cube, quantifiers)
        values = np.stack([own if rqa_values.get(i) is None else rqa_values[i] for i in rqa_ids])
        n_win = (cube["n_windows"].transpose("bearing", "ric", "speed").values if "n_windows" in cube
                 else np.isfinite(own).any(axis=3).sum(axis=-1))
        n_win = np.where(np.isfinite(n_win), n_win, 0).astype(int)
        x_all = clearance_x(cube)
        x = x_all[..., [list(BASES).index(b) for b in bases]]
        positions = {fit_b: middle_slice(n_ric, sensitivity.middle_fit_clearances), fit_a: slice(0, n_ric)}
        arrays = curve_arrays(values, n_win, x, [positions[f] for f in fits], aggs, sensitivity.normal_range_um,
                              n_perm, n_boot, rng(seed, 1), rng(seed, 2))
        idx = (table["fit"].map(fits.index).to_numpy(), table["basis"].map(bases.index).to_numpy(),
               table["rqa_spec"].map(rqa_ids.index).to_numpy(), table["aggregation"].map(aggs.index).to_numpy())
        observed = arrays.observed[idx]
        null = arrays.null[(slice(None), *idx)]
        boot = arrays.boot[(slice(None), *idx)]
    study_pct = float(study_table_7_10()["mean"].mean())  # 73.3 %, as the sensitivity page
    cols, summary = read_curve(observed, null, boot, alpha, study_pct)
    cols.index = table.index
    out = pd.concat([table, cols], axis=1)
    if reason is not None:
        out["verdict"] = NOT_ASSESSED
        summary["status"] = reason
    summary.update({"seed": int(seed), "fits": fits, "rqa_specs": rqa_ids,
                    "reused_rqa": [i for i in rqa_ids if rqa_values.get(i) is None],
                    "normal_range_um": list(sensitivity.normal_range_um), "choices": list(SPEC_CHOICES),
                    "data_source": cube.attrs.get("data_source", "unknown")})
    if summary.get("status") == "ok":
        best = out.iloc[summary.pop("best_index")]
        summary["best_spec"] = int(best.name)
        summary["best_choices"] = {c: _plain(best[c]) for c in (*SPEC_CHOICES, "epsilon_std")}
    summary.pop("best_index", None)
    draws = xr.Dataset(
        {"null_pct": (("draw", "spec"), null, {"units": "%", "long_name": "permutation null of the headline"}),
         "bootstrap_pct": (("boot", "spec"), boot, {"units": "%", "long_name": "bootstrap of the headline"}),
         "best_null_pct": (("draw",), best_of(null),
                           {"units": "%", "long_name": "max over specifications of one permutation draw"})},
        coords={"spec": out.index.values, "draw": np.arange(n_perm), "boot": np.arange(n_boot)})
    draws.attrs.update({"status": summary["status"], "seed": int(seed), "alpha": float(alpha),
                        "null_definition": "one set of random keys per draw and (bearing, speed) orders the "
                                           "clearances of every specification (fit (b): the order of its middle "
                                           "clearances' keys); p = (1 + #{null >= observed}) / (B + 1)"})
    return out, draws, summary


def _plain(v):
    if isinstance(v, (np.floating, float)):
        return None if not np.isfinite(v) else float(v)
    if isinstance(v, np.integer):
        return int(v)
    return v


def summary_line(summary: dict[str, Any]) -> str:
    """The curve in one sentence (the robustness page's summary and the index)."""
    if summary.get("status") != "ok":
        return f"Specification curve: {summary.get('status')}."
    b = summary["best_choices"]
    level = (f"RR {b['rate']:g}" if b["threshold"] == "rate" else f"ε = {b['epsilon_std']:g} σ")
    return (f"Specification curve ({summary['specifications']} specifications): the headline ranges "
            f"{summary['headline_min_pct']:.1f}–{summary['headline_max_pct']:.1f} % (study {summary['study_pct']:.1f} "
            f"%); {summary['n_beyond_chance']} of {summary['assessed']} beyond chance at α = {summary['alpha']:g} "
            f"({100 * summary['share_beyond_chance']:.0f} %, chance {100 * summary['share_null_mean']:.0f} %, "
            f"p = {summary['p_share']:.3g}); best {summary['best_pct']:.1f} % ({level}, {b['embedding']} embedding, "
            f"{b['norm']} norm, {b['fit']}, {b['basis']}, window {b['aggregation']}) against the best of "
            f"{summary['assessed']} on permuted data {summary['best_null_mean_pct']:.1f} % (95 % band "
            f"{summary['best_null_low_pct']:.1f}–{summary['best_null_high_pct']:.1f} %), p = {summary['p_best']:.3g}: "
            f"{summary['best_verdict']}; {summary['n_criterion_met']} within {summary['tolerance_pp']:g} pp of the "
            f"study's value.")
