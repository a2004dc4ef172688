"""``uavstudy generate`` and ``uavstudy info``: the chapter 1 datasets.

Only argparse and :mod:`._common` at the top: the science is imported inside
the commands, so that ``uavstudy --help`` answers at once.
"""
from __future__ import annotations

import argparse

from ._common import (add_force_flag, add_json_flag, emit_json, float_arg, int_arg,
                      writable_targets)

#: ``uavstudy.data.GENERATORS`` and ``uavstudy.data.FORMATS`` (a test checks they agree).
GENERATORS = ("minjerk", "flight")
FORMATS = ("npz", "csv", "mat")
#: ``uavstudy.data.swarm.RANGE_RULES``, spelt for the command line (a test checks they agree).
RANGE_RULES = ("paper", "constant-density")
_FLIGHT_FLAGS = {"wind_gust": "--wind-gust", "sensor_noise": "--sensor-noise"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the data commands to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "generate", help="generate a swarm dataset",
        description="Generate the swarm's trajectories (paper section 4; the book's Methods and decisions page) and write them "
                    "atomically. minjerk is the exact equivalent of the authors' MATLAB "
                    "minjerkpolytraj pipeline; flight is the closed-loop multirotor simulation. "
                    "An existing file is refused (and left as it is) unless --force.")
    p.add_argument("--generator", choices=GENERATORS, default="minjerk",
                   help="trajectory generator (default: minjerk)")
    p.add_argument("--n-uavs", type=int_arg, default=500, metavar="N",
                   help="number of UAVs, a positive integer (default: 500)")
    p.add_argument("--seed", type=int_arg, default=0, metavar="S",
                   help="seed of the waypoints (and of the flight's gusts and noise), >= 0 "
                        "(default: 0)")
    p.add_argument("--ranges", default="paper", metavar="RULE",
                   help="how the pad and goal areas follow --n-uavs: paper (the paper's areas "
                        "at any count, so density grows with it) or constant-density (the "
                        "horizontal ranges widened by sqrt(N / 500), the density of the "
                        "paper's 500 UAVs); default: paper")
    p.add_argument("--pads", default=None, metavar="LAYOUT",
                   help="take-off pads a practitioner lays out (beyond the paper): grid:SPACING "
                        "(one pad per UAV on a square grid SPACING metres apart, centred on "
                        "the start area) or a CSV file of pad x, y (metres, at least one pad "
                        "per UAV); each destination gets a pad by the matching of smallest "
                        "total distance (default: the paper's random pads)")
    p.add_argument("--destinations", default=None, metavar="LAYOUT",
                   help="landing pads laid out the same way (grid:SPACING centred on the "
                        "destination area, or a CSV file of x, y): each drawn destination moves "
                        "to one by the matching of smallest total distance (default: the "
                        "paper's random destinations)")
    p.add_argument("--out", required=True, metavar="FILE",
                   help="output file; its folder must exist (suffix .npz, .csv or .mat)")
    add_force_flag(p, "--out")
    p.add_argument("--format", choices=FORMATS, default=None,
                   help="file format (default: from the suffix of --out, else npz)")
    p.add_argument("--wind-gust", type=float_arg, default=None, metavar="M_PER_S",
                   help="flight only: standard deviation of the wind gusts, m/s")
    p.add_argument("--sensor-noise", type=float_arg, default=None, metavar="M",
                   help="flight only: standard deviation of the position-sensor noise, m")
    add_json_flag(p)
    p.set_defaults(func=_generate)

    q = sub.add_parser(
        "info", help="summarise a dataset file",
        description="Print a readable summary of a trajectory file (.npz, .csv or the "
                    "authors' .mat layout).")
    q.add_argument("--data", required=True, metavar="PATH",
                   help="a trajectory file: .npz, .csv or the authors' .mat layout")
    add_json_flag(q)
    q.set_defaults(func=_info)


def _flag_names(exc: Exception, names: dict) -> Exception:
    """The same error, naming the command-line flag instead of the Python argument."""
    from .._checks import InputError

    text = str(exc)
    for arg, flag in names.items():
        if text.startswith(arg + " "):
            return InputError(flag + text[len(arg):])
    return exc


def _generate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .._checks import InputError, positive_int
    from .._io import sha256
    from .._memory import require_memory
    from ..data.swarm import generate_swarm, swarm_memory

    n_uavs = positive_int(args.n_uavs, "--n-uavs")
    seed = positive_int(args.seed, "--seed", minimum=0)
    if args.ranges not in RANGE_RULES:
        raise InputError(f"unknown --ranges {args.ranges!r}; valid: {', '.join(RANGE_RULES)}")
    ranges = args.ranges.replace("-", "_")
    out = Path(args.out)
    fmt = args.format or (out.suffix.lstrip(".").lower() if out.suffix else "npz")
    if fmt not in FORMATS:
        raise InputError(f"cannot tell the format of --out {str(out)!r}; use a .npz, .csv or "
                         f".mat suffix or --format")
    from .._checks import existing_file

    for flag, value in (("--pads", args.pads), ("--destinations", args.destinations)):
        if value is not None and not value.startswith("grid:"):
            existing_file(value, f"{flag} file")
    writable_targets([out], "--out", args.force)
    require_memory(swarm_memory(n_uavs, generator=args.generator),
                   f"--n-uavs {n_uavs} ({args.generator})", "ask for fewer UAVs")
    flight = {k: v for k, v in (("wind_gust", args.wind_gust), ("sensor_noise", args.sensor_noise))
              if v is not None}
    if flight and args.generator != "flight":
        raise InputError(f"{', '.join(_FLIGHT_FLAGS[k] for k in flight)} apply only to "
                         f"--generator flight")
    try:
        swarm = generate_swarm(n_uavs, seed=seed, generator=args.generator, ranges=ranges,
                               pads=args.pads, destinations=args.destinations, **flight)
    except InputError as exc:
        raise _flag_names(exc, _FLIGHT_FLAGS) from None
    swarm.save(out, format=fmt)
    record = {"n_uavs": swarm.n_uavs, "n_samples": swarm.n_samples, "generator": args.generator,
              "seed": seed, "path": str(out), "format": fmt, "sha256": sha256(out),
              "pads": swarm.metadata.get("pads"),
              "destinations": swarm.metadata.get("destinations")}
    if args.json:
        emit_json(record)
    else:
        pads = "" if args.pads is None else f", pads {swarm.metadata['pads']}"
        print(f"wrote {swarm.n_uavs} UAVs x {swarm.n_samples} samples ({args.generator}, "
              f"seed {seed}, ranges {args.ranges}{pads}) to {out}\nsha256 {record['sha256']}")
    return 0


def summarise(path: str) -> dict:
    """A JSON-able summary of a trajectory file (keys: ``book/json_records.md``)."""
    from .._io import sha256
    from ..data.trajectory_set import load_trajectories

    s = load_trajectories(path)
    pos = s.positions
    lo, hi = pos.min(axis=(0, 1)), pos.max(axis=(0, 1))
    return {
        "path": str(path),
        "sha256": sha256(path),
        "n_uavs": s.n_uavs,
        "n_samples": s.n_samples,
        "n_waypoints": int(s.waypoints.shape[1]),
        "time_span_s": [float(s.times[0]), float(s.times[-1])],
        "time_points_s": s.time_points.tolist(),
        "bounds_m": {a: [float(lo[i]), float(hi[i])] for i, a in enumerate("xyz")},
        "max_altitude_m": float(pos[:, :, 2].max()),
        "metadata": s.metadata,
    }


def _info(args: argparse.Namespace) -> int:
    info = summarise(args.data)
    if args.json:
        emit_json(info)
        return 0
    meta = info["metadata"]
    t0, t1 = info["time_span_s"]
    print(f"{info['path']}")
    print(f"  sha256      {info['sha256']}")
    print(f"  UAVs        {info['n_uavs']}")
    print(f"  samples     {info['n_samples']} over t = {t0:g} .. {t1:g} s")
    print(f"  waypoints   {info['n_waypoints']} at t = "
          f"{', '.join(f'{t:g}' for t in info['time_points_s'])} s")
    for a, (lo, hi) in info["bounds_m"].items():
        print(f"  {a} range     {lo:10.3f} .. {hi:10.3f} m")
    print(f"  generator   {meta.get('generator', 'unknown')}")
    for key in sorted(k for k in meta if k != "generator"):
        print(f"  {key:<11} {meta[key]}")
    return 0
