"""The forbidden relative launch shifts of every pair of UAVs, as exact intervals.

Beyond the paper. Two UAVs ``i`` and ``j`` launched at ``L_i`` and ``L_j``
fly their planned paths shifted by their launch times, each in the air from
its launch to its landing. Their *relative shift* is ``s = L_j - L_i``; they
conflict at ``s`` when, so shifted and both in the air, they come closer than
the threshold ``D = 2R + margin`` at some instant (straight flight between
samples). The set of such shifts is a union of open intervals, computed
exactly: every pair of segments that can come closer than ``D`` in space
(found through the block hierarchy of :mod:`._tree`) forbids one interval of
shifts, in closed form (:func:`._kernel.forbidden_interval`), and the
intervals of a pair are merged into their union.

Ground rules (:mod:`.ground`): under ``"absent"`` (the default) only the
pairs' flights count. Under ``"present"`` or ``"occupied"`` a waiting or
landed UAV is also an obstacle, and every column a flight passes forbids a
half-line of its pair's shifts (:func:`.ground.ground_intervals`), merged
with the pair's intervals in the air; those intervals have an infinite end.

Launch tolerance: if every UAV may launch up to ``T`` seconds early or late,
a shift may move by up to ``2T`` either way, so each interval is widened by
``2T`` on both sides. A shift outside the widened intervals stays outside
the exact ones under any launch errors within ``T`` (if ``s`` is at least
``2T`` from every forbidden shift, so is no ``s + e`` with ``|e| <= 2T``
forbidden).

The planners' grid (:meth:`ForbiddenShifts.on_grid`): the planners avoid the
intervals rounded outward to multiples of :data:`PLAN_GRID_S` (``2**-20`` s,
about a microsecond), past any end within :data:`GRID_GUARD_S` of a grid
value. Every launch time they compute is then a sum and difference of grid
values, which floating point holds exactly, so each decision (which time is
earlier, which schedule is shorter) is the same on every machine: the last
digits in which two processors differ (about 1e-12 s here) never move an end
across the grid. Rounding outward only forbids more, so a schedule safe on
the grid is safe against the exact intervals.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice, real
from ._tree import PathTree
from .ground import GroundRule, ground_intervals, ground_rule

__all__ = ["ForbiddenShifts", "forbidden_shifts", "PLAN_GRID_S", "GRID_GUARD_S"]

#: The planners' time grid, seconds (a power of two: sums of grid values are exact).
PLAN_GRID_S = 2.0 ** -20
#: An interval end this close to a grid value is rounded outward past it, seconds.
GRID_GUARD_S = 1e-9

#: Intervals kept in memory before they are merged (bounds memory on large swarms).
_COMPACT_AT = 2_000_000
#: The implementations of :func:`forbidden_shifts`.
METHODS = ("compiled", "array")
#: Candidate block pairs refined at once (``'array'``).
_REFINE_AT = 100_000


@dataclass(frozen=True, eq=False)
class ForbiddenShifts:
    """The open intervals of forbidden shifts ``s = L_j - L_i`` of every pair ``i < j``.

    Attributes
    ----------
    n_uavs : int
    pair_i, pair_j : numpy.ndarray of int, shape (k,)
        The pair of each interval (``pair_i < pair_j``), sorted by pair, then
        by the interval's start.
    lo, hi : numpy.ndarray, shape (k,)
        The interval ``(lo, hi)``, seconds; the intervals of a pair are
        disjoint.
    threshold : float
        The distance the pairs must keep, metres.
    launch_tolerance : float
        Seconds by which every launch may err: each exact interval has been
        widened by twice this on both sides.
    ground : GroundRule
        The ground rule the intervals hold under (:mod:`.ground`).
    """

    n_uavs: int
    pair_i: np.ndarray
    pair_j: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    threshold: float
    launch_tolerance: float = 0.0
    ground: GroundRule = GroundRule()

    @property
    def n_intervals(self) -> int:
        """Number of intervals."""
        return int(self.lo.size)

    @property
    def pairs(self) -> np.ndarray:
        """The pairs with at least one forbidden shift, shape (p, 2), sorted."""
        key = np.unique(self.pair_i * self.n_uavs + self.pair_j)
        return np.column_stack([key // self.n_uavs, key % self.n_uavs])

    def widened(self, launch_tolerance: float) -> "ForbiddenShifts":
        """The same shifts made safe under launch errors of up to ``launch_tolerance`` s."""
        tol = real(launch_tolerance, "launch_tolerance", minimum=0.0)
        extra = 2.0 * max(tol - self.launch_tolerance, 0.0)
        if tol < self.launch_tolerance:
            raise InputError(f"these shifts are already widened for {self.launch_tolerance:g} s; "
                             f"compute them again for a smaller tolerance ({tol:g} s)")
        if extra == 0.0:
            return self
        i, j, lo, hi = _merge(self.pair_i, self.pair_j, self.lo - extra, self.hi + extra,
                              self.n_uavs)
        return ForbiddenShifts(self.n_uavs, i, j, lo, hi, self.threshold, tol, self.ground)

    def on_grid(self) -> "ForbiddenShifts":
        """The intervals rounded outward to the planners' grid (module notes).

        Each ``lo`` moves down to the grid value below ``lo - GRID_GUARD_S``,
        each ``hi`` up to the one above ``hi + GRID_GUARD_S``; intervals that
        come to overlap are merged.

        Examples
        --------
        >>> f = ForbiddenShifts(2, np.array([0]), np.array([1]), np.array([-1.0]),
        ...                     np.array([0.3]), 1.0)
        >>> g = f.on_grid()
        >>> float(g.lo[0] * 2**20), float(g.hi[0] * 2**20), bool(g.hi[0] > 0.3)
        (-1048577.0, 314573.0, True)
        """
        scale = 1.0 / PLAN_GRID_S
        lo = np.floor((self.lo - GRID_GUARD_S) * scale) / scale
        hi = np.ceil((self.hi + GRID_GUARD_S) * scale) / scale
        i, j, lo, hi = _merge(self.pair_i, self.pair_j, lo, hi, self.n_uavs)
        return ForbiddenShifts(self.n_uavs, i, j, lo, hi, self.threshold,
                               self.launch_tolerance, self.ground)

    def by_uav(self):
        """The intervals seen from each UAV: ``L_u - L_v`` must avoid ``(lo, hi)``.

        Returns
        -------
        (indptr, other, lo, hi)
            Compressed rows: the entries of UAV ``u`` are
            ``indptr[u]:indptr[u + 1]``, each naming the other UAV ``v``.
        """
        u = np.concatenate([self.pair_j, self.pair_i])
        v = np.concatenate([self.pair_i, self.pair_j])
        lo = np.concatenate([self.lo, -self.hi])
        hi = np.concatenate([self.hi, -self.lo])
        order = np.argsort(u, kind="stable")
        indptr = np.zeros(self.n_uavs + 1, dtype=np.int64)
        np.cumsum(np.bincount(u, minlength=self.n_uavs), out=indptr[1:])
        return indptr, v[order], lo[order], hi[order]

    def violations(self, launch_s, slack: float = 0.0) -> np.ndarray:
        """Pairs ``(i, j)`` whose shift ``L_j - L_i`` lies in one of their intervals.

        ``slack`` (seconds) shrinks every interval first: a launch placed at
        an interval's end differs from it by a rounding error only.
        """
        launch = np.asarray(launch_s, dtype=float)
        s = launch[self.pair_j] - launch[self.pair_i]
        bad = (s > self.lo + slack) & (s < self.hi - slack)
        key = np.unique(self.pair_i[bad] * self.n_uavs + self.pair_j[bad])
        return np.column_stack([key // self.n_uavs, key % self.n_uavs])

    def blocked_pairs(self) -> np.ndarray:
        """Pairs with no safe shift at all: one interval covers every shift, shape (p, 2).

        Only a ground rule's intervals without end can do that (:mod:`.ground`):
        such a pair makes every schedule of these paths unsafe. (The intervals
        of a pair are merged, so two that overlap are one; ends that only touch
        leave one shift, which the planners' widened intervals cover: ask the
        planners' shifts, :meth:`on_grid`, for those.)

        Examples
        --------
        >>> f = ForbiddenShifts(3, np.array([0, 1]), np.array([1, 2]),
        ...                     np.array([-np.inf, 1.0]), np.array([np.inf, np.inf]), 1.0)
        >>> f.blocked_pairs().tolist()
        [[0, 1]]
        """
        whole = np.isneginf(self.lo) & np.isposinf(self.hi)
        key = np.unique(self.pair_i[whole] * self.n_uavs + self.pair_j[whole])
        return np.column_stack([key // self.n_uavs, key % self.n_uavs]).astype(np.int64)

    def conflicts_near_zero(self, width: float = 0.0) -> np.ndarray:
        """Pairs that conflict at some shift within ``width`` of 0 (at 0 when ``width = 0``)."""
        bad = (self.lo < width) & (self.hi > -width)
        key = np.unique(self.pair_i[bad] * self.n_uavs + self.pair_j[bad])
        return np.column_stack([key // self.n_uavs, key % self.n_uavs])


def forbidden_shifts(positions, times, flight_s, threshold: float, *,
                     launch_tolerance: float = 0.0, uavs=None,
                     method: str = "compiled", ground="absent",
                     occupied_height: float | None = None) -> ForbiddenShifts:
    """Every pair's forbidden relative launch shifts, exactly (see the module notes).

    Parameters
    ----------
    positions : numpy.ndarray, shape (n, m, 3)
        Planned paths on the shared flight clock, metres.
    times : numpy.ndarray, shape (m,)
        The flight clock, seconds from launch.
    flight_s : numpy.ndarray, shape (n,)
        Each UAV's flight duration, seconds.
    threshold : float
        Distance to keep, metres (``2R + margin``).
    launch_tolerance : float
        Seconds every launch may err by (the intervals are widened by twice it).
    uavs : sequence of int, optional
        Only the pairs among these UAVs (their indices stay those of the swarm).
    method : {'compiled', 'array'}
        ``'compiled'`` (``PathTree.intervals`` of the private module
        ``_tree``, compiled by numba) or ``'array'``, the numpy reference of
        the same rules (``PathTree.candidate_pairs`` and
        ``PathTree.forbidden``); the two give the same bits.
    ground : {'absent', 'present', 'occupied'} or GroundRule
        The ground rule (:mod:`.ground`); ``occupied_height`` the height of
        a grounded UAV's column under ``'occupied'`` (default 1 m).

    Returns
    -------
    ForbiddenShifts

    Examples
    --------
    Two UAVs on one pad, each climbing 1 m/s for 4 s: the second may launch
    once the first is 1 m up, 1 s later (or 1 s before it).

    >>> p = np.zeros((2, 5, 3)); p[:, :, 2] = np.arange(5.0)
    >>> f = forbidden_shifts(p, np.arange(5.0), np.array([4.0, 4.0]), 1.0)
    >>> f.lo.tolist(), f.hi.tolist()
    ([-1.0], [1.0])
    """
    pos = np.asarray(positions, dtype=float)
    t = np.asarray(times, dtype=float)
    flight = np.asarray(flight_s, dtype=float)
    n = pos.shape[0]
    thr = real(threshold, "threshold", minimum=0.0, strict_minimum=True)
    tol = real(launch_tolerance, "launch_tolerance", minimum=0.0)
    rule = ground_rule(ground, occupied_height)
    if uavs is not None:
        sub = np.unique(np.asarray(uavs, dtype=np.int64))
        if sub.size and (sub[0] < 0 or sub[-1] >= n):
            raise InputError(f"uavs must be UAV indices in [0, {n - 1}]")
        pos, flight = pos[sub], flight[sub]
    tree = PathTree(pos, t, flight)
    parts = [[], [], [], []]
    held, limit = 0, _COMPACT_AT
    for i, j, lo, hi in _raw_intervals(tree, thr, choice(method, "method", METHODS)):
        # each part merged on its own first: the union of the unions is the same union
        for store, arr in zip(parts, _merge(i, j, lo - 2 * tol, hi + 2 * tol, tree.n)):
            store.append(arr)
        held += i.size
        if held > limit:
            parts = [[x] for x in _merge(*(np.concatenate(p) for p in parts), tree.n)]
            held = parts[0][0].size
            limit = max(limit, 2 * held)  # so that the merges cost no more than the parts
    if rule.grounded_count:  # the columns of waiting and landed UAVs
        i, j, lo, hi = ground_intervals(pos, t, flight, thr, rule)
        for store, arr in zip(parts, _merge(i, j, lo - 2 * tol, hi + 2 * tol, tree.n)):
            store.append(arr)
    if uavs is not None and parts[0]:  # back to the swarm's indices
        parts[0] = [sub[np.concatenate(parts[0])]]
        parts[1] = [sub[np.concatenate(parts[1])]]
    if not parts[0]:
        empty = np.zeros(0, dtype=np.int64)
        return ForbiddenShifts(n, empty, empty, np.zeros(0), np.zeros(0), thr, tol, rule)
    i, j, lo, hi = _merge(*(np.concatenate(p) for p in parts), n)
    return ForbiddenShifts(n, i, j, lo, hi, thr, tol, rule)


def _raw_intervals(tree: PathTree, thr: float, method: str):
    """The intervals of every pair, in parts, by either implementation (they may overlap)."""
    if method == "compiled":
        yield from tree.intervals(thr)
        return
    for first, second in tree.candidate_pairs(thr):
        for k in range(0, first[0].size, _REFINE_AT):  # bounded blocks of candidate pairs
            block = slice(k, k + _REFINE_AT)
            yield tree.forbidden(tuple(x[block] for x in first),
                                 tuple(x[block] for x in second), thr)


def _merge(i, j, lo, hi, n: int):
    """The union of each pair's open intervals, as disjoint intervals sorted by pair and start."""
    from ._shift_kernel import union_by_pair

    key, lo, hi = union_by_pair(np.asarray(i, dtype=np.int64) * n + j,
                                np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
    return key // n, key % n, lo, hi
