"""Rule validate: one table of every checked recording."""

import pandas as pd

from bearingrqa.experiment import read_summaries
from bearingrqa.logs import setup_rule_logging

log = setup_rule_logging(snakemake.log[0], "validate")
table = pd.DataFrame(list(read_summaries(snakemake.input).values()))
table.to_csv(snakemake.output[0], index=False)
log.info("%d recordings valid; %d without temperatures", len(table), int((~table["has_temperatures"]).sum()))
