"""Speed of the chapter 1 generators, as ratios against baselines measured in the same run.

Targets (issue: foundation): ``minjerk`` for 500 UAVs well under 0.1 s; ``flight`` for
500 UAVs under 5 s. Baselines: a per-UAV loop over MATLAB's formulation (one
minjerkpolytraj call per UAV, as the authors' script does), and one ``minjerk`` run.

Also (``--chapter``): the whole of ``uavstudy reproduce`` for chapter 1 (target under a
minute), run as a custom run into a temporary folder so that the record is untouched.

Run: ``python benchmarks/bench_data.py [--chapter]``.
"""
from __future__ import annotations

import sys
import tempfile
import time

import numpy as np

from _timing import best_of
from uavstudy.data import generate_swarm, minimum_jerk_trajectory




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
    if "--chapter" in sys.argv:
        from uavstudy.book import reproduce

        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            reproduce(params={"seed": 0}, out=f"{out}/run", only=["01_data_generation"], log=lambda *_: None)
            chapter = time.perf_counter() - started
        print(f"uavstudy reproduce, chapter 1   {chapter:9.1f}   {chapter / flight:.1f}x flight   "
              f"target < 60 s: {'met' if chapter < 60 else 'MISSED'}")


if __name__ == "__main__":
    main()
