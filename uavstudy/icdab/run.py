"""One ICDAB run -- detect, avoid, batch, verify -- and its result, in either time model.

Paper sections 3.3 and 4.2 (Table 8); :ref:`methods-icdab`. Beyond the
paper, each run also checks its take-off schedule (:mod:`.schedule`).

Two time models (:mod:`.safety`): avoidance always follows the paper's rule
at the samples (section 3.3.2); the batching, the baseline and the schedule
use ``time_model`` -- by default ``'linear'``, so that "no conflict inside a
batch" and "the schedule is safe" hold in continuous time, for straight
flight between samples. ``time_model='samples'`` is the paper's reading.
Every run reports the detection of its input paths, and the conflicts left
after avoidance, in both models, and :meth:`ICDABResult.view` reads the
whole run in either.

The run takes a :class:`~uavstudy.icdab.Swarm` (or trajectories, made into
one with the paper's safety parameters): its conflicts, before and after
avoidance, are found once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import InputError, choice, positive_int
from .._display import SummaryDisplay
from ..data import TrajectorySet
from ..data.convert import Trajectories
from ..paper import MANIPULATION_LIMIT, PADDING_HALF_WIDTH
from .swarm import as_swarm
from .avoidance import (DEFAULT_BUDGET, MODES, AvoidanceResult, avoid_collisions,
                        avoidance_memory, path_lengths)
from .batching import Batches, baseline_batches, icdab_batches
from .report import CollisionReport
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .schedule import GROUND_RULES, ScheduleResult, smallest_safe_delay
from .strategies import ALIGNMENTS, Direction, Padding, get_direction, get_padding
from .swarm import Swarm

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["ICDABResult", "ICDABView", "cascade_manipulations", "icdab_memory", "knock_on",
           "run_icdab"]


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
    swarm : Swarm
        The swarm of the input paths (its conflicts, found once); the swarm
        after avoidance is ``avoidance.swarm``.

    The run in the other time model than its own is :meth:`view`.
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
    swarm: Any = None

    @property
    def time_model(self) -> str:
        """The time model of the batching, the baseline and the schedule."""
        return self.parameters.get("time_model", "samples")

    def view(self, time_model: str) -> "ICDABView":
        """The run read in ``time_model``: its detections, its batching list, batches, baseline.

        ``'samples'`` is the paper's reading, ``'linear'`` continuous time;
        in the run's own time model the batches and the baseline are the
        run's, in the other they are made from the same avoidance.

        Examples
        --------
        >>> from uavstudy.data import generate_swarm
        >>> r = run_icdab(generate_swarm(40, seed=3), verify=False)
        >>> r.view("linear").batches is r.batches, r.view("samples").time_model
        (True, 'samples')
        """
        return ICDABView(self, choice(time_model, "time_model", TIME_MODELS))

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


class ICDABView:
    """One ICDAB run read in one time model (:meth:`ICDABResult.view`).

    Attributes
    ----------
    time_model : {'samples', 'linear'}
    detection : CollisionReport
        Conflicts of the input paths (all UAVs taking off together).
    remaining : CollisionReport
        Conflicts left after avoidance, over all UAVs.
    listed : list of int
        The list ICDAB batching takes: the avoidance's batching list, plus --
        where avoidance did not converge -- every UAV still in a conflict.
    batches : Batches
        ICDAB batching of that list, greedy (the run's own in its model).
    dsatur_batches : Batches
        The same list coloured with DSatur.
    baseline : Batches
        The standard baseline (the run's own in its model).
    """

    def __init__(self, result: ICDABResult, time_model: str) -> None:
        self._result, self.time_model = result, time_model
        self._made: dict = {}

    def _air(self) -> bool:
        return bool(self._result.parameters.get("airborne_only", False))

    @property
    def detection(self) -> CollisionReport:
        r = self._result
        return r.detection if self.time_model == "samples" else r.detection_linear

    @property
    def remaining(self) -> CollisionReport:
        r = self._result
        return r.avoidance.remaining if self.time_model == "samples" else r.remaining_linear

    @property
    def listed(self) -> list:
        listed = list(self._result.avoidance.batching_list)
        if not self._result.avoidance.converged:
            on = set(listed)
            listed += [int(u) for u in self.remaining.uavs if int(u) not in on]
        return listed

    def _batches(self, method: str) -> Batches:
        r = self._result
        if self.time_model == r.time_model and method == "greedy":
            return r.batches
        if method not in self._made:
            self._made[method] = icdab_batches(r.avoidance.swarm, self.listed,
                                               time_model=self.time_model, method=method,
                                               airborne_only=self._air())
        return self._made[method]

    @property
    def batches(self) -> Batches:
        return self._batches("greedy")

    @property
    def dsatur_batches(self) -> Batches:
        return self._batches("dsatur")

    @property
    def baseline(self) -> Batches:
        r = self._result
        if self.time_model == r.time_model:
            return r.baseline
        if "baseline" not in self._made:
            self._made["baseline"] = baseline_batches(r.swarm, time_model=self.time_model,
                                                      airborne_only=self._air())
        return self._made["baseline"]


def icdab_memory(n_uavs: int, n_samples: int) -> int:
    """Bytes one ICDAB run on a swarm of this size needs at least.

    Avoidance (:func:`~uavstudy.icdab.avoidance.avoidance_memory`) plus the
    schedule's search, which lays every UAV on one clock several samples long:
    a lower bound of ten copies of the positions in all.
    """
    return avoidance_memory(n_uavs, n_samples) + 5 * n_uavs * n_samples * 3 * 8


def run_icdab(swarm: Swarm | Trajectories, *, limit: int = MANIPULATION_LIMIT,
              mode: str = "modified", k: int = PADDING_HALF_WIDTH,
              padding: str | Padding = "triangle", direction: str | Direction = "z",
              alignment: str = "centred", ground: str = "absent", budget: int = DEFAULT_BUDGET,
              verify: bool = True, max_delay: float | None = None,
              time_model: str = DEFAULT_TIME_MODEL, airborne_only: bool = False) -> ICDABResult:
    """Run the whole ICDAB: detect, avoid, batch, verify.

    Paper section 3.3 (and the Table 8 comparison with the standard
    baseline). Every parameter is checked first, so bad input fails before any
    work is done. Avoidance checks collisions at the samples (the paper's
    rule, section 3.3.2); the batching, the baseline and the schedule use
    ``time_model``.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths with their safety parameters (``R``, safe distance,
        threshold; :class:`~uavstudy.icdab.Swarm`), or trajectories with the
        paper's. A bare array without a clock is taken as sampled 1 s apart
        (with an AssumptionWarning).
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
        default, :mod:`.safety`) makes "no conflict inside a batch" and "the
        schedule is safe" hold in continuous time, for straight flight
        between samples; ``'samples'`` is the paper's reading, at the samples
        only.
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out of every
        check (:func:`.detection.airborne_mask`): a labelled sensitivity case,
        beyond the paper (needs ``ground='absent'``).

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
    swarm = as_swarm(swarm)
    limit = positive_int(limit, "limit")
    k = positive_int(k, "k")
    budget = positive_int(budget, "budget")
    mode = choice(mode, "mode", MODES)
    get_padding(padding), get_direction(direction)
    alignment = choice(alignment, "alignment", ALIGNMENTS)
    ground = choice(ground, "ground", GROUND_RULES)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    air = bool(airborne_only)
    if air and ground == "present":
        raise InputError("airborne_only leaves the pads out of the checks; it needs "
                         "ground='absent' (a UAV waiting on its pad is not airborne)")
    trajectories = swarm.trajectories
    from .._memory import require_memory

    require_memory(icdab_memory(swarm.n_uavs, swarm.n_samples),
                   f"ICDAB on {swarm.n_uavs} UAVs x {swarm.n_samples} samples")

    detection = swarm.conflicts("samples", airborne_only=air)
    detection_linear = swarm.conflicts("linear", airborne_only=air)
    avoidance = avoid_collisions(swarm, mode=mode, limit=limit, k=k, padding=padding,
                                 direction=direction, alignment=alignment, budget=budget,
                                 airborne_only=air)
    after = avoidance.swarm
    remaining_linear = after.conflicts("linear", airborne_only=air)
    remaining = avoidance.remaining if time_model == "samples" else remaining_linear
    listed = list(avoidance.batching_list)
    if not avoidance.converged:
        # UAVs still colliding off the list are batched too, so every batch is safe
        on = set(listed)
        listed += [int(u) for u in remaining.uavs if int(u) not in on]
    batches = icdab_batches(after, listed, time_model=time_model, airborne_only=air)
    baseline = baseline_batches(swarm, time_model=time_model, airborne_only=air)
    schedule = None
    if verify:
        schedule = smallest_safe_delay(after, batches, ground=ground, max_delay=max_delay,
                                       time_model=time_model, airborne_only=air)
    safety = swarm.safety
    params = {"collision_radius": safety.collision_radius,
              "safe_distance": safety.safe_distance, "threshold": swarm.threshold,
              "limit": limit if mode == "modified" else None, "mode": mode, "k": k,
              "padding": avoidance.parameters["padding"],
              "padding_config": avoidance.parameters["padding_config"],
              "direction": avoidance.parameters["direction"],
              "direction_config": avoidance.parameters["direction_config"],
              "alignment": alignment, "ground": ground,
              "budget": budget if mode == "standard" else None, "time_model": time_model,
              "airborne_only": air}
    return ICDABResult(trajectories=trajectories, detection=detection, avoidance=avoidance,
                       batches=batches, baseline=baseline, schedule=schedule,
                       batching_list=listed, parameters=params,
                       detection_linear=detection_linear, remaining_linear=remaining_linear,
                       swarm=swarm)


def cascade_manipulations(result: ICDABResult) -> int:
    """Manipulations made against a UAV that the mover did not collide with at first.

    The paper's figure A/B: lifting UAV1 away from UAV2 can bring it into
    UAV3, which was not on a collision course with it; these are the
    manipulations such knock-on collisions cost (at the samples).
    """
    return knock_on(result.avoidance.log, result.detection.pairs, result.trajectories.n_uavs)


def knock_on(log: np.ndarray, pairs_before: np.ndarray, n_uavs: int) -> int:
    """Manipulations of ``log`` (mover, other, sample) against a pair not in ``pairs_before``."""
    a, b = log[:, 0], log[:, 1]
    moved = np.minimum(a, b) * n_uavs + np.maximum(a, b)
    before = pairs_before[:, 0] * n_uavs + pairs_before[:, 1]
    return int(np.count_nonzero(~np.isin(moved, before)))
