"""The rendered report with a single clearance (one bearing, one RIC): the sensitivity page says the step was
skipped and its run's claims are not assessed, the experiment page still renders. Its own run from a fresh checkout
(the 20 jobs of these two pages, none shared with config/test.yaml's run), so that it runs beside the suite's shared
small run instead of after it (tests/test_report.py)."""

import json

import yaml
from snakemake_runs import checkout, snakemake


def _text(path):
    return path.read_text(encoding="utf-8")


def test_single_clearance_degrades_gracefully(tmp_path):
    built = checkout(tmp_path / "single", ("Snakefile", "workflow", "config", "notebooks"))
    cfg = yaml.safe_load(_text(built / "config" / "test.yaml"))
    cfg["rig"].update({"bearings": 1, "ric_um": [32.0]})
    (built / "config" / "single.yaml").write_text(yaml.safe_dump(cfg))
    proc = snakemake(["results/report/sensitivity.html", "results/report/experiment.html", "-j2", "--configfile",
                      "config/single.yaml"], built)
    assert proc.returncode == 0, proc.stderr[-4000:]
    report = built / "results" / "report"
    page = _text(report / "sensitivity.html")
    assert "The sensitivity step was skipped" in page and "VERDICT: NOT ASSESSED" in page
    assert "Traceback" not in page and "Traceback" not in _text(report / "experiment.html")
    sens = {f["key"]: f["verdict"] for f in json.loads(_text(report / "sensitivity_findings.json"))["findings"]}
    assert {sens[k] for k in ("E9", "E10r", "E11", "S1r", "S1br")} == {"not assessed"}  # this run's claims
    assert sens["S1b"] == "not reproduced"  # the printed table's claims stand whatever the run
