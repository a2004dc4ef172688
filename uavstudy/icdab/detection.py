"""Collision detection with collision spheres (paper section 3.3.1; :ref:`methods-icdab-detection`).

Every UAV carries a sphere of radius ``R`` (the *collision radius*). Two UAVs
collide where they come closer than the *distance threshold*, by default
``2R`` (the spheres intersect). Two time models say where distances are taken
(``time_model``):

* ``'samples'`` (the paper's rule, the default): at the samples only -- at the
  same sample, or more generally at samples whose times differ by at most a
  *time threshold*. A pair that passes through each other between two samples
  is not seen.
* ``'linear'`` (beyond the paper): in continuous time, for straight flight at
  constant speed between consecutive samples (what a waypoint follower flies).
  Over each interval the distance of two UAVs has a closed-form minimum
  (:mod:`.continuous`), so the check is exact, not a finer sampling. An event
  is then ``(i, j, interval)``, interval ``k`` running from sample ``k`` to
  ``k + 1``. Every pair found at the samples is found here too.

At the samples, four implementations give the same answer bit for bit,
because each computes the squared distance the same way,
``dx*dx + dy*dy + dz*dz``, and compares it with ``threshold**2``:

* ``brute`` -- every pair, every sample: the reference the tests trust;
* ``sweep`` -- same-sample checks only: the points of each sample sorted by x,
  each compared with its followers while their x gap is below the threshold
  (sort and sweep);
* ``grid`` -- same-sample checks only: a uniform grid in (x, y) with cells one
  threshold wide; each point meets the points of its own and adjacent cells;
* ``kdtree`` -- any clocks and time thresholds: a :class:`scipy.spatial.cKDTree`
  over (x, y, z, scaled time) proposes candidate pairs, which are then checked
  exactly.

In continuous time, ``brute`` (every pair, every interval, in closed form) and
``grid`` (a broad phase over segment midpoints, then the closed form) agree
bit for bit too.

``method="fast"`` picks ``grid`` for same-sample checks and in continuous time
(its cost grows with the number of close pairs, not with the square of the
swarm), and ``kdtree`` otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import InputError, choice, finite_array, positive, real
from .._display import SummaryDisplay
from ._geometry import _cell_pairs, _sq
from .continuous import _instant_events, _linear_brute, _linear_grid

__all__ = [
    "LINEAR_METHODS",
    "METHODS",
    "TIME_MODELS",
    "CollisionReport",
    "airborne_mask",
    "detect_collisions",
    "distance_threshold",
]

METHODS = ("fast", "brute", "sweep", "grid", "kdtree")
LINEAR_METHODS = ("fast", "brute", "grid")
TIME_MODELS = ("samples", "linear")


def distance_threshold(collision_radius: float, threshold: float | None = None) -> float:
    """The distance below which two UAVs collide: ``threshold`` if given, else ``2R``.

    Parameters
    ----------
    collision_radius : float
        Radius ``R`` of each UAV's collision sphere, metres (> 0).
    threshold : float, optional
        An explicit distance threshold, metres (> 0). The authors' detection
        script uses 0.5 m with ``R = 0.5``; their avoidance script 1.0 m.

    Returns
    -------
    float

    Examples
    --------
    >>> distance_threshold(0.5)
    1.0
    >>> distance_threshold(0.5, threshold=0.5)
    0.5
    """
    radius = positive(collision_radius, "collision_radius")
    return 2.0 * radius if threshold is None else positive(threshold, "threshold")


@dataclass(frozen=True, eq=False, repr=False)
class CollisionReport(SummaryDisplay):
    """Every colliding pair of a swarm, the events behind it and each pair's closest approach.

    Attributes
    ----------
    pairs : numpy.ndarray, shape (m, 2)
        Colliding pairs ``(i, j)``, ``i < j``, sorted.
    events : numpy.ndarray, shape (e, 3)
        Collision events ``(i, j, step)``, sorted. ``step`` is UAV ``i``'s
        sample (``'samples'``) or the interval from sample ``step`` to
        ``step + 1`` (``'linear'``).
    partner_samples : numpy.ndarray, shape (e,)
        UAV ``j``'s sample (or interval) of each event (equal to
        ``events[:, 2]`` except with per-UAV clocks or a time threshold).
    n_total : int
        Number of UAVs checked.
    threshold : float
        Distance threshold, metres.
    collision_radius : float
        Collision-sphere radius ``R``, metres.
    time_threshold : float or None
        Largest time difference of two samples that are compared (None: the
        same sample only).
    time_model : {'samples', 'linear'}
        Where distances were taken (see the module notes).
    event_distances : numpy.ndarray, shape (e,)
        Distance of each event, metres: at the sample (``'samples'``), or the
        smallest over the interval (``'linear'``).
    event_times : numpy.ndarray, shape (e,)
        When that distance occurs, in :attr:`time_unit`.
    time_unit : {'s', 'samples'}
        Seconds when the sample times were known, else sample units (sample
        ``k`` at time ``k``).
    """

    pairs: np.ndarray
    events: np.ndarray
    partner_samples: np.ndarray
    n_total: int
    threshold: float
    collision_radius: float
    time_threshold: float | None = None
    time_model: str = "samples"
    event_distances: np.ndarray | None = None
    event_times: np.ndarray | None = None
    time_unit: str = "samples"
    _uavs: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "_uavs", np.unique(self.pairs).astype(np.int64))
        for name in ("event_distances", "event_times"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(self.events.shape[0], np.nan))

    @property
    def uavs(self) -> np.ndarray:
        """Indices of the UAVs involved in at least one collision, ascending."""
        return self._uavs

    @property
    def n_pairs(self) -> int:
        """Number of colliding pairs."""
        return int(self.pairs.shape[0])

    @property
    def n_uavs(self) -> int:
        """Number of UAVs involved in at least one collision."""
        return int(self._uavs.size)

    @property
    def n_events(self) -> int:
        """Number of collision events (pair, sample) or (pair, interval)."""
        return int(self.events.shape[0])

    @property
    def list_count(self) -> int:
        """The authors' list count: UAVs that collide with a later-indexed UAV.

        Their ``collisionCheck.m`` lists UAV ``i`` once when it collides with
        some ``j > i``; this is the number of distinct first members of
        :attr:`pairs`.
        """
        return int(np.unique(self.pairs[:, 0]).size)

    def _pair_starts(self) -> np.ndarray:
        key = self.events[:, 0] * self.n_total + self.events[:, 1]
        return np.flatnonzero(np.r_[True, key[1:] != key[:-1]])

    def first_samples(self) -> np.ndarray:
        """Earliest colliding sample (or interval) of each pair (same order as :attr:`pairs`)."""
        if self.n_pairs == 0:
            return np.zeros(0, dtype=np.int64)
        return self.events[self._pair_starts(), 2]

    def _closest_rows(self) -> np.ndarray:
        """The event of each pair with the smallest distance (the earliest of equals)."""
        if self.n_pairs == 0:
            return np.zeros(0, dtype=np.int64)
        pid = np.repeat(np.arange(self.n_pairs), np.diff(np.r_[self._pair_starts(), self.n_events]))
        order = np.lexsort((np.arange(self.n_events), self.event_distances, pid))
        return order[np.r_[True, pid[order][1:] != pid[order][:-1]]]

    @property
    def closest_at(self) -> np.ndarray:
        """Sample (``'samples'``) or interval (``'linear'``) where each pair comes closest."""
        return self.events[self._closest_rows(), 2]

    @property
    def closest_times(self) -> np.ndarray:
        """Time of each pair's closest approach, in :attr:`time_unit`."""
        return self.event_times[self._closest_rows()]

    @property
    def closest_distances(self) -> np.ndarray:
        """Distance of each pair's closest approach, metres.

        In ``'linear'`` the exact minimum over continuous time; in
        ``'samples'`` the smallest distance at a compared sample.
        """
        return self.event_distances[self._closest_rows()]

    def adjacency(self) -> list[set]:
        """For every UAV, the set of UAVs it collides with."""
        adj = [set() for _ in range(self.n_total)]
        for i, j in self.pairs.tolist():
            adj[i].add(j)
            adj[j].add(i)
        return adj

    def summary(self) -> dict:
        """The counts and settings as a JSON-able dict.

        Keys: ``n_pairs``, ``n_uavs``, ``n_events``, ``list_count`` (the
        authors' rule), ``threshold_m``, ``collision_radius_m``,
        ``time_threshold_s``, ``time_model``.
        """
        return {"n_pairs": self.n_pairs, "n_uavs": self.n_uavs, "n_events": self.n_events,
                "list_count": self.list_count, "threshold_m": self.threshold,
                "collision_radius_m": self.collision_radius,
                "time_threshold_s": self.time_threshold, "time_model": self.time_model}

    def to_frame(self):
        """One row per colliding pair, with its events and its closest approach.

        Returns
        -------
        pandas.DataFrame
            Columns ``i, j, n_events``, the first colliding and the closest
            sample (or interval), the time of closest approach (``_s`` in
            seconds, ``_samples`` in sample units) and ``closest_distance_m``.
        """
        import pandas as pd

        step = "interval" if self.time_model == "linear" else "sample"
        counts = np.diff(np.r_[self._pair_starts(), self.n_events]) if self.n_pairs else []
        return pd.DataFrame({
            "i": self.pairs[:, 0], "j": self.pairs[:, 1],
            "n_events": np.asarray(counts, dtype=np.int64),
            f"first_{step}": self.first_samples(),
            f"closest_{step}": self.closest_at,
            f"closest_time_{self.time_unit}": self.closest_times,
            "closest_distance_m": self.closest_distances,
        })

    def _display_items(self) -> list:
        items = [("n_pairs", self.n_pairs), ("n_uavs", self.n_uavs), ("n_events", self.n_events),
                 ("list_count", self.list_count), ("threshold_m", self.threshold),
                 ("time_model", self.time_model)]
        if self.n_pairs:
            items.append(("closest_m", float(self.event_distances.min())))
        return items


def airborne_mask(n_uavs: int, n_samples: int) -> np.ndarray:
    """The airborne samples: every sample but each UAV's first and last (its pads).

    The first and last samples of a path are its fixed take-off and landing
    points, which no change of path moves (:ref:`methods-icdab-ends`). Detection with this
    mask (``detect_collisions(..., airborne_only=True)``) is the study's
    sensitivity case without the pad collisions, beyond the paper.

    Returns
    -------
    numpy.ndarray of bool, shape (n_uavs, n_samples)

    Examples
    --------
    >>> airborne_mask(1, 4).astype(int).tolist()
    [[0, 1, 1, 0]]
    """
    act = np.ones((int(n_uavs), int(n_samples)), dtype=bool)
    act[:, 0] = act[:, -1] = False
    return act


def _shared_clock(t: np.ndarray) -> np.ndarray | None:
    """The one clock of ``times`` when every UAV's row is the same, else None."""
    if t.ndim == 1:
        return t
    return t[0] if np.all(t == t[0]) else None


def detect_collisions(positions, collision_radius: float = 0.5, times=None, time_threshold=None, *,
                      threshold: float | None = None, active=None, method: str = "fast",
                      time_model: str = "samples", airborne_only: bool = False) -> CollisionReport:
    """Find every colliding pair of UAVs, its collision events and its closest approach.

    Implements the geometric check of the paper's section 3.3.1: two UAVs
    collide where their collision spheres of radius ``R`` intersect, i.e.
    where their distance is below ``2R`` (or ``threshold``) -- at the samples
    (the paper's rule), or, beyond the paper, in continuous time for straight
    flight between samples (``time_model='linear'``).

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        Positions of every UAV at every sample, metres.
    collision_radius : float
        Collision-sphere radius ``R``, metres (> 0; paper: 0.5).
    times : array_like, shape (n_samples,) or (n_uavs, n_samples), optional
        Sample times, seconds: one clock shared by all UAVs, or one per UAV.
        Taken from a TrajectorySet (or file) when one is passed. They match
        samples only with ``time_threshold`` or per-UAV clocks; otherwise
        they only give the reported times in seconds. Without them, times are
        reported in sample units (sample ``k`` at time ``k``).
    time_threshold : float, optional
        Compare samples whose times differ by at most this many seconds
        (>= 0). None compares samples at exactly the same time (the same
        sample on a shared clock). ``'samples'`` only.
    threshold : float, optional
        Distance threshold, metres (> 0); default ``2 * collision_radius``.
    active : array_like of bool, shape (n_uavs, n_samples), optional
        Samples to take part; inactive samples are ignored (e.g. a UAV not yet
        in the airspace). In ``'linear'``, an interval takes part for a UAV
        when both its end samples are active; where two UAVs are both active
        at a sample but share no interval (one lands as the other takes off),
        that instant is checked as at the samples.
    method : {'fast', 'brute', 'sweep', 'grid', 'kdtree'}
        Implementation (see the module notes); all give identical results.
        ``'linear'`` offers ``'fast'``, ``'brute'`` and ``'grid'``.
    time_model : {'samples', 'linear'}
        ``'samples'``: distances at the samples (the paper's rule).
        ``'linear'``: exact in continuous time for straight flight between
        consecutive samples; needs one clock shared by all UAVs, strictly
        increasing, at least 2 samples, and no ``time_threshold``.
    airborne_only : bool
        Leave out every UAV's first and last sample -- its fixed take-off and
        landing points, where it stands on its pad -- as a sensitivity case
        beyond the paper (:func:`airborne_mask`, combined with ``active``). In
        ``'linear'`` that also leaves out the first and last interval (the
        take-off and landing segments): just after take-off two UAVs whose
        pads are closer than the threshold still are, by continuity.

    Returns
    -------
    CollisionReport

    Examples
    --------
    >>> p = np.zeros((3, 2, 3)); p[1, :, 0] = 0.8; p[2, :, 0] = 5.0
    >>> r = detect_collisions(p, collision_radius=0.5)
    >>> r.pairs.tolist(), r.n_events
    ([[0, 1]], 2)
    >>> detect_collisions(p, 0.5, threshold=0.5).n_pairs
    0

    Two UAVs swap places between two samples: 4 m apart at both, they meet
    halfway, which only the continuous-time check sees.

    >>> q = np.zeros((2, 2, 3)); q[0, :, 0] = [0.0, 4.0]; q[1, :, 0] = [4.0, 0.0]
    >>> detect_collisions(q, 0.5).n_pairs
    0
    >>> r = detect_collisions(q, 0.5, time_model="linear")
    >>> r.events.tolist(), r.closest_times.tolist(), r.closest_distances.tolist()
    ([[0, 1, 0]], [0.5], [0.0])
    """
    from ..data import TrajectorySet, as_positions, as_trajectories

    time_model = choice(time_model, "time_model", TIME_MODELS)
    set_times = None
    if isinstance(positions, (TrajectorySet, str, Path)):
        swarm = as_trajectories(positions)
        positions, set_times = swarm.positions, swarm.times
    pos = as_positions(positions)
    n, s, _ = pos.shape
    thr = distance_threshold(collision_radius, threshold)
    radius = float(collision_radius)
    method = choice(method, "method", METHODS)
    linear = time_model == "linear"
    if time_threshold is not None:
        time_threshold = real(time_threshold, "time_threshold", minimum=0.0)
        if linear:
            raise InputError("time_threshold works with time_model='samples' only; 'linear' "
                             "compares UAVs at the same instant, on one shared clock")
        if times is None and set_times is None:
            raise InputError("time_threshold needs the sample times (times=...)")
    given = times if times is not None else set_times
    clock = report_clock = None
    if given is not None:
        t = finite_array(given, "times")
        if t.shape not in ((s,), (n, s)):
            raise InputError(f"times must have shape ({s},) or ({n}, {s}), got {t.shape}")
        report_clock = t
        clock = None if t.ndim == 1 and time_threshold is None else np.broadcast_to(t, (n, s))
    if active is not None:
        act = np.asarray(active)
        if act.shape != (n, s) or act.dtype != bool:
            raise InputError(f"active must be a boolean array of shape ({n}, {s}), got "
                             f"{act.dtype} {act.shape}")
    else:
        act = None
    if airborne_only:
        air = airborne_mask(n, s)
        act = air if act is None else act & air
    if linear:
        return _detect_linear(pos, thr, radius, act, method, report_clock)
    same_sample = clock is None
    if method == "fast":
        method = "grid" if same_sample else "kdtree"
    if method in ("sweep", "grid") and not same_sample:
        raise InputError(f"method {method!r} checks the same sample only; use 'kdtree' or 'brute' "
                         "with per-UAV clocks or a time threshold")
    if same_sample:
        impl = {"brute": _brute_same, "sweep": _sweep_same, "grid": _grid_same,
                "kdtree": _kdtree_same}[method]
        ev = impl(pos, thr, act)
        ev = _sorted_events(ev, n, s)
        partner = ev[:, 2].copy()
    else:
        impl = {"brute": _brute_clock, "kdtree": _kdtree_clock}[method]
        ev4 = impl(pos, thr, clock, time_threshold, act)
        ev4 = _sorted_events(ev4, n, s)
        ev, partner = ev4[:, :3], ev4[:, 3].copy()
    # the distance of each event at its samples, and when (UAV i's sample time)
    d = pos[ev[:, 1], partner] - pos[ev[:, 0], ev[:, 2]]
    dist = np.sqrt(_sq(d[:, 0], d[:, 1], d[:, 2]))
    if report_clock is None:
        when, unit = ev[:, 2].astype(float), "samples"
    else:
        when, unit = np.broadcast_to(report_clock, (n, s))[ev[:, 0], ev[:, 2]].astype(float), "s"
    return CollisionReport(pairs=_pairs_of(ev, n), events=np.ascontiguousarray(ev),
                           partner_samples=partner, n_total=n, threshold=thr,
                           collision_radius=radius, time_threshold=time_threshold,
                           event_distances=dist, event_times=when, time_unit=unit)


def _detect_linear(pos, thr, radius, act, method, report_clock) -> CollisionReport:
    """Continuous time: every interval of every pair, exact for straight flight."""
    n, s, _ = pos.shape
    if method not in LINEAR_METHODS:
        raise InputError(f"method {method!r} checks the samples only; with time_model='linear' "
                         f"use one of: {', '.join(LINEAR_METHODS)}")
    if s < 2:
        raise InputError(f"time_model='linear' needs at least 2 samples (straight flight between "
                         f"them), got {s}")
    t = None
    if report_clock is not None:
        t = _shared_clock(report_clock)
        if t is None:
            raise InputError("time_model='linear' needs one clock shared by all UAVs; per-UAV "
                             "clocks are checked at the samples only (time_model='samples')")
        if np.any(np.diff(t) <= 0):
            raise InputError("times must be strictly increasing for time_model='linear'")
    brute = method == "brute"
    impl, at_sample = (_linear_brute, _brute_same) if brute else (_linear_grid, _grid_same)
    parts = [impl(pos, thr, act), _instant_events(pos, thr, act, at_sample)]
    ev, sq, u = (np.concatenate([p[c] for p in parts]) for c in range(3))
    key = (ev[:, 0] * n + ev[:, 1]) * s + ev[:, 2]
    order = np.argsort(key, kind="stable")
    ev, sq, u = ev[order], sq[order], u[order]
    k = ev[:, 2]
    if t is None:
        when, unit = k + u, "samples"
    else:
        when, unit = np.where(u == 1.0, t[k + 1], t[k] + u * (t[k + 1] - t[k])), "s"
    return CollisionReport(pairs=_pairs_of(ev, n), events=np.ascontiguousarray(ev, dtype=np.int64),
                           partner_samples=k.copy(), n_total=n, threshold=thr,
                           collision_radius=radius, time_model="linear",
                           event_distances=np.sqrt(sq), event_times=when, time_unit=unit)


# --- shared pieces ------------------------------------------------------------------
def _sorted_events(ev: np.ndarray, n: int, s: int) -> np.ndarray:
    """Events sorted by (i, j, sample[, partner sample]), duplicates removed."""
    ev = np.asarray(ev, dtype=np.int64)
    if ev.shape[0] == 0:
        return ev
    key = ev[:, 0] * n + ev[:, 1]
    for c in range(2, ev.shape[1]):
        key = key * s + ev[:, c]
    key, first = np.unique(key, return_index=True)
    return ev[first]


def _pairs_of(ev: np.ndarray, n: int) -> np.ndarray:
    if ev.shape[0] == 0:
        return np.zeros((0, 2), dtype=np.int64)
    key = ev[:, 0] * n + ev[:, 1]
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    return np.ascontiguousarray(ev[starts, :2])


def _points(pos: np.ndarray, act):
    """Flatten (uav, sample) points, active ones only: (uav, sample, xyz)."""
    n, s, _ = pos.shape
    uav = np.repeat(np.arange(n, dtype=np.int64), s)
    smp = np.tile(np.arange(s, dtype=np.int64), n)
    xyz = pos.reshape(-1, 3)
    if act is not None:
        keep = act.reshape(-1)
        uav, smp, xyz = uav[keep], smp[keep], xyz[keep]
    return uav, smp, xyz


def _orient(ua, ub, sa, sb):
    """Events (i, j, sample_i, sample_j) with i < j from unordered point pairs."""
    swap = ua > ub
    i = np.where(swap, ub, ua)
    j = np.where(swap, ua, ub)
    si = np.where(swap, sb, sa)
    sj = np.where(swap, sa, sb)
    return np.column_stack([i, j, si, sj])


# --- same sample ----------------------------------------------------------------
def _brute_same(pos, thr, act):
    """Reference: every pair (i, j > i) at every sample."""
    n, s, _ = pos.shape
    thr2 = thr * thr
    out = []
    for i in range(n - 1):
        d = pos[i + 1:] - pos[i]
        hit = _sq(d[..., 0], d[..., 1], d[..., 2]) < thr2
        if act is not None:
            hit &= act[i + 1:] & act[i]
        jj, ss = np.nonzero(hit)
        if jj.size:
            out.append(np.column_stack([np.full(jj.size, i), jj + i + 1, ss]))
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _sweep_same(pos, thr, act):
    """Sort and sweep: within each sample, points sorted by x meet their followers."""
    n, s, _ = pos.shape
    if n < 2:
        return np.zeros((0, 3), dtype=np.int64)
    x = np.ascontiguousarray(pos[:, :, 0].T)  # (sample, uav)
    if act is not None:
        x = np.where(act.T, x, np.inf)  # inactive points sort last and meet nobody
    order = np.argsort(x, axis=1, kind="stable")
    x = np.take_along_axis(x, order, axis=1).reshape(-1)
    y = np.take_along_axis(pos[:, :, 1].T, order, axis=1).reshape(-1)
    z = np.take_along_axis(pos[:, :, 2].T, order, axis=1).reshape(-1)
    uav = order.reshape(-1)
    thr2 = thr * thr
    a = np.flatnonzero((np.arange(s * n) % n) < n - 1)
    out = []
    shift = 1
    while a.size:
        a = a[(a % n) + shift < n]  # the follower must be in the same sample's row
        b = a + shift
        with np.errstate(invalid="ignore"):  # inactive points sit at +inf
            dx = x[b] - x[a]
            ok = dx * dx < thr2  # sorted by x: farther followers only widen the gap
        a, b, dx = a[ok], b[ok], dx[ok]
        hit = _sq(dx, y[b] - y[a], z[b] - z[a]) < thr2
        if hit.any():
            ha, hb = a[hit], b[hit]
            ev = _orient(uav[ha], uav[hb], ha // n, hb // n)
            out.append(ev[:, :3])
        shift += 1
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _grid_same(pos, thr, act, block_points: int = 400_000):
    """Uniform grid in (x, y) with cells one threshold wide, per sample.

    Two points closer than the threshold lie in the same or in adjacent cells,
    so each point meets the later points of its own cell and every point of
    four of its eight neighbour cells (the other four see it from their side).
    Samples are processed in blocks to bound memory.
    """
    n, s, _ = pos.shape
    if n < 2:
        return np.zeros((0, 3), dtype=np.int64)
    per_block = max(1, block_points // n)
    out = []
    for lo in range(0, s, per_block):
        hi = min(s, lo + per_block)
        sub_act = None if act is None else act[:, lo:hi]
        ev = _grid_block(pos[:, lo:hi], thr, sub_act)
        if ev.shape[0]:
            ev[:, 2] += lo
            out.append(ev)
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _grid_block(pos, thr, act):
    uav, smp, xyz = _points(pos, act)
    if uav.size < 2:
        return np.zeros((0, 3), dtype=np.int64)
    cell = thr * (1.0 + 1e-9)  # a hair wider than the threshold: rounding never skips a cell
    order, blocks = _cell_pairs(smp, xyz[:, 0], xyz[:, 1], cell)
    uav, smp = uav[order], smp[order]
    x, y, z = (np.ascontiguousarray(xyz[order, c]) for c in range(3))
    thr2 = thr * thr
    out = []
    for a, b in blocks:
        hit = _sq(x[b] - x[a], y[b] - y[a], z[b] - z[a]) < thr2
        if hit.any():
            ha, hb = a[hit], b[hit]
            out.append(_orient(uav[ha], uav[hb], smp[ha], smp[hb])[:, :3])
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _kdtree_same(pos, thr, act):
    """A k-d tree over (x, y, z, sample * 3 * threshold): only same-sample pairs are near."""
    uav, smp, xyz = _points(pos, act)
    key = smp.astype(float) * (3.0 * thr)
    ev4 = _kdtree_pairs(uav, smp, xyz, key, thr, same_key=True, clock=None, tau=None)
    return ev4[:, :3]


# --- per-UAV clocks and time thresholds ---------------------------------------------
def _brute_clock(pos, thr, clock, tau, act):
    """Reference: every pair, every pair of samples whose times are close enough."""
    n, s, _ = pos.shape
    thr2 = thr * thr
    out = []
    for i in range(n - 1):
        for j in range(i + 1, n):
            if tau is None:
                tmatch = clock[i][:, None] == clock[j][None, :]
            else:
                tmatch = np.abs(clock[i][:, None] - clock[j][None, :]) <= tau
            d = pos[j][None, :, :] - pos[i][:, None, :]
            hit = tmatch & (_sq(d[..., 0], d[..., 1], d[..., 2]) < thr2)
            if act is not None:
                hit &= act[i][:, None] & act[j][None, :]
            si, sj = np.nonzero(hit)
            if si.size:
                out.append(np.column_stack([np.full(si.size, i), np.full(si.size, j), si, sj]))
    return np.concatenate(out) if out else np.zeros((0, 4), dtype=np.int64)


def _kdtree_clock(pos, thr, clock, tau, act):
    """A k-d tree over (x, y, z, scaled time); candidates are then checked exactly."""
    n, s, _ = pos.shape
    uav, smp, xyz = _points(pos, act)
    t = clock.reshape(-1) if act is None else clock.reshape(-1)[act.reshape(-1)]
    if tau is None or tau == 0.0:
        # exact time matches: number the distinct times, put them 3 thresholds apart
        _, group = np.unique(t, return_inverse=True)
        key = group.astype(float) * (3.0 * thr)
        return _kdtree_pairs(uav, smp, xyz, key, thr, same_key=True, clock=t, tau=0.0)
    key = t * (thr / tau)  # |dt| <= tau  <=>  |key difference| <= thr
    return _kdtree_pairs(uav, smp, xyz, key, thr, same_key=False, clock=t, tau=tau)


def _kdtree_pairs(uav, smp, xyz, key, thr, *, same_key, clock, tau):
    from scipy.spatial import cKDTree

    if uav.size < 2:
        return np.zeros((0, 4), dtype=np.int64)
    pts = np.column_stack([xyz, key])
    tree = cKDTree(pts, balanced_tree=False, compact_nodes=False)
    # a hair wider than the threshold, so rounding in the scaled time never drops a pair
    cand = tree.query_pairs(r=thr * (1.0 + 1e-9), p=np.inf, output_type="ndarray")
    if cand.size == 0:
        return np.zeros((0, 4), dtype=np.int64)
    a, b = cand[:, 0], cand[:, 1]
    ok = uav[a] != uav[b]
    if same_key:
        ok &= key[a] == key[b]
    else:
        ok &= np.abs(clock[a] - clock[b]) <= tau
    a, b = a[ok], b[ok]
    d = xyz[b] - xyz[a]
    hit = _sq(d[:, 0], d[:, 1], d[:, 2]) < thr * thr
    a, b = a[hit], b[hit]
    return _orient(uav[a], uav[b], smp[a], smp[b])
