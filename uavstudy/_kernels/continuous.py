"""Conflict detection in continuous time, for straight flight between samples (:ref:`methods-icdab-time-models`).

Beyond the paper, which checks distances at the samples only (section 3.3.1).
Between consecutive samples ``k`` and ``k + 1`` every UAV flies the straight
segment, at constant speed. For two UAVs over one interval the relative
position is then linear in the interval's parameter ``u`` in [0, 1],

    d(u) = d0 + u v,    v = d1 - d0,

so the squared distance ``|d(u)|^2 = |d0|^2 + 2u d0.v + u^2 |v|^2`` is a
quadratic, whose minimum has a closed form: at ``u* = -d0.v / |v|^2`` when that
lies inside (0, 1), else at an end. A pair conflicts in an interval when the
minimum is below the threshold (strict, as at the samples).

Numerical care: the two end values are computed exactly as the sample rule
computes them (same differences, same :func:`.grid._sq` order), and the
minimum taken is ``min(end values, interior value)``; so every conflict at a
sample is also one in the interval on either side of it, bit for bit. The
interior value is the squared norm of ``d0 + u* v`` (no cancellation-prone
``|d0|^2 - (d0.v)^2 / |v|^2``). Parallel motion (``v = 0``) and hovering
(zero-length segments) need no special case: the minimum is then at an end.

Where two UAVs are both in the airspace at a sample but share no interval --
one lands at the instant the other takes off (``active`` masks) -- that
instant is checked as at the samples, so the continuous-time check covers
the whole time both are present, and finds every pair the samples find.

Two implementations give the same events:

* ``brute`` -- every pair, every interval, in closed form: the reference;
* ``grid`` -- a broad phase over segment midpoints, then the closed form.
  Two UAVs whose segments come closer than the threshold ``r`` in an interval
  have midpoints closer than ``r + (L_i + L_j) / 2`` (``L``: the segment
  lengths), and along each axis ``c`` closer than ``r + (|D_ic| + |D_jc|) / 2
  <= r + D_c`` (``D_ic``: the segment's extent along the axis, ``D_c`` the
  largest of that interval), so a uniform grid in (x, y, z) with cells
  ``r + D_c`` wide along axis ``c``, one per interval, proposes every
  conflicting pair; the midpoints' distance then keeps those closer than
  ``r + (L_i + L_j) / 2``. Segments climb or descend little within one
  interval, so the cells in z are thin and few pairs are proposed.
"""
from __future__ import annotations

import numpy as np

from .cells import cell_runs, linear_cell_events
from .grid import _grid_keys, _sq

__all__ = ["segment_closest_approach"]


def segment_closest_approach(d0, d1):
    """Closest approach of a relative position that moves linearly from ``d0`` to ``d1``.

    For two UAVs flying straight between two samples, ``d0`` and ``d1`` are
    their relative positions (``p_j - p_i``) at the interval's ends.

    Parameters
    ----------
    d0, d1 : array_like, shape (..., 3)
        Relative position at the start and at the end of the interval, metres.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The smallest squared distance over the interval, shape (...), and the
        interval's parameter ``u`` in [0, 1] where it is reached (the earliest
        one when the distance is constant).

    Examples
    --------
    Two UAVs swap places through each other: 2 m apart at both samples, 0 m
    halfway.

    >>> sq, u = segment_closest_approach([[2.0, 0.0, 0.0]], [[-2.0, 0.0, 0.0]])
    >>> float(sq[0]), float(u[0])
    (0.0, 0.5)
    """
    d0 = np.asarray(d0, dtype=float)
    d1 = np.asarray(d1, dtype=float)
    shape = np.broadcast_shapes(d0.shape, d1.shape)
    d0 = np.broadcast_to(d0, shape).reshape(-1, 3)
    d1 = np.broadcast_to(d1, shape).reshape(-1, 3)
    sq, u = _closest(d0[:, 0], d0[:, 1], d0[:, 2], d1[:, 0], d1[:, 1], d1[:, 2])
    return sq.reshape(shape[:-1]), u.reshape(shape[:-1])


def _closest(d0x, d0y, d0z, d1x, d1y, d1z):
    """Smallest squared distance over the interval and its parameter (1-D arrays)."""
    sq0 = _sq(d0x, d0y, d0z)  # the sample rule's value at the start ...
    sq1 = _sq(d1x, d1y, d1z)  # ... and at the end
    best = np.minimum(sq0, sq1)
    u = np.where(sq1 < sq0, 1.0, 0.0)
    vx, vy, vz = d1x - d0x, d1y - d0y, d1z - d0z
    vv = _sq(vx, vy, vz)
    dv = d0x * vx + d0y * vy + d0z * vz
    inside = np.flatnonzero((dv < 0.0) & (-dv < vv))  # 0 < u* < 1; never with vv == 0
    if inside.size:
        uk = -dv[inside] / vv[inside]
        sqk = _sq(d0x[inside] + uk * vx[inside], d0y[inside] + uk * vy[inside],
                  d0z[inside] + uk * vz[inside])
        better = sqk < best[inside]
        best[inside[better]] = sqk[better]
        u[inside[better]] = uk[better]
    return best, u


def _segment_mask(act):
    """Intervals taking part: both end samples active (None: all)."""
    return None if act is None else act[:, :-1] & act[:, 1:]


def _empty():
    return np.zeros((0, 3), dtype=np.int64), np.zeros(0), np.zeros(0)


def _linear_brute(pos, thr, act):
    """Reference: every pair (i, j > i), every interval, in closed form.

    Returns
    -------
    (events, sq, u)
        Events ``(i, j, interval)``, the smallest squared distance and its
        interval parameter.
    """
    n, s, _ = pos.shape
    seg = _segment_mask(act)
    thr2 = thr * thr
    out, sqs, us = [], [], []
    for i in range(n - 1):
        d0 = pos[i + 1:, :-1] - pos[i, :-1]
        d1 = pos[i + 1:, 1:] - pos[i, 1:]
        sq, u = _closest(*(d[..., c].reshape(-1) for d in (d0, d1) for c in range(3)))
        hit = (sq < thr2).reshape(n - i - 1, s - 1)
        if seg is not None:
            hit &= seg[i + 1:] & seg[i]
        jj, kk = np.nonzero(hit)
        if jj.size:
            flat = jj * (s - 1) + kk
            out.append(np.column_stack([np.full(jj.size, i), jj + i + 1, kk]))
            sqs.append(sq[flat])
            us.append(u[flat])
    if not out:
        return _empty()
    return np.concatenate(out), np.concatenate(sqs), np.concatenate(us)


def _linear_grid(pos, thr, act):
    """Broad phase over segment midpoints (one grid per interval), then the closed form."""
    n, s, _ = pos.shape
    if n < 2:
        return _empty()
    p0, p1 = pos[:, :-1], pos[:, 1:]
    delta = [p1[..., c] - p0[..., c] for c in range(3)]
    length = np.sqrt(_sq(*delta))  # (n, s - 1)
    seg = _segment_mask(act)
    extent = [np.abs(d) if seg is None else np.where(seg, np.abs(d), 0.0) for d in delta]
    if seg is not None:
        length = np.where(seg, length, 0.0)
    # a hair wider than the bound, so rounding in the midpoints never skips a cell
    scale = float(np.abs(pos).max())
    cell_of = [(thr + e.max(axis=0)) * (1.0 + 1e-9) + 1e-12 * scale for e in extent]
    uav = np.repeat(np.arange(n, dtype=np.int64), s - 1)
    step = np.tile(np.arange(s - 1, dtype=np.int64), n)
    cols = [p0[..., c].reshape(-1) for c in range(3)] + [p1[..., c].reshape(-1) for c in range(3)]
    cols.append(0.5 * length.reshape(-1))
    if seg is not None:
        keep = seg.reshape(-1)
        uav, step, cols = uav[keep], step[keep], [c[keep] for c in cols]
    if uav.size < 2:
        return _empty()
    *ends, half = cols
    mid = [0.5 * (ends[c] + ends[c + 3]) for c in range(3)]
    key, offsets = _grid_keys(step, mid, [c[step] for c in cell_of])
    order = np.argsort(key)  # within a cell the order is free: the events are sorted later
    cells, starts, counts = cell_runs(key[order])
    ev, sq, u = linear_cell_events(
        cells, starts, counts, offsets, *(np.ascontiguousarray(m[order]) for m in mid),
        np.ascontiguousarray(half[order]), *(np.ascontiguousarray(e[order]) for e in ends),
        uav[order], step[order], float(thr), scale)
    return ev, sq, u


def _instant_events(pos, thr, act, sample_check):
    """Samples where two UAVs are both active but no interval is active for both.

    Two presences that meet at one instant (one UAV's last active sample is
    another's first) overlap there only; that instant is checked at the sample.
    ``sample_check`` is a same-sample detector ``(pos, thr, act) -> (i, j, k)``.
    """
    n, s, _ = pos.shape
    if act is None or n < 2:
        return _empty()
    seg = act[:, :-1] & act[:, 1:]
    before = np.zeros_like(act)
    before[:, 1:] = seg  # the interval ending at the sample is active
    after = np.zeros_like(act)
    after[:, :-1] = seg  # the interval starting at the sample is active
    cols = np.flatnonzero((act & ~(before & after)).any(axis=0))  # some UAV arrives or leaves
    if cols.size == 0:
        return _empty()
    ev = sample_check(np.ascontiguousarray(pos[:, cols]), thr, np.ascontiguousarray(act[:, cols]))
    if ev.shape[0] == 0:
        return _empty()
    i, j, k = ev[:, 0], ev[:, 1], cols[ev[:, 2]]
    alone = ~((before[i, k] & before[j, k]) | (after[i, k] & after[j, k]))
    i, j, k = i[alone], j[alone], k[alone]
    d = pos[j, k] - pos[i, k]
    sq = _sq(d[:, 0], d[:, 1], d[:, 2])
    last = k == s - 1  # the last sample is the end of the last interval
    step = np.where(last, k - 1, k)
    return np.column_stack([i, j, step]).astype(np.int64), sq, np.where(last, 1.0, 0.0)
