"""Rule damping_scan_part: one job's share of the damping-law scan (issue 13): a model sweep over RIC at the scan's
speeds per grid point, scored by the model verdicts' statistics with their permutation chance levels and by every
model-class claim of the claims ledger (issue 22)."""

import numba

from bearingrqa.claims import ClaimSettings, DampingScanSettings, scan
from bearingrqa.cube import provenance_attrs, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import RobustnessSettings

log = setup_rule_logging(snakemake.log[0], "damping_scan_part")
numba.set_num_threads(snakemake.threads)
cfg = dict(snakemake.params.items())  # the model branch's keys, robustness.damping_scan and α, the seed
settings = DampingScanSettings.from_config(cfg)
part = int(snakemake.wildcards.part)
points = settings.part(part)
log.info("part %d of %d: %d points, RIC %s µm, speeds %s Hz", part, settings.n_parts(), len(points),
         " ".join(f"{r:g}" for r in settings.ric_um), " ".join(f"{s:g}" for s in settings.speeds_hz))
robustness = RobustnessSettings(seed=int(cfg["seed"]))  # only its seeded streams


def progress(idx, point, seconds):
    log.info("point %d (%s) done in %.1f s", idx, ", ".join(f"{k} {v:g}" for k, v in point.items()), seconds)


claim_settings = ClaimSettings.from_params(cfg["claims"])  # the ledger's model claims at every point (issue 22)
ds = scan(cfg, points, settings, lambda point: robustness.rng("scan", point), progress, claim_settings)
ds.attrs.update(provenance_attrs(cfg, data_source="model"))
write_cube(ds, snakemake.output[0])
log.info("wrote %s", snakemake.output[0])
