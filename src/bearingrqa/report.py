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
from typing import Any

import nbformat
import papermill as pm
from jupyter_client.manager import AsyncKernelManager
from nbconvert import HTMLExporter

from bearingrqa.atomic import write_text

#: messages with which nbclient/jupyter_client report a kernel that never came up
KERNEL_START_FAILURES = ("Kernel died before replying to kernel_info", "Kernel didn't respond")

_log = logging.getLogger(__name__)


def is_kernel_start_failure(err: BaseException) -> bool:
    """True when ``err`` says the kernel died or hung before it replied to ``kernel_info``."""
    return isinstance(err, RuntimeError) and any(msg in str(err) for msg in KERNEL_START_FAILURES)


def _kernel_manager_class(stderr) -> type[AsyncKernelManager]:
    """An AsyncKernelManager whose kernel process writes its stderr to the open file ``stderr``."""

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
    log = log or _log
    if attempts < 1:
        raise ValueError(f"attempts must be >= 1, got {attempts}")
    for attempt in range(1, attempts + 1):
        with tempfile.TemporaryFile(mode="w+", encoding="utf-8", errors="replace") as kernel_stderr:
            try:
                pm.execute_notebook(
                    str(notebook), str(output), parameters=parameters, kernel_name=kernel_name,
                    cwd=str(cwd or os.getcwd()), progress_bar=False, log_output=True,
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
    exporter = HTMLExporter(template_name="lab")
    exporter.exclude_input = True
    exporter.exclude_input_prompt = True
    exporter.exclude_output_prompt = True
    body, _ = exporter.from_notebook_node(nbformat.read(str(executed), as_version=4))
    return write_text(html, body)


VERDICT_COLOURS = {"reproduced": "#1a7f37", "not reproduced": "#cf222e", "indistinguishable from chance": "#9a6700",
                   "not assessed": "#6e7781"}
RIG_WORDS = ("The evidence is the virtual rig: this verdict tests the bearing model through the rig's generated "
             "recordings, not real bearings.")


def claim_box(rec: dict[str, Any]) -> str:
    """One claims-ledger entry (rule claims_ledger) as an HTML verdict box: claim, verdict, statistic, chance level,
    p / interval and criterion (or the reason it is not assessed)."""
    import html

    v = rec["verdict"]
    body = (f"Statistic: {html.escape(str(rec['statistic']))}<br>Chance level: {html.escape(str(rec['chance']))}; "
            f"{html.escape(str(rec['p_or_interval']))}" if v != "not assessed"
            else f"Not assessed: {html.escape(str(rec.get('reason', '')))}")
    rig = f"<br><small>{RIG_WORDS}</small>" if rec.get("evidence") == "virtual rig" else ""
    return (f'<p class="verdict" data-verdict="{v}" data-claim="{html.escape(rec["id"])}" style="border-left:5px '
            f'solid {VERDICT_COLOURS[v]};padding:4px 10px"><b>VERDICT: {v.upper()}</b> — '
            f'<b>{html.escape(rec["id"])}</b> (§{html.escape(str(rec["section"]))}, {html.escape(rec["evidence"])}): '
            f'{html.escape(rec["claim"])}<br>{body}<br><i>Criterion: {html.escape(rec["criterion"])}</i>{rig}</p>')


PAGE_STYLE = ("body{font-family:sans-serif;max-width:95em;margin:2em auto;line-height:1.35}"
              "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 6px;vertical-align:top;"
              "font-size:90%}.data-source{background:#fff8c5;padding:6px 10px}")


def data_source_words(source: str) -> str:
    """The plain statement of where the experimental evidence comes from."""
    if source == "virtual-rig":
        return ("<b>DATA SOURCE: virtual-rig.</b> The experimental data of this run are generated by the virtual test "
                "rig (SPEC §4), not measured. Where a claim's evidence class is <i>virtual rig</i>, its verdict tests "
                "the bearing model through the rig's generated recordings; it says nothing about real bearings.")
    return f"<b>DATA SOURCE: {source}.</b> The experimental claims are judged on the recordings of the manifest."


def counts_html(counts: dict) -> str:
    """The ledger's counts (verdict → {evidence class → n}) as a table, evidence classes as rows."""
    import html

    verdicts = [v for v in VERDICT_COLOURS if v in counts] + (["all"] if "all" in counts else [])
    classes = list(next(iter(counts.values())).keys()) if counts else []
    head = "".join(f"<th>{html.escape(v)}</th>" for v in verdicts)
    rows = "".join(f"<tr><th>{html.escape(c)}</th>" + "".join(f"<td>{counts[v].get(c, 0)}</td>" for v in verdicts)
                   + "</tr>" for c in classes)
    return f"<table class=\"counts\"><tr><th>evidence</th>{head}</tr>{rows}</table>"


def laws_html(laws: dict) -> str:
    """The claims across damping laws in one paragraph."""
    law = ", ".join(f"{k} = {v:g}" for k, v in laws["best_law"].items())
    return (f"<p class=\"laws\">Of the {len(laws['claims'])} model-class claims, between "
            f"{laws['holding_range'][0]} and "
            f"{laws['holding_range'][1]} hold at the {laws['laws']} damping laws of the scan. The best law ({law}) "
            f"gives {laws['best_holding']} holding ({laws['best_reproduced']} beyond chance); chance alone, at the "
            f"best of {laws['laws']} laws, gives {laws['null_best_mean']:.1f} (95 % band "
            f"{laws['null_best_low']:.0f}–{laws['null_best_high']:.0f}), p = {laws['p_best']:.3g}.</p>")


def claims_page_html(ledger: dict, laws: dict, figures: list[Path], page_dir: Path) -> str:
    """The claims page: counts, the damping-law summary, and one table grouped by thesis section."""
    import html
    import os

    from bearingrqa.claims import section_key

    def thumb(prefix: str) -> str:
        hit = next((f for f in figures if prefix and f.name.startswith(prefix) and f.suffix == ".png"), None)
        if hit is None:
            return ""
        rel = html.escape(os.path.relpath(hit, page_dir))
        return f'<a href="{rel}"><img src="{rel}" width="150" alt="{html.escape(hit.stem)}"></a>'

    claims = ledger["claims"]
    sections: dict[str, list] = {}
    for rec in claims.values():
        sections.setdefault(rec["section"], []).append(rec)
    body = []
    for section in sorted(sections, key=section_key):
        body.append(f'<tr><th colspan="9" style="text-align:left;background:#eee">Thesis §{html.escape(section)}'
                    "</th></tr>")
        for r in sections[section]:
            v = r["verdict"]
            stat = r["statistic"] if v != "not assessed" else f"not assessed: {r['reason']}"
            body.append(
                f'<tr class="claim" data-verdict="{v}" data-evidence="{html.escape(r["evidence"])}">'
                f"<td><b>{html.escape(r['id'])}</b></td><td>{html.escape(r['claim'])}</td>"
                f"<td>{html.escape(r['evidence'])}</td><td><small>{html.escape(r['criterion'])}</small></td>"
                f"<td><small>{html.escape(stat)}</small></td><td><small>{html.escape(r['chance'])}</small></td>"
                f"<td><small>{html.escape(r['p_or_interval'])}</small></td>"
                f'<td style="color:{VERDICT_COLOURS[v]};font-weight:bold">{v.upper()}</td>'
                f"<td>{thumb(r.get('figure', ''))}</td></tr>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bearing-rqa: the study's claims</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>The study's claims, each a computed verdict (SPEC §15)</h1>
<p class="data-source">{data_source_words(ledger.get('data_source', '?'))}</p>
<p>Every checkable statement of the study's chapters 7 and 8 is one entry: its criterion (tolerances from the
config's <code>claims</code> section, written before the results were seen; docs/claims.md), its statistic, what chance
alone gives (a permutation or Monte Carlo null, or an exact count) and the verdict. An effect claim is
<i>reproduced</i> only if its criterion holds beyond chance (p &lt; α = {ledger.get('alpha', 0.05):g}); holding
within chance is <i>indistinguishable from chance</i>. An absence claim (insensitive, constant) is reproduced when it
holds within its bound and no effect is beyond chance. <i>Printed</i> claims check the study's own tables against
its text. <a href="index.html">Back to the report</a>.</p>
<h2>Counts</h2>{counts_html(ledger.get('counts', {}))}
<h2>The model claims across damping laws</h2>{laws_html(laws)}{thumb('claims_damping_laws')}
<h2>The ledger</h2>
<table><tr><th>id</th><th>claim (paraphrased)</th><th>evidence</th><th>criterion</th><th>statistic</th>
<th>chance level</th><th>p / interval</th><th>verdict</th><th>figure</th></tr>
{''.join(body)}</table>
<p><small>config hash {html.escape(str(ledger.get('config_hash', '?')))}; rule <code>claims_page</code>.</small></p>
</body></html>
"""
