"""A shared folder is safe, and resume stays plain (issue 30): two runs started at once in one folder run each job
once (the second stops at once with one line naming the first) and make what a run alone makes (the suite's shared
small run of config/test.yaml, tests/conftest.py), and the lock of a run that is gone is cleared
(src/bearingrqa/runlock.py; the kill -9 resume itself is tests/test_resume.py)."""

import contextlib
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest
import xarray as xr
from snakemake_runs import call_env, copy_run, snakemake

from bearingrqa import runlock

TARGET = "results/rqa/model.nc"
MODEL_RQA = ("results/model/windows_30Hz.nc", "results/model/rqa_30Hz.nc", TARGET)  # what its last three jobs make
# (model_windows, model_rqa, model_cube of config/test.yaml; its compile and simulate jobs are done)


def _prepared(small_run, root):
    """A copy of the suite's small run (built with the default profile, as the plain command) without the files of
    the model branch's last three jobs, and the command that makes them again."""
    copy_run(small_run, root)
    for name in MODEL_RQA:
        (root / name).unlink()
    return [sys.executable, "-m", "snakemake", "-j1", TARGET, "--configfile", "config/test.yaml"]


def _alone(small_run, root):
    """What the command does alone in such a copy (the dry run's jobs and the NetCDF files they make)."""
    command = _prepared(small_run, root)
    proc = snakemake([*command[3:], "-n"], root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    jobs = proc.stdout.split("Job stats:")[1].split("total")[1].split()[0]
    outputs = [path for line in proc.stdout.splitlines() if line.startswith("    output: ")
               for path in line.removeprefix("    output: ").split(", ")]
    return int(jobs), sorted(Path(p) for p in outputs if p.endswith(".nc"))


def test_two_runs_at_once_run_each_job_once(tmp_path, small_run):
    shared = tmp_path / "shared"
    command = _prepared(small_run, shared)
    runs = {}
    for name in ("first", "second"):
        with open(tmp_path / f"{name}.log", "w") as log:
            runs[name] = subprocess.Popen(command, cwd=shared, stdout=log, stderr=subprocess.STDOUT, env=call_env())
    first, second = runs.values()
    ended, deadline = {}, time.monotonic() + 300
    while len(ended) < len(runs) and time.monotonic() < deadline:
        ended.update({run: time.monotonic() for run in runs.values() if run not in ended and run.poll() is not None})
        time.sleep(0.1)
    for run in runs.values():
        run.kill()
        run.wait()
    logs = {run: (tmp_path / f"{name}.log").read_text() for name, run in runs.items()}
    alone_jobs, alone_files = _alone(small_run, tmp_path / "single")  # a run alone made them in small_run
    assert sorted([first.returncode, second.returncode]) == [0, 1], (logs[first][-2000:], logs[second][-2000:])
    winner, loser = (first, second) if first.returncode == 0 else (second, first)
    refusal = [line for line in logs[loser].splitlines() if "another bearing-rqa run" in line]
    assert len(refusal) == 1 and f"(PID {winner.pid}, started " in refusal[0], logs[loser]
    assert refusal[0].endswith(f" on host {socket.gethostname()}): wait for it to finish, or stop it")
    assert ended[loser] < ended[winner], "the second run must stop at once, not wait for the first"
    assert "Building DAG" not in logs[loser] and "Finished jobid" not in logs[loser]  # it ran no job
    assert logs[winner].count("Finished jobid") == alone_jobs == 3
    assert "3 of 3 steps (100%) done" in logs[winner]
    assert not (shared / runlock.OWNER_FILE).exists() and not (shared / runlock.SNAKEMAKE_LOCKS).exists()
    assert alone_files == sorted(Path(name) for name in MODEL_RQA)
    for name in alone_files:  # made again once, as the run alone made them
        with xr.open_dataset(shared / name) as a, xr.open_dataset(small_run / name) as b:
            xr.testing.assert_identical(a, b)


# --- the lock module -------------------------------------------------------------------------------------------


def _plant(folder, **owner):
    path = folder / runlock.OWNER_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"host": socket.gethostname(), "started": "2026-12-18 12:00:01", **owner}))
    (folder / runlock.SNAKEMAKE_LOCKS).mkdir(exist_ok=True)
    (folder / runlock.SNAKEMAKE_LOCKS / "0.output.lock").write_text("results/rqa/model.nc\n")
    return path


@pytest.fixture()
def sleeper():
    child = subprocess.Popen(["sleep", "60"])
    yield child
    child.kill()
    child.wait()


def test_an_alive_owner_is_refused_with_one_line(tmp_path):
    me = runlock.this_process()
    path = _plant(tmp_path, **{**me, "started": "2026-12-18 12:00:01"})
    with pytest.raises(runlock.RunLocked) as refused:
        runlock.acquire(tmp_path, log=pytest.fail)
    assert str(refused.value) == (f"another bearing-rqa run is working in this folder (PID {os.getpid()}, started "
                                  f"2026-12-18 12:00:01 on host {socket.gethostname()}): wait for it to finish, "
                                  "or stop it")
    assert json.loads(path.read_text())["started"] == "2026-12-18 12:00:01"  # left alone, locks too
    assert (tmp_path / runlock.SNAKEMAKE_LOCKS / "0.output.lock").exists()


def test_an_owner_on_another_host_is_refused(tmp_path):
    _plant(tmp_path, pid=1, host="node-elsewhere", started="2026-12-18 12:00:01")
    with pytest.raises(runlock.RunLocked, match=r"PID 1, started 2026-12-18 12:00:01 on host node-elsewhere\)"):
        runlock.acquire(tmp_path)


def _assert_cleared(folder, pid, logged):
    assert logged == [f"cleared the stale lock of PID {pid} (started 2026-12-18 12:00:01): that run is no longer "
                      "running"]
    assert not (folder / runlock.SNAKEMAKE_LOCKS).exists()
    assert json.loads((folder / runlock.OWNER_FILE).read_text())["pid"] == os.getpid()


def test_a_dead_owner_is_cleared(tmp_path):
    gone = subprocess.Popen(["true"])
    gone.wait()
    _plant(tmp_path, pid=gone.pid, process_start=12345)
    logged = []
    owner = runlock.acquire(tmp_path, log=logged.append)
    _assert_cleared(tmp_path, gone.pid, logged)
    runlock.release(tmp_path, owner)
    assert not (tmp_path / runlock.OWNER_FILE).exists()


@pytest.mark.parametrize("recorded", ["other start time", "no start time"])
def test_a_reused_pid_is_stale(tmp_path, sleeper, recorded):
    """The PID runs again, but it is a live `sleep`, not the run that wrote the file."""
    start = runlock.process_start(sleeper.pid)
    _plant(tmp_path, pid=sleeper.pid, process_start=start - 1 if recorded == "other start time" else None)
    logged = []
    runlock.acquire(tmp_path, log=logged.append)
    _assert_cleared(tmp_path, sleeper.pid, logged)


def test_release_leaves_another_runs_owner_file(tmp_path, sleeper):
    path = _plant(tmp_path, pid=sleeper.pid)
    runlock.release(tmp_path, {"pid": os.getpid()})
    assert path.exists()


def _workflow(seen, main=True, lock=True):
    """A stand-in for Snakemake's Workflow: ``execute`` records who holds the owner file while it runs."""
    def execute(executor_plugin, fail=False):
        path = runlock.OWNER_FILE
        seen.append(path.exists() and json.loads(path.read_text())["pid"])
        if fail:
            raise RuntimeError("a job failed")

    return SimpleNamespace(execute=execute, unlock=lambda: None, is_main_process=main,
                           execution_settings=SimpleNamespace(lock=lock))


def _plugin(dryrun=False):
    return SimpleNamespace(common_settings=SimpleNamespace(dryrun_exec=dryrun))


@pytest.mark.parametrize(("settings", "dryrun", "fail", "held"), [
    ({}, False, False, True), ({}, False, True, True),  # a run, and a run whose job fails: released either way
    ({"main": False}, False, False, False),  # a job invocation (--mode subprocess / remote) re-parsing the Snakefile
    ({"lock": False}, False, False, False), ({}, True, False, False)])  # --nolock, a dry run
def test_guard_holds_the_owner_file_in_real_runs_only(tmp_path, monkeypatch, settings, dryrun, fail, held):
    monkeypatch.chdir(tmp_path)
    seen = []
    workflow = _workflow(seen, **settings)
    runlock.guard_runs(workflow, SimpleNamespace(warning=pytest.fail, error=pytest.fail))
    with pytest.raises(RuntimeError) if fail else contextlib.nullcontext():
        workflow.execute(executor_plugin=_plugin(dryrun), fail=fail)
    assert seen == [os.getpid() if held else False] and not runlock.OWNER_FILE.exists()


def test_guard_stops_a_second_run_and_unlock_clears(tmp_path, monkeypatch, sleeper):
    monkeypatch.chdir(tmp_path)
    _plant(tmp_path, pid=sleeper.pid, process_start=runlock.process_start(sleeper.pid))
    seen, errors = [], []
    workflow = _workflow(seen)
    runlock.guard_runs(workflow, SimpleNamespace(warning=pytest.fail, error=errors.append))
    with pytest.raises(SystemExit) as stopped:
        workflow.execute(executor_plugin=_plugin())
    assert stopped.value.code == 1 and seen == [] and len(errors) == 1 and f"(PID {sleeper.pid}," in errors[0]
    workflow.execute(executor_plugin=_plugin(dryrun=True))  # a dry run beside a run goes on
    assert seen == [sleeper.pid]
    workflow.unlock()  # --unlock removes the owner file with Snakemake's locks
    assert not runlock.OWNER_FILE.exists()
