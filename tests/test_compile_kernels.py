"""The numba kernels compiled once before the jobs that run them (issue 30, rule compile_kernels): each stage's
compile case gives the specialisation the workflow's own calls use, so no job compiles it again; every job that runs
a kernel waits for its stage's marker, and a marker written again reruns nothing."""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import numpy as np
import yaml
from numba.core.registry import CPUDispatcher
from snakemake_runs import checkout, copy_run, snakemake

from bearingrqa.model import ModelParams, compile_kernel, simulate
from bearingrqa.model import kernel as model_kernel
from bearingrqa.rqa import RQASettings, compile_kernels, rqa_windows

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text())
KERNEL_USERS = {  # the rules whose jobs run each stage's kernels
    "model": {"rig_bearing", "simulate", "model_orbits", "model_family_part"},
    "rqa": {"rqa_batch", "model_rqa", "specification_rqa", "model_family_part"},
}


def _signatures(modules) -> dict[str, list]:
    """The compiled (or cache-loaded) specialisations of every numba dispatcher of ``modules``."""
    return {f"{m.__name__}.{name}": list(obj.signatures) for m in modules for name, obj in vars(m).items()
            if isinstance(obj, CPUDispatcher)}


def test_the_model_compile_case_covers_every_kind_of_simulate_call():
    compile_kernel(CONFIG["model"], CONFIG["bearing"])
    before = _signatures([model_kernel])
    assert before["bearingrqa.model.kernel.integrate_rk4"]

    def p(ric_um, speed_hz):
        return ModelParams.from_config(CONFIG["model"], CONFIG["bearing"], ric_um, speed_hz)

    simulate(p(8.0, 30.0), transient_s=0.05, revolutions=2, displacement=True)  # the sweep and the family
    simulate(p(8.0, 30.0 * 1.0037), transient_s=0.05, n_sensor=50)  # the rig: a jittered speed, no exact plan
    simulate(p(5.5, 30.0), transient_s=0.0, revolutions=1, dense_stride=1, sensor=False)  # the orbits
    assert _signatures([model_kernel]) == before


def test_the_rqa_compile_case_covers_the_runs_rqa():
    from bearingrqa.rqa import _kernels, _network, _simd

    modules = [_kernels, _network, _simd]
    settings = RQASettings.from_config(CONFIG)
    compile_kernels(settings)
    before = _signatures(modules)
    assert before["bearingrqa.rqa._kernels.pack_rows"]
    rng = np.random.default_rng(3)
    windows = np.cumsum(rng.normal(size=(2, 3000)), axis=1)
    windows = (windows - windows.mean(axis=1, keepdims=True)) / windows.std(axis=1, keepdims=True)
    rqa_windows(windows, settings, np.int64(7), np.int64(5))  # τ and m as a windows file gives them
    rqa_windows(windows, settings, 5, 5)  # the model's fixed embedding
    assert _signatures(modules) == before


def test_every_job_that_runs_a_kernel_waits_for_its_stage(tmp_path):
    root = checkout(tmp_path / "dag")
    proc = snakemake(["--dag", "--forceall", "--configfile", "config/test.yaml"], root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    labels = {int(k): v.split("\\n") for k, v in re.findall(r'\t(\d+)\[label = "([^"]*)"', proc.stdout)}
    edges = [(int(a), int(b)) for a, b in re.findall(r"\t(\d+) -> (\d+)", proc.stdout)]
    for stage, users in KERNEL_USERS.items():
        (node,) = [k for k, v in labels.items() if v[0] == "compile_kernels" and v[1] == f"stage: {stage}"]
        waiting = {labels[b][0] for a, b in edges if a == node}
        assert waiting == users, (stage, waiting)


def test_a_marker_written_again_reruns_nothing(small_run, tmp_path):
    run = copy_run(small_run, tmp_path / "run")
    later = time.time() + 60
    for stage in KERNEL_USERS:
        marker = run / "results" / "kernels" / f"{stage}.txt"
        assert marker.read_text().startswith(f"{stage} kernels ready")
        os.utime(marker, (later, later))  # as if compile_kernels had run again after everything else
    proc = snakemake(["-n", "--configfile", "config/test.yaml", "report"], run)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr, (proc.stdout + proc.stderr)[-3000:]
