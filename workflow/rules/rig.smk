# Virtual test rig (SPEC §4): generated recordings in the input schema, never measurements.
# One job per bearing writes its recordings and truth rows; `rig` gathers the manifest.


rule rig_bearing:
    input:
        ancient(KERNELS["model"]),
    output:
        recordings=rig_outputs_of_bearing(),
        truth=f"{RIG_DIR}/truth/{{bearing}}.csv",
    params:  # what generate_recording reads: the model's physics (transient and step, not the sweep's revolutions)
        rig=config["rig"],
        model={**MODEL_PHYSICS, "integration": {k: config["model"]["integration"][k]
                                                for k in ("transient_s", "max_step_us")}},
        bearing=BEARING_GEOMETRY,
        thermal=config["thermal"],
        seed=config["seed"],
    threads: 1
    resources:
        # the rig generates a recording in memory: measured 0.26 GB + 137 bytes per sample (0.39 GB for
        # 937 500 samples), requested with 50 % margin
        mem_mb=int(400 + 2.1e-4 * config["rig"]["n_samples"]),
        runtime=lambda wc: 5 + int(
            0.1  # 0.045 s per simulated second, x2
            * len(config["rig"]["ric_um"]) * len(config["rig"]["speeds_hz"])
            * config["rig"]["n_samples"] / config["rig"]["fs_hz"] / 60
        ),
    benchmark:
        "results/benchmarks/rig_bearing/{bearing}.tsv"
    log:
        "logs/rig/{bearing}.log",
    conda:
        ENV
    script:
        "../scripts/rig_bearing.py"


rule rig:
    input:
        expand(f"{RIG_DIR}/truth/{{bearing}}.csv", bearing=RIG_BEARINGS),
    output:
        f"{RIG_DIR}/manifest.csv",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/rig.tsv"
    log:
        "logs/rig/manifest.log",
    conda:
        ENV
    script:
        "../scripts/rig_manifest.py"
