# The claims ledger (SPEC §15, issue 22): every checkable statement of the study's chapters 7 and 8, one entry each,
# with its criterion, chance level and verdict (bearingrqa.claims; docs/claims.md).
#   claims_model         the model's claims on the model's outputs alone (results/claims/scope_model.*, and the
#                        model evidence it read); the model page shows them
#   claims_experiment    the experiment's and the printed claims (results/claims/scope_experiment.*); the
#                        experiment, sensitivity and monitoring pages show them
#   claims_ledger        both merged with the claims that need both branches or the model family:
#                        results/claims/claims.{csv,md,json}
#   model_family_part    the model family (issue 29): `robustness.model_family.jobs` jobs, each a share of the
#                        Morris design's points simulated into the ledger's model evidence; model_family gathers
#                        them and judges every point's model claims: the design table, the best point against the
#                        max-over-design null, the Morris indices and figures (results/claims/model_family.*). A
#                        tolerance of the claims reruns model_family only, no simulation
#   calibrated_ledger    target `calibrated`: the full sweep at the family's best point where it is beyond the
#                        max-over-design null, its model claims beside the default's (results/claims/calibrated.*)
#   fig_claims_evidence  one figure per claim from its own data (results/figures/claims_evidence/{id}.png)
#   claims_page          results/report/claims.html (one table by thesis section, thumbnails of the evidence)
# Target: `snakemake -j2 claims`. Needs: ENV, DATA_SOURCE (common.smk); MODEL_SPEEDS (model.smk); the rules and
# ROB_DIR, ROB_CHANCE, CLAIM_PARAMS of robustness.smk; rules.monitoring_table, rules.monitoring_models (monitoring.smk).
# Include after those files and before report.smk.

from bearingrqa.claims import ModelFamilySettings

CLAIMS_DIR = "results/claims"
try:
    FAMILY = ModelFamilySettings.from_config(config)
except ConfigError as err:
    raise WorkflowError(str(err)) from None
FAMILY_PARTS = list(range(FAMILY.n_parts()))
# seconds of one family point: ~0.11 s per (RIC, speed) case at the minimal revolutions, x3 margin
FAMILY_POINT_S = 0.33 * len(FAMILY.ric_um) * len(FAMILY.speeds_hz) * max(1.0, FAMILY.revolutions / 20)


rule model_family_part:
    input:
        ancient(KERNELS["model"]),
        ancient(KERNELS["rqa"]),
    output:
        f"{CLAIMS_DIR}/model_family/part{{part}}.nc",
    wildcard_constraints:
        part="[0-9]+",
    params:  # everything a point's sweep reads (the main model branch's keys): a change reruns the family
        model={k: v for k, v in config["model"].items() if k != "orbits"},
        bearing=BEARING_GEOMETRY,
        **CONDITIONING,
        embedding=MODEL_EMBEDDING,
        recurrence=config["recurrence"],
        rqa=config["rqa"],
        robustness=pick("robustness", "model_family", "alpha", "seed"),
        claims_permutations=config["claims"]["permutations"],  # the evidence's null draws; no tolerance reruns it
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=lambda wc: 5 + int(FAMILY_POINT_S * FAMILY.part_size(int(wc.part)) / 60),
    benchmark:
        "results/benchmarks/model_family/part{part}.tsv"
    log:
        "logs/claims/model_family_part{part}.log",
    conda:
        ENV
    script:
        "../scripts/model_family_part.py"


rule model_family:
    input:
        expand(f"{CLAIMS_DIR}/model_family/part{{part}}.nc", part=FAMILY_PARTS),
    output:
        nc=f"{CLAIMS_DIR}/model_family.nc",
        csv=report(f"{CLAIMS_DIR}/model_family.csv", caption="../report/claims.rst", category="Claims"),
        md=f"{CLAIMS_DIR}/model_family.md",
        json=f"{CLAIMS_DIR}/model_family.json",
        morris=f"{CLAIMS_DIR}/model_family_morris.csv",
        morris_md=f"{CLAIMS_DIR}/model_family_morris.md",
        png=report("results/figures/claims_model_family.png", caption="../report/claims.rst", category="Claims"),
        pdf="results/figures/claims_model_family.pdf",
        morris_png=report("results/figures/claims_model_family_morris.png", caption="../report/claims.rst",
                          category="Claims"),
        morris_pdf="results/figures/claims_model_family_morris.pdf",
    params:  # the design and the claims' tolerances (without the strict and lenient readings)
        model=pick("model", "damping", "mass_kg", "force_y_N", "sweep"),  # the family's speeds: [] = the sweep's
        robustness=pick("robustness", "model_family", "alpha", "seed"),
        claims=claim_params(config, readings=False),
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=lambda wc: 1000 + 10 * FAMILY.size(),  # 1.75 GB measured at 214 points
        runtime=10,
    benchmark:
        "results/benchmarks/model_family.tsv"
    log:
        "logs/claims/model_family.log",
    conda:
        ENV
    script:
        "../scripts/model_family.py"


CLAIM_SCOPE_INPUTS = {
    "model": {"sims": expand("results/model/simulation_{speed}Hz.nc", speed=MODEL_SPEEDS),
              "model_cube": "results/rqa/model.nc"},
    "experiment": {"cube": "results/rqa/experiment.nc", "vertices": "results/sensitivity/vertices.nc",
                   "significance": str(rules.significance.output.nc),
                   "chance": [ROB_CHANCE["experiment"], ROB_CHANCE["sensitivity"]],
                   "features": str(rules.monitoring_table.output.csv),
                   "comparisons": str(rules.monitoring_models.output.comparisons)},
}


rule calibrated_ledger:
    input:
        family=rules.model_family.output.json,
        default=f"{CLAIMS_DIR}/scope_model.json",
    output:
        json=f"{CLAIMS_DIR}/calibrated.json",
        csv=f"{CLAIMS_DIR}/calibrated.csv",
        md=f"{CLAIMS_DIR}/calibrated.md",
    params:  # the family's and the main sweep's keys: the calibrated model is the full sweep at the best point
        model={k: v for k, v in config["model"].items() if k != "orbits"},
        bearing=BEARING_GEOMETRY,
        **CONDITIONING,
        embedding=MODEL_EMBEDDING,
        recurrence=config["recurrence"],
        rqa=config["rqa"],
        robustness=pick("robustness", "model_family", "alpha", "seed"),
        claims=CLAIM_PARAMS,
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    benchmark:
        "results/benchmarks/calibrated.tsv"
    log:
        "logs/claims/calibrated.log",
    conda:
        ENV
    script:
        "../scripts/claims_calibrated.py"


rule calibrated:  # `snakemake -j2 calibrated`: the model at the family's best point, where it is beyond chance
    input:
        rules.calibrated_ledger.output,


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
        family=rules.model_family.output.nc,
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
