"""Execute a report notebook with papermill and export it as a standalone HTML page.

Starting a Jupyter kernel is racy when several start at once (``snakemake -j2`` runs two report notebooks side by
side): jupyter_client picks free TCP ports by binding and releasing them, so two kernels can be handed the same
port and one of them dies before it answers ``kernel_info`` (nteract/papermill#511). Nothing of the notebook has
run at that point, so :func:`execute_notebook` starts a fresh kernel, with fresh ports, up to ``attempts`` times.
The kernel process's own stderr goes to a temporary file and into the log when a start or a run fails (at debug
level when it succeeds), so the cause of a dead kernel is never lost.
"""

from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path
from typing import Any

import nbformat
import papermill as pm
from jupyter_client.manager import AsyncKernelManager
from nbconvert import HTMLExporter

from bearingrqa.atomic import write_text

#: messages with which nbclient/jupyter_client report a kernel that never came up
KERNEL_START_FAILURES = ("Kernel died before replying to kernel_info", "Kernel didn't respond")

_log = logging.getLogger(__name__)


def is_kernel_start_failure(err: BaseException) -> bool:
    """True when ``err`` says the kernel died or hung before it replied to ``kernel_info``."""
    return isinstance(err, RuntimeError) and any(msg in str(err) for msg in KERNEL_START_FAILURES)


def _kernel_manager_class(stderr) -> type[AsyncKernelManager]:
    """An AsyncKernelManager whose kernel process writes its stderr to the open file ``stderr``."""

    class StderrKernelManager(AsyncKernelManager):
        async def start_kernel(self, **kw: Any) -> None:
            kw.setdefault("stderr", stderr)
            await super().start_kernel(**kw)

    return StderrKernelManager


def execute_notebook(notebook: str | os.PathLike, output: str | os.PathLike, parameters: dict[str, Any],
                     kernel_name: str = "python3", cwd: str | os.PathLike | None = None,
                     cell_timeout_s: int = 600, start_timeout_s: int = 60, attempts: int = 3,
                     log: logging.Logger | None = None) -> None:
    """Run ``notebook`` with papermill into ``output`` (the executed .ipynb).

    ``parameters`` go to the notebook's ``parameters`` cell; cells run in ``cwd`` (default: the current
    directory); each cell may take ``cell_timeout_s`` s and the kernel ``start_timeout_s`` s to come up. A kernel
    that dies or hangs before it is ready is replaced by a fresh one, ``attempts`` kernels in all; any other
    failure (a cell raising, a timeout inside a cell) is raised at once.
    """
    log = log or _log
    if attempts < 1:
        raise ValueError(f"attempts must be >= 1, got {attempts}")
    for attempt in range(1, attempts + 1):
        with tempfile.TemporaryFile(mode="w+", encoding="utf-8", errors="replace") as kernel_stderr:
            try:
                pm.execute_notebook(
                    str(notebook), str(output), parameters=parameters, kernel_name=kernel_name,
                    cwd=str(cwd or os.getcwd()), progress_bar=False, log_output=True,
                    execution_timeout=int(cell_timeout_s), start_timeout=int(start_timeout_s),
                    kernel_manager_class=_kernel_manager_class(kernel_stderr),
                )
                log.debug("%s: kernel stderr:\n%s", notebook, _contents(kernel_stderr))
                return
            except Exception as err:
                stderr = _contents(kernel_stderr)
                if not is_kernel_start_failure(err):
                    log.error("%s failed; kernel stderr:\n%s", notebook, stderr)  # e.g. a kernel killed mid-run
                    raise
                if attempt == attempts:
                    raise RuntimeError(f"{notebook}: the {kernel_name} kernel failed to start {attempts} times; "
                                       f"last error: {err}; kernel stderr:\n{stderr}") from err
                log.warning("%s: kernel start %d of %d failed (%s); kernel stderr:\n%s\nstarting a fresh kernel",
                            notebook, attempt, attempts, err, stderr)


def _contents(fh) -> str:
    fh.seek(0)
    return fh.read().strip() or "(empty)"

def export_html(executed: str | os.PathLike, html: str | os.PathLike) -> Path:
    """Convert the executed notebook ``executed`` to a standalone HTML page at ``html`` (code and prompts hidden;
    the .ipynb keeps the code); written atomically, returns the path."""
    exporter = HTMLExporter(template_name="lab")
    exporter.exclude_input = True
    exporter.exclude_input_prompt = True
    exporter.exclude_output_prompt = True
    body, _ = exporter.from_notebook_node(nbformat.read(str(executed), as_version=4))
    return write_text(html, body)
