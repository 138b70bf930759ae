"""bearingrqa.report: a kernel that dies before it is ready is replaced by a fresh one (the port race of kernels
started side by side at -j2), its stderr reaches the log; a failing cell is not retried; the HTML export hides
the code and keeps the outputs."""

import json
import logging
import os
import sys
import textwrap

import nbformat
import pytest
from nbclient.exceptions import DeadKernelError
from papermill.exceptions import PapermillExecutionError

from bearingrqa.report import execute_notebook, export_html, is_kernel_start_failure

# A kernel launcher that dies at start (as a kernel does whose port was taken) until it has been started
# `fail_starts` times, then runs the real ipykernel; every start is counted in a file.
LAUNCHER = textwrap.dedent("""
    import sys
    from pathlib import Path
    count_file, fail_starts = Path(sys.argv[1]), int(sys.argv[2])
    starts = int(count_file.read_text()) + 1 if count_file.exists() else 1
    count_file.write_text(str(starts))
    if starts <= fail_starts:
        sys.stderr.write(f"zmq.error.ZMQError: Address already in use (simulated, start {starts})\\n")
        sys.exit(1)
    sys.stderr.write(f"launcher: start {starts} runs ipykernel\\n")
    sys.stderr.flush()
    from ipykernel import kernelapp
    sys.argv = [sys.argv[0], *sys.argv[3:]]
    kernelapp.launch_new_instance()
""")


@pytest.fixture
def flaky_kernel(tmp_path, monkeypatch):
    """Returns make(fail_starts) -> (kernel name, file counting the starts); the kernel spec lives in a temp
    JUPYTER_PATH."""
    launcher = tmp_path / "launcher.py"
    launcher.write_text(LAUNCHER)
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))

    def make(fail_starts):
        name = f"flaky{fail_starts}"
        count = tmp_path / f"{name}.starts"
        spec = tmp_path / "jupyter" / "kernels" / name
        spec.mkdir(parents=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, str(launcher), str(count), str(fail_starts), "-f", "{connection_file}"],
            "display_name": name, "language": "python"}))
        return name, count
    return make


def _notebook(path, *sources):
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell("answer = 0")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, *(nbformat.v4.new_code_cell(s) for s in sources)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)
    return path


def test_a_kernel_dead_at_start_is_replaced(tmp_path, flaky_kernel, caplog):
    kernel, starts = flaky_kernel(fail_starts=2)
    nb = _notebook(tmp_path / "in.ipynb", "print('the answer is', answer * 2)")
    with caplog.at_level(logging.WARNING, logger="bearingrqa.report"):
        execute_notebook(nb, tmp_path / "out.ipynb", {"answer": 21}, kernel_name=kernel, cwd=tmp_path,
                         start_timeout_s=30, attempts=3)
    assert starts.read_text() == "3"
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 2 and "kernel start 1 of 3 failed" in warnings[0]
    assert "Address already in use (simulated, start 2)" in warnings[1]  # the kernel's own stderr
    out = nbformat.read(tmp_path / "out.ipynb", as_version=4)
    assert "the answer is 42" in out.cells[-1].outputs[0]["text"]


def test_a_kernel_that_never_starts_fails_with_its_stderr(tmp_path, flaky_kernel):
    kernel, starts = flaky_kernel(fail_starts=99)
    nb = _notebook(tmp_path / "in.ipynb", "1")
    with pytest.raises(RuntimeError, match="failed to start 2 times") as err:
        execute_notebook(nb, tmp_path / "out.ipynb", {}, kernel_name=kernel, cwd=tmp_path, start_timeout_s=30,
                         attempts=2)
    assert "simulated, start 2" in str(err.value) and str(nb) in str(err.value)
    assert starts.read_text() == "2"


def test_a_failing_cell_is_not_retried(tmp_path, flaky_kernel):
    kernel, starts = flaky_kernel(fail_starts=0)
    nb = _notebook(tmp_path / "in.ipynb", "raise ValueError('bad clearance')")
    with pytest.raises(PapermillExecutionError, match="bad clearance"):
        execute_notebook(nb, tmp_path / "out.ipynb", {}, kernel_name=kernel, cwd=tmp_path, attempts=3)
    assert starts.read_text() == "1"
    assert not is_kernel_start_failure(ValueError("Kernel died before replying to kernel_info"))


def test_a_kernel_dying_mid_run_is_not_retried_and_its_stderr_is_logged(tmp_path, flaky_kernel, caplog):
    kernel, starts = flaky_kernel(fail_starts=0)
    nb = _notebook(tmp_path / "in.ipynb", "import os\nos._exit(3)")
    with caplog.at_level(logging.ERROR, logger="bearingrqa.report"), pytest.raises(DeadKernelError):
        execute_notebook(nb, tmp_path / "out.ipynb", {}, kernel_name=kernel, cwd=tmp_path, attempts=3)
    assert starts.read_text() == "1"
    errors = [r.getMessage() for r in caplog.records if r.levelno == logging.ERROR]
    assert any("kernel stderr" in e and "launcher: start 1 runs ipykernel" in e for e in errors), errors


def test_export_html_hides_code_keeps_output(tmp_path):
    nb = _notebook(tmp_path / "in.ipynb", "secret_code_marker = 1\nprint('visible output ' + 'text')")
    execute_notebook(nb, tmp_path / "out.ipynb", {}, cwd=tmp_path)
    page = export_html(tmp_path / "out.ipynb", tmp_path / "page" / "out.html")
    text = page.read_text(encoding="utf-8")
    assert "visible output text" in text and "secret_code_marker" not in text
    umask = os.umask(0)
    os.umask(umask)
    assert page.stat().st_mode & 0o777 == 0o666 & ~umask  # as a plain open() gives, not mkstemp's 0600
    assert list(page.parent.iterdir()) == [page]  # no temp file left
