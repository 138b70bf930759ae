# Numba kernels compiled once before the jobs that run them (issue 30): compile_kernels compiles the model's RK4
# kernel (stage "model") and the RQA kernels (stage "rqa") into numba's cache, one job each, so that the jobs that
# start together load one compiled set instead of each compiling the same one (~8 s for the model, ~6 s for the RQA
# on the reference machine; on a cluster, hundreds of first jobs would each compile). The compiled code depends on
# the arguments' types only, not on any config value, so the rule has no params: no config key reruns it. The jobs
# take the marker as ancient() input: only its existence orders them, and a marker written again reruns nothing
# downstream. Needs: ENV (common.smk). Include before the rules that use KERNELS.

KERNEL_MARKER = "results/kernels/{stage}.txt"
KERNELS = {stage: KERNEL_MARKER.format(stage=stage) for stage in ("model", "rqa")}


rule compile_kernels:
    output:
        KERNEL_MARKER,
    wildcard_constraints:
        stage="|".join(KERNELS),
    threads: 1
    resources:
        mem_mb=600,
        runtime=5,
    benchmark:
        "results/benchmarks/compile_kernels/{stage}.tsv"
    log:
        "logs/kernels/{stage}.log",
    conda:
        ENV
    script:
        "../scripts/compile_kernels.py"
