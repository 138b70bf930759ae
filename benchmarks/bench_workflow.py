"""Benchmark: a whole workflow run from a clean results folder — wall time, jobs, job time per rule, memory.

    .venv/bin/python benchmarks/bench_workflow.py [--configfile config/test.yaml] [--cores 2] [TARGET ...]

Copies the tracked workflow (Snakefile, workflow/, config/, notebooks/) into a scratch folder, runs
``snakemake -j CORES`` there (the library is imported from this checkout) and prints: the wall time, the number
of jobs, the sum of job times per rule (from each rule's ``benchmark:`` file, ``s`` column), the largest job
peak (``VmHWM`` logged by every job) and the peak resident memory of the largest process of the run, with the
machine it ran on, so the next change can be compared with this one.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
from _scratch import job_peaks, library_env, machine, scratch_workflow

COPIED = ("Snakefile", "workflow", "config", "notebooks", "profiles")  # profiles/default: what the plain command reads


def job_times(root: Path) -> pd.DataFrame:
    """Jobs and their summed wall time (s) per rule, from ``results/benchmarks/<rule>[/<wildcards>].tsv``."""
    rows = []
    bench = root / "results" / "benchmarks"
    for tsv in sorted(bench.rglob("*.tsv")):
        rel = tsv.relative_to(bench)
        rule = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        rows.append({"rule": rule, "s": float(pd.read_csv(tsv, sep="\t")["s"].iloc[0])})
    frame = pd.DataFrame(rows, columns=["rule", "s"])
    table = frame.groupby("rule")["s"].agg(jobs="count", sum_s="sum", mean_s="mean").sort_values("sum_s",
                                                                                                ascending=False)
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="*", help="targets (default: rule all)")
    parser.add_argument("--configfile", default=None, help="merged over config/config.yaml (default: none)")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--workdir", type=Path, default=None, help="where the scratch folder is made")
    parser.add_argument("--keep", action="store_true", help="keep the scratch folder")
    args = parser.parse_args()
    with scratch_workflow(COPIED, args.workdir, args.keep, prefix="bearingrqa-workflow-") as root:
        cmd = [sys.executable, "-m", "snakemake", *args.targets, "-j", str(args.cores), "--quiet", "rules"]
        if args.configfile:
            cmd += ["--configfile", args.configfile]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=root, env=library_env(), capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode:
            sys.exit(f"snakemake failed ({proc.returncode}):\n{proc.stderr[-4000:]}")
        peak_process_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        table = job_times(root)
        peaks = job_peaks(root)["peak_mb"]
        print(f"machine: {machine()}; config: config/config.yaml"
              + (f" + {args.configfile}" if args.configfile else "") + f"; snakemake -j{args.cores} "
              + (" ".join(args.targets) or "(rule all)"))
        print(f"wall time {wall:.1f} s ({wall / 60:.2f} min), {int(table['jobs'].sum())} jobs, job time sum "
              f"{table['sum_s'].sum():.0f} s; largest job peak {peaks.max() if len(peaks) else 0} MB, largest "
              f"process {peak_process_mb:.0f} MB")
        print(table.round(2).to_string())


if __name__ == "__main__":
    main()
