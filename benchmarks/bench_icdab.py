"""Speed of ICDAB, as ratios against the brute-force detection measured in the same run.

Targets (issue 4): detection for 500 UAVs x 201 samples under 50 ms; for 10,000 UAVs
under 10 s (with how the cost grows with the number of UAVs); the full modified ICDAB
(detect, avoid, batch, search and verify the schedule) for 500 UAVs under 2 s; and
(``--chapter``) chapter 4 executed with its defaults in under 3 minutes.

The baseline is the brute-force reference detector (every pair, every sample) on the
same 500-UAV swarm, in the same run: the machine is shared and timings are noisy, so
the ratios are the figures to compare.

Run: ``python benchmarks/bench_icdab.py [--chapter]``.
"""
from __future__ import annotations

import sys
import tempfile
import time

import numpy as np

from _timing import best_of
from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions, run_icdab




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

    if "--chapter" in sys.argv:
        from uavstudy.book import reproduce

        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            reproduce(params={"limit": 10}, out=f"{out}/run", only=["04_icdab_safe_radius"],
                      log=lambda *_: None)
            chapter = time.perf_counter() - started
        print(f"\nchapter 4 executed (papermill)     {chapter:9.1f} s   {chapter / full:.0f}x full ICDAB   "
              f"target < 180 s: {verdict(chapter < 180)}")


if __name__ == "__main__":
    main()
