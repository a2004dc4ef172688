"""Compiled loops over a uniform grid's cells, the narrow phase of continuous-time detection.

Beyond the paper; :ref:`methods-icdab-time-models`. The broad phase of
:func:`.continuous._linear_grid` sorts the segments of every interval by
grid cell; these loops then meet each segment with the later segments of its
own cell and with every segment of half of its neighbour cells, and decide
each pair in closed form, without holding the candidate pairs in memory. The
arithmetic is that of :func:`.continuous._closest` and
:func:`.grid._sq`, term by term in the same order, so the events and
their distances are the same bits as the array code's. Compiled by numba
(cached on disk after the first call).
"""
from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["cell_runs", "linear_cell_events", "segment_min"]


def cell_runs(key_sorted: np.ndarray):
    """The distinct cells of sorted keys, with the first point and the count of each."""
    if key_sorted.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, empty
    first = np.flatnonzero(np.r_[True, key_sorted[1:] != key_sorted[:-1]])
    counts = np.diff(np.r_[first, key_sorted.size])
    return key_sorted[first], first.astype(np.int64), counts.astype(np.int64)


@njit(cache=True, nogil=True)
def _grow(arr, size):
    out = np.empty(2 * arr.size + size, arr.dtype)
    out[:arr.size] = arr
    return out


@njit(cache=True, nogil=True)
def segment_min(d0x, d0y, d0z, d1x, d1y, d1z):
    """Smallest squared distance of a relative position moving straight from ``d0`` to ``d1``.

    The closed form of :func:`.continuous._closest`, term by term (the same
    bits): the end values, and the interior minimum where ``0 < u* < 1``.
    Returns the squared distance and the interval's parameter ``u`` there.
    """
    sq0 = d0x * d0x + d0y * d0y + d0z * d0z
    sq1 = d1x * d1x + d1y * d1y + d1z * d1z
    best = min(sq0, sq1)
    u = 1.0 if sq1 < sq0 else 0.0
    vx, vy, vz = d1x - d0x, d1y - d0y, d1z - d0z
    vv = vx * vx + vy * vy + vz * vz
    dv = d0x * vx + d0y * vy + d0z * vz
    if dv < 0.0 and -dv < vv:
        uk = -dv / vv
        ex, ey, ez = d0x + uk * vx, d0y + uk * vy, d0z + uk * vz
        sqk = ex * ex + ey * ey + ez * ez
        if sqk < best:
            best, u = sqk, uk
    return best, u


@njit(cache=True, nogil=True)
def _pair(a, b, mx, my, mz, half, x0, y0, z0, x1, y1, z1, thr, thr2, hair, scale):
    """Closest approach of segments ``a`` and ``b`` when their midpoints pass the reach test."""
    reach = (thr + half[a] + half[b]) * hair + 1e-12 * scale
    dx, dy, dz = mx[b] - mx[a], my[b] - my[a], mz[b] - mz[a]
    if not dx * dx + dy * dy + dz * dz < reach * reach:
        return False, 0.0, 0.0
    best, u = segment_min(x0[b] - x0[a], y0[b] - y0[a], z0[b] - z0[a],
                          x1[b] - x1[a], y1[b] - y1[a], z1[b] - z1[a])
    return best < thr2, best, u


@njit(cache=True, nogil=True)
def linear_cell_events(cells, starts, counts, offsets, mx, my, mz, half, x0, y0, z0, x1, y1,
                       z1, uav, step, thr, scale):
    """Every pair of segments in the same interval closer than ``thr``, cell by cell.

    Parameters
    ----------
    cells, starts, counts : numpy.ndarray of int
        The distinct cell keys (sorted), and the first point and count of
        each in the points sorted by key (:func:`cell_runs`).
    offsets : numpy.ndarray of int
        Key offsets of the half of the neighbour cells each cell looks at.
    mx, my, mz, half : numpy.ndarray
        Midpoint and half-length of each segment, in key order.
    x0, y0, z0, x1, y1, z1 : numpy.ndarray
        Its end points.
    uav, step : numpy.ndarray of int
        Its UAV and interval.
    thr : float
    scale : float
        The largest coordinate's size (the broad phase's hair of margin).

    Returns
    -------
    (i, j, k, sq, u)
        Events ``(i, j, interval)`` with ``i < j``, the smallest squared
        distance and its interval parameter; unsorted.
    """
    thr2 = thr * thr
    hair = 1.0 + 1e-9
    ev = np.empty((1024, 3), np.int64)
    sq = np.empty(1024)
    uu = np.empty(1024)
    m = 0
    nc = cells.size
    for o in range(-1, offsets.size):
        p = 0
        for c in range(nc):
            if o < 0:
                q = c
            else:
                want = cells[c] + offsets[o]
                while p < nc and cells[p] < want:
                    p += 1
                if p == nc:
                    break
                if cells[p] != want:
                    continue
                q = p
            for a in range(starts[c], starts[c] + counts[c]):
                first = a + 1 if o < 0 else starts[q]
                for b in range(first, starts[q] + counts[q]):
                    hit, s, u = _pair(a, b, mx, my, mz, half, x0, y0, z0, x1, y1, z1, thr,
                                      thr2, hair, scale)
                    if not hit:
                        continue
                    if m == sq.size:
                        ev = np.concatenate((ev, np.empty((ev.shape[0], 3), np.int64)))
                        sq, uu = _grow(sq, 0), _grow(uu, 0)
                    ev[m, 0] = min(uav[a], uav[b])
                    ev[m, 1] = max(uav[a], uav[b])
                    ev[m, 2] = step[a]
                    sq[m], uu[m] = s, u
                    m += 1
    return ev[:m], sq[:m], uu[:m]
