"""``uavstudy icdab`` and ``uavstudy sweep-safe-distance``: chapter 4 from the command line.

Only argparse and :mod:`._common` at the top: the science is imported inside
the commands, so that ``uavstudy --help`` answers at once.
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ._common import (add_force_flag, add_json_flag, emit_json, float_arg, int_arg,
                      show_progress, writable_targets)

AFTER_AVOIDANCE = "trajectories_after_avoidance.npz"
BATCHES = "batches.json"

# The library's names, written out so that building the parser imports nothing heavy
# (tests/test_cli_icdab.py checks that they agree with uavstudy.icdab).
MODES = ("modified", "standard")
PADDINGS = ("triangle", "smooth")
TIME_MODELS = ("samples", "linear")
DIRECTIONS = ("z", "away")
ALIGNMENTS = ("centred", "as_coded")
GROUND_RULES = ("present", "absent")
DEFAULT_BUDGET = 20_000


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ICDAB commands to the ``uavstudy`` parser."""

    def common(p: argparse.ArgumentParser, safe_distance: bool = True) -> None:
        p.add_argument("--data", required=True, metavar="PATH",
                       help="trajectory file: .npz, .csv or the authors' .mat layout")
        p.add_argument("--collision-radius", type=float_arg, default=0.5, metavar="R",
                       help="radius R of each UAV's collision sphere, metres, > 0 (default: 0.5)")
        p.add_argument("--threshold", type=float_arg, default=None, metavar="M",
                       help="distance threshold, metres, > 0 (default: 2R; the authors' "
                            "detection script uses 0.5)")
        if safe_distance:
            p.add_argument("--safe-distance", type=float_arg, default=0.5, metavar="M",
                           help="extra distance between the spheres; the padding peaks at "
                                "2R + safe distance; metres, > 0 (default: 0.5)")
        p.add_argument("--limit", type=int_arg, default=10, metavar="N",
                       help="manipulations allowed per UAV in modified mode, >= 1 (default: 10)")
        p.add_argument("--k", type=int_arg, default=5, metavar="K",
                       help="half-width of the padding window, samples, >= 1 (default: 5)")
        p.add_argument("--padding", choices=PADDINGS, default="triangle",
                       help="shape of a manoeuvre: triangle is the paper's padding array; "
                            "smooth a lift sized to the flight model's speed and acceleration "
                            "limits (beyond the paper) (default: triangle)")
        p.add_argument("--direction", choices=DIRECTIONS, default="z",
                       help="z lifts UAV1 (the paper); away moves it along the 3-D line "
                            "from UAV2 (default: z)")
        p.add_argument("--alignment", choices=ALIGNMENTS, default="centred",
                       help="centred: window centred on the collision, take-off and landing "
                            "samples fixed; as_coded: the authors' loop (default: centred)")
        p.add_argument("--ground", choices=GROUND_RULES, default="absent",
                       help="before launch a UAV waits on its start point and after landing "
                            "stays at its destination (present), or is not in the airspace "
                            "(absent) (default: absent)")
        p.add_argument("--time-model", dest="time_model", choices=TIME_MODELS,
                       default="linear",
                       help="where the batching and the schedule check distances: linear, in "
                            "continuous time for straight flight between samples; samples, at "
                            "the samples only (the paper's reading); avoidance always follows "
                            "the paper's rule at the samples (default: linear)")
        p.add_argument("--airborne-only", dest="airborne_only", action="store_true",
                       help="leave every UAV's fixed take-off and landing samples out of the "
                            "checks: a sensitivity case without the pad collisions (needs "
                            "--ground absent)")
        p.add_argument("--no-verify", dest="verify", action="store_false",
                       help="skip the search for a safe delay between batches")

    p = sub.add_parser(
        "icdab", help="collision detection, avoidance and batching (chapter 4)",
        description="Run ICDAB (paper section 3.3) on a dataset: detect collisions (all UAVs "
                    "taking off together), avoid them with the padding array, tracking array "
                    "and batching list, batch the UAVs greedily, and search the smallest delay "
                    "between batches that makes the whole schedule collision-free, checked by "
                    "detection over all UAVs together. Avoidance checks the samples (the "
                    "paper's rule); the batching and the schedule are checked in continuous "
                    "time, for straight flight between samples, unless --time-model samples.")
    common(p)
    p.add_argument("--mode", choices=MODES, default="modified",
                   help="modified: at most --limit manipulations per UAV; standard: no limit, "
                        "stops at --budget (default: modified)")
    p.add_argument("--budget", type=int_arg, default=DEFAULT_BUDGET, metavar="N",
                   help=f"standard mode: stop after N manipulations, >= 1 "
                        f"(default: {DEFAULT_BUDGET})")
    p.add_argument("--out-dir", default=None, metavar="DIR",
                   help=f"existing folder to write {AFTER_AVOIDANCE} (the paths after avoidance) "
                        f"and {BATCHES} (each batch's UAV indices, 0-based, and the delay "
                        f"between batches); a folder that already holds either is refused "
                        f"unless --force")
    add_force_flag(p, f"{AFTER_AVOIDANCE} and {BATCHES} in --out-dir")
    add_json_flag(p)
    p.set_defaults(func=_icdab)

    q = sub.add_parser(
        "sweep-safe-distance", help="ICDAB at several safe distances (the paper's Table 9)",
        description="Run modified ICDAB at every safe distance given and print one row per "
                    "value: collisions after avoidance, listed UAVs, batches, largest batch, "
                    "manipulations and the smallest safe delay. On a terminal a progress bar "
                    "goes to standard error.")
    common(q, safe_distance=False)
    q.add_argument("--values", required=True, metavar="LIST",
                   help="comma-separated safe distances, metres, each > 0 (e.g. 0.5,0.7,1.9)")
    q.add_argument("--out", default=None, metavar="FILE",
                   help="also write the table to this CSV file (its folder must exist)")
    add_force_flag(q, "--out")
    q.add_argument("--no-progress", dest="progress", action="store_false",
                   help="no progress bar")
    add_json_flag(q)
    q.set_defaults(func=_sweep)


def _check_common(args: argparse.Namespace) -> None:
    """Refuse bad values before any work (one line, exit status 2)."""
    from .._checks import existing_file, positive, positive_int

    existing_file(args.data, "--data file")
    positive(args.collision_radius, "--collision-radius")
    if args.threshold is not None:
        positive(args.threshold, "--threshold")
    if getattr(args, "safe_distance", None) is not None:
        positive(args.safe_distance, "--safe-distance")
    positive_int(args.limit, "--limit")
    positive_int(args.k, "--k")
    if args.airborne_only and args.ground == "present":
        from .._checks import InputError

        raise InputError("--airborne-only leaves the pads out of the checks; it needs "
                         "--ground absent (a UAV waiting on its pad is not airborne)")


def _writable_folder(path: str | Path, flag: str) -> Path:
    """An existing folder that a file can really be created in (tried, then removed)."""
    import tempfile

    from .._checks import InputError

    folder = Path(path) if str(path) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{flag} folder {str(folder)!r} does not exist or is not a folder")
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(f"{flag} folder {str(folder)!r} is not writable "
                         f"({exc.strerror})") from None
    return folder


def _load_within_memory(path: str) -> Any:
    """Load the dataset, after checking that ICDAB on it fits in memory (from the file's header)."""
    from .._memory import require_memory
    from ..data.trajectory_set import load_trajectories, trajectory_shape
    from ..icdab.pipeline import icdab_memory

    shape = trajectory_shape(path)
    if shape is not None:
        n, s = shape
        require_memory(icdab_memory(n, s) + n * s * 3 * 8, f"ICDAB on {n} UAVs x {s} samples")
    return load_trajectories(path)


def _icdab(args: argparse.Namespace) -> int:
    import json

    from .._checks import positive_int
    from .._io import atomic_path
    from ..icdab import SafetyParams, Swarm
    from ..icdab.pipeline import run_icdab

    _check_common(args)
    positive_int(args.budget, "--budget")
    folder = _writable_folder(args.out_dir, "--out-dir") if args.out_dir is not None else None
    if folder is not None:
        writable_targets([folder / AFTER_AVOIDANCE, folder / BATCHES], "--out-dir", args.force,
                         folder=folder)
    swarm = _load_within_memory(args.data)
    safety = SafetyParams(args.collision_radius, args.safe_distance, args.threshold)
    result = run_icdab(Swarm(swarm, safety), limit=args.limit, mode=args.mode, k=args.k,
                       padding=args.padding, direction=args.direction,
                       alignment=args.alignment, ground=args.ground, budget=args.budget,
                       verify=args.verify, time_model=args.time_model,
                       airborne_only=args.airborne_only)
    summary = {"data": str(args.data), **result.summary()}
    if folder is not None:
        after = result.after_avoidance()
        sched = result.schedule
        record = {"batches": result.batches.as_lists(), "sizes": result.batches.sizes,
                  "free_batch": result.batches.free_batch,
                  "delay_s": None if sched is None else sched.delta,
                  "delay_samples": None if sched is None else sched.delay_samples,
                  "safe": None if sched is None else bool(sched.safe),
                  "time_model": result.time_model, "ground": result.parameters["ground"],
                  "parameters": result.parameters, "data": str(args.data),
                  "n_uavs": swarm.n_uavs}
        # both files go to temporary names and are renamed only when both are written
        with (atomic_path(folder / AFTER_AVOIDANCE) as tmp_npz,
              atomic_path(folder / BATCHES) as tmp_json):
            after.save(tmp_npz, format="npz")
            tmp_json.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        summary["written_files"] = [str(folder / AFTER_AVOIDANCE), str(folder / BATCHES)]
    if args.json:
        emit_json(summary)
        return 0
    _print_text(summary)
    return 0


def _print_text(s: dict) -> None:
    d, a, b, base, v = (s["detection"], s["avoidance"], s["batching"], s["baseline_batching"],
                        s["verification"])
    p = s["parameters"]
    print(f"ICDAB on {s['n_uavs']} UAVs: R = {p['collision_radius']:g} m, threshold "
          f"{p['threshold']:g} m, safe distance {p['safe_distance']:g} m, mode {p['mode']}, "
          f"padding {p['padding']}, direction {p['direction']}")
    print(f"  detection     {d['n_pairs']} pairs, {d['n_uavs']} UAVs, {d['n_events']} events "
          f"at the samples (authors' list count {d['list_count']})")
    dl = s["detection_linear"]
    print(f"                {dl['n_pairs']} pairs, {dl['n_uavs']} UAVs in continuous time "
          f"(straight flight between samples)")
    state = "converged" if a["converged"] else (
        "did NOT converge (stopped at the budget of " + f"{a['budget']} manipulations)")
    print(f"  avoidance     {state}; {a['n_manipulations']} manipulations on "
          f"{a['n_uavs_manipulated']} UAVs (max {a['max_manipulations_per_uav']} on one)")
    print(f"                {a['n_unremovable_pairs']} pairs collide at a fixed take-off/landing "
          f"sample; {a['n_remaining_pairs']} pairs still collide at the samples, "
          f"{a['n_remaining_pairs_linear']} in continuous time; batching list "
          f"{a['n_listed_uavs']} UAVs")
    where = _checked(b["time_model"])
    print(f"  batching      {b['n_batches']} batches, largest {b['largest_batch']} "
          f"(sizes {b['sizes']}); no conflict inside a batch {where}")
    if b["n_extra_listed"]:
        print(f"                {b['n_extra_listed']} UAVs off the list batched too: they "
              f"conflict {where}")
    print(f"  baseline      {base['n_batches']} batches, largest {base['largest_batch']} "
          f"(sizes {base['sizes']})")
    pi = s["path_increase_m"]
    print(f"  path length   +{pi['mean']:.2f} m mean, +{pi['max']:.2f} m max per UAV")
    if v is not None:
        if v["safe"]:
            print(f"  schedule      collision-free {_checked(v['time_model'])} with "
                  f"{v['delay_s']:g} s between batches (ground: {v['ground']}); take-off "
                  f"makespan {v['takeoff_makespan_s']:g} s")
        else:
            print(f"  schedule      no safe delay found (ground: {v['ground']}); fewest "
                  f"collisions {v['n_pairs']} pairs at {v['checked_delay_s']:g} s; "
                  f"{v['n_pad_conflicts']} pairs of pads closer than the threshold")
    for path in s.get("written_files", []):
        print(f"  wrote         {path}")


def _checked(time_model: str) -> str:
    """What a check covered, in words."""
    return ("in continuous time (straight flight between samples)" if time_model == "linear"
            else "at the samples")


def _parse_values(text: str) -> list:
    from .._checks import InputError, positive

    parts = [t.strip() for t in text.split(",") if t.strip()]
    if not parts:
        raise InputError("--values must list at least one safe distance, e.g. 0.5,0.7")
    out = []
    for t in parts:
        try:
            v = float(t)
        except ValueError:
            raise InputError(f"--values must be numbers separated by commas, got {t!r}") from None
        out.append(positive(v, "each safe distance in --values"))
    return out


def _sweep(args: argparse.Namespace) -> int:
    import json

    from .._io import atomic_path
    from ..icdab import SafetyParams, Swarm
    from ..icdab.pipeline import sweep_safe_distance

    _check_common(args)
    values = _parse_values(args.values)
    out = Path(args.out) if args.out is not None else None
    if out is not None:
        _writable_folder(out.parent, "--out")
        writable_targets([out], "--out", args.force)
    swarm = _load_within_memory(args.data)
    safety = SafetyParams(args.collision_radius, threshold=args.threshold)
    table = sweep_safe_distance(Swarm(swarm, safety), values, limit=args.limit, k=args.k,
                                padding=args.padding, direction=args.direction,
                                alignment=args.alignment, ground=args.ground, verify=args.verify,
                                progress=show_progress(args), time_model=args.time_model,
                                airborne_only=args.airborne_only)
    if out is not None:
        with atomic_path(out) as tmp:
            table.to_csv(tmp, float_format="%.6g")
    if args.json:
        rows = json.loads(table.reset_index().to_json(orient="records"))
        emit_json({"data": str(args.data), "n_rows": len(rows), "rows": rows,
                   "out": None if out is None else str(out)})
        return 0
    print(table.to_string(float_format=lambda x: f"{x:.2f}"))
    if out is not None:
        print(f"wrote {out}")
    return 0
