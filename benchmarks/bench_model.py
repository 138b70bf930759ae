"""Benchmark: the project's numba RK4 vs scipy solve_ivp (RK45, rtol 1e-8) with a numpy RHS.

Same case for both: RIC 20 µm, 30 Hz, 0.2 s from the SPEC §2 initial state. Not part of pytest.
Run: .venv/bin/python benchmarks/bench_model.py
"""

from __future__ import annotations

import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from scipy import integrate

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_model import spec_rhs_factory  # noqa: E402  (the plain numpy SPEC §2 right-hand side)

from bearingrqa.model import ModelParams, simulate  # noqa: E402


def main(ric_um: float = 20.0, speed_hz: float = 30.0, duration_s: float = 0.2, repeats: int = 5) -> None:
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    p = ModelParams.from_config(cfg["model"], cfg["bearing"], ric_um, speed_hz)
    revs = int(round(duration_s * speed_hz))
    simulate(p, transient_s=0.0, revolutions=1, sensor=False)          # JIT warm-up / cache load
    t_rk4 = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = simulate(p, transient_s=0.0, revolutions=revs, sensor=False, dense_stride=1)
        t_rk4 = min(t_rk4, time.perf_counter() - t0)
    rhs, y0 = spec_rhs_factory(ric_um, speed_hz)
    t0 = time.perf_counter()
    ref = integrate.solve_ivp(rhs, (0.0, duration_s), y0, method="RK45", rtol=1e-8,
                              atol=[1e-15, 1e-15, 1e-12, 1e-12], t_eval=res.dense_time)
    t_ivp = time.perf_counter() - t0
    y, yr = res.dense_var("y"), ref.y[1]
    rel = np.sqrt(np.mean((y - yr) ** 2)) / np.sqrt(np.mean(yr**2))
    print(f"machine: {platform.platform()} | {platform.processor() or platform.machine()} | "
          f"cpu_count={os.cpu_count()} | python {platform.python_version()}")
    print(f"case: RIC {ric_um} um, {speed_hz} Hz, {duration_s} s, RK4 step {res.plan.step_s * 1e6:.3f} us "
          f"({res.dense_time.size} steps)")
    print(f"project RK4 (numba, best of {repeats}): {t_rk4 * 1e3:9.2f} ms")
    print(f"solve_ivp RK45 rtol 1e-8 (numpy RHS): {t_ivp * 1e3:9.2f} ms  (nfev {ref.nfev})")
    print(f"speed-up: {t_ivp / t_rk4:.0f}x   (relative RMS difference of y: {rel:.1e})")


if __name__ == "__main__":
    main()
