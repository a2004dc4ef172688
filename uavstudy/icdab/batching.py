"""Batching: groups of UAVs that can take off together (paper section 3.3.3).

The paper adopts the greedy batch generation of Sastre et al. (2022): the
UAVs that are not on the batching list are free of collisions and fly as one
batch; from the batching list, in order, the next batch takes the first UAV
and adds every later one that collides with none already in it; the rest are
batched the same way. (This is first-fit colouring in list order: a UAV joins
the first batch it does not conflict with, which is what the authors'
``Batching_algo.m`` does.)

The *standard* baseline batches every UAV involved in a detected collision of
the unchanged paths, without avoidance.

Beyond the paper: the conflict graph (UAVs as nodes, colliding pairs as
edges), its largest clique -- a lower bound on the number of batches any
method needs -- and DSatur colouring (Brelaz 1979) against the greedy one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice
from .._display import SummaryDisplay
from ..data.convert import Trajectories
from .swarm import as_swarm
from .report import CollisionReport
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .swarm import Swarm

#: How :func:`icdab_batches` batches the listed UAVs.
BATCH_METHODS = ("greedy", "dsatur")

__all__ = [
    "BATCH_METHODS",
    "Batches",
    "baseline_batches",
    "clique_bound",
    "conflict_graph",
    "dsatur_batches",
    "greedy_batches",
    "icdab_batches",
]


@dataclass(frozen=True, eq=False, repr=False)
class Batches(SummaryDisplay):
    """A partition of UAVs into take-off batches, launched in this order.

    Attributes
    ----------
    batches : tuple of numpy.ndarray
        UAV indices of each batch (0-based). Every UAV is in exactly one batch.
    free_batch : bool
        True when the first batch is the one of UAVs that needed no batching
        (not on the batching list, or involved in no collision).
    method : str
        How the batches were made.
    time_model : {'samples', 'linear'}
        The time model of the collision checks behind them: no two UAVs of a
        batch conflict in that model (:func:`.detection.detect_collisions`).
    extra_listed : tuple of int
        UAVs the batching list did not name that were batched because they
        conflict with another UAV off the list in this time model (ICDAB
        batching in ``'linear'`` only; see :func:`icdab_batches`).
    """

    batches: tuple
    free_batch: bool
    method: str
    time_model: str = "samples"
    extra_listed: tuple = ()

    @property
    def n_batches(self) -> int:
        """Number of batches."""
        return len(self.batches)

    @property
    def sizes(self) -> list:
        """UAVs per batch."""
        return [int(b.size) for b in self.batches]

    @property
    def largest(self) -> int:
        """UAVs in the largest batch (the paper's "maximum number of UAVs per batch")."""
        return max(self.sizes) if self.batches else 0

    def batch_of(self, n_uavs: int) -> np.ndarray:
        """Batch number of every UAV, shape (n_uavs,)."""
        out = np.full(n_uavs, -1, dtype=np.int64)
        for b, members in enumerate(self.batches):
            out[members] = b
        if np.any(out < 0):
            raise InputError("the batches do not cover every UAV")
        return out

    def as_lists(self) -> list:
        """The batches as lists of ints (JSON-able)."""
        return [[int(u) for u in b] for b in self.batches]

    def summary(self) -> dict:
        """``{batches, largest, sizes, time_model}`` as JSON-able values."""
        return {"batches": self.n_batches, "largest": self.largest, "sizes": self.sizes,
                "time_model": self.time_model}

    def to_frame(self):
        """One row per batch, in launch order: its size, whether it is the free batch, its UAVs.

        Returns
        -------
        pandas.DataFrame
            Indexed by ``batch``; columns ``n_uavs``, ``free`` and ``uavs``
            (a list of UAV indices).
        """
        import pandas as pd

        rows = [{"batch": b, "n_uavs": int(m.size), "free": bool(self.free_batch and b == 0),
                 "uavs": [int(u) for u in m]} for b, m in enumerate(self.batches)]
        return pd.DataFrame(rows, columns=["batch", "n_uavs", "free", "uavs"]).set_index("batch")

    def _display_items(self) -> list:
        return [("n_batches", self.n_batches), ("largest", self.largest), ("sizes", self.sizes),
                ("method", self.method), ("time_model", self.time_model)]


def greedy_batches(order, adjacency) -> list:
    """Greedy batch generation over ``order`` (paper section 3.3.3).

    Parameters
    ----------
    order : sequence of int
        UAVs to batch, in the order of the batching list (repeats are ignored).
    adjacency : sequence of set
        ``adjacency[u]``: the UAVs that ``u`` collides with.

    Returns
    -------
    list of list of int

    Examples
    --------
    A path 0 - 1 - 2 - 3 of conflicts:

    >>> adj = [{1}, {0, 2}, {1, 3}, {2}]
    >>> greedy_batches([0, 1, 2, 3], adj)
    [[0, 2], [1, 3]]
    """
    seen = set()
    rest = []
    for u in order:
        if u not in seen:
            seen.add(u)
            rest.append(int(u))
    batches = []
    while rest:
        batch, members, left = [], set(), []
        for u in rest:
            if adjacency[u] & members:
                left.append(u)
            else:
                batch.append(u)
                members.add(u)
        batches.append(batch)
        rest = left
    return batches


def _pairs_among(report: CollisionReport, uavs) -> np.ndarray:
    """Conflicting pairs among ``uavs``, as global indices, sorted (a pair is a pair of two
    UAVs, whoever else flies, so the swarm's one detection over all UAVs answers)."""
    uavs = np.asarray(sorted(set(int(u) for u in uavs)), dtype=np.int64)
    if uavs.size < 2:
        return np.zeros((0, 2), dtype=np.int64)
    inside = np.zeros(report.n_total, dtype=bool)
    inside[uavs] = True
    pairs = report.pairs
    return pairs[inside[pairs[:, 0]] & inside[pairs[:, 1]]]


def _adjacency_within(report: CollisionReport, uavs) -> list:
    """Conflicts among ``uavs`` only."""
    adj = [set() for _ in range(report.n_total)]
    for i, j in _pairs_among(report, uavs).tolist():
        adj[i].add(j)
        adj[j].add(i)
    return adj


def _off_list_conflicts(report: CollisionReport, off: np.ndarray) -> list:
    """UAVs off the list to batch so that the rest of them conflict with none of each other.

    For each conflicting pair among them, in order, the later-indexed UAV
    unless one of the two is taken already.
    """
    taken: set = set()
    for a, b in _pairs_among(report, off).tolist():
        if a not in taken and b not in taken:
            taken.add(b)
    return sorted(int(u) for u in taken)


def icdab_batches(swarm: Swarm | Trajectories, batching_list, *,
                  time_model: str = DEFAULT_TIME_MODEL, method: str = "greedy",
                  airborne_only: bool = False) -> Batches:
    """ICDAB batching: the UAVs off the batching list fly first, as one batch.

    Paper section 3.3.3. The batching list's UAVs are then batched greedily,
    in list order, using the collisions among them on the swarm's paths (the
    paths after avoidance), in the chosen time model.

    The paper's rule takes the UAVs off the list to be free of collisions,
    which avoidance ensures at the samples. In continuous time
    (``time_model='linear'``, beyond the paper and the default) some of them
    may still conflict; for each such pair the later-indexed UAV (unless the
    other is taken already) is appended to the list, in index order, and
    recorded in :attr:`Batches.extra_listed`. So no two UAVs of any batch
    conflict in the chosen time model.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        The paths to batch (after avoidance) and their safety parameters.
    batching_list : sequence of int
    time_model : {'linear', 'samples'}
        Conflicts in continuous time for straight flight between samples
        (the default, the study's safety reading, :mod:`.safety`) or at the
        samples (the paper's rule).
    method : {'greedy', 'dsatur'}
        How the listed UAVs are batched: greedily in list order (the paper),
        or by DSatur colouring of their conflict graph (beyond the paper;
        batches largest first).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of the
        checks (:func:`.detection.airborne_mask`; the sensitivity case).

    Returns
    -------
    Batches
    """
    swarm = as_swarm(swarm)
    n = swarm.n_uavs
    time_model = choice(time_model, "time_model", TIME_MODELS)
    method = choice(method, "method", BATCH_METHODS)
    listed = [int(u) for u in batching_list]
    if any(u < 0 or u >= n for u in listed):
        raise InputError(f"batching_list must hold UAV indices in [0, {n - 1}]")
    report = swarm.conflicts(time_model, airborne_only=airborne_only)
    on_list = np.zeros(n, dtype=bool)
    on_list[listed] = True
    extra = []
    if time_model == "linear":
        extra = _off_list_conflicts(report, np.flatnonzero(~on_list))
        on_list[extra] = True
        listed += extra
    free = np.flatnonzero(~on_list)
    adjacency = _adjacency_within(report, listed)
    if method == "greedy":
        groups = greedy_batches(listed, adjacency)
    else:
        groups = dsatur_batches(_graph(sorted(set(listed)), adjacency))
    batches = ([free] if free.size else []) + [np.array(g, dtype=np.int64) for g in groups]
    return Batches(tuple(batches), free_batch=bool(free.size), method=f"icdab {method}",
                   time_model=time_model, extra_listed=tuple(extra))


def _graph(nodes, adjacency):
    """The conflict graph of ``nodes`` from an adjacency list (networkx)."""
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(nodes)
    g.add_edges_from((u, v) for u in nodes for v in adjacency[u] if u < v)
    return g


def baseline_batches(swarm: Swarm | Trajectories, *, time_model: str = DEFAULT_TIME_MODEL,
                     airborne_only: bool = False) -> Batches:
    """The standard baseline: batch every UAV involved in a collision, no avoidance.

    The UAVs involved in no collision fly first, as one batch; the involved
    ones, in index order, are batched greedily (Sastre et al. 2022).

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        The paths (unchanged) and their safety parameters.
    time_model : {'linear', 'samples'}
        Conflicts in continuous time (the default, :mod:`.safety`) or at the
        samples (the paper's rule).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out.

    Returns
    -------
    Batches
    """
    swarm = as_swarm(swarm)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    report = swarm.conflicts(time_model, airborne_only=airborne_only)
    involved = report.uavs.tolist()
    n = swarm.n_uavs
    mask = np.ones(n, dtype=bool)
    mask[involved] = False
    free = np.flatnonzero(mask)
    groups = greedy_batches(involved, report.adjacency())
    batches = ([free] if free.size else []) + [np.array(g, dtype=np.int64) for g in groups]
    return Batches(tuple(batches), free_batch=bool(free.size), method="baseline greedy",
                   time_model=time_model)


def conflict_graph(report: CollisionReport, nodes=None):
    """The conflict graph: UAVs as nodes, colliding pairs as edges (networkx).

    Parameters
    ----------
    report : CollisionReport
    nodes : sequence of int, optional
        Keep only these UAVs (default: all of ``report``'s UAVs).

    Returns
    -------
    networkx.Graph
    """
    import networkx as nx

    g = nx.Graph()
    keep = range(report.n_total) if nodes is None else [int(u) for u in nodes]
    g.add_nodes_from(keep)
    keep_set = set(keep)
    g.add_edges_from((int(i), int(j)) for i, j in report.pairs.tolist()
                     if i in keep_set and j in keep_set)
    return g


def dsatur_batches(graph) -> list:
    """DSatur colouring of the conflict graph (Brelaz 1979) as batches, largest first.

    The next UAV coloured is the one whose neighbours already use the most
    distinct colours (its *saturation*), ties broken by degree, then by the
    graph's node order; it takes the smallest colour none of its neighbours
    has. That is networkx's ``greedy_color(strategy="DSATUR")`` choice for
    choice (``tests/test_batching.py``), computed in time linear in the
    edges per step instead of a full pass over every node's colour sets.

    Returns
    -------
    list of list of int
    """
    nodes = list(graph.nodes)
    colour = _dsatur(nodes, {u: list(graph[u]) for u in nodes})
    groups: dict[int, list] = {}
    for u in sorted(nodes):
        groups.setdefault(colour[u], []).append(int(u))
    return sorted(groups.values(), key=lambda g: (-len(g), g[0]))


def _dsatur(nodes: list, neighbours: dict) -> dict:
    """DSatur colours ``{node: colour}`` (ties: degree, then the order of ``nodes``)."""
    m = len(nodes)
    if m == 0:
        return {}
    index = {u: i for i, u in enumerate(nodes)}
    nbrs = [[index[v] for v in neighbours[u]] for u in nodes]
    degree = np.array([len(x) for x in nbrs], dtype=np.int64)
    saturation = np.zeros(m, dtype=np.int64)
    seen: list[set] = [set() for _ in range(m)]
    colour = np.full(m, -1, dtype=np.int64)
    score = degree.astype(np.int64)  # saturation * (max degree + 1) + degree
    scale = int(degree.max()) + 1
    for _ in range(m):
        i = int(np.argmax(score))  # the first of the largest: ties in node order
        used = {int(colour[j]) for j in nbrs[i] if colour[j] >= 0}
        c = 0
        while c in used:
            c += 1
        colour[i] = c
        score[i] = -1
        for j in nbrs[i]:
            if colour[j] < 0 and c not in seen[j]:
                seen[j].add(c)
                saturation[j] += 1
                score[j] = saturation[j] * scale + degree[j]
    return {u: int(colour[i]) for u, i in index.items()}


def clique_bound(graph) -> tuple:
    """Largest clique of the conflict graph: no batching can use fewer batches.

    Returns
    -------
    (int, list of int)
        Its size and its members.
    """
    import networkx as nx

    if graph.number_of_nodes() == 0:
        return 0, []
    clique, size = nx.max_weight_clique(graph, weight=None)
    return int(size), sorted(int(u) for u in clique)
