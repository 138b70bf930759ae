"""The warm server: one interpreter that has imported the workflow's libraries forks one child per rule script.

A rule script started as ``python script.py`` spends 1-3 s of CPU importing numpy, pandas, xarray, matplotlib,
numba, scipy and the library before its first line of work; the default run starts ~110 of them. This server
imports them once (:data:`PRELOAD`, all of ``bearingrqa``), then, for each job a client hands it
(:mod:`bearingrqa.warmjobs.client`), forks a child that takes the client's standard streams, working folder,
environment (with what the imports set there, such as netCDF4's ``HDF5_PLUGIN_PATH``) and argv and runs the
script as ``__main__``, as ``python script.py`` would: ``sys.path[0]`` is the
script's folder, an uncaught exception goes through ``sys.excepthook`` and exits 1, ``SystemExit`` sets the
status, non-daemon threads are joined and ``atexit`` handlers run before the child exits. The child's exit
status and resource use (``wait4``) go back to the client.

It is single-threaded (one ``selectors`` loop), so nothing holds a lock when it forks. It declines a job whose
environment differs from its own on anything but :data:`RUN_TIME_VARIABLES` and what its imports set (the imports
it made would not be the job's: PYTHONPATH, thread counts, NUMBA_*, MPL*), and the client then runs the script
cold. It kills a job's process
group when the job's client goes away (Snakemake stopped the job), and kills every job and exits when its
standard input closes: the Snakemake process that started it ended, however it ended (``kill -9`` included). A job
also dies with the server (``PR_SET_PDEATHSIG``), should the server itself fail.

Run as ``python -m bearingrqa.warmjobs.server LISTEN_FD``: the listening socket is made by the starter
(:mod:`bearingrqa.warmjobs`), so clients can connect while the imports are still running.
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import importlib
import io
import os
import pkgutil
import runpy
import selectors
import signal
import socket
import sys
import tempfile
import threading

from bearingrqa.warmjobs import SERVER_VARIABLE
from bearingrqa.warmjobs.client import receive_message, send_message

# Third-party modules the library imports inside functions (for a job that needs them), imported here so that
# no job pays for them; the library's own modules are all imported as well (:func:`preload`).
PRELOAD = (
    "numpy", "pandas", "xarray", "netCDF4", "h5py", "numba", "threadpoolctl",
    "scipy.signal", "scipy.stats", "scipy.spatial", "scipy.special", "scipy.io", "scipy.optimize",
    "matplotlib.pyplot", "matplotlib.backends.backend_agg", "matplotlib.backends.backend_pdf",
    "sklearn.ensemble", "sklearn.linear_model", "sklearn.model_selection", "sklearn.inspection",
    "sklearn.pipeline", "sklearn.preprocessing", "sklearn.dummy", "sklearn.metrics",
    "papermill", "nbformat", "nbconvert", "jupyter_client.manager",
    "snakemake.script", "snakemake.iocontainers", "snakemake.logging",
)
# Environment variables a job may hold with other values than the server's, as nothing reads them at import: the
# temp folder (Snakemake's tmpdir resource), the server's own socket, and what the non-interactive bash that runs
# the job's command changes (it drops PS1 and PS2, which a venv's activate exports, and resets the others)
RUN_TIME_VARIABLES = frozenset({"TMPDIR", "TMP", "TEMP", "TEMPDIR", SERVER_VARIABLE,
                                "PS1", "PS2", "PS4", "IFS", "SHLVL", "_", "PWD", "OLDPWD", "BASHOPTS", "SHELLOPTS"})


def preload() -> None:
    """Import :data:`PRELOAD` and every module of ``bearingrqa`` (one that fails to import is left to its jobs)."""
    import bearingrqa

    names = list(PRELOAD) + [m.name for m in pkgutil.walk_packages(bearingrqa.__path__, "bearingrqa.")
                             if not m.name.startswith("bearingrqa.warmjobs")]
    for name in names:
        with contextlib.suppress(Exception):  # an optional reader's library missing: its job imports it itself
            importlib.import_module(name)


def _kill_group(pid: int) -> None:
    """SIGKILL the process group of job ``pid`` (the job and what it started), if it is still there."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(pid, signal.SIGKILL)


def environment_mismatch(job_env: dict[str, str], own_env: dict[str, str],
                         imports_set: dict[str, str] | None = None) -> str | None:
    """The first variable on which ``job_env`` differs from ``own_env`` (the server's as started), bar
    :data:`RUN_TIME_VARIABLES` and a variable the server's imports set (``imports_set``) that the job holds with the
    same value (its own imports set it too: netCDF4's ``HDF5_PLUGIN_PATH``); or None."""
    imports_set = imports_set or {}
    for key in sorted(set(job_env) | set(own_env)):
        if key in RUN_TIME_VARIABLES or (key in imports_set and job_env.get(key, imports_set[key]) == imports_set[key]):
            continue
        if job_env.get(key) != own_env.get(key):
            return key
    return None


def _fresh_stdio() -> None:
    """New ``sys.std*`` objects on fds 0-2, buffered as a new interpreter would buffer them there."""
    encoding = sys.stdout.encoding
    sys.stdin = sys.__stdin__ = io.TextIOWrapper(open(0, "rb", closefd=False), encoding=encoding)
    sys.stdout = sys.__stdout__ = io.TextIOWrapper(open(1, "wb", closefd=False), encoding=encoding,
                                                   line_buffering=os.isatty(1))
    sys.stderr = sys.__stderr__ = io.TextIOWrapper(open(2, "wb", closefd=False), encoding=encoding,
                                                   errors="backslashreplace", line_buffering=True)


def _exit_status(code: object) -> int:
    """The process status ``SystemExit(code)`` gives, as CPython's ``handle_system_exit``."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


def _die_with_parent() -> None:
    """SIGKILL this process when the server dies, however it dies (prctl PR_SET_PDEATHSIG)."""
    server = os.getppid()
    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # 1: PR_SET_PDEATHSIG
    if os.getppid() != server:  # it died before the call
        os._exit(1)


def run_job(request: dict, fds: list[int]) -> None:
    """In the forked child: become the job and run its script; never returns."""
    status = 1
    try:
        os.setpgid(0, 0)
        _die_with_parent()
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        _fresh_stdio()
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        tempfile.tempdir = None  # recomputed from the job's TMPDIR
        script = request["script"]
        sys.argv = [script]
        sys.path[0] = os.path.dirname(script)
        try:
            runpy.run_path(script, run_name="__main__")
            status = 0
        except SystemExit as stop:
            status = _exit_status(stop.code)
        except BaseException:
            kind, error, frames = sys.exc_info()
            while frames is not None and frames.tb_frame.f_code.co_filename != script:
                frames = frames.tb_next  # from the script's first frame on, as a cold run's traceback starts
            if frames is not None:
                error = error.with_traceback(frames)
            sys.excepthook(kind, error, error.__traceback__)
            status = 1
        shutdown = getattr(threading, "_shutdown", None)  # what Py_FinalizeEx does first: join non-daemon threads
        if shutdown is not None:
            shutdown()
        atexit._run_exitfuncs()
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:
                pass
        os._exit(status)


class Server:
    """The selector loop: accept jobs, fork them, report their ends, and stop when the starter goes."""

    def __init__(self, listener: socket.socket, env: dict[str, str]):
        self.listener = listener
        self.env = env  # as started, before the imports
        self.imports_set = {k: v for k, v in os.environ.items() if env.get(k) != v}  # e.g. netCDF4's HDF5_PLUGIN_PATH
        self.selector = selectors.DefaultSelector()
        self.selector.register(listener, selectors.EVENT_READ, "accept")
        self.selector.register(0, selectors.EVENT_READ, "starter")
        self.jobs: dict[int, tuple[socket.socket, int]] = {}  # pid -> (client connection, pidfd)

    def serve(self) -> None:
        while True:
            for key, _ in self.selector.select():
                kind = key.data
                if kind == "starter":
                    if not os.read(0, 4096):
                        return  # the starter is gone: main() stops
                elif kind == "accept":
                    self.accept()
                elif kind[1] not in self.jobs:  # an event of a job reaped earlier in this batch
                    continue
                elif kind[0] == "client":  # readable: the client went away before its job ended
                    self.kill(kind[1])
                else:
                    self.reap(kind[1])

    def accept(self) -> None:
        conn, _ = self.listener.accept()
        conn.settimeout(10)
        try:
            request, fds = receive_message(conn, maxfds=3)
        except (OSError, ValueError):
            conn.close()
            return
        reason = None if request is None else environment_mismatch(request["env"], self.env, self.imports_set)
        if request is None or len(fds) != 3 or reason is not None:
            for fd in fds:
                os.close(fd)
            if request is not None:
                self.reply(conn, {"declined": f"environment differs on {reason}" if reason else "no streams"})
            conn.close()
            return
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            self.close_inherited(conn)
            request["env"].update(self.imports_set)
            run_job(request, fds)
        for fd in fds:
            os.close(fd)
        try:
            os.setpgid(pid, pid)  # as the child does: a kill that comes first still reaches its group
        except OSError:
            pass
        pidfd = os.pidfd_open(pid)
        self.jobs[pid] = (conn, pidfd)
        self.selector.register(conn, selectors.EVENT_READ, ("client", pid))
        self.selector.register(pidfd, selectors.EVENT_READ, ("ended", pid))

    def close_inherited(self, conn: socket.socket) -> None:
        """In a new child: drop the server's sockets and descriptors, which the job must not hold."""
        self.selector.close()
        self.listener.close()
        conn.close()
        for other, pidfd in self.jobs.values():
            other.close()
            os.close(pidfd)

    def kill(self, pid: int) -> None:
        _kill_group(pid)
        conn, _ = self.jobs[pid]
        self.selector.unregister(conn)

    def reap(self, pid: int) -> None:
        conn, pidfd = self.jobs.pop(pid)
        _, status, usage = os.wait4(pid, 0)
        self.selector.unregister(pidfd)
        os.close(pidfd)
        with contextlib.suppress(KeyError):  # unregistered already where the client went first (kill)
            self.selector.unregister(conn)
        self.reply(conn, {
            "exit": os.WEXITSTATUS(status) if os.WIFEXITED(status) else 1,
            "signal": os.WTERMSIG(status) if os.WIFSIGNALED(status) else 0,
            "usage": {"max_rss_mb": usage.ru_maxrss / 1024, "cpu_s": usage.ru_utime + usage.ru_stime,
                      "read_mb": usage.ru_inblock * 512 / 2**20, "written_mb": usage.ru_oublock * 512 / 2**20},
        })
        conn.close()

    @staticmethod
    def reply(conn: socket.socket, message: dict) -> None:
        try:
            send_message(conn, message)
        except OSError:
            pass  # the client is gone

    def stop(self) -> None:
        """Kill the jobs still running; remove the socket and its folder (the starter's atexit may never run)."""
        for pid in self.jobs:
            _kill_group(pid)
        for pid in self.jobs:
            os.waitpid(pid, 0)
        path = self.listener.getsockname()
        self.listener.close()
        if path:
            with contextlib.suppress(OSError):
                os.unlink(path)
                os.rmdir(os.path.dirname(path))


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the jobs' clients; this server ends with stdin
    listener = socket.socket(fileno=int(argv[1]))
    env = dict(os.environ)
    preload()
    server = Server(listener, env)
    try:
        server.serve()
    finally:  # an error of the server itself still takes its jobs with it
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
