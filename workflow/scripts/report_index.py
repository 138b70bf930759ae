"""Rule report_index: results/report/index.html, linking the report pages and listing, from their findings files and
the chance levels of the robustness stage, which of the study's findings this run reproduces, which it does not,
which are indistinguishable from chance and which it could not assess."""

import html
import json
import os
from pathlib import Path

from bearingrqa.analysis import load_chance, verdict_record
from bearingrqa.atomic import write_text
from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "report_index")
TITLES = {"model": "Model: bifurcation, orbits, RQA against the clearance (Figs 7.2–7.32)",
          "experiment": "Experiment: series, recurrence plots, temperatures, quantifiers (Figs 7.16, 7.33–7.43, "
                        "Tables 4.1, 7.9)",
          "sensitivity": "Sensitivity of the quantifiers to the clearance (Table 7.10)",
          "monitoring": "Clearance monitoring: the clearance of unseen bearings from RQA and classical indicators",
          "robustness": "Robustness: the findings against chance, uncertainty and the damping law (issue 13)"}
COLOURS = {"reproduced": "#1a7f37", "not reproduced": "#cf222e", "indistinguishable from chance": "#9a6700",
           "not assessed": "#6e7781"}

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
    statement = f"<b>DATA SOURCE: {html.escape(str(source))}.</b>"

# Every verdict read against its chance level (robustness stage, issue 13): pages that read their chance file
# already give the three-way verdict; the others' are read here with the same rule (verdict_record).
chance = {doc["page"]: doc for doc in (json.loads(Path(p).read_text()) for p in snakemake.input.chance)}
rows, counts = [], {k: 0 for k in COLOURS}
for name in snakemake.params.notebooks:
    for f in findings.get(name, {}).get("findings", []):
        page_verdict = f["verdict"]  # as the page shows it
        if "chance_level" not in f:  # a page that does not read its chance file: joined here
            f = {**f, **verdict_record(name, f["finding"], f["verdict"], f["evidence"], f["criterion"],
                                       chance.get(name, load_chance(None)), f.get("key"))}
        counts[f["verdict"]] += 1
        note = (f"<br><small>the page, before the chance level: {page_verdict}</small>"
                if page_verdict != f["verdict"] else "")
        rows.append(
            f'<tr class="verdict" data-verdict="{f["verdict"]}" data-page-verdict="{page_verdict}">'
            f'<td><a href="{name}.html">{name}</a></td>'
            f"<td>{html.escape(f['finding'])}</td>"
            f'<td style="color:{COLOURS[f["verdict"]]};font-weight:bold">VERDICT: {f["verdict"].upper()}{note}</td>'
            f"<td>{html.escape(f['chance_level'])}</td><td>{html.escape(f['p_or_interval'])}</td>"
            f"<td>{html.escape(f['evidence'])}<br><small><i>Criterion: {html.escape(f['criterion'])}</i></small>"
            "</td></tr>")
robust = findings.get("robustness", {}).get("summary_lines", [])
robust_html = ("<h2>Are the findings real? (robustness page)</h2><ul>"
               + "".join(f"<li>{html.escape(line)}</li>" for line in robust) + "</ul>") if robust else ""
links = "".join(
    f'<li><a href="{os.path.relpath(pages[n], out.parent)}">{html.escape(TITLES.get(n, n))}</a></li>'
    for n in snakemake.params.notebooks)
config_hash = next((d.get("config_hash") for d in findings.values() if d.get("config_hash")), "?")
summary = ", ".join(f"{v} {k}" for k, v in counts.items())
page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bearing-rqa report</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 8px;vertical-align:top}}
.data-source{{background:#fff8c5;padding:6px 10px}}</style></head><body>
<h1>bearing-rqa: radial internal clearance and recurrence quantification analysis</h1>
<p class="data-source">{statement}</p>
<h2>Report pages</h2><ul>{links}</ul>
<h2>The study's findings in this run</h2>
<p>{summary}. Each verdict is computed by its page from the numbers it read, under the criterion given, and read
against chance: a finding whose criterion holds is <i>reproduced</i> only if its statistic is beyond its chance level
(one-sided p &lt; α, the chance level from permutations of the clearance labels or a noise simulation, robustness
page); otherwise it is <i>indistinguishable from chance</i>. A finding whose criterion fails is
<i>not reproduced</i>.</p>
<table><tr><th>page</th><th>finding of the study</th><th>verdict</th><th>chance level</th><th>p / interval</th>
<th>evidence</th></tr>
{''.join(rows)}</table>
{robust_html}
<p><small>config hash {html.escape(str(config_hash))}; generated by the rule <code>report</code>.</small></p>
</body></html>
"""
write_text(out, page)
log.info("wrote %s: %s", out, summary)
