"""Shared fixtures: the repository root, the default configuration, and the small run the workflow tests share."""

from pathlib import Path

import pytest
import yaml
from snakemake_runs import shared_run

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture()
def config() -> dict:
    """A fresh copy of config/config.yaml (tests may modify it)."""
    with open(REPO / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory) -> Path:
    """A checkout (with the default profile) in which `snakemake -j2 report --configfile config/test.yaml` ran (57
    jobs), built once per test run and shared by the test processes: read it, never change it (change a
    snakemake_runs.copy_run of it)."""
    return shared_run(tmp_path_factory, "small_run", ["report", "-j2", "--configfile", "config/test.yaml"])


# Files that build workflow results take most of the suite's time: scheduled first (pytest-xdist hands whole files
# to workers in collection order: --no-loadscope-reorder in pyproject.toml), so that the two workers finish together
# instead of one waiting on them. test_report.py builds the shared small run on one worker (about three quarters of
# its time); the other starts with files whose runs compile no numba kernel or other kernels than the small run's
# first jobs (with cold caches, as in a clean clone, test_report_single.py then finds the kernels it shares with the
# small run compiled), and with test_report_kernel.py, which mostly waits, while the small run can use the second
# core. The files that start from the small run come once it is built, before the many short files that even out
# the end. test_slurm.py (its real SLURM run only where BEARINGRQA_SLURM_TEST=1, as in `.ci/run`) comes second: its
# cluster mostly waits on SLURM's status polls, beside the small run it then compares with.
SLOW_FIRST = ("test_report.py", "test_slurm.py", "test_invalidation.py", "test_report_kernel.py", "test_formats.py",
              "test_experiment_workflow.py", "test_report_single.py", "test_model.py", "test_pipeline_streaming.py",
              "test_specification.py", "test_model_family.py", "test_resume.py", "test_concurrent_runs.py",
              "test_warmjobs.py", "test_compile_kernels.py")


def pytest_collection_modifyitems(items):
    rank = {name: k for k, name in enumerate(SLOW_FIRST)}  # the other files after them, in their order
    items.sort(key=lambda item: rank.get(Path(str(item.fspath)).name, len(SLOW_FIRST)))
