"""``uavstudy fly``: the flown acceptance test of a plan, from the command line.

Only argparse and :mod:`._common` at the top: the science is imported inside
the command, so that ``uavstudy --help`` answers at once.
"""
from __future__ import annotations

import argparse

from ._common import add_json_flag, emit_json, float_arg, int_arg

# The library's envelopes, written out so that building the parser imports nothing heavy
# (tests/test_fly_cli.py checks that they agree with uavstudy.takeoff.envelopes).
ENVELOPE_NAMES = ("calm", "default", "gusty")
ENVELOPE_TABLE = (
    # name, gust sd m/s, gust tau s, gust correlation, wind m/s, wind from deg,
    # nav noise m, nav bias m, bias tau s, fix rate Hz, launch jitter s
    ("calm", 0.0, 3.0, 0.5, 0.0, 0.0, 0.0, 0.0, 60.0, 10.0, 0.0),
    ("default", 0.5, 3.0, 0.5, 0.0, 0.0, 0.02, 0.0, 60.0, 10.0, 0.0),
    ("gusty", 1.5, 3.0, 0.5, 0.0, 0.0, 0.02, 0.02, 60.0, 10.0, 0.1),
)
# flag: the envelope field it changes
OVERRIDES = {"gust_sd": "gust_sd_m_s", "gust_correlation": "gust_correlation",
             "wind_speed": "wind_speed_m_s", "wind_from": "wind_from_deg",
             "nav_noise": "nav_noise_m", "nav_bias": "nav_bias_m",
             "launch_jitter": "launch_jitter_s"}
EXIT_FAILED = 3


def _wrap(text: str) -> str:
    import textwrap

    return textwrap.fill(text, 79)


def _envelope_help() -> str:
    head = ("envelope   gust m/s  tau s   rho  wind m/s  from deg  nav noise m  nav bias m  "
            "bias tau s  fixes Hz  jitter s")
    rows = [f"{r[0]:<10} {r[1]:>8g} {r[2]:>6g} {r[3]:>5g} {r[4]:>9g} {r[5]:>9g} {r[6]:>12g} "
            f"{r[7]:>11g} {r[8]:>11g} {r[9]:>9g} {r[10]:>9g}" for r in ENVELOPE_TABLE]
    return "\n".join([head] + rows)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``fly`` command to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "fly", help="the flown acceptance test: fly a plan over many draws of the air "
                    "(beyond the paper)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=_wrap("Fly a plan (any planner's launch.json and paths.npz, as uavstudy takeoff "
                    "writes them) with the tracking autopilot over N independent draws of an "
                    "envelope's air (draw d has flight seed S + d), and check every draw on the "
                    "true state at every 50 Hz step, in continuous time between steps, at 2R. "
                    "A draw fails when two UAVs taking part come closer than 2R at any "
                    "instant. Writes OUT/draws.csv (one row per draw), OUT/summary.json (the "
                    "envelope, n_failed, the risk of a mission losing 2R with its exact "
                    "Clopper-Pearson bounds, separation quantiles) and, with --keep K, "
                    "OUT/draw_K.npz (every UAV's true position at every step: 100-230 MB). "
                    "Exit status: 0 when no draw fails, 3 when some draw fails, 2 on bad "
                    "input (nothing is written)."),
        epilog="The named envelopes (--envelope; the flags below change one value):\n\n"
               + _envelope_help()
               + "\n\n" + _wrap("rho: share of the gust variance all UAVs feel alike (a "
                                  "shared gust plus one per UAV). The autopilot flies on the "
                                  "navigation fixes (bias + noise), held between fixes; the "
                                  "gusts are drawn on the fixes' grid."))
    p.add_argument("--plan", required=True, metavar="DIR",
                   help="a plan's folder: launch.json and paths.npz (uavstudy takeoff --out-dir)")
    p.add_argument("--draws", type=int_arg, default=10, metavar="N",
                   help="independent draws of the air, >= 1 (default: 10)")
    p.add_argument("--envelope", default="default", choices=ENVELOPE_NAMES,
                   help="the air (table below; default: default)")
    p.add_argument("--flight-seed", type=int_arg, default=0, metavar="S",
                   help="seed of draw 0, >= 0; draw d has S + d (default: 0)")
    p.add_argument("--keep", type=int_arg, action="append", default=[], metavar="K",
                   help="write OUT/draw_K.npz of draw K (repeatable)")
    p.add_argument("--ground", default="absent", choices=("absent", "present"),
                   help="absent: a UAV takes part from its launch to its landing as flown; "
                        "present: also as a point on its pad before and where it landed after "
                        "(default: absent)")
    p.add_argument("--gust-sd", type=float_arg, default=None, metavar="W",
                   help="change the envelope's gust standard deviation, m/s, in [0, 20]")
    p.add_argument("--gust-correlation", type=float_arg, default=None, metavar="RHO",
                   help="change the shared share of the gust variance, in [0, 1]")
    p.add_argument("--wind-speed", type=float_arg, default=None, metavar="V",
                   help="change the mean wind, m/s, in [0, 30]")
    p.add_argument("--wind-from", type=float_arg, default=None, metavar="DEG",
                   help="change the direction the mean wind blows from, degrees clockwise "
                        "from north")
    p.add_argument("--nav-noise", type=float_arg, default=None, metavar="M",
                   help="change the white navigation noise per fix, metres, in [0, 10]")
    p.add_argument("--nav-bias", type=float_arg, default=None, metavar="M",
                   help="change the navigation bias's standard deviation, metres, in [0, 10]")
    p.add_argument("--launch-jitter", type=float_arg, default=None, metavar="S",
                   help="change the launch error's standard deviation, seconds, in [0, 10]")
    p.add_argument("--workers", type=int_arg, default=1, metavar="W",
                   help="processes that share the draws, >= 1; the result does not depend on "
                        "it (default: 1)")
    p.add_argument("--out-dir", required=True, metavar="OUT",
                   help="a new folder for the files (its parent must exist)")
    p.add_argument("--force", action="store_true", help="replace the files of an existing OUT")
    add_json_flag(p)
    p.set_defaults(func=_fly)


def _envelope(args: argparse.Namespace):
    from ..takeoff.envelopes import envelope

    changes = {field: getattr(args, flag) for flag, field in OVERRIDES.items()
               if getattr(args, flag) is not None}
    try:
        return envelope(args.envelope, **changes)
    except Exception as exc:  # one line naming the flag
        from .._checks import InputError

        if isinstance(exc, InputError):
            text = str(exc)
            for flag, field in OVERRIDES.items():
                text = text.replace(field, "--" + flag.replace("_", "-"))
            raise InputError(text) from None
        raise


def _check(args: argparse.Namespace):
    """Refuse bad values before any work (one line, exit status 2); return plan and envelope."""
    from pathlib import Path

    from .._checks import InputError, positive_int
    from ..takeoff.schedule import read_schedule

    positive_int(args.draws, "--draws")
    positive_int(args.workers, "--workers")
    positive_int(args.flight_seed, "--flight-seed", minimum=0)
    for k in args.keep:
        positive_int(k, "--keep", minimum=0, maximum=args.draws - 1)
    env = _envelope(args)
    folder = Path(args.plan)
    if not folder.is_dir():
        raise InputError(f"--plan {str(folder)!r} is not a folder")
    schedule = read_schedule(folder)
    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out-dir {str(out)!r} is not a folder")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"the parent folder of --out-dir {str(out)!r} does not exist")
    if out.exists() and not args.force:
        raise InputError(f"--out-dir {str(out)!r} exists; pass --force to replace its files")
    return schedule, env


def _fly(args: argparse.Namespace) -> int:
    from ..takeoff.acceptance import fly_plan, write_acceptance

    schedule, env = _check(args)
    result = fly_plan(schedule, env, args.draws, args.flight_seed, ground=args.ground,
                      keep=args.keep, workers=args.workers)
    summary = {**result.summary, "plan_dir": str(args.plan)}
    result = type(result)(result.draws, summary, result.kept)
    written = write_acceptance(result, args.out_dir, ground=args.ground, force=args.force)
    record = {**summary, "written_files": [str(p) for p in written]}
    if args.json:
        emit_json(record)
    else:
        _print_text(record)
    return EXIT_FAILED if result.n_failed else 0


def _print_text(s: dict) -> None:
    plan, risk, q = s["plan"], s["risk"], s["min_separation_quantiles_m"]
    print(f"{plan.get('planner')} plan of {plan.get('n_uavs')} UAVs flown {s['n_draws']} times "
          f"in the {s['envelope']['name']!r} envelope (ground {s['ground']}, 2R = "
          f"{2 * s['collision_radius_m']:g} m)")
    print(f"  failed        {s['n_failed']} of {s['n_draws']} draws "
          f"({s['pairs_below_2r_total']} pairs below 2R in all)")
    lo, hi = risk["interval_95"]
    print(f"  risk          {risk['estimate']:.4f} per mission; one-sided 95 % bound "
          f"{risk['upper_95_one_sided']:.4f}; two-sided 95 % [{lo:.4f}, {hi:.4f}]")
    print(f"  closest       p0.1 {q['p0_1']:.4f} m, p1 {q['p1']:.4f} m, p50 {q['p50']:.4f} m "
          f"over the draws")
    e = s["max_tracking_error_m"]
    print(f"  tracking      largest error per draw: median {e['median']:.3f} m "
          f"[{e['low']:.3f}, {e['high']:.3f}]")
    print(f"  as flown      take-off {s['takeoff_s']['median']:.2f} s, mission "
          f"{s['mission_end_s']['median']:.2f} s (medians)")
    print(f"  {s['statement']}")
    for path in s["written_files"]:
        print(f"  wrote         {path}")
