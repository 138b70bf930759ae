"""Benchmark: one N = 3000 window (m = 3, tau = 8, RR = 5 %, maximum norm), bearingrqa vs pyunicorn 1.0.

    .venv/bin/python benchmarks/bench_rqa.py [--repeat 7]

bearingrqa: threshold + matrix + all 13 values on one thread (numba warmed up, best of --repeat).
pyunicorn: RecurrencePlot(recurrence_rate=) + DET, L, L_max, ENTR, LAM, TT, V_max, white-line entropy
(its RQA), and RecurrenceNetwork(threshold=) + transitivity, global clustering (its network measures).
Peak memory: tracemalloc peak of numpy allocations in the call (numba allocates through numpy's
allocator) and the process's max RSS.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import time
import tracemalloc

import numba
import numpy as np

from bearingrqa.rqa import RQASettings, rqa_window

N_SAMPLES, M, TAU, RATE = 3000 + 2 * 8, 3, 8, 0.05


def series() -> np.ndarray:
    rng = np.random.default_rng(2309)
    t = np.arange(N_SAMPLES) / 1562.5
    return np.sin(2 * np.pi * 31.0 * t) + 0.6 * np.sin(2 * np.pi * 31.0 * 1.618 * t) \
        + 0.3 * np.sin(2 * np.pi * 87.3 * t) + 0.2 * rng.standard_normal(t.size)


def best(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--no-pyunicorn", action="store_true")
    args = ap.parse_args()
    numba.set_num_threads(1)
    s = series()
    st = RQASettings(rate=RATE, norm="max", theiler=1)
    res = rqa_window(s, st, TAU, M)  # warm-up (compiles or loads the cache)
    t_ours = best(lambda: rqa_window(s, st, TAU, M), args.repeat)
    tracemalloc.start()
    rqa_window(s, st, TAU, M)
    peak_ours = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, python {platform.python_version()}, numba {numba.__version__}")
    print(f"window: N = {N_SAMPLES - (M - 1) * TAU} states, m = {M}, tau = {TAU}, RR = {RATE}, max norm")
    print(f"bearingrqa: {t_ours * 1e3:.1f} ms (threshold + 13 values, 1 thread, best of {args.repeat}), "
          f"tracemalloc peak {peak_ours / 2**20:.1f} MiB")
    N = N_SAMPLES - (M - 1) * TAU
    n_up = N * (N - 1) // 2
    delta = 6.0 * np.sqrt(RATE / 2 * (1 - RATE / 2) / 2**16) + 2.0 / 2**16  # bracket of _rqa_kernels
    work = (N * ((N + 63) // 64) * 8 + M * ((N + 63) // 64) * 64 * 8 + 2 * 2**16 * 8
            + (int(2 * delta * n_up * 2) + 1024) * 24 + 9 * N * 8)
    print(f"  working set of the kernels (numba allocations, not seen by tracemalloc): "
          f"{work / 2**20:.1f} MiB by array sizes")
    print("  " + ", ".join(f"{k}={v:.4g}" for k, v in res.items()))
    if args.no_pyunicorn:
        return
    from pyunicorn.timeseries import RecurrenceNetwork, RecurrencePlot

    def pyu_rqa():
        rp = RecurrencePlot(s, dim=M, tau=TAU, metric="supremum", recurrence_rate=RATE, silence_level=3)
        return (rp.recurrence_rate(), rp.determinism(2), rp.average_diaglength(2), rp.max_diaglength(),
                rp.diag_entropy(2), rp.laminarity(2), rp.trapping_time(2), rp.max_vertlength(),
                rp.white_vert_entropy(1))

    eps = res["epsilon"]

    def pyu_net():
        net = RecurrenceNetwork(s, dim=M, tau=TAU, metric="supremum", threshold=eps, silence_level=3)
        return net.transitivity(), net.global_clustering()

    rep = max(1, min(3, args.repeat))
    pyu_rqa()
    t_rqa = best(pyu_rqa, rep)
    tracemalloc.start()
    pyu_rqa()
    peak_rqa = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    t_net = best(pyu_net, rep)
    print(f"pyunicorn RQA (RP fixed rate + 8 measures): {t_rqa * 1e3:.0f} ms, tracemalloc peak "
          f"{peak_rqa / 2**20:.0f} MiB -> bearingrqa (all 13) is {t_rqa / t_ours:.1f}x faster")
    print(f"pyunicorn network (RecurrenceNetwork + TRANS + CLS): {t_net * 1e3:.0f} ms -> "
          f"bearingrqa (all 13) is {t_net / t_ours:.1f}x faster")
    print(f"process max RSS: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


if __name__ == "__main__":
    main()
