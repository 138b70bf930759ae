"""Benchmark (issue 13): the B = 1000 permutation null of the sensitivity tables on the default cube, one core.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_significance.py [--cube results/rqa/experiment.nc]
        [--permutations 1000] [--repeat 3]

The cube is ``--cube`` if it exists, else a synthetic cube of the default plan's shape (10 bearings × 6 clearances
× 5 speeds × 4 windows, the 12 quantifiers of Table 7.10). Timed: the permutation null of both fits (middle 4 and
all 6 clearances) × both clearance bases, as rule ``significance`` computes it (4- and 6-point quadratics, batched
closed-form normal equations, no Python loop per fit; best of --repeat), then the whole rule's analysis
(``significance``: nulls, noise chance, bootstrap, effect sizes) once, and the CPU time of each. Target: the
permutation null ≤ 20 s.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import time
from pathlib import Path

import numpy as np
import xarray as xr

from bearingrqa.robustness import RobustnessSettings, permutation_null, sensitivity_significance
from bearingrqa.sensitivity import (
    TABLE_QUANTIFIERS,
    SensitivitySettings,
    clearance_x,
    fit_names,
    middle_slice,
    window_statistics,
)


def synthetic_cube(seed: int = 2309) -> xr.Dataset:
    rng = np.random.default_rng(seed)
    rics, speeds, nb, nw = np.array([8.0, 16.0, 25.0, 32.0, 40.0, 48.0]), np.arange(10.0, 51.0, 10.0), 10, 4
    shape = (nb, rics.size, speeds.size)
    x = rics[None, :, None] + rng.standard_normal(shape)
    dims = ("bearing", "ric", "speed", "window")
    data = {q: (dims, 0.01 * (x - 30.0)[..., None] ** 2 + rng.standard_normal((*shape, nw)))
            for q in TABLE_QUANTIFIERS}
    return xr.Dataset({**data, "mounted_ric_um": (dims[:3], x), "operating_ric_um": (dims[:3], x - 1.5),
                       "n_windows": (dims[:3], np.full(shape, nw))},
                      coords={"bearing": [f"B{i:02d}" for i in range(nb)], "ric": rics, "speed": speeds,
                              "window": np.arange(nw)})


def timed(f):
    t0, c0 = time.perf_counter(), time.process_time()
    out = f()
    return out, time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cube", default="results/rqa/experiment.nc")
    ap.add_argument("--permutations", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    path = Path(args.cube)
    cube = xr.load_dataset(path) if path.exists() else synthetic_cube()
    source = str(path) if path.exists() else "synthetic cube of the default shape"
    settings = SensitivitySettings()
    rob = RobustnessSettings(permutations=args.permutations)
    quants = [q for q in TABLE_QUANTIFIERS if q in cube]
    means = window_statistics(cube, quants)["mean"].values
    x = clearance_x(cube)
    n_ric = cube.sizes["ric"]
    fits = fit_names(n_ric, settings.middle_fit_clearances)
    positions = {fits[0]: middle_slice(n_ric, settings.middle_fit_clearances), fits[1]: slice(0, n_ric)}
    designs = [(np.moveaxis(means[:, sl], 1, -1), np.moveaxis(x[:, sl], 1, -1)) for sl in positions.values()]

    def null():
        rng = rob.rng("permutation")
        return [permutation_null(y, xf, settings.normal_range_um, rob.permutations, rng) for y, xf in designs]

    runs = [timed(null) for _ in range(args.repeat)]
    wall, cpu = min(r[1] for r in runs), min(r[2] for r in runs)
    n_fits = rob.permutations * sum(y.shape[0] * y.shape[1] * y.shape[2] * xf.shape[2] for y, xf in designs)
    _, wall_all, cpu_all = timed(lambda: sensitivity_significance(cube, settings, rob))
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"python {platform.python_version()}, numpy {np.__version__}, load average "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}")
    print(f"cube: {source}: {dict(cube.sizes)}")
    print(f"permutation null, B = {rob.permutations}, fits {', '.join(fits)} x 2 bases ({n_fits:,} quadratic fits): "
          f"{wall:.2f} s wall, {cpu:.2f} s CPU (best of {args.repeat}); target <= 20 s "
          f"({'met' if wall <= 20 else 'MISSED'})")
    print(f"whole rule analysis (nulls, noise {rob.noise_draws}, bootstrap {rob.bootstrap}, eta2 B = "
          f"{rob.permutations}): {wall_all:.2f} s wall, {cpu_all:.2f} s CPU; max RSS "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
