"""Launch times from forbidden shifts: greedy earliest safe times and squeaky-wheel reordering.

Beyond the paper. Prioritised planning (Erdmann and Lozano-Perez 1987; Silver
2005) in one dimension: the UAVs are placed one at a time, each at the
earliest launch time at which its shift to every UAV already placed is
allowed (:func:`earliest_launch`); the UAVs placed later wait for the ones
placed before. The order matters, so a local search improves it:
squeaky-wheel optimisation (Joslin and Clements 1999) -- the UAVs that
launch last are the "squeaky wheels", and each round moves them ahead in the
order by a random number of places (seeded) and places everyone again; the
best schedule found within the budget of rounds is kept. Each round ends with
a compaction pass, which moves each UAV, latest first, to its earliest time
against all the others; it never delays anyone. Then ejection moves
(:func:`eject_latest`) on each round's schedule: a UAV launching last moves
to an earlier time at which one or two other UAVs are in its way, and they
move to their earliest safe times; a move is kept when the take-off gets
shorter (or as long, with fewer UAVs launching last). The best schedule after
ejection over all rounds is kept.

The first order (:func:`wait_order`): the UAVs whose neighbours force the
longest waits go first -- the sum, over the UAVs it conflicts with at equal
launch, of the shorter of the two waits that separate them. Those are the
UAVs of the dense pad clusters that the lower bound says the take-off hangs
on; placing them first packs each cluster from the start, and the UAVs with
few conflicts fill the gaps. The planner (:func:`.planners.plan_launch_offsets`)
puts the densest clusters' UAVs before them, in the order of their exact
optimal schedules.

Under a ground rule where waiting and landed UAVs count (:mod:`.ground`) some
intervals have no end: a UAV whose pad another passes must launch before
that one gets there, and one whose destination another passes must land
after it. Each such interval says which of the two to place first (then the
other gets a lower bound, which the greedy rule handles):
:func:`precedence_order` sorts an order topologically by them, keeping it
where it can, and the squeaky wheel's every round is sorted so; a round in
which some UAV still has no safe time is skipped. Without such intervals
the order is left as it is.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError, as_rng, positive_int
from ._placement import compact, greedy, place
from .shifts import ForbiddenShifts

__all__ = [
    "batch_launches",
    "earliest_launch",
    "eject_latest",
    "greedy_launches",
    "precedence_order",
    "squeaky_wheel",
    "wait_order",
]


class _Rows:
    """Each UAV's forbidden intervals in compressed rows, for placement one UAV at a time."""

    def __init__(self, shifts: ForbiddenShifts):
        self.indptr, self.v, self.lo, self.hi = shifts.by_uav()
        self.n = shifts.n_uavs

    @property
    def csr(self) -> tuple:
        """``(indptr, other, lo, hi)``, the arguments of the compiled loops."""
        return self.indptr, self.v, self.lo, self.hi

    def of(self, u: int):
        """UAV ``u``'s other UAVs and intervals."""
        sl = slice(self.indptr[u], self.indptr[u + 1])
        return self.v[sl], self.lo[sl], self.hi[sl]


def earliest_launch(starts: np.ndarray, ends: np.ndarray, t_min: float = 0.0) -> float:
    """The earliest time ``t >= t_min`` inside none of the open intervals ``(starts, ends)``.

    Examples
    --------
    >>> earliest_launch(np.array([-1.0, 2.0, 3.0]), np.array([2.0, 4.0, 5.0]))
    2.0
    >>> earliest_launch(np.array([-1.0, 1.5]), np.array([2.0, 4.0]))
    4.0
    """
    return _earliest(starts, ends, ends > t_min, t_min)


def _earliest(starts: np.ndarray, ends: np.ndarray, keep: np.ndarray, t_min: float) -> float:
    """:func:`earliest_launch` over the intervals ``keep`` (which must hold every end > t_min).

    The answer is the end of the connected union of intervals around ``t_min``
    (one of the ``ends``, exactly), whatever the order of equal starts.
    """
    s = starts[keep]
    if not s.size or s.min() >= t_min:
        return float(t_min)
    order = s.argsort(kind="stable")
    run = np.maximum.accumulate(ends[keep][order])
    gap = (s[order][1:] >= run[:-1]).nonzero()[0]  # the first block ends where the next starts
    return float(run[gap[0]] if gap.size else run[-1])


def _place(rows: _Rows, u: int, launch: np.ndarray, placed: np.ndarray, cap: float) -> float:
    t = place(*rows.csr, u, launch, placed, 0.0)
    if t > cap:
        _over_cap(rows, u, placed, cap, t)
    return t


def _over_cap(rows: _Rows, u: int, placed: np.ndarray, cap: float, t: float):
    before = int(placed[rows.of(u)[0]].sum())
    if not np.isfinite(t):
        raise InputError(f"UAV {u} has no safe launch time against the {before} UAVs placed "
                         f"before it (under its ground rule, one must launch before and "
                         f"another after it)")
    raise InputError(f"UAV {u} cannot launch by the {cap:g} s cap on the take-off: every "
                     f"earlier time conflicts with one of the {before} UAVs placed before it "
                     f"(its earliest safe launch is {t:.1f} s)")


def greedy_launches(shifts: ForbiddenShifts | _Rows, order, cap: float = np.inf) -> np.ndarray:
    """Place the UAVs in ``order``, each at its earliest safe time against those before it.

    Parameters
    ----------
    shifts : ForbiddenShifts
    order : sequence of int
        Every UAV once.
    cap : float
        Largest launch time allowed, seconds; a UAV that cannot launch by it
        is refused with one line naming it.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Launch times, the first 0. A UAV with no safe time from the first
        launch on goes to its latest safe time before it (an interval without
        end, ``uavstudy.takeoff._placement``).
    """
    rows = shifts if isinstance(shifts, _Rows) else _Rows(shifts)
    order = np.asarray(order, dtype=np.int64)
    if order.size != rows.n or np.unique(order).size != rows.n:
        raise InputError(f"order must name each of the {rows.n} UAVs once")
    launch, over = greedy(*rows.csr, order, float(cap))
    if over >= 0:
        placed = np.zeros(rows.n, dtype=bool)
        placed[order[:int(np.flatnonzero(order == over)[0])]] = True
        _over_cap(rows, int(over), placed, cap, float(launch[over]))
    return launch


def _compact(rows: _Rows, launch: np.ndarray) -> np.ndarray:
    """Move each UAV, latest first, to its earliest time against all others (never later)."""
    return compact(*rows.csr, launch, np.argsort(-launch, kind="stable"))


def _precedence_edges(shifts: ForbiddenShifts):
    """``(first, second)``: pairs whose interval without end says which to place first."""
    upper = np.isinf(shifts.hi) & np.isfinite(shifts.lo)  # L_j <= L_i + lo: place j first
    lower = np.isinf(shifts.lo) & np.isfinite(shifts.hi)  # L_j >= L_i + hi: place i first
    first = np.concatenate([shifts.pair_j[upper], shifts.pair_i[lower]])
    second = np.concatenate([shifts.pair_i[upper], shifts.pair_j[lower]])
    return first, second


def precedence_order(shifts: ForbiddenShifts, order) -> np.ndarray:
    """``order`` sorted topologically by the intervals without end (module notes).

    Kahn's algorithm, always taking the UAV ready soonest in ``order``; on a
    cycle, the first remaining UAV of ``order`` goes next. Without such
    intervals, ``order`` itself.

    Examples
    --------
    UAV 1 must launch before UAV 0 passes its pad (``L_1 - L_0 <= 4``):

    >>> f = ForbiddenShifts(3, np.array([0]), np.array([1]), np.array([4.0]),
    ...                     np.array([np.inf]), 1.0)
    >>> precedence_order(f, [0, 2, 1]).tolist()
    [2, 1, 0]
    """
    import heapq

    order = np.asarray(order, dtype=np.int64)
    first, second = _precedence_edges(shifts)
    if first.size == 0:
        return order
    n = shifts.n_uavs
    rank = np.empty(n, dtype=np.int64)
    rank[order] = np.arange(order.size)
    key = np.unique(first * n + second)
    first, second = key // n, key % n
    indeg = np.bincount(second, minlength=n)
    succ = [[] for _ in range(n)]
    for a, b in zip(first.tolist(), second.tolist()):
        succ[a].append(b)
    ready = [(int(rank[u]), int(u)) for u in range(n) if indeg[u] == 0]
    heapq.heapify(ready)
    done = np.zeros(n, dtype=bool)
    out = []
    pending = iter(order.tolist())
    while len(out) < n:
        if ready:
            _, u = heapq.heappop(ready)
            if done[u]:
                continue
        else:  # a cycle: the first UAV of the order not yet placed
            u = next(v for v in pending if not done[v])
        done[u] = True
        out.append(u)
        for v in succ[u]:
            indeg[v] -= 1
            if indeg[v] == 0 and not done[v]:
                heapq.heappush(ready, (int(rank[v]), v))
    return np.array(out, dtype=np.int64)


def wait_order(shifts: ForbiddenShifts) -> np.ndarray:
    """UAVs by the waits their neighbours force, longest first (ties: by index).

    A UAV's weight is the sum, over the UAVs it conflicts with at equal
    launch, of the shorter wait that separates the two
    (``min(hi, -lo)`` of the interval around shift 0).
    """
    at_zero = (shifts.lo < 0.0) & (shifts.hi > 0.0)
    wait = np.minimum(shifts.hi[at_zero], -shifts.lo[at_zero])
    weight = np.bincount(shifts.pair_i[at_zero], wait, minlength=shifts.n_uavs)
    weight += np.bincount(shifts.pair_j[at_zero], wait, minlength=shifts.n_uavs)
    return np.lexsort((np.arange(shifts.n_uavs), -weight))


def squeaky_wheel(shifts: ForbiddenShifts, order=None, *, budget: int = 60, seed=0,
                  late_share: float = 0.1, eject_budget: int = 2000,
                  cap: float = np.inf) -> dict:
    """Greedy placement improved by squeaky-wheel reordering, then ejection moves (module notes).

    Parameters
    ----------
    shifts : ForbiddenShifts
    order : sequence of int, optional
        The first order (default :func:`wait_order`).
    budget : int
        Rounds after the first (>= 0); each places every UAV once.
    seed : int or numpy.random.Generator
        Of the random moves.
    late_share : float
        The squeaky wheels: UAVs launching in this last share of the take-off.
    eject_budget : int
        Ejection moves tried at most on the best schedule (>= 0).
    cap : float
        Largest launch time allowed, seconds.

    Returns
    -------
    dict
        ``launch_s`` (the best schedule), ``order`` (the order of its round),
        ``history`` (the take-off makespan of every round), ``first_s`` (the
        first round's, before any reordering) and ``squeaky_s`` (the best
        round's, before the ejection moves).
    """
    budget = positive_int(budget, "budget", minimum=0)
    eject_budget = positive_int(eject_budget, "eject_budget", minimum=0)
    rng = as_rng(seed, "seed")
    rows = _Rows(shifts)
    order = wait_order(shifts) if order is None else np.asarray(order, dtype=np.int64)
    grounded = shifts.ground.grounded_count
    if grounded:
        order = precedence_order(shifts, order)
    launch = _compact(rows, greedy_launches(rows, order, cap))
    history = [float(launch.max())]
    best_launch, best_order = eject_latest(rows, launch, eject_budget, rng), order.copy()
    current = order.copy()
    for _ in range(budget):
        span = float(launch.max())
        late = launch >= (1.0 - late_share) * span
        rank = np.empty(rows.n)
        rank[current] = np.arange(rows.n, dtype=float)
        jump = rng.integers(1, max(2, rows.n // 4), size=rows.n)
        rank[late] -= jump[late] + 0.5  # ahead by a random number of places
        current = np.argsort(rank, kind="stable")
        if grounded:
            current = precedence_order(shifts, current)
            try:
                launch = _compact(rows, greedy_launches(rows, current, cap))
            except InputError:  # some UAV has no safe time in this order: skip the round
                history.append(float("nan"))
                continue
        else:
            launch = _compact(rows, greedy_launches(rows, current, cap))
        history.append(float(launch.max()))
        # the round's schedule after ejection moves competes; the next round starts from it
        # before them, so that the reordering keeps its own course
        moved = eject_latest(rows, launch, eject_budget, rng)
        if moved.max() < best_launch.max():
            best_launch, best_order = moved, current.copy()
    return {"launch_s": best_launch, "order": best_order, "history": history,
            "first_s": history[0], "squeaky_s": float(np.nanmin(history))}


def eject_latest(shifts, launch_s, budget: int = 2000, seed=0, blockers: int = 2) -> np.ndarray:
    """Ejection moves on the UAVs launching last (see the module notes); never longer.

    Parameters
    ----------
    shifts : ForbiddenShifts
    launch_s : numpy.ndarray, shape (n,)
        A safe schedule.
    budget : int
        Moves tried at most.
    seed : int or numpy.random.Generator
        Which of the UAVs launching last is tried first.
    blockers : int
        A UAV launching last may move to a time at which up to this many UAVs
        are in its way (fewest first); they move to their earliest safe times.

    Returns
    -------
    numpy.ndarray
        The schedule after the moves, the first launch at 0.
    """
    rows = shifts if isinstance(shifts, _Rows) else _Rows(shifts)
    rng = as_rng(seed, "seed")
    launch = np.asarray(launch_s, dtype=float).copy()
    everyone = np.ones(rows.n, dtype=bool)
    tie = 1e-9  # launch times this close to the last count as last

    def score(x):
        top = float(x.max())
        return top, int(np.count_nonzero(x >= top - tie))

    current, stuck = score(launch), set()
    for _ in range(budget):
        top = float(launch.max())
        last = [u for u in np.flatnonzero(launch >= top - tie).tolist() if u not in stuck]
        if not last:
            break
        u = last[int(rng.integers(len(last)))]
        v, lo_u, hi_u = rows.of(u)
        starts, ends = launch[v] + lo_u, launch[v] + hi_u
        times = np.unique(np.r_[0.0, ends[(ends >= 0.0) & (ends < launch[u] - 1e-6)]])
        cover = (starts[None, :] < times[:, None]) & (ends[None, :] > times[:, None])
        count = cover.sum(axis=1)
        moved = False
        for k in np.lexsort((times, count)).tolist():  # fewest UAVs in the way, then earliest
            if not 1 <= count[k] <= blockers:
                continue
            trial = launch.copy()
            trial[u] = times[k]
            ways = v[cover[k]].tolist()
            everyone[ways] = False
            for w in ways:  # each moves to its earliest time against all the others
                trial[w] = _place(rows, w, trial, everyone, np.inf)
                everyone[w] = True
            trial -= trial.min()
            if score(trial) < current:
                launch, current, moved = trial, score(trial), True
                stuck.clear()
                break
        if not moved:
            stuck.add(u)
    return launch


def batch_launches(shifts: ForbiddenShifts, batches, cap: float = np.inf) -> np.ndarray:
    """One launch time per batch, in batch order: the earliest safe for all its UAVs.

    Parameters
    ----------
    shifts : ForbiddenShifts
    batches : sequence of sequences of int
        No two UAVs of a batch may conflict at equal launch.
    cap : float

    Returns
    -------
    numpy.ndarray, shape (n,)
        Every UAV's launch time (its batch's).
    """
    rows = _Rows(shifts)
    launch = np.zeros(rows.n)
    placed = np.zeros(rows.n, dtype=bool)
    for b, members in enumerate(batches):
        members = [int(u) for u in members]
        starts, ends = [], []
        for u in members:
            v, lo_u, hi_u = rows.of(u)
            mask = placed[v]
            starts.append(launch[v[mask]] + lo_u[mask])
            ends.append(launch[v[mask]] + hi_u[mask])
        starts, ends = np.concatenate(starts), np.concatenate(ends)
        t = earliest_launch(starts, ends)
        if t == np.inf:  # an interval without end: the latest safe time before 0
            t = -earliest_launch(-ends, -starts)
        span = max(launch[placed].max(initial=t), t) - min(launch[placed].min(initial=t), t)
        if not span <= cap:
            raise InputError(f"batch {b} ({len(members)} UAVs, first {members[0]}) cannot launch "
                             f"within the {cap:g} s cap on the take-off (safe at {t:.1f} s)")
        launch[members] = t
        placed[members] = True
    return launch - launch.min()
