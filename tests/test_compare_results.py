"""benchmarks/compare_results.py: two results folders compare identical only when their numbers are (issue 27)."""

import importlib.util
from pathlib import Path

import numpy as np
import xarray as xr

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "compare_results.py"
spec = importlib.util.spec_from_file_location("compare_results", SCRIPT)
compare_results = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare_results)


def _results(root: Path, value: float = 1.5, seconds: float = 3.0, csv: str = "a,b\n1,2\n") -> Path:
    (root / "rqa").mkdir(parents=True)
    ds = xr.Dataset({"DET": (("ric", "window"), np.array([[value, np.nan], [0.25, 0.5]]), {"units": "1"})},
                    coords={"ric": [8.0, 16.0]}, attrs={"config_hash": "abc", "seconds": seconds})
    ds.to_netcdf(root / "rqa" / "model.nc")
    (root / "tables").mkdir()
    (root / "tables" / "t.csv").write_text(csv)
    (root / "benchmarks").mkdir()
    (root / "benchmarks" / "job.tsv").write_text(f"s\n{seconds}\n")  # timings are never compared
    return root


def test_identical_runs_compare_identical_whatever_their_timings(tmp_path):
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b", seconds=9.0)
    counts, lines = compare_results.compare(a, b)
    assert lines == [] and counts == {".csv": [1, 0], ".nc": [1, 0]}
    assert compare_results.main([str(a), str(b)]) == 0


def test_a_changed_value_a_changed_table_and_a_missing_file_are_found(tmp_path):
    a = _results(tmp_path / "a")
    b = _results(tmp_path / "b", value=1.5 + 1e-15, csv="a,b\n1,3\n")
    (a / "tables" / "only.md").write_text("x")
    counts, lines = compare_results.compare(a, b)
    assert counts == {".csv": [0, 1], ".nc": [0, 1]}
    assert any("'DET': values differ" in line for line in lines)
    assert any("t.csv: bytes differ" in line for line in lines)
    assert "only in A: tables/only.md" in lines
    assert compare_results.main([str(a), str(b)]) == 1


def test_an_attribute_differs_unless_it_is_ignored(tmp_path):
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b")
    with xr.open_dataset(b / "rqa" / "model.nc") as ds:
        changed = ds.load().assign_attrs(config_hash="xyz")
    changed.to_netcdf(b / "rqa" / "model.nc")
    assert any("config_hash" in line for line in compare_results.compare(a, b)[1])
    assert compare_results.compare(a, b, ignored_attrs=("config_hash", "seconds"))[1] == []
