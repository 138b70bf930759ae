"""Benchmark: the RP_Speed_Test protocol of the field (N. Marwan, github.com/pucicu/RP_Speed_Test) on this engine
and on pyunicorn, in the same process.

    .venv/bin/python benchmarks/bench_speedtest.py [--n 200 1000 2667 3170 5000 10618 21185] [--repeats 5]
        [--pyunicorn-max-n 10618] [--threads 2] [--no-memory] [--plot results/benchmarks/speedtest.png]

Protocol: the x-component of the Rössler system (a = b = 0.25, c = 4), sampled at Δt = 0.05 from (0, 0, 0),
the first 1000 samples dropped as transient; delay embedding m = 3, τ = 6; Euclidean norm, fixed ε = 1.2;
l_min = 2. Timed: recurrence plot plus the measures, over ``--repeats`` runs (the median is printed, the
minimum beside it), one thread:

* ``six``: the protocol's six measures RR, DET, L, ENTR, LAM, TT (``rqa.measures: lines``, which also gives
  L_max, V_max, T1, T2 and RPDE from the same pass; CLS and TRANS are skipped);
* ``13``: all 13 values of SPEC §9 (``measures: all``, Theiler window 1);
* ``13, t threads``: the same window on ``--threads`` threads (the numbers are identical);
* pyunicorn: its RecurrencePlot (threshold 1.2), ``rqa_summary`` (RR, DET, L, LAM, ...) and its white-vertical
  entropy, as in the protocol's own pyunicorn script, up to ``--pyunicorn-max-n`` (its dense N × N float
  distance matrix needs 8 N² bytes).

Working memory: for the largest N, a child process runs one window of each kind and reports its peak RSS
above its RSS just before (numba's allocations are invisible to tracemalloc), beside the budget of two bit
matrices, N²/4 bytes.

Published figures beside it (numbers only, from the protocol's results for RecurrenceAnalysis.jl on one core of
an AMD EPYC 9554, its six measures): 13 ms at N = 2667, 38 ms at N = 3170, 0.30 s at N = 10 618, 1.18 s at
N = 21 185. They come from another machine: compare the ratios of this table, not its seconds with theirs.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from bearingrqa.rqa import RQASettings, rqa_window

TRANSIENT = 1000
DT = 0.05
PUBLISHED_JL_S = {2667: 0.013, 3170: 0.038, 10618: 0.30, 21185: 1.18}  # RecurrenceAnalysis.jl, EPYC 9554
SETTINGS = RQASettings(norm="euclidean", theiler=1, threshold="epsilon", epsilon=1.2, epsilon_scale="absolute",
                       l_min=2, v_min=2)


def roessler_x(n: int) -> np.ndarray:
    """x(t) of the Rössler system (a = b = 0.25, c = 4) at Δt = 0.05 after 1000 transient samples."""
    def rhs(_t, s):
        x, y, z = s
        return [-(y + z), x + 0.25 * y, 0.25 + (x - 4.0) * z]

    t = np.arange(TRANSIENT + n) * DT
    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0, 0.0], t_eval=t, method="DOP853", rtol=1e-10, atol=1e-12)
    return sol.y[0][TRANSIENT:]


def timed(fn, repeats: int) -> tuple[float, float]:
    """(median, minimum) wall time of ``fn()`` in s over ``repeats`` runs."""
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), min(runs)


def pyunicorn_rqa(x: np.ndarray):
    from pyunicorn.timeseries import RecurrencePlot

    rp = RecurrencePlot(x, dim=3, tau=6, metric="euclidean", normalize=False, threshold=1.2, silence_level=12)
    rp.rqa_summary(l_min=2)
    rp.white_vert_entropy()


def rss_mb(field: str = "VmRSS") -> float:
    """Resident set size of this process now (``VmRSS``) or its high-water mark (``VmHWM``), MB. VmHWM belongs
    to this process image (getrusage's ru_maxrss would carry a parent's peak over fork and exec)."""
    with open("/proc/self/status") as f:
        line = next(x for x in f if x.startswith(field + ":"))
    return int(line.split()[1]) * 1024 / 1e6


def window_memory(n: int, measures: str, threshold: str) -> None:
    """(child process) Peak RSS above the RSS before one window of N = n, in MB, printed."""
    import numba

    numba.set_num_threads(1)
    settings = replace(SETTINGS, measures=measures, threshold=threshold, rate=0.0337)
    series = roessler_x(n + 12)
    rqa_window(series[:2000], settings, 6, 3)  # load the compiled kernels
    before = rss_mb()
    rqa_window(series, settings, 6, 3)
    peak = rss_mb("VmHWM")
    print(f"{max(peak - before, 0.0):.1f}")


def memory_rows(n: int) -> list[str]:
    """Working memory of one window of N = n for each kind, from child processes."""
    budget = n * n / 4 / 1e6
    rows = []
    for measures, threshold in (("lines", "epsilon"), ("all", "epsilon"), ("all", "rate")):
        out = subprocess.run([sys.executable, __file__, "--memory-child", str(n), measures, threshold],
                             capture_output=True, text=True, check=True).stdout.split()[-1]
        label = f"{'six' if measures == 'lines' else '13'} values, fixed {'ε' if threshold == 'epsilon' else 'RR'}"
        rows.append(f"  {label:<24} {float(out):7.1f} MB  (two bit matrices: {budget:.1f} MB; one: {budget / 2:.1f})")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[200, 1000, 2667, 3170, 5000, 10618, 21185])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--pyunicorn-max-n", type=int, default=10618)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--no-memory", action="store_true")
    parser.add_argument("--plot", type=Path, default=Path("results/benchmarks/speedtest.png"))
    args = parser.parse_args()
    import numba

    numba.set_num_threads(1)
    series = roessler_x(max(args.n) + 5 * 6)
    six = replace(SETTINGS, measures="lines")
    for st in (SETTINGS, six):
        rqa_window(series[:300], st, 6, 3)  # compile
    rows = []
    print(f"machine: {platform.node()} {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, numba {numba.__version__}; median of {args.repeats} (min)")
    print(f"{'N':>6} {'RR':>7} {'six measures':>19} {'13 values':>19} {f'13, {args.threads} threads':>19} "
          f"{'pyunicorn':>10} {'pyunicorn/13':>12} {'RecurrenceAnalysis.jl (published)':>34}")
    for n in args.n:
        # N embedded states need N + (m - 1) tau samples
        x = series[: n + 2 * 6]
        values = rqa_window(x, SETTINGS, 6, 3)
        np.testing.assert_array_equal(list(rqa_window(x, SETTINGS, 6, 3, threads=args.threads).values()),
                                      list(values.values()))  # the same numbers on threads (NaN == NaN)
        t6 = timed(lambda x=x: rqa_window(x, six, 6, 3), args.repeats)
        t13 = timed(lambda x=x: rqa_window(x, SETTINGS, 6, 3), args.repeats)
        tt = timed(lambda x=x: rqa_window(x, SETTINGS, 6, 3, threads=args.threads), args.repeats)
        if n <= args.pyunicorn_max_n:
            uni, _ = timed(lambda x=x: pyunicorn_rqa(x), max(1, min(args.repeats, 3)))
        else:
            uni = float("nan")
        rows.append((n, t6[0], t13[0], tt[0], uni))
        published = PUBLISHED_JL_S.get(n)
        cells = " ".join(f"{t[0] * 1e3:>9.1f} ({t[1] * 1e3:>6.1f}) ms"[-19:] for t in (t6, t13, tt))
        print(f"{n:>6} {values['RR']:>7.4f} {cells} {uni * 1e3:>7.1f} ms {uni / t13[0]:>11.1f}x "
              f"{'' if published is None else f'{published * 1e3:.0f} ms':>34}")
    if not args.no_memory:
        print(f"working memory of one window, N = {max(args.n)} (peak RSS above the RSS before, child process):")
        print("\n".join(memory_rows(max(args.n))))
    args.plot.parent.mkdir(parents=True, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    n_arr = np.array([r[0] for r in rows])
    ax.loglog(n_arr, [r[1] for r in rows], "o-", label="bearing-rqa, six measures")
    ax.loglog(n_arr, [r[2] for r in rows], "o-", label="bearing-rqa, 13 values")
    ax.loglog(n_arr, [r[3] for r in rows], "o:", label=f"bearing-rqa, 13 values, {args.threads} threads")
    uni = np.array([r[4] for r in rows])
    ax.loglog(n_arr[np.isfinite(uni)], uni[np.isfinite(uni)], "s-", label="pyunicorn (same process)")
    ax.loglog(list(PUBLISHED_JL_S), list(PUBLISHED_JL_S.values()), "k^--",
              label="RecurrenceAnalysis.jl (published, EPYC 9554)")
    ax.set_xlabel("N (embedded states)")
    ax.set_ylabel("time for RP + RQA (s)")
    ax.set_title("RP_Speed_Test protocol: Rössler x, m = 3, τ = 6, ε = 1.2", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--memory-child":
        window_memory(int(sys.argv[2]), sys.argv[3], sys.argv[4])
    else:
        main()
