# The specification curve of the headline sensitivity (issue 24; Simonsohn, Simmons & Nelson 2020): the overall mean
# of the Table 7.10 analogue under every combination of the analysis choices of `robustness.specifications`, each
# against its permutation null, with its bootstrap interval, and the best of them against the max-over-
# specifications null. Only what a choice changes is recomputed:
#   specification_rqa     one RQA of the conditioned windows (results/windows, rule prepare_batch) per RQA choice
#                         that is not the run's own (rate or ε, norm, embedding), in `jobs` jobs each
#   specification_curve   every specification from the windows' values: the run's own RQA from the experiment
#                         cube, the others from their RQA; fit, basis and aggregation are recomputed here
#   fig_specification     the curve with its null band and the choices as a dot matrix
# Target: part of `snakemake -j2 robustness`. Include after robustness.smk (RESOLVED_SEED, pick, WINDOWS_DIR,
# BATCHES, batch_files from common.smk; ROB_DIR from robustness.smk).

import re

from bearingrqa.robustness import SpecificationSettings

try:
    SPEC_GRID = SpecificationSettings.from_config(config)
except ConfigError as err:
    raise WorkflowError(str(err)) from None
SPEC_DIR = f"{ROB_DIR}/specifications"
SPEC_RQA = {s.id: s for s in SPEC_GRID.rqa_specs()}
# the RQA choice equal to the run's own (recurrence section, estimated embedding) reads the experiment cube
SPEC_OWN = [i for i, s in SPEC_RQA.items() if s.is_run(config["recurrence"])]
SPEC_COMPUTED = [i for i in SPEC_RQA if i not in SPEC_OWN]
SPEC_PARTS = SPEC_GRID.parts(list(BATCHES))
SPEC_PART_FILES = {i: [f"{SPEC_DIR}/{i}/part{k}.nc" for k in range(len(SPEC_PARTS))] for i in SPEC_COMPUTED}
SPEC_FIGURE = "results/figures/robustness_specification_curve"


rule specification_rqa:
    input:
        lambda w: batch_files(WINDOWS_DIR, [r for b in SPEC_PARTS[int(w.part)] for r in BATCHES[b]]),
        ancient(KERNELS["rqa"]),
    output:
        f"{SPEC_DIR}/{{rqa_spec}}/part{{part}}.nc",
    wildcard_constraints:
        rqa_spec="|".join(map(re.escape, SPEC_COMPUTED)) or "none",
        part="[0-9]+",
    params:  # the recordings of the part, the RQA of the choice (its recurrence keys only) and its embedding
        windows=lambda w: [str(recording_file(WINDOWS_DIR.format(batch=b), r)) for b in SPEC_PARTS[int(w.part)]
                           for r in BATCHES[b]],
        recurrence=lambda w: SPEC_RQA[w.rqa_spec].recurrence(SPEC_GRID.theiler),
        rqa=config["rqa"],
        embedding=lambda w: SPEC_RQA[w.rqa_spec].embedding_params(SPEC_GRID.study_tau, SPEC_GRID.study_m),
    threads: 1
    resources:
        mem_mb=600,
        runtime=lambda wc, input: 5 + int(input.size_mb / 5),  # ~35 ms a window, as rqa_batch
    benchmark:
        f"results/benchmarks/specification_rqa/{{rqa_spec}}_part{{part}}.tsv"
    log:
        "logs/robustness/specification_rqa/{rqa_spec}_part{part}.log",
    conda:
        ENV
    script:
        "../scripts/specification_rqa.py"


rule specification_curve:
    input:
        cube="results/rqa/experiment.nc",
        parts=[f for files in SPEC_PART_FILES.values() for f in files],
    output:
        csv=report(f"{ROB_DIR}/specifications.csv", caption="../report/robustness_specification.rst",
                   category="Robustness", subcategory="Specification curve"),
        md="results/tables/robustness_specifications.md",
        nc=f"{ROB_DIR}/specifications.nc",
        summary=f"{ROB_DIR}/specifications.json",
    params:  # the grid, where each RQA choice's values are, the fit settings and the draws
        specifications=config["robustness"]["specifications"],
        theiler=config["recurrence"]["theiler"],
        part_files=SPEC_PART_FILES,
        sensitivity=config["sensitivity"],
        clearance_classes=config["bearing"]["clearance_classes_um"],
        robustness=pick("robustness", "alpha", "permutations", "bootstrap"),
        **RESOLVED_SEED,
    threads: 1
    resources:
        mem_mb=lambda wc: 1000 + 100 * len(SPEC_RQA),
        runtime=30,
    benchmark:
        "results/benchmarks/specification_curve.tsv"
    log:
        "logs/robustness/specification_curve.log",
    conda:
        ENV
    script:
        "../scripts/specification_curve.py"


rule fig_specification:
    input:
        csv=rules.specification_curve.output.csv,
        summary=rules.specification_curve.output.summary,
    output:
        png=report(f"{SPEC_FIGURE}.png", caption="../report/robustness_specification.rst", category="Robustness",
                   subcategory="Specification curve"),
        pdf=f"{SPEC_FIGURE}.pdf",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/fig_specification.tsv"
    log:
        "logs/robustness/fig_specification.log",
    conda:
        ENV
    script:
        "../scripts/specification_figure.py"
