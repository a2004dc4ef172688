"""One swarm, checked once: validated paths and safety parameters with their conflicts cached.

Beyond the paper's algorithm, not its results: ICDAB asks the same questions
of the same paths many times -- avoidance, the batching, the schedule's
search, each take-off strategy, each safe distance of Table 9 -- and a
:class:`Swarm` answers each once. It holds the validated positions, their
clock and a :class:`~uavstudy.icdab.SafetyParams`, and caches

* each time model's conflict events (:meth:`Swarm.conflicts`), and the
  airborne-only view as a filter of them, not a second detection;
* the *horizontal candidates*: the pairs whose (x, y) distance is below the
  threshold, at each sample and over each interval. A conflict in 3-D is one
  in (x, y) too, so the conflicts are found among these alone;
* the close points of the schedule's search (:meth:`Swarm.close_points`).

:meth:`Swarm.with_positions` gives the swarm after a change of its paths. A
change of altitudes only (avoidance's lift, the paper's direction) keeps the
horizontal candidates, so the swarm after avoidance finds its conflicts
among them in a few milliseconds, in both time models, with the same events,
bit for bit, as a new detection (:ref:`methods-icdab-swarm`).
"""
from __future__ import annotations

import os
from typing import Any

import numpy as np

from .._checks import InputError, choice, finite_array
from .._display import SummaryDisplay
from .._kernels.grid import _sq
from .backends import _grid_same
from .._kernels.continuous import _closest, _linear_grid
from .detection import _detect, _linear_clock, _linear_report, _sample_report, _sorted_events
from .report import CollisionReport
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS, SafetyParams

__all__ = ["Swarm", "as_swarm", "close_points"]

#: Up to this many (UAV, sample) points the close points come from one (x, y) tree shared by
#: every altitude-only change; above it, from one 3-D tree per set of paths (less memory).
_SHARED_CLOSE_POINTS = 250_000


class Swarm(SummaryDisplay):
    """A swarm's validated paths and safety parameters, with its conflicts found once.

    Avoidance, batching, the schedule's check and search, the take-off
    strategies and the seed records take a Swarm; every function that takes
    one also takes trajectories (a TrajectorySet, a path or an array), made
    into a Swarm with the paper's safety parameters.

    Parameters
    ----------
    data : TrajectorySet, path or array_like, shape (n_uavs, n_samples, 3)
        The paths, metres.
    safety : SafetyParams, optional
        The collision radius, safe distance, threshold and margin (default:
        the paper's).
    times : array_like, shape (n_samples,), optional
        Sample times of a bare array, seconds (a set or a file carries its
        own). Without them a bare array's conflicts are reported in sample
        units, and anything that needs seconds (the schedule, a smooth
        padding) takes the samples as 1 s apart, with an AssumptionWarning.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> s = Swarm(generate_swarm(40, seed=3))
    >>> s.conflicts("samples").n_pairs <= s.conflicts().n_pairs  # continuous time sees more
    True
    >>> lifted = s.positions.copy(); lifted[0, 1:-1, 2] += 50.0  # UAV 0, 50 m higher
    >>> after = s.with_positions(lifted)  # the (x, y) candidates are kept: altitudes only
    >>> sum(0 in p for p in after.conflicts().pairs.tolist())  # its pads only: none here
    0
    """

    def __init__(self, data: Any, safety: SafetyParams | None = None, *, times: Any = None):
        from ..data import TrajectorySet, as_positions, as_trajectories

        if isinstance(data, Swarm):
            data = data.trajectories
        if safety is None:
            safety = SafetyParams()
        elif not isinstance(safety, SafetyParams):
            raise InputError(f"safety must be a uavstudy.icdab.SafetyParams, got "
                             f"{type(safety).__name__}")
        self._safety = safety
        self._set = None
        if isinstance(data, (TrajectorySet, str, os.PathLike)) or times is not None:
            self._set = as_trajectories(data, times=times)
            pos, clock = self._set.positions, self._set.times
        else:
            pos, clock = _frozen(as_positions(data, "data")), None
        self._init(pos, clock, None)

    def _init(self, positions: np.ndarray, times, horizontal) -> None:
        self._positions = positions
        self._times = times
        self._horizontal = horizontal
        self._reports: dict = {}
        self._close = None

    # --- what it is ----------------------------------------------------------------------------
    @property
    def safety(self) -> SafetyParams:
        """The safety parameters of every check."""
        return self._safety

    @property
    def positions(self) -> np.ndarray:
        """The paths, shape (n_uavs, n_samples, 3), metres (read only)."""
        return self._positions

    @property
    def times(self) -> np.ndarray | None:
        """The sample times, seconds (None for a bare array given without them)."""
        return self._times

    @property
    def trajectories(self):
        """The paths as a :class:`~uavstudy.data.TrajectorySet` (a bare array's: 1 s apart)."""
        if self._set is None:
            from ..data import as_trajectories

            self._set = as_trajectories(self._positions, times=self._times)
            self._times = self._set.times
        return self._set

    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self._positions.shape[0])

    @property
    def n_samples(self) -> int:
        """Samples of every path."""
        return int(self._positions.shape[1])

    @property
    def threshold(self) -> float:
        """The distance threshold of every check, metres (:attr:`SafetyParams.distance`)."""
        return self._safety.distance

    # --- new swarms from this one ----------------------------------------------------------------
    def with_positions(self, positions: Any, **metadata: Any) -> "Swarm":
        """The same swarm flying other paths (same clock and safety parameters).

        Where only altitudes differ (``x`` and ``y`` bit-identical), the new
        swarm keeps the horizontal candidates, so its conflicts cost a few
        milliseconds; otherwise it starts afresh. ``metadata`` goes into its
        TrajectorySet.
        """
        pos = finite_array(positions, "positions", shape=self._positions.shape)
        pos = pos if not pos.flags.writeable else _frozen(pos)
        z_only = np.array_equal(pos[..., :2], self._positions[..., :2])
        out = Swarm.__new__(Swarm)
        out._safety = self._safety
        out._set = None
        if self._set is not None:
            out._set = self._set.with_positions(pos, **metadata)
            pos = out._set.positions
        out._init(pos, self._times, self._horizontal if z_only else None)
        return out

    def with_safety(self, **changes: Any) -> "Swarm":
        """The same paths under changed safety parameters (:meth:`SafetyParams.replace`).

        What the distance threshold fixes is kept when it does not change
        (a new safe distance changes avoidance's lift only).
        """
        safety = self._safety.replace(**changes)
        out = Swarm.__new__(Swarm)
        out._safety = safety
        out._set = self._set
        same = safety.distance == self._safety.distance
        out._init(self._positions, self._times, self._horizontal if same else None)
        if same:
            out._reports = {k: _with_radius(r, safety) for k, r in self._reports.items()}
            out._close = self._close
        return out

    # --- what it caches -------------------------------------------------------------------------
    def conflicts(self, time_model: str = DEFAULT_TIME_MODEL, *,
                  airborne_only: bool = False) -> CollisionReport:
        """Every conflicting pair of the swarm (all UAVs taking off together), found once.

        The same report as :func:`~uavstudy.icdab.detect_collisions` at the
        swarm's threshold, in ``time_model``: ``'linear'`` (the default, the
        study's safety reading, continuous time for straight flight between
        samples) or ``'samples'`` (the paper's rule). ``airborne_only`` leaves
        every UAV's fixed take-off and landing samples (and, in continuous
        time, its first and last interval) out: a filter of the full report.
        """
        time_model = choice(time_model, "time_model", TIME_MODELS)
        key = (time_model, bool(airborne_only))
        report = self._reports.get(key)
        if report is None:
            report = (self._airborne(time_model) if airborne_only
                      else self._detect(time_model))
            self._reports[key] = report
        return report

    def close_points(self) -> tuple:
        """Every pair of points of two UAVs closer than the threshold, at any two samples.

        The raw material of the schedule's delay curve
        (:func:`~uavstudy.icdab.collision_curve`), found once per set of paths.

        Returns
        -------
        (ua, sa, ub, sb) : tuple of numpy.ndarray of int
            UAV and sample of the first and the second point of each pair.
        """
        if self._close is None:
            n, s, _ = self._positions.shape
            pairs = self._shared().close_pairs() if n * s <= _SHARED_CLOSE_POINTS else None
            if pairs is None:
                self._close = close_points(self._positions, self.threshold)
            else:
                a, b, dxy = pairs
                z = self._positions[..., 2].reshape(-1)
                dz = z[b] - z[a]
                thr = self.threshold
                keep = dxy + dz * dz < thr * thr  # = _sq(dx, dy, dz), summed in that order
                a, b = a[keep], b[keep]
                self._close = (a // s, a % s, b // s, b % s)
        return self._close

    # --- how -----------------------------------------------------------------------------------
    def _shared(self) -> "_Horizontal":
        if self._horizontal is None:
            self._horizontal = _Horizontal(self._positions[..., :2], self.threshold)
        return self._horizontal

    def _detect(self, time_model: str) -> CollisionReport:
        """Conflicts among the horizontal candidates, computed as a full detection computes them."""
        pos, thr = self._positions, self.threshold
        n, s, _ = pos.shape
        radius = self._safety.collision_radius
        if time_model == "samples":
            ev = self._shared().samples()
            d = pos[ev[:, 1], ev[:, 2]] - pos[ev[:, 0], ev[:, 2]]
            ev = _sorted_events(ev[_sq(d[:, 0], d[:, 1], d[:, 2]) < thr * thr], n, s)
            return _sample_report(pos, ev, ev[:, 2].copy(), thr, radius, self._times)
        t = _linear_clock(self._times, s)
        ev = self._shared().intervals()
        i, j, k = ev[:, 0], ev[:, 1], ev[:, 2]
        d0 = pos[j, k] - pos[i, k]
        d1 = pos[j, k + 1] - pos[i, k + 1]
        sq, u = _closest(d0[:, 0], d0[:, 1], d0[:, 2], d1[:, 0], d1[:, 1], d1[:, 2])
        hit = sq < thr * thr
        return _linear_report(ev[hit], sq[hit], u[hit], n, s, thr, radius, t)

    def _airborne(self, time_model: str) -> CollisionReport:
        """The airborne-only view: the full report without the pads' samples (or intervals)."""
        n, s, _ = self._positions.shape
        if time_model == "linear" and s < 4:  # no interval is airborne: instants only
            return _detect(self._positions, threshold=self.threshold,
                           radius=self._safety.collision_radius, times=self._times,
                           time_model="linear", airborne_only=True)
        full = self.conflicts(time_model)
        k = full.events[:, 2]
        last = s - 2 if time_model == "samples" else s - 3
        return full.select((k >= 1) & (k <= last))

    def _zindex(self, airborne_only: bool = False) -> tuple:
        """The horizontal candidates at the samples, indexed per UAV (avoidance's z checker).

        Returns ``(dxy, other, sample, lo, hi)``: for UAV ``u`` the rows
        ``lo[u]:hi[u]`` hold each horizontally close UAV, the sample and the
        squared (x, y) distance there, sorted by (other, sample).
        """
        return self._shared().zindex(self._positions, airborne_only)

    def _display_items(self) -> list:
        items = [("n_uavs", self.n_uavs), ("n_samples", self.n_samples),
                 ("threshold_m", self.threshold),
                 ("collision_radius_m", self._safety.collision_radius),
                 ("safe_distance_m", self._safety.safe_distance)]
        for (model, air), report in self._reports.items():
            if not air:
                items.append((f"n_pairs_{model}", report.n_pairs))
        return items


class _Horizontal:
    """What the paths' (x, y) alone fix, shared by every altitude-only change of them."""

    def __init__(self, xy: np.ndarray, threshold: float) -> None:
        self.xy, self.threshold = xy, float(threshold)
        self._samples = self._intervals = self._close = None
        self._zindex: dict = {}

    def _flat(self) -> np.ndarray:
        n, s, _ = self.xy.shape
        flat = np.zeros((n, s, 3))
        flat[..., :2] = self.xy
        return flat

    def samples(self) -> np.ndarray:
        """Events ``(i, j, sample)`` closer than the threshold in (x, y): exactly the superset.

        ``dx*dx + dy*dy + dz*dz`` never rounds below ``dx*dx + dy*dy``, so every
        3-D collision at a sample is among these.
        """
        if self._samples is None:
            self._samples = np.asarray(_grid_same(self._flat(), self.threshold, None),
                                       dtype=np.int64).reshape(-1, 3)
        return self._samples

    def intervals(self) -> np.ndarray:
        """Events ``(i, j, interval)`` whose (x, y) segments come closer than the threshold.

        A 3-D closest approach is never below the (x, y) one; a relative
        margin of 1e-9 on the threshold, far above the rounding of either,
        keeps every 3-D conflict among these.
        """
        if self._intervals is None:
            reach = self.threshold * (1.0 + 1e-9)
            self._intervals = np.asarray(_linear_grid(self._flat(), reach, None)[0],
                                         dtype=np.int64).reshape(-1, 3)
        return self._intervals

    def close_pairs(self) -> tuple:
        """Points of two UAVs closer than the threshold in (x, y), at any two samples.

        Returns the flat indices ``(a, b)`` and their squared (x, y) distance
        ``dx*dx + dy*dy``: a 3-D distance is below the threshold only among
        these, and adding ``dz*dz`` to it gives the 3-D one bit for bit.
        """
        if self._close is None:
            from scipy.spatial import cKDTree

            n, s, _ = self.xy.shape
            pts = self.xy.reshape(-1, 2)
            # Euclidean balls, widened by a relative 1e-9 far above the tree's rounding:
            # a superset of the pairs with dx*dx + dy*dy below the threshold's square
            reach = self.threshold * (1.0 + 1e-9)
            cand = cKDTree(pts).query_pairs(r=reach, output_type="ndarray")
            a, b = cand[:, 0], cand[:, 1]
            keep = a // s != b // s  # two points of one UAV are no conflict
            a, b = a[keep], b[keep]
            dx, dy = pts[b, 0] - pts[a, 0], pts[b, 1] - pts[a, 1]
            dxy = dx * dx + dy * dy
            near = dxy < self.threshold * self.threshold
            self._close = (a[near], b[near], dxy[near])
        return self._close

    def zindex(self, pos: np.ndarray, airborne_only: bool) -> tuple:
        key = bool(airborne_only)
        if key not in self._zindex:
            n, s, _ = pos.shape
            ev = self.samples()
            if airborne_only:
                ev = ev[(ev[:, 2] >= 1) & (ev[:, 2] <= s - 2)]
            u = np.concatenate([ev[:, 0], ev[:, 1]])
            v = np.concatenate([ev[:, 1], ev[:, 0]])
            smp = np.concatenate([ev[:, 2], ev[:, 2]])
            order = np.lexsort((smp, v, u))
            u, v, smp = u[order], v[order], smp[order]
            dx = pos[u, smp, 0] - pos[v, smp, 0]
            dy = pos[u, smp, 1] - pos[v, smp, 1]
            bounds = np.searchsorted(u, np.arange(n + 1))
            self._zindex[key] = (dx * dx + dy * dy, v, smp, bounds[:-1], bounds[1:])
        return self._zindex[key]


def _frozen(arr: np.ndarray) -> np.ndarray:
    out = np.array(arr, dtype=float, order="C")
    out.setflags(write=False)
    return out


def _with_radius(report: CollisionReport, safety: SafetyParams) -> CollisionReport:
    """A report carried to new safety parameters of the same distance (its radius restated)."""
    if report.collision_radius == safety.collision_radius:
        return report
    import dataclasses

    return dataclasses.replace(report, collision_radius=safety.collision_radius)


def close_points(positions: Any, threshold: float) -> tuple:
    """Every pair of points of two different UAVs closer than ``threshold``, at any two samples.

    The raw material of :func:`~uavstudy.icdab.collision_curve` (one k-d tree
    over every (UAV, sample) point), which depends on the paths only; a
    :class:`Swarm` finds it once (:meth:`Swarm.close_points`).

    Returns
    -------
    (ua, sa, ub, sb) : tuple of numpy.ndarray of int
        UAV and sample of the first and the second point of each pair.
    """
    from scipy.spatial import cKDTree

    from .._checks import positive
    from ..data import as_positions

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


def as_swarm(data: Any) -> Swarm:
    """``data`` as a :class:`Swarm`: itself, or trajectories with the paper's safety parameters.

    Every function of ICDAB that takes a swarm takes plain trajectories too (a
    TrajectorySet, a path or an array) through this.
    """
    return data if isinstance(data, Swarm) else Swarm(data)
