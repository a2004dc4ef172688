"""Collision avoidance with a padding array, a tracking array and a batching list.

Paper section 3.3.2; :ref:`methods-icdab-avoidance`. For a colliding pair (UAV1, UAV2) at
sample ``w``, UAV1's path is changed by one *manoeuvre*: a padding (by default
the paper's *padding array*, a triangle that rises linearly from 0 to ``2R +
safe distance`` over ``w - k .. w`` and falls back to 0 over ``w .. w + k``)
along a direction (by default straight up). Both are strategy objects
(:mod:`.strategies`): ``padding=`` and ``direction=`` take a registered name
or an instance. The *tracking array* counts every UAV's manipulations. After
each change the changed UAV is checked again against all others, and the
whole swarm is swept again until a pass changes nothing.

* ``standard`` avoidance has no limit. It cannot end while a pair collides at
  a sample that no padding moves (the fixed take-off and landing samples):
  the run stops at a stated manipulation budget and reports it.
* ``modified`` avoidance allows at most ``limit`` manipulations per UAV (paper:
  10). When UAV1 is at the limit UAV2 is changed instead; when both are, both
  go to the *batching list* (two entries) and take no further part.

The rules where the paper is silent (:ref:`methods-icdab-avoidance`):

* UAV1 is the UAV being checked: in a sweep, each UAV in index order; after a
  change, the UAV just changed. Its partner is the lowest-indexed UAV it
  collides with, at their earliest colliding sample.
* ``alignment='centred'``: the padding array is centred on ``w`` and cut off at
  the ends; the first and last samples (take-off and landing points) never
  move. ``alignment='as_coded'``: the authors' loop, which starts the array at
  ``max(w - k, first sample)`` and cuts its tail at the last sample (so the
  landing sample can move).
* ``direction='z'`` lifts UAV1 (the paper); ``direction='away'`` moves it along
  the 3-D unit vector from UAV2 to UAV1 at the collision sample (straight up
  where the two coincide).

Collisions are checked at the samples (the paper's rule), as the paper's
avoidance does, on a :class:`~uavstudy.icdab.Swarm`: its conflicts before
avoidance, and its horizontal candidates for the altitude-only checker, are
found once; the swarm after avoidance keeps them. Beyond the paper,
``airborne_only=True`` leaves every UAV's fixed take-off and landing samples
out of those checks (a sensitivity case: what avoidance leaves when the pad
collisions do not count), and ``padding="smooth"`` is a lift sized to the
flight model's limits.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import InputError, choice, positive, positive_int
from .._display import SummaryDisplay
from ..data import as_positions
from ..data.convert import Trajectories
from ..paper import MANIPULATION_LIMIT, PADDING_HALF_WIDTH
from .._kernels.grid import _sq
from .swarm import as_swarm
from .report import CollisionReport
from .smooth import SmoothPadding
from .strategies import (ALIGNMENTS, AwayFromOther, Direction, Padding, TrianglePadding,
                         VerticalLift, get_direction, get_padding, padding_array, padding_window,
                         strategy_record)
from .swarm import Swarm

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "ALIGNMENTS",
    "DIRECTIONS",
    "MODES",
    "AvoidanceResult",
    "apply_padding",
    "avoid_collisions",
    "avoidance_memory",
    "avoidance_sweep",
    "padding_array",
    "padding_window",
    "path_lengths",
]

MODES = ("modified", "standard")
#: The built-in directions (``uavstudy.icdab.direction_names()`` lists every registered one).
DIRECTIONS = ("z", "away")
DEFAULT_BUDGET = 20_000
_BUILTIN = (TrianglePadding, SmoothPadding, VerticalLift, AwayFromOther)


def apply_padding(positions: np.ndarray, uav: int, other: int, sample: int,
                  padding: str | Padding = "triangle", direction: str | Direction = "z", *,
                  height: float, k: int = PADDING_HALF_WIDTH, times: np.ndarray | None = None,
                  alignment: str = "centred") -> np.ndarray:
    """Apply one manoeuvre to one UAV's path in place; return the samples changed.

    Parameters
    ----------
    positions : numpy.ndarray, shape (n_uavs, n_samples, 3)
        Changed in place.
    uav, other : int
        The UAV that moves (UAV1) and the one it avoids (UAV2).
    sample : int
        Collision sample.
    padding : str or Padding
        A registered name (``'triangle'``, the paper's) or an instance.
    direction : str or Direction
        A registered name (``'z'``, the paper's; ``'away'``) or an instance.
    height : float
        ``2R + safe_distance``, metres.
    k : int
        Half-width of the padding window, samples.
    times : numpy.ndarray, optional
        Sample times, seconds (for paddings that need them).
    alignment : {'centred', 'as_coded'}

    Returns
    -------
    numpy.ndarray
        Sample indices that were changed.

    Examples
    --------
    >>> p = np.zeros((2, 21, 3)); p[1, :, 0] = 0.6
    >>> apply_padding(p, 0, 1, 10, direction="away", height=1.5).tolist()[:3]
    [5, 6, 7]
    >>> float(p[0, 10, 0])
    -1.5
    """
    pad, way = get_padding(padding), get_direction(direction)
    choice(alignment, "alignment", ALIGNMENTS)
    return _manoeuvre(positions, uav, other, sample, pad, way, float(height), int(k), times,
                      alignment)


def _manoeuvre(positions: np.ndarray, uav: int, other: int, sample: int, padding: Padding,
               direction: Direction, height: float, k: int, times: np.ndarray | None,
               alignment: str, profiles: dict | None = None) -> np.ndarray:
    """One manoeuvre: the padding's profile along the direction's unit vector.

    The answers of a user's strategy are checked; the built-in ones are trusted,
    and their profiles, which depend on the collision sample alone within one
    run, are kept in ``profiles`` when it is given.
    """
    n_samples = positions.shape[1]
    if type(padding) in _BUILTIN:
        got = None if profiles is None else profiles.get(sample)
        if got is None:
            got = padding.profile(sample, n_samples, height=height, k=k, times=times,
                                  alignment=alignment)
            if profiles is not None:
                profiles[sample] = got
        samples, lifts = got
    else:
        samples, lifts = padding.checked_profile(sample, n_samples, height=height, k=k,
                                                 times=times, alignment=alignment)
    if type(direction) is VerticalLift:  # the paper's lift, straight up: altitudes only
        positions[uav, samples, 2] += lifts
        return samples
    if type(direction) in _BUILTIN:
        unit = direction.unit(positions, uav, other, sample)
    else:
        unit = direction.checked_unit(positions, uav, other, sample)
    if direction.vertical:
        positions[uav, samples, 2] += lifts if unit[2] == 1.0 else lifts * unit[2]
    else:
        positions[uav, samples] += lifts[:, None] * unit[None, :]
    return samples


def path_lengths(data: Trajectories) -> np.ndarray:
    """Length of every UAV's polyline path, metres, shape (n_uavs,).

    Parameters
    ----------
    data : TrajectorySet, path or array_like (n_uavs, n_samples, 3)

    Examples
    --------
    >>> p = np.zeros((1, 3, 3)); p[0, 1, 0] = 3.0; p[0, 2] = [3.0, 4.0, 0.0]
    >>> path_lengths(p).tolist()
    [7.0]
    """
    pos = as_positions(data, "data")
    return np.sqrt((np.diff(pos, axis=1) ** 2).sum(axis=-1)).sum(axis=1)


def avoidance_memory(n_uavs: int, n_samples: int) -> int:
    """Bytes that avoidance on a swarm of this size needs at least (the paths, copied).

    The paths after avoidance, the swarm's horizontal copy, and the arrays
    of two collision detections: about five copies of the positions.
    """
    return 5 * n_uavs * n_samples * 3 * 8


@dataclass(frozen=True, eq=False, repr=False)
class AvoidanceResult(SummaryDisplay):
    """Outcome of collision avoidance.

    Attributes
    ----------
    positions : numpy.ndarray, shape (n_uavs, n_samples, 3)
        Paths after avoidance.
    mode : str
        ``'modified'`` or ``'standard'``.
    converged : bool
        True when a full pass changed nothing.
    manipulations : numpy.ndarray, shape (n_uavs,)
        The tracking array: manipulations per UAV.
    batching_list : list of int
        UAVs for which avoidance failed, in the order they were listed.
    passes : int
        Sweeps over the swarm.
    budget : int or None
        Manipulation budget of a standard run (None for modified).
    budget_exhausted : bool
        The standard run stopped at its budget.
    log : numpy.ndarray, shape (m, 3)
        Every manipulation in order: (UAV changed, UAV avoided, sample).
    unremovable_pairs : numpy.ndarray, shape (p, 2)
        Pairs that, on the input paths, collide at a sample the padding never
        moves. Standard avoidance cannot end while any exists.
    remaining : CollisionReport
        Detection over all UAVs (listed ones included) after avoidance, at the
        samples.
    parameters : dict
        Every setting, with the padding's and direction's names and configs.
    swarm : Swarm
        The swarm after avoidance (its conflicts in either time model are
        found from what the swarm before avoidance already knew).
    """

    positions: np.ndarray
    mode: str
    converged: bool
    manipulations: np.ndarray
    batching_list: list
    passes: int
    budget: int | None
    budget_exhausted: bool
    log: np.ndarray
    unremovable_pairs: np.ndarray
    remaining: CollisionReport
    parameters: dict = field(default_factory=dict)
    swarm: Any = None

    @property
    def total_manipulations(self) -> int:
        """Sum of the tracking array."""
        return int(self.manipulations.sum())

    @property
    def remaining_pairs(self) -> int:
        """Colliding pairs after avoidance, over all UAVs."""
        return self.remaining.n_pairs

    def _display_items(self) -> list:
        state = "converged" if self.converged else (
            "stopped at its budget" if self.budget_exhausted else "not converged")
        return [("mode", self.mode), ("state", state),
                ("n_manipulations", self.total_manipulations),
                ("n_uavs_manipulated", int(np.count_nonzero(self.manipulations))),
                ("n_listed_uavs", len(self.batching_list)),
                ("n_remaining_pairs", self.remaining.n_pairs),
                ("padding", self.parameters.get("padding")),
                ("direction", self.parameters.get("direction"))]

    def to_frame(self) -> "pd.DataFrame":
        """The log of manipulations, one row each, in order, with the tracking array.

        Columns: ``uav`` (the UAV changed), ``other`` (the UAV it avoided),
        ``sample`` (their collision sample), ``count`` (the tracking-array
        value of ``uav`` after this manipulation) and ``listed`` (``uav`` ended
        on the batching list).
        """
        import pandas as pd

        log = self.log
        movers = log[:, 0]
        count = np.zeros(log.shape[0], dtype=np.int64)
        seen = np.zeros(self.manipulations.size, dtype=np.int64)
        for i, u in enumerate(movers.tolist()):
            seen[u] += 1
            count[i] = seen[u]
        listed = np.zeros(self.manipulations.size, dtype=bool)
        listed[list(self.batching_list)] = True
        frame = pd.DataFrame({"uav": movers, "other": log[:, 1], "sample": log[:, 2],
                              "count": count, "listed": listed[movers]})
        frame.index.name = "manipulation"
        return frame

    def summary(self) -> dict:
        """A JSON-able record of the outcome (keys: ``book/json_records.md``)."""
        m = self.manipulations
        return {
            "mode": self.mode,
            "converged": bool(self.converged),
            "n_passes": int(self.passes),
            "n_manipulations": int(m.sum()),
            "max_manipulations_per_uav": int(m.max()) if m.size else 0,
            "n_uavs_manipulated": int(np.count_nonzero(m)),
            "budget": self.budget,
            "budget_exhausted": bool(self.budget_exhausted),
            "n_unremovable_pairs": int(self.unremovable_pairs.shape[0]),
            "unremovable_pairs": self.unremovable_pairs.tolist(),
            "n_remaining_pairs": self.remaining.n_pairs,
            "n_remaining_uavs": self.remaining.n_uavs,
            "n_remaining_events": self.remaining.n_events,
            "n_listed_uavs": len(self.batching_list),
            "batching_list": [int(u) for u in self.batching_list],
            "tracking_array": [int(c) for c in m],
        }


def avoid_collisions(swarm: Swarm | Trajectories, *, mode: str = "modified",
                     limit: int = MANIPULATION_LIMIT, k: int = PADDING_HALF_WIDTH,
                     padding: str | Padding = "triangle", direction: str | Direction = "z",
                     alignment: str = "centred", budget: int = DEFAULT_BUDGET,
                     max_passes: int = 1000, airborne_only: bool = False) -> AvoidanceResult:
    """Run the paper's collision avoidance over a swarm.

    Paper section 3.3.2 (standard avoidance, and the modified one with a
    tracking array, a limit and a batching list); :ref:`methods-icdab-avoidance`.
    Collisions are checked at the samples, the paper's rule.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        Paths before avoidance, metres, with the safety parameters (the
        collision radius ``R``, the safe distance, the threshold, default
        ``2R``): a :class:`~uavstudy.icdab.Swarm`, or trajectories with the
        paper's. Not changed. The padding's peak is ``2R + safe_distance``.
    mode : {'modified', 'standard'}
    limit : int
        Manipulations allowed per UAV in modified mode (>= 1; paper 10).
    k : int
        Half-width of the padding window, samples (>= 1; authors 5).
    padding : str or Padding
        The shape of a manoeuvre: a registered name (``'triangle'``, the
        paper's padding array; ``'smooth'``, the flyable one of
        :mod:`.smooth`) or an instance (:mod:`.strategies`). Its
        :meth:`~.strategies.Padding.prepare` is called once, before the first
        manipulation, with the paths and the limit (None in standard mode).
    direction : str or Direction
        ``'z'`` (the paper: straight up), ``'away'``, another registered name,
        or an instance.
    alignment : {'centred', 'as_coded'}
    budget : int
        Standard mode: stop after this many manipulations in total (>= 1).
    max_passes : int
        Safety cap on sweeps (>= 1).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of every
        check (:func:`.detection.airborne_mask`): the study's sensitivity case
        without the pad collisions, beyond the paper.

    Returns
    -------
    AvoidanceResult

    Examples
    --------
    Two UAVs flying side by side 0.6 m apart, level at 10 m:

    >>> p = np.zeros((2, 21, 3)); p[:, :, 2] = 10.0; p[1, :, 1] = 0.6
    >>> p[:, 0, 2] = p[:, -1, 2] = 0.0  # take-off and landing on the ground, 0.6 m apart
    >>> r = avoid_collisions(p, limit=10, k=5)
    >>> r.converged, r.batching_list, r.manipulations.tolist()
    (True, [1, 0], [10, 10])
    """
    swarm = as_swarm(swarm)
    safety = swarm.safety
    thr = swarm.threshold
    k = positive_int(k, "k")
    mode = choice(mode, "mode", MODES)
    pad, way = get_padding(padding), get_direction(direction)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    limit = positive_int(limit, "limit")
    budget = positive_int(budget, "budget")
    max_passes = positive_int(max_passes, "max_passes")
    n, s, _ = swarm.positions.shape
    if s < 3:
        raise InputError(f"data must have at least 3 samples per UAV, got {s}")
    from .._memory import require_memory

    require_memory(avoidance_memory(n, s), f"avoidance on {n} UAVs x {s} samples")
    clock = swarm.trajectories.times if pad.needs_times else swarm.times
    pos = np.array(swarm.positions, dtype=float, copy=True)
    height = safety.lift_height
    cap = limit if mode == "modified" else None
    air = bool(airborne_only)
    pad = pad.prepare(pos, clock, limit=cap, vertical=way.vertical)

    before = swarm.conflicts("samples", airborne_only=air)
    fixed = pad.fixed_samples(s, height=height, k=k, times=clock, alignment=alignment)
    unremovable = _unremovable_pairs(before, fixed)
    if way.vertical:
        checker: Any = _ZChecker(pos, thr, swarm._zindex(air))
    else:
        checker = _FullChecker(pos, thr, air)

    counts = np.zeros(n, dtype=np.int64)
    listed = np.zeros(n, dtype=bool)
    profiles: dict = {}
    batching_list: list[int] = []
    log: list[tuple[int, int, int]] = []
    converged = exhausted = False
    passes = 0
    while passes < max_passes and not exhausted:
        passes += 1
        changed = False
        for i in checker.suspects(listed):
            stack = [i]
            while stack:
                u = stack[-1]
                if listed[u]:
                    stack.pop()
                    continue
                hit = checker.first_collision(u, listed)
                if hit is None:
                    stack.pop()
                    continue
                v, w = hit
                changed = True
                if cap is None or counts[u] < cap:
                    mover, other = u, v
                elif counts[v] < cap:
                    mover, other = v, u
                    stack.append(v)
                else:
                    for x in (u, v):
                        listed[x] = True
                        batching_list.append(int(x))
                    continue
                _manoeuvre(pos, mover, other, w, pad, way, height, k, clock, alignment, profiles)
                counts[mover] += 1
                log.append((int(mover), int(other), int(w)))
                if cap is None and len(log) >= budget:
                    exhausted = True
                    break
            if exhausted:
                break
        if not changed:
            converged = True
            break

    pos.setflags(write=False)
    after = swarm.with_positions(pos)
    remaining = after.conflicts("samples", airborne_only=air)
    pad_name, pad_config = strategy_record(pad, padding)
    way_name, way_config = strategy_record(way, direction)
    params = {"collision_radius": safety.collision_radius, "safe_distance": safety.safe_distance,
              "threshold": thr, "mode": mode, "limit": limit if mode == "modified" else None,
              "k": k, "padding": pad_name, "padding_config": pad_config, "direction": way_name,
              "direction_config": way_config, "alignment": alignment,
              "budget": budget if mode == "standard" else None, "airborne_only": air}
    return AvoidanceResult(
        positions=after.positions, mode=mode, converged=converged, manipulations=counts,
        batching_list=batching_list, passes=passes,
        budget=budget if mode == "standard" else None, budget_exhausted=exhausted,
        log=np.array(log, dtype=np.int64).reshape(-1, 3), unremovable_pairs=unremovable,
        remaining=remaining, parameters=params, swarm=after)


def avoidance_sweep(swarm: Swarm | Trajectories, safe_distances, **kwargs: Any) -> dict:
    """:func:`avoid_collisions` at every safe distance, sharing what the paths alone fix.

    The conflicts before avoidance and the horizontally close pairs of the
    altitude-only checker depend on the paths and the threshold, not on the
    safe distance, so the swarm finds them once (the paper's Table 9).

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
    safe_distances : sequence of float
        Metres (each > 0); each replaces the swarm's safe distance.
    **kwargs
        Every other keyword of :func:`avoid_collisions`.

    Returns
    -------
    dict
        ``{safe_distance: AvoidanceResult}``, in the order given.

    Examples
    --------
    >>> p = np.zeros((2, 21, 3)); p[:, :, 2] = 10.0; p[1, :, 1] = 0.6
    >>> p[:, 0, 2] = p[:, -1, 2] = 0.0
    >>> runs = avoidance_sweep(p, [0.5, 1.0], limit=10, k=5)
    >>> [r.parameters["safe_distance"] for r in runs.values()]
    [0.5, 1.0]
    """
    values = [positive(v, "each safe distance") for v in np.atleast_1d(
        np.asarray(list(safe_distances), dtype=object))]
    if not values:
        raise InputError("safe_distances must hold at least one safe distance")
    swarm = as_swarm(swarm)
    return {v: avoid_collisions(swarm.with_safety(safe_distance=v), **kwargs) for v in values}


def _unremovable_pairs(report: CollisionReport, fixed: np.ndarray) -> np.ndarray:
    """Pairs colliding at a sample that no padding changes (their collision is permanent)."""
    ev = report.events
    hit = np.isin(ev[:, 2], fixed)
    if not hit.any():
        return np.zeros((0, 2), dtype=np.int64)
    return np.unique(ev[hit, :2], axis=0)


class _FullChecker:
    """Checks one UAV against all others at every sample (any direction of change)."""

    def __init__(self, pos: np.ndarray, thr: float, airborne_only: bool = False) -> None:
        self.pos, self.thr2 = pos, thr * thr
        self.airborne_only = airborne_only

    def suspects(self, listed: np.ndarray) -> Any:
        """UAVs a sweep visits: all, in index order."""
        return range(self.pos.shape[0])

    def first_collision(self, u: int, listed: np.ndarray) -> tuple[int, int] | None:
        d = self.pos - self.pos[u]
        hit = _sq(d[..., 0], d[..., 1], d[..., 2]) < self.thr2
        hit[u] = False
        hit[listed] = False
        if self.airborne_only:
            hit[:, [0, -1]] = False
        rows = np.flatnonzero(hit.any(axis=1))
        if rows.size == 0:
            return None
        v = int(rows[0])
        return v, int(np.argmax(hit[v]))

    def moved(self, u: int, samples: np.ndarray) -> None:
        pass


class _ZChecker:
    """Checks one UAV against the others when only altitudes change.

    Horizontal positions never change in ``z`` mode, so the pairs and samples
    whose horizontal distance is below the threshold are the swarm's
    horizontal candidates, found once (:class:`~uavstudy.icdab.Swarm`); a
    collision can only happen there. The squared distance is still summed as
    ``dx*dx + dy*dy + dz*dz``, so the answer is the same as a full check.
    """

    def __init__(self, pos: np.ndarray, thr: float, index: tuple) -> None:
        self.pos, self.thr2 = pos, thr * thr
        self.dxy, self.v, self.smp, self.lo, self.hi = index
        s = pos.shape[1]
        self.z = pos.reshape(-1)[2::3]  # every altitude, a view: (uav, sample) at uav * s + sample
        u = np.repeat(np.arange(pos.shape[0]), self.hi - self.lo)
        at_u, at_v = u * s + self.smp, self.v * s + self.smp
        self.lo, self.hi = self.lo.tolist(), self.hi.tolist()
        # each UAV's rows, sliced once: (its points, the others', dxy, the others, samples)
        self.rows = [(at_u[lo:hi], at_v[lo:hi], self.dxy[lo:hi], self.v[lo:hi],
                      self.smp[lo:hi]) if hi > lo else None
                     for lo, hi in zip(self.lo, self.hi)]

    def suspects(self, listed: np.ndarray) -> Any:
        """UAVs a sweep visits: those with a horizontally close neighbour, in index order."""
        return [u for u, (lo, hi) in enumerate(zip(self.lo, self.hi)) if hi > lo]

    def first_collision(self, u: int, listed: np.ndarray) -> tuple[int, int] | None:
        rows = self.rows[u]
        if rows is None:
            return None
        at_u, at_v, dxy, v, smp = rows
        z = self.z
        dz = z[at_u] - z[at_v]
        hit = dxy + dz * dz < self.thr2
        hit[listed[v]] = False
        first = int(hit.argmax())
        if not hit[first]:
            return None
        return int(v[first]), int(smp[first])

    def moved(self, u: int, samples: np.ndarray) -> None:
        pass
