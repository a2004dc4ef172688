"""Compiled loops of the 50 Hz flight check (:mod:`.flight_check`): slab chords and pair minima.

Beyond the paper. A flight's true positions are kept from each UAV's launch
to its landing (:class:`.tracked.TrackedFlight`); a UAV's *extended* position
at a step is its pad before its launch and its landing point after its
landing. The closed form of each step's closest approach is the detection's
own (:func:`uavstudy._kernels.cells.segment_min`).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .._kernels.cells import segment_min

__all__ = ["pair_minima", "slab_chords"]


@njit(cache=True, nogil=True)
def _at(positions, start, k0, n, tick, c):
    """Coordinate ``c`` of a UAV's extended position at a step of the global clock."""
    local = tick - k0
    if local < 0:
        local = 0
    elif local > n:
        local = n
    return positions[start + local, c]


@njit(cache=True, nogil=True)
def slab_chords(positions, start, launch_tick, n_steps, bounds):
    """Each UAV's extended position at the slab bounds, and how far it strays from the chords.

    Returns
    -------
    (numpy.ndarray, float)
        The positions, shape (n, len(bounds), 3), and the largest distance of
        any step's extended position from the straight line (on the same
        clock) between its slab's two bound positions.
    """
    n = launch_tick.size
    nb = bounds.size
    ends = np.empty((n, nb, 3))
    worst = 0.0
    for i in range(n):
        s0, k0, ni = start[i], launch_tick[i], n_steps[i]
        for b in range(nb):
            for c in range(3):
                ends[i, b, c] = _at(positions, s0, k0, ni, bounds[b], c)
        for b in range(nb - 1):
            lo, hi = bounds[b], bounds[b + 1]
            if hi <= k0 or lo >= k0 + ni:
                continue  # on its pad, or landed, all through the slab: it does not stray
            span = hi - lo
            for k in range(lo + 1, hi):
                w = (k - lo) / span
                d2 = 0.0
                for c in range(3):
                    chord = ends[i, b, c] + w * (ends[i, b + 1, c] - ends[i, b, c])
                    e = _at(positions, s0, k0, ni, k, c) - chord
                    d2 += e * e
                if d2 > worst:
                    worst = d2
    return ends, math.sqrt(worst)


@njit(cache=True, nogil=True)
def pair_minima(events, positions, start, launch_tick, n_steps, bounds, present):
    """The smallest squared distance of each candidate (i, j, slab) over the slab's steps.

    Straight flight between consecutive steps, closed form per step; only
    the steps where both UAVs take part count (under ``present`` every step,
    at the extended positions). Two UAVs that share one instant only (one
    lands at the step the other launches) are measured at that instant.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Per event the smallest squared distance (``inf`` when the two never
        take part together in the slab) and the global step time of it, in
        steps (fractional: step plus ``u``).
    """
    m = events.shape[0]
    best = np.full(m, np.inf)
    when = np.full(m, -1.0)
    last_tick = bounds[bounds.size - 1]
    for e in range(m):
        i, j, s = events[e, 0], events[e, 1], events[e, 2]
        si, sj = start[i], start[j]
        ki, kj, ni, nj = launch_tick[i], launch_tick[j], n_steps[i], n_steps[j]
        lo, hi = bounds[s], bounds[s + 1]
        if not present:
            lo = max(lo, max(ki, kj))
            hi = min(hi, min(ki + ni, kj + nj))
        else:
            hi = min(hi, last_tick)
        if lo > hi:
            continue
        if lo == hi:
            dx = _at(positions, sj, kj, nj, lo, 0) - _at(positions, si, ki, ni, lo, 0)
            dy = _at(positions, sj, kj, nj, lo, 1) - _at(positions, si, ki, ni, lo, 1)
            dz = _at(positions, sj, kj, nj, lo, 2) - _at(positions, si, ki, ni, lo, 2)
            best[e] = dx * dx + dy * dy + dz * dz
            when[e] = lo
            continue
        d1x = _at(positions, sj, kj, nj, lo, 0) - _at(positions, si, ki, ni, lo, 0)
        d1y = _at(positions, sj, kj, nj, lo, 1) - _at(positions, si, ki, ni, lo, 1)
        d1z = _at(positions, sj, kj, nj, lo, 2) - _at(positions, si, ki, ni, lo, 2)
        for k in range(lo, hi):
            d0x, d0y, d0z = d1x, d1y, d1z
            d1x = _at(positions, sj, kj, nj, k + 1, 0) - _at(positions, si, ki, ni, k + 1, 0)
            d1y = _at(positions, sj, kj, nj, k + 1, 1) - _at(positions, si, ki, ni, k + 1, 1)
            d1z = _at(positions, sj, kj, nj, k + 1, 2) - _at(positions, si, ki, ni, k + 1, 2)
            sq, u = segment_min(d0x, d0y, d0z, d1x, d1y, d1z)
            if sq < best[e]:
                best[e] = sq
                when[e] = k + u
    return best, when
