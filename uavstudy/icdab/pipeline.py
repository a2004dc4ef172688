"""The whole ICDAB -- detect, avoid, batch, verify -- as one call, and the safe-distance sweep.

Paper sections 3.3 and 4.2 (Tables 8 and 9); :ref:`methods-icdab`. Beyond the
paper, each run also checks its take-off schedule (:mod:`.schedule`) and
compares the greedy batching with DSatur and the clique bound.

Two time models (:mod:`.detection`): avoidance always follows the paper's
rule at the samples (section 3.3.2); the batching, the baseline and the
schedule use ``time_model`` -- by default ``'linear'``, so that "no conflict
inside a batch" and "the schedule is safe" hold in continuous time, for
straight flight between samples. ``time_model='samples'`` is the paper's
reading. Every run reports the detection of its input paths, and the
conflicts left after avoidance, in both models.

Every function here takes its trajectories as a TrajectorySet, a path or an
array (:func:`uavstudy.data.as_trajectories`). Delays and makespans need the
sample times: a bare array without ``times=`` is taken as sampled 1 s apart,
with an :class:`~uavstudy.data.AssumptionWarning`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Iterable

import numpy as np

from .._checks import InputError, choice, positive, positive_int
from .._display import SummaryDisplay
from ..data import TrajectorySet, as_trajectories
from ..data.convert import Trajectories
from .avoidance import (DEFAULT_BUDGET, MODES, AvoidanceResult, _manoeuvre, _paths,
                        avoid_collisions, avoidance_memory, path_lengths)
from .batching import (Batches, baseline_batches, clique_bound, conflict_graph, dsatur_batches,
                       icdab_batches)
from .detection import TIME_MODELS, CollisionReport, detect_collisions, distance_threshold
from .schedule import GROUND_RULES, ScheduleResult, close_points, smallest_safe_delay
from .strategies import ALIGNMENTS, Direction, Padding, get_direction, get_padding

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "ICDABResult",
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


def _batching_record(b: Batches) -> dict:
    return {"method": b.method, "n_batches": b.n_batches, "largest_batch": b.largest,
            "sizes": b.sizes, "free_batch": bool(b.free_batch)}


def _detection_record(d: CollisionReport) -> dict:
    closest = float(d.closest_distances.min()) if d.n_pairs else None
    return {"n_pairs": d.n_pairs, "n_uavs": d.n_uavs, "n_events": d.n_events,
            "list_count": d.list_count, "threshold_m": float(d.threshold),
            "collision_radius_m": float(d.collision_radius),
            "time_model": getattr(d, "time_model", "samples"), "closest_m": closest,
            "pairs": d.pairs.tolist(), "uavs": d.uavs.tolist()}


def _schedule_record(s: ScheduleResult) -> dict:
    return {"delay_s": s.delta, "delay_samples": s.delay_samples,
            "n_pairs": s.verification.n_pairs, "n_events": s.verification.n_events,
            "checked_delay_s": s.checked_delay_samples * s.sample_period, "safe": bool(s.safe),
            "ground": s.ground, "time_model": getattr(s, "time_model", "samples"),
            "takeoff_makespan_s": s.takeoff_makespan, "mission_makespan_s": s.mission_makespan,
            "n_within_batch_pairs": s.within_batch_pairs, "n_pad_conflicts": s.pad_conflicts}


@dataclass(frozen=True, eq=False, repr=False)
class ICDABResult(SummaryDisplay):
    """Everything one ICDAB run found.

    Attributes
    ----------
    trajectories : TrajectorySet
        The input paths.
    detection : CollisionReport
        Collisions of the input paths at the samples (all UAVs take off
        together): the paper's count, and what avoidance works on.
    detection_linear : CollisionReport
        The same in continuous time, for straight flight between samples.
    avoidance : AvoidanceResult
        Avoidance at the samples (the paper's rule); its ``remaining`` are
        the collisions left at the samples.
    remaining_linear : CollisionReport
        Conflicts left after avoidance, over all UAVs, in continuous time.
    batches : Batches
        ICDAB batching after avoidance, in launch order, in ``time_model``.
    baseline : Batches
        The standard baseline: every UAV involved in a collision (in
        ``time_model``), batched without avoidance.
    schedule : ScheduleResult or None
        The smallest safe delay between the ICDAB batches and its check, in
        ``time_model``.
    batching_list : list of int
        The list batched: the avoidance's batching list, plus -- where
        avoidance did not converge -- every UAV still in a collision (in
        ``time_model``). In ``'linear'``, :attr:`Batches.extra_listed` of
        :attr:`batches` adds the UAVs off the list that still conflict in
        continuous time.
    parameters : dict
        Every setting of the run, with the padding's and direction's names
        and configs, the ``time_model`` and ``airborne_only``.
    """

    trajectories: TrajectorySet
    detection: CollisionReport
    avoidance: AvoidanceResult
    batches: Batches
    baseline: Batches
    schedule: ScheduleResult | None
    batching_list: list
    parameters: dict = field(default_factory=dict)
    detection_linear: CollisionReport | None = None
    remaining_linear: CollisionReport | None = None
    # the close points of the avoided paths that the schedule search used (shared by
    # other batchings of the same paths; see .schedule.close_points)
    _points: tuple | None = field(default=None, repr=False)

    @property
    def time_model(self) -> str:
        """The time model of the batching, the baseline and the schedule."""
        return self.parameters.get("time_model", "samples")

    def detection_in(self, time_model: str) -> CollisionReport:
        """Detection of the input paths in ``time_model``."""
        return self.detection if choice(time_model, "time_model", TIME_MODELS) == "samples" \
            else self.detection_linear

    def remaining_in(self, time_model: str) -> CollisionReport:
        """Conflicts left after avoidance, over all UAVs, in ``time_model``."""
        return self.avoidance.remaining if choice(time_model, "time_model", TIME_MODELS) == \
            "samples" else self.remaining_linear

    def batches_in(self, time_model: str, method: str = "greedy") -> Batches:
        """ICDAB batching of this run's list in ``time_model`` (the run's own when it matches).

        ``method='dsatur'`` colours the listed UAVs with DSatur instead.
        """
        time_model = choice(time_model, "time_model", TIME_MODELS)
        if time_model == self.time_model and method == "greedy":
            return self.batches
        listed = self.listed_in(time_model)
        return icdab_batches(self.avoidance.positions, listed,
                             self.parameters["collision_radius"],
                             threshold=self.parameters["threshold"], time_model=time_model,
                             method=method, airborne_only=self.parameters["airborne_only"],
                             report=self.remaining_in(time_model))

    def listed_in(self, time_model: str) -> list:
        """The list that ICDAB batching takes in ``time_model`` (see :attr:`batching_list`)."""
        listed = list(self.avoidance.batching_list)
        if not self.avoidance.converged:
            on = set(listed)
            listed += [int(u) for u in self.remaining_in(time_model).uavs if int(u) not in on]
        return listed

    def baseline_in(self, time_model: str) -> Batches:
        """The standard baseline in ``time_model`` (the run's own when it matches)."""
        time_model = choice(time_model, "time_model", TIME_MODELS)
        if time_model == self.time_model:
            return self.baseline
        return baseline_batches(self.trajectories.positions, self.parameters["collision_radius"],
                                threshold=self.parameters["threshold"],
                                report=self.detection_in(time_model), time_model=time_model)

    def after_avoidance(self) -> TrajectorySet:
        """The paths after avoidance, as a TrajectorySet with the run's parameters."""
        return self.trajectories.with_positions(
            self.avoidance.positions, icdab={k: v for k, v in self.parameters.items()})

    def path_increase(self) -> np.ndarray:
        """Path-length increase that avoidance caused, metres per UAV."""
        return path_lengths(self.avoidance.positions) - path_lengths(self.trajectories.positions)

    def record(self) -> dict:
        """The run in one flat row: counts, batches, the schedule and the path increase.

        Keys: the parameters (``collision_radius``, ``safe_distance``,
        ``threshold``, ``mode``, ``limit``, ``k``, ``padding``, ``direction``,
        ``alignment``, ``ground``, ``time_model``, ``airborne_only``), then
        ``n_uavs``, the detection at the samples (``n_pairs``,
        ``n_colliding_uavs``, ``n_events``, ``list_count``) and in continuous
        time (``n_pairs_linear``, ``n_colliding_uavs_linear``), the avoidance
        (``converged``, ``n_manipulations``, ``n_uavs_manipulated``,
        ``n_remaining_pairs``, ``n_remaining_uavs``, ``n_remaining_events``
        at the samples, ``n_remaining_pairs_linear``,
        ``n_remaining_uavs_linear`` in continuous time, ``n_new_pairs``:
        pairs after avoidance that did not collide before, at the samples,
        ``n_cascade_manipulations``), the batching in ``time_model``
        (``n_listed_uavs``, ``n_extra_listed``, ``n_batches``,
        ``largest_batch``, ``baseline_n_batches``, ``baseline_largest_batch``),
        the schedule in ``time_model`` (``safe``, ``delay_s``,
        ``takeoff_makespan_s``, ``mission_makespan_s``; NaN without
        verification or without a safe delay) and ``path_increase_mean_m``,
        ``path_increase_max_m``.
        """
        p = self.parameters
        det, av, sch = self.detection, self.avoidance, self.schedule
        before = {tuple(x) for x in det.pairs.tolist()}
        after = {tuple(x) for x in av.remaining.pairs.tolist()}
        inc = self.path_increase()
        nan = math.nan
        delta = makespan = mission = nan
        if sch is not None and sch.delta is not None:
            delta, makespan = float(sch.delta), float(sch.takeoff_makespan or 0.0)
            mission = float(sch.mission_makespan or 0.0)
        lin, rem_lin = self.detection_linear, self.remaining_linear
        return {
            **{key: p[key] for key in ("collision_radius", "safe_distance", "threshold", "mode",
                                       "limit", "k", "padding", "direction", "alignment",
                                       "ground", "time_model", "airborne_only")},
            "n_uavs": self.trajectories.n_uavs,
            "n_pairs": det.n_pairs, "n_colliding_uavs": det.n_uavs, "n_events": det.n_events,
            "list_count": det.list_count,
            "n_pairs_linear": lin.n_pairs, "n_colliding_uavs_linear": lin.n_uavs,
            "converged": bool(av.converged), "n_manipulations": av.total_manipulations,
            "n_uavs_manipulated": int(np.count_nonzero(av.manipulations)),
            "n_remaining_pairs": av.remaining.n_pairs, "n_remaining_uavs": av.remaining.n_uavs,
            "n_remaining_events": av.remaining.n_events,
            "n_remaining_pairs_linear": rem_lin.n_pairs,
            "n_remaining_uavs_linear": rem_lin.n_uavs, "n_new_pairs": len(after - before),
            "n_cascade_manipulations": cascade_manipulations(self),
            "n_listed_uavs": len(self.batching_list),
            "n_extra_listed": len(self.batches.extra_listed), "n_batches": self.batches.n_batches,
            "largest_batch": self.batches.largest, "baseline_n_batches": self.baseline.n_batches,
            "baseline_largest_batch": self.baseline.largest,
            "safe": bool(sch.safe) if sch is not None else None,
            "delay_s": delta, "takeoff_makespan_s": makespan, "mission_makespan_s": mission,
            "path_increase_mean_m": float(inc.mean()), "path_increase_max_m": float(inc.max()),
        }

    def to_frame(self) -> "pd.DataFrame":
        """A one-row table of :meth:`record`."""
        import pandas as pd

        return pd.DataFrame([self.record()])

    def _display_items(self) -> list:
        av, sch = self.avoidance, self.schedule
        items = [("n_uavs", self.trajectories.n_uavs), ("n_pairs", self.detection.n_pairs),
                 ("n_pairs_linear", self.detection_linear.n_pairs),
                 ("time_model", self.time_model),
                 ("padding", self.parameters.get("padding")),
                 ("direction", self.parameters.get("direction")),
                 ("n_manipulations", av.total_manipulations),
                 ("n_listed_uavs", len(self.batching_list)),
                 ("n_batches", self.batches.n_batches), ("largest_batch", self.batches.largest),
                 ("baseline_n_batches", self.baseline.n_batches)]
        if sch is not None:
            items.append(("delay_s", sch.delta if sch.delta is not None else "none found"))
        return items

    def summary(self) -> dict:
        """The JSON record the command line prints (keys: ``book/json_records.md``)."""
        inc = self.path_increase()
        moved = self.avoidance.manipulations > 0
        batching = _batching_record(self.batches)
        batching["time_model"] = self.batches.time_model
        batching["batched_uavs"] = [int(u) for u in self.batching_list]
        batching["n_batched_uavs"] = len(self.batching_list)
        batching["extra_listed"] = [int(u) for u in self.batches.extra_listed]
        batching["n_extra_listed"] = len(self.batches.extra_listed)
        baseline = _batching_record(self.baseline)
        baseline["time_model"] = self.baseline.time_model
        avoidance = self.avoidance.summary()
        avoidance["n_remaining_pairs_linear"] = self.remaining_linear.n_pairs
        avoidance["n_remaining_uavs_linear"] = self.remaining_linear.n_uavs
        return {
            "parameters": self.parameters,
            "n_uavs": self.trajectories.n_uavs,
            "n_samples": self.trajectories.n_samples,
            "detection": _detection_record(self.detection),
            "detection_linear": _detection_record(self.detection_linear),
            "avoidance": avoidance,
            "path_increase_m": {
                "mean": float(inc.mean()),
                "max": float(inc.max()),
                "mean_manipulated": float(inc[moved].mean()) if moved.any() else 0.0,
            },
            "batching": batching,
            "baseline_batching": baseline,
            "verification": None if self.schedule is None else _schedule_record(self.schedule),
        }


def icdab_memory(n_uavs: int, n_samples: int) -> int:
    """Bytes one ICDAB run on a swarm of this size needs at least.

    Avoidance (:func:`~uavstudy.icdab.avoidance.avoidance_memory`) plus the
    schedule's search, which lays every UAV on one clock several samples long:
    a lower bound of ten copies of the positions in all.
    """
    return avoidance_memory(n_uavs, n_samples) + 5 * n_uavs * n_samples * 3 * 8


def _strategies(padding: Any, direction: Any) -> tuple[Padding, Direction]:
    return get_padding(padding), get_direction(direction)


def run_icdab(data: Trajectories, collision_radius: float = 0.5, safe_distance: float = 0.5, *,
              limit: int = 10, mode: str = "modified", k: int = 5,
              padding: str | Padding = "triangle", direction: str | Direction = "z",
              alignment: str = "centred", threshold: float | None = None,
              ground: str = "absent", budget: int = DEFAULT_BUDGET, verify: bool = True,
              max_delay: float | None = None, time_model: str = "linear",
              airborne_only: bool = False, times: Any = None,
              _detections: tuple | None = None) -> ICDABResult:
    """Run the whole ICDAB: detect, avoid, batch, verify.

    Paper section 3.3 (and the Table 8 comparison with the standard
    baseline). Every parameter is checked first, so bad input fails before any
    work is done. Avoidance checks collisions at the samples (the paper's
    rule, section 3.3.2); the batching, the baseline and the schedule use
    ``time_model``.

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
    padding : str or Padding
        ``'triangle'`` (the paper's padding array, the default), ``'smooth'``
        (the flyable lift of :mod:`.smooth`), another registered name, or an
        instance (:mod:`uavstudy.icdab.strategies`).
    direction : str or Direction
        ``'z'`` (the paper), ``'away'``, another registered name, or an instance.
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
    time_model : {'linear', 'samples'}
        Of the batching, the baseline and the schedule: ``'linear'`` (the
        default) makes "no conflict inside a batch" and "the schedule is
        safe" hold in continuous time, for straight flight between samples;
        ``'samples'`` is the paper's reading, at the samples only.
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of every
        check (:func:`.detection.airborne_mask`): a labelled sensitivity case,
        beyond the paper (needs ``ground='absent'``).
    times : array_like, shape (n_samples,), optional
        Sample times of a bare array, seconds. Without them a bare array is
        taken as sampled 1 s apart (with an AssumptionWarning).

    Returns
    -------
    ICDABResult

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> r = run_icdab(generate_swarm(40, seed=3), verify=False)
    >>> sum(r.batches.sizes), r.parameters["padding"], r.batches.time_model
    (40, 'triangle', 'linear')
    """
    radius = positive(collision_radius, "collision_radius")
    safe = positive(safe_distance, "safe_distance")
    limit = positive_int(limit, "limit")
    k = positive_int(k, "k")
    budget = positive_int(budget, "budget")
    mode = choice(mode, "mode", MODES)
    pad, way = _strategies(padding, direction)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    ground = choice(ground, "ground", GROUND_RULES)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    air = bool(airborne_only)
    if air and ground == "present":
        raise InputError("airborne_only leaves the pads out of the checks; it needs "
                         "ground='absent' (a UAV waiting on its pad is not airborne)")
    thr = distance_threshold(radius, threshold)
    swarm = as_trajectories(data, times=times)
    from .._memory import require_memory

    require_memory(icdab_memory(swarm.n_uavs, swarm.n_samples),
                   f"ICDAB on {swarm.n_uavs} UAVs x {swarm.n_samples} samples")

    if _detections is not None:  # another run's detections of the same paths and settings
        detection, detection_linear = _detections
    else:
        detection = detect_collisions(swarm.positions, radius, threshold=thr, airborne_only=air)
        detection_linear = detect_collisions(swarm.positions, radius, threshold=thr,
                                             time_model="linear", airborne_only=air)
    avoidance = avoid_collisions(swarm, radius, safe, mode=mode, limit=limit, k=k,
                                 padding=padding, direction=direction, alignment=alignment,
                                 threshold=thr, budget=budget, airborne_only=air,
                                 _shared={"before": detection})
    remaining_linear = detect_collisions(avoidance.positions, radius, threshold=thr,
                                         time_model="linear", airborne_only=air)
    remaining = avoidance.remaining if time_model == "samples" else remaining_linear
    listed = list(avoidance.batching_list)
    if not avoidance.converged:
        # UAVs still colliding off the list are batched too, so every batch is safe
        on = set(listed)
        listed += [int(u) for u in remaining.uavs if int(u) not in on]
    batches = icdab_batches(avoidance.positions, listed, radius, threshold=thr,
                            time_model=time_model, airborne_only=air, report=remaining)
    report = detection if time_model == "samples" else detection_linear
    baseline = baseline_batches(swarm.positions, radius, threshold=thr, report=report,
                                time_model=time_model)
    schedule = points = None
    if verify:
        points = close_points(avoidance.positions, thr)
        schedule = smallest_safe_delay(avoidance.positions, batches, swarm.times, radius,
                                       threshold=thr, ground=ground, max_delay=max_delay,
                                       time_model=time_model, airborne_only=air,
                                       report=remaining_linear, _points=points)
    params = {"collision_radius": radius, "safe_distance": safe, "threshold": thr,
              "limit": limit if mode == "modified" else None, "mode": mode, "k": k,
              "padding": avoidance.parameters["padding"],
              "padding_config": avoidance.parameters["padding_config"],
              "direction": avoidance.parameters["direction"],
              "direction_config": avoidance.parameters["direction_config"],
              "alignment": alignment, "ground": ground,
              "budget": budget if mode == "standard" else None, "time_model": time_model,
              "airborne_only": air}
    return ICDABResult(trajectories=swarm, detection=detection, avoidance=avoidance,
                       batches=batches, baseline=baseline, schedule=schedule,
                       batching_list=listed, parameters=params,
                       detection_linear=detection_linear, remaining_linear=remaining_linear,
                       _points=points)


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


def cascade_example(data: Trajectories, collision_radius: float = 0.5, small: float = 0.5,
                    large: float = 2.9, *, k: int = 5, padding: str | Padding = "triangle",
                    direction: str | Direction = "z", alignment: str = "centred",
                    threshold: float | None = None, time_model: str = "samples",
                    times: Any = None) -> dict | None:
    """One lift that clears UAV2 and, with a large safe distance only, runs into UAV3.

    The paper's figure A/B and its sentence: a lift of UAV1 clears UAV2; a
    larger lift (a larger safe distance) clears it too but brings UAV1 into
    UAV3, which was not on a collision course with it. On the unchanged
    paths, for each colliding pair (UAV1, UAV2) in order, UAV1 is moved once
    at their first colliding sample with the ``small`` and with the ``large``
    safe distance. The first pair is returned for which

    * after either lift UAV1 and UAV2 no longer collide anywhere (at every
      sample, or in continuous time with ``time_model='linear'``), and
    * the large lift brings UAV1 into a UAV it did not collide with before
      (UAV3), while the small one does not.

    Parameters
    ----------
    data : TrajectorySet, path or array_like (n_uavs, n_samples, 3)
    collision_radius : float
        ``R``, metres.
    small, large : float
        The two safe distances, metres (> 0).
    k, padding, direction, alignment, threshold, times
        As :func:`avoid_collisions`.
    time_model : {'samples', 'linear'}
        Where "collide" is checked: at the samples (the paper's avoidance
        rule) or in continuous time, for straight flight between samples.

    Returns
    -------
    dict or None
        ``uav1, uav2, uav3, sample``, the paths after each single lift
        (``small_positions``, ``large_positions``) and the closest approaches
        after them (``small_uav2_m``, ``large_uav2_m``, ``large_uav3_m``,
        metres); None when no pair shows it.
    """
    radius = positive(collision_radius, "collision_radius")
    heights = {"small": 2.0 * radius + positive(small, "small"),
               "large": 2.0 * radius + positive(large, "large")}
    k = positive_int(k, "k")
    pad, way = _strategies(padding, direction)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    thr = distance_threshold(radius, threshold)
    pos, clock = _paths(data, times, pad.needs_times)
    pad = pad.prepare(pos, clock, limit=1, vertical=way.vertical)
    report = detect_collisions(pos, radius, threshold=thr, time_model=time_model)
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
    from .continuous import _closest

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


def sweep_safe_distance(data: Trajectories, values: Iterable[float],
                        collision_radius: float = 0.5, *, limit: int = 10, k: int = 5,
                        padding: str | Padding = "triangle", direction: str | Direction = "z",
                        alignment: str = "centred", threshold: float | None = None,
                        ground: str = "absent", verify: bool = True, progress: bool = False,
                        time_model: str = "linear", airborne_only: bool = False,
                        times: Any = None) -> "pd.DataFrame":
    """ICDAB (modified mode) at every safe distance in ``values`` (the paper's Table 9).

    Parameters
    ----------
    data : TrajectorySet, path or array
    values : sequence of float
        Safe distances, metres (each > 0).
    collision_radius, limit, k, padding, direction, alignment, threshold, ground, verify
        As :func:`run_icdab`.
    time_model, airborne_only, times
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
    _strategies(padding, direction)
    run_kwargs: dict[str, Any] = dict(limit=positive_int(limit, "limit"), k=positive_int(k, "k"),
                      padding=padding, direction=direction,
                      alignment=choice(alignment, "alignment", ALIGNMENTS),
                      threshold=distance_threshold(collision_radius, threshold),
                      ground=choice(ground, "ground", GROUND_RULES), verify=bool(verify),
                      time_model=choice(time_model, "time_model", TIME_MODELS),
                      airborne_only=bool(airborne_only))
    swarm = as_trajectories(data, times=times)
    iterator: Iterable[float] = vals
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(vals, desc="safe distance", unit="run")
    columns = [c for c in SWEEP_COLUMNS if verify or c not in _SCHEDULE_COLUMNS]
    rows = []
    for v in iterator:
        rec = run_icdab(swarm, collision_radius, v, mode="modified", **run_kwargs).record()
        rows.append({"safe_distance_m": v, **{c: rec[c] for c in columns}})
    return pd.DataFrame(rows).set_index("safe_distance_m")
