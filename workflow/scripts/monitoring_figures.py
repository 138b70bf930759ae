"""Rule fig_monitoring: the clearance-monitoring figures (SPEC §14): predicted against true clearance, confusion
matrices of the nominal level, the permutation-importance ranking and raw against conditioned RMS."""

import json

import pandas as pd

from bearingrqa.logs import setup_rule_logging
from bearingrqa.monitoring import POOLED, MonitoringSettings
from bearingrqa.plots import (
    amplitude_figure,
    confusion_figure,
    importance_figure,
    predicted_vs_true_figure,
    save_figure,
)

log = setup_rule_logging(snakemake.log[0], "fig_monitoring")
settings = MonitoringSettings.from_config(snakemake.config)
features = pd.read_csv(snakemake.input.features, index_col="id")
scores = pd.read_csv(snakemake.input.scores)
predictions = pd.read_csv(snakemake.input.predictions)
importance = pd.read_csv(snakemake.input.importance)
status = json.loads(open(snakemake.input.summary).read())["status"]
sets = list(settings.feature_sets)


def reason(task):
    rows = scores[(scores["task"] == task) & (scores["scope"] == POOLED) & (scores["status"] != "ok")]
    return str(rows["reason"].iloc[0]) if len(rows) else status


target = settings.target or settings.classes or ""
unit = "µm" if target.endswith("_um") else "units of the target"
figures = {
    "predicted_vs_true": lambda: predicted_vs_true_figure(predictions, scores, sets, target=target, unit=unit,
                                                          reason=reason("regression")),
    "confusion": lambda: confusion_figure(predictions, scores, sets, reason=reason("level")),
    "importance": lambda: importance_figure(importance, reason=status if status != "ok" else ""),
    "amplitude": lambda: amplitude_figure(features, target, unit=unit),
}
for k, name in enumerate(snakemake.params.figures):
    save_figure(figures[name](), [snakemake.output.png[k]])
    log.info("%s: %s", name, snakemake.output.png[k])
