"""Speed of the flown acceptance test, as ratios against baselines of the same run.

Targets (issue 26): one flight of a 500-UAV plan with the tracking autopilot, and its exact
check on the true state at every 50 Hz step, in at most 1 s on one core, so that 1,000 draws
take under 10 minutes on 2 cores; the 50 Hz check must not cost 50 times the 1 Hz one.

Baselines, measured in the same run (the machine is shared and timings are noisy, so the
ratios are the figures to compare):

* for the flight: chapter 1's flight model on the same paths (``track_path``, the polyline
  reference, one random stream for the swarm, its gusts drawn at 50 Hz);
* for the check: the continuous-time check at the paths' 1 Hz samples of the same flight
  (:func:`uavstudy.icdab.detect_collisions` with ``time_model='linear'``, every UAV on one
  clock, straight between the 1 s samples), which the 50 Hz check replaces.

The plan is the default swarm's per-UAV schedule (``launch-offsets``) at a 0.5 m margin.

Run: ``python benchmarks/bench_fly.py [--draws N]`` (N draws of ``uavstudy.takeoff.fly_plan``
on 2 workers as a last line, default 4). Wall and CPU seconds are both printed: on a shared
machine the CPU time of this process is the closer measure of one core's work.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from threadpoolctl import threadpool_limits

from _timing import best_of
from uavstudy.data import generate_swarm
from uavstudy.data.flight import track_path
from uavstudy.icdab import SafetyParams, Swarm, detect_collisions
from uavstudy.takeoff import plan_launch_offsets
from uavstudy.takeoff.acceptance import fly_plan
from uavstudy.takeoff.autopilot import smooth_reference
from uavstudy.takeoff.flight_check import check_tracked
from uavstudy.takeoff.tracked import fly_tracked


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def one_hertz_samples(flight, every: int) -> tuple:
    """The same flight's true state every ``every`` steps, and where each UAV is in the air."""
    dense = flight.dense("absent")[:, ::every]
    return np.ascontiguousarray(np.nan_to_num(dense)), np.isfinite(dense[..., 0])


def one_hertz_check(samples: tuple):
    """The 1 Hz continuous-time check of those samples (straight between them), at 2R."""
    positions, air = samples
    return detect_collisions(positions, threshold=1.0, active=air, time_model="linear")


def cpu_best_of(fn, repeat: int = 3) -> float:
    """The shortest CPU time of this process, seconds, of ``repeat`` calls (one core: one thread)."""
    best = float("inf")
    for _ in range(repeat):
        started = time.process_time()
        fn()
        best = min(best, time.process_time() - started)
    return best


def both(fn, repeat: int = 3) -> tuple:
    return best_of(fn, repeat), cpu_best_of(fn, repeat)


def main():
    draws = int(sys.argv[sys.argv.index("--draws") + 1]) if "--draws" in sys.argv else 4
    swarm = generate_swarm(500, seed=0)
    started = time.perf_counter()
    plan = plan_launch_offsets(Swarm(swarm, SafetyParams(collision_radius=0.5, margin=0.5)))
    print(f"plan: launch-offsets at margin 0.5 m, take-off {plan.takeoff_makespan_s:.1f} s "
          f"(planned in {time.perf_counter() - started:.1f} s)")
    schedule = (plan.launch_s, plan.positions, plan.times, plan.flight_s)
    reference = smooth_reference(plan.positions, plan.times, plan.flight_s)
    with threadpool_limits(1):
        fly_tracked(schedule, "default", 0, reference=reference)  # compile, warm the caches
        ch1, ch1_cpu = both(lambda: track_path(plan.positions, plan.times, 0))
        print("\none flight of 500 UAVs x 200 s                 wall s   ratio    CPU s   ratio")
        print(f"  chapter 1's model, polyline (baseline)     {ch1:8.3f}    1.00 {ch1_cpu:8.3f}    1.00")
        for env in ("calm", "default", "gusty"):
            fly, fly_cpu = both(lambda: fly_tracked(schedule, env, 0, reference=reference))
            print(f"  tracking autopilot, {env:<8}               {fly:8.3f}    {fly / ch1:.2f} "
                  f"{fly_cpu:8.3f}    {fly_cpu / ch1_cpu:.2f}")
        flight = fly_tracked(schedule, "default", 0, reference=reference)
        every = int(round(1.0 / flight.time_step))
        samples = one_hertz_samples(flight, every)
        one_hz, one_cpu = both(lambda: one_hertz_check(samples))
        fifty, fifty_cpu = both(lambda: check_tracked(flight, 0.5))
        check = check_tracked(flight, 0.5)
        print("\nits separation check                         wall s   ratio    CPU s   ratio")
        print(f"  at the 1 Hz samples, continuous (baseline) {one_hz:8.3f}    1.00 {one_cpu:8.3f}    1.00")
        print(f"  every 50 Hz step, continuous, true state   {fifty:8.3f}    {fifty / one_hz:.2f} "
              f"{fifty_cpu:8.3f}    {fifty_cpu / one_cpu:.2f}   target well below 50: "
              f"{verdict(fifty_cpu / one_cpu < 10)}")
        print(f"    closest {check.closest_m:.4f} m, {check.n_pairs_below_2r} pairs below 2R, "
              f"{check.n_candidates} (pair, slab) candidates")
        total, total_cpu = both(lambda: check_tracked(fly_tracked(schedule, "default", 0,
                                                                  reference=reference), 0.5))
        # the target: 1 s where chapter 1's flight alone takes 0.9 s (issue 26), as a ratio
        target = 1.0 / 0.9
        print(f"\none flight and its 50 Hz check, default air: {total:.3f} s wall, "
              f"{total_cpu:.3f} s CPU: {total_cpu / ch1_cpu:.2f} x chapter 1's flight alone "
              f"(CPU)   target <= {target:.2f} x (1 s at 0.9 s): "
              f"{verdict(total_cpu / ch1_cpu <= target)}")
        per_draw = 0.9 * total_cpu / ch1_cpu  # seconds, on a machine where chapter 1 takes 0.9 s
        print(f"  1,000 draws on 2 cores at that ratio: {1000 * per_draw / 2 / 60:.1f} min   "
              f"target < 10 min: {verdict(1000 * per_draw / 2 < 600)}; on this machine now: "
              f"{1000 * total / 2 / 60:.1f} min")
        started = time.perf_counter()
        result = fly_plan(plan, "default", draws, 0, workers=2)
        took = time.perf_counter() - started
        print(f"\nfly_plan, {draws} draws on 2 workers: {took:.2f} s wall ({took / draws:.3f} s "
              f"per draw); {result.summary['statement']}")


if __name__ == "__main__":
    main()
