"""``uavstudy generate`` and ``uavstudy info``: the chapter 1 datasets."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .._checks import InputError
from .._io import sha256
from ._common import add_json_flag, emit_json, float_arg, int_arg


def register(sub) -> None:
    """Add the data commands to the ``uavstudy`` parser."""
    from ..data.swarm import GENERATORS
    from ..data.trajectory_set import FORMATS

    p = sub.add_parser(
        "generate", help="generate a swarm dataset",
        description="Generate the swarm's trajectories (SPEC section 1) and write them "
                    "atomically. minjerk is the exact equivalent of the authors' MATLAB "
                    "minjerkpolytraj pipeline; flight is the closed-loop multirotor simulation.")
    p.add_argument("--generator", choices=GENERATORS, default="minjerk",
                   help="trajectory generator (default: minjerk)")
    p.add_argument("--n-uavs", type=int_arg, default=500, metavar="N",
                   help="number of UAVs, a positive integer (default: 500)")
    p.add_argument("--seed", type=int_arg, default=0, metavar="S",
                   help="seed of numpy.random.default_rng, >= 0 (default: 0)")
    p.add_argument("--out", required=True, metavar="PATH",
                   help="output file; its folder must exist (suffix .npz, .csv or .mat)")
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
    q.add_argument("path", metavar="PATH", help="a trajectory file")
    add_json_flag(q)
    q.set_defaults(func=_info)


def _generate(args) -> int:
    from ..data.swarm import generate_swarm

    out = Path(args.out)
    fmt = args.format or (out.suffix.lstrip(".").lower() if out.suffix else "npz")
    if fmt not in ("npz", "csv", "mat"):
        raise InputError(f"cannot tell the format of {str(out)!r}; use a .npz, .csv or .mat suffix or --format")
    if not out.parent.is_dir():
        raise InputError(f"output folder {str(out.parent)!r} does not exist")
    flight = {k: v for k, v in (("wind_gust", args.wind_gust), ("sensor_noise", args.sensor_noise))
              if v is not None}
    swarm = generate_swarm(args.n_uavs, seed=args.seed, generator=args.generator, **flight)
    swarm.save(out, format=fmt)
    record = {"n_uavs": swarm.n_uavs, "n_samples": swarm.n_samples, "generator": args.generator,
              "seed": args.seed, "path": str(out), "sha256": sha256(out)}
    if args.json:
        emit_json(record)
    else:
        print(f"wrote {swarm.n_uavs} UAVs x {swarm.n_samples} samples ({args.generator}, "
              f"seed {args.seed}) to {out}\nsha256 {record['sha256']}")
    return 0


def summarise(path) -> dict:
    """A JSON-able summary of a trajectory file."""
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
        "time_span": [float(s.times[0]), float(s.times[-1])],
        "time_points": s.time_points.tolist(),
        "bounds": {a: [float(lo[i]), float(hi[i])] for i, a in enumerate("xyz")},
        "max_altitude": float(pos[:, :, 2].max()),
        "metadata": s.metadata,
    }


def _info(args) -> int:
    info = summarise(args.path)
    if args.json:
        emit_json(info)
        return 0
    meta = info["metadata"]
    print(f"{info['path']}")
    print(f"  sha256      {info['sha256']}")
    print(f"  UAVs        {info['n_uavs']}")
    print(f"  samples     {info['n_samples']} over t = {info['time_span'][0]:g} .. {info['time_span'][1]:g} s")
    print(f"  waypoints   {info['n_waypoints']} at t = {', '.join(f'{t:g}' for t in info['time_points'])} s")
    for a, (lo, hi) in info["bounds"].items():
        print(f"  {a} range     {lo:10.3f} .. {hi:10.3f} m")
    print(f"  generator   {meta.get('generator', 'unknown')}")
    for key in sorted(k for k in meta if k != "generator"):
        print(f"  {key:<11} {meta[key]}")
    return 0
