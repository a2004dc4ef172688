"""Chapter 10's task that is not linear: the committed file and record, refitted independently.

The record tests read ``data/nonlinear_task.npz`` and ``data/results/nonlinear_prediction.csv``
with numpy and the csv module alone and refit the least-squares map themselves; the others
fly small tasks (a few seconds) and check the package against references of their own.
"""
import csv
import itertools
import json
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

from uavstudy import InputError

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "data" / "nonlinear_task.npz"
RECORD = ROOT / "data" / "results" / "nonlinear_prediction.csv"
ARRAYS = {"inputs", "outputs", "train_index", "val_index", "test_index", "seeds", "duration_s",
          "repeat_outputs", "noise_floor_m2"}


@pytest.fixture(scope="module")
def task():
    with np.load(TASK, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def record():
    with open(RECORD, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def small():
    from uavstudy.prediction.nonlinear_task import make_nonlinear_task

    return make_nonlinear_task(120, n_uavs=16, seeds=[0, 3], n_repeats=3)


# --- the committed task and record ------------------------------------------------------------
def test_the_task_file_holds_exactly_its_arrays_in_their_shapes(task):
    assert set(task) == ARRAYS
    n = task["inputs"].shape[0]
    assert task["inputs"].shape == (n, 5) and task["outputs"].shape == (n, 201)
    seeds = task["seeds"]
    assert seeds.ndim == 1 and seeds.size >= 10 and len(set(seeds.tolist())) == seeds.size
    for name in ("train_index", "val_index", "test_index"):
        assert task[name].shape[0] == seeds.size and task[name].dtype.kind == "i"
    for row in range(seeds.size):
        parts = [task[k][row] for k in ("train_index", "val_index", "test_index")]
        assert sorted(np.concatenate(parts).tolist()) == list(range(n))  # a division
        assert all(p.size > 0 for p in parts)
    assert task["duration_s"].shape == () and float(task["duration_s"]) % 4 == 0
    r = task["repeat_outputs"]
    assert r.shape[0] == n and r.shape[1] >= 2 and r.shape[2] == 201
    assert task["noise_floor_m2"].shape == ()
    # the repeats fly the same routes with other draws: the same start, another path
    np.testing.assert_allclose(r[:, 0, 0], task["outputs"][:, 0], atol=0.2)
    assert not np.array_equal(r[:, 0], task["outputs"])


def test_the_noise_floor_recomputes_from_the_repeated_flights(task):
    r = task["repeat_outputs"]
    mean = r.mean(axis=1, keepdims=True)
    variance = ((r - mean) ** 2).sum(axis=1) / (r.shape[1] - 1)
    np.testing.assert_allclose(float(task["noise_floor_m2"]), variance.mean(), rtol=1e-12)


def test_an_independent_least_squares_refit_gives_the_recorded_linear_test_mse(task, record):
    linear = {int(r["seed"]): float(r["test_mse_m2"]) for r in record if r["model"] == "linear"}
    seeds = task["seeds"].tolist()
    assert sorted(linear) == sorted(seeds)
    x, y = task["inputs"], task["outputs"]
    design = np.column_stack([x, np.ones(len(x))])
    for row, seed in enumerate(seeds):
        train, test = task["train_index"][row], task["test_index"][row]
        coef = np.linalg.lstsq(design[train], y[train], rcond=None)[0]
        mse = np.mean((design[test] @ coef - y[test]) ** 2)
        assert abs(mse - linear[seed]) <= 1e-6 * mse, (seed, mse, linear[seed])


def test_the_record_has_one_row_per_model_activation_and_seed(task, record):
    head = list(record[0])
    assert head[:5] == ["model", "activation", "seed", "test_mse_m2", "train_seconds"]
    keys = [(r["model"], r["activation"], r["seed"]) for r in record]
    assert len(keys) == len(set(keys))
    seeds = {int(r["seed"]) for r in record}
    assert seeds == set(task["seeds"].tolist()) and len(seeds) >= 10
    models = {r["model"] for r in record}
    assert {"network", "linear", "poly2", "poly3", "kernel_ridge", "gp", "mlp_adam"} <= models
    eight = {"sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
             "adaptoswelligauss"}
    assert eight <= {r["activation"] for r in record if r["model"] == "network"}
    per = {}
    for m, a, s in keys:
        per.setdefault((m, a), set()).add(s)
    assert all(len(v) == len(seeds) for v in per.values())
    assert all(float(r["test_mse_m2"]) > 0 and float(r["train_seconds"]) >= 0 for r in record)
    assert {float(r["duration_s"]) for r in record} == {float(task["duration_s"])}


def test_the_manifest_entry_names_the_file_and_regenerates_its_inputs_and_splits(task):
    import hashlib

    from uavstudy.data.manifest import read_manifest
    from uavstudy.data.swarm import sample_waypoints
    from uavstudy.prediction.nonlinear_task import free_inputs, task_split

    chapter1 = read_manifest(ROOT / "data")
    assert {e["file"] for e in chapter1} == {"swarm_minjerk.npz", "swarm_flight.npz"}
    entry = read_manifest(ROOT / "data", kind="nonlinear_task")
    assert [e["file"] for e in entry] == ["nonlinear_task.npz"]
    entry = entry[0]
    assert entry["sha256"] == hashlib.sha256(TASK.read_bytes()).hexdigest()
    p = entry["parameters"]
    assert p["duration_s"] == float(task["duration_s"]) and p["seeds"] == task["seeds"].tolist()
    n = entry["n_uavs"]
    stream = np.random.SeedSequence(entry["seed"]).spawn(3)[0]  # the waypoints' stream
    np.testing.assert_array_equal(free_inputs(sample_waypoints(n, np.random.default_rng(stream))),
                                  task["inputs"])
    for row, seed in enumerate(p["seeds"]):
        for k, part in zip(("train_index", "val_index", "test_index"),
                           task_split(n, seed, p["ratios"])):
            np.testing.assert_array_equal(task[k][row], part)


# --- the generator ----------------------------------------------------------------------------
def test_the_task_is_chapter_1s_flight_with_the_times_squeezed(small):
    from uavstudy.data import generate_swarm
    from uavstudy.prediction.nonlinear_task import axis_inputs

    swarm = generate_swarm(16, seed=0, generator="flight", time_points=(0, 60, 120))
    np.testing.assert_array_equal(small.outputs, swarm.positions[:, :, 0])
    wp = swarm.waypoints
    np.testing.assert_array_equal(small.inputs, np.column_stack(
        [wp[:, 0, 0], wp[:, 0, 1], wp[:, 2, 0], wp[:, 2, 1], wp[:, 1, 2]]))
    np.testing.assert_allclose(axis_inputs(small.inputs), wp[:, :, 0], atol=1e-12)
    np.testing.assert_array_equal(small.waypoints(), wp)
    assert small.noise_floor_m2 > 0 and small.train_index.shape == (2, 12)


def test_a_saved_task_reads_back_bit_for_bit_with_its_manifest_entry(small, tmp_path):
    from uavstudy.data.manifest import read_manifest
    from uavstudy.prediction.nonlinear_task import load_nonlinear_task, write_nonlinear_task

    path = write_nonlinear_task(small, tmp_path)
    with zipfile.ZipFile(path) as zf:
        assert {n[:-4] for n in zf.namelist()} == ARRAYS
    back = load_nonlinear_task(path)
    assert back.equals(small) and back.duration_s == 120.0
    entry, = read_manifest(tmp_path, kind="all")
    assert entry["kind"] == "nonlinear_task" and entry["parameters"]["n_repeats"] == 3
    (tmp_path / "again").mkdir()
    assert path.read_bytes() == write_nonlinear_task(small, tmp_path / "again", path.name,
                                                     manifest=False).read_bytes()


def test_chapter_1s_entries_stay_first_and_unchanged_beside_another_kind(tmp_path):
    from uavstudy.data import generate_swarm
    from uavstudy.data.manifest import (check_folder, read_manifest, write_datasets,
                                        write_manifest_entry)

    write_datasets({"small": generate_swarm(3, seed=1)}, tmp_path)
    before = (tmp_path / "MANIFEST.json").read_text()
    write_manifest_entry(tmp_path, {"file": "other.npz", "kind": "nonlinear_task"})
    after = json.loads((tmp_path / "MANIFEST.json").read_text())
    assert json.dumps(after[:1], indent=2)[1:-2] in before  # the first entry's text as it was
    assert [e["file"] for e in after] == ["small.npz", "other.npz"]
    write_datasets({"small": generate_swarm(3, seed=1)}, tmp_path)  # chapter 1 rewrites its own
    assert [e["file"] for e in read_manifest(tmp_path, kind="all")] == ["small.npz", "other.npz"]
    assert check_folder(tmp_path) == {"small.npz": True}
    with pytest.raises(InputError, match="kind"):
        write_manifest_entry(tmp_path, {"file": "x.npz"})


# --- bad input --------------------------------------------------------------------------------
@pytest.mark.parametrize("call, match", [
    (lambda m: m.check_duration(42), r"multiple of 4 s .* got 42"),
    (lambda m: m.check_duration(-8), r"duration_s must be a finite number in \(0, inf\]"),
    (lambda m: m.make_nonlinear_task(28, n_uavs=20), r"every path is saturated.*at least 32 s"),
    (lambda m: m.make_nonlinear_task(120, n_uavs=20, ratios=(0.7, 0.3, 0.0)),
     r"leaves the test set empty"),
    (lambda m: m.make_nonlinear_task(120, n_uavs=20, n_repeats=1), r"n_repeats must be"),
])
def test_bad_task_input_is_one_line(call, match):
    from uavstudy.prediction import nonlinear_task

    with pytest.raises(InputError, match=match) as info:
        call(nonlinear_task)
    assert "\n" not in str(info.value)


def test_a_duration_is_refused_exactly_when_every_path_is_saturated():
    from uavstudy.prediction.nonlinear_task import check_duration, saturated_share

    wp = np.zeros((2, 3, 3))
    wp[:, 2, :2] = [[200.0, 0.0], [300.0, 0.0]]  # routes of 200 and 300 m
    wp[:, 1, 2] = [30.0, 40.0]                   # climbs of 30 and 40 m
    # at 5 m/s and 2 m/s: 36 s covers neither route (180 m) and only the first climb (36 m)
    assert saturated_share(wp, 36.0) == 0.5
    assert saturated_share(wp, 28.0) == 1.0 and saturated_share(wp, 80.0) == 0.0
    assert check_duration(36, wp) == 36.0
    with pytest.raises(InputError, match="every path is saturated"):
        check_duration(28, wp)


@pytest.mark.parametrize("grid, match", [
    ({"model": ["svm"], "duration_s": [120]}, r"unknown model 'svm'"),
    ({"model": ["gp"], "activation": ["relu"], "duration_s": [120]},
     r"activation applies only to the network"),
    ({"activation": ["softsign"], "duration_s": [120]}, r"softsign"),
    ({"duration_s": [42]}, r"multiple of 4 s"),
    ({"duration_s": [120], "ratios": [[0.7, 0.3, 0.0]]}, r"test set empty"),
    ({"model": ["linear"]}, r"give duration_s"),
])
def test_the_sweep_task_refuses_a_bad_cell_before_any_runs(grid, match):
    from uavstudy.sweep import run_grid
    import uavstudy.studies  # noqa: F401 - registers the tasks

    with pytest.raises(InputError, match=match):
        run_grid("nonlinear", grid, [0], workers=1)


def test_an_unknown_baseline_is_refused():
    from uavstudy.prediction.nonlinear_models import fit_model
    from uavstudy.studies import nonlinear_comparison

    with pytest.raises(InputError, match=r"unknown baseline 'svm'; valid: linear, poly2"):
        nonlinear_comparison(duration_s=120, baselines=["svm"])
    with pytest.raises(InputError, match=r"unknown model 'svm'"):
        fit_model("svm", np.zeros((5, 2)), np.zeros((5, 3)), ([0, 1, 2], [3], [4]))


# --- the models and the statistics ------------------------------------------------------------
def _quadratic(n=90, seed=0):
    # 21 outputs along a "time" s in [0, 1], each a quadratic function of the three inputs
    rng = np.random.default_rng(seed)
    x = rng.uniform(-2, 2, (n, 3))
    s = np.linspace(0.0, 1.0, 21)
    y = (np.outer(x[:, 0] * x[:, 1], s) + np.outer(x[:, 2] ** 2 - x[:, 0], 1 - s)
         + 2 * x[:, [1]])
    return x, y, (np.arange(60), np.arange(60, 75), np.arange(75, n))


def test_polynomial_ridge_of_degree_2_fits_a_quadratic_map_the_linear_one_cannot():
    from uavstudy.prediction.nonlinear_models import fit_model

    x, y, split = _quadratic()
    te = split[2]
    poly = fit_model("poly2", x, y, split)
    linear = fit_model("linear", x, y, split)
    assert poly.mse(x[te], y[te]) < 1e-6 < 0.1 < linear.mse(x[te], y[te])
    assert poly.settings["alpha"] <= 1e-4  # the validation chose a small penalty
    # the independent reference: least squares on the monomials, as numpy solves it
    f = np.column_stack([np.ones(len(x)), x] + [x[:, i] * x[:, j] for i, j in
                                                itertools.combinations_with_replacement(range(3), 2)])
    coef = np.linalg.lstsq(f[split[0]], y[split[0]], rcond=None)[0]
    np.testing.assert_allclose(poly.predict(x[te]), f[te] @ coef, atol=1e-3)


@pytest.mark.parametrize("model", ["kernel_ridge", "gp", "mlp_adam", "network"])
def test_every_nonlinear_model_beats_the_linear_map_on_a_quadratic_map(model, monkeypatch):
    from uavstudy.prediction import nonlinear_models
    from uavstudy.prediction.nonlinear_models import fit_model

    # one of the MLP's eight settings keeps the test short; the search is the same code
    monkeypatch.setitem(nonlinear_models.TUNING, "mlp_adam", {
        "hidden_layer_sizes": [(15,)], "activation": ["tanh"], "learning_rate_init": [1e-2]})
    x, y, split = _quadratic()
    te = split[2]
    fit = fit_model(model, x, y, split, seed=1)
    assert fit.predict(x[te]).shape == y[te].shape
    assert fit.mse(x[te], y[te]) < 0.5 * fit_model("linear", x, y, split).mse(x[te], y[te])
    assert fit.seconds >= 0 and json.loads(fit.settings_text()) == fit.settings


def test_the_network_is_the_packages_trainer_from_the_seeds_weight_stream():
    from uavstudy.prediction import fitnet, train_lm
    from uavstudy.prediction.nonlinear_models import fit_model
    from uavstudy.prediction.training import seed_streams

    x, y, split = _quadratic()
    fit = fit_model("network", x, y, split, seed=4, activation="swish", hidden=4, epochs=30)
    net = fitnet(x, y, hidden=4, activation="swish", train_index=split[0],
                 rng=seed_streams(4)[1])
    best, rec = train_lm(net, x, y, split, epochs=30)
    np.testing.assert_array_equal(fit.predict(x), best.predict(x))
    assert (fit.n_epochs, fit.stop_reason) == (rec.epochs, rec.stop_reason)


def test_wilcoxon_p_is_the_exact_two_sided_signed_rank_p():
    from uavstudy.studies.nonlinear_summary import wilcoxon_p

    rng = np.random.default_rng(3)
    a, b = rng.uniform(1, 3, 9), rng.uniform(1, 3, 9)
    d = np.log(a / b)
    ranks = np.argsort(np.argsort(np.abs(d))) + 1
    observed = min(ranks[d > 0].sum(), ranks[d < 0].sum())
    sums = [sum(r for r, s in zip(ranks, signs) if s) for signs in
            itertools.product([0, 1], repeat=d.size)]  # every sign pattern, equally likely
    total = ranks.sum()
    brute = np.mean([min(s, total - s) <= observed for s in sums])
    assert math.isclose(wilcoxon_p(a, b), brute, rel_tol=1e-12)


def test_the_rule_for_t_takes_the_largest_duration_at_ten_floors():
    import pandas as pd

    from uavstudy.studies import choose_duration

    survey = pd.DataFrame({"duration_s": [200.0, 140.0, 136.0, 132.0, 120.0],
                           "linear_ratio_median": [1.0, 9.9, 10.0, 14.0, 40.0]})
    assert choose_duration(survey) == 136.0 and choose_duration(survey, 20) == 120.0
    with pytest.raises(InputError, match="no duration"):
        choose_duration(survey, 100)
