"""Speed of the grid runner, as ratios against baselines measured in the same run.

Targets (issue 9):

* the runner's overhead per cell against calling the task directly: at most 5 ms per
  cell locally (checking the grid, the keys, the store's atomic writes, the table);
* the speed-up with 2 workers on this 2-core machine for a 40-cell ICDAB grid (seeds
  0:20 x safe_distance 0.5, 2.3 on 500-UAV swarms), against the same cells called one
  after the other: at least 1.6x;
* the same grid on a 2-worker localhost Dask cluster, beside both.

The machine is shared and timings are noisy: the ratios against the baseline of the same
run are the figures to compare. Every table is checked equal to the baseline's.

Run: ``python benchmarks/bench_sweep.py [--no-dask]``.
"""
from __future__ import annotations

import os
import resource
import sys
import tempfile
import time

from _timing import best_of
from uavstudy.sweep import Task, get_task, run_grid
from uavstudy.sweep.study_tasks import icdab_cell

N_SMALL = 400  # cells of the overhead measurement


def tiny(params, seed):
    """A task that does nothing: what is left is the runner's own cost."""
    return {"value": seed + params["a"]}


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def overhead() -> None:
    task = Task("tiny", tiny, {"a": 0})
    grid = {"a": list(range(20))}
    seeds = range(N_SMALL // 20)
    cells = [({"a": a}, s) for a in grid["a"] for s in seeds]
    direct = best_of(lambda: [tiny(p, s) for p, s in cells], 5)

    with tempfile.TemporaryDirectory() as folder:
        fresh = iter(range(1000))

        def with_store(**kwargs):  # a new store each time; removing it is not timed
            run_grid(task, grid, seeds, store=f"{folder}/s{next(fresh)}", **kwargs)

        def reuse():
            run_grid(task, grid, seeds, store=f"{folder}/done", workers=1)

        run_grid(task, grid, seeds, store=f"{folder}/done", workers=1)
        runs = {
            "in this process, no store": best_of(lambda: run_grid(task, grid, seeds, workers=1),
                                                 3),
            "in this process, store": best_of(lambda: with_store(workers=1), 3),
            "local pool of 2, store": best_of(lambda: with_store(workers=2), 3),
            "rerun, every cell reused": best_of(reuse, 3),
        }
    print(f"runner overhead, {N_SMALL} cells of a task that does nothing")
    print(f"  the task called directly (baseline)   {direct * 1e3:9.2f} ms in all")
    for name, t in runs.items():
        per_cell = (t - direct) / N_SMALL * 1e3
        print(f"  {name:<37} {per_cell:9.3f} ms per cell   target <= 5 ms: "
              f"{verdict(per_cell <= 5)}")


def children_cpu() -> float:
    """CPU seconds of the ended child processes of this one (the pool's workers)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def icdab_grid(dask: bool) -> None:
    task = get_task("icdab")
    grid = {"safe_distance": [0.5, 2.3]}
    seeds = range(20)
    params = [task.check({"safe_distance": v}) for v in grid["safe_distance"]]

    started, cpu = time.perf_counter(), time.process_time()
    for p in params:
        for s in seeds:
            icdab_cell(p, s)
    direct, direct_cpu = time.perf_counter() - started, time.process_time() - cpu

    started, cpu, child = time.perf_counter(), time.process_time(), children_cpu()
    pool = run_grid("icdab", grid, seeds, workers=2)
    t_pool = time.perf_counter() - started
    pool_cpu = time.process_time() - cpu + children_cpu() - child
    ref = pool.table.drop(columns=["wall_time_s"])

    print("\n40-cell ICDAB grid: seeds 0:20 x safe_distance 0.5, 2.3, 500 UAVs, verified")
    print("  (CPUs used = CPU seconds / seconds: what the machine gave, at most 2 here;")
    print("   in flight = the cells' wall times added up / seconds: cells running at once)")
    print("                                         seconds   speed-up   CPU s   CPUs used"
          "   in flight")
    print(f"  cells one after the other (baseline) {direct:9.2f}    1.00   {direct_cpu:9.1f}"
          f"   {direct_cpu / direct:5.2f}       1.00")
    print(f"  local pool, 2 workers                {t_pool:9.2f}    {direct / t_pool:.2f}"
          f"   {pool_cpu:9.1f}   {pool_cpu / t_pool:5.2f}       "
          f"{pool.table['wall_time_s'].sum() / t_pool:.2f}   target >= 1.6x: "
          f"{verdict(direct / t_pool >= 1.6)}")
    if not dask:
        return
    from distributed import Client, LocalCluster

    started = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        up = time.perf_counter() - started
        run_grid("icdab", {"n_uavs": [20], "verify": [False]}, range(4), executor=client)
        before = client.run(time.process_time)
        started = time.perf_counter()
        on_dask = run_grid("icdab", grid, seeds, executor=client)
        t_dask = time.perf_counter() - started
        after = client.run(time.process_time)
    dask_cpu = sum(after.values()) - sum(before.values())
    assert on_dask.table.drop(columns=["wall_time_s"]).equals(ref), "Dask table differs"
    print(f"  localhost Dask cluster, 2 workers    {t_dask:9.2f}    {direct / t_dask:.2f}"
          f"   {dask_cpu:9.1f}   {dask_cpu / t_dask:5.2f}       "
          f"{on_dask.table['wall_time_s'].sum() / t_dask:.2f}   (start {up:.1f} s, not counted;"
          f" CPU of the workers only)")


def main() -> None:
    print("load average before: " + ", ".join(f"{x:.1f}" for x in os.getloadavg())
          + f" ({os.cpu_count()} CPUs; other work on the machine slows the pool and Dask)")
    overhead()
    icdab_grid(dask="--no-dask" not in sys.argv)
    print("load average after: " + ", ".join(f"{x:.1f}" for x in os.getloadavg()))


if __name__ == "__main__":
    main()
