# The rendered report (SPEC §12): three notebooks executed with papermill (parameters injected from the config
# and the input paths), converted to HTML, and an index linking them with the findings they checked.
#   results/report/{model,experiment,sensitivity}.html (+ the executed .ipynb and a findings JSON each)
#   results/report/index.html
# Target: `snakemake -j2 report` (builds only what the notebooks read).
# Needs: ENV, DATA_SOURCE (common.smk); MODEL_BIF_FIGS, MODEL_ORBIT_FIGS, MODEL_FFT_FIGS (model.smk);
# rules.sensitivity and rules.fig_quantifier_fits (sensitivity.smk); the figure rules of figures.smk;
# rules.monitoring_table, rules.monitoring_models, rules.fig_monitoring (monitoring.smk); the rules, ROB_CHANCE and
# the model family of claims.smk.
# Include after those files.

REPORT_NOTEBOOKS = ["model", "experiment", "sensitivity", "monitoring", "robustness"]
REPORT_PAGES = [*REPORT_NOTEBOOKS, "claims"]  # claims.html: rule claims_page
REPORT_DIR = "results/report"
REPORT_PNG = lambda paths: [str(p) for p in paths if str(p).endswith(".png")]  # plain paths, no report flags


REPORT_INPUTS = {
    "model": {
        "bifurcation": "results/model/bifurcation.nc",
        "model_cube": "results/rqa/model.nc",
        "fig_assumptions": [f"{f}.png" for f in MODEL_ASSUMPTION_FIGS],  # Figs 7.1, 5.2
        "fig_bifurcation": [f"{f}.png" for f in MODEL_BIF_FIGS],
        "fig_orbit": [f"{f}.png" for f in MODEL_ORBIT_FIGS],
        "fig_fft": [f"{f}.png" for f in MODEL_FFT_FIGS],
        "fig_recurrence": REPORT_PNG(rules.fig_model_recurrence.output),
        "fig_quantifiers": REPORT_PNG(rules.fig_model_quantifiers.output),
        "claims": str(rules.claims_model.output.json),  # the verdicts (claims.smk): the model's alone
    },
    "experiment": {
        "cube": "results/rqa/experiment.nc",
        "embedding": "results/tables/embedding.csv",
        "clearance": "results/tables/operating_clearance.csv",
        "table_4_1": str(rules.table_4_1.output.csv),
        "fig_table_4_1": REPORT_PNG(rules.fig_table_4_1_window.output),  # Figs 4.3–4.5
        "fig_temperatures": REPORT_PNG(rules.fig_temperatures.output),
        "fig_series": REPORT_PNG(rules.fig_series.output),
        "fig_recurrence": REPORT_PNG(rules.fig_experiment_recurrence.output),
        "fig_fits": REPORT_PNG(rules.fig_quantifier_fits.output),
        "claims": str(rules.claims_experiment.output.json),  # the verdicts (claims.smk)
    },
    "sensitivity": {
        "cube": "results/rqa/experiment.nc",
        "vertices": str(rules.sensitivity.output.vertices),
        "tables": [str(p) for p in rules.sensitivity.output.csv],
        "comparison": str(rules.sensitivity.output.comparison_csv),
        "fig_fits": REPORT_PNG(rules.fig_quantifier_fits.output),
        "claims": str(rules.claims_experiment.output.json),  # the verdicts (claims.smk)
    },
    "monitoring": {
        "features": str(rules.monitoring_table.output.csv),
        **{name: str(getattr(rules.monitoring_models.output, name))
           for name in ("scores", "comparisons", "predictions", "importance", "summary")},
        "fig_monitoring": REPORT_PNG(rules.fig_monitoring.output),
        "claims": str(rules.claims_experiment.output.json),  # the verdicts (claims.smk)
    },
    "robustness": {  # issue 13: findings against chance (robustness.smk)
        "significance": str(rules.significance.output.nc),
        "cells": str(rules.significance.output.cells),
        "effect": str(rules.significance.output.effect),
        "study": str(rules.significance.output.study),
        "study_summary": str(rules.significance.output.study_summary),
        "chance": [str(p) for p in ROB_CHANCE.values()],
        "model_table": str(rules.model_significance.output.table),
        "fig_null": str(rules.fig_robustness.output.null_png),
        "fig_effect": str(rules.fig_robustness.output.eta_png),
        "specifications": str(rules.specification_curve.output.csv),  # issue 24 (specification.smk)
        "specifications_summary": str(rules.specification_curve.output.summary),
        "fig_specifications": str(rules.fig_specification.output.png),
    },
}


# What each notebook's `parameters` cell receives: its input paths (plain strings) and the config sections.
REPORT_SECTIONS = {k: config[k] for k in ("model", "bearing", "rig", "recurrence", "rqa", "sensitivity", "embedding",
                                          "preprocessing", "monitoring", "robustness")}
# The sections a page reads (`sections.get(...)` in its notebook): a page reruns only when those change (a page
# not listed gets them all).
REPORT_READS = {"model": (), "experiment": ("preprocessing",), "sensitivity": (), "monitoring": ("monitoring",),
                "robustness": ()}
REPORT_PARAMETERS = {
    name: {"inputs": {k: ([str(p) for p in v] if isinstance(v, list) else str(v)) for k, v in paths.items()},
           "data_source_expected": DATA_SOURCE,
           "sections": {k: REPORT_SECTIONS[k] for k in REPORT_READS.get(name, REPORT_SECTIONS)}}
    for name, paths in REPORT_INPUTS.items()
}


rule report_notebook:
    input:
        unpack(lambda w: {"notebook": f"notebooks/{w.notebook}.ipynb", **REPORT_INPUTS[w.notebook]}),
    output:
        html=report(f"{REPORT_DIR}/{{notebook}}.html", caption="../report/notebook.rst", category="Report",
                    labels={"page": "{notebook}"}),
        ipynb=f"{REPORT_DIR}/{{notebook}}.ipynb",
        findings=f"{REPORT_DIR}/{{notebook}}_findings.json",
    wildcard_constraints:
        notebook="|".join(REPORT_NOTEBOOKS),
    params:
        parameters=lambda w: REPORT_PARAMETERS[w.notebook],
        kernel="python3",
        timeout_s=600,  # per cell
        kernel_start_attempts=3,  # kernels racing for ports at -j2 die at start; a fresh one is started
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    benchmark:
        "results/benchmarks/report_notebook/{notebook}.tsv"
    log:
        "logs/report/{notebook}.log",
    conda:
        ENV
    script:
        "../scripts/report_notebook.py"


# Thumbnails of the figures that carry each claim's evidence: every PNG the report pages show.
CLAIM_FIGURES = sorted({p for paths in REPORT_INPUTS.values() for v in paths.values()
                        for p in ([v] if isinstance(v, str) else v) if str(p).endswith(".png")}
                       | {str(rules.model_family.output.png), str(rules.model_family.output.morris_png),
                          str(rules.claims_ledger.output.glance)})


rule claims_page:
    input:
        ledger=rules.claims_ledger.output.json,
        family=rules.model_family.output.json,
        figures=CLAIM_FIGURES,
        evidence=rules.fig_claims_evidence.output[0],
    output:
        report(f"{REPORT_DIR}/claims.html", caption="../report/claims.rst", category="Report",
               labels={"page": "claims"}),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/claims_page.tsv"
    log:
        "logs/report/claims_page.log",
    conda:
        ENV
    script:
        "../scripts/claims_page.py"


rule claims:
    input:
        rules.claims_ledger.output,
        rules.fig_claims_evidence.output,
        rules.model_family.output,
        rules.claims_page.output,


rule report_index:
    input:
        html=expand(f"{REPORT_DIR}/{{page}}.html", page=REPORT_PAGES),
        findings=expand(f"{REPORT_DIR}/{{notebook}}_findings.json", notebook=REPORT_NOTEBOOKS),
        ledger=rules.claims_ledger.output.json,  # every verdict (claims.smk)
        family=rules.model_family.output.json,
        glance=rules.claims_ledger.output.glance,
    output:
        report(f"{REPORT_DIR}/index.html", caption="../report/index.rst", category="Report", labels={"page": "index"}),
    params:
        notebooks=REPORT_NOTEBOOKS,
        pages=REPORT_PAGES,
        data_source=DATA_SOURCE,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/report_index.tsv"
    log:
        "logs/report/index.log",
    conda:
        ENV
    script:
        "../scripts/report_index.py"


rule report:
    input:
        rules.report_index.output,
        expand(f"{REPORT_DIR}/{{page}}.html", page=REPORT_PAGES),
