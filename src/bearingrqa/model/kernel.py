"""Numba kernels: the right-hand side of SPEC §2 and a fixed-step RK4 integrator.

Trigonometry is done with rotating phasors. Every angle the right-hand side needs is
``A_j + ω t`` with a per-ball constant ``A_j`` and one of four frequencies:

* ``θ_c = ω_c t``                 (ball angles ψ_j = 2πj/n + θ_c),
* ``θ_o = N_o ω_c t``             (outer-ring waviness, sin(N_o ψ_j + φ_o)),
* ``θ_i = N_i (ω_c − ω_s) t``     (inner-ring waviness, sin(N_i (ψ_j − ω_s t) + φ_i)),
* ``θ_s = ω_s t``                 (unbalance).

The kernel keeps (cos θ, sin θ) of each and advances it by half a step with the angle-addition
formula (one complex multiplication); sin/cos of each ball angle then follow from the per-ball
constants by angle addition too. No transcendental function is evaluated per step. The phasors
are recomputed exactly from ``t = i h`` every ``resync_every`` steps (once per shaft revolution)
so round-off cannot drift.

RK4's four stages form one chain of dependent operations, and the work beside that chain is kept small: the contact
test over every ball runs only when the balls near contact may have changed (:func:`_near_balls`), the balls'
terms are computed for the balls a stage visits (:func:`_ball`), the recordings count steps instead of dividing,
and the anti-aliasing filter sums its channels in one pass. Each of these computes the same floating-point
operations in the same order as the plain loop: the same bits. (Two integrations interleaved stage by stage in one
loop, to overlap their chains, ran only 1.1× faster per step than one after the other: the step is not bound by the
chain's latency alone, so the kernel integrates one point at a time.)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bearingrqa._bits import U0, U1, cttz

# phasor slots: 0 cage, 1 outer waviness, 2 inner waviness, 3 shaft
_NPH = 4
MAX_BALLS = 64  # the balls' contact bits fit one uint64
CONTACT_MARGIN_M = 0.2e-6  # a ball whose gap is above −margin at a full contact test is re-tested until the next (m)


@njit(cache=True, inline="always")
def _store_state(row, x, y, vx, vy, ax, ay):
    """Write (x, y, ẋ, ẏ, ẍ, ÿ) into one output row."""
    row[0] = x
    row[1] = y
    row[2] = vx
    row[3] = vy
    row[4] = ax
    row[5] = ay


@njit(cache=True)
def ball_constants(ca, sa, cwo, swo, cwi, swi, uo, ui):
    """The per-ball constants of :func:`_ball` (8 × n): cos, sin of the ball offsets A_j of the cage, outer and
    inner phasors, then the waviness amplitudes U_o, U_i (m) repeated per ball."""
    return np.stack((ca, sa, cwo, swo, cwi, swi, np.full_like(ca, uo), np.full_like(ca, ui)))


@njit(cache=True)
def exact_inverse(m):
    """1/m where it is exact (m a power of two: x × 1/m and x / m are then the same correctly rounded number),
    else 0 (divide)."""
    return 1.0 / m if math.frexp(m)[0] == 0.5 else 0.0


@njit(cache=True, inline="always")
def _ball(ph, bc, j):
    """Ball j's terms at phasors ``ph`` = [cos θ_k, sin θ_k] and constants ``bc`` (:func:`ball_constants`):
    (sin ψ_j, cos ψ_j, inner waviness w_i, outer waviness w_o (m)).

    Computed where a stage needs them, for the balls it visits only, and not tabled for every ball at each
    instant: the table's stores made each step wait on memory, and most of it was never read (1–3 of 26 balls
    touch). The same expressions, so the same bits as the table (RK4's stages 2 and 3 compute them twice)."""
    cth = ph[0, 0]
    sth = ph[0, 1]
    sp = bc[1, j] * cth + bc[0, j] * sth
    cp = bc[0, j] * cth - bc[1, j] * sth
    wi = bc[7, j] * (bc[5, j] * ph[2, 0] + bc[4, j] * ph[2, 1])
    wo = bc[6, j] * (bc[3, j] * ph[1, 0] + bc[2, j] * ph[1, 1])
    return sp, cp, wi, wo


@njit(cache=True, inline="always")
def _gap(x, y, ph, bc, ccl, j):
    """Ball j's Hertz deflection δ_j = x sin ψ_j + y cos ψ_j − c_j − w_i − w_o (m), in contact where > 0, with
    sin ψ_j and cos ψ_j."""
    sp, cp, wi, wo = _ball(ph, bc, j)
    return x * sp + y * cp - ccl[j] - wi - wo, sp, cp


@njit(cache=True, inline="always")
def _near_balls(x, y, t, ph, bc, ccl, last, bounds):
    """The balls to visit at (x, y) and time t (s), one bit per ball (at most ``MAX_BALLS`` = 64, checked by
    ``simulate``): a superset of the balls whose :func:`_gap` is > 0.

    Few balls touch at a time (1–3 of 26 in the study's sweep) and the gaps change slowly, so the test of every
    ball runs only now and then. It gives the balls in contact and the set ``near`` of those whose gap is above
    −margin at that reference point (x_r, y_r, t_r). Until a bound on how far any gap can have moved since then
    reaches the margin, the set stands: a ball outside it had a gap <= −margin there and cannot have reached 0.
    The bound is |x − x_r| + |y − y_r| (|sin ψ|, |cos ψ| <= 1), plus (|x_r| + |y_r|) |ω_c| |t − t_r| (the ball
    angles move at ω_c), plus the waviness terms' largest rates U_i |ω_i| + U_o |ω_o| times |t − t_r|, plus a
    slack for the round-off of both gaps and of the phasors (1e-9 of the magnitudes, some 10⁴ times the
    round-off). At a tight clearance most balls are near, and the set is still kept: the test of every ball
    costs more than visiting them (their terms are computed per visit, :func:`_ball`).

    ``last`` = (near, x_r, y_r, t_r, slack) from the previous call; ``bounds`` = (margin, |ω_c|,
    U_i |ω_i| + U_o |ω_o|, max c_j + U_i + U_o), in m and rad/s. Returns the balls to visit and ``last``.
    """
    near, xr, yr, tr, slack = last
    margin, rate_pos, rate_wav, size = bounds
    bound = abs(x - xr) + abs(y - yr) + ((abs(xr) + abs(yr)) * rate_pos + rate_wav) * abs(t - tr) + slack
    if bound < margin:
        return near, last
    contact = U0
    cand = U0
    for j in range(ccl.shape[0]):
        d, _, _ = _gap(x, y, ph, bc, ccl, j)
        contact |= np.uint64(d > 0.0) << np.uint64(j)
        cand |= np.uint64(d > -margin) << np.uint64(j)
    return contact, (cand, x, y, t, 1e-9 * (abs(x) + abs(y) + size))


@njit(cache=True, fastmath=False, inline="always")
def _accel(x, y, vx, vy, ph, bc, ccl, prm, fast15, inv_m, cand):
    """Accelerations (ẍ, ÿ) at state (x, y, ẋ, ẏ), phasors ``ph`` (the shaft's ``ph[3]``), ball constants
    ``bc`` (:func:`ball_constants`) and ``inv_m`` = :func:`exact_inverse` of the mass. The balls of ``cand``
    (:func:`_near_balls`) are visited in ball order and those with a gap > 0 push, so the forces add in the same
    order as in a loop over every ball that branches on each: the same bits."""
    m = prm[0]
    stiff = prm[1]
    gamma = prm[2]
    cx = prm[5]
    cy = prm[6]
    fx = prm[7]
    fy = prm[8]
    unb = prm[9]          # m e ω_s²
    qx = 0.0
    qy = 0.0
    while cand != U0:
        j = cttz(cand)
        cand &= cand - U1
        d, sp, cp = _gap(x, y, ph, bc, ccl, j)
        if d > 0.0:
            if fast15:
                q = stiff * d * math.sqrt(d)
            else:
                q = stiff * d**gamma
            qx += q * sp
            qy += q * cp
    fx_net = fx + unb * ph[3, 0] - cx * vx - qx
    fy_net = fy + unb * ph[3, 1] - cy * vy - qy
    if inv_m > 0.0:   # m a power of two: × 1/m is exact, so the same bits as ÷ m, with a shorter latency
        return fx_net * inv_m, fy_net * inv_m
    return fx_net / m, fy_net / m


@njit(cache=True, inline="always")
def _fir_at(taps, buf, slot, out, nch):
    """The FIR outputs of the first ``nch`` channels of the ring buffer ``buf`` (L × 4) whose window ends at slot
    ``slot``: taps[q] meets the sample of step i − q, in slot (i − q) mod L, i.e. slots slot, slot − 1, …, 0, then
    L − 1, …, slot + 1 (two runs in the order q = 0 … L − 1, so no modulo per tap). Each channel's sum runs in that
    fixed order, so its bits do not depend on the others; the channels share one pass (one row of the buffer per
    tap), so their chains of additions run side by side instead of one after another."""
    ntap = taps.shape[0]
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    a3 = 0.0
    if nch == 2:
        for q in range(slot + 1):
            a0 += taps[q] * buf[slot - q, 0]
            a1 += taps[q] * buf[slot - q, 1]
        for q in range(slot + 1, ntap):
            a0 += taps[q] * buf[slot - q + ntap, 0]
            a1 += taps[q] * buf[slot - q + ntap, 1]
    else:
        for q in range(slot + 1):
            a0 += taps[q] * buf[slot - q, 0]
            a1 += taps[q] * buf[slot - q, 1]
            a2 += taps[q] * buf[slot - q, 2]
            a3 += taps[q] * buf[slot - q, 3]
        for q in range(slot + 1, ntap):
            a0 += taps[q] * buf[slot - q + ntap, 0]
            a1 += taps[q] * buf[slot - q + ntap, 1]
            a2 += taps[q] * buf[slot - q + ntap, 2]
            a3 += taps[q] * buf[slot - q + ntap, 3]
        out[2] = a2
        out[3] = a3
    out[0] = a0
    out[1] = a1


@njit(cache=True, inline="always")
def _rotate(ph, rot, out):
    for k in range(_NPH):
        c = ph[k, 0] * rot[k, 0] - ph[k, 1] * rot[k, 1]
        s = ph[k, 1] * rot[k, 0] + ph[k, 0] * rot[k, 1]
        out[k, 0] = c
        out[k, 1] = s


@njit(cache=True)
def integrate_rk4(state0, prm, omegas, ca, sa, cwo, swo, cwi, swi, ccl, h, n_steps, resync_every,
                  p_start, p_every, n_p, taps, decim, s_start, n_s, d_start, d_stride, n_d, disp=False,
                  margin=CONTACT_MARGIN_M):
    """Fixed-step RK4 from t = 0 over ``n_steps`` steps of length ``h``.

    Records, at step indices i (t = i h):
      * Poincaré samples ``poinc[k]`` = (x, y, ẋ, ẏ, ẍ, ÿ) at i = p_start + k p_every, k < n_p;
      * sensor samples ``sens[k]`` = FIR-filtered (ẍ, ÿ) centred at i = s_start + k decim, k < n_s
        (zero-phase: taps[(L-1)/2] sits on the output instant), kept in a ring buffer of L samples; with ``disp``
        also the FIR-filtered displacements (x, y) in columns 2 and 3 (the accelerations' sums are unchanged);
      * dense samples ``dense[k]`` = (x, y, ẋ, ẏ, ẍ, ÿ) at i = d_start + k d_stride, k < n_d.
    The accelerations at step i are the first RK4 stage of step i, so recording costs no extra
    right-hand-side evaluation. Requires s_start >= (L-1)/2 and n_steps large enough for every
    requested sample (the Python wrapper guarantees both).
    """
    fast15 = prm[2] == 1.5
    inv_m = exact_inverse(prm[0])
    uo = prm[3]
    ui = prm[4]
    bc = ball_constants(ca, sa, cwo, swo, cwi, swi, uo, ui)
    ph = np.empty((_NPH, 2))
    ph_h = np.empty((_NPH, 2))
    ph_1 = np.empty((_NPH, 2))
    rot = np.empty((_NPH, 2))
    for k in range(_NPH):
        rot[k, 0] = math.cos(0.5 * h * omegas[k])
        rot[k, 1] = math.sin(0.5 * h * omegas[k])
    ntap = taps.shape[0]
    half = (ntap - 1) // 2
    nch = 4 if disp else 2
    buf = np.zeros((ntap, 4))              # ring buffer of (ẍ, ÿ[, x, y]) at the last L steps
    poinc = np.full((n_p, 6), np.nan)
    sens = np.full((n_s, nch), np.nan)
    dense = np.full((n_d, 6), np.nan)
    x = state0[0]
    y = state0[1]
    vx = state0[2]
    vy = state0[3]
    hh = 0.5 * h
    # the balls near contact and their reference point (see _near_balls): none yet, so the first test is a full one
    last = (U0, 0.0, 0.0, 0.0, np.inf)
    bounds = (margin, abs(omegas[0]), abs(ui) * abs(omegas[2]) + abs(uo) * abs(omegas[1]),
              np.max(np.abs(ccl)) + abs(uo) + abs(ui))
    # the next step index of each recording and of the phasor resync (counters: no integer division per step)
    kp = 0
    next_p = p_start if n_p > 0 else -1
    kd = 0
    next_d = d_start if n_d > 0 else -1
    ks = 0
    next_s = s_start + half if n_s > 0 else -1   # the step at which the window of output instant s_start completes
    next_sync = 0
    slot = -1
    for i in range(n_steps + 1):
        t = i * h
        if i == next_sync:
            next_sync += resync_every
            for k in range(_NPH):
                a = omegas[k] * t
                ph[k, 0] = math.cos(a)
                ph[k, 1] = math.sin(a)
        balls, last = _near_balls(x, y, t, ph, bc, ccl, last, bounds)
        ax1, ay1 = _accel(x, y, vx, vy, ph, bc, ccl, prm, fast15, inv_m,
                          balls)
        # --- recording at t = i h
        if i == next_p:
            _store_state(poinc[kp], x, y, vx, vy, ax1, ay1)
            kp += 1
            next_p = next_p + p_every if kp < n_p else -1
        if i == next_d:
            _store_state(dense[kd], x, y, vx, vy, ax1, ay1)
            kd += 1
            next_d = next_d + d_stride if kd < n_d else -1
        if n_s > 0:
            slot += 1
            if slot == ntap:
                slot = 0
            buf[slot, 0] = ax1
            buf[slot, 1] = ay1
            if disp:
                buf[slot, 2] = x
                buf[slot, 3] = y
            if i == next_s:                     # the window of output instant i − (L−1)/2 just completed
                _fir_at(taps, buf, slot, sens[ks], nch)
                ks += 1
                next_s = next_s + decim if ks < n_s else -1
        if i == n_steps:
            break
        # --- RK4 step from t to t + h
        _rotate(ph, rot, ph_h)
        _rotate(ph_h, rot, ph_1)
        x2 = x + hh * vx
        y2 = y + hh * vy
        vx2 = vx + hh * ax1
        vy2 = vy + hh * ay1
        balls, last = _near_balls(x2, y2, t + hh, ph_h, bc, ccl, last, bounds)
        ax2, ay2 = _accel(x2, y2, vx2, vy2, ph_h, bc, ccl, prm, fast15, inv_m,
                          balls)
        x3 = x + hh * vx2
        y3 = y + hh * vy2
        vx3 = vx + hh * ax2
        vy3 = vy + hh * ay2
        balls, last = _near_balls(x3, y3, t + hh, ph_h, bc, ccl, last, bounds)
        ax3, ay3 = _accel(x3, y3, vx3, vy3, ph_h, bc, ccl, prm, fast15, inv_m,
                          balls)
        x4 = x + h * vx3
        y4 = y + h * vy3
        vx4 = vx + h * ax3
        vy4 = vy + h * ay3
        balls, last = _near_balls(x4, y4, t + h, ph_1, bc, ccl, last, bounds)
        ax4, ay4 = _accel(x4, y4, vx4, vy4, ph_1, bc, ccl, prm, fast15, inv_m,
                          balls)
        x += h / 6.0 * (vx + 2.0 * vx2 + 2.0 * vx3 + vx4)
        y += h / 6.0 * (vy + 2.0 * vy2 + 2.0 * vy3 + vy4)
        vx += h / 6.0 * (ax1 + 2.0 * ax2 + 2.0 * ax3 + ax4)
        vy += h / 6.0 * (ay1 + 2.0 * ay2 + 2.0 * ay3 + ay4)
        for k in range(_NPH):
            ph[k, 0] = ph_1[k, 0]
            ph[k, 1] = ph_1[k, 1]
    return poinc, sens, dense
