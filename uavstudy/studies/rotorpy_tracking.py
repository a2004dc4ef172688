"""The tracking autopilot against RotorPy on the closest UAVs, cached in the record (beyond the paper).

Every take-off is flown by the study's tracking autopilot
(:mod:`uavstudy.takeoff.autopilot`); RotorPy's SE(3) controller on its
Hummingbird is the cross-check (:func:`uavstudy.takeoff.rotorpy.compare_tracking_with_rotorpy`).
:func:`tracking_crosscheck` flies, on one generated swarm, the UAVs of the
pairs that come closest in two plans -- the per-UAV schedule of the unchanged
paths (``launch-offsets``) and the climb-first paths' (``climb-offsets``) --
through both, in the same gusts of one envelope. RotorPy costs about a
minute per UAV and 200 s of flight, so the arrays are cached in the record
(:func:`save_tracking_crosscheck`, ``data/results/rotorpy_tracking.npz``) by

    python -m uavstudy.studies.rotorpy_tracking data/results/rotorpy_tracking.npz \\
        --n-uavs 40 --workers 2

(each case in its own process), and the chapters read the cache.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError, choice, positive, positive_int, real
from ..paper import COLLISION_RADIUS

__all__ = ["TRACKING_CASES", "save_tracking_crosscheck", "tracking_crosscheck"]

#: The plans whose closest UAVs are flown through both controllers.
TRACKING_CASES = ("launch-offsets", "climb-offsets")


def _plan(case: str, swarm, search_seed: int, budget: int):
    from ..takeoff.climb import climb_first_paths
    from ..takeoff.planners import plan_climb_offsets, plan_launch_offsets

    case = choice(case, "case", TRACKING_CASES)
    if case == "launch-offsets":
        return plan_launch_offsets(swarm, seed=search_seed, budget=budget)
    return plan_climb_offsets(swarm, seed=search_seed, budget=budget,
                              climb=climb_first_paths(swarm.trajectories))


def _one_case(case: str, seed: int, n_uavs: int, envelope: str, swarm_size: int,
              collision_radius: float, margin: float, budget: int, search_seed: int,
              flight_seed: int) -> dict:
    from ..data.swarm import generate_swarm
    from ..icdab import SafetyParams, Swarm
    from ..takeoff.rotorpy import compare_tracking_with_rotorpy

    swarm = Swarm(generate_swarm(swarm_size, seed=seed),
                  SafetyParams(collision_radius=collision_radius, margin=margin))
    plan = _plan(case, swarm, search_seed, budget)
    schedule = (plan.launch_s, plan.positions, plan.times, plan.flight_s)
    comparison = compare_tracking_with_rotorpy(schedule, None, envelope, collision_radius,
                                               flight_seed=flight_seed, n_uavs=n_uavs)
    return {"comparison": comparison, "planned_launch_s": plan.launch_s[comparison.uavs],
            "flight_s": plan.flight_s[comparison.uavs]}


def tracking_crosscheck(seed: int = 0, n_uavs: int = 40, *, cases=TRACKING_CASES,
                        envelope: str = "default", swarm_size: int = 500,
                        collision_radius: float = COLLISION_RADIUS, margin: float = 0.0,
                        budget: int = 60, search_seed: int = 0, flight_seed: int = 0,
                        workers: int = 1) -> dict:
    """Both controllers on the closest UAVs of each case's plan (the module notes).

    Returns
    -------
    dict
        ``{case: {"comparison": TrackingComparison, "planned_launch_s": ...,
        "flight_s": ...}}`` (the planned launch times and flight durations of
        the UAVs flown).
    """
    from ..takeoff.envelopes import ENVELOPES

    args = (positive_int(seed, "seed", minimum=0), positive_int(n_uavs, "n_uavs"),
            choice(envelope, "envelope", ENVELOPES),
            positive_int(swarm_size, "swarm_size", minimum=2),
            positive(collision_radius, "collision_radius"),
            real(margin, "margin", minimum=0.0), positive_int(budget, "budget", minimum=0),
            positive_int(search_seed, "search_seed", minimum=0),
            positive_int(flight_seed, "flight_seed", minimum=0))
    cases = [choice(c, "case", TRACKING_CASES) for c in cases]
    if not cases:
        raise InputError("give at least one case")
    if positive_int(workers, "workers") == 1 or len(cases) == 1:
        return {case: _one_case(case, *args) for case in cases}
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(workers, len(cases))) as pool:
        futures = {case: pool.submit(_one_case, case, *args) for case in cases}
        return {case: f.result() for case, f in futures.items()}


def save_tracking_crosscheck(path, crosscheck: dict, *, seed: int) -> None:
    """Write :func:`tracking_crosscheck`'s arrays to one ``.npz`` (atomic; the record's cache).

    Keys ``<case>/<name>`` for ``uavs``, ``launch_s`` (as flown), ``planned_launch_s``,
    ``flight_s``, ``times``, ``tracking``, ``rotorpy`` (true positions at every
    step, NaN outside each flight), ``seconds_per_uav`` and ``summary`` (JSON
    text of the comparison's figures), and ``seed`` and ``cases``.
    """
    import json

    from .._io import atomic_path

    arrays = {"seed": np.array(seed), "cases": np.array(list(crosscheck))}
    for case, got in crosscheck.items():
        c = got["comparison"]
        arrays.update({f"{case}/uavs": c.uavs, f"{case}/launch_s": c.launch_s,
                       f"{case}/planned_launch_s": got["planned_launch_s"],
                       f"{case}/flight_s": got["flight_s"], f"{case}/times": c.times,
                       f"{case}/tracking": c.tracking, f"{case}/rotorpy": c.rotorpy,
                       f"{case}/seconds_per_uav": np.array(c.seconds_per_uav),
                       f"{case}/summary": np.array(json.dumps(c.summary()))})
    with atomic_path(path, ".npz") as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)


def _main(argv=None) -> int:
    import argparse

    p = argparse.ArgumentParser(prog="python -m uavstudy.studies.rotorpy_tracking",
                                description="Fly the closest UAVs of the per-UAV and the "
                                            "climb-first plans with the tracking autopilot and "
                                            "with RotorPy; cache the arrays.")
    p.add_argument("out", help="the .npz to write (data/results/rotorpy_tracking.npz)")
    p.add_argument("--n-uavs", type=int, default=40)
    p.add_argument("--seed", type=int, default=0, help="the swarm's seed")
    p.add_argument("--envelope", default="default")
    p.add_argument("--workers", type=int, default=1)
    args = p.parse_args(argv)
    got = tracking_crosscheck(args.seed, args.n_uavs, envelope=args.envelope,
                              workers=args.workers)
    save_tracking_crosscheck(args.out, got, seed=args.seed)
    for case, c in got.items():
        print(case, c["comparison"].summary())
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())
