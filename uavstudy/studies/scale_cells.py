"""Swarms from 250 to 10,000 UAVs: one cell of chapter 7's scaling study (beyond the paper).

The paper has 500 UAVs. A reader asks how a take-off scales with the swarm,
and that depends on how the areas follow the count
(:func:`uavstudy.data.swarm.range_rule`): under ``"paper"`` ranges the pads
and goals stay in the paper's squares, so the density grows with ``n``;
under ``"constant_density"`` the squares widen by ``sqrt(n / 500)``.

One cell (:func:`scale_cell`, the sweep task ``"swarm_scaling"``) draws one
swarm and runs, timing each step on its own:

* detection: every conflict of all UAVs taking off together, in continuous
  time and at the samples, and the pairs whose pads are closer than ``2R``
  beside their closed-form expectation
  (:func:`uavstudy.icdab.pads.expected_pad_pairs`);
* ``standard``: the paper's standard batching (no avoidance) at its smallest
  safe delay; ``dsatur``: DSatur colouring of the conflict graph at its
  smallest safe delay (chapter 4);
* ``icdab``: the paper's ICDAB, step by step as
  :func:`uavstudy.icdab.run_icdab` runs it (modified avoidance, the batching
  list batched, the smallest safe delay), so that avoidance, batching and the
  delay search are timed apart;
* ``launch_offsets`` and ``climb_offsets``: the study's per-UAV planners
  (chapter 5), each with its forbidden shifts, its planning and its
  continuous-time verification timed apart.

Every safety figure is in continuous time, for straight flight between
samples. Which strategies run is a grid key (``strategies``): at 10,000 UAVs at
the paper's areas the chapter runs only those that fit in its time. A strategy that
cannot finish (no schedule within the cap on the take-off) records its
one-line reason in ``<strategy>_note`` and no makespan.
"""
from __future__ import annotations

import math
import time

from .._checks import InputError, choice, positive_int

__all__ = [
    "SCALE_DEFAULTS",
    "SCALE_STRATEGIES",
    "expected_growth",
    "scale_cell",
    "scale_memory",
    "scale_tasks",
]

#: The strategies a cell may run, in the order of the chapter's figures.
SCALE_STRATEGIES = ("standard", "dsatur", "icdab", "launch_offsets", "climb_offsets")

#: The keys of the task and their defaults.
SCALE_DEFAULTS = {
    "n_uavs": 500,
    "ranges": "paper",
    "strategies": "all",   # "all", "none", or names of SCALE_STRATEGIES joined by "+"
    "budget": 60,          # squeaky-wheel rounds of the per-UAV planners (their default)
}


def scale_tasks() -> tuple:
    """The sweep task ``swarm_scaling`` (registered by :mod:`uavstudy.studies`)."""
    from ..sweep import Task

    return (Task("swarm_scaling", scale_cell, dict(SCALE_DEFAULTS), _validate,
                 "chapter 7: detection, five take-off strategies and the time of each step "
                 "on one generated swarm; seed = swarm seed"),)


def _strategies(value) -> tuple:
    """The strategies a cell runs: ``"all"``, ``"none"``, or names joined by ``+``."""
    if not isinstance(value, str):
        raise InputError(f"strategies must be text ('all', 'none' or names joined by '+'), "
                         f"got {value!r}")
    if value.strip() == "all":
        return SCALE_STRATEGIES
    if value.strip() == "none":
        return ()
    names = tuple(v.strip() for v in value.split("+"))
    for name in names:
        choice(name, "strategy", SCALE_STRATEGIES)
    return tuple(s for s in SCALE_STRATEGIES if s in names)


def scale_memory(n_uavs: int, n_samples: int = 201) -> int:
    """Bytes a cell needs at least: about a dozen copies of the paths (measured 9-11 at 4,000)."""
    return 12 * int(n_uavs) * int(n_samples) * 3 * 8


def _validate(params: dict) -> dict:
    from ..data.swarm import RANGE_RULES, _rule

    p = dict(params)
    p["n_uavs"] = positive_int(p["n_uavs"], "n_uavs", minimum=2)
    p["ranges"] = _rule(p["ranges"])
    assert p["ranges"] in RANGE_RULES
    _strategies(p["strategies"])
    p["budget"] = positive_int(p["budget"], "budget", minimum=0)
    from .._memory import require_memory

    require_memory(scale_memory(p["n_uavs"]), f"swarm_scaling: {p['n_uavs']} UAVs",
                   "use fewer UAVs")
    return p


def _timed(fn, *args, **kwargs):
    started = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - started


def scale_cell(params: dict, seed: int) -> dict:
    """The ``swarm_scaling`` task: one swarm of ``n_uavs`` under a range rule (module notes).

    Parameters
    ----------
    params : dict
        :data:`SCALE_DEFAULTS` keys.
    seed : int
        The swarm's (``generate_swarm(n_uavs, seed, ranges=...)``).

    Returns
    -------
    dict
        Flat: the swarm (``side_start_m``, ``side_destination_m``), detection
        (``pairs_linear``, ``pairs_samples``, ``pad_takeoff_pairs``,
        ``pad_landing_pairs`` and their ``expected_*``), per strategy
        ``<s>_takeoff_makespan_s``, ``<s>_safe``, ``<s>_n_batches`` (batching
        strategies), ``<s>_note``, and the seconds of every step
        (``detection_s``, ``detection_samples_s``, ``standard_s``,
        ``dsatur_s``, ``avoidance_s``, ``icdab_batching_s``,
        ``icdab_delay_s``, ``shifts_s``, ``planning_s``, ``verification_s``,
        ``climb_shifts_s``, ``climb_planning_s``, ``climb_verification_s``).
    """
    from ..data.swarm import generate_swarm
    from ..icdab import Swarm
    from ..icdab.pads import expected_pad_pairs, pad_pairs

    p = _validate(params)
    run = _strategies(p["strategies"])
    traj = generate_swarm(p["n_uavs"], seed, ranges=p["ranges"])
    swarm = Swarm(traj)
    thr = swarm.threshold
    meta = traj.metadata
    side_s = meta["start_range"][1] - meta["start_range"][0]
    side_d = meta["destination_range"][1] - meta["destination_range"][0]
    out: dict = {"side_start_m": side_s, "side_destination_m": side_d}
    report, out["detection_s"] = _timed(swarm.conflicts, "linear")
    samples, out["detection_samples_s"] = _timed(swarm.conflicts, "samples")
    pads = pad_pairs(traj.positions, thr)
    n = p["n_uavs"]
    out.update(pairs_linear=int(report.n_pairs), pairs_samples=int(samples.n_pairs),
               uavs_in_conflict=int(report.n_uavs),
               pad_takeoff_pairs=len(pads["takeoff"]), pad_landing_pairs=len(pads["landing"]),
               expected_pad_takeoff_pairs=float(expected_pad_pairs(n, thr, side_s)),
               expected_pad_landing_pairs=float(expected_pad_pairs(n, thr, side_d)))
    out.update(dict.fromkeys(_STRATEGY_KEYS))  # every cell has every column
    for name in SCALE_STRATEGIES:
        if name in run:
            try:
                out.update(_STEPS[name](swarm, p))
            except InputError as exc:
                out[f"{name}_note"] = str(exc)
    return out


def _batch_row(name, swarm, batches, seconds_key, started) -> dict:
    from ..icdab import smallest_safe_delay

    sched = smallest_safe_delay(swarm, batches, time_model="linear")
    return {f"{name}_takeoff_makespan_s": None if sched.delta is None
            else float(sched.takeoff_makespan),
            f"{name}_safe": bool(sched.safe), f"{name}_n_batches": int(batches.n_batches),
            f"{name}_largest_batch": int(batches.largest),
            seconds_key: time.perf_counter() - started}


def _standard(swarm, p) -> dict:
    from ..icdab import baseline_batches

    started = time.perf_counter()
    return _batch_row("standard", swarm, baseline_batches(swarm, time_model="linear"),
                      "standard_s", started)


def _dsatur(swarm, p) -> dict:
    import numpy as np

    from ..icdab import Batches, conflict_graph, dsatur_batches

    started = time.perf_counter()
    groups = dsatur_batches(conflict_graph(swarm.conflicts("linear")))
    batches = Batches(tuple(np.asarray(g, dtype=np.int64) for g in groups), free_batch=False,
                      method="dsatur all", time_model="linear")
    return _batch_row("dsatur", swarm, batches, "dsatur_s", started)


def _icdab(swarm, p) -> dict:
    """ICDAB's steps as :func:`uavstudy.icdab.run_icdab` runs them (its defaults), timed apart."""
    from ..icdab import avoid_collisions, icdab_batches, smallest_safe_delay

    avoidance, avoid_s = _timed(avoid_collisions, swarm)
    after = avoidance.swarm
    listed = list(avoidance.batching_list)
    started = time.perf_counter()
    if not avoidance.converged:  # as run_icdab: UAVs still colliding off the list are batched
        remaining = after.conflicts("linear")
        on = set(listed)
        listed += [int(u) for u in remaining.uavs if int(u) not in on]
    batches = icdab_batches(after, listed, time_model="linear")
    batch_s = time.perf_counter() - started
    sched, delay_s = _timed(smallest_safe_delay, after, batches, time_model="linear")
    return {"icdab_takeoff_makespan_s": None if sched.delta is None
            else float(sched.takeoff_makespan),
            "icdab_safe": bool(sched.safe), "icdab_n_batches": int(batches.n_batches),
            "icdab_largest_batch": int(batches.largest),
            "icdab_listed_uavs": len(avoidance.batching_list),
            "icdab_manipulations": int(avoidance.total_manipulations),
            "avoidance_s": avoid_s, "icdab_batching_s": batch_s, "icdab_delay_s": delay_s}


def _launch_offsets(swarm, p) -> dict:
    from ..takeoff import flight_paths, forbidden_shifts, plan_launch_offsets, verify_takeoff

    _, pos, clock, flight = flight_paths(swarm)
    shifts, shifts_s = _timed(forbidden_shifts, pos, clock, flight, swarm.threshold)
    plan, plan_s = _timed(plan_launch_offsets, swarm, shifts=shifts, budget=p["budget"])
    check = verify_takeoff(plan)
    return {"launch_offsets_takeoff_makespan_s": float(plan.takeoff_makespan_s),
            "launch_offsets_safe": bool(check.safe),
            "launch_offsets_closest_m": float(check.closest_m),
            "launch_offsets_intervals": int(shifts.n_intervals),
            "shifts_s": shifts_s, "planning_s": plan_s, "verification_s": check.seconds}


def _climb_offsets(swarm, p) -> dict:
    from ..takeoff import climb_first_paths, forbidden_shifts, plan_climb_offsets, verify_takeoff

    started = time.perf_counter()
    climb = climb_first_paths(swarm.trajectories)
    shifts = forbidden_shifts(climb.positions, climb.times, climb.flight_s, swarm.threshold)
    shifts_s = time.perf_counter() - started
    plan, plan_s = _timed(plan_climb_offsets, swarm, climb=climb, shifts=shifts,
                          budget=p["budget"])
    check = verify_takeoff(plan)
    return {"climb_offsets_takeoff_makespan_s": float(plan.takeoff_makespan_s),
            "climb_offsets_safe": bool(check.safe),
            "climb_offsets_closest_m": float(check.closest_m),
            "climb_shifts_s": shifts_s, "climb_planning_s": plan_s,
            "climb_verification_s": check.seconds}


#: The columns a strategy may fill (None where it did not run).
_STRATEGY_KEYS = tuple(
    [f"{s}_{c}" for s in SCALE_STRATEGIES for c in ("takeoff_makespan_s", "safe", "note")]
    + [f"{s}_{c}" for s in ("standard", "dsatur", "icdab") for c in ("n_batches",
                                                                      "largest_batch")]
    + ["icdab_listed_uavs", "icdab_manipulations", "launch_offsets_closest_m",
       "launch_offsets_intervals", "climb_offsets_closest_m"]
    + ["standard_s", "dsatur_s", "avoidance_s", "icdab_batching_s", "icdab_delay_s",
       "shifts_s", "planning_s", "verification_s", "climb_shifts_s", "climb_planning_s",
       "climb_verification_s"])

_STEPS = {"standard": _standard, "dsatur": _dsatur, "icdab": _icdab,
          "launch_offsets": _launch_offsets, "climb_offsets": _climb_offsets}


def expected_growth(n, reference_n: int, reference_pairs: float, ranges: str) -> float:
    """Pairs expected at ``n`` from those at ``reference_n``, for ``n(n-1)/2 p(d)`` growth.

    Under ``paper`` ranges the areas stay, so ``p(d)`` stays and the pairs grow
    as ``n(n-1)/2``; under ``constant_density`` the areas grow as ``n``, so
    ``p(d)`` shrinks as ``1/n`` (for ``d`` small against the sides).
    """
    n = float(n)
    pairs = n * (n - 1.0) / 2.0
    ref = reference_n * (reference_n - 1.0) / 2.0
    p = reference_pairs / ref
    if ranges == "constant_density":
        p *= reference_n / n
    return pairs * p if math.isfinite(p) else math.nan


#: Chapter 7's sweep, part by part: (grid, seeds). Every strategy on twenty swarms to 1,000
#: UAVs and on five of 2,000 and 5,000 under both rules, and of 10,000 at constant density;
#: at 10,000 at the paper's areas (twenty times the paper's density) the two batching
#: strategies without avoidance, on five swarms.
SCALING_PLAN = (
    ({"n_uavs": [250, 500, 1000], "ranges": ["paper", "constant_density"]}, "0:20"),
    ({"n_uavs": [2000, 5000], "ranges": ["constant_density", "paper"]}, "0:5"),
    ({"n_uavs": [10000], "ranges": ["constant_density"]}, "0:5"),
    ({"n_uavs": [10000], "ranges": ["paper"], "strategies": ["standard+dsatur"]}, "0:5"),
)


def run_scaling(plan=SCALING_PLAN, *, store=None, workers=None, scheduler=None,
                progress: bool = False):
    """Every part of ``plan`` through the grid runner, as one table (grid order, then seeds).

    Parameters
    ----------
    plan : sequence of (grid, seeds)
        Default :data:`SCALING_PLAN`.
    store : path, optional
        A folder per part (``store/part<k>``): a rerun reuses the finished cells.
    workers, scheduler, progress
        As :func:`uavstudy.sweep.run_grid`.

    Returns
    -------
    (pandas.DataFrame, int)
        The table and the number of failed cells.
    """
    import os

    import pandas as pd

    from ..sweep import run_grid

    tables, failed = [], 0
    for k, (grid, seeds) in enumerate(plan):
        part = None if store is None else os.path.join(os.fspath(store), f"part{k}")
        r = run_grid("swarm_scaling", grid, seeds=seeds, store=part, workers=workers,
                     scheduler=scheduler, progress=progress)
        tables.append(r.table)
        failed += r.failed
    return pd.concat(tables, ignore_index=True), failed
