"""The model's evidence for the claims ledger: one small dataset per model run (the main sweep, or one point of the
model family), so every model-class claim is evaluated the same way on both.

Dims ``speed`` (Hz), ``ric`` (µm), ``revolution``, ``quantifier``, ``window``, ``draw``. Variables: the Poincaré
points of ÿ and ẍ (m/s², at the integration rate) and their spread (max − min); of the sensor series (anti-aliased,
1562.5 Hz) the peak-to-peak range and the RMS, and of ÿ (what the orbit claim M7 reads) the spread once per
revolution (the section of the series itself) and of as many values at random instants (the periodicity null,
``draw``); the damping used (N·s/m) and the model RQA (quantifier, speed, ric, window).

The displacement response (issue 29: the orbit and spectrum claims M7, M7b and M8 read what the study's text
describes, the elastic deformations): the Poincaré points of x and y (µm, exact state samples once per revolution),
the orbit's closure (the larger of the x and y Poincaré spreads relative to the orbit's larger peak-to-peak extent)
with its random-instant null, the standard deviation of x and y about their means (µm) and the amplitudes of the
main harmonics of the vertical displacement spectrum (µm; line ``harmonic``: 1× shaft, the ball pass Z f_c of one
row and 2Z f_c of both staggered rows).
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


HARMONICS = ("1x shaft", "Z fc", "2Z fc")  # the displacement spectrum's main lines (harmonic_y)


def harmonic_frequencies(speed_hz: float, cage_rad_s: float, balls: int) -> np.ndarray:
    """The frequencies (Hz) of :data:`HARMONICS`: f_s, Z f_c and 2Z f_c with Z = ``balls`` // 2 balls per row."""
    fc = cage_rad_s / (2.0 * np.pi)
    return np.array([speed_hz, balls // 2 * fc, balls * fc])


def line_amplitudes(time_s: np.ndarray, series: np.ndarray, freqs_hz: np.ndarray) -> np.ndarray:
    """Amplitude of each line (ric, line) of each mean-removed series (ric, time): the least-squares sinusoid at
    that exact frequency, so no window or bin is involved (units of the series)."""
    x = series - series.mean(-1, keepdims=True)
    out = np.empty((series.shape[0], freqs_hz.size))
    for k, f in enumerate(freqs_hz):
        w = 2.0 * np.pi * f * time_s
        basis = np.stack([np.cos(w), np.sin(w)], axis=1)  # time, 2
        coef, *_ = np.linalg.lstsq(basis, x.T, rcond=None)  # 2, ric
        out[:, k] = np.hypot(coef[0], coef[1])
    return out


def _displacement(s: xr.Dataset, nrev: int, n_draws: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The displacement evidence of one simulation cube (see the module docstring), NaN where it has none."""
    n_ric = s.sizes["ric"]
    px = s["poincare_x"].values[:, :nrev] * 1e6
    py = s["poincare_y"].values[:, :nrev] * 1e6
    out = {"poincare_x": px, "poincare_y": py}
    if "disp_vertical" not in s:
        nan = np.full(n_ric, np.nan)
        return out | {"closure_xy": nan, "extent_xy": nan, "random_closure_xy": np.full((n_draws, n_ric), np.nan),
                      "std_x": nan, "std_y": nan, "harmonic_y": np.full((n_ric, len(HARMONICS)), np.nan)}
    time_s = s["time"].values
    x, y = s["disp_horizontal"].values * 1e6, s["disp_vertical"].values * 1e6
    extent = np.maximum(x.max(-1) - x.min(-1), y.max(-1) - y.min(-1))
    closure = np.maximum(poincare_spread(px), poincare_spread(py))
    instants = rng.uniform(time_s[0], time_s[-1], (n_draws, nrev))
    rx, ry = _at(time_s, x, instants), _at(time_s, y, instants)  # ric, draw, point
    random_closure = np.maximum(rx.max(-1) - rx.min(-1), ry.max(-1) - ry.min(-1)).T
    freqs = harmonic_frequencies(float(s.attrs["speed_hz"]), float(s.attrs["model_omega_c_rad_s"]),
                                 int(s.attrs["model_n_balls"]))
    return out | {"closure_xy": closure, "extent_xy": extent, "random_closure_xy": random_closure,
                  "std_x": x.std(-1), "std_y": y.std(-1), "harmonic_y": line_amplitudes(time_s, y, freqs)}


def model_evidence(sims: Sequence[xr.Dataset], rqa: xr.Dataset | None, n_draws: int,
                   rng: np.random.Generator, quantifiers: Sequence[str] = MINIMA_QUANTIFIERS) -> xr.Dataset:
    """The evidence dataset of simulation cubes (one per speed: ``simulate_sweep``, dims ric, time, revolution)
    and their model RQA cube (ric, speed, window; None: no RQA variables)."""
    sims = sorted(sims, key=lambda s: float(s.attrs["speed_hz"]))
    speeds = np.array([float(s.attrs["speed_hz"]) for s in sims])
    rics = sims[0]["ric"].values.astype(float)
    nrev = min(s.sizes["revolution"] for s in sims)
    out: dict[str, list] = {k: [] for k in ("poincare_ay", "poincare_ax", "range_ay", "range_ax", "rms_ay", "rms_ax",
                                            "random_spread_ay", "section_spread_ay", "damping", "poincare_x",
                                            "poincare_y", "closure_xy", "extent_xy", "random_closure_xy", "std_x",
                                            "std_y", "harmonic_y")}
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
    for s in sims:  # after the accelerations' draws, so those are the same with or without displacement
        for key, value in _displacement(s, nrev, n_draws, rng).items():
            out[key].append(value)
    st = {k: np.stack(v, axis=1 if k.startswith("random") else 0) for k, v in out.items()}
    um = {"units": "um"}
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
            "poincare_x": (("speed", "ric", "revolution"), st["poincare_x"], um),
            "poincare_y": (("speed", "ric", "revolution"), st["poincare_y"], um),
            "closure_xy": (("speed", "ric"), st["closure_xy"],
                           {"units": "um", "long_name": "larger of the x and y Poincaré spreads of the orbit"}),
            "extent_xy": (("speed", "ric"), st["extent_xy"],
                          {"units": "um", "long_name": "larger of the orbit's x and y peak-to-peak extents"}),
            "random_closure_xy": (("draw", "speed", "ric"), st["random_closure_xy"],
                                  {"units": "um", "long_name": "closure_xy of as many random instants"}),
            "std_x": (("speed", "ric"), st["std_x"], {"units": "um", "long_name": "std of x about its mean"}),
            "std_y": (("speed", "ric"), st["std_y"], {"units": "um", "long_name": "std of y about its mean"}),
            "harmonic_y": (("speed", "ric", "harmonic"), st["harmonic_y"],
                           {"units": "um", "long_name": "amplitude of the displacement spectrum's main lines"}),
        },
        coords={"speed": ("speed", speeds, {"units": "Hz"}), "ric": ("ric", rics, {"units": "um"}),
                "revolution": np.arange(nrev), "draw": np.arange(n_draws), "harmonic": list(HARMONICS)},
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
