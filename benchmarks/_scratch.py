"""What the workflow benchmarks share: a scratch copy of the workflow, the machine, and the job peaks.

Every job's log ends with ``job ended after … s, peak memory … MB`` (``bearingrqa.logs``)."""

from __future__ import annotations

import os
import platform
import re
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
PEAK = re.compile(r"job ended after ([0-9.]+) s, peak memory ([0-9]+) MB")


@contextmanager
def scratch_workflow(names: Sequence[str], workdir: Path | None = None, keep: bool = False,
                     prefix: str = "bearingrqa-bench-") -> Iterator[Path]:
    """A temporary folder holding copies of ``names`` (files or folders of the repository); removed after."""
    root = Path(tempfile.mkdtemp(prefix=prefix, dir=workdir))
    try:
        for name in names:
            src = REPO / name
            (shutil.copytree if src.is_dir() else shutil.copy)(src, root / name)
        yield root
    finally:
        if keep:
            print(f"kept {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)


def library_env() -> dict[str, str]:
    """The environment for a scratch run: this checkout's library first on PYTHONPATH."""
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(REPO / "src"),
                                                                       os.environ.get("PYTHONPATH")]))}


def machine() -> str:
    return (f"{platform.node()} {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} CPUs, "
            f"Python {platform.python_version()}")


def job_peaks(root: Path) -> pd.DataFrame:
    """Per job log under ``root/logs``: its wall time (s) and own peak memory (MB, VmHWM)."""
    found = []
    for log in sorted((root / "logs").rglob("*.log")):
        match = PEAK.search(log.read_text())
        if match:
            found.append({"job": str(log.relative_to(root / "logs")), "wall_s": float(match[1]),
                          "peak_mb": int(match[2])})
    return pd.DataFrame(found, columns=["job", "wall_s", "peak_mb"])
