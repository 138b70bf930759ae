"""Logging for rule scripts: everything goes to the rule's log file and, for progress, also to stderr."""

from __future__ import annotations

import atexit
import logging
import resource
import sys
import time
from pathlib import Path


def peak_memory_mb() -> float:
    """Peak resident memory of this process so far in MiB: ``VmHWM`` of /proc/self/status (this process's
    own peak), else ``ru_maxrss``, which on Linux also counts the parent's memory at the fork before exec
    (Snakemake's ~0.3 GB) and so overstates a small job."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def setup_rule_logging(log_path: str | Path | None, name: str = "bearingrqa") -> logging.Logger:
    """Send the ``bearingrqa`` loggers to ``log_path`` (and stderr); return the named logger."""
    root = logging.getLogger("bearingrqa")
    root.setLevel(logging.INFO)
    root.handlers.clear()
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s", "%Y-%m-%d %H:%M:%S")
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    for handler in handlers:
        handler.setFormatter(fmt)
        root.addHandler(handler)
    logging.captureWarnings(True)
    logger = logging.getLogger(name if name.startswith("bearingrqa") else f"bearingrqa.{name}")

    def log_uncaught(exc_type, exc, tb):  # the error that stops a job also lands in its log file
        logger.error("%s: %s", exc_type.__name__, exc, exc_info=(exc_type, exc, tb))

    sys.excepthook = log_uncaught
    started = time.perf_counter()
    atexit.register(lambda: logger.info("job ended after %.1f s, peak memory %.0f MB", time.perf_counter() - started,
                                        peak_memory_mb()))
    return logger
