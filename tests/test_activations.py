"""Activations: values from their definitions, derivatives against finite differences, the
parts of AdaptoSwelliGauss, and the registry a new activation enters by."""
import inspect

import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.paper import ACTIVATION_HYPERPARAMETERS
from uavstudy.prediction.activations import (ADAPTOSWELLIGAUSS_VARIANTS,
                                             PAPER_ACTIVATIONS, AdaptoSwelliGauss,
                                             ContinuousAdaptoSwelliGauss, ElliottGauss, Maxout,
                                             Swish, activation_names, get_activation)

BUILT_IN = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
            "adaptoswelligauss", "adaptoswelligauss_median", "adaptoswelligauss_beta014",
            "adaptoswelligauss_index", "adaptoswelligauss_as_coded", "elliott_gauss",
            "adaptoswelligauss_continuous")
ELEMENTWISE = [n for n in BUILT_IN if n != "maxout" and get_activation(n).elementwise]
WHOLE_MATRIX = [n for n in BUILT_IN if not get_activation(n).elementwise]


def _away_from_kinks(x, name, act):
    """Points where a central difference of step 1e-6 does not straddle a kink or the jump."""
    keep = np.ones_like(x, dtype=bool)
    if name in ("relu", "leaky_relu"):
        keep &= np.abs(x) > 1e-3
    if name.startswith("adaptoswelligauss"):
        keep &= np.abs(x - act.alpha) > 1e-3
    return x[keep]


def test_registry_lists_the_paper_eight_first_then_the_variants_and_parts():
    assert PAPER_ACTIVATIONS == ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout",
                                 "elliott", "adaptoswelligauss")
    # names registered by other tests may follow the built-in ones
    assert activation_names()[:len(BUILT_IN)] == BUILT_IN
    assert set(ADAPTOSWELLIGAUSS_VARIANTS) <= set(activation_names())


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
    # written once, in paper.py: every class takes its defaults from there
    assert ACTIVATION_HYPERPARAMETERS == {"beta": 0.5, "alpha": 0.14, "scale": 0.5, "shift": 0.25}
    for cls in (AdaptoSwelliGauss, ContinuousAdaptoSwelliGauss, ElliottGauss, Swish):
        defaults = inspect.signature(cls).parameters
        for k, v in ACTIVATION_HYPERPARAMETERS.items():
            if k in defaults:  # the very object of paper.py, not a second literal
                assert defaults[k].default is v, (cls.__name__, k)


def test_config_identifies_each_instance():
    assert get_activation("tanh").config() == {"name": "tanh"}
    assert get_activation("swish", beta=2.0).config() == {"name": "swish", "beta": 2.0}
    cfg = get_activation("adaptoswelligauss_as_coded").config()
    assert cfg == {"name": "adaptoswelligauss", "alpha": 0.14, "beta": 0.14, "scale": 0.5,
                   "shift": 0.25, "threshold": "median", "evaluate_at": "index"}
    assert get_activation("swish", beta=2.0) == get_activation("swish", beta=2.0)
    assert get_activation("swish", beta=2.0) != get_activation("swish")
    assert len({get_activation("swish"), get_activation("swish"), get_activation("tanh")}) == 2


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


# --- the parts of AdaptoSwelliGauss (chapter 3) -----------------------------------------------
def _swish(x, beta=0.5):
    return x / (1.0 + np.exp(-beta * x))


def _eg(x, scale=0.5, shift=0.25):
    return x / (1.0 + np.abs(x)) * scale * np.exp(-((x - shift) ** 2) / 2.0)


SETTINGS = [dict(), dict(alpha=0.0), dict(alpha=-0.7, beta=1.3),
            dict(alpha=0.9, scale=2.0, shift=-0.4), dict(alpha=1e-3, scale=0.2, shift=1.0)]


def test_elliott_gauss_is_the_upper_branch_everywhere(rng):
    x = rng.uniform(-6, 6, 400)
    np.testing.assert_allclose(ElliottGauss()(x), _eg(x), rtol=1e-14, atol=1e-300)
    np.testing.assert_allclose(ElliottGauss(scale=2.0, shift=-1.0)(x), _eg(x, 2.0, -1.0),
                               rtol=1e-14, atol=1e-300)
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
                                  lambda: ContinuousAdaptoSwelliGauss(join="scale", alpha=-0.4,
                                                                      beta=1.2)])
def test_part_derivatives_match_central_differences(make, rng):
    f = make()
    x = rng.uniform(-5, 5, 600)
    x = x[np.abs(x - getattr(f, "alpha", 99.0)) > 1e-3]
    h = 1e-6
    fd = (f(x + h) - f(x - h)) / (2 * h)
    np.testing.assert_allclose(f.derivative(x), fd, rtol=1e-6, atol=1e-8)
    a, dadn = f.forward(x.reshape(6, -1))
    np.testing.assert_array_equal(a, f(x).reshape(6, -1))
    np.testing.assert_array_equal(dadn, f.derivative(x).reshape(6, -1))


def test_the_parts_and_variants_are_known_by_name():
    assert get_activation("elliott_gauss", scale=2.0).scale == 2.0
    assert get_activation("adaptoswelligauss_continuous", join="scale").join == "scale"
    assert [get_activation(n).name for n in ADAPTOSWELLIGAUSS_VARIANTS] == ["adaptoswelligauss"] * 5
    f = ContinuousAdaptoSwelliGauss(alpha=0.3)
    assert get_activation(f) is f


@pytest.mark.parametrize("call, match", [
    (lambda: get_activation("gauss"), "unknown activation"),
    (lambda: get_activation("elliott_gauss", alpha=1.0), "hyperparameter"),
    (lambda: get_activation(ElliottGauss(), scale=1.0), "hyperparameters apply"),
    (lambda: get_activation(3.0), "registered name or an Activation"),
    (lambda: ContinuousAdaptoSwelliGauss(join="mean"), "unknown adaptoswelligauss_continuous join"),
    (lambda: ContinuousAdaptoSwelliGauss(join="scale", scale=0.0), r"scale .* must be"),
    (lambda: ElliottGauss(shift=float("nan")), "shift must be a finite number"),
])
def test_bad_activation_input_is_refused_in_one_line(call, match):
    with pytest.raises(InputError, match=match) as err:
        call()
    assert "\n" not in str(err.value)
