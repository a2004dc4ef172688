"""Chapter 3's ablations: the parts and the continuous variant against their formulas and finite
differences, the shape measures against hand-computed values, the experiments seeded and
consistent with chapter 2's trainer, and every bad input refused in one line."""
import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.data.flight import simulate_flight
from uavstudy.prediction.ablations import (ABLATION_COLUMNS, ABLATION_PARTS, CODED_VARIANTS,
                                           ContinuousAdaptoSwelliGauss, ElliottGauss, ablation_activation,
                                           ablation_summary, batch_dependence, branch_jump,
                                           hidden_net_inputs, hyperparameter_sweeps, noise_free_flight,
                                           noise_table, run_ablation, shape_properties, train_activation)
from uavstudy.prediction.activations import AdaptoSwelliGauss, get_activation
from uavstudy.prediction.experiments import linear_baseline, train_axis
from uavstudy.prediction.metrics import regression_metrics
from uavstudy.prediction.network import prediction_problem


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(40, seed=3)


def _swish(x, beta=0.5):
    return x / (1.0 + np.exp(-beta * x))


def _eg(x, scale=0.5, shift=0.25):
    return x / (1.0 + np.abs(x)) * scale * np.exp(-((x - shift) ** 2) / 2.0)


SETTINGS = [dict(), dict(alpha=0.0), dict(alpha=-0.7, beta=1.3), dict(alpha=0.9, scale=2.0, shift=-0.4),
            dict(alpha=1e-3, scale=0.2, shift=1.0)]


# --- the parts --------------------------------------------------------------------------------
def test_elliott_gauss_is_the_upper_branch_everywhere(rng):
    x = rng.uniform(-6, 6, 400)
    np.testing.assert_allclose(ElliottGauss()(x), _eg(x), rtol=1e-14, atol=1e-300)
    np.testing.assert_allclose(ElliottGauss(scale=2.0, shift=-1.0)(x), _eg(x, 2.0, -1.0), rtol=1e-14,
                               atol=1e-300)
    above = x[x > 0.14]
    np.testing.assert_array_equal(ElliottGauss()(above), AdaptoSwelliGauss()(above))


@pytest.mark.parametrize("join", ["offset", "scale"])
@pytest.mark.parametrize("kw", SETTINGS)
def test_continuous_variant_is_continuous_at_alpha(join, kw):
    f = ContinuousAdaptoSwelliGauss(join=join, **kw)
    a = f.alpha
    left, right = float(f(a)), float(f(np.nextafter(a, np.inf)))
    assert abs(right - left) < 1e-12
    # a small step to the right moves it by about the right-hand slope, not by a jump
    h = 1e-7
    assert abs(float(f(a + h)) - left) < 10 * h


@pytest.mark.parametrize("join", ["offset", "scale"])
def test_continuous_variant_keeps_swish_below_and_moves_the_upper_branch(join, rng):
    f = ContinuousAdaptoSwelliGauss(join=join)
    x = rng.uniform(-6, 6, 400)
    below, above = x[x <= 0.14], x[x > 0.14]
    np.testing.assert_allclose(f(below), _swish(below), rtol=1e-14)
    gap = _swish(0.14) - _eg(0.14)
    expected = _eg(above) + gap if join == "offset" else _eg(above) * _swish(0.14) / _eg(0.14)
    np.testing.assert_allclose(f(above), expected, rtol=1e-13)
    assert gap > 0.01  # the paper's branches really are apart


def test_scale_join_at_alpha_zero_matches_the_slope_limit():
    # Both branches vanish at 0; the factor is the ratio of their slopes there, so the right-hand
    # slope equals swish'(0) = 0.5.
    f = ContinuousAdaptoSwelliGauss(alpha=0.0, join="scale", shift=0.6)
    h = 1e-7
    assert float(f(h)) / h == pytest.approx(0.5, rel=1e-5)


@pytest.mark.parametrize("make", [lambda: ElliottGauss(), lambda: ElliottGauss(scale=1.7, shift=-0.3),
                                  lambda: ContinuousAdaptoSwelliGauss(),
                                  lambda: ContinuousAdaptoSwelliGauss(join="scale", alpha=-0.4, beta=1.2)])
def test_derivatives_match_central_differences(make, rng):
    f = make()
    x = rng.uniform(-5, 5, 600)
    x = x[np.abs(x - getattr(f, "alpha", 99.0)) > 1e-3]
    h = 1e-6
    fd = (f(x + h) - f(x - h)) / (2 * h)
    np.testing.assert_allclose(f.derivative(x), fd, rtol=1e-6, atol=1e-8)
    a, dadn = f.forward(x.reshape(6, -1))
    np.testing.assert_array_equal(a, f(x).reshape(6, -1))
    np.testing.assert_array_equal(dadn, f.derivative(x).reshape(6, -1))


def test_factory_knows_the_parts_and_the_package_names():
    assert [ablation_activation(n).name for n in ABLATION_PARTS] == list(ABLATION_PARTS)
    assert ablation_activation("tanh") == get_activation("tanh")
    f = ContinuousAdaptoSwelliGauss(alpha=0.3)
    assert ablation_activation(f) is f
    assert ablation_activation("elliott_gauss", scale=2.0).scale == 2.0
    assert [get_activation(n).name for n in CODED_VARIANTS] == ["adaptoswelligauss"] * 5


@pytest.mark.parametrize("call, match", [
    (lambda: ablation_activation("gauss"), "unknown activation"),
    (lambda: ablation_activation("elliott_gauss", alpha=1.0), "hyperparameter"),
    (lambda: ablation_activation(ElliottGauss(), scale=1.0), "hyperparameters apply"),
    (lambda: ContinuousAdaptoSwelliGauss(join="mean"), "unknown adaptoswelligauss_continuous join"),
    (lambda: ContinuousAdaptoSwelliGauss(join="scale", scale=0.0), r"scale .* must be"),
    (lambda: ElliottGauss(shift=float("nan")), "shift must be a finite number"),
])
def test_bad_activation_input_is_refused_in_one_line(call, match):
    with pytest.raises(InputError, match=match) as err:
        call()
    assert "\n" not in str(err.value)


# --- the shape measures -------------------------------------------------------------------------
def test_branch_jump_of_the_paper_function_by_hand():
    j = branch_jump("adaptoswelligauss", 0.14)
    assert j["left"] == pytest.approx(_swish(0.14), rel=1e-14)
    assert j["right"] == pytest.approx(_eg(0.14), rel=1e-12)
    assert j["jump"] == pytest.approx(_eg(0.14) - _swish(0.14), rel=1e-10)
    s = 1 / (1 + np.exp(-0.07))
    assert j["left_slope"] == pytest.approx(s + 0.07 * s * (1 - s), rel=1e-12)
    h = 1e-7
    assert j["right_slope"] == pytest.approx((_eg(0.14 + 2 * h) - _eg(0.14 + h)) / h, rel=1e-5)
    smooth = branch_jump("tanh", 0.14)
    assert abs(smooth["jump"]) < 1e-15 and abs(smooth["slope_jump"]) < 1e-14


def test_shape_properties_against_known_extremes():
    from scipy.optimize import minimize_scalar

    sw = shape_properties("swish")
    ref = minimize_scalar(lambda v: _swish(v), bounds=(-6, 0), method="bounded", options={"xatol": 1e-10})
    assert sw["min"] == pytest.approx(ref.fun, abs=1e-8)
    assert not sw["monotonic"] and sw["far_plus"][0] == pytest.approx(1e3)
    assert shape_properties("tanh")["monotonic"] and shape_properties("elliott")["monotonic"]
    asg = shape_properties("adaptoswelligauss")
    top = minimize_scalar(lambda v: -_eg(v), bounds=(0.14, 4), method="bounded", options={"xatol": 1e-10})
    assert asg["max"] == pytest.approx(-top.fun, abs=1e-8)
    assert asg["far_plus"] == [0.0, 0.0] and not asg["monotonic"]
    with pytest.raises(InputError, match="grid needs >= 2 points"):
        shape_properties("tanh", x=[0.0])
    with pytest.raises(InputError, match="elementwise"):
        shape_properties("maxout")


def test_batch_dependence_tells_the_coded_variants_apart(rng):
    n = rng.normal(0.3, 1.0, size=(15, 80))
    n[:, :20] += 2.0  # the first quarter alone has a different median
    formula = batch_dependence("adaptoswelligauss", n, rng=0)
    assert formula["shuffled"] == 0.0 and formula["subset"] == 0.0
    index = batch_dependence("adaptoswelligauss_index", n, rng=0)
    assert index["shuffled"] > 1e-3 and index["changed_shuffled"] > 0
    median = batch_dependence("adaptoswelligauss_median", n, rng=0)
    assert median["shuffled"] == 0.0 and median["subset"] > 1e-3
    with pytest.raises(InputError, match=">= 4 columns"):
        batch_dependence("tanh", n[:, :3])


# --- training --------------------------------------------------------------------------------------
def test_train_activation_repeats_train_axis_exactly(swarm):
    a = train_axis(swarm, "y", "elliott", seed=4, hidden=3, epochs=6)
    b = train_activation(swarm, "y", get_activation("elliott"), seed=4, hidden=3, epochs=6)
    for u, v in zip(a.split, b.split):
        np.testing.assert_array_equal(u, v)
    np.testing.assert_array_equal(a.network.parameters(), b.network.parameters())
    for split in ("train", "val", "test"):
        assert a.metrics[split] == pytest.approx(b.metrics[split], rel=1e-12)
    assert b.metrics["test_clean"] == b.metrics["test"]


def test_noise_is_seeded_and_measured_against_clean_targets(swarm):
    kw = dict(seed=1, hidden=3, epochs=5, noise=0.3)
    a = train_activation(swarm, "x", "elliott_gauss", **kw)
    b = train_activation(swarm, "x", "elliott_gauss", **kw)
    np.testing.assert_array_equal(a.network.parameters(), b.network.parameters())
    assert a.metrics == b.metrics
    c = train_activation(swarm, "x", "elliott_gauss", **{**kw, "seed": 2})
    assert c.metrics["train"]["mse"] != a.metrics["train"]["mse"]
    x, t = prediction_problem(swarm, "x")
    te = a.split[2]
    assert a.metrics["test_clean"] == regression_metrics(t[te], a.network.predict(x)[te])
    assert a.metrics["test_clean"]["mse"] != a.metrics["test"]["mse"]


def test_noise_has_the_requested_size(swarm):
    # On minjerk data the linear map is exact, so its training residual is the noise minus its
    # projection on the 4 regressors: E[MSE] = sigma^2 (n - 4) / n. Against the clean targets
    # it only carries the small estimation error.
    big = generate_swarm(300, seed=5)
    sigma = 0.5
    df = run_ablation(big, ["swish"], seeds=[0], noise_levels=[sigma], hidden=2, epochs=1)
    lin = df[df.activation == "linear"].set_index("split")
    n = lin.loc["train", "n"] // 201
    assert lin.loc["train", "mse"] == pytest.approx(sigma ** 2 * (n - 4) / n, rel=0.03)
    assert lin.loc["test", "mse"] == pytest.approx(sigma ** 2, rel=0.1)
    assert lin.loc["test_clean", "mse"] < 0.05 * sigma ** 2


def test_noise_free_linear_rows_are_chapter_two_baseline(swarm):
    df = run_ablation(swarm, ["swish"], axes=["z"], seeds=[2], hidden=2, epochs=1)
    ours = df[df.activation == "linear"].set_index("split")
    theirs = pd.DataFrame(linear_baseline(swarm, "z", seed=2)).set_index("split")
    for split in ("train", "val", "test"):
        assert ours.loc[split, "mse"] == pytest.approx(theirs.loc[split, "mse"], rel=1e-9, abs=1e-30)
    assert ours.loc["test_clean", "mse"] == ours.loc["test", "mse"]


def test_the_index_variant_predicts_all_samples_at_once(swarm):
    run = train_activation(swarm, "x", "adaptoswelligauss_index", seed=0, hidden=3, epochs=4)
    x, t = prediction_problem(swarm, "x")
    te = run.split[2]
    assert run.metrics["test"] == regression_metrics(t[te], run.network.predict(x)[te])
    assert hidden_net_inputs(run.network, x).shape == (3, swarm.n_uavs)


def test_grid_is_tidy_reproducible_and_independent_of_workers(swarm):
    kw = dict(activations={"cont": "adaptoswelligauss_continuous", "eg": ElliottGauss()}, axes=["x", "z"],
              seeds=[0, 1], noise_levels=[0.0, 0.05], hidden=3, epochs=4, dataset="small")
    a = run_ablation(swarm, **kw)
    b = run_ablation(swarm, workers=2, **kw)
    assert list(a.columns) == list(ABLATION_COLUMNS)
    assert len(a) == 2 * 2 * 2 * 4 * 3  # axes x noise x seeds x splits x (two activations + linear)
    assert set(a.activation) == {"cont", "eg", "linear"} and set(a.dataset) == {"small"}
    cols = [c for c in a.columns if c != "seconds"]
    pd.testing.assert_frame_equal(a[cols], b[cols])


def test_noise_free_flight_has_no_randomness_left():
    flight = generate_swarm(3, seed=7, generator="flight")
    calm = noise_free_flight(flight)
    np.testing.assert_array_equal(calm.waypoints, flight.waypoints)
    # with gusts and sensor noise off, no random number is used: another rng gives the same paths
    again = simulate_flight(calm.waypoints, calm.time_points, calm.times, np.random.default_rng(999),
                            wind_gust=0.0, sensor_noise=0.0)
    np.testing.assert_array_equal(calm.positions, again)
    assert 1e-3 < np.abs(calm.positions - flight.positions).max() < 5.0
    with pytest.raises(InputError, match="flight generator"):
        noise_free_flight(generate_swarm(3, seed=7))


def test_reference_must_share_the_waypoints(swarm):
    other = generate_swarm(40, seed=4)
    with pytest.raises(InputError, match="same UAVs, waypoints"):
        run_ablation(swarm, ["tanh"], seeds=[0], reference=other, epochs=1)


# --- sweeps and summaries ---------------------------------------------------------------------------
def test_sweep_at_the_paper_values_is_the_paper_function(swarm):
    sw = hyperparameter_sweeps(swarm, {"alpha": [0.14, 0.5], "scale": [1.0]}, axis="z", seeds=[0], hidden=3,
                               epochs=5)
    assert sorted(set(sw.activation)) == ["alpha=0.14", "alpha=0.5", "scale=1"]
    assert set(zip(sw.parameter, sw.value)) == {("alpha", 0.14), ("alpha", 0.5), ("scale", 1.0)}
    ref = run_ablation(swarm, ["adaptoswelligauss"], axes=["z"], seeds=[0], hidden=3, epochs=5, baseline=False)
    got = sw[sw.activation == "alpha=0.14"].set_index("split")["mse"]
    np.testing.assert_array_equal(got.to_numpy(), ref.set_index("split")["mse"].to_numpy())
    other = sw[sw.activation == "alpha=0.5"].set_index("split")["mse"]
    assert not np.array_equal(got.to_numpy(), other.to_numpy())


def test_summary_is_median_min_max_over_seeds(swarm):
    df = run_ablation(swarm, ["swish", "tanh"], seeds=[0, 1, 2], noise_levels=[0.0, 0.1], hidden=3, epochs=3)
    s = ablation_summary(df, by=("noise", "activation"), split="test_clean")
    sub = df[(df.split == "test_clean") & (df.activation == "tanh") & (df.noise == 0.1)]
    assert s.loc[(0.1, "tanh"), "mse_median"] == np.median(sub.mse)
    assert s.loc[(0.1, "tanh"), "mse_max"] == sub.mse.max() and s.loc[(0.1, "tanh"), "seeds"] == 3
    table = noise_table(df)
    assert list(table.columns) == ["swish", "tanh", "linear"] and list(table.index) == [0.0, 0.1]
    assert table.loc[0.1, "tanh"] == np.median(sub.mse)


@pytest.mark.parametrize("call, match", [
    (lambda s: run_ablation(s, ["tanh"], seeds=[]), "at least one axis"),
    (lambda s: run_ablation(s, ["tanh"], noise_levels=[-0.1]), "noise level must be"),
    (lambda s: run_ablation(s, ["tanh"], axes=["w"]), "unknown axis"),
    (lambda s: run_ablation(s, ["tanh"], workers=0), "workers must be"),
    (lambda s: run_ablation(s, {"a": "tanh", "linear": "swish"}), "labels must be"),
    (lambda s: run_ablation(s, ["tanh", get_activation("tanh")]), "appears twice"),
    (lambda s: run_ablation(s, []), "at least one activation"),
    (lambda s: run_ablation(s, ["tanh"], ratios=(1, 0, 0)), "empty"),
    (lambda s: train_activation(s, "x", "tanh", noise=float("inf")), "noise must be"),
    (lambda s: hyperparameter_sweeps(s, {"gamma": [1.0]}), "unknown hyperparameter"),
    (lambda s: hyperparameter_sweeps(s, {"alpha": []}), "has no values"),
    (lambda s: hyperparameter_sweeps(s, {}), "at least one hyperparameter"),
    (lambda s: ablation_summary(pd.DataFrame(columns=list(ABLATION_COLUMNS)), split="all"), "unknown split"),
    (lambda s: ablation_summary(pd.DataFrame(columns=list(ABLATION_COLUMNS)), by=["colour"]), "grouping"),
])
def test_bad_experiment_input_is_refused_in_one_line(swarm, call, match):
    with pytest.raises(InputError, match=match) as err:
        call(swarm)
    assert "\n" not in str(err.value)
