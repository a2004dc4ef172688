"""The whole ICDAB -- detect, avoid, batch, verify -- as one call, and the safe-distance sweep.

Paper sections 3.3 and 4.2 (Tables 8 and 9); SPEC section 3. Beyond the
paper, each run also checks its take-off schedule (:mod:`.schedule`) and
compares the greedy batching with DSatur and the clique bound.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import InputError, choice, finite_array, positive, positive_int
from ..data import TrajectorySet, as_trajectories
from .avoidance import (ALIGNMENTS, DEFAULT_BUDGET, DIRECTIONS, MODES, AvoidanceResult,
                        avoid_collisions, path_lengths)
from .batching import (Batches, baseline_batches, clique_bound, conflict_graph, dsatur_batches,
                       icdab_batches)
from .detection import CollisionReport, detect_collisions, distance_threshold
from .schedule import GROUND_RULES, ScheduleResult, smallest_safe_delay

__all__ = [
    "ICDABResult",
    "batching_bounds",
    "cascade_example",
    "cascade_manipulations",
    "run_icdab",
    "sweep_safe_distance",
]


@dataclass(frozen=True, eq=False)
class ICDABResult:
    """Everything one ICDAB run found.

    Attributes
    ----------
    trajectories : TrajectorySet
        The input paths.
    detection : CollisionReport
        Collisions of the input paths (all UAVs take off together).
    avoidance : AvoidanceResult
    batches : Batches
        ICDAB batching after avoidance, in launch order.
    baseline : Batches
        The standard baseline: every UAV involved in a collision, batched
        without avoidance.
    schedule : ScheduleResult or None
        The smallest safe delay between the ICDAB batches and its check.
    batching_list : list of int
        The list batched: the avoidance's batching list, plus -- where
        avoidance did not converge -- every UAV still in a collision.
    parameters : dict
    """

    trajectories: TrajectorySet
    detection: CollisionReport
    avoidance: AvoidanceResult
    batches: Batches
    baseline: Batches
    schedule: ScheduleResult | None
    batching_list: list
    parameters: dict = field(default_factory=dict)

    def after_avoidance(self) -> TrajectorySet:
        """The paths after avoidance, as a TrajectorySet with the run's parameters."""
        return self.trajectories.with_positions(
            self.avoidance.positions, icdab={k: v for k, v in self.parameters.items()})

    def path_increase(self) -> np.ndarray:
        """Path-length increase that avoidance caused, metres per UAV."""
        return path_lengths(self.avoidance.positions) - path_lengths(self.trajectories.positions)

    def summary(self) -> dict:
        """The JSON record the command line prints."""
        inc = self.path_increase()
        moved = self.avoidance.manipulations > 0
        det = self.detection
        av = self.avoidance.summary()
        av["batching_list"] = [int(u) for u in self.batching_list]
        av["avoidance_batching_list"] = [int(u) for u in self.avoidance.batching_list]
        return {
            "parameters": self.parameters,
            "n_uavs": self.trajectories.n_uavs,
            "detection": {"pairs": det.n_pairs, "uavs": det.n_uavs, "events": det.n_events,
                          "list_count": det.list_count, "threshold": det.threshold},
            "avoidance": av,
            "path_increase": {
                "mean": float(inc.mean()),
                "max": float(inc.max()),
                "mean_manipulated": float(inc[moved].mean()) if moved.any() else 0.0,
            },
            "batching": self.batches.summary(),
            "baseline_batching": self.baseline.summary(),
            "verification": None if self.schedule is None else self.schedule.summary(),
        }


def run_icdab(data, collision_radius: float = 0.5, safe_distance: float = 0.5, *,
              limit: int = 10, mode: str = "modified", k: int = 5, direction: str = "z",
              alignment: str = "centred", threshold: float | None = None,
              ground: str = "absent", budget: int = DEFAULT_BUDGET, verify: bool = True,
              max_delay: float | None = None) -> ICDABResult:
    """Run the whole ICDAB: detect, avoid, batch, verify.

    Paper section 3.3 (and the Table 8 comparison with the standard
    baseline). Every parameter is checked first, so bad input fails before any
    work is done.

    Parameters
    ----------
    data : TrajectorySet, path or array_like (n_uavs, n_samples, 3)
    collision_radius : float
        ``R``, metres (> 0; paper 0.5).
    safe_distance : float
        Metres (> 0; paper 0.5).
    limit : int
        Manipulations per UAV, modified mode (>= 1; paper 10).
    mode : {'modified', 'standard'}
    k : int
        Half-width of the padding window (>= 1; authors 5).
    direction : {'z', 'away'}
    alignment : {'centred', 'as_coded'}
    threshold : float, optional
        Distance threshold (default ``2R``).
    ground : {'present', 'absent'}
        What a UAV is before its launch and after landing (see :mod:`.schedule`).
    budget : int
        Manipulation budget of the standard mode.
    verify : bool
        Search and check the take-off schedule.
    max_delay : float, optional
        Largest inter-batch delay searched, seconds.

    Returns
    -------
    ICDABResult

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> r = run_icdab(generate_swarm(40, seed=3), verify=False)
    >>> sum(r.batches.sizes)
    40
    """
    radius = positive(collision_radius, "collision_radius")
    safe = positive(safe_distance, "safe_distance")
    limit = positive_int(limit, "limit")
    k = positive_int(k, "k")
    budget = positive_int(budget, "budget")
    mode = choice(mode, "mode", MODES)
    direction = choice(direction, "direction", DIRECTIONS)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    ground = choice(ground, "ground", GROUND_RULES)
    thr = distance_threshold(radius, threshold)
    swarm = as_trajectories(data)

    detection = detect_collisions(swarm.positions, radius, threshold=thr)
    avoidance = avoid_collisions(swarm.positions, radius, safe, mode=mode, limit=limit, k=k,
                                 direction=direction, alignment=alignment, threshold=thr,
                                 budget=budget)
    listed = list(avoidance.batching_list)
    if not avoidance.converged:
        # UAVs still colliding off the list are batched too, so every batch is safe
        on = set(listed)
        listed += [int(u) for u in avoidance.remaining.uavs if int(u) not in on]
    batches = icdab_batches(avoidance.positions, listed, radius, threshold=thr)
    baseline = baseline_batches(swarm.positions, radius, threshold=thr, report=detection)
    schedule = None
    if verify:
        schedule = smallest_safe_delay(avoidance.positions, batches, swarm.times, radius,
                                       threshold=thr, ground=ground, max_delay=max_delay)
    params = {"collision_radius": radius, "safe_distance": safe, "threshold": thr,
              "limit": limit if mode == "modified" else None, "mode": mode, "k": k,
              "direction": direction, "alignment": alignment, "ground": ground,
              "budget": budget if mode == "standard" else None}
    return ICDABResult(trajectories=swarm, detection=detection, avoidance=avoidance,
                       batches=batches, baseline=baseline, schedule=schedule,
                       batching_list=listed, parameters=params)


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


def cascade_manipulations(result: ICDABResult) -> int:
    """Manipulations made against a UAV that the mover did not collide with at first.

    The paper's figure A/B: lifting UAV1 away from UAV2 can bring it into
    UAV3, which was not on a collision course with it; these are the
    manipulations such knock-on collisions cost.
    """
    before = {tuple(p) for p in result.detection.pairs.tolist()}
    log = result.avoidance.log
    return int(sum((min(a, b), max(a, b)) not in before for a, b, _ in log.tolist()))


def cascade_example(data, collision_radius: float = 0.5, small: float = 0.5, large: float = 2.9, *,
                    k: int = 5, alignment: str = "centred", threshold: float | None = None):
    """One manoeuvre that clears UAV2 but runs into UAV3 with a large safe distance only.

    The paper's figure A/B. On the unchanged paths, for each colliding pair
    (UAV1, UAV2) in order, UAV1 is lifted once at their first colliding sample
    with the ``small`` and with the ``large`` safe distance. The first pair for
    which the large lift brings UAV1 into a UAV it did not collide with before
    (UAV3), while the small lift does not, is returned.

    Returns
    -------
    dict or None
        ``uav1, uav2, uav3, sample`` and the paths after each single lift
        (``small_positions``, ``large_positions``); None when no pair shows it.
    """
    from .avoidance import apply_padding, padding_array

    swarm = as_trajectories(data)
    pos = swarm.positions
    thr = distance_threshold(collision_radius, threshold)
    report = detect_collisions(pos, collision_radius, threshold=thr)
    adj = report.adjacency()
    last = pos.shape[1] - 1
    pads = {name: padding_array(collision_radius, sd, k) for name, sd in (("small", small), ("large", large))}

    def partners(p, u):
        d = p - p[u]
        hit = (d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]) < thr * thr
        hit[u] = False
        return set(np.flatnonzero(hit.any(axis=1)).tolist())

    for (u1, u2), w in zip(report.pairs.tolist(), report.first_samples().tolist()):
        if not k < w < last - k:
            continue
        after = {}
        for name, pad in pads.items():
            p = np.array(pos, copy=True)
            apply_padding(p, u1, u2, w, pad, k, alignment, "z")
            after[name] = p
        new_small = partners(after["small"], u1) - adj[u1]
        new_large = partners(after["large"], u1) - adj[u1]
        if new_large and not new_small:
            return {"uav1": u1, "uav2": u2, "uav3": min(new_large), "sample": w,
                    "small_positions": after["small"], "large_positions": after["large"]}
    return None


def sweep_safe_distance(data, values, collision_radius: float = 0.5, *, limit: int = 10,
                        k: int = 5, direction: str = "z", alignment: str = "centred",
                        threshold: float | None = None, ground: str = "absent",
                        verify: bool = True, progress: bool = False):
    """ICDAB (modified mode) at every safe distance in ``values`` (the paper's Table 9).

    Parameters
    ----------
    data : TrajectorySet, path or array
    values : sequence of float
        Safe distances, metres (each > 0).
    collision_radius, limit, k, direction, alignment, threshold, ground, verify
        As :func:`run_icdab`.
    progress : bool
        Show a tqdm progress bar on standard error.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``safe_distance``: remaining pairs, UAVs and events after
        avoidance, batching-list length, batches, largest batch, manipulations,
        pairs created by avoidance, path-length increase, and (with ``verify``)
        the smallest safe delay.
    """
    import pandas as pd

    vals = [positive(v, "safe distance") for v in np.atleast_1d(np.asarray(values, dtype=object))]
    if not vals:
        raise InputError("give at least one safe distance")
    # check every other parameter once, before the first run
    run_kwargs = dict(limit=positive_int(limit, "limit"), k=positive_int(k, "k"),
                      direction=choice(direction, "direction", DIRECTIONS),
                      alignment=choice(alignment, "alignment", ALIGNMENTS),
                      threshold=distance_threshold(collision_radius, threshold),
                      ground=choice(ground, "ground", GROUND_RULES), verify=bool(verify))
    swarm = as_trajectories(data)
    iterator = vals
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(vals, desc="safe distance", unit="run")
    rows = []
    for v in iterator:
        r = run_icdab(swarm, collision_radius, v, mode="modified", **run_kwargs)
        before = {tuple(p) for p in r.detection.pairs.tolist()}
        after = {tuple(p) for p in r.avoidance.remaining.pairs.tolist()}
        inc = r.path_increase()
        row = {
            "safe_distance": v,
            "remaining_pairs": r.avoidance.remaining.n_pairs,
            "remaining_uavs": r.avoidance.remaining.n_uavs,
            "remaining_events": r.avoidance.remaining.n_events,
            "batching_list": len(r.batching_list),
            "batches": r.batches.n_batches,
            "largest_batch": r.batches.largest,
            "manipulations": r.avoidance.total_manipulations,
            "new_pairs": len(after - before),
            "cascade_manipulations": cascade_manipulations(r),
            "path_increase_mean": float(inc.mean()),
            "path_increase_max": float(inc.max()),
        }
        if verify:
            row["delta"] = np.nan if r.schedule.delta is None else r.schedule.delta
            row["takeoff_makespan"] = (np.nan if r.schedule.delta is None
                                       else r.schedule.takeoff_makespan)
        rows.append(row)
    return pd.DataFrame(rows).set_index("safe_distance")
