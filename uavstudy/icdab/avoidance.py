"""Collision avoidance with a padding array, a tracking array and a batching list.

Paper section 3.3.2; SPEC section 3. For a colliding pair (UAV1, UAV2) at
sample ``w``, UAV1's path is lifted over samples ``w - k .. w + k`` by the
*padding array*, a triangle that rises linearly from 0 to ``2R + safe
distance`` and falls back to 0 (``2k + 1`` values). The *tracking array*
counts every UAV's manipulations. After each change the changed UAV is
checked again against all others, and the whole swarm is swept again until a
pass changes nothing.

* ``standard`` avoidance has no limit. It cannot end while a pair collides at
  a sample that no padding moves (the fixed take-off and landing samples):
  the run stops at a stated manipulation budget and reports it.
* ``modified`` avoidance allows at most ``limit`` manipulations per UAV (paper:
  10). When UAV1 is at the limit UAV2 is changed instead; when both are, both
  go to the *batching list* (two entries) and take no further part.

The rules where the paper is silent (SPEC section 3):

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
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import InputError, choice, finite_array, positive, positive_int
from .detection import CollisionReport, _sq, detect_collisions, distance_threshold

__all__ = [
    "ALIGNMENTS",
    "DIRECTIONS",
    "MODES",
    "AvoidanceResult",
    "apply_padding",
    "avoid_collisions",
    "padding_array",
    "padding_window",
    "path_lengths",
]

MODES = ("modified", "standard")
DIRECTIONS = ("z", "away")
ALIGNMENTS = ("centred", "as_coded")
DEFAULT_BUDGET = 20_000


def padding_array(collision_radius: float = 0.5, safe_distance: float = 0.5, k: int = 5) -> np.ndarray:
    """The padding array: 0 up to ``2R + safe_distance`` and back, ``2k + 1`` values.

    Paper section 3.3.2 ("incrementing uniformly from 0 to 2R + safe distance
    and then uniformly decrementing back to 0"); the authors' code builds it
    with ``linspace(0, 1.5, 6)`` and its mirror.

    Parameters
    ----------
    collision_radius : float
        ``R``, metres (> 0).
    safe_distance : float
        Extra distance between the collision spheres, metres (> 0).
    k : int
        Half-width of the window, samples (>= 1).

    Returns
    -------
    numpy.ndarray, shape (2k + 1,)

    Examples
    --------
    >>> padding_array(0.5, 0.5, 5).round(2).tolist()
    [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.2, 0.9, 0.6, 0.3, 0.0]
    """
    radius = positive(collision_radius, "collision_radius")
    safe = positive(safe_distance, "safe_distance")
    k = positive_int(k, "k")
    rise = np.linspace(0.0, 2.0 * radius + safe, k + 1)
    return np.concatenate([rise, rise[-2::-1]])


def padding_window(sample: int, n_samples: int, k: int, alignment: str = "centred"):
    """Samples a padding at ``sample`` changes, and which padding values they get.

    Parameters
    ----------
    sample : int
        Collision sample ``w``.
    n_samples : int
        Samples of the trajectory.
    k : int
        Half-width of the window.
    alignment : {'centred', 'as_coded'}
        See the module notes.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Sample indices and the matching indices into the padding array.

    Examples
    --------
    >>> s, v = padding_window(0, 201, 5)
    >>> s.tolist(), v.tolist()
    ([1, 2, 3, 4, 5], [6, 7, 8, 9, 10])
    >>> s, v = padding_window(2, 201, 5, "as_coded")
    >>> s.tolist()[:3], v.tolist()[:3]
    ([0, 1, 2], [0, 1, 2])
    """
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    if alignment == "centred":
        lo, hi = max(sample - k, 1), min(sample + k, n_samples - 2)
        samples = np.arange(lo, hi + 1)
        return samples, samples - sample + k
    lo, hi = max(sample - k, 0), min(sample + k, n_samples - 1)
    samples = np.arange(lo, hi + 1)
    return samples, np.arange(samples.size)


def apply_padding(positions: np.ndarray, uav: int, other: int, sample: int, padding: np.ndarray,
                  k: int, alignment: str = "centred", direction: str = "z") -> np.ndarray:
    """Add the padding array to one UAV's path in place; return the samples changed.

    Parameters
    ----------
    positions : numpy.ndarray, shape (n_uavs, n_samples, 3)
        Changed in place.
    uav, other : int
        The UAV that moves (UAV1) and the one it avoids (UAV2).
    sample : int
        Collision sample.
    padding : numpy.ndarray, shape (2k + 1,)
    k : int
    alignment : {'centred', 'as_coded'}
    direction : {'z', 'away'}

    Returns
    -------
    numpy.ndarray
        Sample indices that were changed.
    """
    samples, idx = padding_window(sample, positions.shape[1], k, alignment)
    values = padding[idx]
    if direction == "z":
        positions[uav, samples, 2] += values
    else:
        away = positions[uav, sample] - positions[other, sample]
        norm = float(np.sqrt(_sq(away[0], away[1], away[2])))
        unit = away / norm if norm > 0.0 else np.array([0.0, 0.0, 1.0])
        positions[uav, samples] += values[:, None] * unit[None, :]
    return samples


def path_lengths(positions) -> np.ndarray:
    """Length of every UAV's polyline path, metres, shape (n_uavs,)."""
    pos = np.asarray(positions, dtype=float)
    return np.sqrt((np.diff(pos, axis=1) ** 2).sum(axis=-1)).sum(axis=1)


@dataclass(frozen=True, eq=False)
class AvoidanceResult:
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
        Detection over all UAVs (listed ones included) after avoidance.
    parameters : dict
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

    @property
    def total_manipulations(self) -> int:
        """Sum of the tracking array."""
        return int(self.manipulations.sum())

    @property
    def remaining_pairs(self) -> int:
        """Colliding pairs after avoidance, over all UAVs."""
        return self.remaining.n_pairs

    def summary(self) -> dict:
        """A JSON-able record of the outcome."""
        m = self.manipulations
        return {
            "mode": self.mode,
            "converged": bool(self.converged),
            "passes": int(self.passes),
            "manipulations": int(m.sum()),
            "max_manipulations": int(m.max()) if m.size else 0,
            "uavs_manipulated": int(np.count_nonzero(m)),
            "budget": self.budget,
            "budget_exhausted": bool(self.budget_exhausted),
            "unremovable_pairs": int(self.unremovable_pairs.shape[0]),
            "remaining_pairs": self.remaining.n_pairs,
            "remaining_uavs": self.remaining.n_uavs,
            "remaining_events": self.remaining.n_events,
            "batching_list": [int(u) for u in self.batching_list],
            "tracking_array": [int(c) for c in m],
        }


def avoid_collisions(positions, collision_radius: float = 0.5, safe_distance: float = 0.5, *,
                     mode: str = "modified", limit: int = 10, k: int = 5, direction: str = "z",
                     alignment: str = "centred", threshold: float | None = None,
                     budget: int = DEFAULT_BUDGET, max_passes: int = 1000) -> AvoidanceResult:
    """Run the paper's collision avoidance over a swarm.

    Paper section 3.3.2 (standard avoidance, and the modified one with a
    tracking array, a limit and a batching list); SPEC section 3.

    Parameters
    ----------
    positions : array_like, shape (n_uavs, n_samples, 3), or TrajectorySet
        Paths before avoidance, metres. Not changed.
    collision_radius : float
        ``R``, metres (> 0; paper 0.5).
    safe_distance : float
        Extra distance of the padding peak ``2R + safe_distance``, metres (> 0).
    mode : {'modified', 'standard'}
    limit : int
        Manipulations allowed per UAV in modified mode (>= 1; paper 10).
    k : int
        Half-width of the padding window, samples (>= 1; authors 5).
    direction : {'z', 'away'}
    alignment : {'centred', 'as_coded'}
    threshold : float, optional
        Distance threshold, metres; default ``2R``.
    budget : int
        Standard mode: stop after this many manipulations in total (>= 1).
    max_passes : int
        Safety cap on sweeps (>= 1).

    Returns
    -------
    AvoidanceResult

    Examples
    --------
    Two UAVs flying side by side 0.6 m apart, level at 10 m:

    >>> p = np.zeros((2, 21, 3)); p[:, :, 2] = 10.0; p[1, :, 1] = 0.6
    >>> p[:, 0, 2] = p[:, -1, 2] = 0.0  # take-off and landing on the ground, 0.6 m apart
    >>> r = avoid_collisions(p, 0.5, 0.5, limit=10, k=5)
    >>> r.converged, r.batching_list, r.manipulations.tolist()
    (True, [1, 0], [10, 10])
    """
    if hasattr(positions, "positions"):
        positions = positions.positions
    pos = np.array(finite_array(positions, "positions", shape=(None, None, 3)), dtype=float, copy=True)
    n, s, _ = pos.shape
    thr = distance_threshold(collision_radius, threshold)
    pad = padding_array(collision_radius, safe_distance, k)
    k = int(k)
    mode = choice(mode, "mode", MODES)
    direction = choice(direction, "direction", DIRECTIONS)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    limit = positive_int(limit, "limit")
    budget = positive_int(budget, "budget")
    max_passes = positive_int(max_passes, "max_passes")
    if s < 3:
        raise InputError(f"positions must have at least 3 samples per UAV, got {s}")
    cap = limit if mode == "modified" else None

    before = detect_collisions(pos, collision_radius, threshold=thr)
    unremovable = _unremovable_pairs(before, s, alignment)
    checker = _ZChecker(pos, thr) if direction == "z" else _FullChecker(pos, thr)

    counts = np.zeros(n, dtype=np.int64)
    listed = np.zeros(n, dtype=bool)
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
                changed_samples = apply_padding(pos, mover, other, w, pad, k, alignment, direction)
                checker.moved(mover, changed_samples)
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

    remaining = detect_collisions(pos, collision_radius, threshold=thr)
    params = {"collision_radius": float(collision_radius), "safe_distance": float(safe_distance),
              "threshold": thr, "mode": mode, "limit": limit if mode == "modified" else None,
              "k": k, "direction": direction, "alignment": alignment,
              "budget": budget if mode == "standard" else None}
    pos.setflags(write=False)
    return AvoidanceResult(
        positions=pos, mode=mode, converged=converged, manipulations=counts,
        batching_list=batching_list, passes=passes,
        budget=budget if mode == "standard" else None, budget_exhausted=exhausted,
        log=np.array(log, dtype=np.int64).reshape(-1, 3), unremovable_pairs=unremovable,
        remaining=remaining, parameters=params)


def _unremovable_pairs(report: CollisionReport, n_samples: int, alignment: str) -> np.ndarray:
    """Pairs colliding at a sample that no padding changes (their collision is permanent)."""
    fixed = [0, n_samples - 1] if alignment == "centred" else [0]
    ev = report.events
    hit = np.isin(ev[:, 2], fixed)
    if not hit.any():
        return np.zeros((0, 2), dtype=np.int64)
    return np.unique(ev[hit, :2], axis=0)


class _FullChecker:
    """Checks one UAV against all others at every sample (any direction of change)."""

    def __init__(self, pos: np.ndarray, thr: float):
        self.pos, self.thr2 = pos, thr * thr

    def suspects(self, listed):
        """UAVs a sweep visits: all, in index order."""
        return range(self.pos.shape[0])

    def first_collision(self, u: int, listed: np.ndarray):
        d = self.pos - self.pos[u]
        hit = _sq(d[..., 0], d[..., 1], d[..., 2]) < self.thr2
        hit[u] = False
        hit[listed] = False
        rows = np.flatnonzero(hit.any(axis=1))
        if rows.size == 0:
            return None
        v = int(rows[0])
        return v, int(np.argmax(hit[v]))

    def moved(self, u, samples):
        pass


class _ZChecker:
    """Checks one UAV against the others when only altitudes change.

    Horizontal positions never change in ``z`` mode, so the pairs and samples
    whose horizontal distance is below the threshold are found once; a
    collision can only happen there. The squared distance is still summed as
    ``dx*dx + dy*dy + dz*dz``, so the answer is the same as a full check.
    """

    def __init__(self, pos: np.ndarray, thr: float):
        self.pos, self.thr2 = pos, thr * thr
        n = pos.shape[0]
        flat = pos.copy()
        flat[:, :, 2] = 0.0
        ev = detect_collisions(flat, 0.5 * thr, threshold=thr).events  # horizontally close (i, j, s)
        i, j, smp = ev[:, 0], ev[:, 1], ev[:, 2]
        u = np.concatenate([i, j])
        v = np.concatenate([j, i])
        smp = np.concatenate([smp, smp])
        order = np.lexsort((smp, v, u))
        u, v, smp = u[order], v[order], smp[order]
        dx = pos[u, smp, 0] - pos[v, smp, 0]
        dy = pos[u, smp, 1] - pos[v, smp, 1]
        self.dxy = dx * dx + dy * dy
        self.v, self.smp = v, smp
        bounds = np.searchsorted(u, np.arange(n + 1))
        self.lo, self.hi = bounds[:-1], bounds[1:]

    def suspects(self, listed):
        """UAVs a sweep visits: those with a horizontally close neighbour, in index order."""
        return np.flatnonzero(self.hi > self.lo).tolist()

    def first_collision(self, u: int, listed: np.ndarray):
        lo, hi = self.lo[u], self.hi[u]
        if lo == hi:
            return None
        v, smp = self.v[lo:hi], self.smp[lo:hi]
        dz = self.pos[u, smp, 2] - self.pos[v, smp, 2]
        hit = (self.dxy[lo:hi] + dz * dz < self.thr2) & ~listed[v]
        first = int(np.argmax(hit))
        if not hit[first]:
            return None
        return int(v[first]), int(smp[first])

    def moved(self, u, samples):
        pass
