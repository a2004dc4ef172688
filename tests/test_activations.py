"""Activations: values from their definitions, derivatives against finite differences."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.prediction.activations import (ACTIVATIONS, ADAPTOSWELLIGAUSS_VARIANTS, AdaptoSwelliGauss,
                                             Maxout, activation_names, get_activation)

ELEMENTWISE = [n for n in activation_names() if n != "maxout" and get_activation(n).elementwise]
WHOLE_MATRIX = [n for n in activation_names() if not get_activation(n).elementwise]


def _away_from_kinks(x, name, act):
    """Points where a central difference of step 1e-6 does not straddle a kink or the jump."""
    keep = np.ones_like(x, dtype=bool)
    if name in ("relu", "leaky_relu"):
        keep &= np.abs(x) > 1e-3
    if name.startswith("adaptoswelligauss"):
        keep &= np.abs(x - act.alpha) > 1e-3
    return x[keep]


def test_registry_lists_the_paper_eight_in_order():
    assert ACTIVATIONS == ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
                           "adaptoswelligauss")
    assert set(activation_names()) == set(ACTIVATIONS) | set(ADAPTOSWELLIGAUSS_VARIANTS)


@pytest.mark.parametrize("name", ["sig", "Tanh", "", "gelu"])
def test_unknown_activation_is_refused(name):
    with pytest.raises(InputError, match="unknown activation"):
        get_activation(name)


def test_unknown_hyperparameter_is_refused():
    with pytest.raises(InputError, match="hyperparameter"):
        get_activation("tanh", beta=1.0)
    with pytest.raises(InputError):
        get_activation("maxout", k=1)
    with pytest.raises(InputError):
        get_activation("adaptoswelligauss", threshold="mean")


def test_paper_defaults():
    assert get_activation("leaky_relu").a == 0.01
    assert get_activation("swish").beta == 0.5
    assert get_activation("maxout").k == 2
    f = get_activation("adaptoswelligauss")
    assert (f.alpha, f.beta, f.scale, f.shift) == (0.14, 0.5, 0.5, 0.25)


def test_values_follow_the_definitions(rng):
    x = rng.uniform(-6, 6, 500)
    sig = 1 / (1 + np.exp(-x))
    np.testing.assert_allclose(get_activation("sigmoid")(x), sig, rtol=1e-15)
    np.testing.assert_allclose(get_activation("tanh")(x), (np.exp(x) - np.exp(-x)) / (np.exp(x) + np.exp(-x)),
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_array_equal(get_activation("relu")(x), np.maximum(0, x))
    np.testing.assert_allclose(get_activation("leaky_relu")(x), np.maximum(0.01 * x, x), rtol=1e-15)
    np.testing.assert_allclose(get_activation("swish")(x), x / (1 + np.exp(-0.5 * x)), rtol=1e-14)
    np.testing.assert_allclose(get_activation("elliott")(x), x / (1 + np.abs(x)), rtol=1e-15)
    swish = x / (1 + np.exp(-0.5 * x))
    ssg = x / (1 + np.abs(x)) * 0.5 * np.exp(-(x - 0.25) ** 2 / 2)
    np.testing.assert_allclose(get_activation("adaptoswelligauss")(x), np.where(x <= 0.14, swish, ssg),
                               rtol=1e-14, atol=1e-300)


def test_sigmoid_does_not_overflow():
    with np.errstate(over="raise"):
        y = get_activation("sigmoid")(np.array([-800.0, 800.0]))
    np.testing.assert_array_equal(y, [0.0, 1.0])


@pytest.mark.parametrize("name", ELEMENTWISE)
def test_derivative_matches_central_differences(name, rng):
    act = get_activation(name)
    x = _away_from_kinks(rng.uniform(-5, 5, 2000), name, act)
    h = 1e-6
    fd = (act(x + h) - act(x - h)) / (2 * h)
    np.testing.assert_allclose(act.derivative(x), fd, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("name", ELEMENTWISE)
def test_forward_returns_value_and_derivative(name, rng):
    act = get_activation(name)
    n = rng.normal(size=(6, 9))
    a, dadn = act.forward(n)
    np.testing.assert_array_equal(a, act(n))
    np.testing.assert_array_equal(dadn, act.derivative(n))
    assert act.forward(n, derivative=False)[1] is None


def test_maxout_is_a_layer_of_k_pieces(rng):
    for k in (2, 3):
        act = Maxout(k=k)
        n = rng.normal(size=(4 * k, 11))  # 4 units
        a, dadn = act.forward(n)
        np.testing.assert_array_equal(a, n.reshape(4, k, 11).max(axis=1))
        # one-hot derivative on the winning piece
        np.testing.assert_array_equal(dadn.reshape(4, k, 11).sum(axis=1), 1.0)
        h = 1e-7
        for r in range(4 * k):
            e = np.zeros_like(n)
            e[r] = h
            fd = (act.forward(n + e)[0] - act.forward(n - e)[0]) / (2 * h)
            np.testing.assert_allclose(fd[r // k], dadn[r], atol=1e-6)
    with pytest.raises(InputError):
        Maxout(k=2).forward(np.zeros((3, 2)))


def test_adaptoswelligauss_jumps_at_alpha_and_tends_to_zero():
    # The paper calls it smooth and unbounded above; neither holds.
    f = get_activation("adaptoswelligauss")
    left, right = f(0.14), f(0.14 + 1e-12)
    assert left == pytest.approx(0.14 / (1 + np.exp(-0.07)), rel=1e-12)
    assert right == pytest.approx(0.14 / 1.14 * 0.5 * np.exp(-(0.14 - 0.25) ** 2 / 2), rel=1e-9)
    assert abs(left - right) > 0.01
    assert np.all(np.abs(f(np.array([5.0, 10.0, 50.0]))) < np.array([0.02, 1e-10, 1e-100]))


def _matlab_as_coded(inp, beta=0.14):
    """A literal transcription of the authors' AdaptoSwelliGauss.m loop (1-based, column-major)."""
    out = np.zeros_like(inp)
    threshold = np.median(np.median(inp, axis=0))
    flat_in = inp.ravel(order="F")
    flat_out = out.ravel(order="F").copy()
    for i0, x in enumerate(flat_in):
        i = i0 + 1
        if x <= threshold:
            flat_out[i0] = x * (1 / (1 + np.exp(-i * beta)))
        else:
            flat_out[i0] = x / (1 + abs(x)) * 0.5 * np.exp(-(i - 0.25) ** 2 / 2)
    return flat_out.reshape(inp.shape, order="F")


def test_as_coded_variant_matches_the_authors_loop(rng):
    n = rng.normal(size=(15, 40))
    np.testing.assert_allclose(get_activation("adaptoswelligauss_as_coded")(n), _matlab_as_coded(n),
                               rtol=1e-14, atol=0)


def test_median_switch_is_median_of_sample_medians(rng):
    n = rng.normal(size=(6, 9))
    f = get_activation("adaptoswelligauss_median")
    thr = np.median(np.median(n, axis=0))
    ref = AdaptoSwelliGauss(alpha=thr)(n)  # the paper's form with alpha set to that median
    np.testing.assert_allclose(f(n), ref, rtol=1e-15)
    assert thr != np.median(n)  # not the median of all elements here


@pytest.mark.parametrize("name", WHOLE_MATRIX)
def test_whole_matrix_derivative_matches_elementwise_differences(name, rng):
    act = get_activation(name)
    n = rng.normal(size=(5, 7))
    _, dadn = act.forward(n)
    thr = np.median(np.median(n, axis=0)) if act.threshold == "median" else act.alpha
    h = 1e-7
    checked = 0
    for idx in np.ndindex(n.shape):
        if abs(n[idx] - thr) < 1e-4:
            continue  # the element is the switch itself
        e = np.zeros_like(n)
        e[idx] = h
        fd = (act(n + e)[idx] - act(n - e)[idx]) / (2 * h)
        assert fd == pytest.approx(dadn[idx], rel=1e-6, abs=1e-9)
        checked += 1
    assert checked >= 30


def test_active_ranges_follow_matlab():
    assert get_activation("sigmoid").active_range == (-4.0, 4.0)  # logsig
    assert get_activation("tanh").active_range == (-2.0, 2.0)  # tansig
    assert not np.isfinite(get_activation("relu").active_range[1])  # poslin: rands
