# Clearance monitoring (SPEC §14, issue 14; thesis §8 proposes RQA for it): can the clearance of an unseen bearing
# be told from its vibration by RQA, by classical indicators, by both?
#   results/monitoring/features/{batch}.nc   per-window features of a batch's recordings (RQA + classical, raw and
#                                            conditioned), from the same windows the RQA uses
#   results/monitoring/features.{csv,nc}     one row per recording: window mean and std of every feature, beside
#                                            the manifest's columns and the thermal summary
#   results/monitoring/{scores,comparisons,predictions,importance}.csv, summary.json   grouped CV of the models
#   results/figures/monitoring_*.png         predicted vs true, confusion matrices, importance, amplitude
# Target: `snakemake -j2 monitoring`. Needs common.smk (ENV, DATA_SOURCE, RECORDINGS, BATCHES, VALIDATED,
# WINDOWS_DIR, RQA_DIR). Fewer than two groups or target values: the tables are written and say why.

from bearingrqa.monitoring import IndicatorSettings, MonitoringSettings

MonitoringSettings.from_config(config)  # a key naming an unknown class or set stops the run before any job
for _signal in ("raw", "cond"):
    IndicatorSettings.from_config(config, _signal)  # envelope bands below the Nyquist frequency

MON_DIR = "results/monitoring"
MON_FIG = "results/figures/monitoring"
MON_FIGURES = ["predicted_vs_true", "confusion", "importance", "amplitude"]
# the keys the features depend on (a change of a model key reruns only the models)
MON_FEATURE_KEYS = ["welch_segment_samples", "band_halfwidth", "harmonics", "envelope_band_raw_hz",
                    "envelope_band_conditioned_hz", "envelope_filter_order"]


rule monitoring_features:
    input:
        recordings=lambda w: [RECORDINGS.loc[r, "path"] for r in BATCHES[w.batch]],
        validated=VALIDATED,
        windows=WINDOWS_DIR,
        rqa=RQA_DIR,
    output:
        f"{MON_DIR}/features/{{batch}}.nc",
    params:
        recordings=lambda w: BATCHES[w.batch],
        monitoring={k: config["monitoring"][k] for k in MON_FEATURE_KEYS},
        preprocessing=config["preprocessing"],
        analysis_rate_hz=config["experiment"]["analysis_rate_hz"],
        bearing=config["bearing"],
    threads: 1
    resources:
        mem_mb=800,  # a recording's raw windows in memory: 8 bytes per analysis-rate sample (45 MB an hour)
        runtime=lambda wc, input: 2 + int(input.size_mb / 50),
    group: "recording"
    benchmark:
        "results/benchmarks/monitoring_features/{batch}.tsv"
    log:
        "logs/monitoring/features_{batch}.log",
    conda:
        ENV
    script:
        "../scripts/monitoring_features.py"


rule monitoring_table:
    input:
        expand(f"{MON_DIR}/features/{{batch}}.nc", batch=BATCHES),
    output:
        csv=report(f"{MON_DIR}/features.csv", caption="../report/monitoring_features.rst", category="Monitoring"),
        nc=f"{MON_DIR}/features.nc",
    params:
        data_source=DATA_SOURCE,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        "results/benchmarks/monitoring_table.tsv"
    log:
        "logs/monitoring/table.log",
    conda:
        ENV
    script:
        "../scripts/monitoring_table.py"


rule monitoring_models:
    input:
        f"{MON_DIR}/features.csv",
    output:
        scores=report(f"{MON_DIR}/scores.csv", caption="../report/monitoring_tables.rst", category="Monitoring"),
        comparisons=report(f"{MON_DIR}/comparisons.csv", caption="../report/monitoring_tables.rst",
                           category="Monitoring"),
        predictions=f"{MON_DIR}/predictions.csv",
        importance=f"{MON_DIR}/importance.csv",
        summary=f"{MON_DIR}/summary.json",
    params:
        monitoring=config["monitoring"],
        clearance_classes=config["bearing"]["clearance_classes_um"],
        seed=config["seed"],
        data_source=DATA_SOURCE,
    threads: 1  # n_jobs=1 throughout
    resources:
        mem_mb=1500,
        runtime=15,
    benchmark:
        "results/benchmarks/monitoring_models.tsv"
    log:
        "logs/monitoring/models.log",
    conda:
        ENV
    script:
        "../scripts/monitoring_models.py"


rule fig_monitoring:
    input:
        features=f"{MON_DIR}/features.csv",
        scores=f"{MON_DIR}/scores.csv",
        predictions=f"{MON_DIR}/predictions.csv",
        importance=f"{MON_DIR}/importance.csv",
        summary=f"{MON_DIR}/summary.json",
    output:
        png=[report(f"{MON_FIG}_{f}.png", caption="../report/monitoring_figure.rst", category="Monitoring")
             for f in MON_FIGURES],  # PNG only: no thesis figure (a PDF each would double the job's time)
    params:
        figures=MON_FIGURES,
        monitoring=config["monitoring"],
        clearance_classes=config["bearing"]["clearance_classes_um"],  # MonitoringSettings reads these two too
        seed=config["seed"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/fig_monitoring.tsv"
    log:
        "logs/monitoring/figures.log",
    conda:
        ENV
    script:
        "../scripts/monitoring_figures.py"


rule monitoring:
    input:
        rules.monitoring_table.output,
        rules.monitoring_models.output,
        rules.fig_monitoring.output,
