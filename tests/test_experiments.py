"""The seed grid: shared splits, tidy tables, the linear baseline and the summaries."""
import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.paper import activation_table
from uavstudy.prediction.experiments import (RESULT_COLUMNS, format_summary, linear_baseline, ranking,
                                             run_grid, summary_table, train_axis)
from uavstudy.prediction.metrics import regression_metrics
from uavstudy.prediction.network import prediction_problem


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(40, seed=3)


@pytest.fixture(scope="module")
def grid(swarm):
    return run_grid(swarm, axes=["z"], activations=["tanh", "swish"], seeds=[0, 1], hidden=3, epochs=8,
                    dataset="small")


def test_a_seed_fixes_the_split_for_every_activation_and_axis(swarm):
    a = train_axis(swarm, "x", "tanh", seed=2, hidden=3, epochs=2)
    b = train_axis(swarm, "z", "maxout", seed=2, hidden=3, epochs=2)
    c = train_axis(swarm, "x", "tanh", seed=3, hidden=3, epochs=2)
    for u, v in zip(a.split, b.split):
        np.testing.assert_array_equal(u, v)
    assert not np.array_equal(a.split[2], c.split[2])


def test_train_axis_metrics_are_those_of_the_returned_network(swarm):
    run = train_axis(swarm, "y", "elliott", seed=0, hidden=3, epochs=5)
    x, t = prediction_problem(swarm, "y")
    te = run.split[2]
    assert run.metrics["test"] == regression_metrics(t[te], run.network.predict(x[te]))


def test_linear_baseline_is_exact_on_minjerk(swarm):
    # Every minjerk position is a linear function of the waypoints.
    for axis in "xyz":
        test = [r for r in linear_baseline(swarm, axis, seed=0) if r["split"] == "test"][0]
        assert test["mse"] < 1e-20


def test_linear_baseline_is_not_exact_on_nonlinear_targets(swarm):
    bent = swarm.with_positions(swarm.positions + 1e-3 * swarm.positions ** 2)
    test = [r for r in linear_baseline(bent, "x", seed=0) if r["split"] == "test"][0]
    assert test["mse"] > 1e-6


def test_grid_is_tidy(grid):
    assert list(grid.columns) == list(RESULT_COLUMNS)
    assert len(grid) == (2 + 1) * 2 * 3  # (activations + baseline) x seeds x splits
    assert grid["activation"].unique().tolist() == ["tanh", "swish", "linear"]
    assert set(grid["split"]) == {"train", "val", "test"}
    assert (grid["dataset"] == "small").all()
    assert grid.loc[grid["activation"] != "linear", "epochs"].le(8).all()


def test_grid_does_not_depend_on_workers(swarm, grid):
    two = run_grid(swarm, axes=["z"], activations=["tanh", "swish"], seeds=[0, 1], hidden=3, epochs=8,
                   dataset="small", workers=2)
    pd.testing.assert_frame_equal(grid.drop(columns="seconds"), two.drop(columns="seconds"))


def test_summary_medians_and_paper_columns(grid):
    s = summary_table(grid, "z")
    test = grid[(grid["split"] == "test") & (grid["activation"] == "tanh")]
    assert s.loc["tanh", "mse_median"] == test["mse"].median()
    assert s.loc["tanh", "smape_max"] == test["smape"].max()
    paper = activation_table("z")
    assert s.loc["swish", "paper_mse"] == paper.loc["swish", "paper_mse"]
    assert np.isnan(s.loc["linear", "paper_mse"])
    r = ranking(s)
    assert "linear" not in r.index and sorted(r["our_rank"]) == [1, 2]
    f = format_summary(s)
    assert f.loc["swish", "paper mse"] == f"{paper.loc['swish', 'paper_mse']:.2e}"
    assert f.loc["tanh", "mse"].count("e") == 3  # median [min, max], scientific


@pytest.mark.parametrize("kwargs", [{"axes": ["w"]}, {"activations": ["nope"]}, {"seeds": [-1]},
                                    {"hidden": 0}, {"epochs": 0}, {"ratios": (0.7, 0.0, 0.3)},
                                    {"seeds": []}])
def test_grid_refuses_bad_input(swarm, kwargs):
    with pytest.raises(InputError):
        run_grid(swarm, **{"axes": ["z"], "activations": ["tanh"], "seeds": [0], **kwargs})
