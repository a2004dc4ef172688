"""A proven lower bound on the take-off makespan for given paths: cliques, then an exact MILP.

Beyond the paper. Let ``S_ij`` be the shifts ``s = L_j - L_i`` at which UAVs
``i`` and ``j`` conflict (:mod:`.shifts`: exact, open intervals), widened by
``2T`` for a launch tolerance ``T``. A schedule ``L`` is safe (under the
tolerance) exactly when ``L_j - L_i`` avoids ``S_ij`` for every pair, and its
take-off makespan is ``max L - min L``.

Proof of the bound, in three steps.

1. *Clique ordering.* Let every pair of a set ``K`` conflict at equal launch:
   ``0`` lies in an interval ``(-g_ji, g_ij)`` of ``S_ij``. Then no two UAVs
   of ``K`` launch together, and if ``j`` launches after ``i`` it does so at
   least ``g_ij`` later (the shifts in ``[0, g_ij)`` are forbidden). Sorting
   ``K`` by launch time, ``max_K L - min_K L`` is the sum of the consecutive
   gaps, each at least the ``g`` of its pair: at least the shortest
   Hamiltonian path through ``K`` with arc weights ``g`` (computed exactly by
   dynamic programming over subsets up to 14 UAVs; beyond, by the sum of the
   ``|K| - 1`` smallest outgoing ``g``, which every such path exceeds).
2. *Restriction.* For any subset ``C`` of UAVs, the schedule restricted to
   ``C`` is a safe schedule of ``C`` alone (dropping UAVs drops constraints
   and keeps the rest), and its makespan over ``C`` is at most the whole
   swarm's. So the optimum ``OPT(C)`` of the problem on ``C`` -- a mixed-
   integer programme whose constraints are exactly ``L_j - L_i`` in one of
   the allowed pieces ``[hi_k, lo_{k+1}]`` of every pair -- bounds the swarm's
   makespan from below; so does any dual bound of the programme, in
   particular HiGHS's when a node limit stops it (``scipy.optimize.milp``).
   The allowed pieces are taken within ``[-H, H]``, ``H`` the makespan of a
   safe schedule of ``C``: an optimum lies there, so nothing is lost. The
   programme is stopped after a number of branch-and-bound nodes (so that
   the bound is the same on every machine), and its dual bound is used.
3. The largest of these bounds holds, for every safe schedule of these paths.

What it bounds: pure launch delays of fixed paths -- every schedule that
flies exactly these paths, each shifted by its launch time, under the ground
rule of the shifts (``"absent"`` in the take-off chapters: a waiting or
landed UAV is not there; under ``"present"`` or ``"occupied"`` the shifts
hold the grounded UAVs too, and the bound holds for those schedules). A
planner that changes the paths is not bounded by the bound of the old ones:
the climb-first planner has its own, the bound of launch delays of the
climb-first paths (:func:`lower_bound` on their shifts), and its ratio to
that bound is the one to read.

The programme's bound is rounded down by ``1e-6 (1 + H)`` seconds, the slack
of the solver's feasibility tolerances.
"""
from __future__ import annotations

import contextlib
import os
import sys
import time
from dataclasses import dataclass

import numpy as np

from .._checks import InputError, positive, positive_int, real
from .._display import SummaryDisplay
from .shifts import ForbiddenShifts

__all__ = [
    "LowerBound",
    "cluster_optimum",
    "dense_clusters",
    "lower_bound",
    "ordering_bound",
    "pad_wait_bound",
]

_EXACT_UP_TO = 14
#: The horizon of a cluster's programme when no schedule of it is known: the planners' cap
#: on the take-off (:data:`.planners.TAKEOFF_CAP_S`; a test checks that they agree).
NO_SCHEDULE_HORIZON_S = 3600.0


@dataclass(frozen=True, eq=False, repr=False)
class LowerBound(SummaryDisplay):
    """A proven lower bound on the take-off makespan of every safe schedule of some paths.

    Attributes
    ----------
    value_s : float
        The bound, seconds: the largest of the two below.
    clique_bound_s : float
        The best clique ordering bound, and ``clique`` its UAVs.
    clique : tuple of int
    milp : tuple of dict
        One record per cluster solved: ``uavs``, ``size``, ``bound_s``,
        ``optimal`` (proven optimum, else the dual bound at the time limit),
        ``horizon_s`` and ``seconds``.
    threshold_m, launch_tolerance_s : float
    n_cliques : int
        Maximal cliques of the equal-launch conflict graph examined.
    seconds : float
    """

    value_s: float
    clique_bound_s: float
    clique: tuple
    milp: tuple
    threshold_m: float
    launch_tolerance_s: float
    n_cliques: int
    seconds: float

    @property
    def milp_bound_s(self) -> float:
        """The best bound of the clusters' programmes (0 without any)."""
        return max((m["bound_s"] for m in self.milp), default=0.0)

    def summary(self) -> dict:
        """A JSON-able record."""
        return {"value_s": self.value_s, "clique_bound_s": self.clique_bound_s,
                "clique": list(self.clique), "milp_bound_s": self.milp_bound_s,
                "milp": [dict(m) for m in self.milp], "threshold_m": self.threshold_m,
                "launch_tolerance_s": self.launch_tolerance_s, "n_cliques": self.n_cliques,
                "seconds": self.seconds}

    def _display_items(self) -> list:
        return [("value_s", self.value_s), ("clique_bound_s", self.clique_bound_s),
                ("clique_size", len(self.clique)), ("milp_bound_s", self.milp_bound_s),
                ("threshold_m", self.threshold_m), ("launch_tolerance_s", self.launch_tolerance_s)]


def ordering_bound(gap: np.ndarray) -> float:
    """A lower bound on a clique's take-off: its shortest Hamiltonian path, ``a -> b`` weighing
    ``gap[a, b]``.

    Beyond the paper (step 1 of the module's proof). ``gap[a, b]`` is how long
    ``b`` must wait if it launches after ``a``. Sorted by launch time, a safe
    schedule's take-off over the clique is the sum of its consecutive gaps,
    each at least the ``gap`` of its pair, so it is at least the cheapest
    order's sum of consecutive ``gap``. That sum bounds the take-off; it is not
    the shortest take-off itself, which must also keep the waits between
    UAVs that are not consecutive in the order and can be longer. Exact
    (dynamic programming over subsets) up to 14 UAVs; beyond, the sum of the
    ``k - 1`` smallest outgoing arcs, a lower bound on that path.

    Examples
    --------
    Three UAVs: the cheapest order is 0, 1, 2, with consecutive waits of 5 s and 2 s,
    so every safe take-off of the three lasts at least 7 s.

    >>> ordering_bound(np.array([[0.0, 5.0, 9.0], [4.0, 0.0, 2.0], [9.0, 7.0, 0.0]]))
    7.0

    The shortest take-off of the same three is 9 s (0, 1, 2 at 0, 5 and 9 s): UAV 2
    must also wait ``gap[0, 2] = 9`` s after UAV 0, which the bound leaves out.
    """
    k = gap.shape[0]
    if k < 2:
        return 0.0
    if k > _EXACT_UP_TO:
        out = np.where(np.eye(k, dtype=bool), np.inf, gap).min(axis=1)
        return float(np.sort(out)[:k - 1].sum())
    full = 1 << k
    best = np.full((full, k), np.inf)
    best[1 << np.arange(k), np.arange(k)] = 0.0
    bit = 1 << np.arange(k)
    for mask in range(1, full):
        row = best[mask]
        if not np.isfinite(row).any():
            continue
        nxt = np.flatnonzero((mask & bit) == 0)
        if nxt.size == 0:
            continue
        # extend every path ending at ``last`` by one arc to each UAV not yet visited
        cand = (row[:, None] + gap[:, nxt]).min(axis=0)
        targets = mask | bit[nxt]
        best[targets, nxt] = np.minimum(best[targets, nxt], cand)
    return float(best[full - 1].min())


def _gap_graph(shifts: ForbiddenShifts):
    """Pairs that conflict at equal launch and their two waits ``g_ij``, ``g_ji``."""
    at_zero = (shifts.lo < 0.0) & (shifts.hi > 0.0)
    return shifts.pair_i[at_zero], shifts.pair_j[at_zero], shifts.hi[at_zero], -shifts.lo[at_zero]


def lower_bound(shifts: ForbiddenShifts, launch_tolerance: float = 0.0, *,
                n_clusters: int = 3, cluster_size: int = 16, node_limit: int = 1000,
                time_limit: float = 60.0) -> LowerBound:
    """The clique ordering bound, tightened by an exact MILP on the densest clusters.

    A bound on pure launch delays of the fixed paths whose shifts are given,
    under their ground rule (module notes): for the climb-first paths, the
    climb-first planner's own bound.

    Parameters
    ----------
    shifts : ForbiddenShifts
        The exact forbidden shifts of the paths (no tolerance), at the
        threshold of the schedules to bound.
    launch_tolerance : float
        Bound the schedules safe under launch errors of up to this, seconds.
    n_clusters : int
        Clusters solved as programmes: the cliques with the largest ordering
        bounds (no two the same), each with its neighbours.
    cluster_size : int
        UAVs per cluster at most: the clique, then its neighbours with the
        longest waits to it.
    node_limit : int
        Branch-and-bound nodes per programme; a programme stopped by it gives
        its dual bound (deterministic: the same bound on every machine).
    time_limit : float
        Seconds per programme, a safety net (if it stops a programme first,
        the bound still holds but may differ between machines).

    Returns
    -------
    LowerBound
    """
    started = time.perf_counter()
    tol = real(launch_tolerance, "launch_tolerance", minimum=0.0)
    if shifts.launch_tolerance != 0.0:
        raise InputError("lower_bound needs the exact shifts (no tolerance); it widens them")
    n_clusters = positive_int(n_clusters, "n_clusters", minimum=0)
    cluster_size = positive_int(cluster_size, "cluster_size", minimum=2)
    node_limit = positive_int(node_limit, "node_limit")
    time_limit = positive(time_limit, "time_limit")
    wide = shifts.widened(tol)
    ranked, clusters = dense_clusters(wide, n_clusters, cluster_size)
    best_value, best_clique = ranked[0] if ranked else (0.0, [])
    programmes = [cluster_optimum(wide, cluster, time_limit, node_limit) for cluster in clusters]
    milp_best = max((p["bound_s"] for p in programmes), default=0.0)
    return LowerBound(max(best_value, milp_best), float(best_value), tuple(best_clique),
                      tuple(programmes), shifts.threshold, tol, len(ranked),
                      time.perf_counter() - started)


def dense_clusters(shifts: ForbiddenShifts, n_clusters: int = 3, cluster_size: int = 16):
    """The cliques of UAVs that conflict at equal launch, ranked, and the densest clusters.

    Returns
    -------
    (ranked, clusters)
        ``ranked``: ``(ordering bound, members)`` of every maximal clique,
        largest bound first; ``clusters``: up to ``n_clusters`` clusters,
        each the clique with the largest bound not yet covered and its
        neighbours with the longest waits to it (``cluster_size`` UAVs at most).
    """
    import networkx as nx

    gi, gj, gij, gji = _gap_graph(shifts)
    graph = nx.Graph()
    graph.add_edges_from(zip(gi.tolist(), gj.tolist()))
    waits = {}
    for a, b, x, y in zip(gi.tolist(), gj.tolist(), gij.tolist(), gji.tolist()):
        waits[(a, b)], waits[(b, a)] = x, y
    ranked = []
    for clique in nx.find_cliques(graph):
        members = sorted(clique)
        gap = np.array([[0.0 if a == b else waits[(a, b)] for b in members] for a in members])
        ranked.append((ordering_bound(gap), members))
    ranked.sort(key=lambda r: (-r[0], r[1]))
    clusters: list = []
    for value, members in ranked:
        if len(clusters) >= n_clusters or len(members) < 2:
            break
        if any(set(members) <= set(c) for c in clusters):
            continue
        clusters.append(_cluster(graph, waits, members, cluster_size))
    return ranked, clusters


def _cluster(graph, waits, clique, size) -> list:
    """The clique and its neighbours with the longest waits to it, ``size`` UAVs at most."""
    score: dict = {}
    for a in clique:
        for b in graph[a]:
            if b not in clique:
                score[b] = score.get(b, 0.0) + min(waits[(a, b)], waits[(b, a)])
    extra = sorted(score, key=lambda b: (-score[b], b))[:max(size - len(clique), 0)]
    return sorted(list(clique)[:size] + extra)


def _sub_shifts(shifts: ForbiddenShifts, uavs: list) -> ForbiddenShifts:
    """The intervals among ``uavs``, renumbered 0..k-1."""
    index = np.full(shifts.n_uavs, -1, dtype=np.int64)
    index[np.asarray(uavs)] = np.arange(len(uavs))
    keep = (index[shifts.pair_i] >= 0) & (index[shifts.pair_j] >= 0)
    return ForbiddenShifts(len(uavs), index[shifts.pair_i[keep]], index[shifts.pair_j[keep]],
                           shifts.lo[keep], shifts.hi[keep], shifts.threshold,
                           shifts.launch_tolerance, shifts.ground)


def cluster_optimum(shifts: ForbiddenShifts, uavs: list, time_limit: float = 60.0,
                    node_limit: int = 1000) -> dict:
    """The exact take-off of ``uavs`` alone, as a MILP (HiGHS): its proven bound and schedule.

    Returns
    -------
    dict
        ``uavs``, ``size``, ``bound_s`` (the dual bound, rounded down by the
        solver's tolerance), ``optimal``, ``infeasible_within_horizon``,
        ``optimum_s`` and ``launch_s`` (the best schedule found, in the order
        of ``uavs``; None if none), ``horizon_s``, ``binaries`` and
        ``seconds``. The horizon is the makespan of a schedule the greedy
        search finds, or, where it finds none (a ground rule's intervals
        without end), the cap on the take-off; a programme with no schedule
        within the horizon bounds every schedule by the horizon itself.
    """
    from scipy.optimize import Bounds, LinearConstraint, milp
    from scipy.sparse import coo_matrix

    from .greedy import squeaky_wheel

    started = time.perf_counter()
    sub = _sub_shifts(shifts, uavs)
    k = len(uavs)
    try:
        horizon = float(squeaky_wheel(sub, budget=20, seed=0)["launch_s"].max())
    except InputError:  # no schedule found (a ground rule's intervals without end): the cap
        horizon = NO_SCHEDULE_HORIZON_S
    rows, cols, vals, lo_b, hi_b = [], [], [], [], []
    n_var = k + 1  # the launches, then the makespan z

    def row(entries, lo, hi):
        r = len(lo_b)
        for c, v in entries:
            rows.append(r)
            cols.append(c)
            vals.append(v)
        lo_b.append(lo)
        hi_b.append(hi)

    for u in range(k):
        row([(k, 1.0), (u, -1.0)], 0.0, np.inf)  # z >= L_u
    pair = sub.pair_i * k + sub.pair_j
    for key in np.unique(pair).tolist():
        at = pair == key
        i, j = divmod(key, k)
        pieces = _allowed(sub.lo[at], sub.hi[at], horizon)
        if len(pieces) == 1:  # one allowed piece: a plain bound on the shift
            row([(j, 1.0), (i, -1.0)], pieces[0][0], pieces[0][1])
            continue
        ys = list(range(n_var, n_var + len(pieces)))
        n_var += len(pieces)
        row([(y, 1.0) for y in ys], 1.0, 1.0)  # the shift lies in exactly one piece
        row([(j, 1.0), (i, -1.0)] + [(y, -p[0]) for y, p in zip(ys, pieces)], 0.0, np.inf)
        row([(j, 1.0), (i, -1.0)] + [(y, -p[1]) for y, p in zip(ys, pieces)], -np.inf, 0.0)
    cost = np.zeros(n_var)
    cost[k] = 1.0
    integrality = np.zeros(n_var)
    integrality[k + 1:] = 1
    upper = np.full(n_var, 1.0)
    upper[:k + 1] = horizon
    matrix = coo_matrix((vals, (rows, cols)), shape=(len(lo_b), n_var)).tocsr()
    with _quiet_stdout():  # HiGHS may print from C++ even with disp off (it would spoil --json)
        res = milp(cost, constraints=LinearConstraint(matrix, lo_b, hi_b),
                   integrality=integrality, bounds=Bounds(np.zeros(n_var), upper),
                   options={"time_limit": time_limit, "node_limit": node_limit,
                            "mip_rel_gap": 1e-9, "disp": False})
    dual = res.get("mip_dual_bound")
    if dual is None or not np.isfinite(dual):
        dual = res.fun if res.status == 0 else 0.0
    infeasible = res.status == 2  # no schedule within the horizon: every one is longer
    bound = horizon if infeasible else max(float(dual) - 1e-6 * (1.0 + horizon), 0.0)
    return {"uavs": [int(u) for u in uavs], "size": k, "bound_s": bound,
            "optimal": bool(res.status == 0), "infeasible_within_horizon": bool(infeasible),
            "optimum_s": None if res.fun is None
            else float(res.fun), "launch_s": None if res.x is None
            else [float(x) for x in res.x[:k]], "horizon_s": horizon,
            "binaries": int(n_var - k - 1), "seconds": time.perf_counter() - started}


@contextlib.contextmanager
def _quiet_stdout():
    """Standard output, at the level of the file descriptor, sent to /dev/null for a while."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no file descriptor 1: nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def _allowed(lo: np.ndarray, hi: np.ndarray, horizon: float) -> list:
    """The closed pieces of ``[-horizon, horizon]`` outside the open intervals ``(lo, hi)``."""
    order = np.argsort(lo)
    pieces, left = [], -horizon
    for a, b in zip(lo[order].tolist(), hi[order].tolist()):
        if a >= left:  # shifts at the very ends of the open intervals are allowed
            pieces.append((left, min(a, horizon)))
        left = max(left, b)
        if left >= horizon:
            break
    if left <= horizon:
        pieces.append((left, horizon))
    return [p for p in pieces if p[0] <= p[1]]


def pad_wait_bound(positions, times, flight_s, threshold: float,
                   launch_tolerance: float = 0.0, *, largest: int = 200) -> dict:
    """A quick bound from the pads alone, for refusing a margin before any planning.

    The pads within ``threshold / 2`` of one pad are pairwise closer than the
    threshold, so each pair conflicts at equal launch: the UAV launched later
    appears on its pad while the earlier one is still within the threshold of
    it, until the earlier one first leaves that ball (at least the last sample
    time before it does, as the ball is convex). Step 1 of the module notes
    with those waits, plus ``2T``, bounds the take-off; the ``largest``
    nearest pads are used.

    Returns
    -------
    dict
        ``bound_s``, ``centre`` (the pad's UAV) and ``uavs``.
    """
    from scipy.spatial import cKDTree

    pos = np.asarray(positions, dtype=float)
    t = np.asarray(times, dtype=float)
    pads = pos[:, 0]
    tree = cKDTree(pads)
    radius = 0.5 * threshold
    counts = tree.query_ball_point(pads, radius, return_length=True)
    centre = int(np.argmax(counts))
    k = int(min(counts[centre], largest))
    if k < 2:
        return {"bound_s": 0.0, "centre": centre, "uavs": [centre]}
    _, near = tree.query(pads[centre], k=k)
    near = np.atleast_1d(near)
    near = near[np.linalg.norm(pads[near] - pads[centre], axis=1) < radius]
    k = near.size
    air = t[None, :] <= np.asarray(flight_s, dtype=float)[near][:, None]  # (k, m)
    last_in = np.empty((k, k))
    for col, b in enumerate(near.tolist()):  # a's path within the threshold of b's pad
        inside = (np.linalg.norm(pos[near] - pads[b], axis=-1) < threshold) & air
        out_at = np.where(inside.all(axis=1), t.size, np.argmin(inside, axis=1))
        last_in[:, col] = t[np.maximum(out_at - 1, 0)]
    wait = np.where(np.eye(k, dtype=bool), 0.0, last_in + 2.0 * launch_tolerance)
    return {"bound_s": ordering_bound(wait), "centre": int(near[0]),
            "uavs": [int(u) for u in near]}
