"""Speed of the chapter 1 generators, as ratios against baselines measured in the same run.

Targets (issue: foundation): ``minjerk`` for 500 UAVs well under 0.1 s; ``flight`` for
500 UAVs under 5 s. Baselines: a per-UAV loop over MATLAB's formulation (one
minjerkpolytraj call per UAV, as the authors' script does), and one ``minjerk`` run.

Run: ``python benchmarks/bench_data.py``.
"""
from __future__ import annotations

import time

import numpy as np

from uavstudy.data import generate_swarm, minimum_jerk_trajectory


def best_of(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    swarm = generate_swarm(500, seed=0)
    per_uav = best_of(lambda: [minimum_jerk_trajectory(w, [0, 100, 200], 201) for w in swarm.waypoints], 3)
    vectorised = best_of(lambda: generate_swarm(500, seed=0))
    flight = best_of(lambda: generate_swarm(500, seed=0, generator="flight"), 2)
    print("generator                       seconds   ratio")
    print(f"minjerk, per-UAV loop (base)  {per_uav:9.4f}   1.00")
    print(f"minjerk, generate_swarm(500)  {vectorised:9.4f}   {vectorised / per_uav:.3f}   target < 0.1 s: "
          f"{'met' if vectorised < 0.1 else 'MISSED'}")
    print(f"flight,  generate_swarm(500)  {flight:9.4f}   {flight / vectorised:.0f}x minjerk   target < 5 s: "
          f"{'met' if flight < 5 else 'MISSED'}")
    np.testing.assert_array_equal(swarm.positions, generate_swarm(500, seed=0).positions)


if __name__ == "__main__":
    main()
