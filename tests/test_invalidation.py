"""Precise invalidation (issue 24, part 3): each rule's params hold only the config keys its script reads, so a
changed key reruns only the jobs that read it (Snakemake's params rerun trigger). docs/invalidation.md classifies
the keys.

The small run (config/test.yaml) is recorded, not computed: every output of `rule all` is created empty and
`snakemake --touch` stores each job's params as if it had run. Then one dry run per changed key lists the jobs it
schedules: an experiment-only key schedules no model job, a model-only key no experiment job, a shared key both.
Once with the virtual rig (the default data source: the rig drives the model, so the model physics it reads rerun
it) and once with a user manifest (measured data: no rig in the DAG)."""

from __future__ import annotations

import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from snakemake_runs import checkout, snakemake

from bearingrqa.experiment import write_recording_csv

MODEL_RULES = {"simulate", "model_bifurcation", "model_orbits", "model_windows", "model_rqa", "model_cube",
               "model_family_part", "model_family", "model_significance", "fig_model_recurrence",
               "fig_model_quantifiers", "claims_model", "fig_model_assumptions",
               "tables_7_1_7_2_7_8"}
EXPERIMENT_RULES = {"rig_bearing", "rig", "validate_batch", "validate", "prepare_batch", "rqa_batch",
                    "experiment_cube", "sensitivity", "fig_quantifier_fits", "significance", "fig_robustness",
                    "monitoring_features", "monitoring_table", "monitoring_models", "fig_monitoring", "fig_series",
                    "fig_temperatures", "fig_experiment_recurrence", "table_4_1", "claims_experiment",
                    "fig_table_4_1_window", "specification_rqa",
                    "specification_curve", "fig_specification"}
MODEL_PAGES, EXPERIMENT_PAGES = {"model"}, {"experiment", "sensitivity", "monitoring"}
DIRECTORY_RULES = {"prepare_batch", "rqa_batch", "fig_claims_evidence"}  # their outputs are directory() outputs
MEASURED = ["config/test.yaml", "config/measured.yaml"]


def _snakemake(root: Path, *args: str) -> str:
    proc = snakemake(["--nolock", *args], root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout + proc.stderr


def _checkout(repo: Path, root: Path) -> Path:
    checkout(root, ("Snakefile", "workflow", "config", "notebooks"))
    return root


def _record(root: Path, configfiles: list[str]) -> Path:
    """Every output of `rule all` created empty, and every job's params recorded as if it had run."""
    summary = _snakemake(root, "--summary", "--configfile", *configfiles)
    rows = [line.split("\t") for line in summary.splitlines() if line.startswith("results/")]
    assert len(rows) > 100, summary[-2000:]
    for path, _, rule, *_ in rows:
        out = root / path
        if rule in DIRECTORY_RULES:
            out.mkdir(parents=True, exist_ok=True)
        else:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.touch()
    _snakemake(root, "-j1", "--touch", "--forceall", "--quiet", "all", "--configfile", *configfiles)
    return root


def _scheduled(root: Path, configfiles: list[str], change: dict | None) -> tuple[set[str], set[str]]:
    """The rules and report pages a dry run schedules with ``change`` merged over ``configfiles``."""
    extra = []
    if change is not None:
        name = "change_" + re.sub(r"\W", "_", repr(sorted(change.items()))) + ".yaml"
        (root / "config" / name).write_text(yaml.safe_dump(change))
        extra = [f"config/{name}"]
    out = _snakemake(root, "-n", "--configfile", *configfiles, *extra)
    if "Nothing to be done" in out:
        return set(), set()
    table = out.split("Job stats:")[1].split("total")[0]
    rules = {m.group(1) for m in re.finditer(r"^(\w+)\s+\d+\s*$", table, re.M)} - {"job", "all"}
    pages = set(re.findall(r"rule report_notebook:.*?wildcards: notebook=(\w+)", out, re.S))
    return rules, pages


def _nested(key: str, value) -> dict:
    out: dict = value
    for part in reversed(key.split(".")):
        out = {part: out}
    return out


# key -> (its new value, "experiment" | "model" | "shared")
RIG_MODE = {
    "embedding.mode": ("fixed", "experiment"),
    "embedding.tau": (7, "experiment"),
    "embedding.m": (4, "experiment"),
    "rig.noise_sd": (0.1, "experiment"),
    "thermal.beta_K": (3500.0, "experiment"),
    "preprocessing.lowpass_hz": (150.0, "shared"),  # SPEC §6: the model's series take the same path
    "embedding.model_tau": (6, "model"),
    "model.integration.revolutions": (70, "model"),
    "model.sweep.ric_step_um": (10.0, "model"),
    "model.orbits.ric_um": ([5.5, 20.0], "model"),
    "model.damping.c0_Ns_per_m": (320.0, "shared"),  # the rig drives the model: its physics rerun the rig
    "robustness.specifications.embedding": (["estimated", "estimated_tau_m3"], "experiment"),  # issue 24
}
MEASURED_MODE = {
    "model.damping.c0_Ns_per_m": (320.0, "model"),
    "model.force_y_N": (60.0, "model"),
    "embedding.mode": ("fixed", "experiment"),
}


def _check(root, configfiles, cases):
    assert _scheduled(root, configfiles, None) == (set(), set())  # the recorded run is complete
    with ThreadPoolExecutor(2) as pool:
        found = dict(zip(cases, pool.map(lambda k: _scheduled(root, configfiles, _nested(k, cases[k][0])), cases),
                         strict=True))
    for key, (rules, pages) in found.items():
        kind = cases[key][1]
        model, experiment = rules & MODEL_RULES, rules & EXPERIMENT_RULES
        if kind == "experiment":
            assert experiment and not model and not pages & MODEL_PAGES, (key, rules, pages)
        elif kind == "model":
            assert model and not experiment and not pages & EXPERIMENT_PAGES, (key, rules, pages)
        else:
            assert model and experiment, (key, rules, pages)
    return found


def _measured_checkout(repo, root):
    root = _checkout(repo, root)
    data = root / "data"
    data.mkdir()
    t = np.arange(4000) / 1562.5
    rows = []
    for k, ric in enumerate((8.0, 32.0, 48.0)):
        write_recording_csv(pd.DataFrame({"time_s": t, "acc_vertical": np.sin(2 * np.pi * (30 + k) * t)}),
                            data / f"r{k}.csv")
        rows.append({"bearing": "X1", "ric_um": ric, "speed_hz": 30.0, "path": f"r{k}.csv"})
    pd.DataFrame(rows).to_csv(data / "manifest.csv", index=False)
    (root / "config" / "measured.yaml").write_text(yaml.safe_dump({"experiment": {"manifest": "data/manifest.csv"}}))
    return root


@pytest.fixture(scope="module")
def recorded(repo, tmp_path_factory):
    """Both recorded runs, recorded side by side (`--touch` waits 0.1 s per job)."""
    rig = _checkout(repo, tmp_path_factory.mktemp("rig_run"))
    measured = _measured_checkout(repo, tmp_path_factory.mktemp("measured_run"))
    with ThreadPoolExecutor(2) as pool:
        runs = pool.map(lambda case: _record(*case), [(rig, ["config/test.yaml"]), (measured, MEASURED)])
        return dict(zip(("rig", "measured"), runs, strict=True))


@pytest.fixture(scope="module")
def rig_run(recorded):
    return recorded["rig"]


@pytest.fixture(scope="module")
def measured_run(recorded):
    return recorded["measured"]


def test_rig_mode_keys_rerun_only_their_branch(rig_run):
    found = _check(rig_run, ["config/test.yaml"], RIG_MODE)
    # changing the experiment's embedding reruns its windows, not the model's, nor the model family
    rules, _ = found["embedding.mode"]
    assert "prepare_batch" in rules and not rules & {"model_windows", "model_family_part"}
    assert "rig_bearing" in found["model.damping.c0_Ns_per_m"][0]  # listed honestly: the rig reads the physics
    assert "rig_bearing" not in found["model.integration.revolutions"][0]  # the rig records n_samples, not these
    # a new RQA choice of the specification curve: its RQA and the curve, not the windows nor the experiment's RQA
    rules, _ = found["robustness.specifications.embedding"]
    assert {"specification_rqa", "specification_curve"} <= rules and not rules & {"prepare_batch", "rqa_batch"}


def test_measured_mode_model_keys_rerun_no_experiment_job(measured_run):
    _check(measured_run, MEASURED, MEASURED_MODE)


def test_a_fragility_tolerance_reruns_the_ledger_and_no_simulation(rig_run):
    """claims.strict / claims.lenient only re-judge the ledger's verdicts (issue 28): the claims jobs rerun, no
    simulation (the model family judges its claims per point without them)."""
    rules, _ = _scheduled(rig_run, ["config/test.yaml"], _nested("claims.strict.near_um", 2.0))
    assert {"claims_model", "claims_experiment", "claims_ledger"} <= rules
    assert not rules & {"simulate", "model_family_part", "rig_bearing", "model_rqa", "prepare_batch", "rqa_batch"}


def test_a_claims_tolerance_rejudges_the_family_and_runs_no_simulation(rig_run):
    """A tolerance of the claims (issue 29): the model family re-judges its points from their stored evidence; no
    simulation, no model or experiment RQA reruns."""
    rules, _ = _scheduled(rig_run, ["config/test.yaml"], _nested("claims.closed_ratio", 0.04))
    assert {"model_family", "claims_model", "claims_ledger"} <= rules
    assert not rules & {"simulate", "model_family_part", "rig_bearing", "model_rqa", "prepare_batch", "rqa_batch"}
