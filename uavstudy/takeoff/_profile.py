"""The climb-first profile's curves and its clock: quintics, their limits, their samples.

Beyond the paper; the private helpers of :mod:`.climb` (the module notes there say what
the profile is). :func:`_within_limits` checks a join's speed, acceleration and jerk at
400 points (one matrix product per derivative), :func:`_fine_clock` lays out the stated
time grid and :func:`_positions` samples every UAV's profile on it.
"""
from __future__ import annotations

import numpy as np

_CHECK_POINTS = 400
_SPARE = 0.99
_CHUNK = 4096  # UAVs handled at once


def _quintic(p0, v0, a0, p1, v1, a1, duration):
    """Coefficients ``c[k]`` (k = 0..5, each (..., 3)) of the quintic in ``u = t / duration``."""
    T = duration[..., None]
    c0, c1, c2 = p0, v0 * T, 0.5 * a0 * T * T
    P = p1 - (c0 + c1 + c2)
    V = v1 * T - (c1 + 2.0 * c2)
    A = a1 * T * T - 2.0 * c2
    return np.stack([c0, c1, c2, 10 * P - 4 * V + 0.5 * A, -15 * P + 7 * V - A,
                     6 * P - 3 * V + 0.5 * A])


def _basis_matrices(points: int = _CHECK_POINTS):
    """``M[d]`` (points, 6): the d-th derivative in ``u`` of ``u^k`` at ``points`` values."""
    u = np.linspace(0.0, 1.0, points)
    out = []
    for d in range(4):
        m = np.zeros((points, 6))
        for k in range(d, 6):
            m[:, k] = float(np.prod(np.arange(k - d + 1, k + 1))) * u ** (k - d)
        out.append(m)
    return out


_M = _basis_matrices()


def _within_limits(c, duration, lim, ground) -> np.ndarray:
    """Whether each join (coefficients (6, q, 3)) keeps the trackable limits and its ground."""
    ok = np.ones(duration.size, dtype=bool)
    for lo in range(0, duration.size, _CHUNK):
        sl = slice(lo, lo + _CHUNK)
        cc, T = c[:, sl], duration[sl]
        d = [np.einsum("pk,kqc->qpc", _M[k], cc) / T[:, None, None] ** k for k in range(4)]
        p, v, a, j = d
        good = np.hypot(v[..., 0], v[..., 1]).max(axis=-1) <= _SPARE * lim["horizontal_speed"]
        good &= np.abs(v[..., 2]).max(axis=-1) <= _SPARE * lim["vertical_speed"]
        good &= (np.hypot(a[..., 0], a[..., 1]).max(axis=-1)
                 <= _SPARE * lim["horizontal_acceleration"])
        good &= a[..., 2].max(axis=-1) <= _SPARE * lim["climb_acceleration"]
        good &= (-a[..., 2]).max(axis=-1) <= _SPARE * lim["descent_acceleration"]
        good &= np.hypot(j[..., 0], j[..., 1]).max(axis=-1) <= _SPARE * lim["horizontal_jerk"]
        good &= np.abs(j[..., 2]).max(axis=-1) <= _SPARE * lim["vertical_jerk"]
        good &= p[..., 2].min(axis=-1) >= ground[sl] - 1e-9
        ok[sl] = good
    return ok


def _exact(swarm) -> bool:
    from ..data import has_waypoints

    return swarm.metadata.get("generator") == "minjerk" and has_waypoints(swarm)


def _path_state(swarm, uavs: np.ndarray, index: int, dt: float):
    """Position, velocity and acceleration of the paths of ``uavs`` at sample ``index``.

    Exact for a minimum-jerk set that knows its waypoints; otherwise central
    differences of the samples.
    """
    from ..data import minimum_jerk_basis

    p = swarm.positions[uavs]
    if _exact(swarm):
        out = [p[:, index]]
        for d in (1, 2):
            B = minimum_jerk_basis(swarm.time_points, [swarm.times[index]], d)[0]
            out.append(np.einsum("w,nwc->nc", B, swarm.waypoints[uavs]))
        return out
    return [p[:, index], (p[:, index + 1] - p[:, index - 1]) / (2 * dt),
            (p[:, index + 1] - 2 * p[:, index] + p[:, index - 1]) / (dt * dt)]


def _kept_positions(swarm, uav: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The data's path of each ``uav[e]`` at its clock time ``t[e]`` (from 0), continuous.

    Exact minimum jerk where the set knows its waypoints, otherwise straight
    between its samples; at a sample, the sample itself.
    """
    from ..data import minimum_jerk_basis

    clock = swarm.times - swarm.times[0]
    m = clock.size
    k = np.clip(np.searchsorted(clock, t, side="right") - 1, 0, m - 2)
    frac = np.clip((t - clock[k]) / (clock[k + 1] - clock[k]), 0.0, 1.0)
    p = swarm.positions
    out = p[uav, k] + frac[:, None] * (p[uav, k + 1] - p[uav, k])
    on_sample = np.abs(frac) < 1e-9
    out[on_sample] = p[uav[on_sample], k[on_sample]]
    last = frac > 1.0 - 1e-9
    out[last] = p[uav[last], k[last] + 1]
    between = ~on_sample & ~last
    if np.any(between) and _exact(swarm):
        keys, inv = np.unique(t[between], return_inverse=True)
        B = minimum_jerk_basis(swarm.time_points, swarm.times[0] + keys, 0)
        out[between] = np.einsum("qw,qwc->qc", B[inv], swarm.waypoints[uav[between]])
    return out


def _fine_clock(flight_k, k_up, k_dn, q: int) -> np.ndarray:
    """The clock as counts of the fine step: every data sample, and the joins' windows."""
    end = int(flight_k.max()) * q
    steps = np.zeros(end + 2, dtype=np.int64)  # a difference array of the windows
    steps[0] += 1
    steps[int(k_up.max()) * q + 1] -= 1
    np.add.at(steps, (flight_k - k_dn) * q, 1)
    np.add.at(steps, flight_k * q + 1, -1)
    inside = np.cumsum(steps)[:end + 1] > 0
    return np.flatnonzero(inside | (np.arange(end + 1) % q == 0))


def _times(clock, fine, q: int, step: float) -> np.ndarray:
    """Seconds of the fine counts: the data's own sample times where they fall on one."""
    k, r = np.divmod(fine, q)
    return np.where(r == 0, clock[k], clock[k] + r * step)


def _rise(pad, h, t_climb, coef, join_dur, tau):
    """The climb and the join at flight times ``tau`` seconds after launch, one row each.

    ``pad`` (e, 3), ``coef`` (6, e, 3), ``join_dur`` (e,) and ``tau`` (e,).
    The same curves give the join and the descent at ``tau`` seconds before
    touch-down, with the landing join's coefficients (the descent is the
    climb run backwards).
    """
    climbing = tau <= t_climb
    u = np.clip(tau / t_climb, 0.0, 1.0) if t_climb > 0 else np.zeros_like(tau)
    out = pad.copy()
    out[:, 2] += h * (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5)
    s = np.clip((tau - t_climb) / join_dur, 0.0, 1.0)[:, None]
    join = coef[5]
    for k in range(4, -1, -1):  # Horner
        join = join * s + coef[k]
    return np.where(climbing[:, None], out, join)


def _positions(swarm, t, fine, q, h, t_climb, dt, k_up, k_dn, kept_lo, flight_k, c_up, c_dn):
    """Every UAV's profile at the clock ``t`` (counts ``fine`` of the fine step)."""
    pos = swarm.positions
    n, m = pos.shape[0], t.size
    pad, dest = pos[:, 0], pos[:, -1]
    clock = swarm.times - swarm.times[0]
    out = np.empty((n, m, 3))
    join_end = k_up * q  # in counts
    land_start = (flight_k - k_dn) * q
    end = flight_k * q
    dur_up, dur_dn = k_up * dt - t_climb, k_dn * dt - t_climb
    for lo in range(0, n, _CHUNK):
        rows = np.arange(lo, min(lo + _CHUNK, n))
        c = fine[None, :]
        head = c < join_end[rows, None]
        tail = (c > land_start[rows, None]) & (c < end[rows, None])
        after = c >= end[rows, None]
        block = out[rows[0]:rows[-1] + 1]
        r, col = np.nonzero(~head & ~tail & ~after)
        u = rows[r]
        # the data's clock time of a kept count: later by what the join saved
        kk, rr = np.divmod(fine[col] - (k_up[u] - kept_lo[u]) * q, q)
        block[r, col] = _kept_positions(swarm, u, clock[kk] + rr * (dt / q))
        r, col = np.nonzero(head)
        u = rows[r]
        block[r, col] = _rise(pad[u], h, t_climb, c_up[:, u], dur_up[u], t[col])
        r, col = np.nonzero(tail)
        u = rows[r]
        block[r, col] = _rise(dest[u], h, t_climb, c_dn[:, u], dur_dn[u],
                              flight_k[u] * dt - t[col])
        r, col = np.nonzero(after)
        block[r, col] = dest[rows[r]]
    return out


def _length(p, t, upto) -> np.ndarray:
    seg = np.sqrt((np.diff(p, axis=1) ** 2).sum(axis=-1))
    inside = t[None, 1:] <= upto[:, None] * (1 + 1e-12) + 1e-9
    return np.where(inside, seg, 0.0).sum(axis=1)


def _kept_length(pos, lo, hi) -> np.ndarray:
    seg = np.sqrt((np.diff(pos, axis=1) ** 2).sum(axis=-1))
    k = np.arange(seg.shape[1])[None, :]
    return np.where((k >= lo[:, None]) & (k < hi[:, None]), seg, 0.0).sum(axis=1)
