# bearing-rqa: raw data -> model sweep, RQA cubes, sensitivity tables and the rendered report.
# Default target: `rule all`. Single targets: see README ("Targets").
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.logging import logger
from snakemake.script import PythonScript

from bearingrqa.config import ConfigError, validate_config
from bearingrqa.runlock import guard_runs
from bearingrqa.warmjobs import install as install_warm_jobs


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"

# On a cluster these run on the submitting host, not as SLURM jobs: the rig's manifest and the two cubes only
# gather small per-bearing or per-speed files (seconds, <0.3 GB), and each SLURM job costs a queue wait and status
# checks (docs/cluster.md). Without an executor every job runs locally anyway.
localrules: rig, experiment_cube, model_cube


try:
    validate_config(config, Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.json")
except ConfigError as err:
    raise WorkflowError(str(err)) from None

# One real run at a time in this folder; a run killed with kill -9 is resumed by the plain command (its stale lock
# is cleared): src/bearingrqa/runlock.py. Dry runs, --lint, --list and job invocations are not guarded.
guard_runs(workflow, logger)
# Rule scripts start warm: forked from one interpreter that has imported numpy ... matplotlib and the library once,
# not each job anew (~1-3 s of CPU a job; src/bearingrqa/warmjobs). BEARINGRQA_WARM_JOBS=0 starts each cold.
install_warm_jobs(PythonScript, logger)


include: "workflow/rules/common.smk"
include: "workflow/rules/kernels.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/rig.smk"
include: "workflow/rules/experiment.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/specification.smk"
include: "workflow/rules/monitoring.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        rules.tables.input,
        rules.bifurcation.input,
        rules.orbits.input,
        rules.experiment_cube.output,
        rules.model_cube.output,
        rules.sensitivity.output,
        rules.sensitivity_figures.input,
        rules.robustness.input,
        rules.monitoring.input,
        rules.validate.output,
        rules.figures.input,
        rules.table_4_1.output,
        rules.report.input,
