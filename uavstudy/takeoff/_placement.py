"""Compiled placement loops of the greedy planner: each UAV at its earliest safe launch.

Beyond the paper; the loops of :mod:`.greedy`, compiled by numba (cached on
disk after the first call). A UAV ``u`` must keep ``L_u - L_v`` outside
each of its open intervals ``(lo, hi)`` against every UAV ``v`` already
placed, i.e. ``L_u`` outside ``(L_v + lo, L_v + hi)``. Its earliest safe
time from ``t_min`` is the end of the connected union of those intervals
around ``t_min``: starting at ``t_min``, whenever an interval holds the
current time, the time jumps to that interval's end. Each jump stays inside
the union's component and the last time lies in no interval, so the result
is that component's end -- exactly one of the ``L_v + hi``, the same bits as
the sorted sweep of :func:`.greedy.earliest_launch`, whatever the order of
the intervals.

Under a ground rule where waiting UAVs count (:mod:`.ground`) an interval
may have no end (``u`` must launch before ``v`` passes its pad): when the
component around ``t_min`` has none, :func:`greedy` places the UAV at the
latest safe time at or before ``t_min`` instead (:func:`place_before`, the
start of that component: one of the ``L_v + lo``), and the schedule starts
earlier. Without such intervals the search never looks back, and its
results are those it gave before.
"""
from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["compact", "greedy", "place", "place_before"]


@njit(cache=True, nogil=True)
def place(indptr, other, lo, hi, u, launch, placed, t_min):
    """Earliest ``t >= t_min`` safe for UAV ``u`` against the UAVs ``placed``."""
    t = t_min
    moved = True
    while moved:
        moved = False
        for e in range(indptr[u], indptr[u + 1]):
            v = other[e]
            if not placed[v]:
                continue
            base = launch[v]
            if base + lo[e] < t and base + hi[e] > t:
                t = base + hi[e]
                moved = True
    return t


@njit(cache=True, nogil=True)
def place_before(indptr, other, lo, hi, u, launch, placed, t_max):
    """Latest ``t <= t_max`` safe for UAV ``u`` against the UAVs ``placed`` (-inf: none)."""
    t = t_max
    moved = True
    while moved:
        moved = False
        for e in range(indptr[u], indptr[u + 1]):
            v = other[e]
            if not placed[v]:
                continue
            base = launch[v]
            if base + lo[e] < t and base + hi[e] > t:
                t = base + lo[e]
                moved = True
    return t


@njit(cache=True, nogil=True)
def greedy(indptr, other, lo, hi, order, cap):
    """Place the UAVs in ``order``; returns the launch times and the first UAV over ``cap``.

    Each UAV goes to its earliest safe time from 0, or, when no time from 0
    is safe, to its latest safe time before 0 (module notes). The second
    value is -1 when the take-off lasts at most ``cap``; else the launch
    times are complete up to that UAV, which holds the time it got (infinite
    when none is safe).
    """
    n = indptr.size - 1
    launch = np.zeros(n)
    placed = np.zeros(n, dtype=np.bool_)
    first, last = 0.0, 0.0
    for u in order:
        t = place(indptr, other, lo, hi, u, launch, placed, 0.0)
        if t == np.inf:
            t = place_before(indptr, other, lo, hi, u, launch, placed, 0.0)
        launch[u] = t
        if not np.isfinite(t):
            return launch, u
        first, last = min(first, t), max(last, t)
        if not last - first <= cap:
            return launch, u
        placed[u] = True
    return launch - first, -1


@njit(cache=True, nogil=True)
def compact(indptr, other, lo, hi, launch, by_latest):
    """Each UAV in ``by_latest`` to its earliest time against all others, never later.

    Returns the schedule shifted so that its first launch is at 0.
    """
    out = launch.copy()
    everyone = np.ones(out.size, dtype=np.bool_)
    for u in by_latest:
        everyone[u] = False
        t = place(indptr, other, lo, hi, u, out, everyone, 0.0)
        if t < out[u]:
            out[u] = t
        everyone[u] = True
    return out - out.min()
