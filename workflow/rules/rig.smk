# Virtual test rig (SPEC §4): generated recordings in the input schema, never measurements.
# One job per bearing writes its recordings and truth rows; `rig` gathers the manifest.


rule rig_bearing:
    output:
        recordings=rig_outputs_of_bearing(),
        truth=f"{RIG_DIR}/truth/{{bearing}}.csv",
    params:
        rig=config["rig"],
        model=config["model"],
        seed=config["seed"],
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
    log:
        "logs/rig/manifest.log",
    conda:
        ENV
    script:
        "../scripts/rig_manifest.py"
