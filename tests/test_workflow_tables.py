"""End to end through Snakemake: the DAG dry-runs, and `snakemake tables` writes Table 6.7 and Tables 7.3–7.7."""

import shutil

import pandas as pd
import pytest
from snakemake_runs import snakemake


def _snakemake(args, cwd):
    return snakemake(args, cwd, timeout=600)


@pytest.fixture()
def checkout(repo, tmp_path):
    """A copy of the workflow (no results) in a temp folder."""
    for name in ("Snakefile", "workflow", "config", "notebooks"):
        src = repo / name
        if src.is_dir():
            shutil.copytree(src, tmp_path / name)
        elif src.exists():
            shutil.copy(src, tmp_path / name)
    return tmp_path


def test_full_dag_dry_run(repo):
    proc = _snakemake(["-n", "-j2", "--quiet", "rules"], repo)
    assert proc.returncode == 0, proc.stderr


def test_tables_target(checkout):
    proc = _snakemake(["tables", "-j2"], checkout)
    assert proc.returncode == 0, proc.stderr
    tables = checkout / "results" / "tables"
    freqs = pd.read_csv(tables / "table6_07_characteristic_frequencies.csv", index_col=0)["value_hz"]
    assert freqs.round(3).to_dict() == {"FTF": 0.394, "BPFO": 5.116, "BPFI": 7.884, "BSF": 2.160}
    t75 = pd.read_csv(tables / "table7_05_clearance_reduction_30Hz.csv", index_col=0)
    assert t75.loc["delta_RIC [um]", "32 um"] == pytest.approx(2.773, abs=0.001)
    md = (tables / "table7_07_clearance_reduction_50Hz.md").read_text()
    assert md.startswith("Table 7.7.") and "3.461" in md
    assert (checkout / "logs" / "tables" / "table6_07.log").exists()
