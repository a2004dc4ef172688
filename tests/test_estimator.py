"""FitnetRegressor: scikit-learn's conventions, cross_val_score, a Pipeline, and the checks of
sklearn.utils.estimator_checks; the same network as fitnet + train_lm on the same split."""
import subprocess
import sys

import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.prediction import Activation, fitnet, prediction_problem, train_lm


def test_without_scikit_learn_the_package_imports_and_fit_says_what_to_install():
    code = ("import sys; sys.modules['sklearn'] = None\n"
            "import uavstudy.prediction as p\n"
            "from uavstudy.prediction import *\n"
            "model = p.FitnetRegressor(hidden=3)\n"
            "assert model.get_params()['hidden'] == 3\n"
            "try:\n    model.fit([[0.0], [1.0]], [0.0, 1.0])\nexcept ImportError as e:\n"
            "    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == ("FitnetRegressor.fit needs scikit-learn: pip install "
                                  "'uavstudy[sklearn]'")


pytest.importorskip("sklearn")

from sklearn.base import clone  # noqa: E402
from sklearn.model_selection import KFold, cross_val_score  # noqa: E402
from sklearn.pipeline import make_pipeline  # noqa: E402
from sklearn.preprocessing import StandardScaler  # noqa: E402
from sklearn.utils.estimator_checks import check_estimator  # noqa: E402

from uavstudy.prediction import FitnetRegressor  # noqa: E402


def test_the_repr_shows_what_differs_from_the_defaults():
    assert repr(FitnetRegressor()) == "FitnetRegressor()"
    assert repr(FitnetRegressor(hidden=4, activation="swish")) == (
        "FitnetRegressor(hidden=4, activation='swish')")
    with pytest.raises(ValueError, match="invalid parameter 'depth'.*valid: hidden"):
        FitnetRegressor().set_params(depth=3)


@pytest.fixture(scope="module")
def problem():
    # x: every output varies, so R^2 means something for each (z's landing row is residue)
    return prediction_problem(generate_swarm(80, seed=1), "x")


def test_params_follow_the_conventions():
    model = FitnetRegressor(hidden=4, activation="swish", epochs=20, random_state=3)
    params = model.get_params()
    assert params == {"hidden": 4, "activation": "swish", "epochs": 20, "random_state": 3,
                      "validation_fraction": 0.15, "max_fail": 6, "min_grad": 1e-7,
                      "fit_scaling": "train"}
    assert model.set_params(hidden=6) is model and model.hidden == 6
    copy = clone(model)
    assert copy.get_params() == model.get_params() and copy is not model
    assert not hasattr(model, "network_")


def test_fit_is_fitnet_and_train_lm_on_the_held_out_split(problem):
    x, t = problem
    model = FitnetRegressor(hidden=3, epochs=15, random_state=5).fit(x, t)
    # the same thing by hand: a permutation, the validation share, then fitnet + trainlm
    gen = np.random.default_rng(5)
    perm = gen.permutation(80)
    val, train = np.sort(perm[:12]), np.sort(perm[12:])
    net = fitnet(x, t, hidden=3, train_index=train, rng=gen)
    ref, rec = train_lm(net, x, t, (train, val, np.array([], int)), epochs=15)
    np.testing.assert_array_equal(model.network_.parameters(), ref.parameters())
    np.testing.assert_array_equal(model.predict(x), ref.predict(x))
    assert np.isnan(model.record_.tperf).all() and model.record_.epochs == rec.epochs
    assert model.n_features_in_ == 3 and model.n_outputs_ == 201
    z, tz = prediction_problem(generate_swarm(40, seed=1), "z")  # constant columns are removed
    fitted = FitnetRegressor(hidden=2, epochs=5, random_state=0).fit(z, tz)
    assert fitted.network_.input_keep.tolist() == [1] and np.all(fitted.predict(z)[:, 0] == 0)


def test_cross_val_score_and_a_pipeline(problem):
    x, t = problem
    scores = cross_val_score(FitnetRegressor(hidden=3, epochs=40, random_state=0), x, t,
                             cv=KFold(3, shuffle=True, random_state=0))
    assert scores.shape == (3,) and np.all(scores > 0.99)  # R^2 of a near-linear map
    again = cross_val_score(FitnetRegressor(hidden=3, epochs=40, random_state=0), x, t,
                            cv=KFold(3, shuffle=True, random_state=0))
    np.testing.assert_array_equal(scores, again)  # seeded: the same scores
    pipe = make_pipeline(StandardScaler(), FitnetRegressor(hidden=3, epochs=40, random_state=0))
    pipe.fit(x, t[:, 100])
    assert pipe.predict(x).shape == (80,) and pipe.score(x, t[:, 100]) > 0.99
    assert pipe.named_steps["fitnetregressor"].network_.n_outputs == 1


def test_a_custom_activation_fits_too(problem):
    class Softsign(Activation):
        def __call__(self, x):
            return x / (1 + np.abs(x))

        def derivative(self, x):
            return 1 / (1 + np.abs(x)) ** 2

    x, t = problem
    model = FitnetRegressor(hidden=3, activation=Softsign(), epochs=30,
                            random_state=0).fit(x, t[:, 50])
    assert model.network_.activation.name == "softsign" and model.score(x, t[:, 50]) > 0.9


def test_bad_input_is_a_value_error_in_one_line(problem):
    x, t = problem
    for model, data, message in [
        (FitnetRegressor(hidden=0), (x, t), "hidden must be"),
        (FitnetRegressor(validation_fraction=1.5), (x, t), "validation_fraction must be"),
        (FitnetRegressor(activation="nope"), (x, t), "unknown activation"),
        (FitnetRegressor(), (x[:1], t[:1]), "1 sample"),
        (FitnetRegressor(), (np.where(x > 0, np.nan, x), t), "NaN"),
    ]:
        with pytest.raises(ValueError, match=message) as err:
            model.fit(*data)
        assert "\n" not in str(err.value).strip()


@pytest.mark.filterwarnings("ignore:Estimator FitnetRegressor does not inherit")
def test_sklearn_estimator_checks_pass():
    # Every check of sklearn.utils.estimator_checks that applies (the Array API one is skipped
    # unless SCIPY_ARRAY_API is set). The estimator follows the conventions without
    # inheriting BaseEstimator (so that it imports without scikit-learn), which the checks
    # note in a warning.
    results = check_estimator(FitnetRegressor(hidden=3, epochs=30, random_state=0), on_fail=None,
                              on_skip=None)
    failed = [(r["check_name"], str(r["exception"])[:200]) for r in results
              if r["status"] == "failed"]
    assert not failed
    assert sum(r["status"] == "passed" for r in results) >= 50


def test_a_grid_search_tunes_it(problem):
    from sklearn.model_selection import GridSearchCV

    x, t = problem
    search = GridSearchCV(FitnetRegressor(epochs=20, random_state=0), {"hidden": [1, 3]}, cv=3)
    search.fit(x, t[:, 100])
    assert search.best_params_["hidden"] in (1, 3) and search.best_score_ > 0.99
