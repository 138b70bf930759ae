"""Rule claims_page: results/report/claims.html, the claims ledger as one table grouped by thesis section (claim,
evidence class, criterion, statistic, chance level, p or interval, verdict, a thumbnail of the figure that carries
the evidence), the counts per verdict and evidence class, and the claims across the model family."""

import json
from pathlib import Path

from bearingrqa.atomic import write_text
from bearingrqa.claims import load_ledger
from bearingrqa.logs import setup_rule_logging
from bearingrqa.report import claims_page_html

log = setup_rule_logging(snakemake.log[0], "claims_page")
ledger = load_ledger(snakemake.input.ledger)
family = json.loads(Path(snakemake.input.family).read_text())
out = Path(snakemake.output[0])
page = claims_page_html(ledger, family, [Path(p) for p in snakemake.input.figures], out.parent,
                        Path(snakemake.input.evidence))
write_text(out, page)
log.info("wrote %s: %d claims", out, len(ledger["claims"]))
