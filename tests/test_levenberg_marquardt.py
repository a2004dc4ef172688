"""trainlm: the fast step equals the dense one, and the training follows MATLAB's rules."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.prediction import (STOP_REASONS, activation_names, dense_lm_step, dividerand, fitnet,
                                 jacobian, lm_step, prediction_problem, train_lm)
from uavstudy.prediction.metrics import regression_metrics

ALL = activation_names()


def _small_problem(name, seed, n_samples=40, n_inputs=3, n_outputs=6, hidden=4):
    """A small random network with generic weights (no ties, few samples on a kink)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-3, 3, size=(n_samples, n_inputs))
    t = rng.normal(size=(n_samples, n_outputs)) * rng.uniform(1, 3, n_outputs)
    net = fitnet(x, t, hidden=hidden, activation=name, rng=seed)
    net = net.with_parameters(net.parameters() + rng.normal(scale=0.3, size=net.n_parameters))
    return net, x, t


def _fd_jacobian(net, x, h=1e-6):
    """Central differences of the network's own predict(), in metres."""
    theta = net.parameters()
    cols = []
    for p in range(theta.size):
        d = np.zeros_like(theta)
        d[p] = h
        yp = net.with_parameters(theta + d).predict(x)[:, net.output_keep]
        ym = net.with_parameters(theta - d).predict(x)[:, net.output_keep]
        cols.append(((yp - ym) / (2 * h)).T.ravel())  # rows (output, sample)
    return np.array(cols).T


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("units", ["original", "normalised"])
def test_fast_step_equals_dense_step(name, units):
    # The acceptance test of the fast method: 1e-10 relative to the dense solve, every activation.
    # The problems are conditioned well enough (cond < 1e6) for a dense solve to be that exact.
    for seed in range(3):
        net, x, t = _small_problem(name, seed)
        J = jacobian(net, x, units)
        for mu in (0.1, 1.0, 10.0):
            assert np.linalg.cond(J.T @ J + mu * np.eye(J.shape[1])) < 1e6
            fast = lm_step(net, x, t, mu, units)
            dense = dense_lm_step(net, x, t, mu, units, J=J)
            assert np.linalg.norm(fast - dense) <= 1e-10 * np.linalg.norm(dense)


def test_fast_step_at_the_paper_size():
    # 3 -> 15 -> 201 (3,276 parameters) on the study's data: agreement to the conditioning
    # of J'J + mu I, bounded by (|J|_F^2 + mu) / mu, and a backward-stable residual.
    sw = generate_swarm(10, seed=2)
    x, t = prediction_problem(sw, "x")
    net = fitnet(x, t, activation="tanh", rng=1)
    assert net.n_parameters == 3276
    J = jacobian(net, x)
    mu = 1.0
    A = J.T @ J
    A[np.diag_indices_from(A)] += mu
    fast = lm_step(net, x, t, mu)
    dense = dense_lm_step(net, x, t, mu, J=J)
    cond_bound = (np.sum(J * J) + mu) / mu
    assert np.linalg.norm(fast - dense) <= 10 * cond_bound * np.finfo(float).eps * np.linalg.norm(dense)
    e = (t[:, net.output_keep] - net.predict(x)[:, net.output_keep]).T.ravel()
    r = A @ fast - J.T @ e
    assert np.linalg.norm(r) <= 1e-12 * np.sum(J * J) * np.linalg.norm(fast)


@pytest.mark.parametrize("name", ["sigmoid", "tanh", "relu", "swish", "maxout", "elliott",
                                  "adaptoswelligauss", "adaptoswelligauss_as_coded"])
def test_explicit_jacobian_matches_finite_differences(name):
    net, x, t = _small_problem(name, seed=11, n_samples=12, n_outputs=4, hidden=3)
    J = jacobian(net, x)
    Jfd = _fd_jacobian(net, x)
    assert J.shape == (4 * 12, net.n_parameters)
    np.testing.assert_allclose(J, Jfd, rtol=1e-5, atol=1e-6 * np.abs(J).max())
    # The dense step with the finite-difference Jacobian agrees with the fast step too.
    fast = lm_step(net, x, t, 1.0)
    np.testing.assert_allclose(dense_lm_step(net, x, t, 1.0, J=Jfd), fast, rtol=1e-4,
                               atol=1e-6 * np.abs(fast).max())


def test_normalised_units_scale_the_jacobian_rows():
    net, x, t = _small_problem("tanh", seed=3)
    Jm = jacobian(net, x, "original")
    Jn = jacobian(net, x, "normalised")
    s = np.repeat(1 / net.output_scaling.gain, x.shape[0])  # rows (output, sample)
    np.testing.assert_allclose(Jm, Jn * s[:, None], rtol=1e-12)


# --- training ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def z_problem():
    sw = generate_swarm(80, seed=1)
    x, t = prediction_problem(sw, "z")
    split = dividerand(80, rng=0)
    return x, t, split


def _train(z_problem, name="tanh", hidden=4, **kw):
    x, t, split = z_problem
    net = fitnet(x, t, hidden=hidden, activation=name, train_index=split[0], rng=0)
    return net, *train_lm(net, x, t, split, **kw)


def test_record_follows_trainlm(z_problem):
    x, t, split = z_problem
    net0, best, rec = _train(z_problem, epochs=40)
    n = rec.epoch.size
    assert rec.epoch.tolist() == list(range(n)) and n - 1 == rec.epochs
    assert np.all(np.diff(rec.perf) <= 0)  # a step is taken only if the training MSE falls
    # mu: divided by mu_dec after an accepted step, multiplied by mu_inc per rejection
    ratios = np.log10(rec.mu[1:] / rec.mu[:-1])
    np.testing.assert_allclose(ratios, np.round(ratios), atol=1e-9)
    assert np.all(ratios >= -1 - 1e-9) and rec.mu[0] == 1e-3
    # the best epoch is the first with the lowest validation MSE, and its weights are returned
    assert rec.best_epoch == int(np.argmin(rec.vperf))
    assert regression_metrics(t[split[1]], best.predict(x[split[1]]))["mse"] == pytest.approx(
        rec.vperf[rec.best_epoch], rel=1e-9)
    assert regression_metrics(t[split[2]], best.predict(x[split[2]]))["mse"] == pytest.approx(
        rec.tperf[rec.best_epoch], rel=1e-9)
    # the training MSE at epoch 0 is that of the initial network, in metres
    assert regression_metrics(t[split[0]], net0.predict(x[split[0]]))["mse"] == pytest.approx(
        rec.perf[0], rel=1e-12)


def test_validation_failures_follow_the_rule(z_problem):
    _, _, rec = _train(z_problem, epochs=200, max_fail=3)
    best, fails = rec.vperf[0], 0
    for k in range(1, rec.epoch.size):
        v = rec.vperf[k]
        if v < best:
            best, fails = v, 0
        elif v > best:
            fails += 1
        assert rec.val_fail[k] == fails
    if rec.stop_reason == "Validation stop.":
        assert rec.val_fail[-1] == 3


def test_gradient_is_that_of_the_training_mse(z_problem):
    x, t, split = z_problem
    net, _, rec = _train(z_problem, epochs=1)
    tr = split[0]
    J = jacobian(net, x[tr])
    e = (t[tr][:, net.output_keep] - net.predict(x[tr])[:, net.output_keep]).T.ravel()
    n_el = tr.size * t.shape[1]
    assert rec.gradient[0] == pytest.approx(2 * np.linalg.norm(J.T @ e) / n_el, rel=1e-10)


@pytest.mark.parametrize("kw, reason, epochs", [
    ({"epochs": 3}, "Maximum epoch reached.", 3),
    ({"min_grad": 1e12}, "Minimum gradient reached.", 0),
    ({"mu": 1e-3, "mu_max": 1e-3}, "Maximum MU reached.", 0),
    ({"goal": 1e12}, "Performance goal met.", 0),
])
def test_stop_reasons(z_problem, kw, reason, epochs):
    _, _, rec = _train(z_problem, **kw)
    assert rec.stop_reason == reason and rec.stop_reason in STOP_REASONS
    assert rec.epochs == epochs


def test_validation_stop_is_reached_on_noisy_targets():
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, size=(60, 2))
    t = np.sin(3 * x[:, :1]) + rng.normal(scale=0.5, size=(60, 5))
    split = dividerand(60, rng=1)
    net = fitnet(x, t, hidden=12, train_index=split[0], rng=0)
    _, rec = train_lm(net, x, t, split, max_fail=6)
    assert rec.stop_reason == "Validation stop."
    assert rec.val_fail[-1] == 6 and rec.best_epoch == rec.epochs - 6


def test_training_is_reproducible(z_problem):
    _, b1, r1 = _train(z_problem, epochs=30)
    _, b2, r2 = _train(z_problem, epochs=30)
    np.testing.assert_array_equal(b1.parameters(), b2.parameters())
    np.testing.assert_array_equal(r1.perf, r2.perf)


@pytest.mark.parametrize("name", ["maxout", "adaptoswelligauss_as_coded", "relu"])
def test_other_activations_train(z_problem, name):
    _, _, rec = _train(z_problem, name=name, epochs=15)
    assert np.all(np.diff(rec.perf) <= 0) and rec.perf[-1] < rec.perf[0]


def test_training_fits_minjerk_z_closely(z_problem):
    # z is an exact linear function of the altitude: a tanh net fits it far below a metre.
    x, t, split = z_problem
    _, best, rec = _train(z_problem, hidden=5, epochs=300)
    assert regression_metrics(t[split[2]], best.predict(x[split[2]]))["rmse"] < 1e-2


@pytest.mark.parametrize("kw", [{"epochs": 0}, {"max_fail": 0}, {"mu": 0}, {"mu_dec": 1.0},
                                {"mu_inc": 1.0}, {"error_units": "feet"}, {"min_grad": -1}])
def test_bad_parameters(z_problem, kw):
    with pytest.raises(InputError):
        _train(z_problem, **kw)


def test_bad_split(z_problem):
    x, t, split = z_problem
    net = fitnet(x, t, hidden=3, rng=0)
    with pytest.raises(InputError, match="validation set is empty"):
        train_lm(net, x, t, (split[0], np.array([], dtype=int), split[2]))
    with pytest.raises(InputError, match="indices"):
        train_lm(net, x, t, (split[0], split[1], np.array([80])))
    with pytest.raises(InputError):
        train_lm(net, x, t, split[:2])


def test_an_empty_test_set_changes_nothing_but_the_test_record(z_problem):
    # FitnetRegressor trains without a test set: the weights and the other records are those
    # of the same training with one.
    x, t, split = z_problem
    net = fitnet(x, t, hidden=3, train_index=split[0], rng=0)
    with_test, rec = train_lm(net, x, t, split, epochs=25)
    without, rec0 = train_lm(net, x, t, (split[0], split[1], np.array([], dtype=int)), epochs=25)
    np.testing.assert_array_equal(without.parameters(), with_test.parameters())
    np.testing.assert_array_equal(rec0.perf, rec.perf)
    np.testing.assert_array_equal(rec0.vperf, rec.vperf)
    assert np.isnan(rec0.tperf).all() and np.isfinite(rec.tperf).all()


def test_trainlm_parameters_are_checked_by_name():
    from uavstudy.prediction.levenberg_marquardt import TRAINLM_DEFAULTS, trainlm_parameters

    assert trainlm_parameters() == TRAINLM_DEFAULTS
    with pytest.raises(InputError, match="unknown trainlm parameter.*valid: epochs"):
        trainlm_parameters(momentum=0.9)


def test_the_trained_network_records_how_training_ended(z_problem):
    _, best, rec = _train(z_problem, epochs=12)
    assert best.metadata["epochs"] == rec.epochs and best.metadata["best_epoch"] == rec.best_epoch
    assert best.metadata["stop_reason"] == rec.stop_reason and best.metadata["seed"] == 0
