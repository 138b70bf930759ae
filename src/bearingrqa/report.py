"""Execute a report notebook with papermill and export it as a standalone HTML page.

Starting a Jupyter kernel is racy when several start at once (``snakemake -j2`` runs two report notebooks side by
side): jupyter_client picks free TCP ports by binding and releasing them, so two kernels can be handed the same
port and one of them dies before it answers ``kernel_info`` (nteract/papermill#511). Nothing of the notebook has
run at that point, so :func:`execute_notebook` starts a fresh kernel, with fresh ports, up to ``attempts`` times.
The kernel process's own stderr goes to a temporary file and into the log when a start or a run fails (at debug
level when it succeeds), so the cause of a dead kernel is never lost.
"""

from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bearingrqa.atomic import write_text

if TYPE_CHECKING:
    from jupyter_client.manager import AsyncKernelManager

# papermill, jupyter_client, nbconvert and nbformat (~0.6 s) are imported by the functions that run or export a
# notebook: the notebooks' own kernels and the claims and index pages import this module for its page helpers only

#: messages with which nbclient/jupyter_client report a kernel that never came up
KERNEL_START_FAILURES = ("Kernel died before replying to kernel_info", "Kernel didn't respond")

_log = logging.getLogger(__name__)


def is_kernel_start_failure(err: BaseException) -> bool:
    """True when ``err`` says the kernel died or hung before it replied to ``kernel_info``."""
    return isinstance(err, RuntimeError) and any(msg in str(err) for msg in KERNEL_START_FAILURES)


def _kernel_manager_class(stderr) -> type[AsyncKernelManager]:
    """An AsyncKernelManager whose kernel process writes its stderr to the open file ``stderr``."""
    from jupyter_client.manager import AsyncKernelManager

    class StderrKernelManager(AsyncKernelManager):
        async def start_kernel(self, **kw: Any) -> None:
            kw.setdefault("stderr", stderr)
            await super().start_kernel(**kw)

    return StderrKernelManager


def execute_notebook(notebook: str | os.PathLike, output: str | os.PathLike, parameters: dict[str, Any],
                     kernel_name: str = "python3", cwd: str | os.PathLike | None = None,
                     cell_timeout_s: int = 600, start_timeout_s: int = 60, attempts: int = 3,
                     log: logging.Logger | None = None) -> None:
    """Run ``notebook`` with papermill into ``output`` (the executed .ipynb).

    ``parameters`` go to the notebook's ``parameters`` cell; cells run in ``cwd`` (default: the current
    directory); each cell may take ``cell_timeout_s`` s and the kernel ``start_timeout_s`` s to come up. A kernel
    that dies or hangs before it is ready is replaced by a fresh one, ``attempts`` kernels in all; any other
    failure (a cell raising, a timeout inside a cell) is raised at once.
    """
    import papermill as pm

    log = log or _log
    if attempts < 1:
        raise ValueError(f"attempts must be >= 1, got {attempts}")
    for attempt in range(1, attempts + 1):
        with tempfile.TemporaryFile(mode="w+", encoding="utf-8", errors="replace") as kernel_stderr:
            try:
                pm.execute_notebook(
                    str(notebook), str(output), parameters=parameters, kernel_name=kernel_name,
                    cwd=str(cwd or os.getcwd()), progress_bar=False, log_output=True,
                    request_save_on_cell_execute=False,  # written at the end (or at a failing cell), not after
                    # every cell: papermill rewrote the growing notebook ~40 times (~0.5 s); the log shows progress
                    execution_timeout=int(cell_timeout_s), start_timeout=int(start_timeout_s),
                    kernel_manager_class=_kernel_manager_class(kernel_stderr),
                )
                log.debug("%s: kernel stderr:\n%s", notebook, _contents(kernel_stderr))
                return
            except Exception as err:
                stderr = _contents(kernel_stderr)
                if not is_kernel_start_failure(err):
                    log.error("%s failed; kernel stderr:\n%s", notebook, stderr)  # e.g. a kernel killed mid-run
                    raise
                if attempt == attempts:
                    raise RuntimeError(f"{notebook}: the {kernel_name} kernel failed to start {attempts} times; "
                                       f"last error: {err}; kernel stderr:\n{stderr}") from err
                log.warning("%s: kernel start %d of %d failed (%s); kernel stderr:\n%s\nstarting a fresh kernel",
                            notebook, attempt, attempts, err, stderr)


def _contents(fh) -> str:
    fh.seek(0)
    return fh.read().strip() or "(empty)"

def export_html(executed: str | os.PathLike, html: str | os.PathLike) -> Path:
    """Convert the executed notebook ``executed`` to a standalone HTML page at ``html`` (code and prompts hidden;
    the .ipynb keeps the code); written atomically, returns the path."""
    import nbformat
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(template_name="lab")
    exporter.exclude_input = True
    exporter.exclude_input_prompt = True
    exporter.exclude_output_prompt = True
    body, _ = exporter.from_notebook_node(nbformat.read(str(executed), as_version=4))
    return write_text(html, body)


RIG_WORDS = ("The evidence is the virtual rig: this verdict tests the 2-DOF model's vibration through the rig's "
             "generated recordings (the model has no thermal part), not real bearings.")
RIG_INPUT_WORDS = ("Circular: the statistic reads what the virtual rig was given (a configured value or the study's "
                   "printed table), so the rig's data cannot judge it; the reason names the measured data it needs.")


def verdict_colour(verdict: str) -> str:
    from bearingrqa.claims import VERDICT_COLOURS

    return VERDICT_COLOURS.get(verdict, "#000000")


def claim_box(rec: dict[str, Any]) -> str:
    """One claims-ledger entry (rule claims_ledger) as an HTML verdict box: claim, verdict, statistic, margin and
    fragility, chance level, p / interval and criterion (or the reason it has no verdict), linked to its row on the
    claims page."""
    import html

    v = rec["verdict"]
    shown = v not in ("not assessed", "circular")
    margin = rec.get("margin")
    extra = ""
    if shown and isinstance(margin, float) and margin == margin:
        extra = f"<br>Margin to the bound: {margin:+.4g} ({rec.get('robustness', '—')})"
        if rec.get("robustness") == "fragile":
            extra += f": {html.escape(str(rec.get('flips_at', '')))}"
    body = (f"Statistic: {html.escape(str(rec['statistic']))}{extra}<br>Chance level: "
            f"{html.escape(str(rec['chance']))}; {html.escape(str(rec['p_or_interval']))}" if shown
            else f"{v.capitalize()}: {html.escape(str(rec.get('reason', '')))}")
    if v not in ("not assessed",) and rec.get("reason") and shown:
        body += f"<br>{html.escape(str(rec['reason']))}"
    words = {"virtual rig": RIG_WORDS, "rig input": RIG_INPUT_WORDS}.get(rec.get("evidence"), "")
    rig = f"<br><small>{words}</small>" if words else ""
    link = f' <a href="claims.html#claim-{html.escape(rec["id"])}">(ledger entry)</a>'
    return (f'<p class="verdict" data-verdict="{v}" data-claim="{html.escape(rec["id"])}" style="border-left:5px '
            f'solid {verdict_colour(v)};padding:4px 10px"><b>VERDICT: {v.upper()}</b> — '
            f'<b>{html.escape(rec["id"])}</b> (§{html.escape(str(rec["section"]))}, {html.escape(rec["evidence"])}): '
            f'{html.escape(rec["claim"])}{link}<br>{body}<br><i>Criterion: {html.escape(rec["criterion"])}</i>'
            f'{rig}</p>')


PAGE_STYLE = ("body{font-family:sans-serif;max-width:95em;margin:2em auto;line-height:1.35}"
              "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 6px;vertical-align:top;"
              "font-size:90%}.data-source{background:#fff8c5;padding:6px 10px}")


def data_source_words(source: str) -> str:
    """The plain statement of where the experimental evidence comes from."""
    if source == "virtual-rig":
        return ("<b>DATA SOURCE: virtual-rig.</b> The experimental data of this run are generated by the virtual test "
                "rig (SPEC §4), not measured. Where a claim's evidence class is <i>virtual rig</i>, its verdict tests "
                "the 2-DOF model's vibration through the rig's generated recordings; it says nothing about real "
                "bearings. Where it is <i>rig input</i>, the claim reads what the rig was given (its configured ring "
                "temperatures, the study's printed ΔT): its verdict is <i>circular</i>, and real recordings would "
                "judge it.")
    return f"<b>DATA SOURCE: {source}.</b> The experimental claims are judged on the recordings of the manifest."


def counts_html(counts: dict) -> str:
    """The ledger's counts (verdict → {evidence class → n}) as a table, evidence classes as rows."""
    import html

    from bearingrqa.claims import LEDGER_VERDICTS

    verdicts = [v for v in LEDGER_VERDICTS if v in counts] + (["all"] if "all" in counts else [])
    classes = list(next(iter(counts.values())).keys()) if counts else []
    head = "".join(f"<th>{html.escape(v)}</th>" for v in verdicts)
    rows = "".join(f"<tr><th>{html.escape(c)}</th>" + "".join(f"<td>{counts[v].get(c, 0)}</td>" for v in verdicts)
                   + "</tr>" for c in classes)
    return f"<table class=\"counts\"><tr><th>evidence</th>{head}</tr>{rows}</table>"


def robust_share(ledger: dict) -> tuple[int, int]:
    """(robust, computed) verdicts of the study's claims (the ledger's robustness counts)."""
    rob = ledger.get("robustness_counts", {})
    robust = int(rob.get("robust", {}).get("all", 0))
    return robust, robust + int(rob.get("fragile", {}).get("all", 0))


def ledger_summary_html(ledger: dict) -> str:
    """Robust and fragile verdicts, the independent findings, the groups of shared statistics and the claims beyond
    the study, as tables."""
    import html

    rob = ledger.get("robustness_counts", {})
    classes = sorted({c for v in rob.values() for c in v if c != "all"}) + (["all"] if rob else [])
    rob_rows = "".join(f"<tr><th>{html.escape(c)}</th>" + "".join(
        f"<td>{rob.get(k, {}).get(c, 0)}</td>" for k in ("robust", "fragile")) + "</tr>" for c in classes)
    found = ledger.get("findings", [])
    per = ledger.get("finding_counts", {})
    shared = [f for f in found if f.get("n_claims", 1) > 1]
    shared_rows = "".join(f"<tr><td>{html.escape(f['finding'])}</td><td>{html.escape(f['verdicts'])}</td>"
                          f"<td>{html.escape(f['verdict'])}</td></tr>" for f in shared)
    beyond = ledger.get("beyond_counts", {})
    beyond_text = "; ".join(f"{v}: {sum(n.values())}" for v, n in beyond.items()) or "none"
    return (f"<h3>Robust and fragile verdicts</h3><p>Every computed verdict is re-judged with each tolerance its "
            f"criterion names halved and doubled (the config's <code>claims.strict</code>, "
            f"<code>claims.lenient</code>); one that changes is <i>fragile</i>.</p>"
            f"<table class=\"robustness\"><tr><th>evidence</th><th>robust</th><th>fragile</th></tr>{rob_rows}</table>"
            f"<h3>Independent findings: {len(found)}</h3><p>Claims that read one statistic are one finding: "
            + ", ".join(f"{n} {v}" for v, n in per.items() if n) + ".</p>"
            f"<table class=\"groups\"><tr><th>shared statistic</th><th>its claims</th><th>finding</th></tr>"
            f"{shared_rows}</table><h3>Beyond the study (counted apart)</h3><p>{html.escape(beyond_text)}</p>")


def family_sentence(family: dict) -> str:
    """The model family's result in one plain sentence (the index's and the claims page's first line)."""
    return (f"The best plausible model of the family holds {family['best_holding']} of the "
            f"{len(family['claims'])} model claims; chance alone, at the best of {family['points']} points, gives "
            f"{family['null_best_mean']:.1f} (95 % band {family['null_best_low']:.0f}–"
            f"{family['null_best_high']:.0f}, p = {family['p_best']:.3g}).")


def family_html(family: dict) -> str:
    """The model family in a paragraph and a table: the best point, each reading's default point and the verdicts
    it changes against SPEC's reading, and the inputs that decide most claims."""
    import html

    inputs = ", ".join(f"{k} = {v:.3g}" for k, v in family["best_inputs"].items())
    beyond = ("beyond" if family["beyond_null"] else "within")
    rows = "".join(
        f"<tr><td>{html.escape(name)}</td><td>{r['trajectories']}</td><td>{r['points']}</td>"
        f"<td>{r['default_holding']} ({r['default_reproduced']} beyond chance)</td>"
        f"<td>{r['holding_range'][0]}–{r['holding_range'][1]}</td><td><small>"
        + (html.escape("; ".join(f"{c['claim']}: {c['spec']} → {c['reading']}" for c in r["verdicts_changed"]))
           or ("—" if name == "spec" else "none")) + "</small></td></tr>"
        for name, r in family["readings"].items())
    decide = ", ".join(f"{d['input']} ({d['claims']})" for d in family["deciding_inputs"][:3]) or "none"
    return (f"<p class=\"family\">Of the {len(family['claims'])} model-class claims, between "
            f"{family['holding_range'][0]} and {family['holding_range'][1]} hold at the {family['points']} points of "
            f"the model family. The best point (reading {html.escape(family['best_reading'])}: {html.escape(inputs)}) "
            f"holds {family['best_holding']} ({family['best_reproduced']} beyond chance), {beyond} the max-over-design "
            f"null: chance alone, at the best of {family['points']} points, gives {family['null_best_mean']:.1f} "
            f"(95 % band {family['null_best_low']:.0f}–{family['null_best_high']:.0f}), p = {family['p_best']:.3g}. "
            f"The inputs that decide most claims (largest Morris μ* of the margin, reading spec): {decide}. "
            + ("Its count is beyond chance: <code>snakemake -j2 calibrated</code> runs the full sweep and model RQA "
               "at that point and puts its ledger beside the default's (results/claims/calibrated.md)."
               if family["beyond_null"] else "Its count is within chance, so no calibrated model is run.")
            + "</p>"
            "<table class=\"family\"><tr><th>reading</th><th>Morris trajectories</th><th>points</th>"
            "<th>default point: claims holding</th><th>holding over its points</th>"
            f"<th>verdicts changed at the default point against SPEC's</th></tr>{rows}</table>")


def claims_page_html(ledger: dict, family: dict, figures: list[Path], page_dir: Path,
                     evidence_dir: Path | None = None) -> str:
    """The claims page: the claims at a glance, the counts (per evidence class, robust and fragile, per independent
    finding, beyond the study), the model family, and one table grouped by thesis section whose rows link to
    the report page that shows each claim, to the claim's own evidence figure (``evidence_dir``/{id}.png) and to the
    study's figure it reproduces."""
    import html
    import os

    from bearingrqa.claims import section_key

    def thumb(prefix: str, width: int = 150) -> str:
        hit = next((f for f in figures if prefix and f.name.startswith(prefix) and f.suffix == ".png"), None)
        if hit is None:
            return ""
        rel = html.escape(os.path.relpath(hit, page_dir))
        return f'<a href="{rel}"><img src="{rel}" width="{width}" alt="{html.escape(hit.stem)}"></a>'

    def own(cid: str) -> str:
        path = evidence_dir / f"{cid}.png" if evidence_dir is not None else None
        if path is None or not path.exists():
            return ""
        rel = html.escape(os.path.relpath(path, page_dir))
        return f'<a href="{rel}"><img src="{rel}" width="220" alt="evidence of {html.escape(cid)}"></a><br>'

    claims = ledger["claims"]
    sections: dict[str, list] = {}
    for rec in claims.values():
        sections.setdefault(rec["section"], []).append(rec)
    pages = {"model": "model.html", "experiment": "experiment.html", "sensitivity": "sensitivity.html",
             "monitoring": "monitoring.html", "summary": "index.html"}
    body = []
    for section in sorted(sections, key=section_key):
        body.append(f'<tr><th colspan="11" style="text-align:left;background:#eee">Thesis §{html.escape(section)}'
                    "</th></tr>")
        for r in sections[section]:
            v = r["verdict"]
            stat = r["statistic"] if v != "not assessed" else f"not assessed: {r['reason']}"
            if v in ("circular", "untestable at α", "printed inconsistency") and r.get("reason"):
                stat = f"{stat} — {r['reason']}"
            margin = r.get("margin")
            margin_text = f"{margin:+.4g}" if isinstance(margin, float) and margin == margin else "—"
            robust = r.get("robustness", "—")
            if robust == "fragile":
                robust = f"fragile: {r.get('flips_at', '')}"
            page = pages.get(r.get("page", ""), "")
            where = f'<br><a href="{page}">{html.escape(page)}</a>' if page else ""
            standing = "" if r.get("standing", "study") == "study" else f"<br><i>{html.escape(r['standing'])}</i>"
            reading = f"<br><small>reading: {html.escape(r['reading'])}</small>" if r.get("reading") else ""
            body.append(
                f'<tr class="claim" id="claim-{html.escape(r["id"])}" data-verdict="{v}" '
                f'data-evidence="{html.escape(r["evidence"])}"><td><b>{html.escape(r["id"])}</b>{where}</td>'
                f"<td>{html.escape(r['claim'])}{standing}{reading}</td>"
                f"<td>{html.escape(r['evidence'])}</td><td><small>{html.escape(r['criterion'])}</small></td>"
                f"<td><small>{html.escape(stat)}</small></td><td><small>{html.escape(r['chance'])}</small></td>"
                f"<td><small>{html.escape(r['p_or_interval'])}</small></td><td>{margin_text}</td>"
                f"<td><small>{html.escape(robust)}</small></td>"
                f'<td style="color:{verdict_colour(v)};font-weight:bold">{v.upper()}</td>'
                f"<td>{own(r['id'])}{thumb(r.get('figure', ''))}</td></tr>")
    robust, computed = robust_share(ledger)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bearing-rqa: the study's claims</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>The study's claims, each a computed verdict (SPEC §15)</h1>
<p class="data-source">{data_source_words(ledger.get('data_source', '?'))}</p>
<p class="headline">{family_sentence(family)} {robust} of the {computed} computed verdicts are robust to halving and
doubling every tolerance.</p>
<h2>The claims at a glance</h2>{thumb('claims_at_a_glance', 700)}
<p>Every checkable statement of the study's chapters 7 and 8 is one entry: its criterion (tolerances from the
config's <code>claims</code> section, written before the results were seen; docs/claims.md), its statistic in the
criterion's own convention, its margin to the bound (positive: the criterion holds), what chance alone gives (a
permutation or Monte Carlo null, or an exact count) and the verdict. An effect claim is <i>reproduced</i> only if its
criterion holds beyond chance (p &lt; α = {ledger.get('alpha', 0.05):g}; the verdict reads p); holding within chance
is <i>indistinguishable from chance</i>; a claim whose most extreme possible outcome is met by chance with
probability ≥ α is <i>untestable at α</i>. An absence claim (insensitive, constant) is reproduced when it holds
within its bound and no effect is beyond chance. <i>Printed</i> claims check the study's own tables against its
text; a slip of its arithmetic is a <i>printed inconsistency</i>. A claim that reads what the virtual rig was given
is <i>circular</i>. Report pages: <a href="index.html">index</a>, <a href="model.html">model</a>,
<a href="experiment.html">experiment</a>, <a href="sensitivity.html">sensitivity</a>,
<a href="monitoring.html">monitoring</a>, <a href="robustness.html">robustness</a>.</p>
<h2>Counts (the study's claims)</h2>{counts_html(ledger.get('counts', {}))}
{ledger_summary_html(ledger)}
<h2>The model claims across the model family</h2>{family_html(family)}{thumb('claims_model_family', 600)}
{thumb('claims_model_family_morris', 600)}
<h2>The ledger</h2>
<table><tr><th>id</th><th>claim (paraphrased)</th><th>evidence</th><th>criterion</th><th>statistic</th>
<th>chance level</th><th>p / interval</th><th>margin</th><th>robustness</th><th>verdict</th>
<th>evidence (the claim's own data; the study's figure below)</th></tr>
{''.join(body)}</table>
<p><small>config hash {html.escape(str(ledger.get('config_hash', '?')))}; rule <code>claims_page</code>.</small></p>
</body></html>
"""
