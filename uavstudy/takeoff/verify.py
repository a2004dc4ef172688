"""Is a take-off schedule safe? An exact check in continuous time, and under launch errors.

Beyond the paper. Two UAVs of a :class:`.TakeoffSchedule` conflict when, both
in the air, they come closer than the threshold ``D = 2R + margin``, each
flying straight between its samples on its own clock shifted by its launch
time. Over the time two segments are flown together their relative position
is linear, so the closest approach has a closed form
(:func:`uavstudy._kernels.continuous.segment_closest_approach`): merging the two
shifted clocks' breakpoints piece by piece is exactly what taking every pair
of segments that are flown at a common instant does.

The broad phase works in space and time (:func:`._segments.spacetime_pairs`):
only segments in the air within the same few seconds, close in space, are
paired, slab by slab along the schedule's clock. So the check needs no
quadratic memory: its cost grows with the number of close segment pairs.

Ground rules (:mod:`.ground`): under ``"present"`` or ``"occupied"`` a
waiting or landed UAV is also an obstacle, its column above its pad (or its
destination). Every segment of a flight that comes near another UAV's column
is cut to the part flown while that UAV waits (before its launch) or has
landed (after its landing), and the distance of that straight piece to the
column has a closed form (:func:`.ground.column_distance`).

Launch errors: with a tolerance ``T``, every UAV may launch anywhere within
``T`` of its time, so a pair's shift may move by up to ``2T``. A pair is safe
under the tolerance when none of its shifts in ``[s - 2T, s + 2T]`` is
forbidden: segments in the air within ``2T`` of each other are paired, and
each pair's exact interval of forbidden shifts
(:func:`._kernel.forbidden_interval`) is tested against that window.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._checks import real
from .._display import SummaryDisplay
from ._kernel import closest_at_shift, forbidden_interval
from ._segments import air_segments, spacetime_pairs
from .ground import column_distance, column_windows, ground_rule, ground_windows
from .schedule import TakeoffSchedule

__all__ = ["ScheduleCheck", "verify_takeoff"]

_GROUND_WORDS = {
    "absent": "each UAV in the air from its launch to its landing",
    "present": "each UAV in the air from its launch to its landing and, while it waits or "
               "after it lands, a point on its pad or destination",
    "occupied": "each UAV in the air from its launch to its landing and, while it waits or "
                "after it lands, an obstacle: the column above its pad or destination, kept "
                "2R + margin from",
}


@dataclass(frozen=True, eq=False, repr=False)
class ScheduleCheck(SummaryDisplay):
    """The continuous-time check of a take-off schedule.

    Attributes
    ----------
    threshold_m : float
        The distance checked, ``2R + margin``.
    launch_tolerance_s : float
        The launch errors checked, seconds (0: the schedule as planned).
    reach_m : float
        Pairs closer than this were all examined: :attr:`closest_m` is exact
        when it is below it (else it is ``inf``).
    closest_m : float
        Smallest distance between two UAVs in the air, metres.
    closest_pair : tuple of int
        The two UAVs (``(-1, -1)`` when none came within :attr:`reach_m`).
    closest_time_s : float
        When, seconds on the schedule's clock (NaN when none).
    pairs_below : numpy.ndarray, shape (p, 2)
        Pairs closer than the threshold as planned.
    pairs_unsafe_within_tolerance : numpy.ndarray, shape (q, 2)
        Pairs with a forbidden shift within ``2T`` of theirs (includes
        :attr:`pairs_below`; equal to it when ``T = 0``).
    n_segment_pairs : int
        Pairs of segments examined by the closed form.
    seconds : float
        Wall time of the check.
    ground : str
        The ground rule checked (:mod:`.ground`).
    occupied_height_m : float or None
        The height of a grounded UAV's column (None under ``"absent"``).
    closest_ground_m : float
        Smallest distance of a flying UAV to a grounded UAV's column (``inf``
        under ``"absent"``, or when none came within :attr:`reach_m`).
    """

    threshold_m: float
    launch_tolerance_s: float
    reach_m: float
    closest_m: float
    closest_pair: tuple
    closest_time_s: float
    pairs_below: np.ndarray
    pairs_unsafe_within_tolerance: np.ndarray
    n_segment_pairs: int
    seconds: float
    ground: str = "absent"
    occupied_height_m: float | None = None
    closest_ground_m: float = np.inf

    @property
    def n_pairs_below_threshold(self) -> int:
        """Pairs closer than the threshold, as planned."""
        return int(self.pairs_below.shape[0])

    @property
    def safe(self) -> bool:
        """No pair closer than the threshold, in continuous time, as planned."""
        return self.n_pairs_below_threshold == 0

    @property
    def safe_within_tolerance(self) -> bool:
        """No pair closer than the threshold for any launch errors within the tolerance."""
        return int(self.pairs_unsafe_within_tolerance.shape[0]) == 0

    def summary(self) -> dict:
        """A JSON-able record of the check."""
        out = {"threshold_m": self.threshold_m, "launch_tolerance_s": self.launch_tolerance_s,
               "closest_planned_m": None if not np.isfinite(self.closest_m) else self.closest_m,
               "closest_planned_pair": list(self.closest_pair),
               "closest_planned_time_s": None if not np.isfinite(self.closest_time_s)
               else self.closest_time_s,
               "n_pairs_below_threshold": self.n_pairs_below_threshold,
               "safe_as_planned": self.safe,
               "n_pairs_unsafe_within_tolerance":
                   int(self.pairs_unsafe_within_tolerance.shape[0]),
               "safe_as_planned_within_tolerance": self.safe_within_tolerance,
               "checked": "as planned, in continuous time, straight flight between samples, "
                          + _GROUND_WORDS[self.ground], "verification_s": self.seconds}
        if self.ground != "absent":
            out["occupied_height_m"] = self.occupied_height_m
            out["closest_ground_m"] = (None if not np.isfinite(self.closest_ground_m)
                                       else self.closest_ground_m)
        return out

    def _display_items(self) -> list:
        return [("safe as planned", self.safe), ("ground", self.ground),
                ("closest_m", self.closest_m),
                ("n_pairs_below_threshold", self.n_pairs_below_threshold),
                ("threshold_m", self.threshold_m), ("launch_tolerance_s", self.launch_tolerance_s),
                ("safe_within_tolerance", self.safe_within_tolerance)]


def verify_takeoff(schedule: TakeoffSchedule, threshold: float | None = None,
                   launch_tolerance: float | None = None, *,
                   reach: float | None = None, ground=None,
                   occupied_height: float | None = None) -> ScheduleCheck:
    """Check a take-off schedule in continuous time, exactly (see the module notes).

    Parameters
    ----------
    schedule : TakeoffSchedule
    threshold : float, optional
        Distance to keep, metres (default: the schedule's ``2R + margin``).
    launch_tolerance : float, optional
        Launch errors to check, seconds (default: the schedule's tolerance).
    reach : float, optional
        Examine every pair closer than this, metres (default ``1.5 x
        threshold``), so that the closest approach is exact below it.
    ground, occupied_height : optional
        The ground rule to check (default: the schedule's,
        ``settings["ground"]``, and its ``occupied_height_m``).

    Returns
    -------
    ScheduleCheck

    Examples
    --------
    Two UAVs on one pad climbing 1 m/s: launched 1.2 s apart they keep 1.2 m.

    >>> p = np.zeros((2, 5, 3)); p[:, :, 2] = np.arange(5.0)
    >>> s = TakeoffSchedule([0.0, 1.2], p, np.arange(5.0), [4.0, 4.0], "example")
    >>> c = verify_takeoff(s)
    >>> c.safe, round(c.closest_m, 6)
    (True, 1.2)
    >>> verify_takeoff(s, launch_tolerance=0.3).safe_within_tolerance
    False
    """
    started = time.perf_counter()
    thr = schedule.threshold_m if threshold is None else real(threshold, "threshold",
                                                              minimum=0.0, strict_minimum=True)
    tol = schedule.launch_tolerance_s if launch_tolerance is None else real(
        launch_tolerance, "launch_tolerance", minimum=0.0)
    reach = 1.5 * thr if reach is None else max(real(reach, "reach", minimum=0.0), thr)
    n = schedule.n_uavs
    seg = air_segments(schedule.positions, schedule.times, schedule.flight_s)
    vel = (seg.p1 - seg.p0) / seg.duration[:, None]
    launch = schedule.launch_s
    best = (np.inf, -1, -1, np.nan)
    below, unsafe = [], []
    examined = 0
    for a, b in spacetime_pairs(seg, launch, reach, 2.0 * tol):
        swap = seg.uav[a] > seg.uav[b]
        a, b = np.where(swap, b, a), np.where(swap, a, b)
        i, j = seg.uav[a], seg.uav[b]
        shift = launch[j] - launch[i]
        args = (seg.start[a], seg.duration[a], seg.p0[a], vel[a],
                seg.start[b], seg.duration[b], seg.p0[b], vel[b])
        sq, tau, ok = closest_at_shift(*args, shift)
        examined += a.size
        sq = np.where(ok, sq, np.inf)
        k = int(np.argmin(sq)) if sq.size else 0
        if sq.size and sq[k] < best[0]:
            best = (float(sq[k]), int(i[k]), int(j[k]), float(launch[i[k]] + tau[k]))
        hit = sq < thr * thr
        below.append(i[hit] * n + j[hit])
        if tol > 0.0:
            lo, hi, okf = forbidden_interval(*args, thr)
            bad = okf & (lo < shift + 2.0 * tol) & (hi > shift - 2.0 * tol)
            unsafe.append(i[bad] * n + j[bad])
    if ground is None:
        rule = ground_rule(schedule.settings.get("ground", "absent"),
                           schedule.settings.get("occupied_height_m"))
    else:
        rule = ground_rule(ground, occupied_height)
    closest_ground = np.inf
    if rule.grounded_count:
        g_below, g_unsafe, closest_ground, count = _grounded(schedule, thr, tol, reach, rule)
        below.append(g_below)
        unsafe.append(g_unsafe)
        examined += count
    pairs_below = _pairs(below, n)
    pairs_tol = _pairs(unsafe + below, n) if tol > 0.0 else pairs_below
    closest = float(np.sqrt(best[0])) if best[1] >= 0 and best[0] < reach * reach else np.inf
    return ScheduleCheck(
        threshold_m=thr, launch_tolerance_s=tol, reach_m=reach, closest_m=closest,
        closest_pair=(best[1], best[2]) if np.isfinite(closest) else (-1, -1),
        closest_time_s=best[3] if np.isfinite(closest) else np.nan,
        pairs_below=pairs_below, pairs_unsafe_within_tolerance=pairs_tol,
        n_segment_pairs=examined, seconds=time.perf_counter() - started, ground=rule.name,
        occupied_height_m=rule.height_m, closest_ground_m=closest_ground)


def _grounded(schedule: TakeoffSchedule, thr: float, tol: float, reach: float, rule):
    """Flights against the columns of waiting and landed UAVs (module notes).

    Returns the pair keys below the threshold, those unsafe within the
    tolerance, the closest distance (``inf``: none within reach) and the
    segment-column pairs examined.
    """
    n = schedule.n_uavs
    launch, flight = schedule.launch_s, schedule.flight_s
    w = ground_windows(schedule.positions, schedule.times, flight, reach, rule)
    seg, e = w["segments"], w["segment"]
    i, j, kind = w["flyer"], w["other"], w["kind"]
    foot = w["columns"][w["column"]]
    s = launch[j] - launch[i]
    start, d = seg.start[e], seg.duration[e]
    p0, p1 = seg.p0[e], seg.p1[e]
    # the part of the segment flown while the other UAV is on the ground, in its own time
    cut = np.where(kind == 0, s - start, s + flight[j] - start)
    u0 = np.where(kind == 0, 0.0, np.clip(cut, 0.0, d))
    u1 = np.where(kind == 0, np.clip(cut, 0.0, d), d)
    valid = np.where(kind == 0, cut > 0.0, cut < d)
    frac = np.where(d > 0, 1.0 / np.where(d > 0, d, 1.0), 0.0)
    a = p0 + (u0 * frac)[:, None] * (p1 - p0)
    b = p0 + (u1 * frac)[:, None] * (p1 - p0)
    dist = np.where(valid, column_distance(a, b, foot, rule.height_m), np.inf)
    key = np.minimum(i, j) * n + np.maximum(i, j)
    below = key[dist < thr]
    unsafe = np.zeros(0, dtype=np.int64)
    if tol > 0.0:
        vel = (p1 - p0) * frac[:, None]
        lo, hi, ok = column_windows(start, d, p0, vel, foot, rule.height_m, thr)
        bad = ok & (lo < hi) & np.where(kind == 0, lo < s + 2.0 * tol,
                                        hi > s + flight[j] - 2.0 * tol)
        unsafe = key[bad]
    closest = float(dist.min()) if dist.size and dist.min() < reach else np.inf
    return below, unsafe, closest, int(e.size)


def _pairs(keys: list, n: int) -> np.ndarray:
    key = np.unique(np.concatenate(keys)) if keys else np.zeros(0, dtype=np.int64)
    return np.column_stack([key // n, key % n]).astype(np.int64)
