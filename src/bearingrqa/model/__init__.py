"""2-DOF model of the self-aligning ball bearing NTN 2309SK (SPEC §2, thesis Ch. 5, §7.1–7.2).

Modules: ``params`` (parameters from config, damping assumption, eccentricity table),
``kernel`` (numba right-hand side + RK4), ``solver`` (step plan, anti-aliasing, ``simulate``),
``sweep`` (clearance sweeps and bifurcation cubes).
"""

from bearingrqa.model.params import (
    DAMPING_ASSUMPTION,
    ModelParams,
    damping_coefficient,
    eccentricity_m,
)
from bearingrqa.model.solver import (
    SimulationResult,
    StepPlan,
    antialias_fir,
    initial_state,
    plan_steps,
    simulate,
)
from bearingrqa.model.sweep import bifurcation_dataset, ric_values_um, simulate_sweep, sweep_attrs

__all__ = [
    "DAMPING_ASSUMPTION",
    "ModelParams",
    "SimulationResult",
    "StepPlan",
    "antialias_fir",
    "bifurcation_dataset",
    "damping_coefficient",
    "eccentricity_m",
    "initial_state",
    "plan_steps",
    "ric_values_um",
    "simulate",
    "simulate_sweep",
    "sweep_attrs",
]
