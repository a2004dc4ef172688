"""Speed of the study's own take-off planner, as ratios against chapter 4's schedule check.

Targets (issue 14): plan one 500-UAV swarm with ``launch-offsets`` (forbidden shifts,
greedy placement and the local search at its default budget) in at most 20 s, and verify
it in at most 2 s. ``--scale`` measures how the cost grows, at constant density (start and
destination ranges widened by sqrt(n / 500) from their low ends); the 10,000-UAV targets
(planning in at most 120 s, verification in at most 60 s) are ``bench_scale.py``'s.

The baseline is chapter 4's check of the DSatur schedule on the same swarm
(:func:`uavstudy.icdab.verify_schedule` in continuous time), in the same run: the
machine is shared and timings are noisy, so the ratios are the figures to compare.

``--seeds`` plans seeds 0-9 of the default swarm with every planner (and the climb-first
profile at h = 0, 1.5 and 3 m) and prints the medians and ranges of the take-off, the
bounds, the ratios, the closest approaches and the timings (``--out FILE`` also writes
the rows as CSV).

``--climb [N ...]`` times the climb-first planner (the trackable profile on its 10 Hz
clock, its forbidden shifts, the search, the check and its own bound) on the default
swarm and on constant-density swarms of N UAVs (default: 500 and 2000), as ratios
against the same baseline measured in the same run.

Run: ``python benchmarks/bench_takeoff.py [--scale [N ...] | --seeds [--out FILE] |
--climb [N ...]]``.
"""
from __future__ import annotations

import math
import resource
import sys
import time

import numpy as np

from _timing import best_of
from uavstudy.data import generate_swarm
from uavstudy.icdab import Swarm, verify_schedule
from uavstudy.takeoff import (flight_paths, forbidden_shifts, lower_bound, plan_dsatur,
                              plan_launch_offsets, verify_takeoff)


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def scaled_swarm(n: int, seed: int = 0):
    """``n`` UAVs at the density of the paper's 500: both ranges widened by sqrt(n / 500)."""
    k = math.sqrt(n / 500)
    return generate_swarm(n, seed, start_range=(10.0, 10.0 + 40.0 * k),
                          destination_range=(200.0, 200.0 + 100.0 * k))


def timed(fn):
    started = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - started


def dsatur_baseline(swarm):
    """Chapter 4's check of the DSatur schedule, best of three, and the schedule."""
    sched = plan_dsatur(swarm)
    groups = [np.flatnonzero(sched.launch_s == t) for t in np.unique(sched.launch_s)]
    delay = int(round(sched.settings["delay_s"]))
    base = best_of(lambda: verify_schedule(Swarm(swarm), groups, delay,
                                           time_model="linear"), 3)
    return sched, base


def main_500() -> None:
    swarm = generate_swarm(500, seed=0)
    sched_ds, base = dsatur_baseline(swarm)
    print("500 UAVs x 201 samples (the default swarm)      seconds   ratio to baseline")
    print(f"  chapter 4's check of the DSatur schedule     {base:8.3f}   1.00 (baseline)")
    _, pos, clock, flight = flight_paths(swarm)
    shifts, t_shifts = timed(lambda: forbidden_shifts(pos, clock, flight, 1.0))
    plan, t_greedy = timed(lambda: plan_launch_offsets(swarm, shifts=shifts))
    t_plan = t_shifts + t_greedy
    print(f"  forbidden shifts (exact intervals)           {t_shifts:8.3f}   "
          f"{t_shifts / base:6.1f}")
    print(f"  greedy + squeaky wheel + ejection            {t_greedy:8.3f}   "
          f"{t_greedy / base:6.1f}")
    print(f"  launch-offsets planning, total               {t_plan:8.3f}   {t_plan / base:6.1f}"
          f"   target <= 20 s: {verdict(t_plan <= 20)}")
    t_verify = best_of(lambda: verify_takeoff(plan), 3)
    print(f"  its verification in continuous time          {t_verify:8.3f}   {t_verify / base:6.1f}"
          f"   target <= 2 s: {verdict(t_verify <= 2)}")
    t_verify_tol = best_of(lambda: verify_takeoff(plan, launch_tolerance=0.5), 1)
    print(f"  the same, under launch errors within 0.5 s   {t_verify_tol:8.3f}   "
          f"{t_verify_tol / base:6.1f}")
    t_ds = best_of(lambda: verify_takeoff(sched_ds), 3)
    print(f"  verify_takeoff of the DSatur schedule        {t_ds:8.3f}   {t_ds / base:6.1f}")
    bound, t_bound = timed(lambda: lower_bound(shifts))
    print(f"  lower bound (cliques and MILP)               {t_bound:8.3f}   {t_bound / base:6.1f}")
    print(f"  take-off {plan.takeoff_makespan_s:.2f} s against DSatur's "
          f"{sched_ds.takeoff_makespan_s:.0f} s and the bound {bound.value_s:.2f} s")


def main_scale(sizes) -> None:
    print("\nat constant density   UAVs   shifts s   plan s   verify s   total s   "
          "verify/500   peak RSS MB")
    first = None
    for n in sizes:
        swarm = scaled_swarm(n)
        _, pos, clock, flight = flight_paths(swarm)
        shifts, t_shifts = timed(lambda: forbidden_shifts(pos, clock, flight, 1.0))
        plan, t_plan = timed(lambda: plan_launch_offsets(swarm, shifts=shifts))
        check, t_verify = timed(lambda: verify_takeoff(plan))
        first = first or t_verify
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        total = t_shifts + t_plan
        print(f"  {n:27d}   {t_shifts:8.2f}   {t_plan:6.2f}   {t_verify:8.2f}   {total:7.2f}   "
              f"{t_verify / first:10.1f}   {rss:11.0f}   safe {check.safe}, take-off "
              f"{plan.takeoff_makespan_s:.1f} s", flush=True)
        if n == 10_000:
            print(f"  10,000 UAVs: planning <= 120 s {verdict(total <= 120)}, verification "
                  f"<= 60 s {verdict(t_verify <= 60)}")


def seed_rows(seed: int) -> list:
    """Every planner on ``generate_swarm(500, seed)``: one row each."""
    from uavstudy.takeoff import (climb_first_paths, plan_batch_offsets, plan_climb_offsets)

    swarm = generate_swarm(500, seed)
    _, pos, clock, flight = flight_paths(swarm)
    shifts, t_shifts = timed(lambda: forbidden_shifts(pos, clock, flight, 1.0))
    bound, t_bound = timed(lambda: lower_bound(shifts))
    runs = {"dsatur": timed(lambda: plan_dsatur(swarm)),
            "batch_offsets": timed(lambda: plan_batch_offsets(swarm, shifts=shifts)),
            "launch_offsets": timed(lambda: plan_launch_offsets(swarm, shifts=shifts)),
            "launch_offsets_tol0.5": timed(lambda: plan_launch_offsets(
                swarm, launch_tolerance=0.5, shifts=shifts))}
    bounds = {k: bound for k in runs}
    bounds["launch_offsets_tol0.5"] = lower_bound(shifts, 0.5)
    extra = {k: t_shifts for k in ("batch_offsets", "launch_offsets", "launch_offsets_tol0.5")}
    changes = {}
    for h in (0.0, 1.5, 3.0):
        key = f"climb_offsets_h{h:g}"
        climb, t_climb = timed(lambda: climb_first_paths(swarm, h, 30.0))
        own, t_own = timed(lambda: forbidden_shifts(climb.positions, climb.times,
                                                    climb.flight_s, 1.0))
        runs[key] = timed(lambda: plan_climb_offsets(swarm, climb=climb, shifts=own))
        bounds[key] = lower_bound(own)
        extra[key] = t_climb + t_own
        changes[key] = climb.changes()
    rows = []
    for key, (sched, seconds) in runs.items():
        check = verify_takeoff(sched)
        row = {"seed": seed, "strategy": key, "takeoff_makespan_s": sched.takeoff_makespan_s,
               "mission_makespan_s": sched.mission_makespan_s,
               "lower_bound_s": bounds[key].value_s,
               "ratio_to_bound": sched.takeoff_makespan_s / bounds[key].value_s,
               "closest_m": check.closest_m, "safe": check.safe,
               "safe_within_tolerance": check.safe_within_tolerance,
               "planning_s": seconds + extra.get(key, 0.0), "verification_s": check.seconds,
               "bound_s": t_bound}
        if key in changes:
            ch = changes[key]
            row.update(extra_length_m=float(ch["extra_length_m"].median()),
                       arrival_change_s=float(ch["arrival_change_s"].median()),
                       kept_length_share=float(ch["kept_length_share"].median()))
        rows.append(row)
    return rows


def main_seeds(out=None) -> None:
    import pandas as pd

    rows = []
    for seed in range(10):
        rows += seed_rows(seed)
        print(f"  seed {seed} done", file=sys.stderr, flush=True)
    table = pd.DataFrame(rows)
    if out:
        table.to_csv(out, index=False, float_format="%.9g")
    cols = ["takeoff_makespan_s", "mission_makespan_s", "lower_bound_s", "ratio_to_bound",
            "closest_m", "planning_s", "verification_s",
            "extra_length_m", "arrival_change_s", "kept_length_share"]
    print("seeds 0-9 of generate_swarm(500, seed): median [min, max] (timings on a shared "
          "machine)")
    order = list(dict.fromkeys(table["strategy"]))
    for key in order:
        part = table[table["strategy"] == key]
        cells = []
        for c in cols:
            v = part[c].dropna() if c in part else []
            if len(v):
                cells.append(f"{c} {v.median():.4g} [{v.min():.4g}, {v.max():.4g}]")
        print(f"{key}: safe {int(part['safe'].sum())}/10, safe within its tolerance "
              f"{int(part['safe_within_tolerance'].sum())}/10")
        for cell in cells:
            print("    " + cell)
    ratio = (table[table.strategy == "launch_offsets"].set_index("seed")["takeoff_makespan_s"]
             / table[table.strategy == "dsatur"].set_index("seed")["takeoff_makespan_s"])
    print(f"launch_offsets / dsatur: median {ratio.median():.3f} [{ratio.min():.3f}, "
          f"{ratio.max():.3f}]")


def main_climb(sizes) -> None:
    """The climb-first planner at each size, against chapter 4's check of 500 UAVs."""
    from uavstudy.takeoff import climb_first_paths, plan_climb_offsets

    swarm500 = generate_swarm(500, seed=0)
    _, base = dsatur_baseline(swarm500)
    print("climb-first planning (trackable joins, 10 Hz clock)   seconds   ratio to baseline")
    print(f"  chapter 4's check of the DSatur schedule, 500 UAVs {base:8.3f}   1.00 (baseline)")
    for n in sizes:
        swarm = swarm500 if n == 500 else generate_swarm(n, 0, ranges="constant_density")
        climb, t_profile = timed(lambda: climb_first_paths(swarm))
        own, t_shifts = timed(lambda: forbidden_shifts(climb.positions, climb.times,
                                                       climb.flight_s, 1.0))
        plan, t_plan = timed(lambda: plan_climb_offsets(swarm, climb=climb, shifts=own))
        check, t_verify = timed(lambda: verify_takeoff(plan))
        bound, t_bound = timed(lambda: lower_bound(own))
        total = t_profile + t_shifts + t_plan
        label = "the default swarm" if n == 500 else "constant density"
        print(f"  {n} UAVs ({label}), {climb.times.size} samples")
        for name, secs in (("profile", t_profile), ("forbidden shifts", t_shifts),
                           ("greedy + squeaky wheel + ejection", t_plan),
                           ("planning, total", total), ("verification", t_verify),
                           ("its own lower bound", t_bound)):
            print(f"    {name:<38s} {secs:8.2f}   {secs / base:8.1f}")
        joins = climb.join_s - climb.climb_s
        print(f"    take-off {plan.takeoff_makespan_s:.2f} s, its bound {bound.value_s:.2f} s "
              f"(ratio {plan.takeoff_makespan_s / bound.value_s:.2f}), safe as planned "
              f"{check.safe}; joins {joins.min():g}-{joins.max():g} s (median "
              f"{np.median(joins):g})", flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--climb" in args:
        rest = [int(a) for a in args[args.index("--climb") + 1:]]
        main_climb(rest or [500, 2000])
    elif "--seeds" in args:
        main_seeds(args[args.index("--out") + 1] if "--out" in args else None)
    elif "--scale" in args:
        rest = [int(a) for a in args[args.index("--scale") + 1:]]
        main_scale(rest or [500, 1000, 2000])
    else:
        main_500()
