"""fitnet's processing, initnw's Nguyen-Widrow weights and dividerand's division."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.prediction.network import (MapMinMax, dividerand, fitnet, nguyen_widrow, prediction_problem,
                                         removeconstantrows)


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(60, seed=4)


def test_dividerand_sizes_follow_matlab_rounding():
    for n, sizes in ((500, (350, 75, 75)), (10, (6, 2, 2)), (7, (5, 1, 1)), (20, (14, 3, 3))):
        tr, va, te = dividerand(n, rng=1)
        assert (tr.size, va.size, te.size) == sizes
        allidx = np.concatenate([tr, va, te])
        np.testing.assert_array_equal(np.sort(allidx), np.arange(n))
        for part in (tr, va, te):
            assert np.all(np.diff(part) > 0)


def test_dividerand_is_seeded():
    a = dividerand(500, rng=3)
    b = dividerand(500, rng=3)
    c = dividerand(500, rng=4)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[2], c[2])


@pytest.mark.parametrize("n, ratios", [(2, (0.7, 0.15, 0.15)), (500, (0.7, 0.0, 0.3)),
                                       (500, (0.0, 0.5, 0.5)), (500, (1, -1, 1)), (500, (0, 0, 0))])
def test_dividerand_refuses_empty_sets(n, ratios):
    with pytest.raises(InputError):
        dividerand(n, ratios, rng=0)


def test_mapminmax_round_trip_and_range(rng):
    x = rng.uniform(-50, 300, size=(4, 30))
    m = MapMinMax.fit(x)
    y = m.apply(x)
    np.testing.assert_allclose(y.min(axis=1), -1)
    np.testing.assert_allclose(y.max(axis=1), 1)
    np.testing.assert_allclose(m.reverse(y), x, rtol=1e-13)


def test_removeconstantrows_drops_z_start_and_destination(swarm):
    x, t = prediction_problem(swarm, "z")
    np.testing.assert_array_equal(removeconstantrows(x.T), [1])  # only the altitude varies
    net = fitnet(x, t, rng=0)
    assert net.input_keep.tolist() == [1]
    assert 0 not in net.output_keep  # z(0) = 0 for every UAV
    pred = net.predict(x)
    np.testing.assert_array_equal(pred[:, 0], 0.0)


def test_parameter_counts():
    sw = generate_swarm(30, seed=0)
    x, t = prediction_problem(sw, "x")
    assert fitnet(x, t, rng=0).n_parameters == 15 * 4 + 201 * 16 == 3276
    assert fitnet(x, t, activation="maxout", rng=0).n_parameters == 15 * 2 * 4 + 201 * 16
    xa, _ = prediction_problem(sw, "x", inputs="all")
    assert xa.shape == (30, 9)
    assert fitnet(xa, t, rng=0).input_keep.size == 7  # start and destination z are constant


def test_parameters_round_trip(swarm, rng):
    x, t = prediction_problem(swarm, "y")
    net = fitnet(x, t, hidden=5, rng=0)
    theta = rng.normal(size=net.n_parameters)
    net2 = net.with_parameters(theta)
    np.testing.assert_array_equal(net2.parameters(), theta)
    with pytest.raises(InputError):
        net.with_parameters(theta[:-1])


def test_predict_matches_hand_computation(swarm):
    x, t = prediction_problem(swarm, "x")
    net = fitnet(x, t, hidden=4, activation="tanh", rng=2)
    xi = x[:, net.input_keep]
    xn = 2 * (xi - xi.min(0)) / (xi.max(0) - xi.min(0)) - 1
    a = np.tanh(xn @ net.W1.T + net.b1)
    yn = a @ net.W2.T + net.b2
    tk = t[:, net.output_keep]
    y = (yn + 1) / 2 * (tk.max(0) - tk.min(0)) + tk.min(0)
    np.testing.assert_allclose(net.predict(x)[:, net.output_keep], y, rtol=1e-12)


def test_scaling_fitted_on_the_training_split(swarm):
    x, t = prediction_problem(swarm, "x")
    tr, _, _ = dividerand(60, rng=0)
    net = fitnet(x, t, train_index=tr, rng=0)
    np.testing.assert_array_equal(net.input_scaling.xmin, x[tr].min(axis=0))
    net_all = fitnet(x, t, train_index=tr, rng=0, fit_scaling="all")
    np.testing.assert_array_equal(net_all.input_scaling.xmin, x.min(axis=0))


def test_nguyen_widrow_as_initnw(rng):
    s, r = 15, 3
    W, b = nguyen_widrow(s, np.array([[-1.0, 1.0]] * r), (-2.0, 2.0), rng)
    mag = 0.7 * s ** (1 / r)
    np.testing.assert_allclose(np.linalg.norm(W, axis=1), 2 * mag)  # x 2: tansig's active range
    np.testing.assert_allclose(b, 2 * mag * np.linspace(-1, 1, s) * np.sign(W[:, 0]))
    # An input range other than [-1, 1] gives the same net inputs for the mapped inputs.
    pr = np.array([[10.0, 50.0], [200.0, 300.0], [-5.0, 5.0]])
    W1, b1 = nguyen_widrow(s, pr, (-2.0, 2.0), np.random.default_rng(7))
    Wn, bn = nguyen_widrow(s, np.array([[-1.0, 1.0]] * r), (-2.0, 2.0), np.random.default_rng(7))
    xr = rng.uniform(pr[:, 0], pr[:, 1], size=(20, r))
    xn = 2 * (xr - pr[:, 0]) / (pr[:, 1] - pr[:, 0]) - 1
    np.testing.assert_allclose(xr @ W1.T + b1, xn @ Wn.T + bn, rtol=1e-12, atol=1e-12)


def test_infinite_active_range_falls_back_to_rands(rng):
    W, b = nguyen_widrow(200, np.array([[-1.0, 1.0]] * 3), (0.0, np.inf), rng)
    assert W.min() >= -1 and W.max() <= 1 and b.min() >= -1 and b.max() <= 1
    assert W.std() == pytest.approx(1 / np.sqrt(3), rel=0.1)  # uniform on [-1, 1]


def test_initialisation_is_seeded(swarm):
    x, t = prediction_problem(swarm, "x")
    a = fitnet(x, t, rng=5).parameters()
    np.testing.assert_array_equal(a, fitnet(x, t, rng=5).parameters())
    assert not np.array_equal(a, fitnet(x, t, rng=6).parameters())


@pytest.mark.parametrize("kwargs", [{"hidden": 0}, {"activation": "nope"}, {"fit_scaling": "test"}])
def test_fitnet_bad_arguments(swarm, kwargs):
    x, t = prediction_problem(swarm, "x")
    with pytest.raises(InputError):
        fitnet(x, t, **kwargs)


def test_fitnet_bad_data(swarm):
    x, t = prediction_problem(swarm, "x")
    bad = x.copy()
    bad[3, 1] = np.nan
    with pytest.raises(InputError, match="NaN"):
        fitnet(bad, t)
    with pytest.raises(InputError, match="same number of samples"):
        fitnet(x, t[:-1])
    with pytest.raises(InputError):
        fitnet(x[:, 0], t)
    net = fitnet(x, t, rng=0)
    with pytest.raises(InputError, match="shape"):
        net.predict(x[:, :2])


def test_rng_is_an_int_a_generator_or_none(swarm):
    x, t = prediction_problem(swarm, "x")
    by_int = fitnet(x, t, hidden=3, rng=4)
    by_gen = fitnet(x, t, hidden=3, rng=np.random.default_rng(4))
    np.testing.assert_array_equal(by_int.parameters(), by_gen.parameters())
    assert by_int.metadata["seed"] == 4 and "seed" not in by_gen.metadata
    assert fitnet(x, t, hidden=3, rng=None).n_parameters == by_int.n_parameters
    for a, b in zip(dividerand(60, rng=2), dividerand(60, rng=np.random.default_rng(2))):
        np.testing.assert_array_equal(a, b)
    for call in (lambda: fitnet(x, t, rng="seed"), lambda: dividerand(60, rng=-1)):
        with pytest.raises(InputError, match="rng must be"):
            call()


def test_prediction_problem_reads_a_file_and_refuses_a_bare_array(swarm, tmp_path):
    path = swarm.save(tmp_path / "s.csv")
    for a, b in zip(prediction_problem(path, "y"), prediction_problem(swarm, "y")):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(InputError, match="needs each UAV's waypoints.*TrajectorySet") as err:
        prediction_problem(swarm.positions, "y")
    assert "\n" not in str(err.value)
