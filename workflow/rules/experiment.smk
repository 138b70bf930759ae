# Experiment branch (SPEC §4–§10): validate every recording, then per recording: windows + embedding,
# RQA per window; gathered into results/rqa/experiment.nc. Per-recording jobs depend only on their own
# recording and settings, so adding a recording runs that recording's jobs and the gathers only.


rule validate_recording:
    input:
        unpack(validation_inputs),
    output:
        "results/data/validated/{rec}.json",
    params:
        meta=recording_meta,
        window=config["preprocessing"]["window_samples"],
        window_step=config["preprocessing"]["window_step_samples"],
        analysis_rate_hz=config["experiment"]["analysis_rate_hz"],
        thermal=config["thermal"],
    priority: 10  # all checks are scheduled before any analysis job
    threads: 1
    resources:
        # streamed: measured peak 0.22 GB for 10 and for 60 minutes at 20 kHz (benchmarks/bench_memory.py)
        mem_mb=500,
        runtime=lambda wc, input: 2 + int(input.size_mb / 100),
    group: "recording"
    benchmark:
        "results/benchmarks/validate_recording/{rec}.tsv"
    log:
        "logs/validate/{rec}.log",
    conda:
        ENV
    script:
        "../scripts/validate_recording.py"


rule validate:
    input:
        expand("results/data/validated/{rec}.json", rec=RECORDINGS.index),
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


rule prepare_recording:
    input:
        recording=recording_path,
        validated="results/data/validated/{rec}.json",
    output:
        "results/windows/{rec}.nc",
    params:
        preprocessing=config["preprocessing"],
        embedding=config["embedding"],
        analysis_rate_hz=config["experiment"]["analysis_rate_hz"],
    threads: 1
    resources:
        mem_mb=600,  # streamed: measured peak 0.26–0.29 GB, 10 and 60 minutes at 20 kHz
        runtime=lambda wc, input: 2 + int(input.size_mb / 100),
    group: "recording"
    benchmark:
        "results/benchmarks/prepare_recording/{rec}.tsv"
    log:
        "logs/prepare/{rec}.log",
    conda:
        ENV
    script:
        "../scripts/prepare_recording.py"


rule rqa_recording:
    input:
        "results/windows/{rec}.nc",
    output:
        "results/rqa/recordings/{rec}.nc",
    params:
        recurrence=config["recurrence"],
        rqa=config["rqa"],
    threads: 1
    resources:
        mem_mb=600,  # windows read 256 at a time: measured peak 0.24–0.28 GB up to 1875 windows
        runtime=lambda wc, input: 2 + int(input.size_mb / 5),
    group: "recording"
    benchmark:
        "results/benchmarks/rqa_recording/{rec}.tsv"
    log:
        "logs/rqa/{rec}.log",
    conda:
        ENV
    script:
        "../scripts/rqa_recording.py"


rule experiment_cube:
    input:
        rqa=expand("results/rqa/recordings/{rec}.nc", rec=RECORDINGS.index),
        validated=expand("results/data/validated/{rec}.json", rec=RECORDINGS.index),
    output:
        cube="results/rqa/experiment.nc",
        embedding="results/tables/embedding.csv",
        clearance="results/tables/operating_clearance.csv",
    params:
        data_source=DATA_SOURCE,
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
