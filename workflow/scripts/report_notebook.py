"""Rule report_notebook: execute one report notebook with papermill (its `parameters` cell receives the
rule's input paths and config sections), then convert the executed notebook to a standalone HTML page
(code hidden; the executed .ipynb next to it keeps the code)."""

import logging
from pathlib import Path

from bearingrqa.logs import setup_rule_logging
from bearingrqa.report import execute_notebook, export_html

log = setup_rule_logging(snakemake.log[0], "report_notebook")
for handler in logging.getLogger("bearingrqa").handlers:  # the kernel's output goes to the rule's log too
    logging.getLogger("papermill").addHandler(handler)
logging.getLogger("papermill").setLevel(logging.INFO)

parameters = dict(snakemake.params.parameters)
parameters["findings_path"] = str(snakemake.output.findings)
Path(snakemake.output.ipynb).parent.mkdir(parents=True, exist_ok=True)
log.info("executing %s with kernel %s", snakemake.input.notebook, snakemake.params.kernel)
execute_notebook(snakemake.input.notebook, snakemake.output.ipynb, parameters, kernel_name=snakemake.params.kernel,
                 cell_timeout_s=snakemake.params.timeout_s, attempts=snakemake.params.kernel_start_attempts, log=log)
if not Path(snakemake.output.findings).exists():
    raise RuntimeError(f"{snakemake.input.notebook} did not write its findings to {snakemake.output.findings}")
out = export_html(snakemake.output.ipynb, snakemake.output.html)
log.info("wrote %s (%d kB)", out, out.stat().st_size // 1024)
