# Robustness stage (SPEC §13, issue 13): are the study's findings real? After the sensitivity analysis:
#   significance        permutation nulls, noise chance levels, bootstrap intervals and clearance effect sizes of
#                       the Table 7.10 analogues; the study's printed Table 7.10 against its design's chance; the
#                       chance levels of the experiment and sensitivity pages' verdicts
#   model_significance  chance levels of the model page's three verdicts (permutation along the clearance axis)
#   fig_robustness      the null and effect-size figures
# Target: `snakemake -j2 robustness`. Needs ENV (common.smk). Fewer than 3 clearances or 2 bearings: the files
# are written and say "not assessed" and why.

from bearingrqa.claims import claim_params
from bearingrqa.robustness import RobustnessSettings
from bearingrqa.config import ConfigError

ROB_DIR = "results/robustness"
try:  # cross-key checks of the section (the schema checked each key): stop before any job, naming the key
    RobustnessSettings.from_config(config)
except ConfigError as err:
    raise WorkflowError(str(err)) from None
CLAIM_PARAMS = claim_params(config)  # what the claims ledger reads (the model family judges its claims per point)
ROB_CHANCE = {page: f"{ROB_DIR}/chance_{page}.json" for page in ("model", "experiment", "sensitivity")}


rule significance:
    input:
        cube="results/rqa/experiment.nc",
        vertices="results/sensitivity/vertices.nc",
    output:
        nc=f"{ROB_DIR}/sensitivity_significance.nc",
        cells=report("results/tables/robustness_sensitivity_cells.csv", caption="../report/robustness_tables.rst",
                     category="Robustness", subcategory="Chance levels"),
        cells_md="results/tables/robustness_sensitivity_cells.md",
        effect=report("results/tables/robustness_effect_size.csv", caption="../report/robustness_tables.rst",
                      category="Robustness", subcategory="Chance levels"),
        effect_md="results/tables/robustness_effect_size.md",
        study=report("results/tables/robustness_study_table7_10.csv", caption="../report/robustness_tables.rst",
                     category="Robustness", subcategory="Chance levels"),
        study_md="results/tables/robustness_study_table7_10.md",
        study_summary=f"{ROB_DIR}/study_table7_10.json",
        chance_sensitivity=ROB_CHANCE["sensitivity"],
        chance_experiment=ROB_CHANCE["experiment"],
    params:
        sensitivity=config["sensitivity"],
        clearance_classes=config["bearing"]["clearance_classes_um"],
        robustness={k: v for k, v in config["robustness"].items() if k != "model_family"},
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    benchmark:
        "results/benchmarks/significance.tsv"
    log:
        "logs/robustness/significance.log",
    conda:
        ENV
    script:
        "../scripts/robustness_significance.py"


rule model_significance:
    input:
        bifurcation="results/model/bifurcation.nc",
        model_cube="results/rqa/model.nc",
    output:
        chance=ROB_CHANCE["model"],
        table=report("results/tables/robustness_model_verdicts.csv", caption="../report/robustness_tables.rst",
                     category="Robustness", subcategory="Chance levels"),
        md="results/tables/robustness_model_verdicts.md",
    params:  # what RobustnessSettings gives the model's nulls: α, the number of permutations, the seed
        robustness=pick("robustness", "alpha", "model_permutations"),
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/model_significance.tsv"
    log:
        "logs/robustness/model_significance.log",
    conda:
        ENV
    script:
        "../scripts/robustness_model.py"


rule fig_robustness:
    input:
        nc=rules.significance.output.nc,
        study_summary=rules.significance.output.study_summary,
    output:
        null_png=report("results/figures/robustness_sensitivity_null.png", caption="../report/robustness_figures.rst",
                        category="Robustness", subcategory="Chance levels"),
        null_pdf="results/figures/robustness_sensitivity_null.pdf",
        eta_png=report("results/figures/robustness_effect_size.png", caption="../report/robustness_figures.rst",
                       category="Robustness", subcategory="Chance levels"),
        eta_pdf="results/figures/robustness_effect_size.pdf",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/fig_robustness.tsv"
    log:
        "logs/robustness/fig_robustness.log",
    conda:
        ENV
    script:
        "../scripts/robustness_figures.py"


rule robustness:
    input:
        rules.significance.output,
        rules.model_significance.output,
        rules.fig_robustness.output,
        # the specification curve (specification.smk, included after this file: its files by name)
        f"{ROB_DIR}/specifications.csv",
        "results/figures/robustness_specification_curve.png",
