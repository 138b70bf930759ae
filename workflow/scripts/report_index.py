"""Rule report_index: results/report/index.html, linking the report pages and listing the claims ledger's verdicts
(rule claims_ledger, the one home of every verdict): the counts per verdict and per evidence class, the claims each
page shows, and the claims across the model family."""

import html
import json
import os
from pathlib import Path

from bearingrqa.atomic import write_text
from bearingrqa.claims import LEDGER_VERDICTS, VERDICT_COLOURS, load_ledger
from bearingrqa.logs import setup_rule_logging
from bearingrqa.report import (
    PAGE_STYLE,
    counts_html,
    data_source_words,
    family_html,
    family_sentence,
    ledger_summary_html,
    robust_share,
)

log = setup_rule_logging(snakemake.log[0], "report_index")
TITLES = {"model": "Model: bifurcation, orbits, RQA against the clearance (Figs 7.2–7.32)",
          "experiment": "Experiment: series, recurrence plots, temperatures, quantifiers (Figs 7.16, 7.33–7.43, "
                        "Tables 4.1, 7.9)",
          "sensitivity": "Sensitivity of the quantifiers to the clearance (Table 7.10)",
          "monitoring": "Clearance monitoring: the clearance of unseen bearings from RQA and classical indicators",
          "robustness": "Robustness: the findings against chance and their uncertainty (issue 13)",
          "claims": "The study's claims: every checkable statement with its criterion, chance level and verdict "
                    "(SPEC §15)"}
out = Path(snakemake.output[0])
pages = {Path(p).stem: Path(p) for p in snakemake.input.html}
findings = {}
for path in snakemake.input.findings:
    doc = json.loads(Path(path).read_text())
    findings[doc["notebook"]] = doc
statement = next((findings[n].get("statement") for n in ("experiment", "sensitivity")
                  if findings.get(n, {}).get("statement")), None)
source = findings.get("experiment", {}).get("data_source", snakemake.params.data_source)
if statement is None:
    statement = data_source_words(str(source))

ledger = load_ledger(snakemake.input.ledger)
family = json.loads(Path(snakemake.input.family).read_text())
claims = ledger["claims"]
rows, counts = [], {k: 0 for k in LEDGER_VERDICTS}
for name in snakemake.params.notebooks:
    for f in findings.get(name, {}).get("findings", []):
        rec = claims.get(f.get("key"))
        if rec is None:
            continue
        counts[rec["verdict"]] += 1
        stat = rec["statistic"] if rec["verdict"] != "not assessed" else rec["reason"]
        rows.append(
            f'<tr class="verdict" data-verdict="{rec["verdict"]}" data-claim="{rec["id"]}">'
            f'<td><a href="{name}.html">{name}</a></td><td><b>{html.escape(rec["id"])}</b> '
            f"{html.escape(rec['claim'])}</td><td>{html.escape(rec['evidence'])}</td>"
            f'<td style="color:{VERDICT_COLOURS[rec["verdict"]]};font-weight:bold">VERDICT: {rec["verdict"].upper()}'
            f' <a href="claims.html#claim-{html.escape(rec["id"])}">(ledger)</a></td>'
            f"<td>{html.escape(rec['chance'])}</td><td>{html.escape(rec['p_or_interval'])}</td>"
            f"<td>{html.escape(stat)}<br><small><i>Criterion: {html.escape(rec['criterion'])}</i></small></td></tr>")
robust = findings.get("robustness", {}).get("summary_lines", [])
robust_html = ("<h2>Are the findings real? (robustness page)</h2><ul>"
               + "".join(f"<li>{html.escape(line)}</li>" for line in robust) + "</ul>") if robust else ""
links = "".join(
    f'<li><a href="{os.path.relpath(pages[n], out.parent)}">{html.escape(TITLES.get(n, n))}</a></li>'
    for n in snakemake.params.pages)
config_hash = next((d.get("config_hash") for d in findings.values() if d.get("config_hash")), "?")
summary = ", ".join(f"{v} {k}" for k, v in counts.items() if v)
total = {v: sum(ledger["counts"].get(v, {}).get(c, 0) for c in ledger["counts"].get(v, {}) if c != "all")
         for v in LEDGER_VERDICTS}
robust, computed = robust_share(ledger)
glance = os.path.relpath(Path(snakemake.input.glance), out.parent)
page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bearing-rqa report</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>bearing-rqa: radial internal clearance and recurrence quantification analysis</h1>
<p class="headline"><b>{family_sentence(family)}</b> {robust} of the {computed} computed verdicts on the study's claims
({100 * robust / max(computed, 1):.0f} %) are robust to halving and doubling every tolerance.</p>
<p class="data-source">{statement}</p>
<h2>Report pages</h2><ul>{links}</ul>
<h2>The study's claims in this run (<a href="claims.html">the claims page</a>)</h2>
<p>{len(claims)} claims of the study's chapters 7 and 8 (SPEC §15), each with its criterion, chance level and
verdict: {", ".join(f"{n} {v}" for v, n in total.items() if n)}. Per verdict and evidence class
(<i>virtual rig</i>: the verdict tests the model's vibration through the rig's generated recordings, not real
bearings; <i>rig input</i>: the claim reads what the rig was given, so its verdict is circular):</p>
<a href="{html.escape(glance)}"><img src="{html.escape(glance)}" width="640" alt="the claims at a glance"></a>
{counts_html(ledger.get("counts", {}))}
{ledger_summary_html(ledger)}
<h3>Across the model family</h3>{family_html(family)}
<h2>The claims the pages show</h2>
<p>{summary}. A claim whose criterion holds is <i>reproduced</i> only if its statistic is beyond what chance alone
gives (one-sided p &lt; α, from permutations of the clearance labels, a noise simulation or an exact count);
otherwise it is <i>indistinguishable from chance</i>. A claim whose criterion fails is <i>not reproduced</i>.</p>
<table><tr><th>page</th><th>claim of the study</th><th>evidence</th><th>verdict</th><th>chance level</th>
<th>p / interval</th><th>statistic</th></tr>
{''.join(rows)}</table>
{robust_html}
<p><small>config hash {html.escape(str(config_hash))}; generated by the rule <code>report</code>.</small></p>
</body></html>
"""
write_text(out, page)
log.info("wrote %s: %s", out, summary)
