"""What the claims stage reads of a config: the tolerances of the ledger's criteria (config section ``claims``,
:class:`ClaimSettings`), the params of the claims rules (:func:`claim_params`) and the damping-law scan's section
``robustness.damping_scan`` (:class:`DampingScanSettings`, whose points the claims are evaluated at). Light on
purpose (numpy and pandas only), so that the workflow can read it while it parses.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.config_keys import config_error


@dataclass(frozen=True)
class ClaimSettings:
    """Tolerances of the criteria (config section ``claims``), α and the number of null draws."""

    near_um: float = 5.0            # "near / about 30 µm": within ± this
    jump_tol_um: float = 2.0        # "at 16 µm": a jump within ± this
    majority: float = 0.5           # "at most speeds / mostly": a share above this
    most: float = 0.8               # "nearly all": a share at least this
    min_rho: float = 0.5            # a trend: mean signed Spearman ρ at least this
    cv_bound: float = 0.05          # "insensitive / constant": coefficient of variation over the levels ≤ this
    constancy_tol: float = 0.05     # "near 1": every level mean within ± this of the value
    closed_ratio: float = 0.05      # closed orbit: Poincaré spread ≤ this × peak-to-peak
    negligible_ratio: float = 0.1   # "negligible beside": RMS ratio ≤ this
    small_ratio: float = 0.2        # "a very small range": median spread ≤ this × the median above
    quiet_ratio: float = 2.0        # "small amplitudes up to 30 µm": the spread above at least this × that below
    fluctuation_ratio: float = 2.0  # "fluctuates": variation at least this × the variation elsewhere
    small_ric_um: float = 12.0      # "small clearance / 0–12 µm": up to this
    slight_rel: float = 0.1         # "differ only slightly": median relative range ≤ this
    smoother_ratio: float = 0.8     # "removes fluctuations": roughness ratio ≤ this
    about_pp: float = 5.0           # "around 80 %": within ± this (percentage points)
    mean_tol_pp: float = 10.0       # "about 73 %" of this run: within ± this (the sensitivity page's tolerance)
    printed_tol_pp: float = 0.005   # printed percentages with two decimals: the rounding
    about_um: float = 0.25          # "~2–3.5 µm": the range widened by this
    permutations: int = 1000        # null draws of each claim
    alpha: float = 0.05
    seed: int = 2309
    normal_um: tuple[float, float] = (22.0, 39.0)
    large_ric_um: float = 33.0      # C3/C4: from the lower end of C3
    strict: tuple[tuple[str, float], ...] = ()   # the tolerances of the strict reading (config claims.strict)
    lenient: tuple[tuple[str, float], ...] = ()  # the tolerances of the lenient reading (config claims.lenient)

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> ClaimSettings:
        """From :func:`bearingrqa.claims.settings.claim_params` (what the claims rules pass)."""
        known = set(cls.__dataclass_fields__) - {"alpha", "seed", "normal_um", "large_ric_um", "strict", "lenient"}
        sec = params["claims"]
        values = {k: (int(v) if k == "permutations" else float(v)) for k, v in sec.items() if k in known}
        readings = {name: tuple(sorted((k, float(v)) for k, v in (sec.get(name) or {}).items()))
                    for name in ("strict", "lenient")}
        return cls(**values, alpha=float(params["alpha"]), seed=int(params["seed"]),
                   normal_um=tuple(float(v) for v in params["normal_um"]), large_ric_um=float(params["large_um"]),
                   **readings)

    def tolerances(self) -> tuple[str, ...]:
        """The tolerances the strict and lenient readings re-judge (the keys of either set)."""
        return tuple(sorted({k for k, _ in (*self.strict, *self.lenient)}))

    def reading(self, name: str) -> dict[str, float]:
        """The tolerances of the ``strict`` or ``lenient`` reading."""
        return dict(getattr(self, name))

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> ClaimSettings:
        return cls.from_params(claim_params(config))

    def rng(self, claim_id: str, *key: int) -> np.random.Generator:
        """A claim's own seeded stream (its draws do not depend on which other claims are evaluated)."""
        tag = [ord(c) for c in claim_id]
        return np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(15_015, *tag, *key)))


def claim_params(config: dict[str, Any], readings: bool = True) -> dict[str, Any]:
    """What the claims ledger reads of a config (section ``claims``, the normal class's range and the lower end of
    C3 in µm, α, the resolved seed): the params of the claims rules, so no other key reruns them. Without
    ``readings`` the strict and lenient tolerances (the ledger's fragility check) are left out: the damping scan,
    which evaluates the claims at each law but judges no fragility, is not rerun when only they change."""
    classes = config["bearing"]["clearance_classes_um"]
    rob = config["robustness"]
    normal = classes[config["sensitivity"]["normal_class"]]
    sec = {k: v for k, v in config["claims"].items() if readings or k not in ("strict", "lenient")}
    return {"claims": sec, "normal_um": [float(v) for v in normal],
            "large_um": float(classes["C3"][0]) if "C3" in classes else 33.0, "alpha": float(rob["alpha"]),
            "seed": int(config["seed"] if rob.get("seed") is None else rob["seed"])}


SCAN_AXES = ("c0_Ns_per_m", "k_ric", "force_y_N", "waviness_scale")


MIN_SCAN_CLEARANCES = 3


@dataclass(frozen=True)
class DampingScanSettings:
    """Config section ``robustness.damping_scan`` resolved against the model config."""

    c0_Ns_per_m: tuple[float, ...]
    k_ric: tuple[float, ...]
    force_y_N: tuple[float, ...]
    waviness_scale: tuple[float, ...]
    speeds_hz: tuple[float, ...]
    ric_um: tuple[float, ...]
    revolutions: int
    permutations: int
    jobs: int
    alpha: float = 0.05

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> DampingScanSettings:
        """Empty ``force_y_N`` / ``waviness_scale`` / ``speeds_hz`` = the model's own value(s); ``revolutions``
        null = ``model.integration.revolutions``. Every damping law of the grid must stay ≥ 0 N·s/m."""
        from bearingrqa.model import damping_coefficient, ric_values_um

        sec = config["robustness"]["damping_scan"]
        model = config["model"]
        axes = {
            "c0_Ns_per_m": tuple(float(v) for v in sec["c0_Ns_per_m"]),
            "k_ric": tuple(float(v) for v in sec["k_ric"]),
            "force_y_N": tuple(float(v) for v in sec["force_y_N"]) or (float(model["force_y_N"]),),
            "waviness_scale": tuple(float(v) for v in sec["waviness_scale"]) or (1.0,),
        }
        for name, values in axes.items():
            if not values:
                raise config_error(f"config key 'robustness.damping_scan.{name}' must list at least one value")
            if len(set(values)) != len(values):
                raise config_error(f"config key 'robustness.damping_scan.{name}' = {list(values)} has duplicates")
        speeds = tuple(float(v) for v in sec["speeds_hz"]) or tuple(float(v) for v in model["sweep"]["speeds_hz"])
        sweep = ric_values_um(model["sweep"])
        n_max = int(sec["ric_points"])
        if n_max < MIN_SCAN_CLEARANCES:
            raise config_error(f"config key 'robustness.damping_scan.ric_points' = {n_max} must be ≥ "
                                f"{MIN_SCAN_CLEARANCES}")
        stride = max(1, math.ceil(sweep.size / n_max))
        rics = tuple(float(r) for r in sec.get("ric_um") or sweep[::stride])
        if len(rics) < MIN_SCAN_CLEARANCES or np.any(np.diff(rics) <= 0) or min(rics) <= 0:
            raise config_error(f"config key 'robustness.damping_scan.ric_um' = {list(rics)} must list ≥ "
                                f"{MIN_SCAN_CLEARANCES} increasing positive clearances (µm)")
        revs = sec.get("revolutions")
        revs = int(model["integration"]["revolutions"] if revs is None else revs)
        for c0, k in itertools.product(axes["c0_Ns_per_m"], axes["k_ric"]):
            law = dict(model["damping"], c0_Ns_per_m=c0, k_ric=k)
            for ric, speed in itertools.product((min(rics), max(rics)), speeds):
                try:
                    damping_coefficient(law, ric, speed)
                except ValueError as err:
                    raise config_error(f"config key 'robustness.damping_scan.k_ric' = {k} with c0 = {c0:g} N·s/m: "
                                        f"{err}") from None
        return cls(**axes, speeds_hz=speeds, ric_um=rics, revolutions=revs,
                   permutations=int(sec["permutations"]), jobs=int(sec["jobs"]),
                   alpha=float(config["robustness"]["alpha"]))

    def grid(self) -> pd.DataFrame:
        """One row per scan point (index ``point``), columns :data:`SCAN_AXES`."""
        rows = list(itertools.product(*(getattr(self, a) for a in SCAN_AXES)))
        return pd.DataFrame(rows, columns=list(SCAN_AXES)).rename_axis("point")

    def part(self, k: int) -> pd.DataFrame:
        """The points of job ``k`` of ``jobs`` (round robin, so every job gets small and large damping)."""
        grid = self.grid()
        return grid.iloc[k::self.jobs]

    def n_parts(self) -> int:
        return min(self.jobs, len(self.grid()))
