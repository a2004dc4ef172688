"""The independent take-off checker's method, chunked for 10,000 UAVs (numpy and json only).

The method is that of ``tests/takeoff_checker.py`` (which compares every pair
and so needs n^2 work): it never imports uavstudy, reads ``launch.json`` and
``paths.npz`` alone, and checks every pair its own way.

1. *Dense resampling, instant by instant.* Every UAV is placed on one
   absolute clock with a step ``dt`` (linear interpolation on its own flight
   clock, only while it is in the air). A pair whose distance at every
   common grid instant is at least ``D + (v_i + v_j) dt`` (``v``: the UAVs'
   largest speeds between samples) cannot come closer than ``D`` between
   grid instants either. Instead of every pair, each instant's points are
   hashed into square columns ``D + 2 v_max dt`` wide in (x, y): a pair
   closer than that lies in the same or in adjacent columns, so only those
   pairs are measured. Pairs whose common flight is shorter than ``dt`` are
   kept, whatever their distance.
2. *Exact segment minima* for each pair kept (the tests' checker's
   ``exact_pair``): the two shifted clocks' breakpoints are merged, and on
   each piece the relative position is linear, with a closed-form smallest
   distance.

Memory grows with one instant's points and the pairs kept, never with n^2.

Use: ``check("DIR")`` -> dict (``closest_m``, ``closest_pair``,
``pairs_below``, ``n_examined``, ``threshold_m``).
"""
import os
import sys

import numpy as np

# the files are read, and each pair kept measured, exactly as the tests' independent checker
# does: this module adds only the chunked broad phase
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
from takeoff_checker import exact_pair, read  # noqa: E402


def _at(times, positions, uavs, tau):
    """Positions of ``uavs`` at their own flight times ``tau`` (straight between samples)."""
    k = np.clip(np.searchsorted(times, tau, side="right") - 1, 0, times.size - 2)
    w = ((tau - times[k]) / (times[k + 1] - times[k]))[:, None]
    a, b = positions[uavs, k], positions[uavs, k + 1]
    return a + w * (b - a)


def _column_pairs(xy, width):
    """Pairs of points in the same or adjacent (x, y) columns ``width`` wide (each once)."""
    c = np.floor(xy / width).astype(np.int64)
    c -= c.min(axis=0) - 1
    ny = int(c[:, 1].max()) + 2
    key = c[:, 0] * ny + c[:, 1]
    order = np.argsort(key, kind="stable")
    key = key[order]
    out = []
    # the column itself (later points) and four of its eight neighbours
    for dx, dy in ((0, 0), (1, -1), (1, 0), (1, 1), (0, 1)):
        want = key + dx * ny + dy
        lo = np.searchsorted(key, want, side="left")
        hi = np.searchsorted(key, want, side="right")
        if dx == 0 and dy == 0:
            lo = np.arange(key.size) + 1
        count = np.maximum(hi - lo, 0)
        if not count.any():
            continue
        a = np.repeat(np.arange(key.size), count)
        b = np.repeat(lo, count) + (np.arange(a.size) - np.repeat(np.cumsum(count) - count, count))
        out.append(np.column_stack([order[a], order[b]]))
    return np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)


def check(folder, dt=0.25, threshold=None, progress=None):
    """Check every pair of a schedule's UAVs (see the module notes)."""
    launch, flight, times, positions, thr = read(folder)
    if threshold is not None:
        thr = float(threshold)
    n = launch.size
    step = np.diff(positions, axis=1)
    speed = np.sqrt((step ** 2).sum(axis=-1)) / np.diff(times)[None, :]
    speed = np.where(times[None, :-1] < flight[:, None], speed, 0.0).max(axis=1)
    width = thr + 2.0 * float(speed.max()) * dt
    grid = np.arange(launch.min(), (launch + flight).max() + dt, dt)
    kept = []
    for k, t in enumerate(grid):
        tau = t - launch
        air = np.flatnonzero((tau >= 0) & (tau <= flight))
        if air.size < 2:
            continue
        p = _at(times, positions, air, tau[air])
        pairs = _column_pairs(p[:, :2], width)
        if pairs.size == 0:
            continue
        d = p[pairs[:, 1]] - p[pairs[:, 0]]
        i, j = air[pairs[:, 0]], air[pairs[:, 1]]
        near = np.sqrt((d * d).sum(axis=1)) < thr + (speed[i] + speed[j]) * dt
        i, j = np.minimum(i[near], j[near]), np.maximum(i[near], j[near])
        kept.append(i.astype(np.int64) * n + j)
        if progress and k % 200 == 0:
            progress(k, grid.size)
    # pairs whose common flight is shorter than dt (may share no grid instant)
    end = launch + flight
    order = np.argsort(launch, kind="stable")
    for i in range(n):
        lo = np.searchsorted(launch[order], end[i] - dt, side="left")
        hi = np.searchsorted(launch[order], end[i], side="right")
        js = order[lo:hi]
        js = js[js != i]
        if js.size:
            a = np.maximum(launch[i], launch[js])
            b = np.minimum(end[i], end[js])
            js = js[(b >= a) & (b - a < dt)]
            kept.append(np.minimum(i, js) * n + np.maximum(i, js))
    keys = np.unique(np.concatenate(kept)) if kept else np.zeros(0, dtype=np.int64)
    best, best_pair, below = np.inf, (-1, -1), []
    for key in keys.tolist():
        i, j = divmod(key, n)
        m = exact_pair(launch, flight, times, positions, i, j)
        if m < best:
            best, best_pair = m, (i, j)
        if m < thr:
            below.append((i, j))
    return {"closest_m": best, "closest_pair": best_pair, "pairs_below": below,
            "threshold_m": thr, "n_examined": int(keys.size)}
