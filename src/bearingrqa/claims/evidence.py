"""The model's evidence for the claims ledger: one small dataset per model run (the main sweep, or one point of the
damping-law scan), so every model-class claim is evaluated the same way on both.

Dims ``speed`` (Hz), ``ric`` (µm), ``revolution``, ``quantifier``, ``window``, ``draw``. Variables: the Poincaré
points of ÿ and ẍ (m/s², at the integration rate) and their spread (max − min); of the sensor series (anti-aliased,
1562.5 Hz) the peak-to-peak range and the RMS, and of ÿ (what the orbit claim M7 reads) the spread once per
revolution (the section of the series itself) and of as many values at random instants (the periodicity null,
``draw``); the damping used (N·s/m) and the model RQA (quantifier, speed, ric, window).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from bearingrqa.robustness import MINIMA_QUANTIFIERS, poincare_spread


def _at(time_s: np.ndarray, series: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Linear interpolation of every row of ``series`` (ric, time) at the instants ``t`` (any shape, within the
    series): (ric, *t.shape)."""
    k = np.clip(np.searchsorted(time_s, t, side="right") - 1, 0, time_s.size - 2)
    w = (t - time_s[k]) / (time_s[k + 1] - time_s[k])
    return series[:, k] * (1.0 - w) + series[:, k + 1] * w


def section_spread(time_s: np.ndarray, series: np.ndarray, period_s: float) -> tuple[np.ndarray, int]:
    """Spread (max − min) of each series (ric, time) sampled once per period (linear interpolation at t_0 + k T),
    and the number of section points: the Poincaré section of the sensor series itself."""
    values = _at(time_s, series, np.arange(time_s[0], time_s[-1], period_s))
    return values.max(-1) - values.min(-1), values.shape[-1]


def random_spread(time_s: np.ndarray, series: np.ndarray, n_points: int, n_draws: int,
                  rng: np.random.Generator) -> np.ndarray:
    """Spread of ``n_points`` values of each series (ric, time) at random instants (interpolated): (draw, ric), the
    periodicity null of :func:`section_spread`."""
    values = _at(time_s, series, rng.uniform(time_s[0], time_s[-1], (n_draws, n_points)))  # ric, draw, point
    return (values.max(-1) - values.min(-1)).T


def model_evidence(sims: Sequence[xr.Dataset], rqa: xr.Dataset | None, n_draws: int,
                   rng: np.random.Generator, quantifiers: Sequence[str] = MINIMA_QUANTIFIERS) -> xr.Dataset:
    """The evidence dataset of simulation cubes (one per speed: ``simulate_sweep``, dims ric, time, revolution)
    and their model RQA cube (ric, speed, window; None: no RQA variables)."""
    sims = sorted(sims, key=lambda s: float(s.attrs["speed_hz"]))
    speeds = np.array([float(s.attrs["speed_hz"]) for s in sims])
    rics = sims[0]["ric"].values.astype(float)
    nrev = min(s.sizes["revolution"] for s in sims)
    out: dict[str, list] = {k: [] for k in ("poincare_ay", "poincare_ax", "range_ay", "range_ax", "rms_ay", "rms_ax",
                                            "random_spread_ay", "section_spread_ay", "damping")}
    for s in sims:
        if not np.allclose(s["ric"].values, rics):
            raise ValueError("simulation cubes have different RIC grids")
        for axis, var in (("ay", "acc_vertical"), ("ax", "acc_horizontal")):
            series = s[var].values
            out[f"poincare_{axis}"].append(s[f"poincare_{axis}"].values[:, :nrev])
            out[f"range_{axis}"].append(series.max(-1) - series.min(-1))
            out[f"rms_{axis}"].append(np.sqrt(np.mean(series**2, axis=-1)))
        time_s, series = s["time"].values, s["acc_vertical"].values  # the orbit claim (M7) reads ÿ only
        spread, n_points = section_spread(time_s, series, 1.0 / float(s.attrs["speed_hz"]))
        out["section_spread_ay"].append(spread)
        out["random_spread_ay"].append(random_spread(time_s, series, n_points, n_draws, rng))
        out["damping"].append(s["damping"].values)
    st = {k: np.stack(v, axis=1 if k.startswith("random") else 0) for k, v in out.items()}
    acc = {"units": "m/s2"}
    ds = xr.Dataset(
        {
            "poincare_ay": (("speed", "ric", "revolution"), st["poincare_ay"], acc),
            "poincare_ax": (("speed", "ric", "revolution"), st["poincare_ax"], acc),
            "spread_ay": (("speed", "ric"), poincare_spread(st["poincare_ay"]),
                          {"units": "m/s2", "long_name": "Poincaré spread of ÿ"}),
            "spread_ax": (("speed", "ric"), poincare_spread(st["poincare_ax"]),
                          {"units": "m/s2", "long_name": "Poincaré spread of ẍ"}),
            "range_ay": (("speed", "ric"), st["range_ay"], {"units": "m/s2", "long_name": "peak-to-peak of ÿ"}),
            "range_ax": (("speed", "ric"), st["range_ax"], {"units": "m/s2", "long_name": "peak-to-peak of ẍ"}),
            "rms_ay": (("speed", "ric"), st["rms_ay"], {"units": "m/s2", "long_name": "RMS of ÿ"}),
            "rms_ax": (("speed", "ric"), st["rms_ax"], {"units": "m/s2", "long_name": "RMS of ẍ"}),
            "section_spread_ay": (("speed", "ric"), st["section_spread_ay"],
                                  {"units": "m/s2", "long_name": "spread of the sensor series ÿ once per revolution"}),
            "random_spread_ay": (("draw", "speed", "ric"), st["random_spread_ay"],
                                 {"units": "m/s2", "long_name": "spread of ÿ at as many random instants"}),
            "damping": (("speed", "ric"), st["damping"], {"units": "N s/m", "long_name": "damping c_x = c_y"}),
        },
        coords={"speed": ("speed", speeds, {"units": "Hz"}), "ric": ("ric", rics, {"units": "um"}),
                "revolution": np.arange(nrev), "draw": np.arange(n_draws)},
    )
    if rqa is not None:
        quants = [q for q in quantifiers if q in rqa]
        cube = rqa.sel(ric=rics, speed=speeds)
        values = np.stack([cube[q].transpose("speed", "ric", "window").values for q in quants])
        ds["rqa"] = (("quantifier", "speed", "ric", "window"), values, {"long_name": "model RQA per window"})
        ds = ds.assign_coords(quantifier=quants, window=np.arange(values.shape[-1]))
    return ds


def rqa_roughness(evidence: xr.Dataset) -> float:
    """Mean over (quantifier, speed) of the mean |second divided difference over RIC| (per µm², on the actual,
    uneven clearances) of the window means, times the mean RIC step squared, relative to their mean |value|: how
    jagged the model quantifiers' curves are (0 for straight lines)."""
    means = np.nanmean(evidence["rqa"].values, axis=-1)  # quantifier, speed, ric
    r = evidence["ric"].values.astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = np.diff(means, axis=-1) / np.diff(r)
        second = np.diff(slope, axis=-1) / (0.5 * (r[2:] - r[:-2]))
        rough = np.nanmean(np.abs(second), -1) * np.mean(np.diff(r)) ** 2 / np.nanmean(np.abs(means), -1)
    return float(np.nanmean(rough[np.isfinite(rough)])) if np.isfinite(rough).any() else float("nan")
