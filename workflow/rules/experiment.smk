# Experiment branch (SPEC §4–§10): validate every recording, then per recording: windows + embedding, RQA per
# window; gathered into results/rqa/experiment.nc. The per-recording work runs in batches (common.smk,
# `experiment.batch`): one job per bearing and step on a laptop, one per recording on a cluster (packed into
# SLURM group jobs, group "recording"). A batch's jobs depend only on its own recordings and settings, so
# adding a recording reruns that recording's batch and the gathers only.


rule validate_batch:
    input:
        unpack(batch_recordings),
    output:
        VALIDATED,
    params:
        meta=batch_meta,
        window=config["preprocessing"]["window_samples"],
        window_step=config["preprocessing"]["window_step_samples"],
        analysis_rate_hz=config["experiment"]["analysis_rate_hz"],
        thermal=config["thermal"],
        pitch_diameter_mm=config["bearing"]["pitch_diameter_mm"],
    priority: 10  # all checks are scheduled before any analysis job
    threads: 1
    resources:
        # streamed: measured peak 0.22 GB for 10 and for 60 minutes at 20 kHz (benchmarks/bench_memory.py)
        mem_mb=500,
        runtime=lambda wc, input: 2 + int(input.size_mb / 100),
    group: "recording"
    benchmark:
        "results/benchmarks/validate_batch/{batch}.tsv"
    log:
        "logs/validate/{batch}.log",
    conda:
        ENV
    script:
        "../scripts/validate_batch.py"


rule validate:
    input:
        batch_files(VALIDATED),
    output:
        "results/data/validation.csv",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/validate.tsv"
    log:
        "logs/validate/validation.log",
    conda:
        ENV
    script:
        "../scripts/validation_report.py"


rule prepare_batch:
    input:
        recordings=lambda w: batch_recordings(w)["recordings"],
        validated=VALIDATED,
    output:
        directory(WINDOWS_DIR),
    params:
        recordings=lambda w: BATCHES[w.batch],
        **CONDITIONING,
        embedding=EXPERIMENT_EMBEDDING,
    threads: 1
    resources:
        mem_mb=600,  # streamed: measured peak 0.26–0.29 GB, 10 and 60 minutes at 20 kHz
        runtime=lambda wc, input: 2 + int(input.size_mb / 100),
    group: "recording"
    benchmark:
        "results/benchmarks/prepare_batch/{batch}.tsv"
    log:
        "logs/prepare/{batch}.log",
    conda:
        ENV
    script:
        "../scripts/prepare_batch.py"


rule rqa_batch:
    input:
        WINDOWS_DIR,
        ancient(KERNELS["rqa"]),
    output:
        directory(RQA_DIR),
    params:
        recordings=lambda w: BATCHES[w.batch],
        recurrence=config["recurrence"],
        rqa=config["rqa"],
    threads: 1
    resources:
        mem_mb=600,  # windows read 256 at a time: measured peak 0.24–0.28 GB up to 1875 windows
        runtime=lambda wc, input: 2 + int(input.size_mb / 5),
    group: "recording"
    benchmark:
        "results/benchmarks/rqa_batch/{batch}.tsv"
    log:
        "logs/rqa/{batch}.log",
    conda:
        ENV
    script:
        "../scripts/rqa_batch.py"


rule experiment_cube:
    input:
        rqa=batch_files(RQA_DIR),
        validated=batch_files(VALIDATED),
    output:
        cube="results/rqa/experiment.nc",
        embedding="results/tables/embedding.csv",
        clearance="results/tables/operating_clearance.csv",
    params:
        recordings=list(RECORDINGS.index),
        rqa_files=[str(recording_file(RQA_DIR.format(batch=b), r)) for r, b in RECORDINGS["batch"].items()],
        data_source=DATA_SOURCE,
        embedding_mode=config["embedding"]["mode"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    benchmark:
        "results/benchmarks/experiment_cube.tsv"
    log:
        "logs/rqa/experiment_cube.log",
    conda:
        ENV
    script:
        "../scripts/experiment_cube.py"
