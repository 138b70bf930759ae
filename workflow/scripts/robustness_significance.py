"""Rule significance: chance levels, p-values, bootstrap intervals and effect sizes of the sensitivity tables, the
study's printed Table 7.10 against its design's chance, and the chance levels of the experiment and sensitivity
pages' verdicts (SPEC §13, issue 13)."""

import json
import time
from pathlib import Path

import numpy as np

from bearingrqa.atomic import write_text
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import (
    RobustnessSettings,
    experiment_chance,
    largest_effects,
    sensitivity_chance,
    sensitivity_significance,
    study_test,
    write_significance_tables,
)
from bearingrqa.sensitivity import SensitivitySettings, study_table_7_10

log = setup_rule_logging(snakemake.log[0], "significance")
settings = SensitivitySettings.from_sections(snakemake.params.sensitivity, snakemake.params.clearance_classes)
robustness = RobustnessSettings.from_config({"robustness": snakemake.params.robustness, "seed": snakemake.params.seed})
cube = read_cube(snakemake.input.cube)
vertices = read_cube(snakemake.input.vertices)

t0 = time.perf_counter()
ds = sensitivity_significance(cube, settings, robustness)
log.info("significance of %d bearings x %d clearances x %d speeds in %.1f s (B = %d, bootstrap %d, noise %d): %s",
         cube.sizes["bearing"], cube.sizes["ric"], cube.sizes["speed"], time.perf_counter() - t0,
         robustness.permutations, robustness.bootstrap, robustness.noise_draws, ds.attrs["status"])
if ds.attrs["status"] == "ok":  # the observed tables are the sensitivity stage's, recomputed here
    sens = vertices["sensitivity_pct"].transpose("fit", "basis", "quantifier", "speed").values
    obs = ds["observed_pct"].values[:, :, :-1, :-1]
    if not np.allclose(obs, sens, equal_nan=True):
        raise RuntimeError("the observed sensitivities differ from results/sensitivity/vertices.nc")
ds.attrs.update(provenance_attrs(snakemake.config, data_source=cube.attrs.get("data_source")))
write_cube(ds, snakemake.output.nc)

t0 = time.perf_counter()
study_df, study_summary = study_test(settings, robustness)
log.info("study's Table 7.10: %.1f %% against chance %.1f %% (null band %.1f-%.1f %%), p = %.2g (Monte Carlo), "
         "%.2g (independent cells), %.2g (identical quantifiers); %d of %d cells significant after BH (%.1f s)",
         study_summary["overall_pct"], study_summary["chance_pct"], study_summary["null_low_pct"],
         study_summary["null_high_pct"], study_summary["p_monte_carlo"], study_summary["p_independent_cells"],
         study_summary["p_identical_quantifiers"], study_summary["cells_significant_bh"], study_summary["n_cells"],
         time.perf_counter() - t0)
write_significance_tables(ds, study_df, study_summary, Path(snakemake.output.cells).parent)
write_text(snakemake.output.study_summary, json.dumps(study_summary, indent=1, default=float))

study_mean = float(study_table_7_10()["mean"].mean())
pages = {"sensitivity": sensitivity_chance(ds, study_mean), "experiment": experiment_chance(cube)}
for name, entries in pages.items():
    doc = {"page": name, "alpha": robustness.alpha, "status": ds.attrs["status"],
           "config_hash": ds.attrs["config_hash"], "entries": entries}
    write_text(getattr(snakemake.output, f"chance_{name}"), json.dumps(doc, indent=1, default=float))
if ds.attrs["status"] == "ok":
    head = ds.sel(fit=ds.attrs["headline_fit"], basis="mounted", quantifier_row="mean", column="mean")
    log.info("headline %.1f %%: null mean %.1f %% (band %.1f-%.1f %%), p = %.3g, noise chance %.1f %%, "
             "bootstrap 95 %% %.1f-%.1f %%", *(float(head[v]) for v in (
                 "observed_pct", "null_mean_pct", "null_low_pct", "null_high_pct", "p_permutation",
                 "noise_chance_pct", "ci_low_pct", "ci_high_pct")))
    log.info("largest clearance effects (η², p): %s", largest_effects(ds))
