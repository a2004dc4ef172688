"""Speed of ICDAB, as ratios against the brute-force detection measured in the same run.

Targets (issue 4): detection for 500 UAVs x 201 samples under 50 ms; for 10,000 UAVs
under 10 s (with how the cost grows with the number of UAVs); the full modified ICDAB
(detect, avoid, batch, search and verify the schedule) for 500 UAVs under 2 s; and
(``--chapter``) chapter 4 executed with its defaults in under 3 minutes.

Targets (issue 7): continuous-time detection (``time_model="linear"``, straight flight
between samples) for 500 UAVs x 201 samples in at most 0.25 s and at most 5x the
sample-only grid detector measured in the same run; the search for the smallest
inter-batch delay that is safe in continuous time, on the default ICDAB batches; the
take-off table of seven strategies and one swarm's record (``--seeds`` also times the
twenty swarms of chapter 4 on the local pool); and (``--chapter``) chapter 4 with its 20
swarms and the strategy table in at most 4 minutes (the whole default ``uavstudy
reproduce`` must stay under 8).

The baseline is the brute-force reference detector (every pair, every sample) on the
same 500-UAV swarm, in the same run: the machine is shared and timings are noisy, so
the ratios are the figures to compare.

Run: ``python benchmarks/bench_icdab.py [--seeds] [--chapter]``.
"""
from __future__ import annotations

import sys
import tempfile
import time

import numpy as np

from _timing import best_of
from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions, icdab_batches, run_icdab, smallest_safe_delay


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def main():
    swarm = generate_swarm(500, seed=0)
    pos = swarm.positions
    brute = best_of(lambda: detect_collisions(pos, 0.5, method="brute"), 3)
    ref = detect_collisions(pos, 0.5, method="brute")
    print("detection, 500 UAVs x 201 samples      seconds   ratio to brute")
    print(f"  brute force (baseline)             {brute:9.4f}   1.000")
    timings = {}
    for method in ("sweep", "grid", "kdtree"):
        got = detect_collisions(pos, 0.5, method=method)
        assert np.array_equal(got.events, ref.events), method
        timings[method] = best_of(lambda m=method: detect_collisions(pos, 0.5, method=m))
        print(f"  {method:<34} {timings[method]:9.4f}   {timings[method] / brute:.3f}")
    fast = best_of(lambda: detect_collisions(pos, 0.5))
    print(f"  fast (the default, grid)           {fast:9.4f}   {fast / brute:.3f}   "
          f"target < 0.05 s: {verdict(fast < 0.05)}")

    print("\ncontinuous time (straight flight between samples), 500 x 201   seconds   "
          "ratio to grid   ratio to brute")
    lin_ref = detect_collisions(pos, 0.5, method="brute", time_model="linear")
    lin_brute = best_of(lambda: detect_collisions(pos, 0.5, method="brute", time_model="linear"), 1)
    lin = detect_collisions(pos, 0.5, time_model="linear")
    assert np.array_equal(lin.events, lin_ref.events) and set(map(tuple, ref.pairs.tolist())) <= \
        set(map(tuple, lin.pairs.tolist()))
    grid_now = best_of(lambda: detect_collisions(pos, 0.5, method="grid"))
    lin_fast = best_of(lambda: detect_collisions(pos, 0.5, time_model="linear"))
    print(f"  sample-only grid (baseline)        {grid_now:9.4f}   1.00")
    print(f"  linear, all pairs in closed form   {lin_brute:9.4f}   {lin_brute / grid_now:6.2f}"
          f"          {lin_brute / brute:.2f}")
    print(f"  linear, grid broad phase (fast)    {lin_fast:9.4f}   {lin_fast / grid_now:6.2f}"
          f"          {lin_fast / brute:.3f}   target <= 0.25 s and <= 5x grid: "
          f"{verdict(lin_fast <= 0.25 and lin_fast <= 5 * grid_now)}")
    print(f"  pairs {ref.n_pairs} at the samples, {lin.n_pairs} in continuous time; "
          f"closest approach {lin.closest_distances.min():.4f} m")

    print("\nhow detection grows with the swarm (same areas, so denser)")
    print("  UAVs     seconds   ratio to brute(500)   pairs      events")
    sizes, secs = [], []
    for n in (500, 1000, 2000, 5000, 10000):
        s = generate_swarm(n, seed=1).positions
        t = best_of(lambda: detect_collisions(s, 0.5), 1 if n >= 5000 else 3)
        r = detect_collisions(s, 0.5) if n < 5000 else None
        sizes.append(n)
        secs.append(t)
        counts = f"{r.n_pairs:9d}  {r.n_events:10d}" if r is not None else ""
        print(f"  {n:5d}  {t:9.3f}   {t / brute:9.2f}            {counts}")
    slope = np.polyfit(np.log(sizes), np.log(secs), 1)[0]
    print(f"  cost grows as n^{slope:.2f} (events grow as n^2 at fixed areas)   "
          f"10,000 UAVs target < 10 s: {verdict(secs[-1] < 10)}")

    full = best_of(lambda: run_icdab(swarm, 0.5, 0.5), 3)
    full_present = best_of(lambda: run_icdab(swarm, 0.5, 0.5, ground="present"), 3)
    print("\nfull modified ICDAB, 500 UAVs            seconds   ratio to brute detection")
    print(f"  detect, avoid, batch, verify (default) {full:6.3f}   {full / brute:.2f}   "
          f"target < 2 s: {verdict(full < 2)}")
    print(f"  the same, ground present              {full_present:7.3f}   "
          f"{full_present / brute:.2f}   target < 2 s: {verdict(full_present < 2)}")

    delay_search(swarm)
    per_swarm(swarm, full)
    if "--seeds" in sys.argv:
        twenty_swarms()

    if "--chapter" in sys.argv:
        from uavstudy.book import reproduce

        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            reproduce(params={"limit": 10}, out=f"{out}/run", only=["04_icdab_safe_radius"],
                      log=lambda *_: None)
            chapter = time.perf_counter() - started
        print(f"\nchapter 4 executed (papermill)     {chapter:9.1f} s   {chapter / full:.0f}x full "
              f"ICDAB   target <= 240 s: {verdict(chapter <= 240)}")


def per_swarm(swarm, full):
    """The take-off table and one swarm's record of chapter 4, against one full ICDAB run."""
    from uavstudy.icdab.seeds import swarm_record
    from uavstudy.icdab.takeoff import takeoff_strategies

    table = best_of(lambda: takeoff_strategies(swarm), 2)
    record = best_of(lambda: swarm_record(swarm), 2)
    print("\nchapter 4 per swarm (500 UAVs)          seconds   ratio to one full ICDAB")
    print(f"  take-off table, seven strategies      {table:7.2f}   {table / full:.1f}")
    print(f"  one swarm's record (icdab_seeds)      {record:7.2f}   {record / full:.1f}   "
          f"x 20 swarms = {20 * record:.0f} s of CPU")


def twenty_swarms():
    """The sweep of chapter 4: twenty swarms on the local process pool."""
    import os

    from uavstudy.sweep import run_grid

    started = time.perf_counter()
    cpu0 = os.times()
    r = run_grid("icdab_seeds", None, seeds="0:20")
    wall = time.perf_counter() - started
    cpu1 = os.times()
    children = (cpu1.children_user - cpu0.children_user) + (cpu1.children_system
                                                             - cpu0.children_system)
    cells = float(r.table["wall_time_s"].sum())
    print(f"\ntwenty swarms (run_grid, local pool)    {wall:7.1f} s wall, {children:.0f} s CPU "
          f"in the workers, {cells:.0f} s summed over cells ({cells / wall:.1f} cells at once)")


def delay_search(swarm):
    """The smallest delay safe in continuous time, on the ICDAB batches of both time models."""
    result = run_icdab(swarm, 0.5, 0.5, verify=False, time_model="samples")
    pos, times = result.avoidance.positions, swarm.times
    rebuilt = icdab_batches(pos, result.batching_list, 0.5, time_model="linear")
    print("\nsmallest safe delay, default ICDAB (500 UAVs)        seconds   delay   checks   "
          "pairs in batches")
    for label, batches, model in (("batches at the samples, at the samples", result.batches,
                                   "samples"),
                                  ("batches at the samples, continuous time", result.batches,
                                   "linear"),
                                  ("batches in continuous time (default)", rebuilt, "linear")):
        res = smallest_safe_delay(pos, batches, times, 0.5, time_model=model)
        secs = best_of(lambda b=batches, m=model: smallest_safe_delay(pos, b, times, 0.5,
                                                                        time_model=m), 3)
        delay = "none" if res.delta is None else f"{res.delta:g} s"
        print(f"  {label:<42} {secs:9.3f}   {delay:>6}   {len(res.checks):6d}   "
              f"{res.within_batch_pairs:6d}")
    print(f"  batches in continuous time: {rebuilt.n_batches}, largest {rebuilt.largest} "
          f"(at the samples {result.batches.n_batches}, {result.batches.largest}); "
          f"{len(rebuilt.extra_listed)} UAVs moved off the free batch")

if __name__ == "__main__":
    main()
