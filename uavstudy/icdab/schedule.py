"""The smallest safe delay between batches, and its check (beyond the paper).

Batch ``b`` takes off at ``b * delta`` (:mod:`.timeline`, whose names this
module also holds). The smallest safe delay is searched over whole-sample
delays. At the samples it is read from the complete curve "colliding pairs
against delay", computed at once from one k-d tree over every (UAV, sample)
point (the swarm's close points): two UAVs of batches ``p < q`` meet at delay
``m`` (in samples) where a point of the first at sample ``sa`` and one of the
second at ``sb`` are close and ``sa - sb = (q - p) m``. The delay found is
then verified independently by running detection over the whole schedule
(:func:`verify_schedule`). In continuous time every pair found at the samples
is found too, so only the zeros of that curve can be safe: they are tried in
increasing order, each with a continuous-time detection over the whole
schedule, until one finds nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import choice, positive_int, real
from .._display import SummaryDisplay
from ..data.convert import Trajectories
from .._kernels.grid import _sq
from .swarm import as_swarm
from .report import CollisionReport
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .swarm import Swarm, close_points
from .timeline import (GROUND_RULES, _airborne, _batch_index, sample_period, schedule_positions,
                       verify_schedule)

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


def collision_curve(swarm: Swarm | Trajectories, batches, max_delay_samples: int, *,
                    ground: str = "absent", airborne_only: bool = False):
    """Colliding pairs of the whole schedule for every delay 0 .. ``max_delay_samples``.

    At the samples only: the curve is read at once from every pair of close
    points (:meth:`Swarm.close_points`). In continuous time no such shortcut
    is implemented; there, the sample curve is a lower bound at every delay
    (every pair found at the samples is found in continuous time), and
    :func:`verify_schedule` gives the exact count at any one delay.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        The paths as flown and their safety parameters.
    batches : Batches or sequence of sequences of int
    max_delay_samples : int
    ground : {'present', 'absent'}
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out.

    Returns
    -------
    (numpy.ndarray, int, int)
        The curve, the within-batch pairs and the pad conflicts.
    """
    swarm = as_swarm(swarm)
    pos = swarm.positions
    n, s, _ = pos.shape
    big_m = positive_int(max_delay_samples, "max_delay_samples", minimum=0)
    ground = choice(ground, "ground", GROUND_RULES)
    airborne_only = _airborne(airborne_only, ground)
    thr = swarm.threshold
    bidx = _batch_index(batches, n)
    thr2 = thr * thr

    ua, sa, ub, sb = swarm.close_points()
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


def smallest_safe_delay(swarm: Swarm | Trajectories, batches, *, ground: str = "absent",
                        max_delay: float | None = None, time_model: str = DEFAULT_TIME_MODEL,
                        airborne_only: bool = False) -> ScheduleResult:
    """The smallest whole-sample delay between batches that makes the schedule collision-free.

    Beyond the paper (:ref:`methods-icdab-schedule`). Safe means that detection over all
    UAVs of the schedule, in ``time_model``, finds nothing.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        Paths as flown (after avoidance), their uniform sample times (a bare
        array without them is taken as 1 s apart, with an AssumptionWarning)
        and their safety parameters.
    batches : Batches or sequence of sequences of int
        In launch order.
    ground : {'present', 'absent'}
    max_delay : float, optional
        Largest delay searched, seconds (default: one flight's duration plus
        one sample, beyond which flights no longer overlap).
    time_model : {'linear', 'samples'}
        ``'linear'`` (the default, :mod:`.safety`): collision-free in
        continuous time for straight flight between samples. A delay safe in
        continuous time is safe at the samples, so the zeros of the sample
        curve are tried in increasing order, each with a continuous-time
        detection over the whole schedule; when some batch holds a conflict
        in continuous time (read from the swarm's own conflicts) no delay can
        be safe, and the search stops at once. ``'samples'``: collision-free
        at the samples (the paper's rule), read from the delay curve.
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of every
        check (the sensitivity case; needs ``ground='absent'``).

    Returns
    -------
    ScheduleResult
    """
    swarm = as_swarm(swarm)
    times = swarm.trajectories.times
    pos = swarm.positions
    n, s, _ = pos.shape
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
    curve, within, pads = collision_curve(swarm, batches, big_m, ground=ground,
                                          airborne_only=airborne_only)
    if n_batches == 1:
        zero = [0] if curve[0] == 0 else []
    else:
        zero = (np.flatnonzero(curve[1:] == 0) + 1).tolist()
    fewest = int(np.argmin(curve[1:]) + 1) if n_batches > 1 else 0

    def check(m):
        return verify_schedule(swarm, batches, m, ground=ground, time_model=time_model,
                               airborne_only=airborne_only)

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
        within = _within_batch_pairs(swarm, bidx, airborne_only)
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



def _within_batch_pairs(swarm: Swarm, bidx: np.ndarray, airborne_only: bool) -> int:
    """Pairs of one batch that conflict in continuous time (the same at every delay)."""
    pairs = swarm.conflicts("linear", airborne_only=airborne_only).pairs
    return int(np.count_nonzero(bidx[pairs[:, 0]] == bidx[pairs[:, 1]]))
