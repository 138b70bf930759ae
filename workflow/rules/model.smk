# Model branch of the DAG (SPEC §2–§3, thesis §7.2): clearance sweeps per speed, bifurcation
# diagrams (Figs 7.2–7.6) and orbit / phase / FFT figures (Figs 7.7–7.14).
# Targets: `snakemake -j2 bifurcation`, `snakemake -j2 orbits`.

MODEL_SPEEDS = [speed_label(s) for s in config["model"]["sweep"]["speeds_hz"]]
MODEL_ORBIT_RICS = [f"{r:g}" for r in config["model"]["orbits"]["ric_um"]]
MODEL_BIF_FIGS = [f"results/figures/fig7_{2 + k:02d}_bifurcation_{s}Hz" for k, s in enumerate(MODEL_SPEEDS)]
MODEL_ORBIT_FIGS = [f"results/figures/fig7_{7 + k:02d}_orbit_{r}um" for k, r in enumerate(MODEL_ORBIT_RICS)]
MODEL_FFT_FIGS = [f"results/figures/fig7_{11 + k:02d}_fft_{r}um" for k, r in enumerate(MODEL_ORBIT_RICS)]


rule simulate:
    input:
        ancient(KERNELS["model"]),
    output:
        "results/model/simulation_{speed}Hz.nc",
    wildcard_constraints:
        speed="[0-9]+(\.[0-9]+)?",
    params:  # the physics and the sweep's clearances (the speed is the wildcard)
        model={**MODEL_PHYSICS, "sweep": {k: v for k, v in config["model"]["sweep"].items() if k != "speeds_hz"}},
        bearing=BEARING_GEOMETRY,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=lambda wc: 5 + int(
            0.15  # 0.05 s per simulated second, x3
            * (round((config["model"]["sweep"]["ric_stop_um"] - config["model"]["sweep"]["ric_start_um"])
                     / config["model"]["sweep"]["ric_step_um"]) + 1)
            * (config["model"]["integration"]["transient_s"]
               + config["model"]["integration"]["revolutions"] / float(wc.speed)) / 60
        ),
    benchmark:
        "results/benchmarks/simulate/{speed}Hz.tsv"
    log:
        "logs/model/simulate_{speed}Hz.log",
    conda:
        ENV
    script:
        "../scripts/simulate.py"


rule model_bifurcation:
    input:
        sims=expand("results/model/simulation_{speed}Hz.nc", speed=MODEL_SPEEDS),
    output:
        cube="results/model/bifurcation.nc",
        png=report([f"{f}.png" for f in MODEL_BIF_FIGS], caption="../report/fig7_02_06.rst", category="Model",
                   subcategory="Bifurcation diagrams"),
        pdf=[f"{f}.pdf" for f in MODEL_BIF_FIGS],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/model_bifurcation.tsv"
    log:
        "logs/model/bifurcation.log",
    conda:
        ENV
    script:
        "../scripts/bifurcation.py"


rule model_orbits:
    input:
        ancient(KERNELS["model"]),
    output:
        orbit_png=report([f"{f}.png" for f in MODEL_ORBIT_FIGS], caption="../report/fig7_07_14.rst", category="Model",
                         subcategory="Orbits and spectra"),
        orbit_pdf=[f"{f}.pdf" for f in MODEL_ORBIT_FIGS],
        fft_png=report([f"{f}.png" for f in MODEL_FFT_FIGS], caption="../report/fig7_07_14.rst", category="Model",
                       subcategory="Orbits and spectra"),
        fft_pdf=[f"{f}.pdf" for f in MODEL_FFT_FIGS],
    params:  # the physics and the orbit cases
        model={**MODEL_PHYSICS, "orbits": config["model"]["orbits"]},
        bearing=BEARING_GEOMETRY,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/model_orbits.tsv"
    log:
        "logs/model/orbits.log",
    conda:
        ENV
    script:
        "../scripts/orbits.py"


rule bifurcation:
    input:
        rules.model_bifurcation.output,


rule orbits:
    input:
        rules.model_orbits.output,


# Model series through the experiment's preprocessing and RQA (SPEC §6–§10) -> results/rqa/model.nc.
rule model_windows:
    input:
        "results/model/simulation_{speed}Hz.nc",
    output:
        "results/model/windows_{speed}Hz.nc",
    params:
        **CONDITIONING,
        embedding=MODEL_EMBEDDING,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        "results/benchmarks/model_windows/{speed}Hz.tsv"
    log:
        "logs/model/windows_{speed}Hz.log",
    conda:
        ENV
    script:
        "../scripts/model_windows.py"


rule model_rqa:
    input:
        "results/model/windows_{speed}Hz.nc",
        ancient(KERNELS["rqa"]),
    output:
        "results/model/rqa_{speed}Hz.nc",
    params:
        recurrence=config["recurrence"],
        rqa=config["rqa"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=lambda wc, input: 5 + int(input.size_mb / 5),
    benchmark:
        "results/benchmarks/model_rqa/{speed}Hz.tsv"
    log:
        "logs/model/rqa_{speed}Hz.log",
    conda:
        ENV
    script:
        "../scripts/model_rqa.py"


rule model_cube:
    input:
        expand("results/model/rqa_{speed}Hz.nc", speed=MODEL_SPEEDS),
    output:
        "results/rqa/model.nc",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/model_cube.tsv"
    log:
        "logs/model/model_cube.log",
    conda:
        ENV
    script:
        "../scripts/model_cube.py"


# Fig 7.1 (the damping law as used, over RIC and speed) and Fig 5.2 (both rings' waviness profiles): the model's
# assumptions drawn from its parameters (issue 22).
MODEL_ASSUMPTION_FIGS = ["results/figures/fig7_01_damping", "results/figures/fig5_02_waviness"]


rule fig_model_assumptions:
    output:
        png=report([f"{f}.png" for f in MODEL_ASSUMPTION_FIGS], caption="../report/fig7_01.rst", category="Model",
                   subcategory="Assumptions"),
        pdf=[f"{f}.pdf" for f in MODEL_ASSUMPTION_FIGS],
    params:
        damping=config["model"]["damping"],
        waviness=config["model"]["waviness"],
        sweep=config["model"]["sweep"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        "results/benchmarks/fig_model_assumptions.tsv"
    log:
        "logs/figures/fig_model_assumptions.log",
    conda:
        ENV
    script:
        "../scripts/fig_model_assumptions.py"
