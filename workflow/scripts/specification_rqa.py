"""Rule specification_rqa: the RQA of the conditioned windows of a part of the recordings under one RQA choice of
the specification curve (issue 24): its threshold (rate or ε × σ), norm and embedding; one file per part."""

import time

from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import specification_rqa
from bearingrqa.rqa import RQASettings, settings_attrs

log = setup_rule_logging(snakemake.log[0], "specification_rqa")
cfg = {"recurrence": dict(snakemake.params.recurrence), "rqa": dict(snakemake.params.rqa)}
settings = RQASettings.from_config(cfg)
embedding = dict(snakemake.params.embedding)
t0 = time.perf_counter()
ds = specification_rqa(list(snakemake.params.windows), settings, embedding, snakemake.threads, log)
ds.attrs.update(settings_attrs(settings))
ds.attrs.update({f"embedding_{k}": v for k, v in embedding.items()})
ds.attrs.update(provenance_attrs({**cfg, "embedding": embedding}))
write_cube(ds, snakemake.output[0])
log.info("%s part %s: %d recordings, %d windows in %.1f s", snakemake.wildcards.rqa_spec, snakemake.wildcards.part,
         ds.sizes["recording"], int(ds["n_windows"].sum()), time.perf_counter() - t0)
