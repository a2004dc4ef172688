"""A take-off schedule for the batches, checked by detection over all UAVs (beyond the paper).

Batch ``b`` takes off at ``b * delta``: its UAVs fly their paths shifted by
that delay. Detection is then run over all UAVs together on one clock; a
schedule is safe, in the time model of that detection, when it finds no
collision at all: "collision-free at the samples" (``time_model='samples'``,
the paper's rule) or "collision-free in continuous time, for straight flight
between samples" (``'linear'``, see :mod:`.continuous`).

What a UAV does outside its flight is a choice (``ground``):

* ``'absent'`` (default): a UAV is in the airspace only from its launch to its
  landing (brought to the pad at launch and cleared from it on landing), as
  in batched take-off, where a UAV on the ground is not a flight conflict. In
  continuous time an interval counts when both its ends are in the air.
* ``'present'``: before its launch it waits on the ground at its start point,
  after landing it stays at its destination, and its collision sphere counts
  there like anywhere else. Two UAVs of different batches whose start (or
  destination) points are closer than the threshold then always collide --
  one is on its pad when the other takes off next to it -- so no delay makes
  such a schedule safe. The study reports it beside the default.

Delays that are whole multiples of the sample period keep every UAV's samples
on one clock, so the shifted paths are checked at the samples they were given
at. A delay that is not a whole number of samples (``'linear'`` only: samples
of different batches are then never at the same time) is checked on the
merged breakpoints -- the union of all UAVs' sample times -- at which every
path is resampled; a path that is straight between its samples is the same
path resampled at extra points.

The smallest safe delay is searched over whole-sample delays. At the samples
it is read from the complete curve "colliding pairs against delay", computed
at once from one k-d tree over every (UAV, sample) point: two UAVs of batches
``p < q`` meet at delay ``m`` (in samples) where a point of the first at
sample ``sa`` and one of the second at ``sb`` are close and
``sa - sb = (q - p) m``. The delay found is then verified independently by
running :func:`detect_collisions` over the whole schedule. In continuous time
every pair found at the samples is found too, so only the zeros of that
curve can be safe: they are tried in increasing order, each with a
continuous-time detection over the whole schedule, until one finds nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import InputError, choice, finite_array, positive, positive_int, real
from .._display import SummaryDisplay
from ..data import as_positions, as_trajectories
from .batching import Batches
from .detection import (TIME_MODELS, CollisionReport, _sq, detect_collisions,
                        distance_threshold)

__all__ = [
    "GROUND_RULES",
    "ScheduleResult",
    "close_points",
    "collision_curve",
    "sample_period",
    "schedule_positions",
    "smallest_safe_delay",
    "verify_schedule",
]

GROUND_RULES = ("present", "absent")


def sample_period(times) -> float:
    """The constant time step of ``times`` (raises InputError if not uniform)."""
    t = finite_array(times, "times", ndim=1)
    if t.size < 2:
        raise InputError("times must hold at least 2 samples")
    dt = np.diff(t)
    if np.any(dt <= 0) or not np.allclose(dt, dt[0], rtol=1e-9, atol=1e-12):
        raise InputError("times must be uniformly spaced to shift paths by whole samples")
    return float(dt[0])


def _batch_index(batches, n: int) -> np.ndarray:
    groups = batches.batches if isinstance(batches, Batches) else batches
    bidx = np.full(n, -1, dtype=np.int64)
    for b, members in enumerate(groups):
        members = np.asarray(members, dtype=np.int64).ravel()
        if members.size and (members.min() < 0 or members.max() >= n):
            raise InputError(f"batch {b} holds a UAV index outside [0, {n - 1}]")
        if np.any(bidx[members] >= 0) or np.unique(members).size != members.size:
            raise InputError("every UAV must be in exactly one batch")
        bidx[members] = b
    if np.any(bidx < 0):
        raise InputError(f"{int(np.count_nonzero(bidx < 0))} UAV(s) are in no batch")
    return bidx


def _delay(delay_samples, time_model: str):
    """A whole delay as an int; a fractional one (``'linear'`` only) as a float."""
    if time_model == "samples":
        return positive_int(delay_samples, "delay_samples", minimum=0)
    m = real(delay_samples, "delay_samples", minimum=0.0)
    return int(m) if m.is_integer() else m


def _merged_clock(n_samples: int, launches: np.ndarray) -> np.ndarray:
    """Every UAV's sample times on one clock (sample units), rounding twins merged."""
    t = np.unique((launches[:, None] + np.arange(n_samples)[None, :]).ravel())
    keep = np.r_[True, np.diff(t) > 1e-9 * max(1.0, float(t[-1]))]
    return t[keep]


def _resampled(pos: np.ndarray, bidx: np.ndarray, m: float, clock: np.ndarray, ground: str,
               airborne_only: bool = False):
    """Every path at the merged breakpoints: straight between its own samples."""
    n, s, _ = pos.shape
    out = np.empty((n, clock.size, 3))
    active = np.empty((n, clock.size), dtype=bool)
    for b in np.unique(bidx):
        members = np.flatnonzero(bidx == b)
        local = clock - b * m
        near = np.round(local)
        local = np.where(np.abs(local - near) < 1e-9, near, local)  # its own samples exactly
        inside = (local >= 0) & (local <= s - 1)
        if airborne_only:  # the take-off and landing segments left out
            inside = (local >= 1) & (local <= s - 2)
        at = np.clip(local, 0, s - 1)
        k = np.minimum(np.floor(at).astype(np.int64), s - 1)
        frac = np.where(k == s - 1, 0.0, at - k)[None, :, None]
        nxt = np.minimum(k + 1, s - 1)
        p = pos[members]
        out[members] = p[:, k] + frac * (p[:, nxt] - p[:, k])
        active[members] = inside if ground == "absent" else True
    return out, active


def schedule_positions(positions, batches, delay_samples, ground: str = "absent", *,
                       time_model: str = "samples", return_times: bool = False,
                       airborne_only: bool = False):
    """Every UAV on one clock, batch ``b`` launched ``b * delay_samples`` samples late.

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
    batches : Batches or sequence of sequences of int
    delay_samples : int or float
        Delay between consecutive batches, in samples (>= 0). A whole number
        with ``time_model='samples'``; any with ``'linear'``, where a
        fractional delay resamples every path at the merged breakpoints.
    ground : {'present', 'absent'}
    time_model : {'samples', 'linear'}
    return_times : bool
        Also return the time of each column, in samples from the first
        take-off (``0, 1, 2, ...`` for a whole delay).
    airborne_only : bool
        A UAV is in the airspace from its second to its last-but-one sample
        only: its fixed take-off and landing samples (in continuous time, its
        take-off and landing segments) are left out, the study's sensitivity
        case without pad collisions. Needs ``ground='absent'``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray[, numpy.ndarray])
        Positions of shape ``(n_uavs, n_times, 3)`` (``n_times = n_samples +
        (n_batches - 1) * delay`` for a whole delay), the boolean mask of
        samples where each UAV is in the airspace and, with ``return_times``,
        the clock.

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); p[:, :, 0] = [0.0, 1.0, 2.0]
    >>> g, act = schedule_positions(p, [[0], [1]], 2, "present")
    >>> g[1, :, 0].tolist(), act[1].tolist()
    ([0.0, 0.0, 0.0, 1.0, 2.0], [True, True, True, True, True])
    >>> schedule_positions(p, [[0], [1]], 2)[1][1].tolist()
    [False, False, True, True, True]

    Half a sample late, on the merged breakpoints:

    >>> g, act, t = schedule_positions(p, [[0], [1]], 0.5, time_model="linear",
    ...                                return_times=True)
    >>> t.tolist(), g[1, :, 0].tolist()
    ([0.0, 0.5, 1.0, 1.5, 2.0, 2.5], [0.0, 0.0, 0.5, 1.0, 1.5, 2.0])
    >>> act[1].tolist()
    [False, True, True, True, True, True]
    """
    pos = as_positions(positions)
    n, s, _ = pos.shape
    time_model = choice(time_model, "time_model", TIME_MODELS)
    m = _delay(delay_samples, time_model)
    ground = choice(ground, "ground", GROUND_RULES)
    airborne_only = _airborne(airborne_only, ground)
    bidx = _batch_index(batches, n)
    if isinstance(m, float):
        clock = _merged_clock(s, np.arange(int(bidx.max()) + 1) * m)
        out, active = _resampled(pos, bidx, m, clock, ground, airborne_only)
        return (out, active, clock) if return_times else (out, active)
    total = s + int(bidx.max()) * m
    launch = bidx * m
    idx = np.arange(total)[None, :] - launch[:, None]  # local sample of each UAV
    active = (idx >= 1) & (idx < s - 1) if airborne_only else (idx >= 0) & (idx < s)
    local = np.clip(idx, 0, s - 1)
    out = np.take_along_axis(pos, local[:, :, None], axis=1)
    if ground == "present":
        active = np.ones_like(active)
    return (out, active, np.arange(total, dtype=float)) if return_times else (out, active)


@dataclass(frozen=True, eq=False, repr=False)
class ScheduleResult(SummaryDisplay):
    """The smallest safe delay between batches and its independent verification.

    Attributes
    ----------
    delta : float or None
        Smallest safe delay between consecutive batches, seconds (None: none
        up to ``max_delay``).
    delay_samples : int or None
        The same in samples.
    sample_period : float
    ground : str
    curve : numpy.ndarray, shape (max_delay_samples + 1,)
        Colliding pairs of the whole schedule *at the samples* at delay 0, 1,
        2, ... samples (in either time model: in ``'linear'`` a lower bound).
    verification : CollisionReport
        Detection over the whole schedule, in :attr:`time_model`, at ``delta``
        (or, when no delay is safe, at the delay with the fewest collisions
        found).
    checked_delay_samples : int
        The delay ``verification`` was run at.
    within_batch_pairs : int
        Colliding pairs inside batches, in :attr:`time_model` (the same at
        every delay).
    pad_conflicts : int
        Pairs of UAVs in different batches whose start or destination points
        are closer than the threshold.
    n_batches : int
    flight_time : float
        Duration of one path, seconds.
    time_model : {'samples', 'linear'}
        The time model of :attr:`verification` (and of the search).
    checks : tuple of (int, int)
        ``(delay in samples, colliding pairs)`` of every full detection run
        by the search, in order.
    """

    delta: float | None
    delay_samples: int | None
    sample_period: float
    ground: str
    curve: np.ndarray
    verification: CollisionReport
    checked_delay_samples: int
    within_batch_pairs: int
    pad_conflicts: int
    n_batches: int
    flight_time: float
    time_model: str = "samples"
    checks: tuple = field(default=())

    @property
    def safe(self) -> bool:
        """True when a delay was found and the full detection confirms zero collisions."""
        return self.delta is not None and self.verification.n_pairs == 0

    @property
    def takeoff_makespan(self) -> float | None:
        """Time from the first batch's take-off to the last one's, seconds."""
        return None if self.delta is None else (self.n_batches - 1) * self.delta

    @property
    def mission_makespan(self) -> float | None:
        """Time from the first take-off to the last landing, seconds."""
        return None if self.delta is None else self.takeoff_makespan + self.flight_time

    def summary(self) -> dict:
        """A JSON-able record of the delay, its check and the makespans.

        Keys: ``delay_s``, ``delay_samples``, ``n_pairs`` and ``n_events`` (of
        the verification, at ``checked_delay_s``), ``checked_delay_s``,
        ``safe``, ``ground``, ``time_model``, ``takeoff_makespan_s``,
        ``mission_makespan_s``, ``n_within_batch_pairs``, ``n_pad_conflicts``.
        """
        return {
            "delay_s": self.delta,
            "delay_samples": self.delay_samples,
            "n_pairs": self.verification.n_pairs,
            "n_events": self.verification.n_events,
            "checked_delay_s": self.checked_delay_samples * self.sample_period,
            "safe": bool(self.safe),
            "ground": self.ground,
            "time_model": self.time_model,
            "takeoff_makespan_s": self.takeoff_makespan,
            "mission_makespan_s": self.mission_makespan,
            "n_within_batch_pairs": self.within_batch_pairs,
            "n_pad_conflicts": self.pad_conflicts,
        }

    def to_frame(self):
        """The delay curve: colliding pairs at every whole-sample delay searched.

        Returns
        -------
        pandas.DataFrame
            Indexed by ``delay_samples``; columns ``delay_s``,
            ``n_pairs_samples`` (the curve, at the samples) and, in
            ``'linear'``, ``n_pairs_linear`` at the delays the search checked
            in continuous time (missing elsewhere).
        """
        import pandas as pd

        m = np.arange(self.curve.size)
        frame = pd.DataFrame({"delay_s": m * self.sample_period, "n_pairs_samples": self.curve},
                             index=pd.Index(m, name="delay_samples"))
        if self.time_model == "linear":
            col = pd.Series(pd.NA, index=frame.index, dtype="Int64")
            for delay, pairs in self.checks:
                if delay < self.curve.size:
                    col[delay] = pairs
            frame["n_pairs_linear"] = col
        return frame

    def _display_items(self) -> list:
        return [("delay_s", self.delta), ("n_batches", self.n_batches), ("safe", self.safe),
                ("time_model", self.time_model), ("ground", self.ground),
                ("takeoff_makespan_s", self.takeoff_makespan),
                ("n_pairs", self.verification.n_pairs),
                ("checked_delay_s", self.checked_delay_samples * self.sample_period)]


def verify_schedule(positions, batches, delay_samples, collision_radius: float = 0.5,
                    threshold: float | None = None, ground: str = "absent",
                    method: str = "fast", *, time_model: str = "samples",
                    times=None, airborne_only: bool = False) -> CollisionReport:
    """Detection over all UAVs of a schedule together: the schedule's safety check.

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
    batches : Batches or sequence of sequences of int
    delay_samples : int or float
        Delay between consecutive batches, in samples; fractional only with
        ``time_model='linear'`` (checked on the merged breakpoints).
    collision_radius, threshold : float
    ground : {'present', 'absent'}
    method : str
        As :func:`detect_collisions`.
    time_model : {'samples', 'linear'}
        At the samples (the paper's rule), or in continuous time for straight
        flight between samples.
    times : array_like, shape (n_samples,), optional
        Uniform sample times of the paths, seconds: the report's times are then
        seconds from the first take-off (else samples from it).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out (see
        :func:`schedule_positions`).

    Returns
    -------
    CollisionReport
        Its events' samples (or intervals) are on the schedule's clock
        (sample 0 = first take-off).
    """
    g, active, clock = schedule_positions(positions, batches, delay_samples, ground,
                                          time_model=time_model, return_times=True,
                                          airborne_only=airborne_only)
    if times is not None:
        clock = clock * sample_period(times)
    return detect_collisions(g, collision_radius, threshold=threshold,
                             active=None if ground == "present" else active, method=method,
                             time_model=time_model, times=clock)


def close_points(positions: np.ndarray, threshold: float) -> tuple:
    """Every pair of points of two different UAVs closer than ``threshold``, at any two samples.

    The raw material of :func:`collision_curve` (one k-d tree over every
    (UAV, sample) point), which depends on the paths only: batchings of the
    same paths can share it.

    Returns
    -------
    (ua, sa, ub, sb) : tuple of numpy.ndarray of int
        UAV and sample of the first and the second point of each pair.
    """
    from scipy.spatial import cKDTree

    pos = as_positions(positions)
    s = pos.shape[1]
    thr = positive(threshold, "threshold")
    pts = pos.reshape(-1, 3)
    cand = cKDTree(pts).query_pairs(r=thr, p=np.inf, output_type="ndarray")
    a, b = cand[:, 0], cand[:, 1]
    keep = a // s != b // s  # two points of one UAV are no conflict
    a, b = a[keep], b[keep]
    d = pts[b] - pts[a]
    keep = _sq(d[:, 0], d[:, 1], d[:, 2]) < thr * thr
    a, b = a[keep], b[keep]
    return a // s, a % s, b // s, b % s


def collision_curve(positions, batches, max_delay_samples: int, collision_radius: float = 0.5,
                    threshold: float | None = None, ground: str = "absent", *,
                    time_model: str = "samples", airborne_only: bool = False,
                    _points: tuple | None = None):
    """Colliding pairs of the whole schedule for every delay 0 .. ``max_delay_samples``.

    At the samples only: the curve is read at once from every pair of close
    points. In continuous time no such shortcut is implemented; there, the
    sample curve is a lower bound at every delay (every pair found at the
    samples is found in continuous time), and :func:`verify_schedule` gives
    the exact count at any one delay.

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
    batches : Batches or sequence of sequences of int
    max_delay_samples : int
    collision_radius, threshold : float
    ground : {'present', 'absent'}
    time_model : {'samples'}
        ``'linear'`` is refused with one line (see above).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out.

    Returns
    -------
    (numpy.ndarray, int, int)
        The curve, the within-batch pairs and the pad conflicts.
    """
    if choice(time_model, "time_model", TIME_MODELS) != "samples":
        raise InputError("collision_curve counts at the samples only (time_model='samples'); "
                         "use verify_schedule(..., time_model='linear') at a given delay")

    pos = as_positions(positions)
    n, s, _ = pos.shape
    big_m = positive_int(max_delay_samples, "max_delay_samples", minimum=0)
    ground = choice(ground, "ground", GROUND_RULES)
    airborne_only = _airborne(airborne_only, ground)
    thr = distance_threshold(collision_radius, threshold)
    bidx = _batch_index(batches, n)
    thr2 = thr * thr

    ua, sa, ub, sb = _points if _points is not None else close_points(pos, thr)
    if airborne_only:
        keep = (sa > 0) & (sa < s - 1) & (sb > 0) & (sb < s - 1)
        ua, sa, ub, sb = ua[keep], sa[keep], ub[keep], sb[keep]
    pa, pb = bidx[ua], bidx[ub]
    same = pa == pb
    within = np.unique((np.minimum(ua, ub) * n + np.maximum(ua, ub))[same & (sa == sb)]).size

    # orient every cross-batch point pair so that the first UAV's batch flies first
    c = ~same
    swap = pa[c] > pb[c]
    u1 = np.where(swap, ub[c], ua[c])
    u2 = np.where(swap, ua[c], ub[c])
    s1 = np.where(swap, sb[c], sa[c])
    s2 = np.where(swap, sa[c], sb[c])
    gap = np.abs(pa[c] - pb[c])  # q - p >= 1
    pid = u1 * n + u2

    curve = np.zeros(big_m + 1, dtype=np.int64)
    # delay 0: everyone together, the same sample
    curve[0] = np.unique(np.minimum(ua, ub)[sa == sb] * n + np.maximum(ua, ub)[sa == sb]).size

    # flying against flying: s1 - s2 = gap * m
    diff = s1 - s2
    ok = (diff > 0) & (diff % gap == 0)
    m_fly = diff[ok] // gap[ok]
    pid_fly = pid[ok]
    ok = m_fly <= big_m
    m_fly, pid_fly = m_fly[ok], pid_fly[ok]

    pad_conflicts = len(_close(pos[:, 0], bidx, thr2) | _close(pos[:, -1], bidx, thr2))
    if ground == "present":
        inf = np.iinfo(np.int64).max // 4
        # the later UAV waits at its start point while the earlier one is at sample s1 < gap * m
        w = s2 == 0
        first_meet = _group_min(pid[w], s1[w], inf)
        # the earlier UAV sits at its destination while the later one is at s2 > s - 1 - gap * m
        e = s1 == s - 1
        last_meet = _group_max(pid[e], s2[e], -1)
        ids = np.union1d(np.fromiter(first_meet.keys(), dtype=np.int64),
                         np.fromiter(last_meet.keys(), dtype=np.int64))
        gaps = dict(zip(pid.tolist(), gap.tolist()))
        m0 = np.empty(ids.size, dtype=np.int64)
        for t, p in enumerate(ids.tolist()):
            g = gaps[p]
            best = inf
            if p in first_meet:
                best = min(best, first_meet[p] // g + 1)      # gap * m > s1
            if p in last_meet:
                best = min(best, (s - 1 - last_meet[p]) // g + 1)  # gap * m > s - 1 - s2
            m0[t] = best
        # a pair counts once per delay: drop flying meetings already covered by m >= m0
        lookup = dict(zip(ids.tolist(), m0.tolist()))
        if m_fly.size:
            thresh = np.array([lookup.get(p, inf) for p in pid_fly.tolist()], dtype=np.int64)
            extra = m_fly < thresh
            m_fly, pid_fly = m_fly[extra], pid_fly[extra]
        m0 = m0[m0 <= big_m]
        steps = np.bincount(m0, minlength=big_m + 1)[: big_m + 1]
        curve[1:] += np.cumsum(steps)[1:]
    if m_fly.size:
        uniq = np.unique(pid_fly * (big_m + 1) + m_fly)
        curve += np.bincount(uniq % (big_m + 1), minlength=big_m + 1)
    curve[1:] += within
    return curve, int(within), int(pad_conflicts)




def _group_min(keys, values, default):
    out: dict = {}
    for k, v in zip(keys.tolist(), values.tolist()):
        if v < out.get(k, default):
            out[k] = v
    return out


def _group_max(keys, values, default):
    out: dict = {}
    for k, v in zip(keys.tolist(), values.tolist()):
        if v > out.get(k, default):
            out[k] = v
    return out


def _close(points: np.ndarray, bidx: np.ndarray, thr2: float) -> set:
    """Pairs of UAVs in different batches whose given points are closer than the threshold."""
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(r=np.sqrt(thr2), p=np.inf, output_type="ndarray")
    out = set()
    for i, j in pairs.tolist():
        d = points[j] - points[i]
        if bidx[i] != bidx[j] and _sq(d[0], d[1], d[2]) < thr2:
            out.add((min(i, j), max(i, j)))
    return out


def smallest_safe_delay(positions, batches, times=None, collision_radius: float = 0.5,
                        threshold: float | None = None, ground: str = "absent",
                        max_delay: float | None = None, *,
                        time_model: str = "samples",
                        airborne_only: bool = False,
                        report: CollisionReport | None = None,
                        _points: tuple | None = None) -> ScheduleResult:
    """The smallest whole-sample delay between batches that makes the schedule collision-free.

    Beyond the paper (:ref:`methods-icdab-schedule`). Safe means that detection over all
    UAVs of the schedule, in ``time_model``, finds nothing.

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        Paths as flown (after avoidance).
    batches : Batches or sequence of sequences of int
        In launch order.
    times : array_like, shape (n_samples,), optional
        Uniform sample times, seconds (taken from a TrajectorySet; a bare
        array without them is taken as 1 s apart, with an AssumptionWarning).
    collision_radius, threshold : float
    ground : {'present', 'absent'}
    max_delay : float, optional
        Largest delay searched, seconds (default: one flight's duration plus
        one sample, beyond which flights no longer overlap).
    time_model : {'samples', 'linear'}
        ``'samples'``: collision-free at the samples (the paper's rule), read
        from the delay curve. ``'linear'``: collision-free in continuous time
        for straight flight between samples. A delay safe in continuous time
        is safe at the samples, so the zeros of the sample curve are tried in
        increasing order, each with a continuous-time detection over the whole
        schedule; when some batch holds a conflict in continuous time no delay
        can be safe, and the search stops at once.
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of every
        check (the sensitivity case; needs ``ground='absent'``).
    report : CollisionReport, optional
        ``'linear'``: detection in continuous time already run over all UAVs
        of ``positions`` (same threshold and ``airborne_only``), from which
        the conflicts inside the batches are read instead of detecting them
        batch by batch.

    Returns
    -------
    ScheduleResult
    """
    if times is None:
        swarm = as_trajectories(positions)
        pos, times = swarm.positions, swarm.times
    else:
        pos = as_positions(positions)
    n, s, _ = pos.shape
    if np.asarray(times).size != s:
        raise InputError(f"times must have {s} samples, got {np.asarray(times).size}")
    dt = sample_period(times)
    ground = choice(ground, "ground", GROUND_RULES)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    airborne_only = _airborne(airborne_only, ground)
    if max_delay is None:
        big_m = s
    else:
        big_m = int(np.floor(real(max_delay, "max_delay", minimum=0.0) / dt + 1e-9))
    bidx = _batch_index(batches, n)
    n_batches = int(bidx.max()) + 1
    curve, within, pads = collision_curve(pos, batches, big_m, collision_radius, threshold, ground,
                                          airborne_only=airborne_only, _points=_points)
    if n_batches == 1:
        zero = [0] if curve[0] == 0 else []
    else:
        zero = (np.flatnonzero(curve[1:] == 0) + 1).tolist()
    fewest = int(np.argmin(curve[1:]) + 1) if n_batches > 1 else 0

    def check(m):
        return verify_schedule(pos, batches, m, collision_radius, threshold, ground,
                               time_model=time_model, times=times, airborne_only=airborne_only)

    checks = []
    if time_model == "samples":
        m = zero[0] if zero else None
        checked = m if m is not None else fewest
        report = check(checked)
        if report.n_pairs != curve[checked]:  # the two computations must agree
            raise RuntimeError(f"schedule check disagrees with the curve at delay {checked}: "
                               f"{report.n_pairs} != {int(curve[checked])}")
        checks.append((checked, report.n_pairs))
    else:
        within = _within_batch_pairs(pos, bidx, collision_radius, threshold, airborne_only,
                                     report)
        m, report = None, None
        for candidate in (zero if within == 0 else []):
            rep = check(candidate)
            checks.append((candidate, rep.n_pairs))
            if report is None or rep.n_pairs < report.n_pairs:
                report, checked = rep, candidate
            if rep.n_pairs == 0:
                m = candidate
                break
        if report is None:  # nothing tried: report the first sample-safe or the fewest
            checked = zero[0] if zero else fewest
            report = check(checked)
            checks.append((checked, report.n_pairs))
        if report.n_pairs < curve[checked]:  # continuous time sees every sample pair
            raise RuntimeError(f"continuous-time check finds fewer pairs than the samples at "
                               f"delay {checked}: {report.n_pairs} < {int(curve[checked])}")
    return ScheduleResult(
        delta=None if m is None else m * dt, delay_samples=m, sample_period=dt, ground=ground,
        curve=curve, verification=report, checked_delay_samples=checked,
        within_batch_pairs=int(within), pad_conflicts=pads, n_batches=n_batches,
        flight_time=(s - 1) * dt, time_model=time_model, checks=tuple(checks))


def _within_batch_pairs(pos, bidx, collision_radius, threshold, airborne_only,
                        report=None) -> int:
    """Pairs of one batch that conflict in continuous time (the same at every delay)."""
    if report is not None:
        thr = distance_threshold(collision_radius, threshold)
        if (report.n_total != pos.shape[0] or report.time_model != "linear"
                or report.threshold != thr):
            raise InputError(f"report must be a detection in continuous time over all "
                             f"{pos.shape[0]} UAVs with threshold {thr:g} m")
        pairs = report.pairs
        return int(np.count_nonzero(bidx[pairs[:, 0]] == bidx[pairs[:, 1]]))
    total = 0
    for b in range(int(bidx.max()) + 1):
        members = np.flatnonzero(bidx == b)
        if members.size > 1:
            total += detect_collisions(pos[members], collision_radius, threshold=threshold,
                                       time_model="linear", airborne_only=airborne_only).n_pairs
    return total


def _airborne(airborne_only, ground: str) -> bool:
    """``airborne_only`` as a bool; it needs UAVs absent from the airspace on the ground."""
    if airborne_only and ground == "present":
        raise InputError("airborne_only leaves the pads out of the checks; it needs "
                         "ground='absent' (a UAV waiting on its pad is not airborne)")
    return bool(airborne_only)
