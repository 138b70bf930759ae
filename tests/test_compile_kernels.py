"""The numba kernels compiled once before the jobs that run them (issue 30, rule compile_kernels): each stage's
compile case gives the specialisation the workflow's own calls use, so no job compiles it again; every job that runs
a kernel waits for its stage's marker, and a marker written again reruns nothing."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
import time
from pathlib import Path

from snakemake_runs import checkout, copy_run, snakemake

KERNEL_USERS = {  # the rules whose jobs run each stage's kernels
    "model": {"rig_bearing", "simulate", "model_orbits", "model_family_part"},
    "rqa": {"rqa_batch", "model_rqa", "specification_rqa", "model_family_part"},
}


SIGNATURES = """
import json
from numba.core.registry import CPUDispatcher
def signatures(modules):
    return {f"{m.__name__}.{k}": [str(s) for s in v.signatures] for m in modules for k, v in vars(m).items()
            if isinstance(v, CPUDispatcher)}
"""


def _fresh(code: str) -> dict:
    """Run ``code`` (with :data:`SIGNATURES` defined) in a fresh interpreter, whose dispatchers hold only what it
    compiled or loaded from numba's cache; its last printed line, as JSON."""
    out = subprocess.run([sys.executable, "-c", SIGNATURES + textwrap.dedent(code)], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).parent).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_the_model_compile_case_covers_every_kind_of_simulate_call():
    """After compile_kernel, the sweep's, the rig's and the orbits' calls add no specialisation of the kernel."""
    found = _fresh("""
        import yaml
        from bearingrqa.model import ModelParams, compile_kernel, simulate
        from bearingrqa.model import kernel
        cfg = yaml.safe_load(open("../config/config.yaml"))
        compile_kernel(cfg["model"], cfg["bearing"])
        before = signatures([kernel])
        def p(ric_um, speed_hz):
            return ModelParams.from_config(cfg["model"], cfg["bearing"], ric_um, speed_hz)
        simulate(p(8.0, 30.0), transient_s=0.05, revolutions=2, displacement=True)  # the sweep and the family
        simulate(p(8.0, 30.0 * 1.0037), transient_s=0.05, n_sensor=50)  # the rig: a jittered speed, no exact plan
        simulate(p(5.5, 30.0), transient_s=0.0, revolutions=1, dense_stride=1, sensor=False)  # the orbits
        print(json.dumps({"before": before, "after": signatures([kernel])}))
    """)
    assert len(found["before"]["bearingrqa.model.kernel.integrate_rk4"]) == 1
    assert found["after"] == found["before"]


def test_the_rqa_compile_case_covers_the_runs_rqa():
    """After compile_kernels, the RQA of conditioned windows (the experiment's estimated and the model's fixed
    embedding) adds no specialisation of any RQA kernel."""
    found = _fresh("""
        import numpy as np, yaml
        from bearingrqa.rqa import RQASettings, compile_kernels, rqa_windows
        from bearingrqa.rqa import _kernels, _network, _simd
        modules = [_kernels, _network, _simd]
        settings = RQASettings.from_config(yaml.safe_load(open("../config/config.yaml")))
        compile_kernels(settings)
        before = signatures(modules)
        windows = np.cumsum(np.random.default_rng(3).normal(size=(2, 3000)), axis=1)
        windows = (windows - windows.mean(axis=1, keepdims=True)) / windows.std(axis=1, keepdims=True)
        rqa_windows(windows, settings, np.int64(7), np.int64(5))  # tau and m as a windows file gives them
        rqa_windows(windows, settings, 5, 5)  # the model's fixed embedding
        print(json.dumps({"before": before, "after": signatures(modules)}))
    """)
    assert found["before"]["bearingrqa.rqa._kernels.pack_rows"]
    assert found["after"] == found["before"]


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
    """As if compile_kernels had run again after everything else, under another library version: a newer marker
    with other contents (Snakemake reruns on a newer input only when its checksum changed too)."""
    run = copy_run(small_run, tmp_path / "run")
    later = time.time() + 60
    for stage in KERNEL_USERS:
        marker = run / "results" / "kernels" / f"{stage}.txt"
        assert marker.read_text().startswith(f"{stage} kernels ready")
        marker.write_text(f"{stage} kernels ready in numba's cache (bearingrqa 99.0)\n")
        os.utime(marker, (later, later))
    proc = snakemake(["report", "-n", "--configfile", "config/test.yaml"], run)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr, (proc.stdout + proc.stderr)[-3000:]
