"""Shape measures against hand-computed values and an independent optimiser."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.prediction import batch_dependence, branch_jump, shape_properties


def _swish(x, beta=0.5):
    return x / (1.0 + np.exp(-beta * x))


def _eg(x, scale=0.5, shift=0.25):
    return x / (1.0 + np.abs(x)) * scale * np.exp(-((x - shift) ** 2) / 2.0)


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
    ref = minimize_scalar(lambda v: _swish(v), bounds=(-6, 0), method="bounded",
                          options={"xatol": 1e-10})
    assert sw["min"] == pytest.approx(ref.fun, abs=1e-8)
    assert not sw["monotonic"] and sw["far_plus"][0] == pytest.approx(1e3)
    assert shape_properties("tanh")["monotonic"] and shape_properties("elliott")["monotonic"]
    asg = shape_properties("adaptoswelligauss")
    top = minimize_scalar(lambda v: -_eg(v), bounds=(0.14, 4), method="bounded",
                          options={"xatol": 1e-10})
    assert asg["max"] == pytest.approx(-top.fun, abs=1e-8)
    assert asg["far_plus"] == [0.0, 0.0] and not asg["monotonic"]


def test_batch_dependence_tells_the_coded_variants_apart(rng):
    n = rng.normal(0.3, 1.0, size=(15, 80))
    n[:, :20] += 2.0  # the first quarter alone has a different median
    formula = batch_dependence("adaptoswelligauss", n, rng=0)
    assert formula["shuffled"] == 0.0 and formula["subset"] == 0.0
    index = batch_dependence("adaptoswelligauss_index", n, rng=0)
    assert index["shuffled"] > 1e-3 and index["changed_shuffled"] > 0
    median = batch_dependence("adaptoswelligauss_median", n, rng=0)
    assert median["shuffled"] == 0.0 and median["subset"] > 1e-3
    # rng: an int, a Generator or None
    g = batch_dependence("adaptoswelligauss_index", n, rng=np.random.default_rng(0))
    assert g == index


@pytest.mark.parametrize("call, match", [
    (lambda: shape_properties("tanh", x=[0.0]), "grid x needs >= 2 points"),
    (lambda: shape_properties("maxout"), "elementwise"),
    (lambda: branch_jump("adaptoswelligauss_median", 0.1), "elementwise"),
    (lambda: shape_properties("tanh", far=(-1.0,)), "far point"),
    (lambda: batch_dependence("tanh", np.zeros((3, 3))), ">= 4 columns"),
    (lambda: batch_dependence("tanh", np.zeros((3, 8)), rng="x"), "rng must be"),
])
def test_bad_input_is_one_line(call, match):
    with pytest.raises(InputError, match=match) as err:
        call()
    assert "\n" not in str(err.value)
