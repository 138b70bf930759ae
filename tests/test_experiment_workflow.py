"""The experiment branch end to end through Snakemake on recordings in the input schema (SPEC §4–§10):
a 20 kHz recording and one without temperatures flow through, the cube is right, and partial rebuilds
run only what changed (checked with dry runs)."""

import re
import shutil

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from snakemake_runs import checkout, snakemake

from bearingrqa.experiment import Thermistor, write_recording_csv


def _snakemake(args, cwd):
    return snakemake(args, cwd, timeout=900)


def _jobs(dry_run_output: str) -> dict[str, int]:
    """Job counts from the 'Job stats' table of a dry run."""
    table = dry_run_output.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", table, re.M)}


def _recording(path, fs, seconds, f_shaft, seed, temperatures=True):
    rng = np.random.default_rng(seed)
    t = np.arange(int(fs * seconds)) / fs
    acc = (np.sin(2 * np.pi * f_shaft * t) + 0.4 * np.sin(2 * np.pi * 5.116 * f_shaft * t + 1.0)
           + 0.3 * np.sin(2 * np.pi * 450.0 * t) + 0.1 * rng.normal(size=t.size))
    frame = pd.DataFrame({"time_s": t, "acc_vertical": acc, "acc_horizontal": 0.5 * acc[::-1]})
    if temperatures:
        therm = Thermistor()
        frame["v_ir"] = therm.voltage(31.5 + 0.01 * rng.normal(size=t.size))
        frame["v_or"] = therm.voltage(29.0 + 0.01 * rng.normal(size=t.size))
    write_recording_csv(frame, path)


@pytest.fixture(scope="module")
def measured(repo, tmp_path_factory):
    """A temp checkout analysing a small 'measured' data set: 1 bearing, 2 clearances, one at 20 kHz."""
    root = tmp_path_factory.mktemp("measured")
    checkout(root, ("Snakefile", "workflow", "config"))
    data = root / "data"
    data.mkdir()
    _recording(data / "a.csv", 1562.5, 4.0, 30.0, 1)
    _recording(data / "b.csv", 20_000.0, 4.0, 30.0, 2, temperatures=False)
    pd.DataFrame({"bearing": ["X1", "X1"], "ric_um": [16, 32], "speed_hz": [30, 30], "path": ["a.csv", "b.csv"],
                  "fs_hz": [1562.5, 20_000.0]}).to_csv(data / "manifest.csv", index=False)
    cfg = {"experiment": {"manifest": "data/manifest.csv"}}
    (root / "config" / "measured.yaml").write_text(yaml.safe_dump(cfg))
    proc = _snakemake(["results/rqa/experiment.nc", "-j2", "--configfile", "config/measured.yaml"], root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return root


def test_cube_from_measured_recordings(measured):
    cube = xr.open_dataset(measured / "results" / "rqa" / "experiment.nc")
    assert cube["DET"].dims == ("bearing", "ric", "speed", "window")
    assert list(cube["ric"].values) == [16.0, 32.0] and cube["ric"].attrs["units"] == "µm"
    assert cube["speed"].attrs["units"] == "Hz"
    assert cube.attrs["data_source"] == "measured"
    for key in ("config_hash", "bearingrqa_version", "rqa_norm", "rqa_theiler", "rqa_rate", "rqa_l_min",
                "rqa_entropy_normalisation"):
        assert key in cube.attrs, key
    # 4 s at either rate -> 6250 samples at 1562.5 Hz -> 2 windows of 3000 each, all finite
    assert cube["n_windows"].values.ravel().tolist() == [2, 2]
    for q in ("RR", "DET", "L", "L_max", "ENTR", "LAM", "TT", "V_max", "T1", "T2", "RPDE", "CLS", "TRANS"):
        assert np.all(np.isfinite(cube[q].values)), q
    np.testing.assert_allclose(cube["RR"].values, 0.05, atol=1e-3)
    # a: thermistors give ΔT = 2.5 °C -> ΔRIC = 2.154 µm; b has no temperatures -> operating = mounted
    assert float(cube["delta_t_c"].sel(ric=16).squeeze()) == pytest.approx(2.5, abs=0.01)
    assert float(cube["operating_ric_um"].sel(ric=16).squeeze()) == pytest.approx(16 - 2.5 * 0.86172, abs=0.01)
    assert float(cube["operating_ric_um"].sel(ric=32).squeeze()) == 32.0
    clearance = pd.read_csv(measured / "results" / "tables" / "operating_clearance.csv")
    assert "no temperatures" in clearance.set_index("ric_um").loc[32.0, "thermal_basis"]
    embedding = pd.read_csv(measured / "results" / "tables" / "embedding.csv")
    assert set(embedding.columns) >= {"bearing", "ric_um", "speed_hz", "tau", "m"}


def test_changing_recurrence_rate_reruns_only_rqa(measured):
    (measured / "config" / "rate.yaml").write_text(yaml.safe_dump(
        {"experiment": {"manifest": "data/manifest.csv"}, "recurrence": {"rate": 0.08}}))
    proc = _snakemake(["results/rqa/experiment.nc", "-n", "-j2", "--configfile", "config/rate.yaml"], measured)
    assert proc.returncode == 0, proc.stderr
    assert _jobs(proc.stdout) == {"rqa_batch": 1, "experiment_cube": 1}  # one batch: bearing X1


def test_adding_one_recording_runs_only_its_jobs(measured):
    data = measured / "data"
    _recording(data / "c.csv", 1562.5, 4.0, 30.0, 3)
    manifest = pd.read_csv(data / "manifest.csv")
    manifest.loc[len(manifest)] = ["X1", 48, 30, "c.csv", 1562.5]
    manifest.to_csv(data / "manifest.csv", index=False)
    proc = _snakemake(["results/rqa/experiment.nc", "results/data/validation.csv", "-n", "-j2",
                       "--configfile", "config/measured.yaml"], measured)
    assert proc.returncode == 0, proc.stderr
    assert _jobs(proc.stdout) == {"validate_batch": 1, "prepare_batch": 1, "rqa_batch": 1,
                                  "experiment_cube": 1, "validate": 1}  # X1's batch and the gathers


def test_bad_recording_stops_before_analysis_and_leaves_nothing(measured, tmp_path):
    root = tmp_path / "bad"
    root.mkdir()
    for name in ("Snakefile", "workflow", "config"):
        (shutil.copytree if (measured / name).is_dir() else shutil.copy)(measured / name, root / name)
    shutil.copytree(measured / "data", root / "data")
    lines = (root / "data" / "a.csv").read_text().splitlines()
    lines[100] = lines[100].split(",")[0] + ",oops,0,2.5,2.5"
    (root / "data" / "a.csv").write_text("\n".join(lines) + "\n")
    proc = _snakemake(["results/rqa/experiment.nc", "-j1", "--configfile", "config/measured.yaml"], root)
    assert proc.returncode != 0
    log = (root / "logs" / "validate" / "X1.log").read_text()
    assert "a.csv, column 'acc_vertical', line 101: non-numeric value 'oops'" in log
    assert not (root / "results" / "data" / "validated" / "X1.json").exists()
    assert not (root / "results" / "windows").exists() and not (root / "results" / "rqa").exists()


def test_nested_config_override_equals_the_configfile(measured):
    """`--config recurrence='{"rate": 0.08}'` (text inside, YAML BaseLoader) gives the DAG of the same value
    through --configfile; the default rate as text reruns nothing; a non-number is refused with its key."""
    manifest = pd.read_csv(measured / "data" / "manifest.csv")
    manifest.iloc[:2].to_csv(measured / "data" / "manifest.csv", index=False)  # the built state (no added row)
    as_file = _snakemake(["results/rqa/experiment.nc", "-n", "-j2", "--configfile", "config/rate.yaml"], measured)
    as_text = _snakemake(["results/rqa/experiment.nc", "-n", "-j2", "--configfile", "config/measured.yaml",
                          "--config", 'recurrence={"rate": 0.08}'], measured)
    assert as_file.returncode == 0 and as_text.returncode == 0, as_text.stderr
    assert _jobs(as_text.stdout) == _jobs(as_file.stdout) == {"rqa_batch": 1, "experiment_cube": 1}
    same = _snakemake(["results/rqa/experiment.nc", "-n", "-j2", "--configfile", "config/measured.yaml",
                       "--config", 'recurrence={"rate": 0.05, "theiler": 1}', 'rqa={"l_min": 2}'], measured)
    assert same.returncode == 0 and "Nothing to be done" in same.stdout + same.stderr, same.stdout
    bad = _snakemake(["results/rqa/experiment.nc", "-n", "-j2", "--configfile", "config/measured.yaml",
                      "--config", 'recurrence={"rate": "fast"}'], measured)
    assert bad.returncode != 0
    assert "config key 'recurrence.rate' = 'fast' has the wrong type" in bad.stdout + bad.stderr


@pytest.mark.parametrize("problem, message", [
    ("duplicate", "duplicate"),
    ("missing_file", "nowhere.csv does not exist"),
    ("speed", "speed_hz"),
])
def test_bad_manifest_is_reported_without_a_traceback(measured, tmp_path, problem, message):
    manifest = pd.read_csv(measured / "data" / "manifest.csv").iloc[:2].copy()
    if problem == "duplicate":
        manifest.loc[1] = manifest.loc[0]
    elif problem == "missing_file":
        manifest.loc[1, "path"] = "nowhere.csv"
    else:
        manifest["speed_hz"] = manifest["speed_hz"].astype(str)
        manifest.loc[1, "speed_hz"] = "thirty"
    bad = measured / "data" / f"bad_{problem}.csv"
    manifest.to_csv(bad, index=False)
    (measured / "config" / f"bad_{problem}.yaml").write_text(yaml.safe_dump(
        {"experiment": {"manifest": f"data/bad_{problem}.csv"}}))
    proc = _snakemake(["results/rqa/experiment.nc", "-n", "-j1", "--configfile", f"config/bad_{problem}.yaml"],
                      measured)
    assert proc.returncode != 0
    shown = proc.stdout + proc.stderr
    assert message in shown and f"bad_{problem}.csv" in shown, shown
    assert "Traceback" not in shown and "recordings.py" not in shown, shown
