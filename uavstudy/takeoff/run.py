"""Plan, check and bound one take-off: what the command line and the chapter run.

Beyond the paper. :func:`run_takeoff` plans a schedule with one of the
planners, verifies it in continuous time (as planned, and under its launch
tolerance) and bounds it from below on the paths it flies (for the
climb-first planner, the climb-first paths: the bound of pure launch delays
of those fixed paths); optionally it flies the schedule through one draw of
the air with the tracking autopilot. The forbidden shifts of a set of paths
are computed once and shared by the planner and the bound. Before any of
that, the margin is checked against the cap on the take-off from the pads
alone (:func:`.bounds.pad_wait_bound`), and the ground rule against the pads
(:func:`.ground.check_pads`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice, real
from .bounds import LowerBound, lower_bound, pad_wait_bound
from .planners import (PLANNERS, TAKEOFF_CAP_S, flight_paths, plan_batch_offsets,
                       plan_climb_offsets, plan_dsatur, plan_launch_offsets, summarize)
from .schedule import TakeoffSchedule
from .shifts import forbidden_shifts
from .verify import ScheduleCheck, verify_takeoff

__all__ = ["TakeoffRun", "check_margin", "run_takeoff"]


@dataclass(frozen=True, eq=False)
class TakeoffRun:
    """One planned take-off with its check, its bound and its timings.

    Attributes
    ----------
    schedule : TakeoffSchedule
    check : ScheduleCheck
    bound : LowerBound
        On the schedule's own paths, under its ground rule.
    planning_s : float
        Forbidden shifts and planning, seconds.
    flown : dict or None
        With ``fly``: one draw of the air flown by the tracking autopilot
        (:func:`.tracked.fly_tracked`), ``flight`` and ``check`` (on the true
        state at every 50 Hz step, at ``2R``: :func:`.flight_check.check_tracked`),
        ``closest_m``, ``pairs_below_2r`` and the envelope's name.
    climb : ClimbPaths or None
    """

    schedule: TakeoffSchedule
    check: ScheduleCheck
    bound: LowerBound
    planning_s: float
    flown: dict | None = None
    climb: object = None

    def summary(self) -> dict:
        """The record of ``summary.json``."""
        formation = None if self.climb is None else self.climb.join_s
        out = summarize(self.schedule, self.check, self.bound, planning_s=self.planning_s,
                        in_formation_s=formation)
        if self.climb is not None:
            ch = self.climb.changes()
            fly = self.climb.flyable()
            out["climb"] = {**self.climb.settings(),
                            "join_duration_s_median": float(ch["join_duration_s"].median()),
                            "extra_length_m_median": float(ch["extra_length_m"].median()),
                            "arrival_change_s_median": float(ch["arrival_change_s"].median()),
                            "n_samples": int(self.climb.times.size),
                            "kept_length_share_median": float(ch["kept_length_share"].median()),
                            "n_unflyable": int(fly["n_unflyable"]),
                            "unflyable_checked": "the flight model's limits at the samples; "
                                                 "the joins keep the trackable limits, so a "
                                                 "break lies on the kept part of the data's "
                                                 "path"}
        if self.flown is not None:
            from .acceptance import CHECKED

            out["flown_one_draw"] = {"envelope": self.flown["envelope"],
                                     "flight_seed": self.flown["flight_seed"],
                                     "min_separation_m": self.flown["closest_m"],
                                     "pairs_below_2r": self.flown["pairs_below_2r"],
                                     "checked": CHECKED}
        return out


def check_margin(positions, times, flight_s, threshold: float, launch_tolerance: float,
                 cap: float = TAKEOFF_CAP_S) -> None:
    """Refuse, with one line, a margin for which the pads alone force a take-off past the cap."""
    quick = pad_wait_bound(positions, times, flight_s, threshold, launch_tolerance)
    if quick["bound_s"] > cap:
        raise InputError(
            f"a threshold of {threshold:g} m (2R + margin) leaves no schedule within the "
            f"{cap:g} s cap on the take-off: the {len(quick['uavs'])} UAVs whose pads lie "
            f"within {threshold / 2:g} m of UAV {quick['centre']}'s must launch one after "
            f"another, over at least {quick['bound_s']:.0f} s; use a smaller margin")


def run_takeoff(data, planner: str = "launch-offsets", *, launch_tolerance: float = 0.0,
                search_seed: int = 0, budget: int | None = None,
                climb_height: float | None = None, join_time: float | None = None,
                cap: float = TAKEOFF_CAP_S, ground="absent",
                occupied_height: float | None = None, fly: bool = False,
                envelope: str = "default", flight_seed: int = 0) -> TakeoffRun:
    """Plan a take-off, verify it, bound it and (``fly``) fly it.

    Parameters
    ----------
    data : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The study's paths; a Swarm's safety parameters give ``R`` and the
        margin (:func:`.planners.takeoff_swarm`).
    planner : {'dsatur', 'batch-offsets', 'launch-offsets', 'climb-offsets'}
    launch_tolerance, cap
        As :func:`.planners.plan_dsatur`.
    search_seed, budget
        Of the per-UAV planners' local search (``budget`` default: theirs).
    climb_height, join_time
        Of the climb-first profile (``climb-offsets`` only).
    ground, occupied_height
        The ground rule (:func:`.ground.ground_rule`; default ``"absent"``).
    fly : bool
        Also fly one draw of the air with the tracking autopilot.
    envelope, flight_seed
        That draw's air and seed (separate from the search's ``search_seed``).

    Returns
    -------
    TakeoffRun
    """
    from .ground import check_pads, ground_rule

    planner = choice(planner, "planner", PLANNERS)
    tol = real(launch_tolerance, "launch_tolerance", minimum=0.0)
    rule = ground_rule(ground, occupied_height)
    if planner != "climb-offsets" and (climb_height is not None or join_time is not None):
        raise InputError("climb_height and join_time apply only to the climb-offsets planner")
    swarm, pos, clock, flight = flight_paths(data)
    radius, thr = swarm.safety.collision_radius, swarm.threshold
    check_margin(pos, clock, flight, thr, tol, cap)
    check_pads(pos, clock, flight, thr, rule)
    common = dict(launch_tolerance=tol, cap=cap, ground=rule)
    local = {} if budget is None else {"budget": budget}
    started = time.perf_counter()
    climb = None
    if planner == "climb-offsets":
        from .climb import climb_first_paths

        climb = climb_first_paths(swarm.trajectories, **{k: v for k, v in (("height", climb_height),
                                                               ("join_time", join_time))
                                            if v is not None})
        shifts = forbidden_shifts(climb.positions, climb.times, climb.flight_s, thr, ground=rule)
        schedule = plan_climb_offsets(swarm, seed=search_seed, climb=climb, shifts=shifts,
                                      **common, **local)
    else:
        shifts = forbidden_shifts(pos, clock, flight, thr, ground=rule)
        fn = {"dsatur": plan_dsatur, "batch-offsets": plan_batch_offsets,
              "launch-offsets": plan_launch_offsets}[planner]
        extra = {"seed": search_seed, **local} if planner == "launch-offsets" else {}
        schedule = fn(swarm, shifts=shifts, **common, **extra)
    planning_s = time.perf_counter() - started
    check = verify_takeoff(schedule)
    if not check.safe_within_tolerance:  # the planners avoid every forbidden shift
        i, j = check.pairs_unsafe_within_tolerance[0].tolist()
        raise RuntimeError(f"{planner} planned an unsafe schedule: UAVs {i} and {j}")
    bound = lower_bound(shifts, tol)
    flown = _fly(schedule, radius, envelope, flight_seed) if fly else None
    return TakeoffRun(schedule, check, bound, planning_s, flown, climb)


def _fly(schedule: TakeoffSchedule, radius: float, envelope, flight_seed: int) -> dict:
    """One draw of the air with the tracking autopilot, checked at ``2R`` on the true state.

    As ``uavstudy takeoff --fly`` does (:func:`.tracked.fly_tracked`,
    :func:`.flight_check.check_tracked`).
    """
    from .flight_check import check_tracked
    from .tracked import fly_tracked

    flight = fly_tracked(schedule, envelope, flight_seed)
    check = check_tracked(flight, radius)
    closest = check.closest_m
    return {"flight": flight, "check": check, "envelope": flight.envelope.name,
            "flight_seed": int(flight_seed),
            "closest_m": None if not np.isfinite(closest) else closest,
            "pairs_below_2r": check.n_pairs_below_2r}
