"""The three-way verdict of a finding against chance: the vocabulary and the rule.

The verdict rule (:func:`verdict_of`): an *effect* claim (something happens) is ``reproduced`` when its criterion
holds and its statistic is beyond chance (one-sided p < α), ``indistinguishable from chance`` when it holds but
chance alone meets it as often (p ≥ α), ``not reproduced`` when it fails. An *absence* claim (nothing happens, e.g.
insensitivity) is ``reproduced`` when its statistic is within the bound and not beyond chance (p ≥ α), ``not
reproduced`` when the effect is beyond chance or beyond the bound, and ``indistinguishable from chance`` when the
null itself exceeds the bound (the data cannot show an absence). A claim without a null (constancy, printed
numbers, deterministic one-window curves) is ``reproduced`` or ``not reproduced`` by its tolerance alone.
p-values: ``(1 + #{null at least as extreme}) / (B + 1)``.
"""

from __future__ import annotations

import numpy as np

REPRODUCED, NOT_REPRODUCED, CHANCE, NOT_ASSESSED = (
    "reproduced", "not reproduced", "indistinguishable from chance", "not assessed")


VERDICTS = (REPRODUCED, NOT_REPRODUCED, CHANCE, NOT_ASSESSED)


def verdict_of(met: bool | None, p_value: float, alpha: float, absence: bool = False,
               null_exceeds: bool = False) -> str:
    """The ledger's verdict rule (module docstring). ``null_exceeds``: for an absence claim, the null's mean is
    beyond the bound (chance alone fails the bound)."""
    if met is None:
        return NOT_ASSESSED
    has_p = p_value is not None and np.isfinite(p_value)
    if absence:
        if not has_p:
            return REPRODUCED if met else NOT_REPRODUCED
        if p_value < alpha:
            return NOT_REPRODUCED
        return REPRODUCED if met else (CHANCE if null_exceeds else NOT_REPRODUCED)
    if not met:
        return NOT_REPRODUCED
    return REPRODUCED if not has_p or p_value < alpha else CHANCE


def three_way_verdict(verdict: str, p_value: float | None, alpha: float) -> str:
    """A page's criterion verdict read against chance by the claims ledger's rule
    (:func:`verdict_of`): a reproduced finding whose statistic is within chance (p ≥ α)
    becomes 'indistinguishable from chance'; 'not reproduced' and 'not assessed' stay; without a p it stays."""
    if verdict != "reproduced":
        return verdict
    return verdict_of(True, np.nan if p_value is None else float(p_value), alpha)
