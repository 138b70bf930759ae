"""SLURM execution (issue 7): the resource declarations, the profile, and a real one-node SLURM run.

The real run (tests/slurm/run_slurm_test.sh) installs and starts slurmctld, slurmd and munged as root, so it
runs only where that is allowed: as root, with apt-get, and when asked for with BEARINGRQA_SLURM_TEST=1
(`.ci/run` sets it for the README's test command, so it runs beside the other tests). Otherwise it is skipped with
the reason. BEARINGRQA_SLURM_TEST=0 skips it everywhere.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "tests" / "slurm" / "run_slurm_test.sh"
COMPARE = REPO / "tests" / "slurm" / "compare_cubes.py"
RUNS_CODE = ("script:", "shell:", "run:", "notebook:", "wrapper:")


def _rule_blocks():
    for smk in sorted((REPO / "workflow" / "rules").glob("*.smk")):
        for block in re.split(r"\n(?=rule )", smk.read_text())[1:]:
            yield smk.name, block.split(":")[0].removeprefix("rule "), block


def test_every_rule_that_runs_code_declares_threads_mem_and_runtime():
    seen = 0
    for smk, name, block in _rule_blocks():
        if not any(k in block for k in RUNS_CODE):
            continue  # target rules (inputs only) run nothing
        seen += 1
        assert re.search(r"\n    threads: \d+", block), f"{smk}: {name} has no threads"
        assert "\n    resources:" in block, f"{smk}: {name} has no resources"
        assert "mem_mb=" in block and "runtime=" in block, f"{smk}: {name} lacks mem_mb or runtime"
        assert "\n    benchmark:" in block, f"{smk}: {name} has no benchmark"
    assert seen >= 20


def test_per_recording_jobs_form_the_recording_group():
    groups = {name: re.search(r'\n    group: "(\w+)"', block) for _, name, block in _rule_blocks()}
    for name in ("validate_batch", "prepare_batch", "rqa_batch"):
        assert groups[name] and groups[name].group(1) == "recording", name


def test_profile_uses_the_slurm_executor_and_known_options():
    profile = yaml.safe_load((REPO / "profiles" / "slurm" / "config.yaml").read_text())
    assert profile["executor"] == "slurm"
    assert any(str(g).startswith("recording=") for g in profile["group-components"])
    resources = dict(str(r).split("=", 1) for r in profile["default-resources"])
    assert {"mem_mb", "runtime"} <= set(resources)
    # every slurm-* key must be an option of the installed plugin (no guessed names)
    plugin = pytest.importorskip("snakemake_executor_plugin_slurm")
    fields = set(plugin.ExecutorSettings.__dataclass_fields__)
    for key in profile:
        if key.startswith("slurm-"):
            assert key.removeprefix("slurm-").replace("-", "_") in fields, key


def test_full_config_is_ten_minute_recordings():
    full = yaml.safe_load((REPO / "config" / "full.yaml").read_text())
    assert full["rig"]["n_samples"] == 600 * full["rig"]["fs_hz"] == 937500
    assert full["preprocessing"]["window_step_samples"] == full["preprocessing"]["window_samples"]


def _why_not_real_run():
    flag = os.environ.get("BEARINGRQA_SLURM_TEST", "")
    if flag != "1":
        return "set BEARINGRQA_SLURM_TEST=1 to run the real SLURM test (root, apt-get; starts SLURM daemons)"
    if os.geteuid() != 0:
        return "the real SLURM test needs root (it starts munged, slurmctld and slurmd)"
    if shutil.which("apt-get") is None and shutil.which("slurmctld") is None:
        return "the real SLURM test needs apt-get (Debian) or an installed slurmctld/slurmd/munge"
    if Path("/etc/slurm/slurm.conf").exists():
        return "/etc/slurm/slurm.conf exists: a configured SLURM host, the test will not touch it"
    return None


@pytest.mark.skipif(_why_not_real_run() is not None, reason=_why_not_real_run() or "")
def test_real_slurm_run_matches_local_run(request, tmp_path):
    """Small config (config/test.yaml, results/rqa/experiment.nc) through `--executor slurm` on a one-node
    cluster equals the local run, number for number; the daemons are gone afterwards. The local run is the tests'
    shared small run (the same config, run with the default profile): the SLURM run starts first, and mostly waits
    on SLURM's status polls while the small run is built or read."""
    cube, log = tmp_path / "slurm_experiment.nc", tmp_path / "slurm_test.log"
    # the venv running pytest has snakemake and the plugin
    env = dict(os.environ, BEARINGRQA_VENV=sys.prefix, SLURM_CUBE_OUT=str(cube))
    with open(log, "w") as sink:  # a file, not a pipe: nothing reads it while the test waits for the small run
        proc = subprocess.Popen(["bash", str(SCRIPT)], cwd=REPO, env=env, stdout=sink, stderr=subprocess.STDOUT)
    try:
        local = request.getfixturevalue("small_run") / "results" / "rqa" / "experiment.nc"
        proc.wait(timeout=900)
    finally:
        if proc.poll() is None:
            proc.terminate()  # the script's trap stops the daemons
            proc.wait(timeout=60)
    out = log.read_text()
    assert proc.returncode == 0, out[-6000:]
    assert "PASSED (SLURM run" in out, out[-3000:]
    compared = subprocess.run([sys.executable, str(COMPARE), str(cube), str(local)], capture_output=True, text=True)
    assert compared.returncode == 0 and "cubes identical" in compared.stdout, compared.stdout + compared.stderr
    for daemon in ("slurmctld", "slurmd", "munged"):
        left = subprocess.run(["pgrep", "-f", f"{daemon} .*bearingrqa-slurm"], capture_output=True, text=True)
        assert left.stdout.strip() == "", f"{daemon} still running: {left.stdout}"
