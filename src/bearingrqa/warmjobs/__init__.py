"""Warm jobs: the rule scripts of a run are forked from one interpreter that has imported the libraries.

Snakemake 9 starts every ``script:`` job as ``python script.py``, and a rule script of this workflow spends 1-3 s
of CPU on its imports (numpy, pandas, xarray, matplotlib, numba, scipy, the library) before its first line of
work. :func:`install` (called by the Snakefile) makes Snakemake start the script through a ~40 ms client
(:mod:`~bearingrqa.warmjobs.client`) instead, which hands it to a warm server started by the run's first job
(:mod:`~bearingrqa.warmjobs.server`); everything else about the job stays Snakemake's: the shell command, its
environment, its log, how it is stopped. The numbers are the same (the same code runs on the same inputs),
and a job runs cold, as before, where

* ``BEARINGRQA_WARM_JOBS=0`` is set (the switch, read when the Snakefile is parsed);
  (``BEARINGRQA_WARM_SERVER=SOCKET`` makes a run use a server that is running already instead of its own: the
  tests share one among their Snakemake calls, tests/snakemake_runs.py);
* the job runs in a conda env, a container or with environment modules (another interpreter);
* the platform lacks what the server needs (Linux: ``fork``, ``pidfd_open``, ``SCM_RIGHTS``);
* the server cannot start, has gone, or declines the job: an environment that differs from the server's on
  anything its imports could have read (``PYTHONPATH``, thread counts, ``NUMBA_*``, ...; e.g. a rule with
  ``threads: 2``, as the server's thread variables are Snakemake's for one thread).

The server lives as long as the Snakemake process that started it (its standard input is a pipe from it).
A benchmarked job's record (``benchmark:``) gets the job's own peak RSS, CPU time and block I/O from the
server's ``wait4``, as Snakemake's sampling cannot see a process outside its job's process tree; VMS, USS and
PSS are not known there and read ``-``.

Standard library only: the Snakefile imports it at parse time.
"""

from __future__ import annotations

import atexit
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

SWITCH = "BEARINGRQA_WARM_JOBS"
SERVER_VARIABLE = "BEARINGRQA_WARM_SERVER"  # the socket of a server already running, for several Snakemake runs
CLIENT = Path(__file__).with_name("client.py")
# What Snakemake's shell sets to the job's thread count (snakemake/shell.py); the server holds them at one thread
THREAD_VARIABLES = ("OMP_NUM_THREADS", "GOTO_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                    "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


def supported() -> bool:
    """Whether this platform has what the server needs."""
    return sys.platform.startswith("linux") and hasattr(os, "pidfd_open") and hasattr(socket, "send_fds")


def enabled(environ=os.environ) -> bool:
    """Whether warm jobs are on: the platform has what they need and ``BEARINGRQA_WARM_JOBS`` is not ``0``."""
    return supported() and environ.get(SWITCH, "1").strip() != "0"


class WarmServer:
    """Starts the server on first use, from any of Snakemake's job threads, and stops it at exit; or, given
    ``socket``, uses a server that runs already (started by another process, which stops it)."""

    def __init__(self, logger=None, environ: dict[str, str] | None = None, socket: str | None = None):
        self.logger = logger
        self.environ = environ  # the server's environment without the thread variables; None: os.environ
        self.attached = socket
        self.lock = threading.Lock()
        self.process: subprocess.Popen | None = None
        self.folder: str | None = None
        self.env: dict[str, str] = {}  # the server's environment: the jobs' it runs warm, bar the temp folder
        self.failed = False
        self.announced = False

    def socket_path(self) -> str | None:
        """The server's socket, the server started if need be; None where it cannot run."""
        if self.attached:
            if not os.path.exists(self.attached):
                return None
            if not self.announced:
                self.announced = True
                self._log(f"warm jobs: rule scripts run in children of one warm interpreter (already running, "
                          f"{SERVER_VARIABLE}={self.attached}); {SWITCH}=0 starts each cold")
            return self.attached
        with self.lock:
            if self.process is None and not self.failed:
                try:
                    self._start()
                except OSError as err:
                    self.failed = True
                    self._log(f"warm jobs: the server did not start ({err}); jobs start cold")
            if self.process is None or self.process.poll() is not None:
                return None
            return os.path.join(self.folder, "socket")

    def _start(self) -> None:
        self.folder = tempfile.mkdtemp(prefix="bearingrqa-warm-")
        atexit.register(self.stop)  # removes the folder even where the server does not start
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            listener.bind(os.path.join(self.folder, "socket"))
            listener.listen(64)
            self.env = dict(os.environ if self.environ is None else self.environ,
                            **{name: "1" for name in THREAD_VARIABLES})
            self.process = subprocess.Popen(
                [sys.executable, "-m", "bearingrqa.warmjobs.server", str(listener.fileno())],
                stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, env=self.env, pass_fds=(listener.fileno(),),
                start_new_session=True)
        finally:
            listener.close()
        self._log(f"warm jobs: rule scripts run in children of one warm interpreter (pid {self.process.pid}); "
                  f"{SWITCH}=0 starts each cold")

    def stop(self) -> None:
        """Close the server's standard input (it kills any job still running and exits) and remove its socket."""
        if self.process is not None:
            self.process.stdin.close()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
        if self.folder:
            shutil.rmtree(self.folder, ignore_errors=True)

    def _log(self, line: str) -> None:
        if self.logger is not None:
            self.logger.info(line)


def record_usage(bench_record, usage: dict) -> None:
    """Put the job's resource use, as the server measured it, in Snakemake's benchmark record."""
    bench_record.data_collected = True
    bench_record.max_rss = usage["max_rss_mb"]
    bench_record.max_vms = bench_record.max_uss = bench_record.max_pss = None
    bench_record.io_in, bench_record.io_out = usage["read_mb"], usage["written_mb"]
    bench_record.cpu_time = (bench_record.cpu_time or 0) + usage["cpu_s"]
    bench_record.cpu_usage = 100 * bench_record.cpu_time  # percent x s: mean_load = cpu_usage / running time


def install(python_script, logger=None, environ=os.environ) -> WarmServer | None:
    """Make the ``script:`` jobs of Snakemake's ``python_script`` class (``snakemake.script.PythonScript``, given
    by the Snakefile: the library imports no Snakemake) warm; the server, or None where jobs stay cold."""
    if not enabled(environ):
        return None
    run_cold = getattr(python_script.execute_script, "__wrapped__", python_script.execute_script)
    server = WarmServer(logger, socket=environ.get(SERVER_VARIABLE) or None)

    def execute_script(self, fname, edit=False):
        if edit or self.conda_env is not None or self.container_img is not None or self.env_modules is not None:
            return run_cold(self, fname, edit)
        sock = server.socket_path()
        if sock is None:
            return run_cold(self, fname, edit)
        usage_path = f"{fname}.usage.json" if self.bench_record is not None else ""
        try:
            self._execute_cmd("{warm_python} -I -S {warm_client:q} {warm_socket:q} {fname:q} {warm_usage:q}",
                              warm_python=sys.executable, warm_client=str(CLIENT), warm_socket=sock, fname=fname,
                              warm_usage=usage_path, is_python_script=True)
            if usage_path and os.path.exists(usage_path):
                with open(usage_path) as fh:
                    record_usage(self.bench_record, json.load(fh))
        finally:
            if usage_path and os.path.exists(usage_path):
                os.remove(usage_path)

    execute_script.__wrapped__ = run_cold
    python_script.execute_script = execute_script
    return server
