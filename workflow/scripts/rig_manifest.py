"""Rule rig: gather the per-bearing truth rows into the manifest (paths relative to the manifest)."""

import pandas as pd

from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "rig")
manifest = pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True)
manifest["path"] = "recordings/" + manifest["path"]
manifest.to_csv(snakemake.output[0], index=False)
log.info("manifest of %d generated recordings (data_source = virtual-rig)", len(manifest))
