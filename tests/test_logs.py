"""Rule logging: the job's own peak memory, not its parent's."""

import subprocess
import sys

import numpy as np

from bearingrqa.logs import peak_memory_mb


def test_peak_memory_sees_an_allocation():
    before = peak_memory_mb()
    block = np.ones(int(before + 100) * 2**20 // 8)  # more than the process has ever held, touched
    assert peak_memory_mb() >= before + 90
    del block


def test_peak_memory_of_a_child_excludes_the_parent():
    """ru_maxrss would report the parent's resident memory at the fork; VmHWM is the child's own."""
    parent = np.ones(300 * 2**20 // 8)  # the parent holds 300 MiB while it starts the child
    code = "from bearingrqa.logs import peak_memory_mb; print(peak_memory_mb())"
    child = float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    assert child < 250, child
    del parent
