# Sensitivity branch (SPEC §11–§12, thesis §7.4.3): quadratic fits of the experiment's window-mean quantifiers
# over RIC, the Table 7.10 analogues (fit (b) middle clearances = headline, fit (a) all clearances; x = mounted
# and operating clearance), the comparison with the study's printed Table 7.10, and Figs 7.39-7.43.
# Targets: `snakemake -j2 sensitivity` (tables + vertices.nc), `snakemake -j2 sensitivity_figures`.
# Needs common.smk (ENV, RECORDINGS). Fewer than 3 clearances: the files are still written and say why skipped.

from bearingrqa.plots import STUDY_FIGURES
from bearingrqa.sensitivity import COMPARISON_STEM, fit_names, table_stems

SENS_N_RIC = int(RECORDINGS["ric_um"].nunique())
SENS_FITS = fit_names(SENS_N_RIC, config["sensitivity"]["middle_fit_clearances"])  # e.g. middle4, all6
SENS_TABLES = [f"results/tables/{stem}" for stem in table_stems(SENS_FITS)]
SENS_FIGURES = dict(STUDY_FIGURES)  # "7.39": "L", "7.40": "ENTR", "7.41": "LAM", "7.42": "TT", "7.43": "RPDE"
SENS_FIG_STEMS = [f"results/figures/fig{n.replace('.', '_')}_quantifier_fits_{q}" for n, q in SENS_FIGURES.items()]


rule sensitivity:
    input:
        cube="results/rqa/experiment.nc",
    output:
        vertices="results/sensitivity/vertices.nc",
        csv=[
            report(f"{t}.csv", caption="../report/sensitivity_table.rst", category="Sensitivity",
                   subcategory="Table 7.10")
            for t in SENS_TABLES
        ],
        md=[f"{t}.md" for t in SENS_TABLES],
        tex=[f"{t}.tex" for t in SENS_TABLES],
        comparison_csv=report(f"results/tables/{COMPARISON_STEM}.csv",
                              caption="../report/sensitivity_comparison.rst", category="Sensitivity",
                              subcategory="Table 7.10"),
        comparison_md=f"results/tables/{COMPARISON_STEM}.md",
    params:
        sensitivity=config["sensitivity"],
        clearance_classes=config["bearing"]["clearance_classes_um"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/sensitivity.tsv"
    log:
        "logs/sensitivity/sensitivity.log",
    conda:
        ENV
    script:
        "../scripts/sensitivity.py"


rule fig_quantifier_fits:
    input:
        vertices="results/sensitivity/vertices.nc",
    output:
        png=[
            report(f"{f}.png", caption="../report/sensitivity_figure.rst", category="Sensitivity",
                   subcategory="Figs 7.39-7.43")
            for f in SENS_FIG_STEMS
        ],
        pdf=[f"{f}.pdf" for f in SENS_FIG_STEMS],
    params:
        figures=SENS_FIGURES,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/fig_quantifier_fits.tsv"
    log:
        "logs/sensitivity/fig_quantifier_fits.log",
    conda:
        ENV
    script:
        "../scripts/fig_quantifier_fits.py"


rule sensitivity_figures:
    input:
        rules.fig_quantifier_fits.output,
