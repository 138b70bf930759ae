"""The registry of the study's claims (SPEC §15): every chapter's claims in one ordered mapping.

Order: model response (M), model RQA (R), experiment (E), synthesis (S); within a letter by number, a claim
before its parts (suffix a, b), then this run's check of the claim and of its parts (suffix r): M7, M7b; S1, S1b,
S1r, S1br.
"""

from __future__ import annotations

import re

from bearingrqa.claims import experiment_claims, model_response, model_rqa, printed, synthesis
from bearingrqa.claims.registry import Claim

CHAPTERS = (model_response.chapter, model_rqa.chapter, experiment_claims.chapter, printed.chapter, synthesis.chapter)
LETTERS = "MRES"


def claim_order(claim_id: str) -> tuple:
    """Sort key of a claim id (module docstring)."""
    letter, number, suffix = re.fullmatch(r"([A-Z])(\d+)([a-z]*)", claim_id).groups()
    return LETTERS.index(letter), int(number), suffix.endswith("r"), len(suffix), suffix


REGISTRY: dict[str, Claim] = dict(sorted(((cid, c) for ch in CHAPTERS for cid, c in ch.claims.items()),
                                         key=lambda kv: claim_order(kv[0])))
MODEL_CLAIMS = tuple(cid for cid, c in REGISTRY.items() if c.scope == "model")
