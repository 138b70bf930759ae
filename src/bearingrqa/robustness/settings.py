"""Config section ``robustness`` (numbers of draws, α, the study's design) and the seeded streams of the
robustness stage. Light on purpose (numpy only), so that the workflow can read it while it parses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bearingrqa.config_keys import config_error, require
from bearingrqa.sensitivity import MIN_CLEARANCES

SPAWN_KEY = 13_013


STREAMS = {"permutation": 1, "noise": 2, "bootstrap": 3, "effect_size": 4, "study": 5, "model": 6, "family": 7}


@dataclass(frozen=True)
class RobustnessSettings:
    """Config section ``robustness`` (numbers of draws, α, the study's design); seed from ``robustness.seed``
    or, if null, the top-level ``seed``."""

    seed: int = 2309
    alpha: float = 0.05
    permutations: int = 1000
    noise_draws: int = 2000
    bootstrap: int = 1000
    model_permutations: int = 1000
    study_bearings: int = 10
    study_ric_um: tuple[float, ...] = (8.0, 16.0, 25.0, 32.0, 40.0, 48.0)
    study_mounted_sd_um: float = 1.0
    study_draws: int = 2000

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> RobustnessSettings:
        sec = config["robustness"]
        design = sec["study_design"]
        seed = config["seed"] if sec.get("seed") is None else sec["seed"]
        ric = tuple(float(r) for r in design["ric_um"])
        if len(ric) < MIN_CLEARANCES or np.any(np.diff(ric) <= 0):
            raise config_error(f"config key 'robustness.study_design.ric_um' = {list(ric)} must list ≥ 3 "
                                "increasing clearances (µm)")
        return cls(
            seed=int(seed),
            alpha=require(sec, "alpha", float, 1e-6, 0.5),
            permutations=require(sec, "permutations", int, 1, 1_000_000),
            noise_draws=require(sec, "noise_draws", int, 1, 1_000_000),
            bootstrap=require(sec, "bootstrap", int, 1, 1_000_000),
            model_permutations=require(sec, "model_permutations", int, 1, 1_000_000),
            study_bearings=require(design, "bearings", int, 1, 1000, "robustness.study_design"),
            study_ric_um=ric,
            study_mounted_sd_um=require(design, "mounted_ric_sd_um", float, 0.0, 100.0, "robustness.study_design"),
            study_draws=require(design, "draws", int, 1, 1_000_000, "robustness.study_design"),
        )

    def rng(self, stream: str, *key: int) -> np.random.Generator:
        """The seeded generator of one stream (permutation, noise, bootstrap, effect_size, study, model, family),
        optionally sub-keyed (e.g. the model family's point index: a point's draws do not depend on the job split)."""
        return np.random.default_rng(np.random.SeedSequence(
            self.seed, spawn_key=(SPAWN_KEY, STREAMS[stream], *(int(k) for k in key))))
