"""Rule model_family_part: one job's share of the model family (issue 29): per design point a model sweep over the
family's clearances at its speeds, through the model's preprocessing and RQA, turned into the ledger's model evidence
(rule model_family judges it, so a tolerance of the claims reruns no simulation)."""

import numba

from bearingrqa.claims import ModelFamilySettings, simulate_points
from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import RobustnessSettings

log = setup_rule_logging(snakemake.log[0], "model_family_part")
numba.set_num_threads(snakemake.threads)
cfg = dict(snakemake.params.items())  # the model branch's keys, robustness.model_family and α, the seed
settings = ModelFamilySettings.from_config(cfg)
part = int(snakemake.wildcards.part)
points = settings.part(part)
log.info("part %d of %d: %d points, RIC %s µm, speeds %s Hz", part, settings.n_parts(), len(points),
         " ".join(f"{r:g}" for r in settings.ric_um), " ".join(f"{s:g}" for s in settings.speeds_hz))
robustness = RobustnessSettings(seed=int(cfg["seed"]))  # only its seeded streams


def progress(idx, point, seconds):
    values = ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}" for k, v in point.items())
    log.info("point %d (%s) done in %.1f s", idx, values, seconds)


draws = int(cfg["claims_permutations"])  # the null draws of the evidence: claims.permutations
ds = simulate_points(cfg, points, settings, draws, lambda point: robustness.rng("family", point), progress)
ds.attrs.update(provenance_attrs(cfg, data_source="model"))
write_cube(ds, snakemake.output[0])
log.info("wrote %s", snakemake.output[0])
