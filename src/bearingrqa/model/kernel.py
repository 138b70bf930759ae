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
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bearingrqa._bits import U0, U1, cttz

# phasor slots: 0 cage, 1 outer waviness, 2 inner waviness, 3 shaft
_NPH = 4
MAX_BALLS = 64  # the balls' contact bits fit one uint64


@njit(cache=True, inline="always")
def _store_state(row, x, y, vx, vy, ax, ay):
    """Write (x, y, ẋ, ẏ, ẍ, ÿ) into one output row."""
    row[0] = x
    row[1] = y
    row[2] = vx
    row[3] = vy
    row[4] = ax
    row[5] = ay


@njit(cache=True, inline="always")
def _ball_geometry(ph, ca, sa, cwo, swo, cwi, swi, uo, ui, geo):
    """The per-ball terms at phasors ``ph`` = [cos θ_k, sin θ_k]: ``geo[0]`` = sin ψ_j, ``geo[1]`` = cos ψ_j,
    ``geo[2]`` = inner waviness w_i, ``geo[3]`` = outer waviness w_o (m). They depend on time alone, so RK4's
    stages 2 and 3 share one set, and stage 4's set is the next step's stage 1."""
    cth = ph[0, 0]
    sth = ph[0, 1]
    co = ph[1, 0]
    so = ph[1, 1]
    ci = ph[2, 0]
    si = ph[2, 1]
    for j in range(ca.shape[0]):
        geo[0, j] = sa[j] * cth + ca[j] * sth
        geo[1, j] = ca[j] * cth - sa[j] * sth
        geo[2, j] = ui * (swi[j] * ci + cwi[j] * si)
        geo[3, j] = uo * (swo[j] * co + cwo[j] * so)


@njit(cache=True, fastmath=False, inline="always")
def _accel(x, y, vx, vy, ph, geo, ccl, prm, fast15):
    """Accelerations (ẍ, ÿ) at state (x, y, ẋ, ẏ), ball terms ``geo`` (:func:`_ball_geometry`) and shaft
    phasor ``ph[3]``.

    Few balls touch at a time (1–3 of 26 in the study's sweep), so the contact test runs over all balls
    without a branch, into one bit per ball of a uint64 (at most ``MAX_BALLS`` = 64, checked by ``simulate``),
    and only the balls in contact are visited, in ball order: the forces add in the same order as in a loop
    that branches on each ball, so the same bits.
    """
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
    contact = U0
    for j in range(ccl.shape[0]):
        d = x * geo[0, j] + y * geo[1, j] - ccl[j] - geo[2, j] - geo[3, j]
        contact |= np.uint64(d > 0.0) << np.uint64(j)
    while contact != U0:
        j = cttz(contact)
        contact &= contact - U1
        spsi = geo[0, j]
        cpsi = geo[1, j]
        d = x * spsi + y * cpsi - ccl[j] - geo[2, j] - geo[3, j]   # the same expression: the same bits
        if fast15:
            q = stiff * d * math.sqrt(d)
        else:
            q = stiff * d**gamma
        qx += q * spsi
        qy += q * cpsi
    ax = (fx + unb * ph[3, 0] - cx * vx - qx) / m
    ay = (fy + unb * ph[3, 1] - cy * vy - qy) / m
    return ax, ay


@njit(cache=True, inline="always")
def _fir_at(taps, buf, slot):
    """The FIR output whose window ends at ring slot ``slot``: taps[q] meets the sample of step i − q, in slot
    (i − q) mod L, i.e. slots slot, slot − 1, …, 0, then L − 1, …, slot + 1 (two runs in the order q = 0 … L − 1, so
    no modulo per tap, and the sum's order is fixed)."""
    ntap = taps.shape[0]
    acc = 0.0
    for q in range(slot + 1):
        acc += taps[q] * buf[slot - q]
    for q in range(slot + 1, ntap):
        acc += taps[q] * buf[slot - q + ntap]
    return acc


@njit(cache=True, inline="always")
def _rotate(ph, rot, out):
    for k in range(_NPH):
        c = ph[k, 0] * rot[k, 0] - ph[k, 1] * rot[k, 1]
        s = ph[k, 1] * rot[k, 0] + ph[k, 0] * rot[k, 1]
        out[k, 0] = c
        out[k, 1] = s


@njit(cache=True)
def integrate_rk4(state0, prm, omegas, ca, sa, cwo, swo, cwi, swi, ccl, h, n_steps, resync_every,
                  p_start, p_every, n_p, taps, decim, s_start, n_s, d_start, d_stride, n_d, disp=False):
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
    uo = prm[3]
    ui = prm[4]
    geo = np.empty((4, ca.shape[0]))      # ball terms at t (stage 1)
    geo_h = np.empty((4, ca.shape[0]))    # at t + h/2 (stages 2 and 3)
    geo_1 = np.empty((4, ca.shape[0]))    # at t + h (stage 4; copied to geo for the next step)
    ph = np.empty((_NPH, 2))
    ph_h = np.empty((_NPH, 2))
    ph_1 = np.empty((_NPH, 2))
    rot = np.empty((_NPH, 2))
    for k in range(_NPH):
        rot[k, 0] = math.cos(0.5 * h * omegas[k])
        rot[k, 1] = math.sin(0.5 * h * omegas[k])
    ntap = taps.shape[0]
    half = (ntap - 1) // 2
    bufx = np.zeros(ntap)
    bufy = np.zeros(ntap)
    bufdx = np.zeros(ntap if disp else 1)
    bufdy = np.zeros(ntap if disp else 1)
    poinc = np.full((n_p, 6), np.nan)
    sens = np.full((n_s, 4 if disp else 2), np.nan)
    dense = np.full((n_d, 6), np.nan)
    x = state0[0]
    y = state0[1]
    vx = state0[2]
    vy = state0[3]
    hh = 0.5 * h
    for i in range(n_steps + 1):
        if i % resync_every == 0:
            t = i * h
            for k in range(_NPH):
                a = omegas[k] * t
                ph[k, 0] = math.cos(a)
                ph[k, 1] = math.sin(a)
            _ball_geometry(ph, ca, sa, cwo, swo, cwi, swi, uo, ui, geo)
        ax1, ay1 = _accel(x, y, vx, vy, ph, geo, ccl, prm, fast15)
        # --- recording at t = i h
        if n_p > 0 and i >= p_start and (i - p_start) % p_every == 0:
            k = (i - p_start) // p_every
            if k < n_p:
                _store_state(poinc[k], x, y, vx, vy, ax1, ay1)
        if n_d > 0 and i >= d_start and (i - d_start) % d_stride == 0:
            k = (i - d_start) // d_stride
            if k < n_d:
                _store_state(dense[k], x, y, vx, vy, ax1, ay1)
        if n_s > 0:
            slot = i % ntap
            bufx[slot] = ax1
            bufy[slot] = ay1
            if disp:
                bufdx[slot] = x
                bufdy[slot] = y
            ic = i - half                       # output instant whose window just completed
            if ic >= s_start and (ic - s_start) % decim == 0:
                k = (ic - s_start) // decim
                if k < n_s:
                    sens[k, 0] = _fir_at(taps, bufx, slot)
                    sens[k, 1] = _fir_at(taps, bufy, slot)
                    if disp:
                        sens[k, 2] = _fir_at(taps, bufdx, slot)
                        sens[k, 3] = _fir_at(taps, bufdy, slot)
        if i == n_steps:
            break
        # --- RK4 step from t to t + h
        _rotate(ph, rot, ph_h)
        _rotate(ph_h, rot, ph_1)
        _ball_geometry(ph_h, ca, sa, cwo, swo, cwi, swi, uo, ui, geo_h)
        _ball_geometry(ph_1, ca, sa, cwo, swo, cwi, swi, uo, ui, geo_1)
        x2 = x + hh * vx
        y2 = y + hh * vy
        vx2 = vx + hh * ax1
        vy2 = vy + hh * ay1
        ax2, ay2 = _accel(x2, y2, vx2, vy2, ph_h, geo_h, ccl, prm, fast15)
        x3 = x + hh * vx2
        y3 = y + hh * vy2
        vx3 = vx + hh * ax2
        vy3 = vy + hh * ay2
        ax3, ay3 = _accel(x3, y3, vx3, vy3, ph_h, geo_h, ccl, prm, fast15)
        x4 = x + h * vx3
        y4 = y + h * vy3
        vx4 = vx + h * ax3
        vy4 = vy + h * ay3
        ax4, ay4 = _accel(x4, y4, vx4, vy4, ph_1, geo_1, ccl, prm, fast15)
        x += h / 6.0 * (vx + 2.0 * vx2 + 2.0 * vx3 + vx4)
        y += h / 6.0 * (vy + 2.0 * vy2 + 2.0 * vy3 + vy4)
        vx += h / 6.0 * (ax1 + 2.0 * ax2 + 2.0 * ax3 + ax4)
        vy += h / 6.0 * (ay1 + 2.0 * ay2 + 2.0 * ay3 + ay4)
        for k in range(_NPH):
            ph[k, 0] = ph_1[k, 0]
            ph[k, 1] = ph_1[k, 1]
        for k in range(4):                  # a copy, not a swap of the arrays: ~10 % faster (aliasing)
            for j in range(ca.shape[0]):
                geo[k, j] = geo_1[k, j]
    return poinc, sens, dense
