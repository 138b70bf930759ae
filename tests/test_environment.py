"""The pinned stack: environment.txt and the rules' conda env pin the same versions."""

import re

import yaml


def _pins(lines):
    return dict(re.match(r"^([A-Za-z0-9_.\-]+)==(\S+)$", line).groups() for line in lines if "==" in line)


def test_conda_env_matches_environment_txt(repo):
    txt = [ln.strip() for ln in (repo / "environment.txt").read_text().splitlines() if ln and not ln.startswith("#")]
    pip_pins = _pins(txt)
    assert "-e ." in txt, "environment.txt must install the library itself"
    for required in ("snakemake", "numpy", "scipy", "numba", "xarray", "netCDF4", "papermill", "jsonschema"):
        assert required in pip_pins, required
    assert pip_pins["snakemake"].startswith("9.")
    env = yaml.safe_load((repo / "workflow" / "envs" / "bearingrqa.yaml").read_text())
    pip_section = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert _pins(pip_section) == pip_pins
    assert "python=3.11" in env["dependencies"]


def test_every_rule_has_log_and_conda(repo):
    for smk in (repo / "workflow" / "rules").glob("*.smk"):
        text = smk.read_text()
        for block in re.split(r"\n(?=rule )", text)[1:]:
            name = block.split(":")[0]
            if "script:" in block or "shell:" in block or "notebook:" in block:
                assert "log:" in block, f"{smk.name}: {name} has no log"
                assert "conda:" in block, f"{smk.name}: {name} has no conda env"
