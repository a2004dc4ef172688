"""One record per swarm (typed parameters in, a tidy table or a flat row out), the sweep task
that runs it, and its distribution over seeds."""
import math

import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import avoid_collisions, detect_collisions, icdab_batches, run_icdab
from uavstudy.icdab.pads import pad_pairs
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.icdab.takeoff import STRATEGIES, takeoff_strategies
from uavstudy.reproduction import percentile_of
from uavstudy.studies import (SEED_DEFAULTS, SeedParams, SeedRecord, check_seed_params,
                              distribution, key, seed_record, swarm_record)
from uavstudy.sweep import run_grid

SMALL = SeedParams(n_uavs=60, safe_distances=(0.5, 1.9), standard_budget=3000)


@pytest.fixture(scope="module")
def typed():
    return seed_record(SMALL, 3)


@pytest.fixture(scope="module")
def record(typed):
    return typed.flat()


def test_the_record_is_typed_and_tidy(typed, record):
    assert isinstance(typed, SeedRecord)
    assert typed["t9", 1.9, "batches", "linear"] == record["t9/1.9/batches/linear"]
    frame = typed.to_frame()
    assert list(frame.columns) == ["group", "item", "measure", "time_model", "value"]
    assert len(frame) == len(record)
    row = frame[(frame["group"] == "t9") & (frame["item"] == 1.9) & (frame["measure"] == "batches")
                & (frame["time_model"] == "linear")]
    assert row["value"].tolist() == [record["t9/1.9/batches/linear"]]
    pads = frame[frame["group"] == "pads"]
    assert pads["item"].isna().all() and pads["time_model"].isna().all()
    # the record of a Swarm is the record of its paths
    swarm = Swarm(generate_swarm(60, seed=3), SMALL.safety)
    assert swarm_record(swarm, SMALL).flat() == record


def test_the_record_is_flat_and_json_able(record):
    import json

    for k, v in record.items():
        assert isinstance(k, str) and v is None or isinstance(v, (bool, int, float)), (k, v)
    json.dumps(record, allow_nan=False)
    assert key("t9", 0.5, "batches", "linear") == "t9/0.5/batches/linear"
    for tm in ("samples", "linear"):
        for name in ("batches_before", "batches_after", "largest_before", "largest_after",
                     "pairs_after_avoidance"):
            assert key("t8", name, tm) in record
        for sd in (0.5, 1.9):
            assert key("t9", sd, "batches", tm) in record
    for strategy in STRATEGIES:
        assert key("takeoff", strategy, "takeoff_makespan_s") in record


def test_the_record_equals_the_functions_it_summarises(record):
    swarm = generate_swarm(60, seed=3)
    r = run_icdab(swarm)  # continuous time, the triangle
    assert record["detection/n_pairs/samples"] == r.detection.n_pairs
    assert record["detection/n_pairs/linear"] == r.detection_linear.n_pairs
    for tm in ("samples", "linear"):
        view = r.view(tm)
        assert record[key("t8", "batches_before", tm)] == view.baseline.n_batches
        assert record[key("t8", "batches_after", tm)] == view.batches.n_batches
        assert record[key("t8", "largest_after", tm)] == view.batches.largest
        assert record[key("t8", "pairs_after_avoidance", tm)] == view.remaining.n_pairs
        # Table 9 at the reference safe distance is Table 8
        assert record[key("t9", 0.5, "batches", tm)] == record[key("t8", "batches_after", tm)]
    # another safe distance, from scratch
    av = avoid_collisions(Swarm(swarm, SafetyParams(safe_distance=1.9)))
    lin = detect_collisions(av.positions, time_model="linear", method="brute")
    assert record["t9/1.9/pairs_after_avoidance/samples"] == av.remaining.n_pairs
    assert record["t9/1.9/pairs_after_avoidance/linear"] == lin.n_pairs
    b = icdab_batches(av.positions, av.batching_list, time_model="linear")
    assert record["t9/1.9/batches/linear"] == b.n_batches
    assert record["t9/1.9/manipulations"] == av.total_manipulations
    table = takeoff_strategies(swarm)
    for strategy, row in table.iterrows():
        got = record[key("takeoff", strategy, "takeoff_makespan_s")]
        want = row["takeoff_makespan_s"]
        assert (got is None and math.isnan(want)) or got == want
    pads = pad_pairs(swarm, 1.0)
    assert record["pads/takeoff_pairs"] == len(pads["takeoff"])
    assert record["pads/either_pairs"] == len(pads["either"])
    assert record["pads/expected_takeoff_pairs"] > 0
    std = avoid_collisions(swarm, mode="standard", budget=3000, airborne_only=True)
    assert record["standard_airborne/converged"] == std.converged
    assert record["standard_airborne/manipulations"] == std.total_manipulations
    assert record["flyability/smooth/share_unflyable"] == 0.0


def test_the_sweep_task_runs_the_same_record():
    r = run_grid("icdab_seeds", {"n_uavs": [40], "safe_distances": [[0.5]]}, seeds="0:2",
                 workers=1)
    assert r.failed == 0 and r.table["seed"].tolist() == [0, 1]
    direct = seed_record(SeedParams(n_uavs=40, safe_distances=[0.5]), 1).flat()
    row = r.table.iloc[1]
    for k, v in direct.items():
        assert (v is None and pd.isna(row[k])) or row[k] == v, k


@pytest.mark.parametrize("grid, seeds, match", [
    ({"limit": [0]}, "0:2", "limit must be an integer >= 1"),
    ({"safe_distances": [[]]}, "0:2", "at least one safe distance"),
    ({"safe_distances": [[0.5, -1]]}, "0:2", "each of safe_distances"),
    ({"generator": ["dream"]}, "0:2", "unknown generator"),
    ({"safe_radius": [1]}, "0:2", "unknown key 'safe_radius'"),
    (None, "5:2", "empty, reversed or negative range"),
    (None, "-1:3", "empty, reversed or negative range"),
])
def test_bad_input_fails_before_any_cell(grid, seeds, match):
    with pytest.raises(InputError, match=match):
        run_grid("icdab_seeds", grid, seeds=seeds, workers=1)


def test_the_parameters_are_checked():
    p = check_seed_params({})
    assert p == {**SEED_DEFAULTS, "safe_distances": list(SEED_DEFAULTS["safe_distances"])}
    with pytest.raises(InputError, match="unknown parameter"):
        check_seed_params({"radius": 1})
    with pytest.raises(InputError, match="collision_radius"):
        SeedParams(collision_radius=0)
    with pytest.raises(InputError, match="n_uavs"):
        SeedParams(n_uavs=1)
    with pytest.raises(InputError, match="safety parameters differ"):
        swarm_record(Swarm(generate_swarm(5, seed=0), SafetyParams(safe_distance=1.0)))
    assert SeedParams.from_mapping(p) == SeedParams()
    assert SeedParams(safe_distances=[0.5, 2]).safe_distances == (0.5, 2.0)


def test_distribution_by_hand():
    rng = np.random.default_rng(0)
    vals = rng.integers(3, 12, size=20)
    t = pd.DataFrame({"seed": range(20), "t8/batches_after/samples": vals,
                      "takeoff/icdab/delay_s": np.where(vals > 10, np.nan, vals * 2.0)})
    d = distribution(t, paper={"t8/batches_after/samples": 5})
    row = d.loc["t8/batches_after/samples"]
    assert row["median"] == np.median(vals) and row["seed0"] == vals[0]
    assert row["p5"] == np.percentile(vals, 5) and row["p95"] == np.percentile(vals, 95)
    assert row["paper_percentile"] == percentile_of(5, vals) and row["n_seeds"] == 20
    other = d.loc["takeoff/icdab/delay_s"]  # missing values are left out, no paper value
    assert other["n_seeds"] == int(np.sum(vals <= 10)) and math.isnan(other["paper"])
    with pytest.raises(InputError, match="seed"):
        distribution(t.drop(columns="seed"))


@pytest.mark.parametrize("argv, match", [
    (["--seeds", "5:2"], "empty, reversed or negative range"),
    (["--seeds", "-1:3"], "--seeds"),
    (["--seeds", "0:2", "--grid", "limit=0"], "limit must be an integer >= 1"),
])
def test_the_command_line_refuses_bad_seeds_and_limits(capsys, argv, match):
    from cli_runner import run_cli

    code, out, err = run_cli(capsys, "sweep", "icdab_seeds", *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and match in err
