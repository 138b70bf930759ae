"""Tests of the 2-DOF bearing model against independent oracles (SPEC §2).

Oracles: scipy's DOP853 on a plain numpy right-hand side written here from SPEC §2, a brentq
solution of the static force balance, the closed-form mass-damper response, and scipy's
``resample_poly`` / the FIR's frequency response for the sensor decimation.
"""

from __future__ import annotations

import math
from pathlib import Path

import numba
import numpy as np
import pytest
import yaml
from scipy import integrate, optimize, signal

from bearingrqa.model import (
    ModelParams,
    antialias_fir,
    damping_coefficient,
    eccentricity_m,
    plan_steps,
    ric_values_um,
    simulate,
)
from bearingrqa.model.solver import ANTIALIAS_CUTOFF, ANTIALIAS_KAISER_BETA, ANTIALIAS_TAPS_PER_PHASE

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text())
MODEL, BEARING = CONFIG["model"], CONFIG["bearing"]


def params(ric_um: float, speed_hz: float = 30.0) -> ModelParams:
    return ModelParams.from_config(MODEL, BEARING, ric_um, speed_hz)


def _spec_rhs(t, s, psi0, c_row, p, printed):
    """SPEC §2's right-hand side at time t (s) and state s = (x, y, vx, vy) (m, m/s); ``psi0``, ``c_row`` (each
    ball's) and ``p`` (the scalars, SI units) are the constants of one (RIC, speed) case, from
    :func:`spec_rhs_factory`."""
    cos_alpha, u_i, n_i, ph_i, u_o, n_o, ph_o, K, gam, m, e, c, fx, fy, w_s, w_c = p
    x, y, vx, vy = s
    psi = psi0 + w_c * t
    if printed:
        w_out = u_o * np.sin(n_o * psi0 + ph_o)
        w_in = u_i * np.sin(n_i * psi0 + ph_i)
    else:
        w_out = u_o * np.sin(n_o * psi + ph_o)
        w_in = u_i * np.sin(n_i * (psi - w_s * t) + ph_i)
    delta = x * np.sin(psi) + y * np.cos(psi) - c_row * cos_alpha - w_in - w_out
    q = np.where(delta > 0, K * np.maximum(delta, 0.0) ** gam, 0.0)
    ax = (fx + m * e * w_s**2 * np.cos(w_s * t) - c * vx - np.sum(q * np.sin(psi))) / m
    ay = (fy + m * e * w_s**2 * np.sin(w_s * t) - c * vy - np.sum(q * np.cos(psi))) / m
    return np.array([vx, vy, ax, ay])


_spec_rhs_jit = numba.njit(_spec_rhs)  # compiled at its first call, once for every case (its constants are arguments)


def spec_rhs_factory(ric_um: float, speed_hz: float, jit: bool = False, waviness: str = "contact"):
    """SPEC §2 written out directly from the config (numpy, sin/cos evaluated every call): ``rhs(t, s)`` and the
    initial state; ``jit`` runs the same function compiled with numba (the DOP853 references: 5x faster runs, same
    right-hand side). ``waviness`` "printed": Eqs 5.7–5.8 as printed, at each ball's fixed angle ψ₀ = 2πj/n of
    Eq 5.2."""
    um, mm = 1e-6, 1e-3
    n = 2 * BEARING["balls_per_row"]
    alpha = math.radians(BEARING["contact_angle_deg"])
    d_ball, d_m = BEARING["ball_diameter_mm"] * mm, BEARING["pitch_diameter_mm"] * mm
    w_s = 2 * math.pi * speed_hz
    w_c = w_s / 2 * (1 - d_ball * math.cos(alpha) / d_m)
    j = np.arange(n)
    c_row = np.where(j % 2 == 0, ric_um * um, MODEL["row2_clearance_ratio"] * ric_um * um)
    wv = MODEL["waviness"]
    u_i, n_i, ph_i = wv["inner_amplitude_um"] * um, wv["inner_count"], wv["inner_phase_rad"]
    u_o, n_o, ph_o = wv["outer_amplitude_um"] * um, wv["outer_count"], wv["outer_phase_rad"]
    K, gam, m = MODEL["load_deflection_factor"], MODEL["contact_exponent"], MODEL["mass_kg"]
    e = np.interp(speed_hz, MODEL["eccentricity"]["speeds_hz"], MODEL["eccentricity"]["values_um"]) * um
    d = MODEL["damping"]
    c = (d["c0_Ns_per_m"] * (1 - d["k_ric"] * ric_um / d["ric_ref_um"])
         * (1 + d["k_f"] * (speed_hz - d["speed_ref_hz"]) / d["speed_span_hz"]))
    fx, fy = MODEL["force_x_N"], MODEL["force_y_N"]
    scalars = np.array([math.cos(alpha), u_i, n_i, ph_i, u_o, n_o, ph_o, K, gam, m, e, c, fx, fy, w_s, w_c], float)
    constants = (2 * np.pi * j / n, c_row, scalars, waviness == "printed")
    f = _spec_rhs_jit if jit else _spec_rhs

    def rhs(t, s):
        return f(t, s, *constants)

    y0 = [0.0, ric_um * um * math.cos(alpha), 0.0, 0.0]
    return rhs, y0


# ---------------------------------------------------------------- parameters and step plan

def test_parameters_from_config():
    p = params(20.0, 30.0)
    assert p.n_balls == 26
    assert p.ric_m == pytest.approx(20e-6)
    np.testing.assert_allclose(p.clearances_m()[:4], [20e-6, 18e-6, 20e-6, 18e-6])
    assert p.stiffness == 5.928e10 and p.gamma == 1.5
    # c = 300 (1 - 0.5 * 20/50) (1 + 0) = 240 N s/m; at 50 Hz: x (1 + 0.2 * 20/40)
    assert damping_coefficient(MODEL["damping"], 20.0, 30.0) == pytest.approx(240.0)
    assert damping_coefficient(MODEL["damping"], 20.0, 50.0) == pytest.approx(240.0 * 1.1)
    assert eccentricity_m(MODEL["eccentricity"], 25.0) == pytest.approx(0.755e-6)
    assert eccentricity_m(MODEL["eccentricity"], 40.0) == pytest.approx(0.59e-6)
    d_cos = 15.875 * math.cos(math.radians(15.52)) / 71.81
    assert p.omega_c == pytest.approx(math.pi * 30.0 * (1 - d_cos))
    assert "ASSUMPTION" in p.attrs()["damping_note"]
    assert ric_values_um(MODEL["sweep"]).size == 100


@pytest.mark.parametrize("speed", [10.0, 20.0, 30.0, 40.0, 50.0, 25.0, 12.5])
def test_step_plan_exact_grid(speed):
    plan = plan_steps(speed, 10e-6, 1562.5)
    assert plan.step_s <= 10e-6 * (1 + 1e-12)
    assert plan.steps_per_rev is not None
    assert plan.steps_per_rev * plan.step_s * speed == pytest.approx(1.0, abs=1e-12)
    assert plan.decimation * plan.step_s * 1562.5 == pytest.approx(1.0, abs=1e-12)


def test_step_plan_fallback_for_awkward_speed():
    plan = plan_steps(30.123457, 10e-6, 1562.5)
    assert plan.steps_per_rev is None and plan.decimation == 64
    assert plan.step_s == pytest.approx(1e-5)


# ---------------------------------------------------------------- accuracy against DOP853
# Measured (docs/model.md): at 30 Hz the response is regular for RIC <~ 16 µm and chaotic beyond
# (a 1e-12 relative change of the initial y grows to 1e-7 ... 1e-2 of y in 0.2 s). Over 0.2 s
# the comparison is therefore made at the configured step where the motion is regular, at a finer
# step where it is weakly chaotic (20 µm), and over the predictability horizon where it is chaotic.

def _dop853_rel_rms(ric_um, speed, res, t_end=None, waviness="contact"):
    t = res.dense_time if t_end is None else res.dense_time[res.dense_time <= t_end]
    rhs, y0 = spec_rhs_factory(ric_um, speed, jit=True, waviness=waviness)
    ref = integrate.solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", t_eval=t, rtol=1e-10,
                              atol=[1e-17, 1e-17, 1e-14, 1e-14])
    assert ref.success
    y, y_ref = res.dense_var("y")[: t.size], ref.y[1]
    return np.sqrt(np.mean((y - y_ref) ** 2)) / np.sqrt(np.mean(y_ref**2))


def _run(ric_um, speed, steps_per_rev=None, waviness="contact"):
    max_step = MODEL["integration"]["max_step_us"] * 1e-6
    if steps_per_rev is not None:
        max_step = 1.0 / (speed * steps_per_rev) * (1 + 1e-9)
    res = simulate(params(ric_um, speed).replace(waviness_angle=waviness), transient_s=0.0,
                   revolutions=int(round(0.2 * speed)), dense_stride=1, sensor=False, max_step_s=max_step)
    assert res.dense_time[-1] == pytest.approx(0.2, abs=2 * res.plan.step_s)
    return res


@pytest.mark.parametrize("ric_um", [5.0, 10.5])
def test_matches_dop853_regular_configured_step(ric_um):
    res = _run(ric_um, 30.0)
    assert res.plan.step_s <= MODEL["integration"]["max_step_us"] * 1e-6
    assert _dop853_rel_rms(ric_um, 30.0, res) <= 1e-4


def test_printed_waviness_matches_dop853():
    """The printed reading of Eqs 5.7–5.8 (issue 29): each ball's waviness fixed at its ψ₀, against the reference
    written out here (regular motion at 10.5 µm: the horizon is the whole 0.2 s); it is a different model from
    SPEC's (the two runs differ)."""
    res = _run(10.5, 30.0, waviness="printed")
    assert _dop853_rel_rms(10.5, 30.0, res, waviness="printed") <= 1e-4
    spec = _run(10.5, 30.0)
    y, y_spec = res.dense_var("y"), spec.dense_var("y")
    assert np.sqrt(np.mean((y - y_spec) ** 2)) / np.sqrt(np.mean(y_spec**2)) > 1e-3


def test_waviness_reading_is_checked():
    with pytest.raises(ValueError, match="model.waviness.angle"):
        ModelParams.from_config({**MODEL, "waviness": {**MODEL["waviness"], "angle": "psi0"}}, BEARING, 5.0, 30.0)


def test_matches_dop853_weakly_chaotic_fine_step():
    res = _run(20.0, 30.0, steps_per_rev=30_000)       # h = 1.11 µs
    assert _dop853_rel_rms(20.0, 30.0, res) <= 1e-4


def test_matches_dop853_chaotic_within_horizon():
    res = _run(45.0, 30.0, steps_per_rev=30_000)
    assert _dop853_rel_rms(45.0, 30.0, res, t_end=0.05) <= 1e-4
    # ... and beyond it the motion is chaotic: a 1e-12 relative nudge of y0 alone reaches the
    # size of the integrator-vs-DOP853 gap, so no step can meet 1e-4 over the whole 0.2 s.
    p = params(45.0, 30.0)
    y0 = p.ric_m * math.cos(p.contact_angle_rad)
    nudged = simulate(p, transient_s=0.0, revolutions=6, dense_stride=1, sensor=False,
                      max_step_s=res.plan.step_s * (1 + 1e-9), state0=np.array([0.0, y0 * (1 + 1e-12), 0, 0]))
    y = res.dense_var("y")
    gap = np.sqrt(np.mean((nudged.dense_var("y") - y) ** 2)) / np.sqrt(np.mean(y**2))
    assert gap > 1e-4


# ---------------------------------------------------------------- static equilibrium

def test_static_equilibrium_matches_brentq():
    base = params(20.0, 30.0)
    # a cage that does not move (D cos(alpha) = d_m => omega_c = 0), no waviness, no unbalance
    p = base.replace(ball_diameter_m=base.pitch_diameter_m / math.cos(base.contact_angle_rad),
                     inner_amplitude_m=0.0, outer_amplitude_m=0.0, eccentricity_m=0.0)
    assert abs(p.omega_c) < 1e-9
    res = simulate(p, transient_s=0.5, revolutions=3, sensor=False)
    y_sim = res.poincare_var("y")
    psi = 2 * np.pi * np.arange(26) / 26
    c = np.where(np.arange(26) % 2 == 0, 20e-6, 18e-6) * math.cos(p.contact_angle_rad)

    def balance(y):
        d = np.clip(y * np.cos(psi) - c, 0, None)
        return np.sum(p.stiffness * d**1.5 * np.cos(psi)) - p.force_y_N

    y_eq = optimize.brentq(balance, 0.0, 40e-6, xtol=1e-18, rtol=1e-14)
    np.testing.assert_allclose(y_sim, y_eq, rtol=1e-9)
    np.testing.assert_allclose(res.poincare_var("x"), 0.0, atol=1e-15)
    np.testing.assert_allclose(res.poincare_var("ay"), 0.0, atol=1e-6)


# ---------------------------------------------------------------- no contact: mass-damper

def test_free_flight_matches_mass_damper():
    p = params(30.0, 20.0).replace(ric_m=0.1, eccentricity_m=0.0)   # 100 mm gap: never touched
    res = simulate(p, transient_s=0.0, revolutions=1, dense_stride=10, sensor=False,
                   state0=np.zeros(4))
    t = res.dense_time
    m, c, f = p.mass_kg, p.damping_y, p.force_y_N
    v_exact = f / c * (1 - np.exp(-c * t / m))
    y_exact = f / c * t - f * m / c**2 * (1 - np.exp(-c * t / m))
    a_exact = f / m * np.exp(-c * t / m)
    np.testing.assert_allclose(res.dense_var("y"), y_exact, rtol=1e-10, atol=1e-16)
    np.testing.assert_allclose(res.dense_var("vy"), v_exact, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(res.dense_var("ay"), a_exact, rtol=1e-8, atol=1e-10)
    assert np.all(res.dense_var("x") == 0.0)


# ---------------------------------------------------------------- Poincaré sampling, determinism

def test_poincare_times_exact_and_deterministic():
    p = params(16.0, 30.0)
    a = simulate(p, transient_s=0.1, revolutions=8, dense_stride=1)
    b = simulate(p, transient_s=0.1, revolutions=8, dense_stride=1)
    n, h = a.plan.steps_per_rev, a.plan.step_s
    k = np.arange(8)
    np.testing.assert_allclose(a.poincare_time, 3 / 30 + k / 30, rtol=0, atol=1e-14)
    np.testing.assert_allclose((a.poincare_time / h), np.round(a.poincare_time / h), atol=1e-6)
    # Poincaré points are the dense states at integer step indices k n
    np.testing.assert_array_equal(a.poincare, a.dense[k * n])
    np.testing.assert_allclose(a.dense_time[k * n], a.poincare_time, atol=1e-14)
    for name in ("poincare", "acc_vertical", "acc_horizontal", "dense"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name   # bitwise
    assert a.poincare.shape == (8, 6) and np.all(np.isfinite(a.poincare))


# ---------------------------------------------------------------- anti-aliasing decimation

def test_sensor_output_equals_resample_poly_of_dense_series():
    p = params(30.0, 40.0)
    res = simulate(p, transient_s=0.1, revolutions=10, dense_stride=1)
    M = res.plan.decimation
    assert res.sensor_rate_hz / res.plan.step_s ** -1 * M == pytest.approx(1.0)
    dense_ay = res.dense_var("ay")
    ref = signal.resample_poly(dense_ay, 1, M, window=res.fir_taps)
    assert ref.size == res.acc_vertical.size
    half = (res.fir_taps.size - 1) // 2
    edge = half // M + 1                 # resample_poly zero-pads outside the dense record
    np.testing.assert_allclose(res.acc_vertical[edge:-edge], ref[edge:-edge], rtol=1e-9,
                               atol=1e-9 * np.abs(ref).max())
    refx = signal.resample_poly(res.dense_var("ax"), 1, M, window=res.fir_taps)
    np.testing.assert_allclose(res.acc_horizontal[edge:-edge], refx[edge:-edge], rtol=1e-9,
                               atol=1e-9 * np.abs(refx).max())
    # the displacements through the same filter (issue 29); the accelerations are the same bits with them
    both = simulate(p, transient_s=0.1, revolutions=10, dense_stride=1, displacement=True)
    np.testing.assert_array_equal(both.acc_vertical, res.acc_vertical)
    assert res.disp_vertical.size == 0
    for name, series in (("y", both.disp_vertical), ("x", both.disp_horizontal)):
        ref = signal.resample_poly(res.dense_var(name), 1, M, window=res.fir_taps)
        np.testing.assert_allclose(series[edge:-edge], ref[edge:-edge], rtol=1e-9, atol=1e-9 * np.abs(ref).max())


@pytest.mark.parametrize("beta", [ANTIALIAS_KAISER_BETA, 5.0])
def test_antialias_taps_are_scipys_firwin_bit_for_bit(beta):
    """The taps are scipy.signal.firwin's with the same Kaiser window, to the bit, at every decimation from 2 to 128
    and at every 61st up to 2000 (the 10 µs step gives 32–64 at 10–50 Hz; a 1 µs step up to ~640), at the
    configured cutoff and another."""
    for cutoff in (ANTIALIAS_CUTOFF, 0.5):
        for m in [*range(2, 129), *range(131, 2001, 61)]:
            ours = antialias_fir(m, cutoff=cutoff, beta=beta)
            ref = signal.firwin(ANTIALIAS_TAPS_PER_PHASE * m + 1, cutoff / m, window=("kaiser", beta))
            assert np.array_equal(ours, ref), (m, cutoff)
    assert np.array_equal(antialias_fir(1), [1.0])


def test_antialias_filter_suppresses_tones_above_nyquist():
    M, fs_dense = 64, 100_000.0
    taps = antialias_fir(M)
    freqs = np.array([100.0, 400.0, 900.0, 1200.0, 3000.0, 20_000.0])
    _, resp = signal.freqz(taps, worN=freqs, fs=fs_dense)
    gain_db = 20 * np.log10(np.abs(resp))
    assert np.all(np.abs(gain_db[:2]) < 0.01)           # pass band flat
    assert np.all(gain_db[2:] < -70)                    # above output Nyquist (781.25 Hz) gone
    # end-to-end: a 1200 Hz tone (would alias to 362.5 Hz) decimated like the kernel does
    t = np.arange(200_000) / fs_dense
    tone = np.sin(2 * np.pi * 1200.0 * t) + np.sin(2 * np.pi * 200.0 * t)
    out = signal.resample_poly(tone, 1, M, window=taps)[200:-200]
    spec = np.abs(np.fft.rfft(out * np.hanning(out.size)))
    f = np.fft.rfftfreq(out.size, M / fs_dense)
    alias = spec[np.argmin(np.abs(f - 362.5))]
    kept = spec[np.argmin(np.abs(f - 200.0))]
    assert alias / kept < 1e-3


def _accel_branching(x, y, vx, vy, ph, geo, ccl, prm):
    """The acceleration as a loop that branches on each ball (the kernel's reference): same expressions, same order."""
    qx = qy = 0.0
    for j in range(ccl.size):
        d = x * geo[0, j] + y * geo[1, j] - ccl[j] - geo[2, j] - geo[3, j]
        if d > 0.0:
            q = prm[1] * d * math.sqrt(d) if prm[2] == 1.5 else prm[1] * d ** prm[2]
            qx += q * geo[0, j]
            qy += q * geo[1, j]
    return ((prm[7] + prm[9] * ph[3, 0] - prm[5] * vx - qx) / prm[0],
            (prm[8] + prm[9] * ph[3, 1] - prm[6] * vy - qy) / prm[0])


@pytest.mark.parametrize("gamma", [1.5, 10.0 / 9.0])
def test_contact_bits_give_the_bits_of_a_branching_loop(gamma):
    """The kernel's full contact test marks exactly the balls in contact (one bit each) and those near it, and
    visiting only the marked balls gives bit for bit the plain loop's forces, from no ball to all 64 in contact;
    a mass that is a power of two (multiplied by its inverse) too."""
    from bearingrqa.model.kernel import U0, _accel, _ball, _near_balls, ball_constants, exact_inverse

    rng = np.random.default_rng(7)
    for n_balls in (26, 64):
        a = 2 * np.pi * np.arange(n_balls) / n_balls
        consts = [np.cos(a), np.sin(a), np.cos(19 * a + 0.3), np.sin(19 * a + 0.3), np.cos(28 * a), np.sin(28 * a)]
        prm = np.array([1.9, 7.1e9, gamma, 0.2e-6, 0.1e-6, 310.0, 290.0, 0.0, -1000.0, 3.0])
        seen = set()
        for _ in range(300):
            ph = rng.normal(size=(4, 2))
            ph /= np.hypot(ph[:, :1], ph[:, 1:])
            bc = ball_constants(*consts, prm[3], prm[4])
            geo = np.array([_ball(ph, bc, j) for j in range(n_balls)]).T  # the table the kernel no longer keeps
            a_c, a_o, a_i = np.arctan2(ph[:3, 1], ph[:3, 0])            # the terms from their formulas
            assert np.allclose(geo, [np.sin(a + a_c), np.cos(a + a_c), prm[4] * np.sin(28 * a + a_i),
                                     prm[3] * np.sin(19 * a + 0.3 + a_o)], rtol=0, atol=1e-12)
            ccl = rng.uniform(rng.choice([-200e-6, -5e-6, 35e-6]), 40e-6, n_balls)  # all, some or no balls touch
            x, y = rng.normal(0, 2e-5, 2)
            vx, vy = rng.normal(0, 1e-3, 2)
            gap = x * geo[0] + y * geo[1] - ccl - geo[2] - geo[3]
            margin = 1e-6
            balls, last = _near_balls(x, y, 0.0, ph, bc, ccl, (U0, 0.0, 0.0, 0.0, np.inf), (margin, 1.0, 1.0, 1e-4))
            assert [j for j in range(n_balls) if int(balls) >> j & 1] == list(np.flatnonzero(gap > 0))
            assert [j for j in range(n_balls) if int(last[0]) >> j & 1] == list(np.flatnonzero(gap > -margin))
            every = np.uint64(2**n_balls - 1)
            for mass in (1.9, 2.0, 0.5):  # a power of two multiplies by 1/m: the same bits as dividing
                prm[0] = mass
                for visit in (np.uint64(balls), np.uint64(last[0]), every):
                    assert _accel(x, y, vx, vy, ph, bc, ccl, prm, gamma == 1.5, exact_inverse(mass),
                                  visit) == _accel_branching(x, y, vx, vy, ph, geo, ccl, prm)
            seen.add(int(np.sum(gap > 0)))
        assert min(seen) == 0 and max(seen) >= 3 * n_balls // 4


def _pruning_cases():
    """(params, simulate keywords): tight to wide clearances, slow and fast, the printed waviness, a non-Hertz
    exponent, weak damping (the shaft loses and regains contact) and a rig-like awkward speed."""
    printed = {**MODEL, "waviness": {**MODEL["waviness"], "angle": "printed"}}
    weak = {**MODEL, "damping": {**MODEL["damping"], "c0_Ns_per_m": 20.0}}
    soft = {**MODEL, "contact_exponent": 10.0 / 9.0}
    short = dict(transient_s=0.05, revolutions=4, displacement=True, dense_stride=3)
    for ric, speed in ((0.5, 50.0), (2.0, 10.0), (8.0, 30.0), (45.0, 50.0), (20.0, 19.87)):
        yield params(ric, speed), short
    yield ModelParams.from_config(printed, BEARING, 12.0, 40.0), short
    yield ModelParams.from_config(weak, BEARING, 30.0, 20.0), short
    yield ModelParams.from_config(soft, BEARING, 5.0, 30.0), short


def test_contact_test_of_the_balls_near_contact_gives_the_bits_of_the_full_test():
    """The kernel tests every ball only when the balls near contact may have changed (kernel._near_balls): every
    output, bit for bit, is that of the plain RK4 that tests every ball at every stage (margin 0), also with a
    margin 10x the default (fewer full tests). Failed once with the balls' motion, once with |x − x_r|, left out
    of the bound."""
    from bearingrqa.model.kernel import CONTACT_MARGIN_M

    fields = ("acc_vertical", "acc_horizontal", "disp_vertical", "disp_horizontal", "poincare", "dense")
    for p, kw in _pruning_cases():
        plain = simulate(p, **kw, contact_margin_m=0.0)
        for margin in (CONTACT_MARGIN_M, 10 * CONTACT_MARGIN_M):
            pruned = simulate(p, **kw, contact_margin_m=margin)
            for f in fields:
                assert np.array_equal(getattr(pruned, f), getattr(plain, f), equal_nan=True), (p.ric_m, margin, f)


def test_more_balls_than_contact_bits_is_refused():
    with pytest.raises(ValueError, match="balls_per_row"):
        simulate(ModelParams.from_config(MODEL, {**BEARING, "balls_per_row": 33}, 20.0, 30.0), revolutions=1)
