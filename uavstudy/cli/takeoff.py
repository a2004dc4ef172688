"""``uavstudy takeoff``: the study's own take-off planners from the command line.

Only argparse and :mod:`._common` at the top: the science is imported inside
the command, so that ``uavstudy --help`` answers at once.
"""
from __future__ import annotations

import argparse

from ._common import add_json_flag, emit_json, float_arg, int_arg, writable_targets

# The library's names and defaults, written out so that building the parser imports
# nothing heavy (tests/test_takeoff_cli.py checks that they agree with uavstudy.takeoff).
PLANNERS = ("dsatur", "batch-offsets", "launch-offsets", "climb-offsets")
# The practitioners' baselines (uavstudy.takeoff.orca and .layers): they change the paths.
BASELINES = ("orca", "layers")
LAYER_LAUNCH = ("waves", "at_once")
ENVELOPES = ("calm", "default", "gusty")  # uavstudy.takeoff.ENVELOPES
CAP_S = 3600.0
DEFAULT_BUDGET = 60
CLIMB_HEIGHT = 0.0
JOIN_TIME = 30.0
# uavstudy.takeoff.ground.GROUND_RULES and OCCUPIED_HEIGHT_M
GROUND_RULES = ("absent", "present", "occupied")
OCCUPIED_HEIGHT = 1.0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``takeoff`` command to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "takeoff", help="plan a safe take-off: launch times per UAV (beyond the paper)",
        description="Plan every UAV's launch time so that no two come closer than 2R + margin "
                    "in continuous time (straight flight between samples, each UAV in the "
                    "air from its launch to its landing), also when every launch errs by up "
                    "to the launch tolerance. Writes DIR/launch.json (launch_s and flight_s, "
                    "one number per UAV), DIR/paths.npz (the planned paths on their flight "
                    "clock) and DIR/summary.json (makespans, the time until every UAV is in "
                    "formation, a proven lower bound, the closest approach as planned, "
                    "timings; safe_as_planned says whether the plan keeps 2R + margin, never "
                    "whether a flight does). The baselines orca and layers change the "
                    "paths and write the same three files; --fly adds DIR/flown.npz (one "
                    "draw of the air, every UAV's true position at every 50 Hz step). "
                    f"The take-off may last {CAP_S:g} s at most: "
                    "a margin that the pads alone make longer is refused.")
    p.add_argument("--data", required=True, metavar="FILE",
                   help="trajectory file: .npz, .csv or the authors' .mat layout")
    p.add_argument("--planner", required=True, choices=PLANNERS + BASELINES,
                   help="dsatur: chapter 4's DSatur batches at their smallest uniform delay; "
                        "batch-offsets: the same batches, each at its own earliest safe time; "
                        "launch-offsets: one launch time per UAV (greedy, squeaky-wheel "
                        "reordering, ejection moves); climb-offsets: the same on climb-first "
                        "paths; orca: ORCA in the horizontal plane with the planned vertical "
                        "profile (needs the extra orca); layers: altitude layers with the "
                        "fewest launch waves the pads need")
    p.add_argument("--collision-radius", type=float_arg, default=0.5, metavar="R",
                   help="radius R of each UAV's collision sphere, metres, > 0 (default: 0.5)")
    p.add_argument("--margin", type=float_arg, default=0.0, metavar="M",
                   help="metres added to 2R, >= 0 (default: 0)")
    p.add_argument("--launch-tolerance", type=float_arg, default=0.0, metavar="S",
                   help="seconds by which every launch may err, >= 0 (default: 0)")
    p.add_argument("--search-seed", type=int_arg, default=0, metavar="S",
                   help="seed of the planner's local search, >= 0 (default: 0); --fly's air "
                        "has its own, --flight-seed")
    p.add_argument("--ground", default="absent", choices=GROUND_RULES,
                   help="what a UAV is before its launch and after its landing: absent (not "
                        "there), present (a point on its pad, chapter 4's rule) or occupied "
                        "(an obstacle: the column above its pad, --occupied-height high, kept "
                        "2R + margin from); default: absent")
    p.add_argument("--occupied-height", type=float_arg, default=None, metavar="H",
                   help=f"--ground occupied: height of a grounded UAV's column, metres, in "
                        f"[0, 100] (default: {OCCUPIED_HEIGHT:g})")
    p.add_argument("--budget", type=int_arg, default=DEFAULT_BUDGET, metavar="N",
                   help=f"rounds of squeaky-wheel reordering, >= 0 (default: {DEFAULT_BUDGET})")
    p.add_argument("--climb-height", type=float_arg, default=None, metavar="H",
                   help=f"climb-offsets: vertical climb from the pad, metres, >= 0 "
                        f"(default: {CLIMB_HEIGHT:g})")
    p.add_argument("--join-time", type=float_arg, default=None, metavar="S",
                   help=f"climb-offsets: time on the path's clock at which the profile joins "
                        f"it, seconds, a sample (default: {JOIN_TIME:g})")
    p.add_argument("--orca-launches", default=None, metavar="FILE",
                   help="orca: launch each UAV at the launch_s of this launch.json (another "
                        "planner's schedule of the same paths; default: all at once)")
    p.add_argument("--layers-launch", default="waves", choices=LAYER_LAUNCH,
                   help="layers: the fewest launch waves the pads need, or every UAV at once "
                        "(default: waves)")
    p.add_argument("--altitude-cap", type=float_arg, default=None, metavar="Z",
                   help="layers: the highest layer allowed, metres, >= 0 (default: none); a "
                        "colouring that needs a higher one is refused")
    p.add_argument("--fly", action="store_true",
                   help="also fly one draw of the air with the tracking autopilot (the "
                        "envelope --envelope, the flight seed --flight-seed) and check it on "
                        "the true state at every 50 Hz step: DIR/flown.npz (every UAV's true "
                        "position at every step, the format of uavstudy fly --keep) and that "
                        "draw's closest approach and pairs below 2R in the summary. One draw "
                        "states no risk: uavstudy fly --plan DIR flies many")
    p.add_argument("--envelope", default=None, choices=ENVELOPES,
                   help="--fly: the air (uavstudy fly --help tabulates them; default: "
                        "default)")
    p.add_argument("--flight-seed", type=int_arg, default=None, metavar="S",
                   help="--fly: seed of the draw of the air, >= 0, separate from --search-seed "
                        "(default: 0)")
    p.add_argument("--rotorpy", type=int_arg, default=0, metavar="K",
                   help="--fly: also fly the K UAVs of the closest pairs with RotorPy's SE(3) "
                        "controller in the same gusts and compare (needs the extra rotorpy; "
                        "about a minute per UAV; default: 0, none)")
    p.add_argument("--out-dir", required=True, metavar="DIR",
                   help="a new folder for the three files (its parent must exist)")
    p.add_argument("--force", action="store_true",
                   help="replace the files of an existing --out-dir")
    add_json_flag(p)
    p.set_defaults(func=_takeoff)


def _check(args: argparse.Namespace) -> None:
    """Refuse bad values before any work (one line, exit status 2)."""
    from pathlib import Path

    from .._checks import InputError, existing_file, positive, positive_int, real

    existing_file(args.data, "--data file")
    positive(args.collision_radius, "--collision-radius")
    real(args.margin, "--margin", minimum=0.0)
    real(args.launch_tolerance, "--launch-tolerance", minimum=0.0)
    positive_int(args.search_seed, "--search-seed", minimum=0)
    positive_int(args.budget, "--budget", minimum=0)
    if args.occupied_height is not None:
        if args.ground != "occupied":
            raise InputError("--occupied-height applies only to --ground occupied")
        real(args.occupied_height, "--occupied-height", minimum=0.0, maximum=100.0)
    if args.planner != "climb-offsets" and (args.climb_height is not None
                                            or args.join_time is not None):
        raise InputError("--climb-height and --join-time apply only to --planner climb-offsets")
    baseline = args.planner in BASELINES
    if baseline and args.ground != "absent":
        raise InputError(f"--ground {args.ground} applies only to the take-off planners "
                         f"({', '.join(PLANNERS)}), not to --planner {args.planner}")
    if baseline and args.launch_tolerance > 0:
        raise InputError(f"--launch-tolerance applies only to the take-off planners "
                         f"({', '.join(PLANNERS)}), not to --planner {args.planner}")
    if args.orca_launches is not None and args.planner != "orca":
        raise InputError("--orca-launches applies only to --planner orca")
    if args.layers_launch != "waves" and args.planner != "layers":
        raise InputError("--layers-launch applies only to --planner layers")
    if args.altitude_cap is not None:
        if args.planner != "layers":
            raise InputError("--altitude-cap applies only to --planner layers")
        real(args.altitude_cap, "--altitude-cap", minimum=0.0)
    if not args.fly and (args.envelope is not None or args.flight_seed is not None
                         or args.rotorpy):
        raise InputError("--envelope, --flight-seed and --rotorpy apply only with --fly")
    if args.flight_seed is not None:
        positive_int(args.flight_seed, "--flight-seed", minimum=0)
    positive_int(args.rotorpy, "--rotorpy", minimum=0)
    if args.planner == "orca":
        from ..takeoff.orca import _pyrvo

        _pyrvo()  # a missing extra: one line naming it, before any work
    if args.rotorpy:
        from ..takeoff.rotorpy import _rotorpy

        _rotorpy()
    if args.orca_launches is not None:
        existing_file(args.orca_launches, "--orca-launches file")
    if args.climb_height is not None:
        real(args.climb_height, "--climb-height", minimum=0.0)
    if args.join_time is not None:
        positive(args.join_time, "--join-time")
    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out-dir {str(out)!r} is not a folder")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"the parent folder of --out-dir {str(out)!r} does not exist")
    if out.exists():  # the same refusal as every writer's (cli/_common.py)
        names = ["launch.json", "paths.npz", "summary.json"] + (["flown.npz"] if args.fly
                                                                 else [])
        writable_targets([out / n for n in names], "--out-dir", args.force, folder=out)


def _orca_launches(path: str, n_uavs: int):
    """The launch_s of another schedule's launch.json, one number per UAV (one line if not)."""
    import json

    import numpy as np

    from .._checks import InputError, finite_array

    try:
        record = json.loads(open(path, encoding="utf-8").read())
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read --orca-launches {path!r}: {exc}") from None
    if not isinstance(record, dict) or "launch_s" not in record:
        raise InputError(f"--orca-launches {path!r} holds no launch_s (a launch.json of "
                         f"uavstudy takeoff)")
    launch = finite_array(record["launch_s"], "launch_s of --orca-launches", ndim=1)
    if launch.size != n_uavs:
        raise InputError(f"--orca-launches {path!r} has {launch.size} launch times for "
                         f"{n_uavs} UAVs")
    return np.asarray(launch) - float(launch.min())


def _baseline(args: argparse.Namespace, swarm):
    """ORCA or the altitude layers as a take-off schedule, its check and its summary."""
    from .._checks import InputError
    from ..takeoff import TakeoffSchedule, summarize, verify_takeoff
    from ..takeoff.layers import layer_takeoff
    from ..takeoff.orca import orca_takeoff

    clock = swarm.trajectories.times - swarm.trajectories.times[0]
    radius, margin = args.collision_radius, args.margin
    if args.planner == "orca":
        launch = (None if args.orca_launches is None
                  else _orca_launches(args.orca_launches, swarm.n_uavs))
        run = orca_takeoff(swarm.positions, clock, launch, radius, margin, seed=args.search_seed)
    else:
        try:
            run = layer_takeoff(swarm.positions, clock, radius, margin, launch=args.layers_launch,
                                altitude_cap=args.altitude_cap)
        except InputError as exc:
            raise InputError(str(exc).replace("altitude cap", "--altitude-cap", 1)) from None
    settings = {**run.settings, "launch_tolerance_s": 0.0}
    schedule = TakeoffSchedule(run.launch_s, run.positions, run.times, run.flight_s,
                               run.planner, settings)
    check = verify_takeoff(schedule)
    summary = summarize(schedule, check, None, planning_s=run.run_seconds,
                        in_formation_s=run.in_formation_s)
    summary["baseline"] = {k: v for k, v in run.metrics().items()
                           if k not in ("planner", "n_uavs")}
    return schedule, summary


def _fly(args: argparse.Namespace, schedule) -> tuple:
    """One draw of the air with the tracking autopilot, checked at 2R on the true state."""
    from ..takeoff import check_tracked, fly_tracked
    from ..takeoff.acceptance import CHECKED, draw_record, write_draw

    env, seed = args.envelope or "default", args.flight_seed or 0
    flight = fly_tracked(schedule, env, seed)
    radius = args.collision_radius
    check = check_tracked(flight, radius, reach=2.0 * radius + max(0.5, args.margin))
    figures = {**draw_record(0, flight, check), "envelope": flight.envelope.parameters(),
               "checked": CHECKED,
               "note": "one draw of the air: no statement of safety as flown, which needs a "
                       "risk over many draws (uavstudy fly --plan DIR)"}
    figures.pop("draw")
    out = {"flown_one_draw": figures}
    if args.rotorpy:
        from ..takeoff.rotorpy import compare_tracking_with_rotorpy

        out["rotorpy"] = compare_tracking_with_rotorpy(schedule, None, env, radius,
                                                       flight_seed=seed,
                                                       n_uavs=args.rotorpy).summary()
    return (lambda path: write_draw(path, flight, check)), out


def _takeoff(args: argparse.Namespace) -> int:
    from ..data.trajectory_set import load_trajectories
    from ..icdab import SafetyParams, Swarm
    from ..takeoff.run import run_takeoff

    _check(args)
    paths = load_trajectories(args.data)
    swarm = Swarm(paths, SafetyParams(collision_radius=args.collision_radius,
                                      margin=args.margin))
    if args.planner in BASELINES:
        schedule, summary = _baseline(args, swarm)
    else:
        run = run_takeoff(swarm, args.planner, launch_tolerance=args.launch_tolerance,
                          search_seed=args.search_seed, budget=args.budget,
                          climb_height=args.climb_height, join_time=args.join_time,
                          ground=args.ground, occupied_height=args.occupied_height)
        schedule, summary = run.schedule, run.summary()
    summary = {"data": str(args.data), **summary}
    flown = None
    if args.fly:
        flown, figures = _fly(args, schedule)
        summary.update(figures)
    source = paths if args.planner not in ("climb-offsets",) + BASELINES else None
    written = schedule.save(args.out_dir, summary, force=args.force, source=source,
                            flown=flown)
    summary["written_files"] = [str(p) for p in written]
    if args.json:
        emit_json(summary)
        return 0
    _print_text(summary)
    return 0


def _print_text(s: dict) -> None:
    st = s["settings"]
    print(f"{s['planner']} take-off of {s['n_uavs']} UAVs: threshold {s['threshold_m']:g} m "
          f"(2R = {2 * st['collision_radius_m']:g} m + margin {st['margin_m']:g} m), launch "
          f"tolerance {st['launch_tolerance_s']:g} s")
    ratio = "" if s["ratio_to_bound"] is None else f" ({s['ratio_to_bound']:.3f}x)"
    bound = ("no lower bound (the paths changed)" if s["lower_bound_s"] is None
             else f"lower bound {s['lower_bound_s']:.2f} s{ratio}")
    print(f"  take-off      {s['takeoff_makespan_s']:.2f} s; in formation "
          f"{s['formation_s']:.2f} s; mission {s['mission_makespan_s']:.2f} s (longest flight "
          f"{s['longest_flight_s']:.2f} s); {bound}")
    if s["planner"] == "climb-offsets":
        c = s["climb"]
        print(f"                climb-first paths: joins of {c['join_duration_s_range'][0]:g}-"
              f"{c['join_duration_s_range'][1]:g} s within the trackable limits, "
              f"{c['n_samples']} samples ({s['time_grid']}); the bound is that of launch "
              f"delays of these paths")
    closest = ("none within reach" if s["closest_planned_m"] is None
               else f"{s['closest_planned_m']:.6f} m")
    state = ("safe as planned" if s["safe_as_planned"]
             else f"NOT safe as planned: {s['n_pairs_below_threshold']} pairs below")
    print(f"  check         {state} in continuous time (ground rule {s['ground']}); closest "
          f"approach {closest}")
    if st["launch_tolerance_s"] > 0:
        tol = ("safe" if s["safe_as_planned_within_tolerance"] else
               f"{s['n_pairs_unsafe_within_tolerance']} pairs unsafe")
        print(f"                under launch errors within {st['launch_tolerance_s']:g} s: {tol}")
    if "baseline" in s:
        b = s["baseline"]
        print(f"  {s['planner']:<13} {b['n_reached']}/{s['n_uavs']} UAVs reach their goal; "
              f"{b['pad_pairs']} pad pairs below 2R, {b['pairs_below_2r_beyond_pads']} pairs "
              f"beyond them")
    if "flown_one_draw" in s:
        f = s["flown_one_draw"]
        print(f"  one draw      in the {f['envelope']['name']!r} envelope (flight seed "
              f"{f['flight_seed']}): closest {f['min_separation_m']:.6f} m; "
              f"{f['pairs_below_2r']} pairs below 2R; tracking error max "
              f"{f['max_tracking_error_m']:.3f} m (a risk needs uavstudy fly)")
    if "rotorpy" in s:
        r = s["rotorpy"]
        print(f"  RotorPy       {r['n_uavs']} closest UAVs: tracking error max "
              f"{r['tracking_error_max_m']:.3f} m (tracking autopilot) / "
              f"{r['rotorpy_error_max_m']:.3f} m (RotorPy); closest "
              f"{r['tracking_closest_m']:.3f} / {r['rotorpy_closest_m']:.3f} m")
    bound_s = f", bound {s['lower_bound']['seconds']:.2f}" if "lower_bound" in s else ""
    print(f"  seconds       planning {s['planning_s']:.2f}, verification "
          f"{s['verification_s']:.2f}{bound_s}")
    for path in s["written_files"]:
        print(f"  wrote         {path}")
