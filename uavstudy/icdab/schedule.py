"""A take-off schedule for the batches, proven safe by detection (beyond the paper).

Batch ``b`` takes off at ``b * delta``: its UAVs fly their paths shifted by
that delay. Detection is then run over all UAVs together on one clock; a
schedule is safe when it finds no collision at all.

What a UAV does outside its flight is a choice (``ground``):

* ``'absent'`` (default): a UAV is in the airspace only from its launch to its
  landing (brought to the pad at launch and cleared from it on landing), as
  in batched take-off, where a UAV on the ground is not a flight conflict.
* ``'present'``: before its launch it waits on the ground at its start point,
  after landing it stays at its destination, and its collision sphere counts
  there like anywhere else. Two UAVs of different batches whose start (or
  destination) points are closer than the threshold then always collide --
  one is on its pad when the other takes off next to it -- so no delay makes
  such a schedule safe. The study reports it beside the default.

Delays are whole multiples of the sample period, so every check compares
positions at the samples the paths were given at.

The smallest safe delay is found from the complete curve "colliding pairs
against delay", computed at once from one k-d tree over every (UAV, sample)
point: two UAVs of batches ``p < q`` meet at delay ``m`` (in samples) where a
point of the first at sample ``sa`` and one of the second at ``sb`` are close
and ``sa - sb = (q - p) m``. The delay it finds is then verified
independently by running :func:`detect_collisions` over the whole schedule.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice, finite_array, positive_int, real
from .batching import Batches
from .detection import CollisionReport, _sq, detect_collisions, distance_threshold

__all__ = [
    "GROUND_RULES",
    "ScheduleResult",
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


def schedule_positions(positions, batches, delay_samples: int, ground: str = "absent"):
    """Every UAV on one clock, batch ``b`` launched ``b * delay_samples`` samples late.

    Parameters
    ----------
    positions : array_like, shape (n_uavs, n_samples, 3)
    batches : Batches or sequence of sequences of int
    delay_samples : int
        Delay between consecutive batches, in samples (>= 0).
    ground : {'present', 'absent'}

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Positions of shape ``(n_uavs, n_samples + (n_batches - 1) * delay, 3)``
        and the boolean mask of samples where each UAV is in the airspace.

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); p[:, :, 0] = [0.0, 1.0, 2.0]
    >>> g, act = schedule_positions(p, [[0], [1]], 2, "present")
    >>> g[1, :, 0].tolist(), act[1].tolist()
    ([0.0, 0.0, 0.0, 1.0, 2.0], [True, True, True, True, True])
    >>> schedule_positions(p, [[0], [1]], 2)[1][1].tolist()
    [False, False, True, True, True]
    """
    pos = finite_array(positions, "positions", shape=(None, None, 3))
    n, s, _ = pos.shape
    m = positive_int(delay_samples, "delay_samples", minimum=0)
    ground = choice(ground, "ground", GROUND_RULES)
    bidx = _batch_index(batches, n)
    total = s + int(bidx.max()) * m
    launch = bidx * m
    idx = np.arange(total)[None, :] - launch[:, None]  # local sample of each UAV
    active = (idx >= 0) & (idx < s)
    local = np.clip(idx, 0, s - 1)
    out = np.take_along_axis(pos, local[:, :, None], axis=1)
    if ground == "present":
        active = np.ones_like(active)
    return out, active


@dataclass(frozen=True, eq=False)
class ScheduleResult:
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
        Colliding pairs of the whole schedule at delay 0, 1, 2, ... samples.
    verification : CollisionReport
        Detection over the whole schedule at ``delta`` (or, when no delay is
        safe, at the delay with the fewest collisions).
    checked_delay_samples : int
        The delay ``verification`` was run at.
    within_batch_pairs : int
        Colliding pairs inside batches (the same at every delay).
    pad_conflicts : int
        Pairs of UAVs in different batches whose start or destination points
        are closer than the threshold.
    n_batches : int
    flight_time : float
        Duration of one path, seconds.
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
        """A JSON-able record: delta, collisions (at the delay checked) and the rest."""
        return {
            "delta": self.delta,
            "delay_samples": self.delay_samples,
            "collisions": self.verification.n_pairs,
            "collision_events": self.verification.n_events,
            "checked_delay": self.checked_delay_samples * self.sample_period,
            "safe": bool(self.safe),
            "ground": self.ground,
            "takeoff_makespan": self.takeoff_makespan,
            "mission_makespan": self.mission_makespan,
            "within_batch_pairs": self.within_batch_pairs,
            "pad_conflicts": self.pad_conflicts,
        }


def verify_schedule(positions, batches, delay_samples: int, collision_radius: float = 0.5,
                    threshold: float | None = None, ground: str = "absent",
                    method: str = "fast") -> CollisionReport:
    """Detection over all UAVs of a schedule together (the safety proof).

    Returns
    -------
    CollisionReport
        Its events' samples are on the schedule's clock (sample 0 = first take-off).
    """
    g, active = schedule_positions(positions, batches, delay_samples, ground)
    return detect_collisions(g, collision_radius, threshold=threshold,
                             active=None if ground == "present" else active, method=method)


def collision_curve(positions, batches, max_delay_samples: int, collision_radius: float = 0.5,
                    threshold: float | None = None, ground: str = "absent"):
    """Colliding pairs of the whole schedule for every delay 0 .. ``max_delay_samples``.

    Returns
    -------
    (numpy.ndarray, int, int)
        The curve, the within-batch pairs and the pad conflicts.
    """
    from scipy.spatial import cKDTree

    pos = finite_array(positions, "positions", shape=(None, None, 3))
    n, s, _ = pos.shape
    big_m = positive_int(max_delay_samples, "max_delay_samples", minimum=0)
    ground = choice(ground, "ground", GROUND_RULES)
    thr = distance_threshold(collision_radius, threshold)
    bidx = _batch_index(batches, n)
    thr2 = thr * thr

    # every close pair of points, at any two samples
    pts = pos.reshape(-1, 3)
    cand = cKDTree(pts).query_pairs(r=thr, p=np.inf, output_type="ndarray")
    a, b = cand[:, 0], cand[:, 1]
    d = pts[b] - pts[a]
    keep = _sq(d[:, 0], d[:, 1], d[:, 2]) < thr2
    a, b = a[keep], b[keep]
    ua, sa, ub, sb = a // s, a % s, b // s, b % s
    keep = ua != ub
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
                        max_delay: float | None = None) -> ScheduleResult:
    """The smallest delay between batches that makes the whole schedule collision-free.

    Parameters
    ----------
    positions : array_like, shape (n_uavs, n_samples, 3), or TrajectorySet
        Paths as flown (after avoidance).
    batches : Batches or sequence of sequences of int
        In launch order.
    times : array_like, shape (n_samples,), optional
        Uniform sample times, seconds (taken from a TrajectorySet; default 0, 1, 2, ...).
    collision_radius, threshold : float
    ground : {'present', 'absent'}
    max_delay : float, optional
        Largest delay searched, seconds (default: one flight's duration plus
        one sample, beyond which flights no longer overlap).

    Returns
    -------
    ScheduleResult
    """
    if hasattr(positions, "positions"):
        times = positions.times if times is None else times
        positions = positions.positions
    pos = finite_array(positions, "positions", shape=(None, None, 3))
    n, s, _ = pos.shape
    dt = 1.0 if times is None else sample_period(times)
    if times is not None and np.asarray(times).size != s:
        raise InputError(f"times must have {s} samples, got {np.asarray(times).size}")
    ground = choice(ground, "ground", GROUND_RULES)
    if max_delay is None:
        big_m = s
    else:
        big_m = int(np.floor(real(max_delay, "max_delay", minimum=0.0) / dt + 1e-9))
    bidx = _batch_index(batches, n)
    n_batches = int(bidx.max()) + 1
    curve, within, pads = collision_curve(pos, batches, big_m, collision_radius, threshold, ground)
    if n_batches == 1:
        zero = [0] if curve[0] == 0 else []
    else:
        zero = np.flatnonzero(curve[1:] == 0) + 1
    m = int(zero[0]) if len(zero) else None
    checked = m if m is not None else int(np.argmin(curve[1:]) + 1 if n_batches > 1 else 0)
    report = verify_schedule(pos, batches, checked, collision_radius, threshold, ground)
    if report.n_pairs != curve[checked]:  # the two computations must agree
        raise RuntimeError(f"schedule check disagrees with the curve at delay {checked}: "
                           f"{report.n_pairs} != {int(curve[checked])}")
    return ScheduleResult(
        delta=None if m is None else m * dt, delay_samples=m, sample_period=dt, ground=ground,
        curve=curve, verification=report, checked_delay_samples=checked,
        within_batch_pairs=within, pad_conflicts=pads, n_batches=n_batches,
        flight_time=(s - 1) * dt)
