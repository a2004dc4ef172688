"""ICDAB's analyses: the safe-distance sweep (Table 9), the cascade of figure A/B, the bounds.

Paper sections 3.3 and 4.2 (Tables 8 and 9); :ref:`methods-icdab`. One run is
:func:`~uavstudy.icdab.run_icdab` (:mod:`.run`, whose names this module also
holds); here are what the chapter reads from runs: :func:`sweep_safe_distance`
(one run per safe distance, the conflicts before avoidance found once),
:func:`cascade_example` (one lift that clears UAV2 and hits UAV3) and
:func:`batching_bounds` (the greedy batches against DSatur and the largest
clique of the conflict graph, a lower bound).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable

import numpy as np

from .._checks import InputError, choice, positive, positive_int
from ..data.convert import Trajectories
from ..paper import MANIPULATION_LIMIT, PADDING_HALF_WIDTH, SAFE_DISTANCE
from .swarm import as_swarm
from .avoidance import _manoeuvre
from .batching import clique_bound, conflict_graph, dsatur_batches
from .run import ICDABResult, ICDABView, cascade_manipulations, icdab_memory, run_icdab
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .schedule import GROUND_RULES
from .strategies import ALIGNMENTS, Direction, Padding, get_direction, get_padding
from .swarm import Swarm

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "ICDABResult",
    "ICDABView",
    "SWEEP_COLUMNS",
    "batching_bounds",
    "cascade_example",
    "cascade_manipulations",
    "icdab_memory",
    "run_icdab",
    "sweep_safe_distance",
]

#: Columns of :func:`sweep_safe_distance` (the schedule's three only with ``verify``).
SWEEP_COLUMNS = (
    "n_remaining_pairs", "n_remaining_uavs", "n_remaining_events", "n_remaining_pairs_linear",
    "n_remaining_uavs_linear", "n_listed_uavs", "n_extra_listed", "n_batches", "largest_batch",
    "n_manipulations", "n_new_pairs", "n_cascade_manipulations", "path_increase_mean_m",
    "path_increase_max_m", "delay_s", "takeoff_makespan_s", "mission_makespan_s",
)
_SCHEDULE_COLUMNS = ("delay_s", "takeoff_makespan_s", "mission_makespan_s")


def batching_bounds(result: ICDABResult) -> dict:
    """Greedy batching against DSatur and the largest-clique lower bound.

    Before avoidance the conflict graph is that of the input paths (the
    baseline's); after, that of the paths after avoidance, over all UAVs.

    Returns
    -------
    dict
        ``{'before': {...}, 'after': {...}}``, each with ``greedy``,
        ``dsatur`` and ``clique`` batch counts and the DSatur largest batch.
    """
    out = {}
    for name, report, greedy in (("before", result.detection, result.baseline),
                                 ("after", result.avoidance.remaining, result.batches)):
        g = conflict_graph(report)
        ds = dsatur_batches(g)
        size, _ = clique_bound(g)
        out[name] = {"greedy": greedy.n_batches, "greedy_largest": greedy.largest,
                     "dsatur": len(ds), "dsatur_largest": max(len(b) for b in ds),
                     "clique": size}
    return out


def cascade_example(swarm: Swarm | Trajectories, *, small: float = SAFE_DISTANCE,
                    large: float = 2.9, k: int = PADDING_HALF_WIDTH,
                    padding: str | Padding = "triangle", direction: str | Direction = "z",
                    alignment: str = "centred",
                    time_model: str = DEFAULT_TIME_MODEL) -> dict | None:
    """One lift that clears UAV2 and, with a large safe distance only, runs into UAV3.

    The paper's figure A/B and its sentence: a lift of UAV1 clears UAV2; a
    larger lift (a larger safe distance) clears it too but brings UAV1 into
    UAV3, which was not on a collision course with it. On the unchanged
    paths, for each colliding pair (UAV1, UAV2) in order, UAV1 is moved once
    at their first colliding sample with the ``small`` and with the ``large``
    safe distance. The first pair is returned for which

    * after either lift UAV1 and UAV2 no longer collide anywhere (in
      continuous time, by default, or at every sample with
      ``time_model='samples'``), and
    * the large lift brings UAV1 into a UAV it did not collide with before
      (UAV3), while the small one does not.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths and their safety parameters (its safe distance is not used:
        ``small`` and ``large`` are the two compared).
    small, large : float
        The two safe distances, metres (> 0).
    k, padding, direction, alignment
        As :func:`avoid_collisions`.
    time_model : {'linear', 'samples'}
        Where "collide" is checked: in continuous time, for straight flight
        between samples (the default, :mod:`.safety`), or at the samples (the
        paper's avoidance rule).

    Returns
    -------
    dict or None
        ``uav1, uav2, uav3, sample``, the paths after each single lift
        (``small_positions``, ``large_positions``) and the closest approaches
        after them (``small_uav2_m``, ``large_uav2_m``, ``large_uav3_m``,
        metres); None when no pair shows it.
    """
    swarm = as_swarm(swarm)
    radius = swarm.safety.collision_radius
    heights = {"small": 2.0 * radius + positive(small, "small"),
               "large": 2.0 * radius + positive(large, "large")}
    k = positive_int(k, "k")
    pad, way = get_padding(padding), get_direction(direction)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    thr = swarm.threshold
    pos = swarm.positions
    clock = swarm.trajectories.times if pad.needs_times else swarm.times
    pad = pad.prepare(pos, clock, limit=1, vertical=way.vertical)
    report = swarm.conflicts(time_model)
    adj = report.adjacency()
    last = pos.shape[1] - 1

    for (u1, u2), w in zip(report.pairs.tolist(), report.first_samples().tolist()):
        if not k < w < last - k:
            continue
        after, near = {}, {}
        for name, height in heights.items():
            p = np.array(pos, copy=True)
            _manoeuvre(p, u1, u2, w, pad, way, height, k, clock, alignment)
            after[name], near[name] = p, _closest_to(p, u1, time_model)
        if near["small"][u2] < thr or near["large"][u2] < thr:
            continue  # one lift does not clear UAV2
        new_small = {v for v in np.flatnonzero(near["small"] < thr).tolist() if v not in adj[u1]}
        new_large = {v for v in np.flatnonzero(near["large"] < thr).tolist() if v not in adj[u1]}
        if new_large and not new_small:
            u3 = min(new_large)
            return {"uav1": u1, "uav2": u2, "uav3": u3, "sample": w,
                    "small_positions": after["small"], "large_positions": after["large"],
                    "small_uav2_m": float(near["small"][u2]),
                    "large_uav2_m": float(near["large"][u2]),
                    "large_uav3_m": float(near["large"][u3])}
    return None


def _closest_to(pos: np.ndarray, u: int, time_model: str) -> np.ndarray:
    """Every UAV's closest approach to UAV ``u`` (``inf`` for ``u`` itself), metres."""
    from .._kernels.continuous import _closest

    d = pos - pos[u]
    if time_model == "samples":
        sq = (d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]).min(axis=1)
    else:
        n, s, _ = pos.shape
        d0, d1 = d[:, :-1], d[:, 1:]
        sq, _ = _closest(*(x[..., c].reshape(-1) for x in (d0, d1) for c in range(3)))
        sq = sq.reshape(n, s - 1).min(axis=1)
    out = np.sqrt(sq)
    out[u] = np.inf
    return out


def sweep_safe_distance(swarm: Swarm | Trajectories, values: Iterable[float], *,
                        limit: int = MANIPULATION_LIMIT, k: int = PADDING_HALF_WIDTH,
                        padding: str | Padding = "triangle", direction: str | Direction = "z",
                        alignment: str = "centred", ground: str = "absent", verify: bool = True,
                        progress: bool = False, time_model: str = DEFAULT_TIME_MODEL,
                        airborne_only: bool = False) -> "pd.DataFrame":
    """ICDAB (modified mode) at every safe distance in ``values`` (the paper's Table 9).

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array
        The paths and their safety parameters; each value replaces the safe
        distance (the conflicts before avoidance are found once).
    values : sequence of float
        Safe distances, metres (each > 0).
    limit, k, padding, direction, alignment, ground, verify
        As :func:`run_icdab`.
    time_model, airborne_only
        As :func:`run_icdab`: the batching and the schedule in ``time_model``;
        the pairs left after avoidance are counted in both models.
    progress : bool
        Show a tqdm progress bar on standard error.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``safe_distance_m``, one row per value, the columns of
        :data:`~uavstudy.icdab.SWEEP_COLUMNS` (the values of :meth:`ICDABResult.record`):
        pairs, UAVs and events left after avoidance at the samples, pairs and
        UAVs left in continuous time, listed UAVs, UAVs added to the list in
        continuous time, batches, largest batch, manipulations, pairs created
        by avoidance, cascade manipulations, path-length increase, and (with
        ``verify``) the smallest safe delay and the makespans, seconds.
    """
    import pandas as pd

    vals = [positive(v, "each safe distance in values")
            for v in np.atleast_1d(np.asarray(values, dtype=object))]
    if not vals:
        raise InputError("values must hold at least one safe distance")
    # check every other parameter once, before the first run
    get_padding(padding), get_direction(direction)
    run_kwargs: dict[str, Any] = dict(
        limit=positive_int(limit, "limit"), k=positive_int(k, "k"), padding=padding,
        direction=direction, alignment=choice(alignment, "alignment", ALIGNMENTS),
        ground=choice(ground, "ground", GROUND_RULES), verify=bool(verify),
        time_model=choice(time_model, "time_model", TIME_MODELS),
        airborne_only=bool(airborne_only))
    swarm = as_swarm(swarm)
    iterator: Iterable[float] = vals
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(vals, desc="safe distance", unit="run")
    columns = [c for c in SWEEP_COLUMNS if verify or c not in _SCHEDULE_COLUMNS]
    rows = []
    for v in iterator:
        rec = run_icdab(swarm.with_safety(safe_distance=v), mode="modified",
                        **run_kwargs).record()
        rows.append({"safe_distance_m": v, **{c: rec[c] for c in columns}})
    return pd.DataFrame(rows).set_index("safe_distance_m")
