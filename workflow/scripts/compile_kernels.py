"""Rule compile_kernels: compile the model's or the RQA's numba kernels into numba's cache before the jobs that run
them; the marker file says which stage is ready. The compile case is built from the run's config (snakemake.config),
not from params: the compiled code depends on no config value, so no key should rerun the rule."""

import time

from bearingrqa import __version__
from bearingrqa.atomic import write_text
from bearingrqa.logs import setup_rule_logging

stage = snakemake.wildcards.stage
log = setup_rule_logging(snakemake.log[0], f"compile_kernels.{stage}")
t0 = time.perf_counter()
if stage == "model":
    from bearingrqa.model import compile_kernel

    compile_kernel(snakemake.config["model"], snakemake.config["bearing"])
else:
    from bearingrqa.rqa import RQASettings, compile_kernels

    compile_kernels(RQASettings.from_config(snakemake.config))
log.info("%s kernels compiled or loaded from numba's cache in %.1f s", stage, time.perf_counter() - t0)
write_text(snakemake.output[0], f"{stage} kernels ready in numba's cache (bearingrqa {__version__})\n")
