"""Rule fig_claims_evidence: one figure per claim of the ledger, drawn from the claim's own data
(results/figures/claims_evidence/{id}.png): every slice it judges with its per-slice criterion, and the statistic the
verdict reads against its bound with the null's band (issue 28)."""

from pathlib import Path

from bearingrqa.claims import load_ledger
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import claim_evidence_figure, save_figure

log = setup_rule_logging(snakemake.log[0], "fig_claims_evidence")
out = Path(snakemake.output[0])
out.mkdir(parents=True, exist_ok=True)
claims = load_ledger(snakemake.input.ledger)["claims"]
for cid, rec in claims.items():
    save_figure(claim_evidence_figure(rec), [out / f"{cid}.png"])
log.info("wrote %d evidence figures to %s", len(claims), out)
