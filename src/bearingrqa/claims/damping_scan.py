"""Damping-law scan (issue 13): which damping laws give the study's bifurcation reading?

The damping is the model's one assumption without numbers (SPEC §2: c = c0 (1 − k_ric RIC/ric_ref)
(1 + k_f (f_s − f_ref)/f_span), default c0 = 300 N·s/m, k_ric = 0.5). Each point of a grid over c0 and k_ric (and,
optionally, the vertical load F_y and a factor on both waviness amplitudes) is a model sweep over RIC at the scan's
speeds, run through the model's own preprocessing and RQA, and scored by the three statistics of the model page's
verdicts (:mod:`bearingrqa.robustness.model_statistics`) with their permutation chance levels. The scan's clearances
are taken evenly from the model sweep's own grid (``ric_points`` at most), so its default point repeats cases of
the main sweep; each speed records at least enough revolutions for one analysis window.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.claims.settings import SCAN_AXES, DampingScanSettings
from bearingrqa.robustness import MODEL_STATISTICS, criterion_met, model_null, model_shares, three_way_verdict

SCAN_AXIS_UNITS = {"c0_Ns_per_m": "N s/m", "k_ric": "1", "force_y_N": "N", "waviness_scale": "1"}
SCAN_AXIS_LABELS = {"c0_Ns_per_m": "damping c0 (N·s/m)", "k_ric": "clearance slope k_ric (1)",
               "force_y_N": "vertical load F_y (N)", "waviness_scale": "waviness amplitude factor (1)"}
#: Samples for the embedding step in fixed mode: it returns the configured τ, m whatever this is (the FNN curve it
#: also computes for the reports is not used by the scan), so the scan keeps it short.
FIXED_MODE_HEAD_SAMPLES = 500


def point_config(config: dict[str, Any], point: dict[str, float], revolutions: int) -> dict[str, Any]:
    """A copy of ``config`` with the point's damping c0 and k_ric, load F_y, waviness amplitudes × factor and the
    scan's revolutions."""
    cfg = copy.deepcopy(config)
    model = cfg["model"]
    model["damping"].update(c0_Ns_per_m=float(point["c0_Ns_per_m"]), k_ric=float(point["k_ric"]))
    model["force_y_N"] = float(point["force_y_N"])
    for key in ("inner_amplitude_um", "outer_amplitude_um"):
        model["waviness"][key] = float(model["waviness"][key]) * float(point["waviness_scale"])
    model["integration"]["revolutions"] = int(revolutions)
    return cfg


def revolutions_for(config: dict[str, Any], speed_hz: float, revolutions: int) -> int:
    """At least ``revolutions``, and enough for one analysis window of ``preprocessing.window_samples``."""
    rate = float(config["model"]["integration"]["sensor_rate_hz"])
    need = math.ceil(int(config["preprocessing"]["window_samples"]) * speed_hz / rate - 1e-9)
    return max(int(revolutions), need)


def simulate_point(config: dict[str, Any], point: dict[str, float], settings: DampingScanSettings,
                   evidence_draws: int = 0, rng: np.random.Generator | None = None
                   ) -> tuple[np.ndarray, np.ndarray, list[str], xr.Dataset | None]:
    """Spread of the Poincaré points of ÿ (speed, ric; m/s²), the window means of the model quantifiers
    (quantifier, speed, ric), their names and (with ``evidence_draws``) the point's model evidence for the claims
    ledger (:func:`bearingrqa.claims.evidence.model_evidence`), through :func:`simulate_sweep`,
    :func:`model_windows` and :func:`model_rqa` exactly as the main model branch."""
    from bearingrqa.claims.evidence import model_evidence
    from bearingrqa.experiment import Preprocessing, model_rqa, model_windows
    from bearingrqa.model import simulate_sweep
    from bearingrqa.robustness import MINIMA_QUANTIFIERS, poincare_spread
    from bearingrqa.rqa import EmbeddingSettings, RQASettings

    spreads, means, sims, rqas = [], [], [], []
    quants: list[str] = []
    for speed in settings.speeds_hz:
        cfg = point_config(config, point, revolutions_for(config, speed, settings.revolutions))
        sim = simulate_sweep(cfg, speed, settings.ric_um)
        spreads.append(poincare_spread(sim["poincare_ay"].values))
        embedding = EmbeddingSettings.from_config(cfg, "model")
        head = int(cfg["embedding"]["estimate_max_samples"])
        if embedding.mode == "fixed":  # τ, m are the configured ones: only the FNN diagnostic curve needs samples
            head = min(head, FIXED_MODE_HEAD_SAMPLES)
        windows = model_windows(sim, Preprocessing.from_config(cfg), embedding, head)
        rqa = model_rqa(windows, RQASettings.from_config(cfg))
        quants = [q for q in MINIMA_QUANTIFIERS if q in rqa]
        means.append(np.stack([rqa[q].mean("window", skipna=True).sel(speed=speed).values for q in quants]))
        if evidence_draws:
            sims.append(sim.drop_vars([v for v in sim.data_vars if v.startswith("poincare_v")]))
            rqas.append(rqa[quants])
    evidence = None
    if evidence_draws:
        rqa_all = xr.concat(rqas, dim="speed", join="outer") if len(rqas) > 1 else rqas[0]
        evidence = model_evidence(sims, rqa_all, evidence_draws, rng if rng is not None else np.random.default_rng())
    return np.stack(spreads), np.stack(means, axis=1), quants, evidence


def score_point(ric_um: np.ndarray, spread: np.ndarray, means: np.ndarray, n_perm: int, rng: np.random.Generator,
                alpha: float) -> dict[str, Any]:
    """The three statistics of a point with their chance levels, criteria and three-way verdicts."""
    observed = model_shares(ric_um, spread, means)
    nulls = model_null(ric_um, spread, means, n_perm, rng)
    out: dict[str, Any] = {"ratio": observed["ratio"], "step_um": observed["step_um"]}
    for key in MODEL_STATISTICS:
        share = float(observed[key])
        met = bool(criterion_met(key, share)) if np.isfinite(share) else None
        null = nulls.get(key)
        p = null.p_value if null is not None else np.nan
        verdict = "not assessed" if met is None else ("reproduced" if met else "not reproduced")
        out[key] = {"share": share, "criterion_met": met, "p_value": p,
                    "null_mean": null.null_mean if null is not None else np.nan,
                    "chance_pass": null.chance_pass if null is not None else np.nan,
                    "verdict": three_way_verdict(verdict, p, alpha)}
    return out


def scan(config: dict[str, Any], points: pd.DataFrame, settings: DampingScanSettings,
         rng: Callable[[int], np.random.Generator],
         progress: Callable[[int, dict[str, float], float], None] | None = None,
         claim_settings=None) -> xr.Dataset:
    """Simulate and score every point of ``points`` (rows of :meth:`DampingScanSettings.grid`); dims ``point`` and
    ``speed``. ``rng(point)`` gives each point's generator of its permutations; ``progress(point, values,
    seconds)`` is called after each point. With ``claim_settings`` (:class:`~bearingrqa.claims.registry.
    ClaimSettings`) every model-class claim of the ledger is also evaluated at each point (dims ``claim``,
    ``draw``) with the roughness of its model RQA."""
    from bearingrqa.claims.across_laws import point_claims
    from bearingrqa.claims.evidence import rqa_roughness
    from bearingrqa.claims.registry import ClaimData

    rics = np.asarray(settings.ric_um, dtype=float)
    records = []
    for idx, row in points.iterrows():
        t0 = time.perf_counter()
        point = row.to_dict()
        gen = rng(int(idx))
        draws = claim_settings.permutations if claim_settings is not None else 0
        spread, means, _, evidence = simulate_point(config, point, settings, draws, gen)
        record = score_point(rics, spread, means, settings.permutations, gen, settings.alpha)
        if evidence is not None:
            record["claims"] = point_claims(ClaimData(model=evidence), claim_settings, int(idx))
            record["roughness"] = rqa_roughness(evidence)
        records.append((idx, record))
        if progress is not None:
            progress(int(idx), point, time.perf_counter() - t0)
    return scan_dataset(points, records, settings)


def scan_dataset(points: pd.DataFrame, records: Sequence[tuple[int, dict[str, Any]]],
                 settings: DampingScanSettings) -> xr.Dataset:
    """The scored points as a dataset: per point the axes' values, per (point, statistic) the share, p, null mean,
    chance of the criterion, criterion and verdict, per (point, speed) the spread ratio and the step (µm)."""
    idx = [i for i, _ in records]
    keys = list(MODEL_STATISTICS)

    def field(name):
        return np.array([[rec[k][name] for k in keys] for _, rec in records], dtype=object if name == "verdict"
                        else float)

    met = np.array([[np.nan if rec[k]["criterion_met"] is None else float(rec[k]["criterion_met"]) for k in keys]
                    for _, rec in records])
    ds = xr.Dataset(
        {
            "share": (("point", "statistic"), field("share"), {"units": "1", "long_name": "the verdict's statistic"}),
            "p_value": (("point", "statistic"), field("p_value"),
                        {"units": "1", "long_name": "one-sided permutation p along the clearance axis"}),
            "null_mean": (("point", "statistic"), field("null_mean"), {"units": "1", "long_name": "null mean share"}),
            "chance_pass": (("point", "statistic"), field("chance_pass"),
                            {"units": "1", "long_name": "share of null draws meeting the criterion"}),
            "criterion_met": (("point", "statistic"), met, {"units": "1", "long_name": "1 met, 0 not, NaN n/a"}),
            "verdict": (("point", "statistic"), field("verdict").astype(str)),
            "spread_ratio": (("point", "speed"), np.array([rec["ratio"] for _, rec in records], dtype=float),
                             {"units": "1", "long_name": "median spread RIC ≥ 30 µm / median spread 5–30 µm"}),
            "step_um": (("point", "speed"), np.array([rec["step_um"] for _, rec in records], dtype=float),
                        {"units": "µm", "long_name": "single-step location of the spread"}),
        },
        coords={"point": idx, "statistic": keys, "speed": ("speed", list(settings.speeds_hz), {"units": "Hz"}),
                **{a: ("point", points.loc[idx, a].to_numpy(float), {"units": SCAN_AXIS_UNITS[a]}) for a in SCAN_AXES}},
    )
    if all("claims" in rec for _, rec in records):
        from bearingrqa.claims.catalogue import MODEL_CLAIMS

        def claim_field(name):
            return np.stack([rec["claims"][name] for _, rec in records])

        ds["claim_met"] = (("point", "claim"), claim_field("met"), {"units": "1", "long_name": "criterion met"})
        ds["claim_reproduced"] = (("point", "claim"), claim_field("reproduced"),
                                  {"units": "1", "long_name": "verdict 'reproduced' (criterion met beyond chance)"})
        ds["claim_p"] = (("point", "claim"), claim_field("p").astype(float), {"units": "1"})
        ds["claim_verdict"] = (("point", "claim"), claim_field("verdict").astype(str))
        ds["claim_null_met"] = (("point", "claim", "draw"), claim_field("null_met").astype(np.int8),
                                {"units": "1", "long_name": "criterion met by a null draw"})
        ds["roughness"] = (("point",), np.array([rec["roughness"] for _, rec in records]),
                           {"units": "1", "long_name": "mean |second difference| over RIC of the model RQA means "
                                                       "relative to their mean"})
        ds = ds.assign_coords(claim=list(MODEL_CLAIMS))
    ds.attrs.update({
        "ric_um": " ".join(f"{r:g}" for r in settings.ric_um), "revolutions_min": settings.revolutions,
        "permutations": settings.permutations, "alpha": settings.alpha,
        "statistics": "; ".join(f"{k}: {s} — {c}" for k, (s, c) in MODEL_STATISTICS.items()),
    })
    return ds


def gather(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """The scan's parts as one dataset, points in grid order, with ``all_three`` (every criterion met) and
    ``all_three_beyond_chance`` (every verdict 'reproduced')."""
    ds = xr.concat(list(parts), dim="point", data_vars="minimal", coords="different", compat="equals",
                   combine_attrs="override").sortby("point")
    for var in ds.variables.values():  # the first part's string width would truncate the others' verdicts
        var.encoding = {}
    met = ds["criterion_met"].fillna(0).astype(bool).all("statistic")
    ds["all_three"] = met.astype(int).assign_attrs(units="1", long_name="all three criteria met")
    ds["all_three_beyond_chance"] = (ds["verdict"] == "reproduced").all("statistic").astype(int).assign_attrs(
        units="1", long_name="all three verdicts 'reproduced' (criterion met, p < alpha)")
    return ds


def scan_table(ds: xr.Dataset) -> pd.DataFrame:
    """The table behind the phase diagrams: one row per point (axes, then share / p / verdict per statistic)."""
    df = pd.DataFrame({a: ds[a].values for a in SCAN_AXES}, index=pd.Index(ds["point"].values, name="point"))
    for key in ds["statistic"].values:
        sel = ds.sel(statistic=key)
        df[f"{key}_share"] = sel["share"].values
        df[f"{key}_p"] = sel["p_value"].values
        df[f"{key}_chance_pass"] = sel["chance_pass"].values
        df[f"{key}_verdict"] = sel["verdict"].values
    df["all_three"] = ds["all_three"].values
    df["all_three_beyond_chance"] = ds["all_three_beyond_chance"].values
    return df


def region_text(ds: xr.Dataset, beyond_chance: bool = False) -> str:
    """The scan points where all three model verdicts hold, in words (or 'none of the N points')."""
    flag = ds["all_three_beyond_chance" if beyond_chance else "all_three"].values.astype(bool)
    if not flag.any():
        return f"none of the {flag.size} points"
    axes = [a for a in SCAN_AXES if np.unique(ds[a].values).size > 1 or a in SCAN_AXES[:2]]
    pts = [", ".join(f"{a}={ds[a].values[i]:g}" for a in axes) for i in np.flatnonzero(flag)]
    return f"{flag.sum()} of {flag.size} points: " + "; ".join(pts)
