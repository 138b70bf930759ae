"""The model family (issue 29, SPEC §17): every model-class claim of the ledger at every point of a Morris design
over the model's plausible readings.

A point is a structural reading (:data:`~bearingrqa.claims.settings.FAMILY_READINGS`) with values of the continuous
inputs (:data:`~bearingrqa.claims.settings.FAMILY_INPUTS`). Each point is a model sweep over the family's
clearances at its speeds, run through the model's own preprocessing and RQA exactly as the main model branch, turned
into the ledger's model evidence (:func:`bearingrqa.claims.evidence.model_evidence`) and judged by the ledger
itself (:func:`bearingrqa.claims.ledger.evaluate`): one mechanism for the main sweep and the family. Each speed
records at least ``revolutions`` revolutions and enough for one analysis window. The analysis of the gathered
points (best point, max-over-design null, Morris indices) is :mod:`bearingrqa.claims.family_analysis`.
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

from bearingrqa.claims import criteria as K
from bearingrqa.claims.catalogue import MODEL_CLAIMS
from bearingrqa.claims.evidence import model_evidence, rqa_roughness
from bearingrqa.claims.ledger import evaluate
from bearingrqa.claims.registry import ClaimData
from bearingrqa.claims.settings import (
    FAMILY_INPUT_UNITS,
    FAMILY_INPUTS,
    FAMILY_READINGS,
    ClaimSettings,
    ModelFamilySettings,
)

#: Samples for the embedding step in fixed mode: it returns the configured τ, m whatever this is (the FNN curve it
#: also computes for the reports is not used by the family), so the family keeps it short.
FIXED_MODE_HEAD_SAMPLES = 500


def point_config(config: dict[str, Any], point: dict[str, Any], revolutions: int) -> dict[str, Any]:
    """A copy of ``config`` at a family point: its reading's fixed values, the damping c0, k_ric, k_f, the mass, the
    load F_y, both waviness amplitudes × ``waviness_scale``, the unbalance × ``unbalance_scale``, K ×
    ``stiffness_scale`` and the family's revolutions."""
    cfg = copy.deepcopy(config)
    model = cfg["model"]
    fixed = FAMILY_READINGS[str(point.get("reading", "spec"))]
    if "waviness_angle" in fixed:
        model["waviness"]["angle"] = fixed["waviness_angle"]
    if "row2_clearance_ratio" in fixed:
        model["row2_clearance_ratio"] = float(fixed["row2_clearance_ratio"])
    model["damping"].update({k: float(point[k]) for k in ("c0_Ns_per_m", "k_ric", "k_f")})
    model["mass_kg"] = float(point["mass_kg"])
    model["force_y_N"] = float(point["force_y_N"])
    for key in ("inner_amplitude_um", "outer_amplitude_um"):
        model["waviness"][key] = float(model["waviness"][key]) * float(point["waviness_scale"])
    ecc = model["eccentricity"]
    ecc["values_um"] = [float(v) * float(point["unbalance_scale"]) for v in ecc["values_um"]]
    model["load_deflection_factor"] = float(model["load_deflection_factor"]) * float(point["stiffness_scale"])
    model["integration"]["revolutions"] = int(revolutions)
    return cfg


def revolutions_for(config: dict[str, Any], speed_hz: float, revolutions: int) -> int:
    """At least ``revolutions``, and enough for one analysis window of ``preprocessing.window_samples``."""
    rate = float(config["model"]["integration"]["sensor_rate_hz"])
    need = math.ceil(int(config["preprocessing"]["window_samples"]) * speed_hz / rate - 1e-9)
    return max(int(revolutions), need)


def simulate_point(config: dict[str, Any], point: dict[str, Any], settings: ModelFamilySettings, draws: int,
                   rng: np.random.Generator) -> xr.Dataset:
    """The model evidence of one point (:func:`~bearingrqa.claims.evidence.model_evidence`, ``draws`` null draws)
    through :func:`simulate_sweep`, :func:`model_windows` and :func:`model_rqa` exactly as the main model branch."""
    from bearingrqa.experiment import Preprocessing, model_rqa, model_windows
    from bearingrqa.model import simulate_sweep
    from bearingrqa.robustness import MINIMA_QUANTIFIERS
    from bearingrqa.rqa import EmbeddingSettings, RQASettings

    sims, rqas = [], []
    for speed in settings.speeds_hz:
        cfg = point_config(config, point, revolutions_for(config, speed, settings.revolutions))
        sim = simulate_sweep(cfg, speed, settings.ric_um)
        embedding = EmbeddingSettings.from_config(cfg, "model")
        head = int(cfg["embedding"]["estimate_max_samples"])
        if embedding.mode == "fixed":  # τ, m are the configured ones: only the FNN diagnostic curve needs samples
            head = min(head, FIXED_MODE_HEAD_SAMPLES)
        windows = model_windows(sim, Preprocessing.from_config(cfg), embedding, head)
        rqa = model_rqa(windows, RQASettings.from_config(cfg))
        sims.append(sim.drop_vars([v for v in sim.data_vars if v.startswith("poincare_v")]))
        rqas.append(rqa[[q for q in MINIMA_QUANTIFIERS if q in rqa]])
    rqa_all = xr.concat(rqas, dim="speed", join="outer") if len(rqas) > 1 else rqas[0]
    return model_evidence(sims, rqa_all, draws, rng)


def point_claims(data: ClaimData, settings: ClaimSettings, key: int = 0) -> dict[str, np.ndarray]:
    """The model-class claims at one point: ``met`` (claim; 1/0/NaN), ``reproduced`` (claim; 1/0), ``p``, ``margin``
    (the relative margin, :func:`~bearingrqa.claims.criteria.margin`), ``verdict`` and ``null_met`` (claim, draw; a
    claim without a null repeats its observed criterion, an exact chance is drawn as Bernoulli)."""
    _, outs = evaluate(data, settings, MODEL_CLAIMS)
    b = settings.permutations
    met = np.array([np.nan if o.criterion_met is None else float(o.criterion_met) for o in outs.values()])
    null = np.empty((len(outs), b))
    rng = settings.rng("family-exact", key)  # the exact chances' Bernoulli draws, each point its own
    for k, o in enumerate(outs.values()):
        if o.null_met is not None and o.null_met.size == b:
            null[k] = o.null_met
        elif np.isfinite(o.chance_pass) and o.n_null == 0:
            null[k] = rng.random(b) < o.chance_pass
        else:
            null[k] = 0.0 if np.isnan(met[k]) else met[k]
    return {"met": met, "reproduced": np.array([float(o.verdict == K.REPRODUCED) for o in outs.values()]),
            "p": np.array([o.p_value for o in outs.values()]), "null_met": null,
            "margin": np.array([K.margin(o)[1] for o in outs.values()]),
            "verdict": np.array([o.verdict for o in outs.values()], dtype=object)}


def simulate_points(config: dict[str, Any], points: pd.DataFrame, settings: ModelFamilySettings, draws: int,
                    rng: Callable[[int], np.random.Generator],
                    progress: Callable[[int, dict[str, Any], float], None] | None = None) -> xr.Dataset:
    """The model evidence of every point of ``points`` (rows of :meth:`ModelFamilySettings.design`) stacked along
    ``point``, with the readings and inputs as point coordinates: what the claims are judged on, so a tolerance of
    the claims reruns :func:`judge_points` and no simulation. ``rng(point)`` gives each point's generator of its
    ``draws`` null draws; ``progress(point, values, seconds)`` is called after each point."""
    evidence = []
    for idx, row in points.iterrows():
        t0 = time.perf_counter()
        point = row.to_dict()
        evidence.append(simulate_point(config, point, settings, draws, rng(int(idx))).expand_dims(point=[int(idx)]))
        if progress is not None:
            progress(int(idx), point, time.perf_counter() - t0)
    ds = xr.concat(evidence, dim="point", join="outer")
    return ds.assign_coords(reading=("point", points["reading"].astype(str).to_numpy()),
                            trajectory=("point", points["trajectory"].to_numpy(int)),
                            **{a: ("point", points[a].to_numpy(float), {"units": FAMILY_INPUT_UNITS[a]})
                               for a in FAMILY_INPUTS})


def judge_points(evidence: xr.Dataset, settings: ModelFamilySettings, claim_settings: ClaimSettings) -> xr.Dataset:
    """Every model-class claim of the ledger at every point of ``evidence`` (:func:`simulate_points`, or their
    parts gathered), with the roughness of its model RQA and its RMS of ÿ (S4, S5)."""
    coords = ["reading", "trajectory", *FAMILY_INPUTS]
    points = pd.DataFrame({c: evidence[c].values for c in coords},
                          index=pd.Index(evidence["point"].values, name="point"))
    records = []
    for k, idx in enumerate(points.index):
        ev = evidence.isel(point=k).drop_vars(["point", *coords])
        record = point_claims(ClaimData(model=ev), claim_settings, int(idx))
        record["roughness"] = rqa_roughness(ev)
        record["rms_ay"] = ev["rms_ay"].values
        records.append(record)
    return points_dataset(points, records, settings)


def run_points(config: dict[str, Any], points: pd.DataFrame, settings: ModelFamilySettings,
               claim_settings: ClaimSettings, rng: Callable[[int], np.random.Generator],
               progress: Callable[[int, dict[str, Any], float], None] | None = None) -> xr.Dataset:
    """Simulate and judge ``points`` in one go (:func:`simulate_points`, then :func:`judge_points`)."""
    evidence = simulate_points(config, points, settings, claim_settings.permutations, rng, progress)
    return judge_points(evidence, settings, claim_settings)


def points_dataset(points: pd.DataFrame, records: Sequence[dict[str, Any]], settings: ModelFamilySettings,
                   claims: Sequence[str] = MODEL_CLAIMS) -> xr.Dataset:
    """The judged points: dims ``point``, ``claim`` (``claims``, the order of :func:`point_claims`), ``draw`` (and
    ``speed``, ``ric`` of the RMS of ÿ, which S5 compares between readings); readings and inputs as point
    coordinates."""
    def field(name, dtype=float):
        return np.stack([rec[name] for rec in records]).astype(dtype)

    idx = points.index.to_numpy()
    ds = xr.Dataset(
        {
            "claim_met": (("point", "claim"), field("met"), {"units": "1", "long_name": "criterion met (NaN n/a)"}),
            "claim_reproduced": (("point", "claim"), field("reproduced"),
                                 {"units": "1", "long_name": "verdict 'reproduced' (criterion met beyond chance)"}),
            "claim_p": (("point", "claim"), field("p"), {"units": "1"}),
            "claim_margin": (("point", "claim"), field("margin"),
                             {"units": "1", "long_name": "relative margin of the statistic to its bound"}),
            "claim_verdict": (("point", "claim"), field("verdict", str)),
            "claim_null_met": (("point", "claim", "draw"), field("null_met", np.int8),
                               {"units": "1", "long_name": "criterion met by a null draw"}),
            "roughness": (("point",), np.array([rec["roughness"] for rec in records], dtype=float),
                          {"units": "1", "long_name": "mean |second difference| over RIC of the model RQA means "
                                                      "relative to their mean"}),
            "rms_ay": (("point", "speed", "ric"), field("rms_ay"), {"units": "m/s2", "long_name": "RMS of ÿ"}),
        },
        coords={"point": idx, "claim": list(claims),
                "speed": ("speed", list(settings.speeds_hz), {"units": "Hz"}),
                "ric": ("ric", list(settings.ric_um), {"units": "um"}),
                "reading": ("point", points["reading"].astype(str).to_numpy()),
                "trajectory": ("point", points["trajectory"].to_numpy(int)),
                **{a: ("point", points[a].to_numpy(float), {"units": FAMILY_INPUT_UNITS[a]}) for a in FAMILY_INPUTS}},
    )
    ds.attrs.update({"ric_um": " ".join(f"{r:g}" for r in settings.ric_um), "revolutions_min": settings.revolutions,
                     "levels": settings.levels, "alpha": settings.alpha,
                     "readings": " ".join(f"{k}:{r}" for k, r in settings.readings),
                     "inputs": "; ".join(f"{n} {lo:g}–{hi:g}" for n, lo, hi in settings.inputs)})
    return ds


def gather(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """The family's parts (evidence of :func:`simulate_points`, or judged points) as one dataset, in design order."""
    ds = xr.concat(list(parts), dim="point", data_vars="minimal", coords="different", compat="equals",
                   combine_attrs="override").sortby("point")
    for var in ds.variables.values():  # the first part's string width would truncate the others' verdicts
        var.encoding = {}
    return ds


def calibrated_point(summary: dict[str, Any]) -> dict[str, Any]:
    """The family's best point (:func:`~bearingrqa.claims.family_analysis.family_summary`) as a point of
    :func:`point_config`: its reading and inputs."""
    return {"reading": summary["best_reading"], **{a: float(v) for a, v in summary["best_inputs"].items()}}


def calibrated_settings(config: dict[str, Any], settings: ModelFamilySettings) -> ModelFamilySettings:
    """The family's settings widened to the main model branch: the sweep's clearances and speeds and its
    revolutions, so the calibrated model is judged on the same evidence as the default one."""
    import dataclasses

    from bearingrqa.model import ric_values_um

    model = config["model"]
    return dataclasses.replace(settings, ric_um=tuple(float(r) for r in ric_values_um(model["sweep"])),
                               speeds_hz=tuple(float(s) for s in model["sweep"]["speeds_hz"]),
                               revolutions=int(model["integration"]["revolutions"]))


def calibrated_model(config: dict[str, Any], summary: dict[str, Any], claim_settings: ClaimSettings
                     ) -> tuple[pd.DataFrame, dict[str, K.Outcome]]:
    """The calibrated model (target ``calibrated``): the model evidence of the family's best point on the main
    sweep (:func:`calibrated_settings`), its model claims judged by the ledger with the fragility check, as the
    default model's are: the ledger's table and outcomes."""
    wide = calibrated_settings(config, ModelFamilySettings.from_config(config))
    evidence = simulate_point(config, calibrated_point(summary), wide, claim_settings.permutations,
                              claim_settings.rng("model-evidence"))
    return evaluate(ClaimData(model=evidence), claim_settings, MODEL_CLAIMS, judge_fragility=True)
