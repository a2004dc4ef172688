"""Collision detection with collision spheres (paper section 3.3.1; :ref:`methods-icdab-detection`).

Every UAV carries a sphere of radius ``R`` (the *collision radius*). Two UAVs
collide where they come closer than the *distance threshold*, by default
``2R`` (the spheres intersect). Two time models say where distances are taken
(``time_model``, :mod:`.safety`):

* ``'samples'`` (the paper's rule): at the samples only -- at the same
  sample, or more generally at samples whose times differ by at most a *time
  threshold*. A pair that passes through each other between two samples is
  not seen.
* ``'linear'`` (beyond the paper, the default of every safety function): in
  continuous time, for straight flight at constant speed between consecutive
  samples (what a waypoint follower flies). Over each interval the distance
  of two UAVs has a closed-form minimum (:mod:`uavstudy._kernels.continuous`), so the check is
  exact, not a finer sampling. An event is then ``(i, j, interval)``,
  interval ``k`` running from sample ``k`` to ``k + 1``. Every pair found at
  the samples is found here too.

At the samples four implementations (:mod:`.backends`) give the same answer
bit for bit; in continuous time two (:mod:`uavstudy._kernels.continuous`). ``method="fast"``
picks ``grid`` for same-sample checks and in continuous time (its cost grows
with the number of close pairs, not with the square of the swarm), and
``kdtree`` otherwise. A swarm checked several times (avoidance, batching, the
schedule) is a :class:`~uavstudy.icdab.Swarm`, which finds its conflicts once.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .._checks import InputError, choice, finite_array, positive, real
from ..paper import COLLISION_RADIUS
from .._kernels.grid import _sq
from .backends import (_brute_clock, _brute_same, _grid_same, _kdtree_clock, _kdtree_same,
                       _sweep_same)
from .._kernels.continuous import _instant_events, _linear_brute, _linear_grid
from .report import CollisionReport, _pairs_of
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS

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


def detect_collisions(positions, *, threshold: float | None = None, times=None,
                      time_threshold=None, active=None, method: str = "fast",
                      time_model: str = DEFAULT_TIME_MODEL,
                      airborne_only: bool = False) -> CollisionReport:
    """Find every colliding pair of UAVs, its collision events and its closest approach.

    Implements the geometric check of the paper's section 3.3.1: two UAVs
    collide where their collision spheres of radius ``R`` intersect, i.e.
    where their distance is below ``2R`` (or ``threshold``) -- at the samples
    (the paper's rule), or, beyond the paper, in continuous time for straight
    flight between samples (``time_model='linear'``, the default: the
    study's safety reading, :mod:`.safety`).

    Parameters
    ----------
    positions : TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        Positions of every UAV at every sample, metres.
    threshold : float, optional
        The distance threshold, metres (> 0); default ``2R`` of the paper
        (:class:`SafetyParams`, 1 m).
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
    active : array_like of bool, shape (n_uavs, n_samples), optional
        Samples to take part; inactive samples are ignored (e.g. a UAV not yet
        in the airspace). In ``'linear'``, an interval takes part for a UAV
        when both its end samples are active; where two UAVs are both active
        at a sample but share no interval (one lands as the other takes off),
        that instant is checked as at the samples.
    method : {'fast', 'brute', 'sweep', 'grid', 'kdtree'}
        Implementation (see the module notes); all give identical results.
        ``'linear'`` offers ``'fast'``, ``'brute'`` and ``'grid'``.
    time_model : {'linear', 'samples'}
        ``'linear'`` (the default): exact in continuous time for straight
        flight between consecutive samples; needs one clock shared by all
        UAVs, strictly increasing, at least 2 samples, and no
        ``time_threshold``. ``'samples'``: distances at the samples (the
        paper's rule, and its counts).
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
        Its ``collision_radius`` is the paper's ``R`` when ``threshold`` is
        left at ``2R``, and None when a threshold is given.

    Examples
    --------
    >>> p = np.zeros((3, 2, 3)); p[1, :, 0] = 0.8; p[2, :, 0] = 5.0
    >>> r = detect_collisions(p, time_model="samples")
    >>> r.pairs.tolist(), r.n_events
    ([[0, 1]], 2)
    >>> detect_collisions(p, threshold=0.5, time_model="samples").n_pairs
    0

    Two UAVs swap places between two samples: 4 m apart at both, they meet
    halfway, which only the continuous-time check sees.

    >>> q = np.zeros((2, 2, 3)); q[0, :, 0] = [0.0, 4.0]; q[1, :, 0] = [4.0, 0.0]
    >>> detect_collisions(q, time_model="samples").n_pairs
    0
    >>> r = detect_collisions(q)
    >>> r.events.tolist(), r.closest_times.tolist(), r.closest_distances.tolist()
    ([[0, 1, 0]], [0.5], [0.0])
    """
    if threshold is None:
        radius, thr = COLLISION_RADIUS, 2.0 * COLLISION_RADIUS
    else:
        radius, thr = None, positive(threshold, "threshold")
    return _detect(positions, threshold=thr, radius=radius, times=times,
                   time_threshold=time_threshold, active=active, method=method,
                   time_model=time_model, airborne_only=airborne_only)


def _detect(positions, *, threshold: float, radius: float | None, times=None,
            time_threshold=None, active=None, method: str = "fast",
            time_model: str = DEFAULT_TIME_MODEL, airborne_only: bool = False) -> CollisionReport:
    """:func:`detect_collisions` at a distance threshold already checked."""
    from ..data import TrajectorySet, as_positions, as_trajectories

    time_model = choice(time_model, "time_model", TIME_MODELS)
    set_times = None
    if isinstance(positions, (TrajectorySet, str, Path)):
        swarm = as_trajectories(positions)
        positions, set_times = swarm.positions, swarm.times
    pos = as_positions(positions)
    n, s, _ = pos.shape
    thr = float(threshold)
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
        ev = _sorted_events(impl(pos, thr, act), n, s)
        partner = ev[:, 2].copy()
    else:
        impl = {"brute": _brute_clock, "kdtree": _kdtree_clock}[method]
        ev4 = _sorted_events(impl(pos, thr, clock, time_threshold, act), n, s)
        ev, partner = ev4[:, :3], ev4[:, 3].copy()
    return _sample_report(pos, ev, partner, thr, radius, report_clock, time_threshold)


def _sample_report(pos, ev, partner, thr, radius, report_clock, time_threshold=None):
    """The report of sorted events at the samples, with each event's distance and time."""
    n, s, _ = pos.shape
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


def _linear_clock(report_clock, s: int) -> np.ndarray | None:
    """The one shared, strictly increasing clock that continuous time needs (None: samples)."""
    if s < 2:
        raise InputError(f"time_model='linear' needs at least 2 samples (straight flight between "
                         f"them), got {s}")
    if report_clock is None:
        return None
    t = _shared_clock(report_clock)
    if t is None:
        raise InputError("time_model='linear' needs one clock shared by all UAVs; per-UAV "
                         "clocks are checked at the samples only (time_model='samples')")
    if np.any(np.diff(t) <= 0):
        raise InputError("times must be strictly increasing for time_model='linear'")
    return t


def _detect_linear(pos, thr, radius, act, method, report_clock) -> CollisionReport:
    """Continuous time: every interval of every pair, exact for straight flight."""
    n, s, _ = pos.shape
    if method not in LINEAR_METHODS:
        raise InputError(f"method {method!r} checks the samples only; with time_model='linear' "
                         f"use one of: {', '.join(LINEAR_METHODS)}")
    t = _linear_clock(report_clock, s)
    brute = method == "brute"
    impl, at_sample = (_linear_brute, _brute_same) if brute else (_linear_grid, _grid_same)
    parts = [impl(pos, thr, act), _instant_events(pos, thr, act, at_sample)]
    ev, sq, u = (np.concatenate([p[c] for p in parts]) for c in range(3))
    return _linear_report(ev, sq, u, n, s, thr, radius, t)


def _linear_report(ev, sq, u, n, s, thr, radius, t) -> CollisionReport:
    """The report of continuous-time events ``(i, j, interval)``, each sorted into place."""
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
