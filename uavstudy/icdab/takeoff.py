"""Take-off time as the outcome: every strategy at its smallest safe delay (beyond the paper).

The paper's case for ICDAB (section 1) is that fewer batches "reduce overall
takeoff time". Batch counts alone do not say so: a batching with fewer batches
may need a longer wait between them. :func:`takeoff_strategies` measures the
outcome itself. For each strategy it batches the UAVs, searches the smallest
whole-sample delay between consecutive batches that makes the whole schedule
collision-free (:func:`.schedule.smallest_safe_delay`, in ``time_model``:
by default in continuous time, for straight flight between samples), and
reports the take-off makespan ``(batches - 1) x delay`` beside the batches,
the path-length cost and the UAVs manipulated.

The strategies (:data:`STRATEGIES`, in this order):

``all_at_once``
    Every UAV takes off together, no batching: the setting of the paper's
    detection. Not safe; its conflicts are reported.
``standard``
    The paper's standard batching (Table 8's "before"): the UAVs in no
    collision fly first, the rest are batched greedily in index order; no
    avoidance.
``greedy_all``
    Greedy (first-fit) batching over all UAVs in index order, no avoidance:
    the fair baseline for DSatur.
``dsatur``
    DSatur colouring of the conflict graph over all UAVs (Brelaz 1979), no
    avoidance; batches largest first.
``icdab``
    ICDAB as the paper describes it: modified avoidance with the triangle
    padding, then the batching list batched greedily.
``icdab_dsatur``
    The same avoidance, the batching list coloured with DSatur.
``icdab_smooth``
    ICDAB with the flyable padding of :mod:`.smooth` (beyond the paper).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import InputError, choice, positive_int
from ..data.convert import Trajectories
from ..paper import MANIPULATION_LIMIT, PADDING_HALF_WIDTH
from .swarm import as_swarm
from .avoidance import path_lengths
from .batching import (Batches, baseline_batches, conflict_graph, dsatur_batches,
                       greedy_batches)
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .schedule import GROUND_RULES, smallest_safe_delay
from .swarm import Swarm

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["STRATEGIES", "STRATEGY_COLUMNS", "TakeoffPlan", "takeoff_plans", "takeoff_strategies"]

#: key -> the strategy's name in the tables (the paper's words where it has them).
STRATEGIES = {
    "all_at_once": "all at once (no batching)",
    "standard": "standard batching, no avoidance (the paper's 'before')",
    "greedy_all": "greedy over all UAVs in index order, no avoidance",
    "dsatur": "DSatur colouring, no avoidance",
    "icdab": "ICDAB (the paper: modified avoidance, greedy batching)",
    "icdab_dsatur": "ICDAB with DSatur on its batching list",
    "icdab_smooth": "ICDAB with the smooth padding (flyable)",
}

#: Columns of :func:`takeoff_strategies`, in order.
STRATEGY_COLUMNS = (
    "strategy", "avoidance", "n_batches", "largest_batch", "delay_s", "takeoff_makespan_s",
    "mission_makespan_s", "safe", "n_conflict_pairs", "n_manipulations", "n_uavs_manipulated",
    "path_increase_total_m", "path_increase_max_m", "share_unflyable",
)


@dataclass(frozen=True, eq=False)
class TakeoffPlan:
    """One strategy's paths and batches, in launch order.

    Attributes
    ----------
    key : str
        The strategy (:data:`STRATEGIES`).
    positions : numpy.ndarray, shape (n_uavs, n_samples, 3)
        The paths flown (after avoidance where the strategy avoids).
    batches : Batches
    result : ICDABResult or None
        The ICDAB run behind it (None without avoidance).
    """

    key: str
    positions: np.ndarray
    batches: Batches
    result: Any = None


def takeoff_plans(swarm: Swarm | Trajectories, *, limit: int = MANIPULATION_LIMIT,
                  k: int = PADDING_HALF_WIDTH, time_model: str = DEFAULT_TIME_MODEL,
                  ground: str = "absent", max_delay: float | None = None) -> dict:
    """Every strategy's paths and batches (:class:`TakeoffPlan`), keyed as :data:`STRATEGIES`.

    Parameters are those of :func:`takeoff_strategies`. ``all_at_once`` is one
    batch of every UAV. The two ICDAB runs (the triangle and the smooth
    padding) are the ``result`` of their plans: a caller that needs them too
    takes them from there.
    """
    from .run import run_icdab

    swarm = as_swarm(swarm)
    limit = positive_int(limit, "limit")
    k = positive_int(k, "k")
    time_model = choice(time_model, "time_model", TIME_MODELS)
    ground = choice(ground, "ground", GROUND_RULES)
    pos = swarm.positions
    run = dict(limit=limit, k=k, ground=ground, max_delay=max_delay, time_model=time_model)
    tri = run_icdab(swarm, padding="triangle", **run)
    smooth = run_icdab(swarm, padding="smooth", **run)
    report = swarm.conflicts(time_model)
    n = swarm.n_uavs
    plans = {
        "all_at_once": _batches([range(n)], "all at once", time_model),
        "standard": baseline_batches(swarm, time_model=time_model),
        "greedy_all": _batches(greedy_batches(range(n), report.adjacency()), "greedy all",
                               time_model),
        "dsatur": _batches(dsatur_batches(conflict_graph(report)), "dsatur all", time_model),
    }
    out = {key: TakeoffPlan(key, pos, b) for key, b in plans.items()}
    out["icdab"] = TakeoffPlan("icdab", tri.avoidance.positions, tri.batches, tri)
    out["icdab_dsatur"] = TakeoffPlan("icdab_dsatur", tri.avoidance.positions,
                                      tri.view(time_model).dsatur_batches, tri)
    out["icdab_smooth"] = TakeoffPlan("icdab_smooth", smooth.avoidance.positions,
                                      smooth.batches, smooth)
    return out


def takeoff_strategies(swarm: Swarm | Trajectories, *, limit: int = MANIPULATION_LIMIT,
                       k: int = PADDING_HALF_WIDTH, time_model: str = DEFAULT_TIME_MODEL,
                       ground: str = "absent", max_delay: float | None = None,
                       plans: dict | None = None) -> "pd.DataFrame":
    """Every take-off strategy at its smallest safe delay: batches, waits, take-off time, cost.

    Beyond the paper: the outcome its section 1 argues for (take-off time),
    measured. See the module notes for the strategies.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths before avoidance, with their safety parameters (``R``, the
        safe distance, the threshold: :class:`~uavstudy.icdab.Swarm`).
    limit, k, ground, max_delay
        As :func:`uavstudy.icdab.run_icdab` (modified avoidance, the paper's
        direction and alignment).
    time_model : {'linear', 'samples'}
        Of every conflict, batch and schedule check: ``'linear'`` (the
        default, :mod:`.safety`) in continuous time for straight flight
        between samples; ``'samples'`` at the samples only (the paper's
        reading).
    plans : dict, optional
        :func:`takeoff_plans` of the same swarm and arguments, already made.

    Returns
    -------
    pandas.DataFrame
        Indexed by the strategy's key (:data:`STRATEGIES`), the columns of
        :data:`STRATEGY_COLUMNS`: its name (``strategy``), whether it changes
        paths (``avoidance``), ``n_batches``, ``largest_batch``, the smallest
        safe delay ``delay_s`` (NaN where none is found or there is one batch),
        ``takeoff_makespan_s`` (first to last take-off), ``mission_makespan_s``
        (first take-off to last landing), ``safe``, ``n_conflict_pairs`` (of
        the whole schedule at that delay, or, all at once, of the swarm),
        ``n_manipulations``, ``n_uavs_manipulated``, the path-length increase
        ``path_increase_total_m`` and ``path_increase_max_m`` (metres), and
        ``share_unflyable`` (UAVs whose paths break the flight model's limits,
        ``uavstudy.icdab.flyability.flyability``).

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> t = takeoff_strategies(generate_swarm(40, seed=3, start_range=(10, 16)))
    >>> t.index.tolist()[:3], bool(t.loc["icdab", "safe"])
    (['all_at_once', 'standard', 'greedy_all'], True)
    """
    import pandas as pd

    from .flyability import flyability

    swarm = as_swarm(swarm)
    time_model = choice(time_model, "time_model", TIME_MODELS)
    if plans is None:
        plans = takeoff_plans(swarm, limit=limit, k=k, time_model=time_model, ground=ground,
                              max_delay=max_delay)
    if list(plans) != list(STRATEGIES):
        raise InputError(f"plans must hold every strategy, in order: {', '.join(STRATEGIES)}")
    ground = choice(ground, "ground", GROUND_RULES)
    pos, t = swarm.positions, swarm.trajectories.times
    report = swarm.conflicts(time_model)
    fly_input = flyability(pos, times=t)["share_unflyable"]
    rows = {"all_at_once": {
        "avoidance": False, "n_batches": 1, "largest_batch": swarm.n_uavs, "delay_s": math.nan,
        "takeoff_makespan_s": 0.0, "mission_makespan_s": float(t[-1] - t[0]),
        "safe": report.n_pairs == 0, "n_conflict_pairs": report.n_pairs, "n_manipulations": 0,
        "n_uavs_manipulated": 0, "path_increase_total_m": 0.0, "path_increase_max_m": 0.0,
        "share_unflyable": fly_input}}
    for key in ("standard", "greedy_all", "dsatur"):
        rows[key] = {"avoidance": False,
                     **_schedule_row(swarm, plans[key].batches, ground, max_delay, time_model),
                     "n_manipulations": 0, "n_uavs_manipulated": 0, "path_increase_total_m": 0.0,
                     "path_increase_max_m": 0.0, "share_unflyable": fly_input}
    for key in ("icdab", "icdab_dsatur", "icdab_smooth"):
        plan = plans[key]
        result, batches, after = plan.result, plan.batches, plan.positions
        inc = path_lengths(after) - path_lengths(pos)
        sched = (result.schedule if batches is result.batches and result.schedule is not None
                 else None)
        rows[key] = {"avoidance": True,
                     **_schedule_row(result.avoidance.swarm, batches, ground, max_delay,
                                     time_model, sched),
                     "n_manipulations": result.avoidance.total_manipulations,
                     "n_uavs_manipulated": int(np.count_nonzero(result.avoidance.manipulations)),
                     "path_increase_total_m": float(inc.sum()),
                     "path_increase_max_m": float(inc.max()),
                     "share_unflyable": flyability(after, times=t)["share_unflyable"]}
    table = pd.DataFrame.from_dict(rows, orient="index")
    table.insert(0, "strategy", [STRATEGIES[key] for key in table.index])
    table.index.name = "key"
    return table[list(STRATEGY_COLUMNS)]


def _batches(groups, method: str, time_model: str) -> Batches:
    return Batches(tuple(np.asarray(g, dtype=np.int64) for g in groups), free_batch=False,
                   method=method, time_model=time_model)


def _schedule_row(swarm, batches, ground, max_delay, time_model, sched=None) -> dict:
    """Batches, the smallest safe delay and the makespans of one strategy."""
    if sched is None:
        sched = smallest_safe_delay(swarm, batches, ground=ground, max_delay=max_delay,
                                    time_model=time_model)
    nan = math.nan
    return {"n_batches": batches.n_batches, "largest_batch": batches.largest,
            "delay_s": nan if sched.delta is None or batches.n_batches < 2 else float(sched.delta),
            "takeoff_makespan_s": nan if sched.delta is None else float(sched.takeoff_makespan),
            "mission_makespan_s": nan if sched.delta is None else float(sched.mission_makespan),
            "safe": bool(sched.safe), "n_conflict_pairs": sched.verification.n_pairs}
