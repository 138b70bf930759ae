"""What the claims stage reads of a config: the tolerances of the ledger's criteria (config section ``claims``,
:class:`ClaimSettings`), the params of the claims rules (:func:`claim_params`) and the model family's section
``robustness.model_family`` (:class:`ModelFamilySettings`, whose points the claims are evaluated at). Light on
purpose (numpy and pandas only), so that the workflow can read it while it parses.
"""

from __future__ import annotations

import itertools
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
    ``readings`` the strict and lenient tolerances (the ledger's fragility check) are left out: the model family,
    which evaluates the claims at each point but judges no fragility, is not rerun when only they change."""
    classes = config["bearing"]["clearance_classes_um"]
    rob = config["robustness"]
    normal = classes[config["sensitivity"]["normal_class"]]
    sec = {k: v for k, v in config["claims"].items() if readings or k not in ("strict", "lenient")}
    return {"claims": sec, "normal_um": [float(v) for v in normal],
            "large_um": float(classes["C3"][0]) if "C3" in classes else 33.0, "alpha": float(rob["alpha"]),
            "seed": int(config["seed"] if rob.get("seed") is None else rob["seed"])}


#: The continuous inputs of the model family (issue 29, SPEC §17), each varied over the range of
#: ``robustness.model_family.inputs`` (docs/model.md gives every range with its reason).
FAMILY_INPUTS = ("c0_Ns_per_m", "k_ric", "k_f", "mass_kg", "force_y_N", "waviness_scale", "unbalance_scale",
                 "stiffness_scale")
FAMILY_INPUT_UNITS = {"c0_Ns_per_m": "N s/m", "k_ric": "1", "k_f": "1", "mass_kg": "kg", "force_y_N": "N",
                      "waviness_scale": "1", "unbalance_scale": "1", "stiffness_scale": "1"}
#: The structural readings: where SPEC departs from the printed equations, each a set of fixed values. ``spec`` is
#: SPEC §2 as configured; ``printed_waviness`` Eqs 5.7–5.8 at the fixed ψ₀; ``constant_damping`` a damping
#: constant in RIC (k_ric = 0, so k_ric leaves that reading's design); ``row2_equal`` both rows at one clearance.
#: The printed contact exponent γ − 1 = 1/2 (Eqs 5.5–5.6) is not a reading: with the printed K the bearing is
#: rigid (its static deflection under F_y is 7·10⁻¹⁹ m), which no fixed step can integrate (docs/model.md).
FAMILY_READINGS = {
    "spec": {},
    "printed_waviness": {"waviness_angle": "printed"},
    "constant_damping": {"k_ric": 0.0},
    "row2_equal": {"row2_clearance_ratio": 1.0},
}
MIN_FAMILY_CLEARANCES = 3


@dataclass(frozen=True)
class ModelFamilySettings:
    """Config section ``robustness.model_family`` resolved against the model config."""

    readings: tuple[tuple[str, int], ...]        # (reading, Morris trajectories r; 0: its default point only)
    inputs: tuple[tuple[str, float, float], ...]  # (input, low, high)
    defaults: tuple[tuple[str, float], ...]       # each input's value in the model config
    levels: int
    speeds_hz: tuple[float, ...]
    ric_um: tuple[float, ...]
    revolutions: int
    jobs: int
    seed: int
    alpha: float = 0.05

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> ModelFamilySettings:
        """Empty ``speeds_hz`` = the model sweep's speeds. Every range must hold the model's own value and keep the
        damping ≥ 0 at every clearance and speed of the family."""
        from bearingrqa.model import damping_coefficient

        key = "robustness.model_family"
        sec = config["robustness"]["model_family"]
        model = config["model"]
        readings = tuple((str(k), int(v)) for k, v in sec["readings"].items())
        unknown = sorted({k for k, _ in readings} - set(FAMILY_READINGS))
        if unknown or not readings:
            raise config_error(f"config key '{key}.readings' names {unknown or 'nothing'}; known: "
                                f"{', '.join(FAMILY_READINGS)}")
        defaults = family_defaults(model)
        inputs = []
        for name in FAMILY_INPUTS:
            low, high = (float(v) for v in sec["inputs"][name])
            if not low < high:
                raise config_error(f"config key '{key}.inputs.{name}' = {[low, high]} must be [low, high], low < high")
            inputs.append((name, low, high))
        speeds = tuple(float(v) for v in sec["speeds_hz"]) or tuple(float(v) for v in model["sweep"]["speeds_hz"])
        rics = tuple(float(r) for r in sec["ric_um"])
        if len(rics) < MIN_FAMILY_CLEARANCES or np.any(np.diff(rics) <= 0) or min(rics) <= 0:
            raise config_error(f"config key '{key}.ric_um' = {list(rics)} must list ≥ {MIN_FAMILY_CLEARANCES} "
                                "increasing positive clearances (µm)")
        box = {n: (lo, hi) for n, lo, hi in inputs}
        for c0, k_ric, k_f in itertools.product(box["c0_Ns_per_m"], box["k_ric"], box["k_f"]):
            law = dict(model["damping"], c0_Ns_per_m=c0, k_ric=k_ric, k_f=k_f)
            for ric, speed in itertools.product((min(rics), max(rics)), speeds):
                try:
                    damping_coefficient(law, ric, speed)
                except ValueError as err:
                    raise config_error(f"config key '{key}.inputs': the corner c0 = {c0:g}, k_ric = {k_ric:g}, "
                                        f"k_f = {k_f:g}: {err}") from None
        seed = config["robustness"].get("seed")
        return cls(readings=readings, inputs=tuple(inputs), defaults=tuple(defaults.items()),
                   levels=int(sec["levels"]), speeds_hz=speeds, ric_um=rics, revolutions=int(sec["revolutions"]),
                   jobs=int(sec["jobs"]), seed=int(config["seed"] if seed is None else seed),
                   alpha=float(config["robustness"]["alpha"]))

    def design(self) -> pd.DataFrame:
        """Every point (index ``point``): its reading, Morris trajectory (−1: the reading's default point, first in
        each reading) and the values of :data:`FAMILY_INPUTS`. A reading's fixed values replace its inputs; the
        others follow SALib's Morris sample (``levels`` grid levels, r trajectories, seeded per reading)."""
        from SALib.sample import morris

        rows = []
        defaults = dict(self.defaults)
        for k, (reading, r) in enumerate(self.readings):
            fixed = {n: v for n, v in FAMILY_READINGS[reading].items() if n in FAMILY_INPUTS}
            base = {**defaults, **fixed}
            rows.append({"reading": reading, "trajectory": -1, **base})
            free = self.free_inputs(reading)
            if r <= 0:
                continue
            problem = self.problem(reading)
            x = morris.sample(problem, N=r, num_levels=self.levels, seed=self.seed + 29 * (k + 1))
            for i, row in enumerate(x):
                rows.append({"reading": reading, "trajectory": i // (len(free) + 1), **base,
                             **dict(zip(free, (float(v) for v in row), strict=True))})
        return pd.DataFrame(rows).rename_axis("point")

    def free_inputs(self, reading: str) -> list[str]:
        """The inputs a reading varies (those it does not fix)."""
        return [n for n in FAMILY_INPUTS if n not in FAMILY_READINGS[reading]]

    def problem(self, reading: str) -> dict[str, Any]:
        """SALib's problem of a reading: its free inputs and their ranges."""
        box = {n: [lo, hi] for n, lo, hi in self.inputs}
        free = self.free_inputs(reading)
        return {"num_vars": len(free), "names": free, "bounds": [box[n] for n in free]}

    def size(self) -> int:
        """The number of points of :meth:`design` without drawing it (no SALib at the workflow's parse time): each
        reading's default point and its r (k + 1) trajectory points."""
        return sum(1 + r * (len(self.free_inputs(reading)) + 1) * (r > 0) for reading, r in self.readings)

    def part(self, k: int) -> pd.DataFrame:
        """The points of job ``k`` of ``jobs`` (round robin)."""
        return self.design().iloc[k::self.jobs]

    def part_size(self, k: int) -> int:
        """The number of points of :meth:`part` ``k``, without drawing the design."""
        return len(range(k, self.size(), self.jobs))

    def n_parts(self) -> int:
        return min(self.jobs, self.size())


def family_defaults(model: dict[str, Any]) -> dict[str, float]:
    """The model config's own value of each of :data:`FAMILY_INPUTS` (the scale factors are 1)."""
    d = model["damping"]
    return {"c0_Ns_per_m": float(d["c0_Ns_per_m"]), "k_ric": float(d["k_ric"]), "k_f": float(d["k_f"]),
            "mass_kg": float(model["mass_kg"]), "force_y_N": float(model["force_y_N"]), "waviness_scale": 1.0,
            "unbalance_scale": 1.0, "stiffness_scale": 1.0}
