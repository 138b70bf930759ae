"""The library's folders follow the data's way: a lower stage never imports a higher one (issues 11, 27), and no
module imports, directly or through others, a module that imports it back.

Stages, lowest first: the shared modules (``bearing``, ``config``, ``config_keys``, ``cube``, ``atomic``, ``logs``,
``_faces``, ``_bits``), then ``model`` and ``rqa`` (independent of each other), ``experiment`` (may use both: the rig
drives the model, the pipeline runs the RQA), the analyses in the data's order — ``sensitivity`` (Table 7.10),
``robustness`` (chance levels and verdicts against chance), ``claims`` (the ledger decides the verdicts) — then
``monitoring`` (a stage of its own beside them: it reads the experiment only) and ``plots``. ``warmjobs`` (how the
workflow starts its rule scripts) imports no stage: its server loads them by name. No library module imports the
workflow or Snakemake. Every import is found from the source (module level and inside functions), not by running it.
"""

import ast
import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "bearingrqa"
SHARED = {"bearing", "config", "config_keys", "cube", "atomic", "logs", "_faces", "_bits", "runlock", "__init__"}
STAGES = ("model", "rqa", "experiment", "sensitivity", "robustness", "claims", "monitoring", "plots")
# what each stage may import of the others (the shared modules are open to all)
ALLOWED = {
    "model": set(),
    "rqa": set(),
    "experiment": {"model", "rqa"},
    "sensitivity": {"rqa"},
    "robustness": {"model", "rqa", "experiment", "sensitivity"},
    "claims": {"model", "rqa", "experiment", "sensitivity", "robustness"},
    "monitoring": {"model", "rqa", "experiment"},
    "plots": {"model", "rqa", "experiment", "sensitivity", "robustness", "claims", "monitoring"},
    "warmjobs": set(),
}
PUBLIC_FACES = {
    "rqa": ["RQASettings", "rqa_window", "rqa_windows", "delay_embed", "recurrence_bits", "estimate_embedding"],
    "experiment": ["read_manifest", "scan_recording", "prepare_recording", "Thermistor", "generate_recording"],
    "model": ["ModelParams", "simulate", "simulate_sweep", "bifurcation_dataset"],
    "sensitivity": ["analyse", "sensitivity_table", "write_tables", "SensitivitySettings", "quadratic_fits"],
    "robustness": ["RobustnessSettings", "sensitivity_significance", "permutation_null", "verdict_of",
                   "specification_curve", "model_null"],
    "claims": ["REGISTRY", "ClaimSettings", "Outcome", "evaluate", "write_ledger", "run_points", "family_summary"],
    "monitoring": ["feature_table", "recording_features", "assess", "MonitoringSettings"],
    "plots": ["save_figure", "bifurcation_figure", "quantifier_fit_figure", "recurrence_figure"],
}


def imported_modules(path: Path) -> set[str]:
    """Absolute names of every module ``path`` imports (relative imports resolved)."""
    return imported_modules_at(path, SRC)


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


def module_name(path: Path, root: Path) -> str:
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def face_exports(init: Path) -> dict[str, str]:
    """A lazy face's name -> submodule map, read from its ``lazy_exports(..., {...})`` call (not by importing it)."""
    for node in ast.walk(ast.parse(init.read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "lazy_exports":
            table = ast.literal_eval(node.args[2])
            return {name: module for module, names in table.items() for name in names}
    return {}


def import_graph(root: Path) -> dict[str, set[str]]:
    """Module -> the library modules it imports (module level and inside functions); a name taken from a stage's
    lazy face counts as an import of the submodule that defines it."""
    paths = {module_name(p, root): p for p in sorted(root.rglob("*.py"))}
    faces = {name: face_exports(p) for name, p in paths.items() if p.name == "__init__.py"}
    graph = {}
    for name, path in paths.items():
        edges = set()
        for imported in imported_modules_at(path, root):
            if imported in paths:
                edges.add(imported)
                continue
            package, _, attr = imported.rpartition(".")
            if attr in faces.get(package, {}):
                edges.add(f"{package}.{faces[package][attr]}")
        edges.discard(name)
        graph[name] = edges
    return graph


def imported_modules_at(path: Path, root: Path) -> set[str]:
    """Absolute names of every module ``path`` (under the library folder ``root``) imports, module level and
    inside functions; relative imports resolved."""
    package = module_name(path, root) if path.name == "__init__.py" else module_name(path, root).rpartition(".")[0]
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


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan), each sorted: every import circle."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def stage_key(module: str) -> str:
    """A module's stage; each top-level module outside :data:`SHARED` (``tables``, ``report``) is a node of its own."""
    stage = stage_of(module) or "shared"
    if stage == "shared" and module != "bearingrqa" and module.rpartition(".")[2] not in SHARED:
        return module
    return stage


def stage_graph(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    stages = {}
    for module, targets in graph.items():
        own = stage_key(module)
        stages.setdefault(own, set()).update(t for t in map(stage_key, targets) if t != own)
    return stages


def test_no_import_circle_between_modules_or_stage_packages():
    graph = import_graph(SRC)
    assert len(graph) > 60 and graph["bearingrqa.claims.ledger"], "the graph must see the library"
    assert circles(graph) == []
    assert circles(stage_graph(graph)) == []


def test_the_circle_checker_sees_a_planted_circle(tmp_path):
    fake = tmp_path / "bearingrqa"
    (fake / "claims").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "claims" / "__init__.py").write_text(
        "from bearingrqa._faces import lazy_exports\n"
        "__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {'b': ('g',)})\n")
    (fake / "claims" / "a.py").write_text("from bearingrqa.claims import g\n")          # through the face
    (fake / "claims" / "b.py").write_text("def g():\n    from . import c\n")            # inside a function
    (fake / "claims" / "c.py").write_text("from bearingrqa.claims.a import x\n")
    (fake / "claims" / "d.py").write_text("from bearingrqa.claims.a import x\n")          # not on the circle
    found = circles(import_graph(fake))
    assert found == [["bearingrqa.claims.a", "bearingrqa.claims.b", "bearingrqa.claims.c"]]
    (fake / "claims" / "b.py").write_text("def g():\n    pass\n")
    assert circles(import_graph(fake)) == []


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


def _loaded_after(imports: list[str], modules: tuple[str, ...]) -> list[str]:
    """Which of ``modules`` a fresh interpreter has loaded after running the lines ``imports``."""
    code = "\n".join([*imports, "import sys", f"print([m for m in {modules!r} if m in sys.modules])"])
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return ast.literal_eval(out.strip())


def test_parsing_the_workflow_imports_no_heavy_library():
    """What the Snakefile and the rule files import at parse time, run in a fresh interpreter, loads none of the
    heavy libraries (each costs 0.4–1.3 s on every snakemake call: dry runs, tests, cluster jobs)."""
    root = SRC.parents[1]
    lines = []
    for smk in [root / "Snakefile", *sorted((root / "workflow" / "rules").glob("*.smk"))]:
        lines += re.findall(r"^from bearingrqa[\w.]* import [^(\n]+$", smk.read_text(), re.M)
    assert len(lines) >= 8, lines
    assert _loaded_after(lines, HEAVY) == []


def test_figures_and_pages_of_saved_results_load_no_kernel_compiler():
    """The figure modules and the claims' page vocabulary load no numba (~0.4 s a job): the recurrence figures,
    the integrator and the sensitivity fits import their kernels where they run them."""
    imports = ["import bearingrqa.plots.experiment, bearingrqa.plots.model, bearingrqa.plots.sensitivity",
               "import bearingrqa.plots.specification, bearingrqa.plots.claims, bearingrqa.plots.monitoring",
               "from bearingrqa.claims import LEDGER_VERDICTS, VERDICT_COLOURS, section_key"]
    assert _loaded_after(imports, ("numba", "llvmlite")) == []


def test_jobs_that_only_read_results_import_no_filter_or_tree_library():
    """The RQA of windows whose τ and m are known (rqa_batch, specification_rqa, model_rqa) and the jobs that read
    the model's results (bifurcation, figures) load neither scipy.spatial (the FNN's k-d tree, ~0.3 s a job) nor
    scipy.signal (filters and the anti-aliasing FIR, ~1 s a job), and the report notebooks' kernels and the pages
    that use bearingrqa.report's helpers load no notebook machinery (papermill, nbconvert: ~0.6 s): each is
    imported where it is used."""
    imports = ["from bearingrqa.experiment import model_rqa, rqa_windows_file",
               "from bearingrqa.model import bifurcation_dataset, ric_values_um, simulate_sweep",
               "from bearingrqa.rqa import EmbeddingSettings, estimate_embedding, rqa_windows",
               "from bearingrqa.report import claim_box, claims_page_html, execute_notebook, export_html"]
    heavy = ("scipy.signal", "scipy.spatial", "papermill", "nbconvert", "nbformat", "jupyter_client")
    assert _loaded_after(imports, heavy) == []
