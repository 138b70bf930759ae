"""Warm jobs (issue 30): a rule script forked from the warm server behaves as ``python script.py`` does (the oracle:
the same script run cold), a job whose client or starter goes is killed, a job the server cannot run as it would
run cold runs cold, and the workflow's outputs are the same warm and cold (src/bearingrqa/warmjobs)."""

import json
import os
import shlex
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import xarray as xr
from snakemake_runs import copy_run, snakemake

from bearingrqa import warmjobs

pytestmark = pytest.mark.skipif(not warmjobs.supported(), reason="warm jobs need Linux (fork, pidfd_open)")

PROBE = """\
import json, os, sys, tempfile
print(json.dumps({"argv": sys.argv, "path0": sys.path[0], "cwd": os.getcwd(), "name": __name__,
                  "file": __file__, "tmp": tempfile.gettempdir(),
                  "numpy_threads": os.environ.get("OPENBLAS_NUM_THREADS"), "line_buffered": sys.stdout.line_buffering,
                  "stdin": sys.stdin.read()}))
print("to stderr", file=sys.stderr)
"""


@pytest.fixture(scope="module")
def server():
    """A server started as from a shell that exports what a venv's activate does (PS1, which bash drops)."""
    started = warmjobs.WarmServer(environ=dict(os.environ, PS1="(.venv) $ ", PS2="> "))
    assert started.socket_path() is not None
    yield started
    started.stop()


def job_env(server, **extra):
    """A job's environment as Snakemake's shell gives it for one thread: the server's (``extra`` changed)."""
    return dict(server.env, **extra)


def _script(folder: Path, body: str) -> Path:
    path = folder / "scripts" / "job.py"
    path.parent.mkdir(exist_ok=True)
    path.write_text(textwrap.dedent(body))
    return path


def run_both(server, script: Path, cwd: Path, env: dict, stdin: str = ""):
    """(cold, warm): the script run as ``python script.py`` and through the client, each as a CompletedProcess."""
    cold = subprocess.run([sys.executable, str(script)], cwd=cwd, env=env, input=stdin, capture_output=True,
                          text=True, timeout=60)
    warm = subprocess.run(client_command(server, script), cwd=cwd, env=env, input=stdin, capture_output=True,
                          text=True, timeout=60)
    return cold, warm


def client_command(server, script, usage=""):
    return [sys.executable, "-I", "-S", str(warmjobs.CLIENT), server.socket_path(), str(script), str(usage)]


def test_a_warm_script_sees_what_a_cold_one_sees(server, tmp_path):
    script = _script(tmp_path, PROBE + "open('parent', 'w').write(str(os.getppid()))\n")
    cold, warm = run_both(server, script, tmp_path, job_env(server, TMPDIR=str(tmp_path)), stdin="from stdin")
    assert int((tmp_path / "parent").read_text()) == server.process.pid  # the second ran warm
    assert cold.returncode == warm.returncode == 0
    assert (warm.stdout, warm.stderr) == (cold.stdout, cold.stderr)
    seen = json.loads(warm.stdout)
    assert seen["path0"] == str(script.parent) and seen["tmp"] == str(tmp_path) and seen["stdin"] == "from stdin"


def _declined(server):
    return dict(job_env(server), PYTHONPATH="/elsewhere")  # the imports would differ: run cold


@pytest.mark.parametrize("body", [
    "print('done')",
    "import sys; sys.exit(3)",
    "import sys; sys.exit('a message on stderr')",
    "def inner():\n    raise ValueError('boom')\ninner()",
    "import atexit; atexit.register(print, 'at exit')\nimport threading, time\n"
    "threading.Thread(target=lambda: (time.sleep(0.2), print('thread joined'))).start()",
    "import os, signal; os.kill(os.getpid(), signal.SIGTERM)",
])
def test_status_output_and_traceback_are_a_cold_runs(server, tmp_path, body):
    script = _script(tmp_path, body)
    cold, warm = run_both(server, script, tmp_path, job_env(server))
    assert (warm.returncode, warm.stdout, warm.stderr) == (cold.returncode, cold.stdout, cold.stderr)


def test_only_what_imports_could_not_have_read_may_differ():
    from bearingrqa.warmjobs.server import environment_mismatch

    own, imports_set = {"PYTHONPATH": "src", "HOME": "/h"}, {"HDF5_PLUGIN_PATH": "/netCDF4/plugins"}
    assert environment_mismatch(dict(own, TMPDIR="/t", SHLVL="2", _="/bin/python"), own, imports_set) is None
    assert environment_mismatch(dict(own, HDF5_PLUGIN_PATH="/netCDF4/plugins"), own, imports_set) is None
    assert environment_mismatch(dict(own, HDF5_PLUGIN_PATH="/elsewhere"), own, imports_set) == "HDF5_PLUGIN_PATH"
    assert environment_mismatch(dict(own, PYTHONPATH="other"), own, imports_set) == "PYTHONPATH"
    assert environment_mismatch({"HOME": "/h"}, own, imports_set) == "PYTHONPATH"  # one the job lacks
    assert environment_mismatch(dict(own, NUMBA_OPT="0"), own, imports_set) == "NUMBA_OPT"


def _parent_of(server, env, tmp_path, socket_path=None, through_bash=False):
    """The script's parent (the server where it ran warm, else the test: the client became the script), and what
    the client said on stderr; ``through_bash``: the client run by bash, as Snakemake's shell runs it."""
    script = _script(tmp_path, "import os; print(os.getppid())")
    command = client_command(server, script)
    if socket_path:
        command[4] = socket_path
    if through_bash:
        command = ["bash", "-c", "set -euo pipefail; " + shlex.join(command)]
    proc = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return int(proc.stdout), proc.stderr


def test_a_job_the_server_cannot_run_as_a_cold_one_runs_cold(server, tmp_path):
    assert _parent_of(server, job_env(server), tmp_path) == (server.process.pid, "")
    assert _parent_of(server, job_env(server), tmp_path, through_bash=True) == (server.process.pid, "")
    cold = "warm jobs: this job runs cold ({})\n"
    assert _parent_of(server, _declined(server), tmp_path) == (os.getpid(), cold.format(
        "environment differs on PYTHONPATH"))
    assert _parent_of(server, job_env(server, OPENBLAS_NUM_THREADS="2"), tmp_path) == (os.getpid(), cold.format(
        "environment differs on OPENBLAS_NUM_THREADS"))  # a rule with threads: 2
    assert _parent_of(server, job_env(server), tmp_path, socket_path=str(tmp_path / "none")) == (
        os.getpid(), cold.format("the warm server is not there"))


def _wait_for(path: Path, seconds=30):
    deadline = time.monotonic() + seconds
    while not path.exists():
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.05)
    return [int(pid) for pid in path.read_text().split()]


def _gone(pid, seconds=10):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


SLEEPER = """\
import os, subprocess, time
child = subprocess.Popen(["sleep", "60"])  # what the job started goes with it
open("pids.tmp", "w").write(f"{os.getpid()} {child.pid}")
os.rename("pids.tmp", "pids")
time.sleep(60)
"""


def test_a_job_whose_client_is_killed_is_killed(server, tmp_path):
    client = subprocess.Popen(client_command(server, _script(tmp_path, SLEEPER)), cwd=tmp_path, env=job_env(server))
    job, grandchild = _wait_for(tmp_path / "pids")
    client.kill()  # Snakemake stops the job (or dies): the job and what it started end too
    client.wait()
    assert _gone(job) and _gone(grandchild)


def test_a_benchmarked_job_gets_its_own_usage(server, tmp_path):
    from snakemake.benchmark import BenchmarkRecord

    script = _script(tmp_path, "import numpy as np\nx = np.ones(40_000_000)\nprint(x.sum())")  # 320 MB
    usage = tmp_path / "usage.json"
    proc = subprocess.run(client_command(server, script, usage), cwd=tmp_path, env=job_env(server),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    record = BenchmarkRecord(running_time=2.0)
    warmjobs.record_usage(record, json.loads(usage.read_text()))
    row = record.to_tsv(extended_fmt=False).split("\t")
    assert float(row[2]) > 320  # max_rss (MB): the job's, not the client's ~10 MB
    assert row[3:6] == ["-", "-", "-"]  # VMS, USS, PSS: not measured
    assert 0 < float(row[9]) < 30 and float(row[8]) == pytest.approx(100 * float(row[9]) / 2.0, abs=0.3)


class FakeScript:
    """Snakemake's PythonScript, as far as the patch uses it: the command it would run."""

    def __init__(self, **settings):
        self.conda_env = self.container_img = self.env_modules = self.bench_record = None
        self.__dict__.update(settings)
        self.commands = []

    def execute_script(self, fname, edit=False):
        self.commands.append(("cold", fname))

    def _execute_cmd(self, cmd, **kwargs):
        self.commands.append(("warm", kwargs["fname"], kwargs["warm_socket"]))


def test_install_patches_only_where_switched_on(server, tmp_path):
    cls = type("PythonScript", (FakeScript,), {})
    assert warmjobs.install(cls, environ={warmjobs.SWITCH: "0"}) is None
    assert cls.execute_script is FakeScript.execute_script
    warmjobs.install(cls, environ={})
    attached = warmjobs.install(cls, environ={warmjobs.SERVER_VARIABLE: server.socket_path()})  # a running server
    assert cls.execute_script.__wrapped__ is FakeScript.execute_script  # installed twice: wraps the original once
    plain, conda = cls(), cls(conda_env="envs/x")
    plain.execute_script("a.py")
    conda.execute_script("b.py")  # another interpreter: cold
    assert plain.commands == [("warm", "a.py", server.socket_path())] and conda.commands == [("cold", "b.py")]
    assert attached.process is None  # it started none of its own
    gone = warmjobs.install(cls, environ={warmjobs.SERVER_VARIABLE: str(tmp_path / "no-such-socket")})
    assert gone.socket_path() is None  # a server that is not there: cold
    cls().execute_script("c.py")


def test_the_workflow_makes_the_same_numbers_warm_and_cold(small_run, tmp_path, monkeypatch):
    """The suite's small run ran warm (its log says so); its model RQA and cube made again cold are the same."""
    logs = "".join(p.read_text() for p in (small_run / ".snakemake" / "log").glob("*.log"))
    assert "warm jobs: rule scripts run in children of one warm interpreter" in logs
    benchmarks = {p.relative_to(small_run): p.read_text().splitlines()[1].split("\t")
                  for p in (small_run / "results" / "benchmarks").rglob("*.tsv")}
    assert len(benchmarks) >= 20
    for name, row in benchmarks.items():  # every benchmarked job ran warm: its own peak RSS (MB), from wait4
        assert float(row[2]) > 100 and row[3] == "-", (name, row)
    root = copy_run(small_run, tmp_path / "cold")
    made = ("results/model/rqa_30Hz.nc", "results/rqa/model.nc")  # model_rqa (numba kernels), model_cube
    for name in made:
        (root / name).unlink()
    monkeypatch.setenv(warmjobs.SWITCH, "0")
    proc = snakemake(["-j1", "results/rqa/model.nc", "--configfile", "config/test.yaml"], root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "warm jobs" not in proc.stderr and "2 of 2 steps (100%) done" in proc.stderr
    for name in made:
        with xr.open_dataset(root / name) as a, xr.open_dataset(small_run / name) as b:
            xr.testing.assert_identical(a, b)


def test_the_server_ends_with_its_starter_and_kills_its_jobs(server, tmp_path):
    """Last in the file: it stops the module's server (as the end of the Snakemake process that started it would)."""
    client = subprocess.Popen(client_command(server, _script(tmp_path, SLEEPER)), cwd=tmp_path, env=job_env(server))
    job, _ = _wait_for(tmp_path / "pids")
    server.process.stdin.close()  # what the starter's exit, kill -9 included, does
    assert server.process.wait(timeout=10) == 0 and _gone(job)
    assert client.wait(timeout=10) == 1  # the client says the server stopped first


def test_a_job_dies_with_a_server_that_is_killed(tmp_path):
    """A server of its own, killed with SIGKILL (it cannot kill its jobs): the kernel ends its job (PDEATHSIG)."""
    own = warmjobs.WarmServer()
    try:
        client = subprocess.Popen(client_command(own, _script(tmp_path, SLEEPER)), cwd=tmp_path, env=job_env(own))
        job, _ = _wait_for(tmp_path / "pids")
        own.process.kill()
        assert _gone(job)
        assert client.wait(timeout=10) == 1
    finally:
        own.stop()
