"""The grid runner (uavstudy.sweep) and ``uavstudy sweep`` on one machine.

The references are independent of the runner: the tasks called directly
(``run_icdab``, ``train_axis``), an in-process run against pool runs whose
cells finish in another order, and files inspected after a real crash.
"""
from __future__ import annotations

import ast
import io
import json
import multiprocessing as mp
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.cli import main
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.sweep import (Task, cell_key, expand_grid, get_task, register_task, run_grid,
                            task_names, unregister_task)
from uavstudy.sweep import executors
from uavstudy.sweep.store import CELLS, MANIFEST, RESULTS

REPO = Path(__file__).resolve().parents[1]
# small ICDAB cells: 40 UAVs, no schedule search
FAST_ICDAB = {"n_uavs": [40], "verify": [False]}


def values(table: pd.DataFrame) -> pd.DataFrame:
    """Everything but the wall time, which is the one column allowed to differ."""
    return table.drop(columns=["wall_time_s"])


def cell_files(store: Path) -> list:
    return sorted(p for p in (store / CELLS).iterdir() if not p.name.startswith("."))


# --- test tasks (module level: the pool's workers inherit them) ------------------------------
def jitter_task(params, seed):
    """Values fixed by (a, seed); a random sleep, so that cells finish out of grid order."""
    rng = np.random.default_rng([seed, params["a"]])
    time.sleep(0.002 + 0.03 * rng.random())
    with open(params["log"], "a") as fh:  # completion order, seen by the test only
        fh.write(f"{params['a']},{seed}\n")
    return {"value": float(rng.normal()), "count": int(rng.integers(100)), "odd": bool(seed % 2)}


def dies_once_task(params, seed):
    """Kills its worker process the first time it runs seed ``victim``."""
    marker = Path(params["marker"])
    if seed == params["victim"] and not marker.exists():
        marker.write_text("died\n")
        os._exit(17)
    time.sleep(0.05)
    return {"value": seed * 10 + params["victim"]}


def always_dies_task(params, seed):
    """Seed 1 always kills its worker process (each attempt leaves a line); the others sleep."""
    if seed == 1:
        with open(params["attempts"], "a") as fh:
            fh.write("attempt\n")
        time.sleep(0.05)
        os._exit(9)
    time.sleep(0.2)
    return {"value": seed}


def raises_task(params, seed):
    if seed == 2:
        raise ValueError(f"no good seed {seed}\nsecond line")
    return {"value": seed + params["offset"]}


def pid_task(params, seed):
    return {"pid": os.getpid()}


def counting_task(params, seed):
    with open(params["log"], "a") as fh:
        fh.write("ran\n")
    return {"value": seed}


@pytest.fixture
def registered():
    """Register test tasks by name; forget them afterwards."""
    names = []

    def add(name, function, keys):
        register_task(name, function, keys=keys, replace=True)
        names.append(name)
        return name

    yield add
    for n in names:
        unregister_task(n)


# --- grid, keys and the built-in tasks -------------------------------------------------------
def test_grid_is_the_cartesian_product_in_the_order_given():
    got = expand_grid({"b": [2, 1], "a": ["x", "y", "z"]})
    assert got == [{"b": b, "a": a} for b in (2, 1) for a in ("x", "y", "z")]
    assert expand_grid([{"a": 1}, {"a": 2, "b": 3}]) == [{"a": 1}, {"a": 2, "b": 3}]
    assert expand_grid({"a": 0.5}) == [{"a": 0.5}]  # one value needs no list
    assert expand_grid(None) == [{}]
    for bad in ({"a": []}, [], [1, 2], "a=1"):
        with pytest.raises(InputError):
            expand_grid(bad)


def test_cell_key_names_task_parameters_seed_and_version():
    base = cell_key("icdab", {"safe_distance": 0.5}, 0, "0.1.0")
    assert base == cell_key("icdab", {"safe_distance": 0.5}, 0, "0.1.0")
    others = {cell_key("train", {"safe_distance": 0.5}, 0, "0.1.0"),
              cell_key("icdab", {"safe_distance": 0.7}, 0, "0.1.0"),
              cell_key("icdab", {"safe_distance": 0.5}, 1, "0.1.0"),
              cell_key("icdab", {"safe_distance": 0.5}, 0, "0.2.0")}
    assert base not in others and len(others) == 4


def test_defaults_are_filled_in_and_one_equals_one_point_zero(tmp_path):
    task = get_task("icdab")
    assert task.check({}) == task.check({"safe_distance": 0.5, "mode": "modified"})
    assert task.check({"safe_distance": 1})["safe_distance"] == 1.0
    assert isinstance(task.check({"safe_distance": 1})["safe_distance"], float)
    first = run_grid("icdab", {**FAST_ICDAB, "safe_distance": [1]}, seeds="0:2", workers=1,
                     store=tmp_path / "s")
    again = run_grid("icdab", {**FAST_ICDAB, "safe_distance": [1.0]}, seeds="0:2", workers=1,
                     store=tmp_path / "s")
    assert (first.computed, again.computed, again.reused) == (2, 0, 2)


def test_icdab_keys_are_read_from_run_icdab(monkeypatch):
    import inspect

    import uavstudy.icdab as pipeline
    from uavstudy.icdab import SafetyParams

    keys = get_task("icdab").defaults()
    sig = inspect.signature(pipeline.run_icdab).parameters
    assert list(keys)[:7] == ["n_uavs", "generator", "ranges", "collision_radius",
                              "safe_distance", "threshold", "margin"]
    assert keys["ranges"] == "paper"  # the swarm's range rule (issue 18), default the paper's
    assert {k: keys[k] for k in list(keys)[3:7]} == {
        k: getattr(SafetyParams(), k) for k in list(keys)[3:7]}
    # then every keyword of run_icdab (the swarm is the data)
    expected = {k: p.default for k, p in list(sig.items())[1:]}
    assert {k: keys[k] for k in list(keys)[7:]} == expected

    real = pipeline.run_icdab
    seen = []

    def run_icdab(data, *args, knob_a: str = "off", knob_b: int = 3, **kwargs):
        seen.append((knob_a, knob_b))
        return real(data, *args, **kwargs)

    added = [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY, default=d)
             for n, d in (("knob_a", "off"), ("knob_b", 3))]
    run_icdab.__signature__ = inspect.signature(real).replace(
        parameters=[*sig.values(), *added])
    # a parameter added to run_icdab later is a grid key with no change to the runner
    monkeypatch.setattr(pipeline, "run_icdab", run_icdab)
    r = run_grid("icdab", {**FAST_ICDAB, "knob_a": ["on"]}, seeds=[4], workers=1)
    assert seen == [("on", 3)] * 2  # the validation probe, then the cell
    assert r.table.loc[0, "knob_a"] == "on" and r.table.loc[0, "knob_b"] == 3


def test_icdab_record_is_run_icdab_on_the_seeded_swarm():
    from uavstudy.data import generate_swarm
    from uavstudy.icdab import run_icdab

    r = run_grid("icdab", {"n_uavs": [40], "safe_distance": [0.5, 2.3]}, seeds=[3, 5],
                 workers=1)
    assert list(zip(r.table["safe_distance"], r.table["seed"])) == [
        (0.5, 3), (0.5, 5), (2.3, 3), (2.3, 5)]
    for _, row in r.table.iterrows():
        ref = run_icdab(Swarm(generate_swarm(40, seed=int(row["seed"])),
                              SafetyParams(safe_distance=row["safe_distance"])))
        inc = ref.path_increase()
        assert row["n_pairs"] == ref.detection.n_pairs
        assert row["n_colliding_uavs"] == ref.detection.n_uavs
        assert row["n_manipulations"] == int(ref.avoidance.manipulations.sum())
        assert row["n_batches"] == ref.batches.n_batches
        assert row["largest_batch"] == max(len(b) for b in ref.batches.batches)
        assert row["baseline_n_batches"] == ref.baseline.n_batches
        assert row["n_listed_uavs"] == len(ref.avoidance.batching_list)
        assert row["n_batched_uavs"] == len(ref.batching_list) >= row["n_listed_uavs"]
        assert row["delay_s"] == ref.schedule.delta
        assert row["safe"] == ref.schedule.safe
        assert row["path_increase_max_m"] == pytest.approx(inc.max(), rel=0, abs=0)
    assert r.table["error"].isna().all()


def test_train_record_is_train_axis_with_the_training_seed(tmp_path):
    from uavstudy.data import generate_swarm
    from uavstudy.prediction import train_axis

    keys = get_task("train").defaults()
    assert (keys["n_uavs"], keys["data_seed"], keys["data"]) == (500, 0, None)
    grid = {"n_uavs": [40], "data_seed": [1], "axis": ["z"], "hidden": [3], "epochs": [4]}
    r = run_grid("train", grid, seeds="0:2", workers=1)
    swarm = generate_swarm(40, seed=1)
    for _, row in r.table.iterrows():
        ref = train_axis(swarm, "z", "tanh", seed=int(row["seed"]), hidden=3, epochs=4)
        for split in ("train", "val", "test"):
            for metric, v in ref.metrics[split].items():
                got = row[f"{split}_{metric}"]
                assert got == v or (np.isnan(got) and np.isnan(v)), (split, metric)
        assert (row["n_epochs"], row["stop_reason"]) == (ref.record.epochs,
                                                         ref.record.stop_reason)

    # the same swarm from a file gives the same cells, and the file's hash is kept
    path = tmp_path / "swarm.npz"
    swarm.save(path)
    grid_file = {"data": [str(path)], "axis": ["z"], "hidden": [3], "epochs": [4]}
    f = run_grid("train", grid_file, seeds="0:2", workers=1)
    metrics = [c for c in r.table if c.startswith(("train_", "val_", "test_"))]
    pd.testing.assert_frame_equal(f.table[metrics], r.table[metrics])
    from uavstudy._io import sha256

    assert (f.table["data_sha256"] == sha256(path)).all()
    with pytest.raises(InputError, match="not both"):
        run_grid("train", {**grid_file, "n_uavs": [40]}, seeds=[0], workers=1)


# --- the same table whatever the executor ----------------------------------------------------
def test_table_is_the_same_whatever_the_workers_or_finishing_order(tmp_path):
    import concurrent.futures as cf

    tables, csvs, orders = {}, {}, {}
    threads = cf.ThreadPoolExecutor(4)
    for name, kwargs in (("in_process", {"workers": 1}), ("pool2", {"workers": 2}),
                         ("pool3", {"workers": 3}), ("threads", {"executor": threads})):
        log = tmp_path / f"{name}.log"
        grid = {"a": [3, 1, 2], "log": [str(log)]}
        task = Task("jitter", jitter_task, {"a": 0, "log": ""})
        r = run_grid(task, grid, seeds="0:4", store=tmp_path / name, **kwargs)
        assert (r.cells, r.computed, r.failed) == (12, 12, 0)
        tables[name] = values(r.table).drop(columns=["log"])
        csvs[name] = pd.read_csv(r.path).drop(columns=["wall_time_s", "log"])
        orders[name] = log.read_text().split()
    threads.shutdown()
    grid_order = [f"{a},{s}" for a in (3, 1, 2) for s in range(4)]
    assert orders["in_process"] == grid_order
    # the pools really did finish cells out of grid order ...
    assert any(orders[n] != grid_order for n in ("pool2", "pool3", "threads"))
    # ... and yet every table is the same, row for row
    for name in ("pool2", "pool3", "threads"):
        pd.testing.assert_frame_equal(tables[name], tables["in_process"])
        pd.testing.assert_frame_equal(csvs[name], csvs["in_process"])
    assert list(tables["in_process"]["a"]) == [3] * 4 + [1] * 4 + [2] * 4


def test_workers_1_runs_in_this_process_and_the_pool_does_not():
    task = Task("pid", pid_task, {})
    assert set(run_grid(task, None, seeds="0:3", workers=1).table["pid"]) == {os.getpid()}
    pool = set(run_grid(task, None, seeds="0:4", workers=2).table["pid"])
    assert os.getpid() not in pool and 1 <= len(pool) <= 2


# --- failures ---------------------------------------------------------------------------------
def test_a_dying_worker_process_is_replaced_and_its_cell_run_again(tmp_path):
    marker = tmp_path / "marker"
    task = Task("dies_once", dies_once_task, {"marker": "", "victim": 0})
    grid = {"marker": [str(marker)], "victim": [2]}
    r = run_grid(task, grid, seeds="0:6", workers=2, retries=1)
    assert marker.exists()  # the worker did die
    assert (r.failed, r.computed) == (0, 6)
    ref = run_grid(task, grid, seeds="0:6", workers=1)  # marker present: nobody dies now
    pd.testing.assert_frame_equal(values(r.table), values(ref.table))


def test_a_cell_that_always_kills_its_worker_fails_after_its_retries(tmp_path):
    attempts = tmp_path / "attempts"
    task = Task("always_dies", always_dies_task, {"attempts": ""})
    r = run_grid(task, {"attempts": [str(attempts)]}, seeds="0:4", workers=2, retries=2)
    assert attempts.read_text().count("attempt") == 3  # 1 + retries
    assert r.failed == 1
    row = r.table.set_index("seed").loc[1]
    assert row["error"].startswith("BrokenProcessPool: ") and "\n" not in row["error"]
    # the cells that ran beside it were run again alone, and are done
    ok = r.table[r.table["seed"] != 1]
    assert ok["error"].isna().all() and list(ok["value"]) == [0, 2, 3]


def test_a_task_that_raises_is_recorded_and_the_others_go_on(tmp_path, registered, capsys):
    name = registered("raises_test", raises_task, {"offset": 0})
    r = run_grid(name, {"offset": [100]}, seeds="0:4", workers=2, store=tmp_path / "s")
    assert r.failed == 1 and r.computed == 4
    bad = r.failures()
    assert list(bad["seed"]) == [2]
    assert bad["error"].iloc[0] == "ValueError: no good seed 2 second line"
    assert list(r.table["value"].dropna()) == [100, 101, 103]
    # the command line says so with exit status 1, and tries the failed cell again
    code = main(["sweep", name, "--seeds", "0:4", "--grid", "offset=100",
                 "--out-dir", str(tmp_path / "s"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1
    assert out == {"schema_version": 1, "cells": 4, "computed": 1, "reused": 3, "failed": 1,
                   "path": str(tmp_path / "s" / RESULTS)}


@pytest.mark.parametrize("task, grid, seeds, match", [
    ("nope", None, "0:2",
     r"unknown task 'nope'; valid: icdab, train, icdab_seeds, takeoff_planner, "
     r"flown_takeoff, swarm_scaling"),
    ("icdab", {"safe_radius": [1]}, "0:2", r"unknown key 'safe_radius'.*valid: n_uavs, "
                                          r"generator, ranges, collision_radius, safe_distance"),
    ("icdab", {"ranges": ["dense"]}, "0:2", r"unknown ranges 'dense'; valid: paper, "
                                            r"constant_density"),
    ("icdab", {"safe_distance": ["wide"]}, "0:2", r"safe_distance must be a finite number"),
    ("icdab", {"safe_distance": [0.5, -1]}, "0:2", r"safe_distance must be .* got -1"),
    ("icdab", {"mode": ["fast"]}, "0:2", r"unknown mode 'fast'; valid: modified, standard"),
    ("icdab", {"n_uavs": [0]}, "0:2", r"n_uavs must be an integer >= 1"),
    ("icdab", {"generator": ["dream"]}, "0:2", r"unknown generator 'dream'"),
    ("icdab", None, "5:2", r"empty, reversed or negative range"),
    ("icdab", None, [], r"must not be empty"),
    ("icdab", [{"k": 5}, {"k": 5.0}], "0:2", r"same parameters twice"),
    ("icdab", {"safe_distance": [object()]}, "0:2", r"safe_distance must be a finite number"),
    ("icdab", {"k": [object()]}, "0:2", r"k must be an integer"),
    ("train", {"axis": ["w"]}, "0:2", r"unknown axis 'w'"),
    ("train", {"activation": ["tanh"]}, "0:2", r"needs 'axis'"),
    ("train", {"axis": ["x"], "activation": ["softmax"]}, "0:2", r"unknown activation"),
    ("train", {"axis": ["x"], "hidden": [0]}, "0:2", r"hidden must be"),
    ("train", {"axis": ["x"], "epochs": [-3]}, "0:2", r"epochs must be"),
])
def test_bad_input_is_one_line_before_any_cell_runs(tmp_path, task, grid, seeds, match):
    store = tmp_path / "store"
    with pytest.raises(InputError, match=match) as info:
        run_grid(task, grid, seeds, store=store, workers=1)
    assert "\n" not in str(info.value)
    assert not store.exists()  # refused before the store was even made


def test_bad_input_on_the_command_line_exits_2_with_one_line(tmp_path, capsys):
    for argv in (["sweep", "icdab", "--seeds", "0:2", "--grid", "safe_distance=-1"],
                 ["sweep", "icdab", "--seeds", "0:2", "--grid", "speed"],
                 ["sweep", "icdab", "--seeds", "0:2", "--grid", "k=3", "--grid", "k=4"],
                 ["sweep", "icdab", "--grid", "k=3"],
                 ["sweep", "icdab", "--seeds", "0:2", "--workers", "0"],
                 ["sweep", "icdab", "--seeds", "0:2", "--scheduler", "tcp://h:1", "--workers",
                  "2"],
                 ["sweep", "train", "--seeds", "0:2"]):
        assert main(argv + ["--out-dir", str(tmp_path / "s")]) == 2, argv
        err = capsys.readouterr().err.strip()
        assert err.startswith("uavstudy sweep: error: ") and "\n" not in err, err
    with pytest.raises(SystemExit) as exit_info:
        main(["sweep", "icdab", "--seeds", "4:1"])
    assert exit_info.value.code == 2
    assert not (tmp_path / "s").exists()


def test_executor_arguments_are_checked(monkeypatch):
    import concurrent.futures as cf

    with pytest.raises(InputError, match="not both"):
        run_grid("icdab", None, executor=cf.ThreadPoolExecutor(1), scheduler="local")
    with pytest.raises(InputError, match="own workers"):
        run_grid("icdab", None, executor=cf.ThreadPoolExecutor(1), workers=2)
    with pytest.raises(InputError, match="concurrent.futures.Executor"):
        run_grid("icdab", None, executor="my laptop")
    with pytest.raises(InputError, match="progress must be"):
        run_grid("icdab", None, progress="yes")
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if dask were not installed
    with pytest.raises(InputError, match=r"pip install -e '\.\[cluster\]'"):
        run_grid("icdab", FAST_ICDAB, seeds=[0], scheduler="tcp://127.0.0.1:9")


# --- the store ------------------------------------------------------------------------------
def test_store_keeps_cells_and_a_rerun_reuses_them(tmp_path):
    store = tmp_path / "s"
    first = run_grid("icdab", FAST_ICDAB, seeds="0:3", workers=2, store=store)
    manifest = json.loads((store / MANIFEST).read_text())
    assert manifest["task"] == "icdab" and manifest["package_version"] == first.table.loc[
        0, "package_version"]
    assert len(cell_files(store)) == 3
    more = run_grid("icdab", FAST_ICDAB, seeds="0:5", workers=2, store=store)
    assert (more.cells, more.computed, more.reused) == (5, 2, 3)
    pd.testing.assert_frame_equal(more.table.iloc[:3], first.table)  # reused as stored
    csv = pd.read_csv(store / RESULTS)
    assert list(csv["seed"]) == [0, 1, 2, 3, 4]
    cell = json.loads(cell_files(store)[0].read_text())
    assert set(cell) >= {"key", "task", "package_version", "params", "seed", "record",
                         "error", "wall_time_s"}
    assert cell["params"]["n_uavs"] == 40


def test_a_folder_of_another_task_or_version_is_refused(tmp_path):
    store = tmp_path / "s"
    run_grid("icdab", FAST_ICDAB, seeds=[0], workers=1, store=store)
    grid = {"n_uavs": [40], "axis": ["z"], "hidden": [2], "epochs": [2]}
    with pytest.raises(InputError, match=r"holds cells of task 'icdab'.*runs task 'train'"):
        run_grid("train", grid, seeds=[0], workers=1, store=store)
    m = json.loads((store / MANIFEST).read_text())
    (store / MANIFEST).write_text(json.dumps({**m, "package_version": "0.0.1"}))
    with pytest.raises(InputError, match=r"computed with uavstudy 0\.0\.1"):
        run_grid("icdab", FAST_ICDAB, seeds=[0], workers=1, store=store)
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("my own file\n")
    with pytest.raises(InputError, match="not a sweep folder"):
        run_grid("icdab", FAST_ICDAB, seeds=[0], workers=1, store=other)
    assert (other / "notes.txt").read_text() == "my own file\n"


def test_a_cell_file_that_is_not_its_cell_is_refused(tmp_path):
    store = tmp_path / "s"
    run_grid("icdab", FAST_ICDAB, seeds="0:2", workers=1, store=store)
    a, b = cell_files(store)
    a.write_text(b.read_text())  # seed 1's cell under seed 0's name
    with pytest.raises(InputError, match="does not hold the cell its name says"):
        run_grid("icdab", FAST_ICDAB, seeds="0:2", workers=1, store=store)


def test_a_failed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    store = tmp_path / "s"
    run_grid("icdab", FAST_ICDAB, seeds="0:2", workers=1, store=store)
    before = (store / RESULTS).read_bytes()

    def broken_to_csv(self, path, *args, **kwargs):
        Path(path).write_text("seed,half a li")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pd.DataFrame, "to_csv", broken_to_csv)
    with pytest.raises(OSError):
        run_grid("icdab", FAST_ICDAB, seeds="0:3", workers=1, store=store)
    assert (store / RESULTS).read_bytes() == before  # the good table is kept
    assert not [p for p in store.rglob(".*")]  # and no temporary file is left
    assert len(cell_files(store)) == 3  # the new cell was kept before the table failed


CRASH_SCRIPT = """
import json, os, signal, sys
from pathlib import Path
from uavstudy.sweep import Task, run_grid

def crash_task(params, seed):
    marker = Path(params["marker"])
    if seed == 3 and not marker.exists():
        marker.write_text("x")
        os.kill(os.getpid(), signal.SIGKILL)  # the whole run dies, mid-sweep
    return {"value": seed * seed}

task = Task("crash", crash_task, {"marker": ""})
r = run_grid(task, {"marker": [sys.argv[2]]}, seeds="0:6", workers=1, store=sys.argv[1])
print(json.dumps(r.summary()))
"""


def test_a_killed_run_leaves_complete_cells_and_resumes(tmp_path):
    script = tmp_path / "crash.py"
    script.write_text(CRASH_SCRIPT)
    store, marker = tmp_path / "s", tmp_path / "marker"
    args = [sys.executable, str(script), str(store), str(marker)]
    first = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert first.returncode == -9  # SIGKILL
    files = cell_files(store)
    assert len(files) == 3 and not (store / RESULTS).exists()
    cells = [json.loads(f.read_text()) for f in files]  # each one complete JSON
    assert sorted((c["seed"], c["record"]["value"]) for c in cells) == [(0, 0), (1, 1), (2, 4)]
    second = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert second.returncode == 0, second.stderr
    assert json.loads(second.stdout)["computed"] == 3
    assert json.loads(second.stdout)["reused"] == 3
    assert list(pd.read_csv(store / RESULTS)["value"]) == [0, 1, 4, 9, 16, 25]


def test_an_interrupted_sweep_computes_only_the_missing_cells(tmp_path):
    store = tmp_path / "s"

    def stop_after_three(done, total):
        if done == 3:
            raise KeyboardInterrupt

    before = set(mp.active_children())  # other tests' processes are not this pool's
    with pytest.raises(KeyboardInterrupt):
        run_grid("icdab", FAST_ICDAB, seeds="0:8", workers=2, store=store,
                 progress=stop_after_three)
    assert len(cell_files(store)) == 3
    deadline = time.monotonic() + 10  # the pool's processes were ended (and reaped)
    while set(mp.active_children()) - before and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not set(mp.active_children()) - before
    resumed = run_grid("icdab", FAST_ICDAB, seeds="0:8", workers=2, store=store)
    assert (resumed.computed, resumed.reused) == (5, 3)
    fresh = run_grid("icdab", FAST_ICDAB, seeds="0:8", workers=1)
    pd.testing.assert_frame_equal(values(resumed.table), values(fresh.table))


def test_progress_counts_reused_cells_and_every_finished_one(tmp_path):
    calls = []
    run_grid("icdab", FAST_ICDAB, seeds="0:2", workers=1, store=tmp_path / "s")
    run_grid("icdab", FAST_ICDAB, seeds="0:4", workers=2, store=tmp_path / "s",
             progress=lambda done, total: calls.append((done, total)))
    assert calls == [(2, 4), (3, 4), (4, 4)]


# --- objects as grid values, reaching forked workers ------------------------------------------
def apply_task(params, seed):
    return {"y": float(params["fn"](seed))}


def test_objects_with_a_config_reach_the_workers_and_are_keyed_by_it(tmp_path):
    class Scaled:  # defined here, so it cannot be pickled by reference
        def __init__(self, factor):
            self.factor = factor

        def config(self):
            return {"name": f"scaled_{self.factor}", "factor": self.factor}

        def __call__(self, x):
            return self.factor * x + 0.5

    assert executors.pool_context().get_start_method() == "fork"
    task = Task("apply", apply_task, {"fn": None})
    r = run_grid(task, {"fn": [Scaled(2), Scaled(3)]}, seeds="0:3", workers=2,
                 store=tmp_path / "s")
    assert r.failed == 0, r.failures()["error"].tolist()
    assert list(r.table["fn"]) == ["scaled_2"] * 3 + ["scaled_3"] * 3
    assert list(r.table["y"]) == [0.5, 2.5, 4.5, 0.5, 3.5, 6.5]
    # another instance with the same description is the same cell
    again = run_grid(task, {"fn": [Scaled(3)]}, seeds="0:3", workers=2, store=tmp_path / "s")
    assert again.reused == 3
    with pytest.raises(InputError, match="no config"):
        run_grid(task, {"fn": [lambda x: x]}, seeds=[0], workers=1)


def kind_task(params, seed):
    return {"kind": type(params["fn"]).__name__}


def test_two_classes_with_the_same_settings_are_two_cells(tmp_path):
    class Plain:
        def config(self):
            return {}

    class Named(Plain):
        name = "named"

    task = Task("kind", kind_task, {"fn": None})
    first = run_grid(task, {"fn": [Plain()]}, seeds=[0], workers=1, store=tmp_path / "s")
    other = run_grid(task, {"fn": [Named()]}, seeds=[0], workers=1, store=tmp_path / "s")
    assert (other.computed, other.reused) == (1, 0)  # not mistaken for the Plain cell
    assert (first.table.loc[0, "fn"], other.table.loc[0, "fn"]) == ("Plain", "named")
    assert list(other.table["kind"]) == ["Named"]


def test_the_studys_strategy_objects_are_grid_values():
    from uavstudy.icdab.strategies import AwayFromOther, get_direction

    r = run_grid("icdab", {**FAST_ICDAB, "direction": ["away", AwayFromOther()]}, seeds=[1],
                 workers=1)
    assert list(r.table["direction"]) == ["away", "away"] and r.failed == 0
    assert r.table.loc[0, "n_manipulations"] == r.table.loc[1, "n_manipulations"]
    assert isinstance(get_direction("away"), AwayFromOther)


# --- the result and the command line ----------------------------------------------------------
def test_result_reads_well_and_its_summary_has_the_issue_keys():
    r = run_grid("icdab", FAST_ICDAB, seeds="0:2", workers=1)
    assert set(r.summary()) == {"cells", "computed", "reused", "failed", "path"}
    text = repr(r)
    assert text.startswith("SweepResult(task=icdab, cells=2") and len(text) < 150
    assert "<table>" in r._repr_html_()
    frame = r.to_frame()
    pd.testing.assert_frame_equal(frame, r.table)
    frame.loc[0, "seed"] = 99
    assert r.table.loc[0, "seed"] == 0
    cols = list(r.table.columns)
    assert cols[:2] == ["n_uavs", "generator"] and cols[-3:] == ["package_version",
                                                                 "wall_time_s", "error"]


def test_registry_refuses_clashes_and_lists_tasks(registered):
    assert task_names()[:2] == ("icdab", "train")
    registered("mine", counting_task, {"log": ""})
    assert "mine" in task_names()
    with pytest.raises(InputError, match="already registered"):
        register_task("mine", counting_task, keys={})
    with pytest.raises(InputError, match="column of every sweep table"):
        register_task("clash", counting_task, keys={"seed": 0})
    with pytest.raises(InputError, match="task name"):
        register_task("two words", counting_task, keys={})


def test_grid_values_on_the_command_line_are_json_scalars_or_text():
    from uavstudy.cli.sweep import parse_grid

    assert parse_grid(["a=1,2.5,true,null,x", "b=-3"]) == {"a": [1, 2.5, True, None, "x"],
                                                          "b": [-3]}
    assert parse_grid(['mode="standard"']) == {"mode": ["standard"]}
    for bad in (["speed"], ["=1"], ["a=1,,2"], ["a=1", "a=2"]):
        with pytest.raises(InputError):
            parse_grid(bad)


def test_cli_writes_the_store_and_prints_the_table_without_one(tmp_path, capsys):
    out = tmp_path / "sweep"
    code = main(["sweep", "icdab", "--seeds", "0:2", "--grid", "safe_distance=0.5,2.3",
                 "--grid", "n_uavs=40", "--grid", "verify=false", "--workers", "2",
                 "--out-dir", str(out)])
    text = capsys.readouterr().out
    assert code == 0 and "4 cells: 4 computed, 0 reused, 0 failed" in text
    table = pd.read_csv(out / RESULTS)
    assert list(zip(table["safe_distance"], table["seed"])) == [(0.5, 0), (0.5, 1), (2.3, 0),
                                                                (2.3, 1)]
    ref = run_grid("icdab", {"safe_distance": [0.5, 2.3], **FAST_ICDAB}, seeds="0:2",
                   workers=1)
    pd.testing.assert_frame_equal(table.drop(columns=["wall_time_s", "threshold", "max_delay",
                                                      "delay_s", "takeoff_makespan_s",
                                                      "mission_makespan_s", "safe", "error"]),
                                  values(ref.table).drop(columns=[
                                      "threshold", "max_delay", "delay_s", "takeoff_makespan_s",
                                      "mission_makespan_s", "safe", "error"]),
                                  check_dtype=False)
    # the rerun reuses every cell
    code = main(["sweep", "icdab", "--seeds", "0:2", "--grid", "safe_distance=0.5,2.3",
                 "--grid", "n_uavs=40", "--grid", "verify=false", "--out-dir", str(out),
                 "--json"])
    captured = capsys.readouterr()
    assert code == 0 and json.loads(captured.out)["reused"] == 4 and captured.err == ""
    # without a folder nothing is written and the table goes to standard output
    code = main(["sweep", "icdab", "--seeds", "0:2", "--grid", "n_uavs=40", "--grid",
                 "verify=false", "--workers", "1"])
    printed = capsys.readouterr().out
    assert code == 0 and list(pd.read_csv(io.StringIO(printed))["seed"]) == [0, 1]


def test_cli_lists_a_tasks_keys(capsys):
    assert main(["sweep", "train", "--list-keys", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["required"] == ["axis"] and out["keys"]["n_uavs"] == 500
    assert out["keys"]["ratios"] == [0.7, 0.15, 0.15]


def test_cli_module_imports_only_argparse_and_common_at_the_top():
    tree = ast.parse((REPO / "uavstudy" / "cli" / "sweep.py").read_text())
    top = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            top.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            top.add("." * node.level + (node.module or ""))
    assert top == {"__future__", "argparse", "._common"}


def test_cli_help_lists_sweep():
    out = subprocess.run([sys.executable, "-m", "uavstudy", "sweep", "--help"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0
    assert "--scheduler" in out.stdout and "--out-dir" in out.stdout
    assert textwrap.dedent("uavstudy sweep icdab --seeds 0:20") in out.stdout


def test_dask_is_imported_only_when_asked_for():
    code = ("import sys; from uavstudy.sweep import run_grid; "
            "run_grid('icdab', {'n_uavs': [30], 'verify': [False]}, seeds='0:2', workers=2); "
            "print(sorted(m for m in ('dask', 'distributed') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_json_reference_lists_exactly_the_sweep_keys(tmp_path, capsys):
    import re

    page = (REPO / "book" / "json_records.md").read_text(encoding="utf-8")
    section = page.split("## `uavstudy sweep --json`", 1)[1].split("\n## ", 1)[0]
    documented = set(re.findall(r"^\| `([^`]+)` \|", section, flags=re.M))
    assert main(["sweep", "icdab", "--seeds", "0", "--grid", "n_uavs=30", "--grid",
                 "verify=false", "--workers", "1", "--out-dir", str(tmp_path / "s"),
                 "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)) == documented
