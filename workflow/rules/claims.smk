# The claims ledger (SPEC §15, issue 22): every checkable statement of the study's chapters 7 and 8, one entry each,
# with its criterion, chance level and verdict (bearingrqa.claims; docs/claims.md).
#   claims_model         the model's claims on the model's outputs alone (results/claims/scope_model.*, and the
#                        model evidence it read); the model page shows them
#   claims_experiment    the experiment's and the printed claims (results/claims/scope_experiment.*); the
#                        experiment, sensitivity and monitoring pages show them
#   claims_ledger        both merged with the claims that need both branches or the scan:
#                        results/claims/claims.{csv,md,json}
#   claims_damping_laws  the model-class claims at every damping law of the scan, with the max-over-laws null
#   fig_claims_evidence  one figure per claim from its own data (results/figures/claims_evidence/{id}.png)
#   claims_page          results/report/claims.html (one table by thesis section, thumbnails of the evidence)
# Target: `snakemake -j2 claims`. Needs: ENV, DATA_SOURCE (common.smk); MODEL_SPEEDS (model.smk); the rules and
# ROB_CHANCE, CLAIM_PARAMS of robustness.smk; rules.monitoring_table, rules.monitoring_models (monitoring.smk).
# Include after those files and before report.smk.

CLAIMS_DIR = "results/claims"


CLAIM_SCOPE_INPUTS = {
    "model": {"sims": expand("results/model/simulation_{speed}Hz.nc", speed=MODEL_SPEEDS),
              "model_cube": "results/rqa/model.nc"},
    "experiment": {"cube": "results/rqa/experiment.nc", "vertices": "results/sensitivity/vertices.nc",
                   "significance": str(rules.significance.output.nc),
                   "chance": [ROB_CHANCE["experiment"], ROB_CHANCE["sensitivity"]],
                   "features": str(rules.monitoring_table.output.csv),
                   "comparisons": str(rules.monitoring_models.output.comparisons)},
}


rule claims_model:
    input:
        **CLAIM_SCOPE_INPUTS["model"],
    output:
        csv=f"{CLAIMS_DIR}/scope_model.csv",
        md=f"{CLAIMS_DIR}/scope_model.md",
        json=f"{CLAIMS_DIR}/scope_model.json",
        evidence=f"{CLAIMS_DIR}/model_evidence.nc",
    params:  # no data source: the model's claims do not depend on where the experiment's data come from
        scope="model",
        claims=CLAIM_PARAMS,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    benchmark:
        "results/benchmarks/claims_model.tsv"
    log:
        "logs/claims/claims_model.log",
    conda:
        ENV
    script:
        "../scripts/claims_scope.py"


rule claims_experiment:
    input:
        **CLAIM_SCOPE_INPUTS["experiment"],
    output:
        csv=f"{CLAIMS_DIR}/scope_experiment.csv",
        md=f"{CLAIMS_DIR}/scope_experiment.md",
        json=f"{CLAIMS_DIR}/scope_experiment.json",
    params:
        scope="experiment",
        claims=CLAIM_PARAMS,
        data_source=DATA_SOURCE,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    benchmark:
        "results/benchmarks/claims_experiment.tsv"
    log:
        "logs/claims/claims_experiment.log",
    conda:
        ENV
    script:
        "../scripts/claims_scope.py"


rule claims_ledger:
    input:
        scopes=[rules.claims_model.output.json, rules.claims_experiment.output.json],
        evidence=rules.claims_model.output.evidence,
        cube="results/rqa/experiment.nc",
        features=rules.monitoring_table.output.csv,
        scan=rules.damping_scan.output.nc,
    output:
        csv=report(f"{CLAIMS_DIR}/claims.csv", caption="../report/claims.rst", category="Claims"),
        md=f"{CLAIMS_DIR}/claims.md",
        json=f"{CLAIMS_DIR}/claims.json",
        glance=report("results/figures/claims_at_a_glance.png", caption="../report/claims.rst", category="Claims"),
        glance_pdf="results/figures/claims_at_a_glance.pdf",
    params:
        claims=CLAIM_PARAMS,
        data_source=DATA_SOURCE,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    benchmark:
        "results/benchmarks/claims_ledger.tsv"
    log:
        "logs/claims/claims_ledger.log",
    conda:
        ENV
    script:
        "../scripts/claims_ledger.py"


rule fig_claims_evidence:
    input:
        ledger=rules.claims_ledger.output.json,
    output:
        directory("results/figures/claims_evidence"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/fig_claims_evidence.tsv"
    log:
        "logs/claims/fig_claims_evidence.log",
    conda:
        ENV
    script:
        "../scripts/claims_evidence.py"


rule claims_damping_laws:
    input:
        scan=rules.damping_scan.output.nc,
    output:
        csv=report(f"{CLAIMS_DIR}/damping_laws.csv", caption="../report/claims.rst", category="Claims"),
        md=f"{CLAIMS_DIR}/damping_laws.md",
        json=f"{CLAIMS_DIR}/damping_laws.json",
        png=report("results/figures/claims_damping_laws.png", caption="../report/claims.rst", category="Claims"),
        pdf="results/figures/claims_damping_laws.pdf",
    params:
        damping=pick("model", "damping")["damping"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        "results/benchmarks/claims_damping_laws.tsv"
    log:
        "logs/claims/claims_damping_laws.log",
    conda:
        ENV
    script:
        "../scripts/claims_laws.py"
