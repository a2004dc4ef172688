"""The separation of a flight, checked on the true state at every 50 Hz step (beyond the paper).

A pair of UAVs fails when, both taking part, their *true* distance falls
below ``2R`` at any instant, each flying straight between its positions at
consecutive steps of the autopilot (50 Hz): between two steps the relative
position is linear, so each step's smallest distance has a closed form, the
detection's own (:func:`uavstudy._kernels.cells.segment_min`). The check is
exact in continuous time for that motion; it never reads a measured
position. Under the ``absent`` ground rule a UAV takes part from its flown
launch to its landing, under ``present`` also as a point on its pad before
and where it landed after (:mod:`.tracked`).

*The candidate filter.* Checking every pair at every step would cost 50
times the 1 Hz check. Instead the clock is cut into *slabs* of
``slab_steps`` steps (0.5 s). Over a slab every UAV is replaced by the
chord between its positions at the slab's two bounds; no step's position
strays from its chord by more than the largest deviation ``delta`` found,
and since both are straight between steps that bound holds at every
instant. Two UAVs that come closer than ``r`` therefore have chords that
come closer than ``r + 2 delta``: the continuous-time detection of chapter 4
(:func:`uavstudy._kernels.continuous._linear_grid`, a grid broad phase and the
compiled closed form) on the slab bounds, at that threshold, proposes every
(pair, slab) that can hold such an instant, and a compiled loop measures
only those over their steps (:mod:`._check_kernel`).

*The closest approach.* Pairs closer than the reach ``r`` are found
exactly; when none is, the reach is doubled beyond ``2R`` until one is (up
to 64 m; beyond, the closest approach is reported as ``inf``).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._checks import choice, positive, positive_int
from .._display import SummaryDisplay
from ..paper import COLLISION_RADIUS

__all__ = ["FlightCheck", "check_tracked"]

_MAX_REACH = 64.0
_HAIR = 1e-9


@dataclass(frozen=True, eq=False, repr=False)
class FlightCheck(SummaryDisplay):
    """The separation of one flight at its 50 Hz steps (the module notes).

    Attributes
    ----------
    closest_m : float
        The closest approach of any two UAVs taking part together (``inf``:
        none within 64 m).
    closest_pair : tuple of int
        Its UAVs (``(-1, -1)`` without one).
    closest_s : float
        When, seconds on the flight's global clock.
    pairs : numpy.ndarray of int, shape (k, 2)
        Every pair found closer than ``reach_m``, ``i < j``, sorted.
    pair_min_m : numpy.ndarray, shape (k,)
        Each such pair's closest approach.
    collision_radius : float
    ground : str
    reach_m : float
        Every pair closer than this is in ``pairs``.
    n_candidates : int
        (Pair, slab) candidates the filter proposed, over every reach tried.
    seconds : float
    """

    closest_m: float
    closest_pair: tuple
    closest_s: float
    pairs: np.ndarray
    pair_min_m: np.ndarray
    collision_radius: float
    ground: str
    reach_m: float
    n_candidates: int
    seconds: float = 0.0

    @property
    def below_2r(self) -> np.ndarray:
        """Mask of :attr:`pairs` closer than ``2R``."""
        return self.pair_min_m < 2.0 * self.collision_radius

    @property
    def pairs_below_2r(self) -> np.ndarray:
        """The pairs closer than ``2R``, shape (k, 2)."""
        return self.pairs[self.below_2r]

    @property
    def n_pairs_below_2r(self) -> int:
        """How many pairs come closer than ``2R``."""
        return int(self.below_2r.sum())

    @property
    def depths_m(self) -> np.ndarray:
        """How far below ``2R`` each failing pair came: ``2R`` minus its closest approach."""
        return 2.0 * self.collision_radius - self.pair_min_m[self.below_2r]

    def _display_items(self) -> list:
        return [("closest (m)", self.closest_m), ("pairs below 2R", self.n_pairs_below_2r),
                ("ground", self.ground), ("candidates", self.n_candidates),
                ("seconds", self.seconds)]


def _slab_bounds(n_ticks: int, slab_steps: int) -> np.ndarray:
    b = np.arange(0, n_ticks, slab_steps, dtype=np.int64)
    if b[-1] != n_ticks - 1:
        b = np.r_[b, n_ticks - 1]
    if b.size < 2:  # a clock of one instant
        b = np.array([0, 0], dtype=np.int64)
    return b


def _slab_activity(flight, bounds: np.ndarray, present: bool) -> np.ndarray | None:
    """Bounds to keep per UAV: those of the slabs its flight meets, and the next one."""
    if present:
        return None
    k0 = flight.launch_tick
    k1 = flight.launch_tick + flight.n_steps
    nb = bounds.size - 1
    first = np.clip(np.searchsorted(bounds, k0, side="left") - 1, 0, nb - 1)
    last = np.clip(np.searchsorted(bounds, k1, side="right") - 1, 0, nb - 1)
    col = np.arange(bounds.size)[None, :]
    return (col >= first[:, None]) & (col <= last[:, None] + 1)


def check_tracked(flight, collision_radius: float = COLLISION_RADIUS, ground: str = "absent",
                  *, reach: float | None = None, slab_steps: int = 25) -> FlightCheck:
    """Check a flight's separation on its true state, exactly between its 50 Hz steps.

    Beyond the paper (the module notes).

    Parameters
    ----------
    flight : TrackedFlight
        From :func:`.tracked.fly_tracked`.
    collision_radius : float
        ``R``, metres; a pair fails below ``2R``.
    ground : {'absent', 'present'}
    reach : float, optional
        Find every pair closer than this, metres (default ``2R + 0.5``); at
        least ``2R``.
    slab_steps : int
        Steps per slab of the candidate filter (25: 0.5 s).

    Returns
    -------
    FlightCheck

    Examples
    --------
    Two hovers 0.8 m apart in calm air, in the air together from 2 s to 10 s:

    >>> from uavstudy.takeoff.tracked import fly_tracked
    >>> p = np.zeros((2, 11, 3)); p[:, :, 2] = 5.0; p[1, :, 0] = 0.8
    >>> c = check_tracked(fly_tracked(([0.0, 2.0], p, np.arange(11.0), [10.0, 10.0]), "calm"))
    >>> round(c.closest_m, 9), c.n_pairs_below_2r
    (0.8, 1)
    """
    from .._kernels.continuous import _linear_grid
    from ._check_kernel import pair_minima, slab_chords

    started = time.perf_counter()
    radius = positive(collision_radius, "collision_radius")
    ground = choice(ground, "ground", ("absent", "present"))
    present = ground == "present"
    steps = positive_int(slab_steps, "slab_steps")
    r = 2.0 * radius + 0.5 if reach is None else max(positive(reach, "reach"), 2.0 * radius)
    bounds = _slab_bounds(flight.n_ticks, steps)
    ends, delta = slab_chords(flight.positions, flight.start, flight.launch_tick,
                              flight.n_steps, bounds)
    act = _slab_activity(flight, bounds, present)
    n_candidates = 0
    while True:
        threshold = (r + 2.0 * delta) * (1.0 + _HAIR) + _HAIR
        events, _, _ = _linear_grid(ends, threshold, act)
        n_candidates += int(events.shape[0])
        best, when = pair_minima(np.ascontiguousarray(events), flight.positions, flight.start,
                                 flight.launch_tick, flight.n_steps, bounds, present)
        keep = best < r * r
        if keep.any() or r >= _MAX_REACH:
            break
        r = min(_MAX_REACH, 2.0 * radius + 2.0 * (r - 2.0 * radius))
    ev, sq, at = events[keep, :2], best[keep], when[keep]
    if ev.shape[0]:
        order = np.lexsort((sq, ev[:, 1], ev[:, 0]))
        ev, sq, at = ev[order], sq[order], at[order]
        first = np.r_[True, np.any(ev[1:] != ev[:-1], axis=1)]
        pairs, pair_sq, pair_at = ev[first], sq[first], at[first]
        k = int(np.argmin(pair_sq))
        closest, closest_pair = float(np.sqrt(pair_sq[k])), tuple(int(x) for x in pairs[k])
        closest_s = float((flight.origin_tick + pair_at[k]) * flight.time_step)
    else:
        pairs, pair_sq = np.zeros((0, 2), dtype=np.int64), np.zeros(0)
        closest, closest_pair, closest_s = float("inf"), (-1, -1), float("nan")
    return FlightCheck(closest, closest_pair, closest_s, pairs, np.sqrt(pair_sq), radius,
                       ground, float(r), n_candidates, time.perf_counter() - started)
