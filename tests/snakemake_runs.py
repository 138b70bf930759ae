"""Snakemake calls of the tests, and the one small run they share.

:func:`snakemake` runs ``python -m snakemake ARGS`` in ``cwd``, as ``subprocess.run(..., capture_output=True,
text=True)`` would, but the process is forked from a warm interpreter (a fork server, one per test process, that has
imported Snakemake and what the Snakefile imports at parse time): a `snakemake` call spends about 1.4 s of a 2.2 s dry
run on those imports, and the tests make about 50 calls. The call is still a process of its own running Snakemake's
entry point (``snakemake.cli.main``, which ``python -m snakemake`` runs) in its own working folder, with the caller's
environment at the time of the call and stdin from /dev/null; its stdout and stderr are captured, its exit status
returned (the modules the server imported stay those it found at its start). Tests that need the process itself (its
PID in the run lock, a kill -9, two runs started at once) start ``python -m snakemake`` with subprocess instead.

:func:`shared_run` builds a folder once per test run (``snakemake -j2 report`` on config/test.yaml for the
``small_run`` fixture of tests/conftest.py) under a file lock, in the folder the pytest-xdist workers of one run
share; :func:`copy_run` gives a test its own copy to change (mtimes kept, so Snakemake sees nothing to rebuild).
"""

from __future__ import annotations

import atexit
import fcntl
import importlib
import json
import os
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

from bearingrqa import warmjobs
from bearingrqa.config import export_library_path

REPO = Path(__file__).resolve().parents[1]
WORKFLOW = ("Snakefile", "workflow", "config", "notebooks", "profiles")


# ---- the fork server: a process that has imported Snakemake forks one process per call ----------------------------
def _preload() -> None:
    """Snakemake, and the modules the Snakefile and the rule files import at parse time (read from their
    `from bearingrqa... import ...` lines, as tests/test_layout.py does)."""
    # with what a dry run imports on top of them (~0.08 s of its ~0.6 s: fastjsonschema, nbformat for the notebook
    # rules, requests, smart_open, snakemake.storage)
    import fastjsonschema  # noqa: F401
    import nbformat  # noqa: F401
    import requests  # noqa: F401
    import smart_open  # noqa: F401
    import snakemake.api  # noqa: F401
    import snakemake.cli  # noqa: F401
    import snakemake.profiles  # noqa: F401
    import snakemake.report.html_reporter  # noqa: F401
    import snakemake.storage  # noqa: F401

    # Snakemake's plugin registries are singletons that scan every folder of sys.path for plugin packages when first
    # made (~0.1 s of a dry run's ~0.55 s once forked): made here, each call finds them filled
    from snakemake_interface_executor_plugins.registry import ExecutorPluginRegistry
    from snakemake_interface_logger_plugins.registry import LoggerPluginRegistry
    from snakemake_interface_report_plugins.registry import ReportPluginRegistry
    from snakemake_interface_scheduler_plugins.registry import SchedulerPluginRegistry
    from snakemake_interface_storage_plugins.registry import StoragePluginRegistry

    for registry in (ExecutorPluginRegistry, LoggerPluginRegistry, ReportPluginRegistry, SchedulerPluginRegistry,
                     StoragePluginRegistry):
        registry()

    for smk in [REPO / "Snakefile", *sorted((REPO / "workflow" / "rules").glob("*.smk"))]:
        for module, names in re.findall(r"^from (bearingrqa[\w.]*) import ([^(\n]+)$", smk.read_text(), re.M):
            face = importlib.import_module(module)
            for name in names.split(","):
                getattr(face, name.split(" as ")[0].strip())  # a lazy face imports the submodule defining it


def _call(request: dict) -> int:
    """In the forked process: ``python -m snakemake ARGS`` in the request's folder and environment, stdout and
    stderr to its files; the exit status."""
    fd = os.open(os.devnull, os.O_RDONLY)
    os.dup2(fd, 0)
    os.close(fd)
    for fd, path in ((1, request["stdout"]), (2, request["stderr"])):
        f = os.open(path, os.O_WRONLY | os.O_TRUNC)
        os.dup2(f, fd)
        os.close(f)
    code = 1
    try:
        os.environ.clear()
        os.environ.update(request["env"])
        os.chdir(request["cwd"])
        sys.path[0] = os.getcwd()  # as `python -m` has it (the server's own is this folder)
        import snakemake
        from snakemake.cli import main
        from snakemake.workflow import Workflow

        Workflow._rundir = str(Path.cwd().absolute())  # a class attribute, set to the folder Snakemake is imported in
        sys.argv = [str(Path(snakemake.__file__).with_name("__main__.py")), *request["args"]]
        main(request["args"])  # exits: 0 on success, 1 on failure
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    except BaseException:
        import traceback

        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
    return code


def _serve(path: str) -> None:
    """The server: accepts a connection per call and forks a waiter, which forks the call's process and sends back
    its PID, then its exit status. Ends when the test process closes the server's stdin."""
    _preload()
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(path)
    server.listen(16)
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # the waiters are reaped by the system
    print("ready", flush=True)
    while True:
        ready, _, _ = select.select([server, sys.stdin], [], [])
        if sys.stdin in ready:
            return
        conn, _ = server.accept()
        if os.fork():
            conn.close()
            continue
        try:  # the waiter
            server.close()
            _wait(conn)
        finally:
            os._exit(0)


def _wait(conn: socket.socket) -> None:
    """The waiter of one call: forks the call's process, sends its PID, waits for it and sends its exit status."""
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    request = json.loads(conn.makefile().readline())
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            conn.close()
            code = _call(request)
        finally:
            os._exit(code)
    conn.sendall(f"{pid}\n".encode())
    _, status = os.waitpid(pid, 0)
    conn.sendall(f"{os.waitstatus_to_exitcode(status)}\n".encode())


_server: tuple[int, subprocess.Popen, str] | None = None
_server_lock = threading.Lock()


def _stop(proc: subprocess.Popen, folder: str) -> None:
    proc.stdin.close()
    proc.wait(timeout=10)
    shutil.rmtree(folder, ignore_errors=True)


def _socket() -> str:
    global _server
    with _server_lock:
        if _server is None or _server[0] != os.getpid():
            folder = tempfile.mkdtemp(prefix="snakemake-forkserver-")
            path = os.path.join(folder, "socket")
            proc = subprocess.Popen([sys.executable, __file__, path], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    text=True)
            assert proc.stdout.readline() == "ready\n", "the snakemake fork server did not start"
            atexit.register(_stop, proc, folder)
            _server = (os.getpid(), proc, path)
        return _server[2]


# ---- one warm job server per test process, shared by its Snakemake calls' jobs (src/bearingrqa/warmjobs) --------
_warm: tuple[int, warmjobs.WarmServer] | None = None


def call_env(jobs: bool = True) -> dict[str, str]:
    """The environment of a Snakemake call: the caller's, less pytest's per-test ``PYTEST_CURRENT_TEST``, with the
    socket of this test process's warm server (started by the first call that may run ``jobs``). Each run would
    otherwise start a server of its own (~4 CPU-s of imports); the calls' jobs match this one's environment, as
    nothing else differs (a test that changes the environment gets its jobs run cold: the server declines them)."""
    global _warm
    export_library_path()  # what the Snakefile does to the call's environment (PYTHONPATH), done here first
    env = {k: v for k, v in os.environ.items() if k not in ("PYTEST_CURRENT_TEST", warmjobs.SERVER_VARIABLE)}
    if not warmjobs.enabled(env):
        return env
    with _server_lock:
        if jobs and (_warm is None or _warm[0] != os.getpid()):
            server = warmjobs.WarmServer(environ=dict(env))
            atexit.register(server.stop)
            _warm = (os.getpid(), server)
        path = _warm[1].socket_path() if _warm is not None and _warm[0] == os.getpid() else None
    if path:
        env[warmjobs.SERVER_VARIABLE] = path
    return env


def snakemake(args, cwd, timeout: float = 600) -> subprocess.CompletedProcess:
    """``subprocess.run([python, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True,
    timeout=timeout, env=call_env())``, forked from the warm interpreter."""
    args = [str(a) for a in args]
    command = [sys.executable, "-m", "snakemake", *args]
    with tempfile.TemporaryDirectory(prefix="snakemake-call-") as tmp:
        out, err = Path(tmp, "stdout"), Path(tmp, "stderr")
        out.touch()
        err.touch()
        dry = bool({"-n", "--dry-run", "--dryrun", "--list", "--lint", "--summary"} & set(args))
        request = {"cwd": str(cwd), "args": args, "env": call_env(jobs=not dry), "stdout": str(out),
                   "stderr": str(err)}
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as conn:
            conn.connect(_socket())
            conn.sendall((json.dumps(request) + "\n").encode())
            reply = conn.makefile()
            pid = int(reply.readline())
            conn.settimeout(timeout)
            try:
                code = int(reply.readline())
            except TimeoutError:
                os.kill(pid, signal.SIGKILL)
                raise subprocess.TimeoutExpired(command, timeout) from None
        return subprocess.CompletedProcess(command, code, out.read_text(errors="replace"),
                                           err.read_text(errors="replace"))


def checkout(root: Path, names=WORKFLOW) -> Path:
    """A copy of the workflow's files ``names`` in ``root`` (created)."""
    root.mkdir(parents=True, exist_ok=True)
    for name in names:
        src = REPO / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, root / name)
    return root


def session_folder(tmp_path_factory) -> Path:
    """The folder one test run's processes share: the pytest-xdist workers' temp folders are its children."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def shared_run(tmp_path_factory, name: str, args: list[str], names=WORKFLOW) -> Path:
    """``snakemake ARGS`` in a checkout of the workflow's files ``names``, run once per test run (the first test
    process to ask runs it, the others wait for it); the folder, which its users must not change (they change a
    :func:`copy_run`)."""
    shared = session_folder(tmp_path_factory)
    root, status, log = shared / name, shared / f"{name}.returncode", shared / f"{name}.stderr"
    with open(shared / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not status.exists():  # the first to come runs it, once, whatever its outcome
            shutil.rmtree(root, ignore_errors=True)  # what a test process that died while running it left
            try:
                proc = snakemake(args, checkout(root, names))
                code, text = str(proc.returncode), proc.stderr[-4000:]
            except Exception as err:  # a timeout
                code, text = "failed", repr(err)
            log.write_text(text)
            status.write_text(code)
    assert status.read_text() == "0", log.read_text()
    return root


def copy_run(run: Path, root: Path) -> Path:
    """A copy of a built folder (file times kept: Snakemake sees nothing to rebuild)."""
    shutil.copytree(run, root, symlinks=True)
    return root


if __name__ == "__main__":
    _serve(sys.argv[1])
