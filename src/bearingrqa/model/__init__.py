"""2-DOF model of the self-aligning ball bearing NTN 2309SK (SPEC §2–§3, thesis Ch. 5, §7.1–7.2).

Modules: ``params`` (parameters from config, damping assumption, eccentricity table, the sweep's RIC grid),
``kernel`` (numba right-hand side + RK4), ``solver`` (step plan, anti-aliasing, ``simulate``),
``sweep`` (clearance sweeps and bifurcation cubes).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "params": ("DAMPING_ASSUMPTION", "ModelParams", "damping_coefficient", "eccentricity_m", "ric_values_um",),
    "solver": ("SimulationResult", "StepPlan", "antialias_fir", "compile_kernel", "initial_state", "plan_steps",
               "simulate",),
    "sweep": ("bifurcation_dataset", "integration_kwargs", "simulate_sweep", "sweep_attrs",),
})
