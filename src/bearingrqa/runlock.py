"""One run at a time in a folder, and a killed run's lock cleared by the next (issue 30).

Snakemake writes its lock (``.snakemake/locks/``) only after it has built the DAG, with a check-then-write that two
runs started together both pass, and a run killed with ``kill -9`` leaves it behind for good (``--unlock``). So a
real run first takes an owner file, ``.snakemake/bearingrqa-run.json`` (pid, host, start time), created atomically
(a complete temp file hard-linked into place: the link fails where the file exists), and holds it for the whole
run, Snakemake's lock included; the next run that finds it

* with its owner alive (on this host; a run on another host cannot be checked) stops with one line naming it;
* with its owner gone (no such process, or the PID now belongs to a process that started at another time) logs
  that, removes Snakemake's stale lock files and the owner file, and goes on.

Standard library only: the Snakefile imports it at parse time (:func:`guard_runs`).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import socket
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

OWNER_FILE = Path(".snakemake") / "bearingrqa-run.json"
SNAKEMAKE_LOCKS = Path(".snakemake") / "locks"  # snakemake/persistence/file.py: FilePersistence._lockdir


class RunLocked(Exception):
    """Another run holds the folder; ``str()`` is the one line to print."""


def _read_proc(path: str) -> str | None:
    try:
        with open(path, "rb") as fh:
            return fh.read().decode(errors="replace")
    except OSError:
        return None


def process_start(pid: int) -> int | None:
    """The process's start time in clock ticks after boot (``/proc/<pid>/stat`` field 22); None without /proc."""
    stat = _read_proc(f"/proc/{pid}/stat")
    if stat is None:
        return None
    return int(stat.rpartition(")")[2].split()[19])  # the fields after "(comm)" start at field 3


def _boot_id() -> str | None:
    text = _read_proc("/proc/sys/kernel/random/boot_id")
    return text.strip() if text else None


def this_process() -> dict[str, Any]:
    """The owner record of the calling process."""
    pid = os.getpid()
    return {"pid": pid, "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S"),
            "process_start": process_start(pid), "boot_id": _boot_id()}


def owner_state(owner: dict[str, Any]) -> str:
    """``"alive"``, ``"gone"`` or ``"elsewhere"`` (another host: not checkable from here). A PID that runs again is
    the owner only with the recorded start time (or, where /proc has no start time, with ``snakemake`` in its
    command line): otherwise the PID was reused."""
    if owner.get("host") != socket.gethostname():
        return "elsewhere"
    if owner.get("boot_id") and _boot_id() and owner["boot_id"] != _boot_id():
        return "gone"
    pid = int(owner["pid"])
    if pid <= 0:
        return "gone"
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return "gone"
    except PermissionError:
        pass  # runs, under another user
    started = process_start(pid)
    if started is not None and owner.get("process_start") is not None:
        return "alive" if started == owner["process_start"] else "gone"
    command = _read_proc(f"/proc/{pid}/cmdline")
    return "alive" if command is None or "snakemake" in command else "gone"


def busy_line(owner: dict[str, Any], state: str) -> str:
    line = (f"another bearing-rqa run is working in this folder (PID {owner.get('pid')}, started "
            f"{owner.get('started')} on host {owner.get('host')}): wait for it to finish, or stop it")
    if state == "elsewhere":
        line += " (this host cannot check it: if that run is gone, run snakemake --unlock)"
    return line


def stale_line(owner: dict[str, Any]) -> str:
    return (f"cleared the stale lock of PID {owner.get('pid')} (started {owner.get('started')}): that run is no "
            "longer running")


def _read(path: Path) -> dict[str, Any] | None:
    try:
        owner = json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError):
        return {"pid": -1, "host": socket.gethostname(), "started": "?"}  # unreadable: cleared as stale
    return owner if isinstance(owner, dict) and "pid" in owner else {"pid": -1, "host": socket.gethostname()}


@contextlib.contextmanager
def _serialised(path: Path):
    """Hold an flock on a side file while the owner file is checked and taken (two runs clearing one stale lock
    must not both go on); a file system without flock falls back to the atomic link alone."""
    with open(path.with_suffix(".flock"), "a") as fh:
        try:
            import fcntl

            fcntl.flock(fh, fcntl.LOCK_EX)
        except (ImportError, OSError):
            pass
        yield  # closing the file releases the flock


def _create(path: Path, owner: dict[str, Any]) -> bool:
    """Put the owner file in place if none is there; False where one is."""
    tmp = path.with_name(f"{path.name}.{owner['pid']}.tmp")
    tmp.write_text(json.dumps(owner))
    try:
        os.link(tmp, path)
        return True
    except FileExistsError:
        return False
    except OSError:  # no hard links on this file system
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            return False
        with os.fdopen(fd, "w") as fh:
            fh.write(json.dumps(owner))
        return True
    finally:
        tmp.unlink(missing_ok=True)


def acquire(folder: str | os.PathLike = ".", log: Callable[[str], Any] = print) -> dict[str, Any]:
    """Take ``folder``'s owner file for this process and return its record. A gone owner's locks are cleared and
    :func:`stale_line` goes to ``log``; raises :class:`RunLocked` while another run holds the folder."""
    folder = Path(folder)
    path = folder / OWNER_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    me = this_process()
    with _serialised(path):
        for _ in range(2):
            owner = _read(path)
            if owner is not None:
                state = owner_state(owner)
                if state != "gone":
                    raise RunLocked(busy_line(owner, state))
                shutil.rmtree(folder / SNAKEMAKE_LOCKS, ignore_errors=True)
                path.unlink(missing_ok=True)
                log(stale_line(owner))
            if _create(path, me):
                return me
    raise RunLocked(busy_line(_read(path) or {}, "alive"))


def release(folder: str | os.PathLike, owner: dict[str, Any]) -> None:
    """Remove ``folder``'s owner file if it is still ``owner``'s."""
    path = Path(folder) / OWNER_FILE
    with contextlib.suppress(OSError):
        if (_read(path) or {}).get("pid") == owner["pid"]:
            path.unlink()


def real_run(workflow, executor_plugin) -> bool:
    """Whether ``Workflow.execute`` is about to run jobs for the user: the main process (not a job that re-parses
    the Snakefile: local ``--mode subprocess``, SLURM ``--mode remote``, both also ``--nolock``), no ``--nolock``,
    no dry run (``--touch`` counts as a run: it writes the outputs' times, and Snakemake locks for it too)."""
    settings = getattr(executor_plugin, "common_settings", None)
    return (workflow.is_main_process and workflow.execution_settings.lock
            and not getattr(settings, "dryrun_exec", False))


def guard_runs(workflow, logger) -> None:
    """Make ``workflow.execute`` hold the owner file of the working folder during a real run (:func:`real_run`).

    Snakemake 9.27 parses the Snakefile before it knows the executor (``DAGApi.__post_init__``), then calls
    ``Workflow.execute(executor_plugin=...)`` for a run, a dry run and ``--touch``; ``--lint``, ``--list``,
    ``--unlock``, ``--summary``, ``--dag`` and the like never call it. ``execute`` builds the DAG and only then takes
    Snakemake's lock, so the owner file, taken before, covers it. A refused run logs the one line and exits 1.
    ``--unlock`` (``Workflow.unlock``) removes the owner file with Snakemake's locks.
    """
    execute, unlock = workflow.execute, workflow.unlock

    def guarded(*args, **kwargs):
        if not real_run(workflow, kwargs.get("executor_plugin", args[0] if args else None)):
            return execute(*args, **kwargs)
        folder = Path.cwd()
        try:
            owner = acquire(folder, logger.warning)
        except RunLocked as refused:
            logger.error(str(refused))
            raise SystemExit(1) from None
        try:
            return execute(*args, **kwargs)
        finally:
            release(folder, owner)

    def unlocked(*args, **kwargs):
        done = unlock(*args, **kwargs)
        (Path.cwd() / OWNER_FILE).unlink(missing_ok=True)
        return done

    workflow.execute = guarded
    if workflow.is_main_process:
        workflow.unlock = unlocked
