"""Speed at 10,000 UAVs at constant density, as ratios against a 500-UAV baseline in the same run.

Targets (issue 18): detection of 10,000 UAVs x 201 samples in at most 2 s;
``uavstudy takeoff --planner launch-offsets`` on 10,000 UAVs at constant density
(``generate --ranges constant-density``) in at most 120 s, its continuous-time
verification in at most 60 s; and an independent check of the written
``launch.json`` and ``paths.npz`` (``chunked_checker.py``: the method of
``tests/takeoff_checker.py``, instant by instant, numpy and json only) that finds
the schedule safe.

The baseline is the same step on the default 500-UAV swarm, in the same run: the
machine is shared and timings are noisy, so the ratios are the figures to compare,
and CPU seconds are printed beside wall seconds (they hold better when other work
shares the cores). ``--against DIR`` also times the detections with another
checkout of the study (DIR/uavstudy, e.g. the commit before the speed work), in
the same run, and checks that they give the same events.

Run: ``python benchmarks/bench_scale.py [--n N] [--detection-only | --takeoff-only] [--takeoff DIR]
[--against DIR] [--record FILE]`` (``--takeoff DIR``: check an existing take-off folder
instead of planning one; ``--record FILE``: keep the take-off's figures and the
independent check as JSON, the record chapter 7 shows).
"""
from __future__ import annotations

import hashlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import chunked_checker
from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions

ROOT = Path(__file__).resolve().parents[1]


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def timed(fn, repeat: int = 1):
    """Best wall and CPU seconds of ``repeat`` calls, and the last result."""
    wall, cpu, out = np.inf, np.inf, None
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        wall, cpu = min(wall, time.perf_counter() - w), min(cpu, time.process_time() - c)
    return out, wall, cpu


def digest(report) -> str:
    h = hashlib.sha256()
    for a in (report.events, report.event_distances, report.event_times):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


_DETECT = r"""
import sys, time, hashlib, numpy as np
from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions
k = (int(sys.argv[1]) / 500) ** 0.5
pos = generate_swarm(int(sys.argv[1]), 0, start_range=(10.0, 10.0 + 40.0 * k),
                     destination_range=(200.0, 200.0 + 100.0 * k)).positions
for tm in ("linear", "samples"):
    best = (1e9, 1e9)
    for _ in range(2):
        w, c = time.perf_counter(), time.process_time()
        r = detect_collisions(pos, time_model=tm)
        best = min(best, (time.perf_counter() - w, time.process_time() - c))
    h = hashlib.sha256()
    for a in (r.events, r.event_distances, r.event_times):
        h.update(np.ascontiguousarray(a).tobytes())
    print(tm, best[0], best[1], h.hexdigest()[:16])
"""


def detection(n: int, against: str | None) -> None:
    base_pos = generate_swarm(500, 0).positions
    big = generate_swarm(n, 0, ranges="constant_density").positions
    print(f"detection, {n} UAVs x 201 samples at constant density      wall s    CPU s   "
          f"ratio to 500 (CPU)")
    for tm, label in (("linear", "continuous time (the default)"), ("samples", "at the samples")):
        _, bw, bc = timed(lambda: detect_collisions(base_pos, time_model=tm), 3)
        r, w, c = timed(lambda: detect_collisions(big, time_model=tm), 2)
        target = f"   target <= 2 s: {verdict(w <= 2.0)}" if tm == "linear" else ""
        print(f"  500 UAVs, {label:<33} {bw:8.3f} {bc:8.3f}   1 (baseline)")
        print(f"  {n} UAVs, {label:<31} {w:8.3f} {c:8.3f}   {c / bc:6.1f}{target}   "
              f"{r.n_pairs} pairs, events {digest(r)}")
    if against:
        rows = {}
        for name, root in (("this checkout", str(ROOT)), (against, against)):
            env = {**os.environ, "PYTHONPATH": root}
            out = subprocess.run([sys.executable, "-c", _DETECT, str(n)], capture_output=True,
                                 text=True, check=True, env=env, cwd=root).stdout.split("\n")
            rows[name] = {line.split()[0]: line.split()[1:] for line in out if line}
        for tm in ("linear", "samples"):
            now, before = rows["this checkout"][tm], rows[against][tm]
            print(f"  {tm:<8} this checkout {float(now[0]):7.2f} s wall {float(now[1]):7.2f} s "
                  f"CPU; {against}: {float(before[0]):7.2f} / {float(before[1]):7.2f}; ratio "
                  f"(CPU) {float(now[1]) / float(before[1]):.2f}; same events: "
                  f"{now[2] == before[2]}")


def takeoff(n: int, folder: str | None, record: str | None = None) -> None:
    load_before = os.getloadavg()[0]  # the record says how busy the machine was
    base = tempfile.mkdtemp(prefix="bench_scale_")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}

    def cli(*args):
        started, cpu0 = time.perf_counter(), os.times()
        subprocess.run([sys.executable, "-m", "uavstudy", *args], check=True, env=env,
                       capture_output=True, text=True)
        cpu1 = os.times()
        return (time.perf_counter() - started,
                (cpu1.children_user - cpu0.children_user)
                + (cpu1.children_system - cpu0.children_system))

    small = os.path.join(base, "s500.npz")
    cli("generate", "--n-uavs", "500", "--out", small)
    base_wall, base_cpu = cli("takeoff", "--data", small, "--planner", "launch-offsets",
                              "--out-dir", os.path.join(base, "t500"))
    base_sum = json.load(open(os.path.join(base, "t500", "summary.json")))
    if folder is None:
        data = os.path.join(base, f"s{n}.npz")
        cli("generate", "--n-uavs", str(n), "--ranges", "constant-density", "--out", data)
        folder = os.path.join(base, f"t{n}")
        wall, cpu = cli("takeoff", "--data", data, "--planner", "launch-offsets",
                        "--out-dir", folder)
    else:
        wall = cpu = float("nan")
    summary = json.load(open(os.path.join(folder, "summary.json")))
    print(f"\nuavstudy takeoff --planner launch-offsets         wall s    CPU s   ratio to 500 "
          f"(wall)")
    print(f"  500 UAVs (the command, baseline)              {base_wall:8.1f} {base_cpu:8.1f}   1")
    print(f"  {summary['n_uavs']} UAVs, constant density (the command) {wall:8.1f} {cpu:8.1f}   "
          f"{wall / base_wall:6.1f}")
    plan, ver = summary["planning_s"], summary["verification_s"]
    print(f"    its planning (shifts and search)            {plan:8.1f}            "
          f"{plan / base_sum['planning_s']:6.1f}   target <= 120 s: {verdict(plan <= 120)}")
    print(f"    its verification in continuous time         {ver:8.1f}            "
          f"{ver / base_sum['verification_s']:6.1f}   target <= 60 s: {verdict(ver <= 60)}")
    print(f"    take-off {summary['takeoff_makespan_s']:.1f} s, lower bound "
          f"{summary['lower_bound_s']:.1f} s, safe as planned {summary['safe_as_planned']}, "
          f"closest {summary['closest_planned_m']:.6f} m")
    (res, w, c) = timed(lambda: chunked_checker.check(folder))
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"  independent check of launch.json and paths.npz {w:8.1f} {c:8.1f}   "
          f"closest {res['closest_m']:.6f} m, {len(res['pairs_below'])} pairs below "
          f"{res['threshold_m']:g} m, {res['n_examined']} pairs examined exactly, peak RSS "
          f"{rss:.0f} MB: safe {verdict(not res['pairs_below'])}")
    if record:  # chapter 7 shows this run
        from uavstudy._io import write_text_atomic

        out = {"command": f"uavstudy takeoff --data <generate --n-uavs {summary['n_uavs']} "
                          f"--ranges constant-density --seed 0> --planner launch-offsets",
               "summary": {**{k: summary[k] for k in (
                   "n_uavs", "takeoff_makespan_s", "mission_makespan_s", "lower_bound_s",
                   "n_pairs_below_threshold", "planning_s", "verification_s")},
                   # the record's names (chapter 7 reads them): as planned, never as flown
                   "closest_m": summary["closest_planned_m"],
                   "safe": summary["safe_as_planned"]},
               "independent_check": {"method": "benchmarks/chunked_checker.py (numpy and "
                                               "json only), from launch.json and paths.npz",
                                     "closest_m": res["closest_m"],
                                     "pairs_below": len(res["pairs_below"]),
                                     "pairs_examined": res["n_examined"],
                                     "seconds": w},
               "conditions": f"{os.cpu_count()} cores, load average {load_before:.1f} before "
                             f"and {os.getloadavg()[0]:.1f} after the run"}
        write_text_atomic(record, json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    args = sys.argv[1:]
    n = int(args[args.index("--n") + 1]) if "--n" in args else 10_000
    against = args[args.index("--against") + 1] if "--against" in args else None
    if "--takeoff-only" not in args:
        detection(n, against)
    if "--detection-only" not in args:
        takeoff(n, args[args.index("--takeoff") + 1] if "--takeoff" in args else None,
                args[args.index("--record") + 1] if "--record" in args else None)
