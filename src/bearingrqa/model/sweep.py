"""Clearance sweeps at one speed (the simulation cubes) and the bifurcation cube (SPEC §3)."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import xarray as xr

from bearingrqa.cube import provenance_attrs
from bearingrqa.model.params import DAMPING_ASSUMPTION, ModelParams, ric_values_um
from bearingrqa.model.solver import ANTIALIAS_CUTOFF, ANTIALIAS_KAISER_BETA, SimulationResult, simulate

_POINCARE_VARS = {  # result column -> (variable name, units, long name)
    "x": ("poincare_x", "m", "horizontal displacement x at t_tr + k/f_s"),
    "y": ("poincare_y", "m", "vertical displacement y at t_tr + k/f_s"),
    "vx": ("poincare_vx", "m/s", "horizontal velocity at t_tr + k/f_s"),
    "vy": ("poincare_vy", "m/s", "vertical velocity at t_tr + k/f_s"),
    "ax": ("poincare_ax", "m/s2", "horizontal acceleration at t_tr + k/f_s"),
    "ay": ("poincare_ay", "m/s2", "vertical acceleration at t_tr + k/f_s"),
}


def integration_kwargs(model_cfg: dict[str, Any]) -> dict[str, float | int]:
    """Keyword arguments of ``simulate`` from ``model.integration``."""
    it = model_cfg["integration"]
    return {
        "transient_s": float(it["transient_s"]),
        "revolutions": int(it["revolutions"]),
        "sensor_rate_hz": float(it["sensor_rate_hz"]),
        "max_step_s": float(it["max_step_us"]) * 1e-6,
    }


def sweep_attrs(result: SimulationResult) -> dict[str, Any]:
    """Attributes describing the parameters and numerics of a run (those common to a speed)."""
    p = result.params
    attrs: dict[str, Any] = p.attrs()
    attrs.update({
        "integrator": "fixed-step classical RK4 (numba), phasor angle addition re-synchronised each revolution",
        "step_s": result.plan.step_s,
        "steps_per_revolution": result.plan.steps_per_rev if result.plan.exact_poincare else -1,
        "exact_poincare": int(result.plan.exact_poincare),
        "transient_s": result.transient_s,
        "sensor_rate_hz": result.sensor_rate_hz,
        "decimation": result.plan.decimation,
        "antialias_filter": (f"zero-phase Kaiser FIR, {result.fir_taps.size} taps, beta {ANTIALIAS_KAISER_BETA}, "
                             f"cut-off {ANTIALIAS_CUTOFF} x output Nyquist, applied at the step rate"),
        "initial_state": "x = 0, y = RIC cos(alpha), velocities 0",
        "damping_assumption": DAMPING_ASSUMPTION,
    })
    return attrs


def simulate_sweep(config: dict[str, Any], speed_hz: float, ric_um: Sequence[float] | None = None,
                   progress: Callable[[float, SimulationResult, float], None] | None = None,
                   displacement: bool = True) -> xr.Dataset:
    """Simulate every clearance at one speed; dims (ric, time) for sensor series, (ric, revolution) for Poincaré.

    ``progress(ric_um, result, seconds)`` is called after each clearance. With ``displacement`` the cube also keeps
    the displacements x, y at the sensor rate (m; the orbit and spectrum claims M7, M8 read them, issue 29).
    """
    model_cfg, bearing_cfg = config["model"], config["bearing"]
    rics = ric_values_um(model_cfg["sweep"]) if ric_um is None else np.asarray(ric_um, dtype=float)
    kw = integration_kwargs(model_cfg)
    results = []
    for ric in rics:
        t0 = time.perf_counter()
        res = simulate(ModelParams.from_config(model_cfg, bearing_cfg, float(ric), speed_hz), **kw,
                       displacement=displacement)
        results.append(res)
        if progress is not None:
            progress(float(ric), res, time.perf_counter() - t0)
    first = results[0]
    data_vars: dict[str, Any] = {
        "acc_vertical": (("ric", "time"), np.stack([r.acc_vertical for r in results]),
                         {"units": "m/s2", "long_name": "vertical acceleration (y), anti-aliased at sensor rate"}),
        "acc_horizontal": (("ric", "time"), np.stack([r.acc_horizontal for r in results]),
                           {"units": "m/s2", "long_name": "horizontal acceleration (x), anti-aliased at sensor rate"}),
        **({
            "disp_vertical": (("ric", "time"), np.stack([r.disp_vertical for r in results]),
                              {"units": "m", "long_name": "vertical displacement (y), anti-aliased at sensor rate"}),
            "disp_horizontal": (("ric", "time"), np.stack([r.disp_horizontal for r in results]),
                                {"units": "m", "long_name": "horizontal displacement (x), anti-aliased at sensor "
                                                            "rate"}),
        } if displacement else {}),
        "damping": (("ric",), np.array([r.params.damping_y for r in results]),
                    {"units": "N s/m", "long_name": "damping c_x = c_y (ASSUMPTION, see damping_assumption)"}),
    }
    for col, (name, units, long_name) in _POINCARE_VARS.items():
        data_vars[name] = (("ric", "revolution"), np.stack([r.poincare_var(col) for r in results]),
                           {"units": units, "long_name": long_name})
    ds = xr.Dataset(
        data_vars,
        coords={
            "ric": ("ric", rics, {"units": "um", "long_name": "radial internal clearance (row 1)"}),
            "time": ("time", first.sensor_time, {"units": "s", "long_name": "time since end of transient"}),
            "revolution": ("revolution", np.arange(first.poincare.shape[0]),
                           {"long_name": "revolution index k after the transient"}),
            "poincare_time": ("revolution", first.poincare_time,
                              {"units": "s", "long_name": "t_tr + k/f_s from start of integration"}),
        },
    )
    ds.attrs.update(provenance_attrs(config, data_source="model"))
    ds.attrs.update(sweep_attrs(first))
    ds.attrs["speed_hz"] = float(speed_hz)
    return ds


def bifurcation_dataset(sims: Sequence[xr.Dataset], config: dict[str, Any]) -> xr.Dataset:
    """Stack the Poincaré points of several speed cubes into one (ric, speed, revolution) cube (µm, m/s²)."""
    speeds = np.array([float(s.attrs["speed_hz"]) for s in sims])
    nrev = max(s.sizes["revolution"] for s in sims)
    rics = sims[0]["ric"].values
    ay = np.full((rics.size, speeds.size, nrev), np.nan)
    y = np.full_like(ay, np.nan)
    for k, s in enumerate(sims):
        if not np.allclose(s["ric"].values, rics):
            raise ValueError("simulation cubes have different RIC grids")
        n = s.sizes["revolution"]
        ay[:, k, :n] = s["poincare_ay"].values
        y[:, k, :n] = s["poincare_y"].values * 1e6
    ds = xr.Dataset(
        {
            "poincare_acc_vertical": (("ric", "speed", "revolution"), ay,
                                      {"units": "m/s2", "long_name": "vertical acceleration at t_tr + k/f_s"}),
            "poincare_y": (("ric", "speed", "revolution"), y,
                           {"units": "um", "long_name": "vertical displacement at t_tr + k/f_s"}),
        },
        coords={
            "ric": ("ric", rics, {"units": "um"}),
            "speed": ("speed", speeds, {"units": "Hz"}),
            "revolution": ("revolution", np.arange(nrev)),
        },
    )
    ds.attrs.update(provenance_attrs(config, data_source="model"))
    ds.attrs["damping_assumption"] = DAMPING_ASSUMPTION
    ds.attrs["source"] = "Poincaré points of results/model/simulation_{speed}Hz.nc"
    return ds
