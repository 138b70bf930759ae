"""A run killed halfway resumes with the same command (issue 23): the default workflow profile (profiles/default,
read by Snakemake 9 when no --workflow-profile is given) reruns the incomplete jobs, and the killed run's lock is
recognised as stale and cleared (issue 30: no --unlock, Snakemake's lock stays on); the resumed run's NetCDF files
are identical to a clean run's (the suite's shared small run of config/test.yaml, tests/conftest.py)."""

import os
import shutil
import signal
import subprocess
import sys
import time

import xarray as xr
import yaml
from snakemake_runs import call_env, copy_run

from bearingrqa.runlock import OWNER_FILE


def _windows(root):
    return sorted(p.relative_to(root) for p in (root / "results" / "windows").rglob("*.nc"))


def _killable(small_run, root):
    """A copy of the small run (built with the default profile, as the plain command) whose checks and windows are
    removed: the command reruns a validate and a prepare job per bearing, one job at a time, so that a kill lands
    between jobs and inside one (validated, one batch's windows being written, the other batch's not begun: some
    always left)."""
    copy_run(small_run, root)
    bearings = sorted(p.name for p in (root / "results" / "windows").iterdir())
    for bearing in bearings:
        shutil.rmtree(root / "results" / "windows" / bearing)
        (root / "results" / "data" / "validated" / f"{bearing}.json").unlink()
    targets = [f"results/windows/{b}" for b in bearings]  # validate and prepare: no RQA (keeps the test short)
    return bearings, [sys.executable, "-m", "snakemake", *targets, "-j1", "--configfile", "config/test.yaml"]


def test_killed_run_resumes_with_the_same_command(tmp_path, small_run):
    killed = tmp_path / "killed"
    bearings, command = _killable(small_run, killed)
    rig = yaml.safe_load((killed / "config" / "test.yaml").read_text())["rig"]
    n_windows = len(bearings) * len(rig["ric_um"]) * len(rig["speeds_hz"])
    assert len(bearings) == rig["bearings"] >= 2  # a second batch is left when the first writes its windows
    run = subprocess.Popen(command, cwd=killed, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=call_env(),
                           start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and run.poll() is None:
        if list((killed / "results" / "windows").glob("*/*.nc")):  # some outputs exist, not all yet
            break
        time.sleep(0.2)
    assert run.poll() is None, "the run ended before it could be killed"
    os.killpg(run.pid, signal.SIGKILL)  # kill -9 the whole process group: Snakemake and its running jobs
    run.wait()
    assert len(_windows(killed)) < n_windows and list((killed / ".snakemake" / "locks").glob("*.lock"))
    assert f'"pid": {run.pid},' in (killed / OWNER_FILE).read_text()  # the killed run's lock is left behind
    resumed = subprocess.run(command, cwd=killed, capture_output=True, text=True, timeout=300, env=call_env())
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert f"cleared the stale lock of PID {run.pid} (started " in resumed.stderr
    assert "that run is no longer running" in resumed.stderr and not (killed / OWNER_FILE).exists()
    files = _windows(small_run)  # the clean run's (built with return code 0)
    assert files == _windows(killed) and len(files) == n_windows
    for name in files:
        with xr.open_dataset(killed / name) as a, xr.open_dataset(small_run / name) as b:
            xr.testing.assert_identical(a, b)
