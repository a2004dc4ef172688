"""The compiled loop of one UAV flown by the tracking autopilot (:mod:`.autopilot`).

Beyond the paper. Chapter 1's vehicle (:mod:`uavstudy.data.flight_model`:
the thrust-vector command and its saturations, the exact inner-loop
updates, the point mass with linear drag, the ground) stepped at its 50 Hz,
with the tracking autopilot's outer loop in front of it. The vehicle's
arithmetic is that of :func:`uavstudy.data.flight._integrate`, term by term,
so that with no acceleration feed-forward, no integral action and still air
this loop flies chapter 1's closed loop (``tests/test_autopilot.py`` holds
the two within 1e-9 m); its constants (the inner loops' matrices, the
limits) come from :func:`uavstudy.data.flight_model.flight_parameters` and
its building blocks. Compiled by numba, because a numpy loop over 10,000
steps of 500 UAVs costs about a second before any check.

The parameter vector ``prm`` (see :func:`.autopilot._kernel_parameters`):
``h, drag, kp, kv, ki, i_max, vmax_h, vmax_v, tan2_tilt, fz_min, fz_max,
a_T, b_T, g, phi00, phi01, phi10, phi11, gam0, gam1, sigma_loc, a_w,
sigma_n, sigma_b, a_b, ticks_per_fix``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["fly_uav"]


@njit(cache=True, nogil=True)
def _reference(coef, k, s, p, v, a):
    """Write position, velocity and acceleration of piece ``k`` at ``s`` into it."""
    for c in range(3):
        c0, c1, c2, c3 = coef[k, 0, c], coef[k, 1, c], coef[k, 2, c], coef[k, 3, c]
        p[c] = c0 + s * (c1 + s * (c2 + s * c3))
        v[c] = c1 + s * (2.0 * c2 + s * 3.0 * c3)
        a[c] = 2.0 * c2 + s * 6.0 * c3


@njit(cache=True, nogil=True)
def fly_uav(out, n_steps, phase, bk, coef, flight_s, ptimes, ppath, prm, wind_base, tick0, xi,
            wind_out):
    """Fly one UAV from rest on its pad for ``n_steps`` steps; write its true positions.

    Parameters
    ----------
    out : numpy.ndarray, shape (n_steps + 1, 3)
        Filled with the true position at every step, the launch first.
    n_steps : int
    phase : float
        The flight clock at the launch step, in [0, h): the launch step is the
        first at or after the commanded launch, and the reference runs on the
        commanded launch's clock.
    bk, coef : numpy.ndarray, shapes (K + 1,) and (K, 4, 3)
        The smooth reference: breakpoints on the flight clock and each piece's
        coefficients in ``s`` (time into the piece), constant first.
    flight_s : float
        After it the reference holds its end, at rest.
    ptimes, ppath : numpy.ndarray, shapes (m,) and (m, 3)
        The planned path (straight between samples), for the tracking error.
    prm : numpy.ndarray
        The loop's constants (module notes).
    wind_base : numpy.ndarray, shape (G, 3)
        Mean wind plus the shared gust at every fix of the global clock.
    tick0 : int
        The launch's step on the global clock (its first fix is ``tick0 //
        ticks_per_fix``).
    xi : numpy.ndarray, shape (R, 9)
        Standard normals of this UAV: local gust, navigation noise and
        navigation bias at each of its fixes (R = 0: none, a quiet air).
    wind_out : numpy.ndarray, shape (n_steps, 3) or (0, 3)
        When it has rows, the air's velocity of every step is written there
        (for a cross-check flown through the same air).

    Returns
    -------
    (float, float, bool)
        The largest and the summed squared distance to the planned path at
        the steps, and whether every position stayed finite.
    """
    h, drag, kp, kv, ki, i_max = prm[0], prm[1], prm[2], prm[3], prm[4], prm[5]
    vmax_h, vmax_v, tan2_tilt, fz_min, fz_max = prm[6], prm[7], prm[8], prm[9], prm[10]
    a_t, b_t, g = prm[11], prm[12], prm[13]
    phi00, phi01, phi10, phi11, gam0, gam1 = prm[14], prm[15], prm[16], prm[17], prm[18], prm[19]
    sig_loc, a_w, sig_n, sig_b, a_b = prm[20], prm[21], prm[22], prm[23], prm[24]
    tpf = int(prm[25])
    b_w = sig_loc * math.sqrt(1.0 - a_w * a_w)
    b_b = sig_b * math.sqrt(1.0 - a_b * a_b)
    noisy = xi.shape[0] > 0
    keep_wind = wind_out.shape[0] > 0

    p = ppath[0].copy()
    v = np.zeros(3)
    integ = np.zeros(3)
    roll = 0.0
    roll_rate = 0.0
    pitch = 0.0
    pitch_rate = 0.0
    thrust = g
    grounded = p[2] <= 0.0
    # this UAV's own air at its fixes r and r + 1: local gust, and the navigation error at r
    g0 = tick0 // tpf
    r = 0
    loc0 = np.zeros(3)
    loc1 = np.zeros(3)
    bias = np.zeros(3)
    nav = np.zeros(3)
    if noisy:
        for c in range(3):
            loc0[c] = sig_loc * xi[0, c]
            loc1[c] = a_w * loc0[c] + b_w * xi[1, c]
            bias[c] = sig_b * xi[0, 6 + c]
            nav[c] = bias[c] + sig_n * xi[0, 3 + c]
    for c in range(3):
        out[0, c] = p[c]
    kref = 0
    npiece = coef.shape[0]
    t_end = bk[npiece]
    kpath = 0
    npath = ptimes.size
    err_max = 0.0
    err_sq = 0.0
    ok = True
    vc = np.empty(3)
    f = np.empty(3)
    wind = np.empty(3)
    pr = np.empty(3)
    vr = np.empty(3)
    ar = np.empty(3)
    for j in range(n_steps):
        tau = j * h + phase
        # the reference at the step's start: a cubic piece, held at rest after the flight
        if tau >= flight_s:
            _reference(coef, npiece - 1, t_end - bk[npiece - 1], pr, vr, ar)
            for c in range(3):
                vr[c] = 0.0
                ar[c] = 0.0
        else:
            while kref < npiece - 1 and tau >= bk[kref + 1]:
                kref += 1
            _reference(coef, kref, tau - bk[kref], pr, vr, ar)
        # the air at this step: fixes held (navigation) or interpolated (gusts)
        tick = tick0 + j
        fix = tick // tpf
        while noisy and fix - g0 > r:
            r += 1
            for c in range(3):
                loc0[c] = loc1[c]
                loc1[c] = a_w * loc0[c] + b_w * xi[r + 1, c]
                bias[c] = a_b * bias[c] + b_b * xi[r, 6 + c]
                nav[c] = bias[c] + sig_n * xi[r, 3 + c]
        frac = (tick - fix * tpf) / tpf
        for c in range(3):
            wind[c] = ((1.0 - frac) * (wind_base[fix, c] + loc0[c])
                       + frac * (wind_base[fix + 1, c] + loc1[c]))
            if keep_wind:
                wind_out[j, c] = wind[c]
        # outer loop on the measured position: v_c = sat(v_r + k_p (p_r - p_meas))
        for c in range(3):
            vc[c] = kp * (pr[c] - (p[c] + nav[c])) + vr[c]
        speed2 = vc[0] * vc[0] + vc[1] * vc[1]
        if speed2 > vmax_h * vmax_h:
            scale = vmax_h / math.sqrt(speed2)
            vc[0] *= scale
            vc[1] *= scale
        vc[2] = min(max(vc[2], -vmax_v), vmax_v)
        # velocity loop with feed-forward: f = a_r + k_v (v_c - v) + k_i I + (c/m) v_c + g e3
        for c in range(3):
            f[c] = vc[c] * (kv + drag)
            f[c] -= kv * v[c]
            f[c] += ar[c]
            f[c] += ki * integ[c]
        f[2] += g
        if not grounded:
            for c in range(3):
                integ[c] += h * (vc[c] - v[c])
                lim = i_max / ki if ki > 0.0 else 0.0
                integ[c] = min(max(integ[c], -lim), lim)
        # chapter 1's thrust-vector geometry and its saturations
        f[2] = min(max(f[2], fz_min), fz_max)
        fh2 = f[0] * f[0] + f[1] * f[1]
        limit2 = tan2_tilt * f[2] * f[2]
        if fh2 > limit2:
            scale = math.sqrt(limit2 / fh2)
            f[0] *= scale
            f[1] *= scale
        den0 = math.sqrt(f[0] * f[0] + f[2] * f[2])
        roll_c = math.atan2(-f[1], den0)
        pitch_c = math.atan2(f[0], f[2])
        thrust_c = math.sqrt(den0 * den0 + f[1] * f[1])
        # inner loops, exact for the held commands
        roll, roll_rate = (phi00 * roll + phi01 * roll_rate + gam0 * roll_c,
                           phi10 * roll + phi11 * roll_rate + gam1 * roll_c)
        pitch, pitch_rate = (phi00 * pitch + phi01 * pitch_rate + gam0 * pitch_c,
                             phi10 * pitch + phi11 * pitch_rate + gam1 * pitch_c)
        thrust *= a_t
        thrust += b_t * thrust_c
        # translational dynamics, semi-implicit Euler
        sr, sp = math.sin(roll), math.sin(pitch)
        cr, cp = math.sqrt(1.0 - sr * sr), math.sqrt(1.0 - sp * sp)
        bz0, bz1, bz2 = cr * sp, -sr, cr * cp
        lift = thrust * bz2
        acc0 = bz0 * thrust - drag * (v[0] - wind[0])
        acc1 = bz1 * thrust - drag * (v[1] - wind[1])
        acc2 = bz2 * thrust - drag * (v[2] - wind[2]) - g
        vn0, vn1, vn2 = v[0] + h * acc0, v[1] + h * acc1, v[2] + h * acc2
        pn0, pn1, pn2 = p[0] + h * vn0, p[1] + h * vn1, p[2] + h * vn2
        hold = pn2 <= 0.0 or (grounded and lift <= g)
        if hold:
            pn0, pn1, pn2 = p[0], p[1], 0.0
            vn0, vn1, vn2 = 0.0, 0.0, 0.0
        p[0], p[1], p[2] = pn0, pn1, pn2
        v[0], v[1], v[2] = vn0, vn1, vn2
        grounded = hold
        out[j + 1, 0] = pn0
        out[j + 1, 1] = pn1
        out[j + 1, 2] = pn2
        # the distance to the planned path (straight between its samples) at this step
        tq = min((j + 1) * h + phase, flight_s)
        while kpath < npath - 2 and tq >= ptimes[kpath + 1]:
            kpath += 1
        u = (tq - ptimes[kpath]) / (ptimes[kpath + 1] - ptimes[kpath])
        e2 = 0.0
        for c in range(3):
            q = ppath[kpath, c] + u * (ppath[kpath + 1, c] - ppath[kpath, c])
            e2 += (p[c] - q) * (p[c] - q)
        err_sq += e2
        if e2 > err_max:
            err_max = e2
        if not (math.isfinite(pn0) and math.isfinite(pn1) and math.isfinite(pn2)):
            ok = False
            break
    return math.sqrt(err_max), err_sq, ok
