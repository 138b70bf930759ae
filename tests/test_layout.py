"""The library's folders follow the data's way: a lower stage never imports a higher one (issue 11).

Stages, lowest first: the shared modules (``bearing``, ``config``, ``cube``, ``atomic``, ``logs``,
``_faces``, ``_bits``), then ``model`` and ``rqa`` (independent of each other), ``experiment`` (may use both: the rig
drives the model, the pipeline runs the RQA), ``analysis`` and ``plots``. No library module imports the
workflow. Every import is found from the source (module level and inside functions), not by running it.
"""

import ast
import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "bearingrqa"
SHARED = {"bearing", "config", "cube", "atomic", "logs", "_faces", "_bits", "__init__"}
STAGES = ("model", "rqa", "experiment", "analysis", "plots")
# what each stage may import of the others (the shared modules are open to all)
ALLOWED = {
    "model": set(),
    "rqa": set(),
    "experiment": {"model", "rqa"},
    "analysis": {"model", "rqa", "experiment"},
    "plots": {"model", "rqa", "experiment", "analysis"},
}
PUBLIC_FACES = {
    "rqa": ["RQASettings", "rqa_window", "rqa_windows", "delay_embed", "recurrence_bits", "estimate_embedding"],
    "experiment": ["read_manifest", "scan_recording", "prepare_recording", "Thermistor", "generate_recording"],
    "model": ["ModelParams", "simulate", "simulate_sweep", "bifurcation_dataset"],
    "analysis": ["analyse", "sensitivity_table", "write_tables"],
    "plots": ["save_figure", "bifurcation_figure", "quantifier_fit_figure", "recurrence_figure"],
}


def imported_modules(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (relative imports resolved)."""
    package = ".".join(("bearingrqa", *path.relative_to(SRC).parent.parts)).rstrip(".")
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module
            found.add(module)
            found.update(f"{module}.{alias.name}" for alias in node.names)
    return found


def stage_of(module: str) -> str | None:
    parts = module.split(".")
    if parts[0] != "bearingrqa" or len(parts) < 2:
        return None
    return parts[1] if parts[1] in STAGES else "shared"


def library_modules():
    return sorted(p for p in SRC.rglob("*.py"))


def violations(path: Path) -> list[str]:
    rel = path.relative_to(SRC)
    own = rel.parts[0] if len(rel.parts) > 1 else "shared"
    bad = []
    for module in imported_modules(path):
        if module.split(".")[0] in {"workflow", "snakemake"}:
            bad.append(f"{rel} imports {module}")
        target = stage_of(module)
        if target is None or target == own:
            continue
        if own == "shared" and rel.stem in SHARED and target != "shared":
            bad.append(f"{rel} (shared) imports stage {target} ({module})")
        elif own in ALLOWED and target != "shared" and target not in ALLOWED[own]:
            bad.append(f"{rel} ({own}) imports higher stage {target} ({module})")
    return bad


def test_no_lower_stage_imports_a_higher_one():
    problems = [v for path in library_modules() for v in violations(path)]
    assert problems == []


def test_the_checker_sees_a_planted_upward_import(tmp_path, monkeypatch):
    fake = tmp_path / "bearingrqa"
    (fake / "rqa").mkdir(parents=True)
    planted = fake / "rqa" / "bad.py"
    planted.write_text("def f():\n    from bearingrqa.plots import save_figure\n    from ..experiment import rig\n")
    monkeypatch.setattr(__import__(__name__), "SRC", fake)
    found = violations(planted)
    assert any("plots" in v for v in found) and any("experiment" in v for v in found)


def test_no_flat_module_of_the_old_layout_is_left():
    old = ["rqa.py", "_rqa_kernels.py", "recurrence.py", "embedding.py", "sensitivity.py", "signal.py",
           "streaming.py", "pipeline.py", "thermal.py", "recordings.py", "rig.py", "plotstyle.py"]
    old += [p.name for p in SRC.glob("plots_*.py")]
    assert [name for name in old if (SRC / name).exists()] == []


@pytest.mark.parametrize("stage", STAGES)
def test_each_package_face_exports_what_other_stages_use(stage):
    face = importlib.import_module(f"bearingrqa.{stage}")
    for name in PUBLIC_FACES[stage]:
        assert name in face.__all__
        assert getattr(face, name) is getattr(importlib.import_module(f"bearingrqa.{stage}.{face._EXPORTS[name]}"),
                                              name)
    with pytest.raises(AttributeError, match="no attribute"):
        face.no_such_name  # noqa: B018


def test_nothing_outside_a_package_reaches_inside():
    """Rule scripts, notebooks, benchmarks and other stages import from the faces only."""
    root = SRC.parents[1]
    reach = []
    for path in [*(root / "workflow").rglob("*.py"), *(root / "workflow").rglob("*.smk"),
                 *(root / "benchmarks").glob("*.py"), *(root / "notebooks").glob("*.ipynb"), *SRC.rglob("*.py")]:
        text = path.read_text()
        for stage in STAGES:
            if path.is_relative_to(SRC / stage):
                continue
            if f"from bearingrqa.{stage}." in text:
                reach.append(f"{path.relative_to(root)} reaches inside bearingrqa.{stage}")
    assert reach == []


@pytest.mark.parametrize("stage", STAGES)
def test_no_exported_name_is_shadowed_by_a_submodule(stage):
    """Importing a submodule sets it as an attribute of its package: an export of the same name would be lost."""
    face = importlib.import_module(f"bearingrqa.{stage}")
    assert set(face.__all__).isdisjoint(face._EXPORTS.values())


HEAVY = ("scipy.signal", "scipy.stats", "scipy.spatial", "xarray", "numba", "matplotlib", "netCDF4", "sklearn")


def test_parsing_the_workflow_imports_no_heavy_library():
    """What the Snakefile and the rule files import at parse time, run in a fresh interpreter, loads none of the
    heavy libraries (each costs 0.4–1.3 s on every snakemake call: dry runs, tests, cluster jobs)."""
    root = SRC.parents[1]
    lines = []
    for smk in [root / "Snakefile", *sorted((root / "workflow" / "rules").glob("*.smk"))]:
        lines += re.findall(r"^from bearingrqa[\w.]* import [^(\n]+$", smk.read_text(), re.M)
    assert len(lines) >= 8, lines
    code = "\n".join([*lines, "import sys", f"print([m for m in {HEAVY!r} if m in sys.modules])"])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out
