"""The flown acceptance test over planners, envelopes, pads and margins: one plan per cell.

Beyond the paper. One cell of the sweep task ``"flown_acceptance"`` is one
plan: a planner (:data:`ACCEPTANCE_PLANNERS`) on one generated swarm (the
seed is the swarm's) with its pads, at one planning margin and launch
tolerance, flown over ``n_draws`` draws of one envelope's air with the
tracking autopilot and checked on the true state at every 50 Hz step
(:func:`uavstudy.takeoff.fly_plan`). It records how many draws lost ``2R``,
the closest approach, and the take-off and formation times.

*Seeds.* The planner's search has its own seed (``search_seed``). Draw
``d`` of the swarm with seed ``s`` is flown with flight seed ``flight_seed
+ 1000 s + d`` (``n_draws`` at most 1,000): every planner, margin and
envelope of one swarm meets the same air (common random numbers), and two
swarms never share a draw, so the missions of a grid are independent and
their failures count as binomial trials (:func:`uavstudy.takeoff.mission_risk`).

*Formation.* ``formation_s`` is the time from the first launch until every
UAV is on its planned path: for the planners that keep the paths, its
launch (the take-off makespan); for ``climb-offsets``, its join onto the
minimum-jerk path; for ``layers``, what the layers' run reports as
``formation_s`` (NaN where it reports none).

:func:`acceptance_rows` turns a sweep's table into the record's tidy rows
and :func:`passing_margins` finds, per planner, envelope and pads, the
smallest margin at which no draw of any swarm failed.
"""
from __future__ import annotations

import inspect
import math
import time

import numpy as np

from .._checks import InputError, choice, positive, positive_int, real

__all__ = [
    "ACCEPTANCE_COLUMNS",
    "ACCEPTANCE_DEFAULTS",
    "ACCEPTANCE_PLANNERS",
    "acceptance_cell",
    "acceptance_rows",
    "acceptance_task",
    "check_acceptance_params",
    "passing_margins",
]

#: The planners a cell can fly: the study's five, and ICDAB's own schedule (the paper's
#: method: avoidance, batches, their smallest safe whole-second delay; chapter 4).
ACCEPTANCE_PLANNERS = ("dsatur", "batch-offsets", "launch-offsets", "climb-offsets", "layers",
                       "icdab")

#: The task's keys and their defaults.
ACCEPTANCE_DEFAULTS = {
    "planner": "launch-offsets",
    "envelope": "default",
    "pads": "paper",               # the paper's random pads, or "grid:SPACING"
    "margin": 0.0,                 # m, added to 2R by the planner
    "launch_tolerance": 0.0,       # s, launches may err by this much as planned
    "n_uavs": 500,
    "collision_radius": 0.5,       # R, m: a draw fails below 2R
    "n_draws": 10,
    "flight_seed": 0,
    "search_seed": 0,
    "budget": 60,                  # squeaky-wheel rounds of the per-UAV planners
    "ground": "absent",
}

#: The columns of the record ``flown_acceptance.csv``, in order (:func:`acceptance_rows`).
ACCEPTANCE_COLUMNS = ("planner", "envelope", "pads", "margin_m", "launch_tolerance_s", "seed",
                      "n_draws", "n_failed", "takeoff_makespan_s", "formation_s",
                      "min_separation_m", "passes", "passing_margin_m")

_MAX_DRAWS = 1000


def _pads(value) -> str:
    text = str(value)
    if text == "paper":
        return text
    if text.startswith("grid:"):
        real(_number(text[5:]), "pads grid spacing", minimum=0.0, strict_minimum=True)
        return text
    raise InputError(f"pads must be 'paper' or 'grid:SPACING' (metres), got {value!r}")


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def check_acceptance_params(params: dict) -> dict:
    """One cell's parameters, checked (one line per refusal) and normalised."""
    from ..takeoff.envelopes import ENVELOPES

    p = dict(params)
    p["planner"] = choice(p["planner"], "planner", ACCEPTANCE_PLANNERS)
    p["envelope"] = choice(p["envelope"], "envelope", ENVELOPES)
    p["pads"] = _pads(p["pads"])
    p["margin"] = real(p["margin"], "margin", minimum=0.0, maximum=10.0)
    p["launch_tolerance"] = real(p["launch_tolerance"], "launch_tolerance", minimum=0.0,
                                 maximum=60.0)
    if p["planner"] in ("layers", "icdab") and p["launch_tolerance"] > 0:
        raise InputError("launch_tolerance applies to the study's launch-time planners, not "
                         f"to {p['planner']}")
    p["n_uavs"] = positive_int(p["n_uavs"], "n_uavs", minimum=2)
    p["collision_radius"] = positive(p["collision_radius"], "collision_radius")
    p["n_draws"] = positive_int(p["n_draws"], "n_draws", maximum=_MAX_DRAWS)
    p["flight_seed"] = positive_int(p["flight_seed"], "flight_seed", minimum=0)
    p["search_seed"] = positive_int(p["search_seed"], "search_seed", minimum=0)
    p["budget"] = positive_int(p["budget"], "budget", minimum=0)
    p["ground"] = choice(p["ground"], "ground", ("absent", "present"))
    if p["pads"] != "paper":
        _swarm_with_pads_supported()
    return p


def _swarm_with_pads_supported() -> None:
    from ..data.swarm import generate_swarm

    if "pads" not in inspect.signature(generate_swarm).parameters:
        raise InputError("pads other than 'paper' need generate_swarm(pads=...), which this "
                         "version of the study does not have")


def _swarm(n_uavs: int, seed: int, pads: str):
    from ..data.swarm import generate_swarm

    if pads == "paper":
        return generate_swarm(n_uavs, seed=seed)
    return generate_swarm(n_uavs, seed=seed, pads=pads)


def acceptance_task():
    """The sweep task ``flown_acceptance`` (:func:`acceptance_cell`; seed = swarm seed)."""
    from ..sweep import Task

    return Task("flown_acceptance", acceptance_cell, ACCEPTANCE_DEFAULTS,
                check_acceptance_params,
                "one plan (planner, pads, margin, launch tolerance) on one generated swarm, "
                "flown over n_draws draws of an envelope's air; seed = swarm seed")


def _plan(p: dict, swarm, seed: int) -> tuple:
    """(schedule, formation_s, planning seconds) of the cell's planner on its swarm."""
    from ..takeoff import TakeoffSchedule
    from ..takeoff.planners import (flight_paths, plan_batch_offsets, plan_climb_offsets,
                                    plan_dsatur, plan_launch_offsets)
    from ..takeoff.shifts import forbidden_shifts

    started = time.perf_counter()
    common = {"launch_tolerance": p["launch_tolerance"]}
    search = {"seed": p["search_seed"], "budget": p["budget"]}
    planner = p["planner"]
    if planner == "layers":
        from ..takeoff.layers import layer_takeoff

        clock = swarm.trajectories.times - swarm.trajectories.times[0]
        run = layer_takeoff(swarm.positions, clock, swarm.safety.collision_radius,
                            swarm.safety.margin)
        schedule = TakeoffSchedule(run.launch_s, run.positions, run.times, run.flight_s,
                                   "layers", {**run.settings, "launch_tolerance_s": 0.0})
        formation = float(run.metrics().get("formation_s", math.nan))
        return schedule, formation, time.perf_counter() - started
    if planner == "icdab":
        return _icdab_plan(swarm, started)
    if planner == "climb-offsets":
        from ..takeoff.climb import climb_first_paths

        climb = climb_first_paths(swarm.trajectories)
        own = forbidden_shifts(climb.positions, climb.times, climb.flight_s, swarm.threshold)
        schedule = plan_climb_offsets(swarm, climb=climb, shifts=own, **common, **search)
        joins = schedule.launch_s + np.asarray(climb.join_s)
        formation = float(joins.max() - schedule.launch_s.min())
        return schedule, formation, time.perf_counter() - started
    _, pos, clock, flight = flight_paths(swarm)
    shifts = forbidden_shifts(pos, clock, flight, swarm.threshold)
    if planner == "launch-offsets":
        schedule = plan_launch_offsets(swarm, shifts=shifts, **common, **search)
    else:
        fn = plan_dsatur if planner == "dsatur" else plan_batch_offsets
        schedule = fn(swarm, shifts=shifts, **common)
    return schedule, schedule.takeoff_makespan_s, time.perf_counter() - started


def _icdab_plan(swarm, started: float) -> tuple:
    """ICDAB's schedule: its avoided paths, its batches at their smallest safe delay."""
    from ..icdab import run_icdab
    from ..icdab.schedule import smallest_safe_delay
    from ..takeoff import TakeoffSchedule
    from ..takeoff.flown import launches_of_batches

    result = run_icdab(swarm, padding="triangle", ground="absent", time_model="linear")
    after, batches = result.avoidance.swarm, result.batches
    sched = smallest_safe_delay(after, batches, ground="absent", time_model="linear")
    if sched.delta is None:
        raise InputError("ICDAB's batches have no safe delay on this swarm")
    delay = 0.0 if batches.n_batches < 2 else float(sched.delta)
    n = swarm.n_uavs
    clock = swarm.trajectories.times - swarm.trajectories.times[0]
    launch = launches_of_batches(batches, delay, n)
    schedule = TakeoffSchedule(launch, after.positions, clock, np.full(n, float(clock[-1])),
                               "icdab", {"collision_radius_m": swarm.safety.collision_radius,
                                         "margin_m": swarm.safety.margin, "delay_s": delay,
                                         "launch_tolerance_s": 0.0})
    return schedule, schedule.takeoff_makespan_s, time.perf_counter() - started


def acceptance_cell(params: dict, seed: int) -> dict:
    """The ``flown_acceptance`` task: one plan, flown over its draws (the module notes).

    Returns
    -------
    dict
        ``n_failed`` (of the cell's ``n_draws``: draws with a pair below ``2R``),
        ``risk_upper_95`` (its one-sided Clopper-Pearson bound),
        ``min_separation_m`` (over every draw) and ``min_separation_p50_m``
        (the median of the draws' closest approaches), ``pairs_below_2r_total``,
        ``max_tracking_error_m``, ``takeoff_makespan_s`` and
        ``mission_makespan_s`` (planned), ``takeoff_flown_median_s``,
        ``formation_s``, ``planned_closest_m``, ``first_flight_seed``,
        ``plan_seconds`` and ``fly_seconds``.
    """
    from ..icdab import SafetyParams, Swarm
    from ..takeoff import fly_plan, verify_takeoff

    p = check_acceptance_params({**ACCEPTANCE_DEFAULTS, **params})
    seed = positive_int(seed, "seed", minimum=0)
    R = p["collision_radius"]
    swarm = Swarm(_swarm(p["n_uavs"], seed, p["pads"]),
                  SafetyParams(collision_radius=R, margin=p["margin"]))
    schedule, formation, plan_seconds = _plan(p, swarm, seed)
    planned = verify_takeoff(schedule, 2.0 * R, 0.0)
    first = p["flight_seed"] + _MAX_DRAWS * seed
    started = time.perf_counter()
    result = fly_plan(schedule, p["envelope"], p["n_draws"], first, ground=p["ground"],
                      collision_radius=R)
    fly_seconds = time.perf_counter() - started
    s, draws = result.summary, result.draws
    return {"n_failed": int(s["n_failed"]),
            "risk_upper_95": float(s["risk"]["upper_95_one_sided"]),
            "min_separation_m": float(s["min_separation_m"]),
            "min_separation_p50_m": float(s["min_separation_quantiles_m"]["p50"]),
            "pairs_below_2r_total": int(s["pairs_below_2r_total"]),
            "max_tracking_error_m": float(draws["max_tracking_error_m"].max()),
            "takeoff_makespan_s": float(schedule.takeoff_makespan_s),
            "mission_makespan_s": float(schedule.mission_makespan_s),
            "takeoff_flown_median_s": float(s["takeoff_s"]["median"]),
            "formation_s": float(formation),
            "planned_closest_m": float(planned.closest_m),
            "first_flight_seed": int(first), "plan_seconds": float(plan_seconds),
            "fly_seconds": float(fly_seconds)}


def passing_margins(rows, min_swarms: int = 1) -> "dict":
    """Per (planner, envelope, pads): the smallest margin with no failed draw on any swarm.

    Parameters
    ----------
    rows : pandas.DataFrame
        With ``planner``, ``envelope``, ``pads``, ``margin_m`` and ``n_failed``
        (and ``seed`` where ``min_swarms`` > 1).
    min_swarms : int
        A margin passes only when flown on at least this many swarms (the
        confirmation's 20 in the study's record: a confirmation still in
        progress does not pass).

    Returns
    -------
    dict
        ``(planner, envelope, pads) -> margin`` (NaN where no margin swept passes).

    Examples
    --------
    >>> import pandas as pd
    >>> t = pd.DataFrame({"planner": ["a"] * 4, "envelope": ["default"] * 4,
    ...                   "pads": ["paper"] * 4, "margin_m": [0.0, 0.0, 0.5, 0.5],
    ...                   "n_failed": [1, 0, 0, 0]})
    >>> passing_margins(t)
    {('a', 'default', 'paper'): 0.5}
    """
    out = {}
    for key, group in rows.groupby(["planner", "envelope", "pads"], sort=False):
        passing = [float(m) for m, at in group.groupby("margin_m", sort=True)
                   if int(at["n_failed"].sum()) == 0
                   and (min_swarms <= 1 or at["seed"].nunique() >= min_swarms)]
        out[tuple(key)] = passing[0] if passing else math.nan
    return out


def acceptance_rows(table, min_swarms: int = 1) -> "pd.DataFrame":
    """A sweep table of ``flown_acceptance`` cells as the record's tidy rows.

    One row per planner, envelope, pads, margin and swarm, with
    :data:`ACCEPTANCE_COLUMNS` first (``passes``: this row's margin is the
    passing margin of its planner, envelope and pads, :func:`passing_margins`
    with ``min_swarms``; ``passing_margin_m`` that margin) and the cell's
    other figures after.
    """
    import pandas as pd

    for _, cell in table.iterrows():
        if isinstance(cell.get("error"), str) and cell.get("error"):
            raise InputError(f"cell {cell['planner']} margin {cell['margin']} seed "
                             f"{cell['seed']} failed: {cell['error']}")
    out = table.rename(columns={"margin": "margin_m",
                                "launch_tolerance": "launch_tolerance_s"}).copy()
    out["margin_m"] = out["margin_m"].astype(float)
    out["seed"] = out["seed"].astype(int)
    passing = passing_margins(out, min_swarms)
    out["passing_margin_m"] = [passing[(r.planner, r.envelope, r.pads)]
                               for r in out.itertuples()]
    out["passes"] = np.isclose(out["margin_m"], out["passing_margin_m"].fillna(-1.0))
    first = [c for c in ACCEPTANCE_COLUMNS]
    rest = [c for c in out.columns if c not in first and c != "error"]
    order = {p: i for i, p in enumerate(ACCEPTANCE_PLANNERS)}
    out = out.assign(_o=out["planner"].map(order)).sort_values(
        ["_o", "envelope", "pads", "margin_m", "seed"], kind="stable").drop(columns="_o")
    return pd.DataFrame(out[first + rest]).reset_index(drop=True)
