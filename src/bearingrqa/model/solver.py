"""Step selection, anti-aliasing filter and the ``simulate`` entry point of the 2-DOF model."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bearingrqa.model.kernel import CONTACT_MARGIN_M, MAX_BALLS, integrate_rk4
from bearingrqa.model.params import ModelParams

# Anti-aliasing FIR (Kaiser-windowed sinc), applied inside the kernel at the step rate.
ANTIALIAS_TAPS_PER_PHASE = 24     # filter length = 24 * decimation + 1
ANTIALIAS_CUTOFF = 0.8            # pass-band edge as a fraction of the output Nyquist frequency
ANTIALIAS_KAISER_BETA = 8.0       # ~80 dB stop band
_RATIO_TOL = 1e-9


@dataclass(frozen=True)
class StepPlan:
    """The integration grid: step h, steps per revolution and the sensor decimation factor."""

    step_s: float
    steps_per_rev: int | None     # None: no integer number of steps fits a revolution (fallback)
    decimation: int               # step rate / sensor rate, an integer

    @property
    def exact_poincare(self) -> bool:
        return self.steps_per_rev is not None


def plan_steps(speed_hz: float, max_step_s: float, sensor_rate_hz: float, search_factor: float = 2.0) -> StepPlan:
    """Smallest n (steps per revolution) with h = 1/(f_s n) <= max_step and f_s n / sensor_rate integer.

    Both conditions together give exact Poincaré sampling at integer step indices and an exact
    integer decimation to the sensor rate. n is searched from the minimum n_min = ceil(1/(f_s
    max_step)) up to ``search_factor`` n_min (10, 20, 40, 50 Hz: n = n_min, h = 10 µs; 30 Hz: n = 3750,
    h = 8.89 µs). If no such n exists there (a speed that is no simple fraction of the sensor rate,
    e.g. a jittered virtual-rig speed), the grid follows the sensor instead: h = 1/(sensor_rate M),
    M = ceil(1/(sensor_rate max_step)), and Poincaré samples are not available.
    """
    n_min = math.ceil(1.0 / (speed_hz * max_step_s) - _RATIO_TOL)
    n = np.arange(n_min, int(search_factor * n_min) + 1)
    ratio = speed_hz * n / sensor_rate_hz   # the same products and quotients as one n at a time, all at once
    whole = np.abs(ratio - np.round(ratio)) <= _RATIO_TOL * np.maximum(1.0, np.abs(ratio))
    fits = (ratio >= 1.0 - _RATIO_TOL) & whole
    if fits.any():
        k = int(np.argmax(fits))
        return StepPlan(step_s=1.0 / (speed_hz * int(n[k])), steps_per_rev=int(n[k]),
                        decimation=int(round(float(ratio[k]))))
    m = math.ceil(1.0 / (sensor_rate_hz * max_step_s) - _RATIO_TOL)
    return StepPlan(step_s=1.0 / (sensor_rate_hz * m), steps_per_rev=None, decimation=m)


def antialias_fir(decimation: int, taps_per_phase: int = ANTIALIAS_TAPS_PER_PHASE,
                  cutoff: float = ANTIALIAS_CUTOFF, beta: float = ANTIALIAS_KAISER_BETA) -> np.ndarray:
    """Linear-phase low-pass FIR for decimation by ``decimation`` (unit DC gain, odd length): the window method of
    ``scipy.signal.firwin(n, cutoff / decimation, window=("kaiser", beta))`` (cutoff relative to the Nyquist
    rate), written with numpy's sinc and Kaiser window, whose taps are scipy's bit for bit (tests/test_model.py
    compares them). Importing scipy.signal costs ~1 s in every job that integrates, which need nothing else of it."""
    if decimation == 1:
        return np.ones(1)
    n = taps_per_phase * decimation + 1
    f = cutoff / decimation
    taps = f * np.sinc(f * (np.arange(n) - 0.5 * (n - 1)))  # the ideal low-pass, centred
    taps *= np.kaiser(n, beta)
    return taps / np.sum(taps)  # unit gain at DC


@dataclass
class SimulationResult:
    """Output of one run. Times are measured from t = 0 (start of integration)."""

    params: ModelParams
    plan: StepPlan
    transient_s: float                      # actual transient (rounded up to whole revolutions / samples)
    sensor_rate_hz: float
    sensor_time: np.ndarray                 # s, from the end of the transient
    acc_vertical: np.ndarray                # ÿ, m/s², anti-aliased and decimated
    acc_horizontal: np.ndarray              # ẍ
    disp_vertical: np.ndarray               # y, m, anti-aliased and decimated (empty unless displacement=True)
    disp_horizontal: np.ndarray             # x, m
    poincare_time: np.ndarray               # s, absolute (t_tr + k/f_s)
    poincare: np.ndarray                    # (n_rev, 6): x, y, ẋ, ẏ, ẍ, ÿ; NaN if not exact
    dense_time: np.ndarray = field(default_factory=lambda: np.empty(0))
    dense: np.ndarray = field(default_factory=lambda: np.empty((0, 6)))
    fir_taps: np.ndarray = field(default_factory=lambda: np.empty(0))

    STATE_NAMES = ("x", "y", "vx", "vy", "ax", "ay")

    def poincare_var(self, name: str) -> np.ndarray:
        return self.poincare[:, self.STATE_NAMES.index(name)]

    def dense_var(self, name: str) -> np.ndarray:
        return self.dense[:, self.STATE_NAMES.index(name)]


def _ball_constants(p: ModelParams):
    j = np.arange(p.n_balls)
    a = 2.0 * np.pi * j / p.n_balls
    ao = p.outer_count * a + p.outer_phase_rad
    ai = p.inner_count * a + p.inner_phase_rad
    ccl = p.clearances_m() * math.cos(p.contact_angle_rad)
    return (np.cos(a), np.sin(a), np.cos(ao), np.sin(ao), np.cos(ai), np.sin(ai), ccl)


def _kernel_params(p: ModelParams) -> tuple[np.ndarray, np.ndarray]:
    prm = np.array([p.mass_kg, p.stiffness, p.gamma, p.outer_amplitude_m, p.inner_amplitude_m,
                    p.damping_x, p.damping_y, p.force_x_N, p.force_y_N,
                    p.mass_kg * p.eccentricity_m * p.omega_s**2])
    fixed = p.waviness_angle == "printed"  # Eqs 5.7–5.8 at ψ₀: the waviness phasors stand still
    omegas = np.array([p.omega_c, 0.0 if fixed else p.outer_count * p.omega_c,
                       0.0 if fixed else p.inner_count * (p.omega_c - p.omega_s), p.omega_s])
    return prm, omegas


def initial_state(p: ModelParams) -> np.ndarray:
    """SPEC §2: x = 0, y = RIC cos α, velocities 0."""
    return np.array([0.0, p.ric_m * math.cos(p.contact_angle_rad), 0.0, 0.0])


def simulate(params: ModelParams, *, transient_s: float = 1.0, revolutions: int | None = 100,
             n_sensor: int | None = None, sensor_rate_hz: float = 1562.5, max_step_s: float = 10e-6,
             dense_stride: int = 0, sensor: bool = True, state0: np.ndarray | None = None,
             fir_taps: np.ndarray | None = None, displacement: bool = False,
             contact_margin_m: float = CONTACT_MARGIN_M) -> SimulationResult:
    """Integrate the model and return Poincaré, sensor-rate and (optionally) dense outputs.

    The record starts after the transient (rounded up to a whole number of revolutions when the
    step plan is exact) and lasts ``revolutions`` shaft revolutions, or ``n_sensor`` sensor
    samples if given (then as many whole revolutions as fit give Poincaré points).
    ``dense_stride`` > 0 also stores the full state every ``dense_stride`` steps over the record.
    ``sensor=False`` skips the sensor output (then the transient may be 0). ``state0`` overrides
    the initial (x, y, ẋ, ẏ). ``displacement=True`` also returns x and y at the sensor rate through the same
    anti-aliasing filter (the accelerations are the same bits either way). ``contact_margin_m`` is the kernel's
    margin of the balls near contact (m; 0: every ball tested at every RK4 stage, the plain loop): the same bits
    at any margin, only the time changes.
    """
    p = params
    if p.n_balls > MAX_BALLS:
        raise ValueError(f"bearing.balls_per_row: {p.n_balls} balls; the model kernel takes at most {MAX_BALLS}")
    plan = plan_steps(p.speed_hz, max_step_s, sensor_rate_hz)
    h = plan.step_s
    taps = antialias_fir(plan.decimation) if fir_taps is None else np.asarray(fir_taps, dtype=float)
    if taps.size % 2 != 1:
        raise ValueError("the anti-aliasing FIR must have an odd number of taps (zero-phase centring)")
    half = (taps.size - 1) // 2
    if plan.exact_poincare:
        n_rev_steps = plan.steps_per_rev
        n_tr = math.ceil(transient_s * p.speed_hz - _RATIO_TOL) * n_rev_steps
    else:
        n_rev_steps = None
        n_tr = math.ceil(transient_s * sensor_rate_hz - _RATIO_TOL) * plan.decimation
    if sensor and n_tr < half:
        raise ValueError(f"transient {transient_s} s is shorter than half the anti-aliasing filter ({half * h} s)")
    if n_sensor is None:
        if revolutions is None:
            raise ValueError("give revolutions or n_sensor")
        record_steps = int(round(revolutions / p.speed_hz / h))
        n_sensor = math.ceil(record_steps / plan.decimation - _RATIO_TOL)
    else:
        record_steps = n_sensor * plan.decimation
    if not sensor:
        n_sensor = 0
    n_p = int(record_steps // n_rev_steps) if plan.exact_poincare else 0
    n_d = 0 if dense_stride <= 0 else math.ceil(record_steps / dense_stride)
    last_sensor = n_tr + (n_sensor - 1) * plan.decimation + half if n_sensor > 0 else 0
    n_steps = max(n_tr + record_steps, last_sensor)
    s0 = initial_state(p) if state0 is None else np.asarray(state0, dtype=float)
    prm, omegas = _kernel_params(p)
    consts = _ball_constants(p)
    poinc, sens, dense = integrate_rk4(
        s0, prm, omegas, *consts, h, n_steps, n_rev_steps or 10_000,
        n_tr, n_rev_steps or 1, n_p, taps, plan.decimation, n_tr, n_sensor,
        n_tr, max(dense_stride, 1), n_d, bool(displacement), float(contact_margin_m))
    t_tr = n_tr * h
    rev_period = 1.0 / p.speed_hz
    return SimulationResult(
        params=p, plan=plan, transient_s=t_tr, sensor_rate_hz=sensor_rate_hz,
        sensor_time=np.arange(n_sensor) * (plan.decimation * h),
        acc_vertical=sens[:, 1], acc_horizontal=sens[:, 0],
        disp_vertical=sens[:, 3] if displacement else np.empty(0),
        disp_horizontal=sens[:, 2] if displacement else np.empty(0),
        poincare_time=t_tr + np.arange(n_p) * rev_period, poincare=poinc,
        dense_time=t_tr + np.arange(n_d) * (dense_stride * h), dense=dense, fir_taps=taps,
    )


def compile_kernel(model_cfg: dict, bearing_cfg: dict) -> None:
    """Compile (or load from numba's cache) the RK4 kernel with the types of every ``simulate`` call, on a
    two-revolution case of the configured model (20 µm, 50 Hz). The workflow runs it once before the jobs that
    integrate, so that concurrent jobs load one compiled kernel instead of each compiling it (~8 s on the reference
    machine)."""
    from bearingrqa.model.params import ModelParams

    simulate(ModelParams.from_config(model_cfg, bearing_cfg, 20.0, 50.0), transient_s=0.02, revolutions=2,
             displacement=True)
