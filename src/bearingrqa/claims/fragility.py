"""Fragile verdicts (issue 28): every computed verdict re-judged with the strict and the lenient reading of each
tolerance its criterion names (config ``claims.strict``, ``claims.lenient``). A verdict that changes under either is
*fragile*; the tolerance value at which it flips is found by bisection between the configured value and the one that
changes it. Each re-judgement draws the claim's own seeded stream again, so only the tolerance differs."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from bearingrqa.claims import criteria as K
from bearingrqa.claims.registry import EVALUATION_ERRORS, Claim, ClaimData
from bearingrqa.claims.settings import ClaimSettings

#: Verdicts a tolerance can move (a circular, not assessed or untestable row has no verdict on its tolerance).
JUDGED = (K.REPRODUCED, K.NOT_REPRODUCED, K.CHANCE, K.INCONSISTENT)
ROBUST, FRAGILE = "robust", "fragile"
BISECTIONS = 8  # halvings of the interval between the configured and the changing value: its 1/256


def judge(claim: Claim, data: ClaimData, settings: ClaimSettings) -> str:
    """The verdict of ``claim`` under ``settings`` ('not assessed' where it cannot be evaluated)."""
    try:
        return claim.evaluate(data, settings).verdict
    except EVALUATION_ERRORS:
        return K.NOT_ASSESSED


def flip_value(claim: Claim, data: ClaimData, settings: ClaimSettings, tolerance: str, changed: float,
               verdict: str) -> float:
    """The tolerance value nearest the configured one at which the verdict is no longer ``verdict``, between the
    configured value and ``changed`` (where it is not)."""
    keep, flip = float(getattr(settings, tolerance)), float(changed)
    for _ in range(BISECTIONS):
        mid = 0.5 * (keep + flip)
        if judge(claim, data, replace(settings, **{tolerance: mid})) == verdict:
            keep = mid
        else:
            flip = mid
    return flip


def tolerance_fragility(claim: Claim, data: ClaimData, settings: ClaimSettings, verdict: str) -> dict[str, Any]:
    """``robustness`` (robust, fragile, or '—' for a verdict no tolerance moves) and ``flips``: per changing
    (tolerance, reading) the configured and the changing value, the verdict there and the value where it flips."""
    if verdict not in JUDGED:
        return {"robustness": "—", "flips": []}
    flips = []
    for tolerance in (t for t in claim.tolerances_used() if t in settings.tolerances()):
        base = float(getattr(settings, tolerance))
        for reading in ("strict", "lenient"):
            value = settings.reading(reading).get(tolerance)
            if value is None or value == base:
                continue
            changed = judge(claim, data, replace(settings, **{tolerance: value}))
            if changed != verdict:
                flips.append({"tolerance": tolerance, "reading": reading, "configured": base, "value": value,
                              "verdict": changed,
                              "flips_at": flip_value(claim, data, settings, tolerance, value, verdict)})
    return {"robustness": FRAGILE if flips else ROBUST, "flips": flips}


def flips_text(flips: list[dict[str, Any]]) -> str:
    """The flips of a fragile verdict in words."""
    return "; ".join(f"{f['tolerance']} {f['configured']:g} → {f['value']:g} ({f['reading']}): {f['verdict']}, "
                     f"flips at {f['flips_at']:.3g}" for f in flips) or "—"
