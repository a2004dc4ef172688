"""The study's take-off planners: DSatur batches, batch offsets, launch offsets, climb offsets.

Beyond the paper. Each planner returns a
:class:`.TakeoffSchedule` whose launch times keep every pair of UAVs at least
``2R + margin`` apart in continuous time, also when every UAV launches up to
``launch_tolerance`` seconds early or late:

``dsatur``
    Chapter 4's DSatur batches at their smallest uniform safe delay (whole
    samples), as launch times: :func:`uavstudy.icdab.dsatur_batches` on the
    conflict graph and :func:`uavstudy.icdab.smallest_safe_delay`. With a
    tolerance, the conflict graph also holds the pairs that conflict at some
    shift within ``2T`` of 0, and the delay grows a sample at a time until
    no pair's shift is within ``2T`` of a forbidden one.
``batch-offsets``
    The same batches, each at its own earliest safe launch time, in DSatur's
    batch order (:func:`.greedy.batch_launches`).
``launch-offsets``
    One launch time per UAV: greedy earliest safe times in the order of
    :func:`cluster_order`, improved by squeaky-wheel reordering with a seeded
    budget of rounds and then by ejection moves (:func:`.greedy.squeaky_wheel`).
``climb-offsets``
    The same planner on the climb-first paths of :mod:`.climb`.

Every planner takes a ground rule (``ground``, :mod:`.ground`: ``"absent"``
by default, ``"present"`` or ``"occupied"``); under a rule where waiting
and landed UAVs count, a swarm whose pads or destinations lie closer than
the threshold is refused (:func:`.ground.check_pads`), DSatur's conflict
graph also holds the pairs a waiting UAV makes conflict at equal launch,
and its delay grows until no pair's shift is forbidden.

The per-UAV planners work on the exact forbidden shifts of every pair
(:mod:`.shifts`), widened by the tolerance and by a microsecond
(:data:`HAIR_S`), so that a launch placed at the very end of a forbidden
interval is never read as a touch by a checker that rounds differently, and
rounded outward to the planners' grid (:meth:`.ForbiddenShifts.on_grid`), so
that every decision of the search is the same on any machine. A
UAV that cannot launch by the cap on the take-off (:data:`TAKEOFF_CAP_S`) is
refused with one line naming it.
"""
from __future__ import annotations

import time

import numpy as np

from .._checks import InputError, choice, positive, positive_int, real
from .schedule import TakeoffSchedule
from .shifts import ForbiddenShifts, forbidden_shifts

__all__ = [
    "HAIR_S",
    "PLANNERS",
    "TAKEOFF_CAP_S",
    "flight_paths",
    "plan_batch_offsets",
    "plan_climb_offsets",
    "plan_dsatur",
    "plan_launch_offsets",
    "plan_takeoff",
    "summarize",
    "takeoff_swarm",
]

#: The stated cap on the take-off makespan, seconds (one hour).
TAKEOFF_CAP_S = 3600.0
#: Seconds added to both ends of every forbidden interval the per-UAV planners avoid.
HAIR_S = 1e-6
#: Rounds of squeaky-wheel reordering by default.
DEFAULT_BUDGET = 60


def takeoff_swarm(data):
    """``data`` as a :class:`uavstudy.icdab.Swarm` whose threshold is ``2R + margin``.

    A Swarm is kept (its :class:`~uavstudy.icdab.SafetyParams` give ``R``
    and the margin); anything else gets the paper's parameters. A Swarm with
    its own ``threshold`` (the authors' 0.5 m) is refused: a take-off keeps
    ``2R``, and more room is asked for with the margin.
    """
    from ..icdab import Swarm

    swarm = data if isinstance(data, Swarm) else Swarm(data)
    if swarm.safety.threshold is not None:
        raise InputError(f"a take-off keeps 2R + margin apart, not a threshold of its own "
                         f"({swarm.safety.threshold:g} m): give the Swarm "
                         f"SafetyParams(margin=...) instead")
    return swarm


def flight_paths(data):
    """The paths of a swarm on their flight clock: ``(swarm, positions, clock, flight_s)``.

    ``data`` is a :class:`uavstudy.icdab.Swarm` or what one is made from
    (:func:`takeoff_swarm`). Every UAV flies its whole path: ``flight_s =
    clock[-1]``. The clock is the sample times less the first (a flight clock
    starts at 0).
    """
    swarm = takeoff_swarm(data)
    paths = swarm.trajectories
    clock = paths.times - paths.times[0]
    return swarm, paths.positions, clock, np.full(swarm.n_uavs, float(clock[-1]))


def _settings(swarm, launch_tolerance, cap, rule=None) -> dict:
    out = {"collision_radius_m": swarm.safety.collision_radius,
           "margin_m": swarm.safety.margin,
           "launch_tolerance_s": real(launch_tolerance, "launch_tolerance", minimum=0.0),
           "cap_s": positive(cap, "cap")}
    if rule is not None and rule.grounded_count:
        out.update(rule.settings())
    return out


def _exact_shifts(pos, clock, flight, thr, shifts, rule=None):
    """The exact forbidden shifts at the threshold (no tolerance): given, or computed."""
    from .ground import GroundRule, check_pads

    rule = GroundRule() if rule is None else rule
    check_pads(pos, clock, flight, thr, rule)
    if shifts is None:
        return forbidden_shifts(pos, clock, flight, thr, ground=rule)
    if not isinstance(shifts, ForbiddenShifts) or shifts.n_uavs != pos.shape[0] or \
            shifts.threshold != thr or shifts.launch_tolerance != 0.0 or shifts.ground != rule:
        raise InputError(f"shifts must be the forbidden shifts of these {pos.shape[0]} paths at "
                         f"threshold {thr:g} m with no tolerance, under the ground rule "
                         f"'{rule.name}'")
    return shifts


def _padded(shifts: ForbiddenShifts, tolerance: float) -> ForbiddenShifts:
    """The shifts the planners avoid: widened by ``2 T`` plus :data:`HAIR_S`, on the grid.

    Under a ground rule where grounded UAVs count, a pair with no safe shift
    left (:meth:`.ForbiddenShifts.blocked_pairs`) is refused with one line: no
    schedule of these paths exists.
    """
    out = shifts.widened(tolerance + 0.5 * HAIR_S).on_grid()
    if shifts.ground.grounded_count:
        blocked = out.blocked_pairs()
        if blocked.size:
            a, b = blocked[0].tolist()
            rule = shifts.ground
            raise InputError(
                f"under the '{rule.name}' ground rule {len(blocked)} pairs have no safe launch "
                f"shift at all (UAVs {a} and {b}: each must launch before the other reaches "
                f"its pad, or land after the other passes its destination): no schedule of "
                f"these paths exists; climb above the columns first (climb-offsets with a "
                f"climb height of at least {rule.height_m + shifts.threshold:g} m)")
    return out


def plan_dsatur(data, *, launch_tolerance: float = 0.0, cap: float = TAKEOFF_CAP_S,
                shifts: ForbiddenShifts | None = None, ground="absent",
                occupied_height: float | None = None) -> TakeoffSchedule:
    """Chapter 4's DSatur batches at their smallest uniform safe delay, as launch times.

    Parameters
    ----------
    data : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths, unchanged (on a uniform clock). The threshold is
        ``2R + margin`` of the Swarm's :class:`~uavstudy.icdab.SafetyParams`
        (the paper's ``R`` and no margin for anything else).
    launch_tolerance : float
        Seconds every launch may err by.
    cap : float
        Largest take-off makespan allowed, seconds.
    shifts : ForbiddenShifts, optional
        The exact forbidden shifts of these paths at the threshold (used only
        with a tolerance or a ground rule where grounded UAVs count; computed
        when needed and not given).
    ground, occupied_height
        The ground rule (:func:`.ground.ground_rule`; default ``"absent"``).

    Returns
    -------
    TakeoffSchedule
        ``settings`` adds ``delay_s`` and ``n_batches``.
    """
    from ..icdab import Batches, smallest_safe_delay
    from .ground import ground_rule

    rule = ground_rule(ground, occupied_height)
    swarm, pos, clock, flight = flight_paths(data)
    settings = _settings(swarm, launch_tolerance, cap, rule)
    tol, thr = settings["launch_tolerance_s"], swarm.threshold
    grounded = rule.grounded_count
    exact = (_exact_shifts(pos, clock, flight, thr, shifts, rule) if tol > 0.0 or grounded
             else None)
    groups, _ = _dsatur_groups(swarm, exact, tol)
    if grounded:
        groups = _batch_order(groups, exact)
    batches = Batches(tuple(np.asarray(g, dtype=np.int64) for g in groups), free_batch=False,
                      method="dsatur all", time_model="linear")
    found = smallest_safe_delay(swarm, batches, time_model="linear",
                                max_delay=min(cap / max(len(groups) - 1, 1), clock[-1] + 1.0))
    if not found.safe:
        raise InputError(f"no uniform delay between DSatur's {len(groups)} batches makes the "
                         f"take-off safe within the {cap:g} s cap")
    step = float(np.diff(clock[:2])[0])
    batch = batches.batch_of(swarm.n_uavs)
    m = int(found.delay_samples)
    if tol > 0.0 or grounded:  # grow the delay until no shift is within 2T of a forbidden one
        wide = _padded(exact, tol)
        while wide.violations(batch * m * step).size:
            m += 1
            if len(groups) == 1 or (len(groups) - 1) * m * step > cap:  # no delay helps
                what = (f"keeps launch errors of {tol:g} s safe" if not grounded else
                        f"is safe under the '{rule.name}' ground rule")
                raise InputError(f"no uniform delay between DSatur's {len(groups)} batches "
                                 f"{what} within the {cap:g} s cap")
    settings.update(delay_s=m * step, n_batches=len(groups))
    return TakeoffSchedule(batch * m * step, pos, clock, flight, "dsatur", settings)


def _batch_order(groups, exact: ForbiddenShifts) -> list:
    """DSatur's batches in an order that respects the waiting and landed UAVs where it can.

    A batch whose UAV must launch before a UAV of another passes its pad (or
    land after one passes its destination) goes first: the batches sorted
    topologically by those intervals without end
    (:func:`.greedy.precedence_order` on the batches), DSatur's order kept
    where nothing forces another.
    """
    from .greedy import _precedence_edges, precedence_order

    batch = np.empty(exact.n_uavs, dtype=np.int64)
    for b, members in enumerate(groups):
        batch[np.asarray(members, dtype=np.int64)] = b
    first, second = _precedence_edges(exact)
    a, b = batch[first], batch[second]
    keep = a != b
    k = len(groups)
    between = ForbiddenShifts(k, a[keep], b[keep], np.full(int(keep.sum()), -np.inf),
                              np.zeros(int(keep.sum())), exact.threshold, ground=exact.ground)
    order = precedence_order(between, np.arange(k))
    return [groups[int(g)] for g in order]


def _dsatur_groups(swarm, exact: ForbiddenShifts | None, tol: float):
    """Chapter 4's DSatur batches, and the swarm's conflicts in continuous time.

    The conflict graph is chapter 4's (:func:`uavstudy.icdab.conflict_graph`
    of the swarm's conflicts at its threshold); with a tolerance, or a ground
    rule where grounded UAVs count, it also holds the pairs that conflict at
    some shift within ``2T`` of 0.
    """
    from ..icdab import conflict_graph, dsatur_batches

    report = swarm.conflicts("linear")
    graph = conflict_graph(report)
    if exact is not None and (tol > 0.0 or exact.ground.grounded_count):
        graph.add_edges_from(map(tuple, exact.conflicts_near_zero(2.0 * tol).tolist()))
    return dsatur_batches(graph), report


def plan_batch_offsets(data, *, launch_tolerance: float = 0.0, cap: float = TAKEOFF_CAP_S,
                       shifts: ForbiddenShifts | None = None, ground="absent",
                       occupied_height: float | None = None) -> TakeoffSchedule:
    """DSatur's batches, each at its own earliest safe launch time, in DSatur's order.

    Parameters are those of :func:`plan_dsatur`, whose batches these are. A
    batch with no safe time from the first launch on goes to its latest safe
    time before it (:func:`.greedy.batch_launches`).
    """
    from .greedy import batch_launches
    from .ground import ground_rule

    rule = ground_rule(ground, occupied_height)
    swarm, pos, clock, flight = flight_paths(data)
    settings = _settings(swarm, launch_tolerance, cap, rule)
    tol = settings["launch_tolerance_s"]
    exact = _exact_shifts(pos, clock, flight, swarm.threshold, shifts, rule)
    groups, _ = _dsatur_groups(swarm, exact, tol)
    launch = batch_launches(_padded(exact, tol), groups, cap)
    settings.update(n_batches=len(groups), hair_s=HAIR_S)
    return TakeoffSchedule(launch - launch.min(), pos, clock, flight, "batch-offsets", settings)


#: The first order of the per-UAV planners, in words.
ORDER = ("the densest clusters' UAVs first, in the order of their optimal schedules (MILP), "
         "then the others by the waits their neighbours force, longest first")


def cluster_order(shifts: ForbiddenShifts, n_clusters: int = 3, cluster_size: int = 16,
                  node_limit: int = 200) -> np.ndarray:
    """The first order of :func:`plan_launch_offsets` (see ``ORDER``).

    The clusters are those of the lower bound (:func:`.bounds.dense_clusters`),
    on the intervals the planner avoids; each is solved exactly
    (:func:`.bounds.cluster_optimum`, stopped after ``node_limit`` nodes:
    the best schedule found then) and its UAVs go first, by their launch
    times in it (ties: by index). The take-off hangs on these clusters:
    placed first in an optimal order, each starts at its own bound.
    """
    from .bounds import cluster_optimum, dense_clusters
    from .greedy import wait_order

    _, clusters = dense_clusters(shifts, n_clusters, cluster_size)
    first: list = []
    for cluster in clusters:
        best = cluster_optimum(shifts, cluster, 600.0, node_limit)
        if best["launch_s"] is None:
            continue
        for k in np.lexsort((np.asarray(cluster), np.asarray(best["launch_s"]))).tolist():
            if cluster[k] not in first:
                first.append(cluster[k])
    seen = set(first)
    return np.array(first + [u for u in wait_order(shifts).tolist() if u not in seen],
                    dtype=np.int64)


def plan_launch_offsets(data, *, launch_tolerance: float = 0.0, seed=0,
                        budget: int = DEFAULT_BUDGET, cap: float = TAKEOFF_CAP_S,
                        shifts: ForbiddenShifts | None = None, planner: str = "launch-offsets",
                        flight_s=None, ground="absent",
                        occupied_height: float | None = None) -> TakeoffSchedule:
    """One launch time per UAV: greedy earliest safe times, then squeaky-wheel reordering.

    Parameters
    ----------
    data, launch_tolerance, cap, shifts
        As :func:`plan_dsatur`.
    seed : int
        Of the local search's random moves.
    budget : int
        Rounds of squeaky-wheel reordering (>= 0).
    planner : str
        The name recorded in the schedule.
    flight_s : array_like, optional
        Each UAV's flight duration (default: the whole clock).
    ground, occupied_height
        The ground rule (:func:`.ground.ground_rule`; default ``"absent"``).

    Returns
    -------
    TakeoffSchedule
        ``settings`` adds ``seed``, ``budget``, ``order``, ``first_round_s``
        (the take-off of the first greedy round), ``squeaky_s`` (after the
        reordering, before the ejection moves) and ``hair_s``.
    """
    from .greedy import squeaky_wheel
    from .ground import ground_rule

    rule = ground_rule(ground, occupied_height)
    swarm, pos, clock, flight = flight_paths(data)
    settings = _settings(swarm, launch_tolerance, cap, rule)
    budget = positive_int(budget, "budget", minimum=0)
    seed = positive_int(seed, "seed", minimum=0)
    if flight_s is not None:
        flight = np.asarray(flight_s, dtype=float)
    exact = _exact_shifts(pos, clock, flight, swarm.threshold, shifts, rule)
    padded = _padded(exact, settings["launch_tolerance_s"])
    result = squeaky_wheel(padded, cluster_order(padded), budget=budget, seed=seed, cap=cap)
    settings.update(seed=seed, budget=budget, order=ORDER, first_round_s=result["first_s"],
                    squeaky_s=result["squeaky_s"], hair_s=HAIR_S)
    return TakeoffSchedule(result["launch_s"], pos, clock, flight, planner, settings)


def plan_climb_offsets(data, *, launch_tolerance: float = 0.0,
                       climb_height: float | None = None,
                       join_time: float | None = None, seed=0, budget: int = DEFAULT_BUDGET,
                       cap: float = TAKEOFF_CAP_S, climb=None,
                       shifts: ForbiddenShifts | None = None, ground="absent",
                       occupied_height: float | None = None) -> TakeoffSchedule:
    """:func:`plan_launch_offsets` on the climb-first paths (:func:`.climb.climb_first_paths`).

    Parameters
    ----------
    data, launch_tolerance, seed, budget, cap
        As :func:`plan_launch_offsets`; ``data`` holds the minimum-jerk paths.
    climb_height, join_time : float, optional
        The climb of the profile and the time it joins the path (defaults of
        :func:`.climb.climb_first_paths`).
    climb : ClimbPaths, optional
        Climb-first paths already made (then ``climb_height`` and
        ``join_time`` must be left out).
    shifts : ForbiddenShifts, optional
        The exact forbidden shifts of the climb-first paths at the threshold.
    ground, occupied_height
        The ground rule (:func:`.ground.ground_rule`; default ``"absent"``).

    Returns
    -------
    TakeoffSchedule
        On the climb-first paths (their own clock, :mod:`.climb`);
        ``settings`` adds the profile's parameters.
    """
    from .climb import climb_first_paths

    swarm = takeoff_swarm(data)
    if climb is None:
        climb = climb_first_paths(swarm.trajectories, **{k: v for k, v in (("height", climb_height),
                                                              ("join_time", join_time))
                                           if v is not None})
    elif climb_height is not None or join_time is not None:
        raise InputError("give climb_height and join_time, or climb paths already made, "
                         "not both")
    from ..icdab import Swarm

    plan = plan_launch_offsets(Swarm(climb.positions, swarm.safety, times=climb.times),
                               launch_tolerance=launch_tolerance, seed=seed, budget=budget,
                               cap=cap, planner="climb-offsets", flight_s=climb.flight_s,
                               shifts=shifts, ground=ground, occupied_height=occupied_height)
    return TakeoffSchedule(plan.launch_s, plan.positions, plan.times, plan.flight_s,
                           plan.planner, {**plan.settings, **climb.settings()})


#: Planner name -> its function (the command line's ``--planner`` choices).
PLANNERS = {
    "dsatur": plan_dsatur,
    "batch-offsets": plan_batch_offsets,
    "launch-offsets": plan_launch_offsets,
    "climb-offsets": plan_climb_offsets,
}


def plan_takeoff(data, planner: str = "launch-offsets", **options) -> TakeoffSchedule:
    """Plan a take-off with one of :data:`PLANNERS` (``options``: that planner's keywords)."""
    return PLANNERS[choice(planner, "planner", PLANNERS)](data, **options)


def summarize(schedule: TakeoffSchedule, check, bound=None, *,
              planning_s: float | None = None, in_formation_s=None) -> dict:
    """The record of ``summary.json``: makespans, bound, closest approach, settings, timings.

    Parameters
    ----------
    schedule : TakeoffSchedule
    check : ScheduleCheck
        Its verification (:func:`.verify.verify_takeoff`), as planned.
    bound : LowerBound, optional
        The lower bound on the same paths (:func:`.bounds.lower_bound`): it
        bounds pure launch delays of those fixed paths under the schedule's
        ground rule.
    planning_s : float, optional
        Wall time of the planning, seconds.
    in_formation_s : array_like, shape (n,), optional
        Seconds after its launch at which each UAV is in formation (default 0).

    Returns
    -------
    dict
        Besides the makespans and the check (``safe_as_planned``,
        ``closest_planned_m``: the schedule as planned, never as flown):

        ``formation_s``
            The time from the first launch until every UAV is in formation,
            ``max(L_i + f_i) - min L``. ``f_i`` is what ``in_formation_s``
            gives: 0 for the planners that fly the unchanged paths
            (``dsatur``, ``batch-offsets``, ``launch-offsets``: a UAV is on
            its path from its launch, so ``formation_s`` is the take-off
            makespan) and for ORCA (it flies from its launch; its deviations
            are avoidance, not a take-off phase); for ``climb-offsets`` the
            end of each UAV's climb and take-off join (it is then on its
            minimum-jerk path); for the altitude layers the end of each
            UAV's climb to its layer (it is then at its cruise).
        ``longest_flight_s``
            The longest time a UAV is in the air, ``max F_i``.
    """
    launch = schedule.launch_s
    f = np.zeros(schedule.n_uavs) if in_formation_s is None else np.asarray(in_formation_s,
                                                                             dtype=float)
    out = {"planner": schedule.planner, "n_uavs": schedule.n_uavs,
           "ground": schedule.settings.get("ground", "absent"),
           "takeoff_makespan_s": schedule.takeoff_makespan_s,
           "formation_s": float((launch + f).max() - launch.min()),
           "mission_makespan_s": schedule.mission_makespan_s,
           "longest_flight_s": float(schedule.flight_s.max()),
           "time_grid": schedule.time_grid(),
           "lower_bound_s": None if bound is None else bound.value_s,
           "ratio_to_bound": None if bound is None or bound.value_s <= 0
           else schedule.takeoff_makespan_s / bound.value_s,
           **{k: v for k, v in check.summary().items() if k != "verification_s"},
           "settings": schedule.settings, "planning_s": planning_s,
           "verification_s": check.seconds}
    if bound is not None:
        out["lower_bound"] = bound.summary()
    return out


def timed(fn, *args, **kwargs):
    """``(result, seconds)`` of one call."""
    started = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - started
