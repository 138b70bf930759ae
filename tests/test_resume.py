"""A run killed halfway resumes with the same command (issue 23): the default workflow profile (profiles/default,
read by Snakemake 9 when no --workflow-profile is given) reruns the incomplete jobs, and the killed run's lock is
recognised as stale and cleared (issue 30: no --unlock, Snakemake's lock stays on); the resumed run's NetCDF files
are identical to a clean run's."""

import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import xarray as xr
import yaml

from bearingrqa.experiment.rig import recording_csv_text
from bearingrqa.runlock import OWNER_FILE

BEARINGS = ("K1", "K2", "K3", "K4")  # four batches at -j2: some always left when the first is done
TARGETS = [f"results/windows/{b}" for b in BEARINGS]  # validate and prepare: no RQA (keeps the test short)


def _checkout(repo, root):
    """A scratch copy of the workflow (with its default profile) analysing eight small recordings of four bearings
    (a validate and a prepare job each), so that a kill lands between jobs and inside one."""
    for name in ("Snakefile", "workflow", "config", "profiles"):
        src = repo / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, root / name)
    data = root / "data"
    data.mkdir()
    rng = np.random.default_rng(0)
    rows = []
    for k in range(2 * len(BEARINGS)):
        t = np.arange(8000) / 2000.0
        acc = np.sin(2 * np.pi * 30 * t) + 0.3 * np.sin(2 * np.pi * (150 + 10 * k) * t) + 0.2 * rng.normal(size=t.size)
        (data / f"r{k}.csv").write_text(recording_csv_text(pd.DataFrame({"time_s": t, "acc_vertical": acc})))
        rows.append({"bearing": BEARINGS[k % len(BEARINGS)], "ric_um": 8 * (k + 1), "speed_hz": 30, "path": f"r{k}.csv",
                     "fs_hz": 2000.0})
    pd.DataFrame(rows).to_csv(data / "manifest.csv", index=False)
    (root / "config" / "resume.yaml").write_text(yaml.safe_dump({"experiment": {"manifest": "data/manifest.csv"}}))
    return [sys.executable, "-m", "snakemake", *TARGETS, "-j2", "--configfile", "config/test.yaml",
            "config/resume.yaml"]


def _netcdf(root):
    return sorted(p.relative_to(root) for p in (root / "results").rglob("*.nc"))


def test_killed_run_resumes_with_the_same_command(repo, tmp_path):
    killed, clean = tmp_path / "killed", tmp_path / "clean"
    killed.mkdir()
    clean.mkdir()
    command = _checkout(repo, killed)
    _checkout(repo, clean)
    run = subprocess.Popen(command, cwd=killed, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and run.poll() is None:
        if list((killed / "results" / "windows").glob("*/*.nc")):  # some outputs exist, not all yet
            break
        time.sleep(0.2)
    assert run.poll() is None, "the run ended before it could be killed"
    os.killpg(run.pid, signal.SIGKILL)  # kill -9 the whole process group: Snakemake and its running jobs
    run.wait()
    assert len(_netcdf(killed)) < 2 * len(BEARINGS) and list((killed / ".snakemake" / "locks").glob("*.lock"))
    assert f'"pid": {run.pid},' in (killed / OWNER_FILE).read_text()  # the killed run's lock is left behind
    resumed = subprocess.run(command, cwd=killed, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert f"cleared the stale lock of PID {run.pid} (started " in resumed.stderr
    assert "that run is no longer running" in resumed.stderr and not (killed / OWNER_FILE).exists()
    fresh = subprocess.run(command, cwd=clean, capture_output=True, text=True, timeout=300)
    assert fresh.returncode == 0, fresh.stderr[-3000:]
    files = _netcdf(clean)
    assert files == _netcdf(killed) and len(files) == 2 * len(BEARINGS)
    for name in files:
        with xr.open_dataset(killed / name) as a, xr.open_dataset(clean / name) as b:
            xr.testing.assert_identical(a, b)
