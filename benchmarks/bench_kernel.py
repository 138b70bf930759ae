"""Benchmark: this checkout's model kernel against another revision's, in one process, on the workflow's cases.

    .venv/bin/python benchmarks/bench_kernel.py [--baseline 5b846f3] [--repeats 3]

The baseline's ``src/bearingrqa/model/kernel.py`` is taken from git (``git show REV:…``), compiled next to this
checkout's kernel and run through this checkout's ``simulate``, case by case and back to back: a sweep point
(displacements, 100 revolutions), a rig recording (awkward speed, 12 000 samples, accelerations only) and a
model-family point (1.5 kg, one analysis window), each at tight, regular and wide clearances and at 10, 30 and
50 Hz. Prints the time per RK4 step of both, the ratio, and whether every output is the same bits. Not part of
pytest.
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from _scratch import machine

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ("acc_vertical", "acc_horizontal", "disp_vertical", "disp_horizontal", "poincare")


def baseline_kernel(rev: str):
    """The kernel module of revision ``rev`` (compiled without a cache, so no cache file is shared)."""
    text = subprocess.run(["git", "show", f"{rev}:src/bearingrqa/model/kernel.py"], cwd=ROOT, check=True,
                          capture_output=True, text=True).stdout.replace("cache=True", "cache=False")
    path = Path(tempfile.mkdtemp(prefix="bench-kernel-")) / "baseline_kernel.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("baseline_kernel", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["baseline_kernel"] = module
    spec.loader.exec_module(module)
    return module


def cases(cfg: dict):
    """(name, params, simulate keywords, steps) of the workflow's three kinds of run."""
    from bearingrqa.model import ModelParams

    heavy = {**cfg["model"], "mass_kg": 1.5}
    for ric in (0.5, 5.0, 20.0, 45.0):
        for speed in (10.0, 30.0, 50.0):
            yield (f"sweep {ric:g} um {speed:g} Hz", ModelParams.from_config(cfg["model"], cfg["bearing"], ric, speed),
                   dict(transient_s=1.0, revolutions=100, displacement=True), (1.0 + 100 / speed))
            yield (f"rig {ric:g} um {speed:g} Hz", ModelParams.from_config(cfg["model"], cfg["bearing"], ric,
                                                                          speed * 1.0037),
                   dict(transient_s=1.0, n_sensor=12000), 1.0 + 12000 / 1562.5)
            yield (f"family {ric:g} um {speed:g} Hz", ModelParams.from_config(heavy, cfg["bearing"], ric, speed),
                   dict(transient_s=1.0, n_sensor=3000, displacement=True), 1.0 + 3000 / 1562.5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="5b846f3", help="git revision of the baseline kernel")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many runs per case and kernel")
    args = parser.parse_args()
    import bearingrqa.model.solver as solver

    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    current = solver.integrate_rk4
    old = baseline_kernel(args.baseline).integrate_rk4
    n_old = len(inspect.signature(old.py_func).parameters)

    def old_adapter(*a):  # the baseline may lack the later keyword arguments
        return old(*a[:n_old])

    totals = {"current": 0.0, "baseline": 0.0}
    kinds: dict[str, list[float]] = {}
    same = True
    print(f"machine: {machine()}")
    print(f"{'case':24s} {'baseline ns/step':>17s} {'current ns/step':>16s} {'ratio':>6s} same bits")
    for name, p, kw, seconds in cases(cfg):
        out, times = {}, {}
        for label, kernel in (("baseline", old_adapter), ("current", current)):
            solver.integrate_rk4 = kernel
            solver.simulate(p, **{**kw, "transient_s": 0.01, "n_sensor": 10, "revolutions": None})  # compile
            best = np.inf
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                res = solver.simulate(p, **kw)
                best = min(best, time.perf_counter() - t0)
            out[label], times[label] = res, best
            totals[label] += best
        solver.integrate_rk4 = current
        steps = seconds / out["current"].plan.step_s
        equal = all(np.array_equal(getattr(out["current"], f), getattr(out["baseline"], f), equal_nan=True)
                    for f in FIELDS)
        same &= equal
        kinds.setdefault(name.split()[0], [0.0, 0.0])
        kinds[name.split()[0]][0] += times["baseline"]
        kinds[name.split()[0]][1] += times["current"]
        print(f"{name:24s} {times['baseline'] / steps * 1e9:17.0f} {times['current'] / steps * 1e9:16.0f} "
              f"{times['baseline'] / times['current']:6.2f} {equal}")
    for kind, (b, c) in kinds.items():
        print(f"{kind}: baseline {b:.2f} s, current {c:.2f} s, ratio {b / c:.2f}")
    print(f"all cases: baseline {totals['baseline']:.2f} s, current {totals['current']:.2f} s, "
          f"ratio {totals['baseline'] / totals['current']:.2f}; every output the same bits: {same}")


if __name__ == "__main__":
    main()
