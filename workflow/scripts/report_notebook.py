"""Rule report_notebook: execute one report notebook with papermill (its `parameters` cell receives the
rule's input paths and config sections), then convert the executed notebook to a standalone HTML page
(code hidden; the executed .ipynb next to it keeps the code)."""

import logging
import os
import tempfile
from pathlib import Path

import nbformat
import papermill as pm
from nbconvert import HTMLExporter

from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "report_notebook")
for handler in logging.getLogger("bearingrqa").handlers:  # the kernel's output goes to the rule's log too
    logging.getLogger("papermill").addHandler(handler)
logging.getLogger("papermill").setLevel(logging.INFO)

parameters = dict(snakemake.params.parameters)
parameters["findings_path"] = str(snakemake.output.findings)
Path(snakemake.output.ipynb).parent.mkdir(parents=True, exist_ok=True)
log.info("executing %s with kernel %s", snakemake.input.notebook, snakemake.params.kernel)
pm.execute_notebook(
    snakemake.input.notebook,
    snakemake.output.ipynb,
    parameters=parameters,
    kernel_name=snakemake.params.kernel,
    cwd=os.getcwd(),  # the workflow's working directory: input paths are relative to it
    progress_bar=False,
    log_output=True,
    execution_timeout=int(snakemake.params.timeout_s),
)
if not Path(snakemake.output.findings).exists():
    raise RuntimeError(f"{snakemake.input.notebook} did not write its findings to {snakemake.output.findings}")

exporter = HTMLExporter(template_name="lab")
exporter.exclude_input = True
exporter.exclude_input_prompt = True
exporter.exclude_output_prompt = True
body, _ = exporter.from_notebook_node(nbformat.read(snakemake.output.ipynb, as_version=4))
out = Path(snakemake.output.html)
fd, tmp = tempfile.mkstemp(dir=out.parent, suffix=".html.part")
with os.fdopen(fd, "w", encoding="utf-8") as fh:
    fh.write(body)
os.chmod(tmp, 0o644)
os.replace(tmp, out)
log.info("wrote %s (%d kB)", out, out.stat().st_size // 1024)
