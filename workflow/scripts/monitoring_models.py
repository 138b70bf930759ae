"""Rule monitoring_models: grouped cross-validation (leave one group out) of the clearance models on the feature
table, each beside a dummy, with bootstrap intervals over the groups and permutation importance (SPEC §14)."""

import json

import pandas as pd
from threadpoolctl import threadpool_limits

from bearingrqa.atomic import write_json, write_text
from bearingrqa.cube import provenance_attrs
from bearingrqa.logs import setup_rule_logging
from bearingrqa.monitoring import MonitoringSettings, assess

log = setup_rule_logging(snakemake.log[0], "monitoring_models")
settings = MonitoringSettings.from_config(snakemake.config)
table = pd.read_csv(snakemake.input[0], index_col="id")
log.info("%d recordings, %d groups of %r; tasks %s; feature sets %s", len(table),
         table[settings.group].nunique() if settings.group in table else 0, settings.group,
         ", ".join(t.description for t in settings.tasks()), ", ".join(settings.feature_sets))
with threadpool_limits(snakemake.threads):  # BLAS threads beyond the job's own cost 10× on a shared machine
    result = assess(table, settings, log)
for name in ("scores", "comparisons", "predictions", "importance"):
    write_text(getattr(snakemake.output, name), getattr(result, name).to_csv(index=False, float_format="%.6g"))
summary = {
    "status": result.status, "data_source": snakemake.params.data_source,
    "n_recordings": len(table), "group": settings.group,
    "tasks": {t.name: t.description for t in settings.tasks()},
    "feature_sets": {k: list(v) for k, v in settings.feature_sets.items()},
    "models": {"regression": settings.regression, "classification": settings.classification},
    "bootstrap": settings.bootstrap, "confidence": settings.confidence,
    **provenance_attrs(snakemake.config, data_source=snakemake.params.data_source),
}
write_json(json.loads(json.dumps(summary, default=str)), snakemake.output.summary)
log.info("status: %s", result.status)
