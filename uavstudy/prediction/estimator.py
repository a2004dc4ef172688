"""``FitnetRegressor``: the paper's network as a scikit-learn estimator.

:ref:`methods-prediction-processing`: MATLAB ``fitnet`` with one hidden layer, trained by
``trainlm``'s Levenberg-Marquardt (:func:`uavstudy.prediction.fitnet`,
:func:`uavstudy.prediction.train_lm`), behind scikit-learn's estimator
conventions: hyperparameters in ``__init__``, ``fit(X, y)`` returning the
estimator, ``predict(X)``, ``get_params`` / ``set_params`` and ``score``
(R^2). It works in ``sklearn.model_selection.cross_val_score``,
``GridSearchCV`` and a ``Pipeline``, and passes ``check_estimator``.

``fit`` holds out a random ``validation_fraction`` of the samples for
``trainlm``'s validation stop (MATLAB's ``dividerand`` does the same with its
validation ratio) and keeps the weights of the best validation epoch; there
is no test set inside the estimator, since scikit-learn's tools keep their
own.

The class follows the conventions without inheriting scikit-learn's base
classes, so that it imports without scikit-learn; ``fit``, ``predict``,
``score`` and the estimator tags import it (the optional extra ``sklearn``:
``pip install 'uavstudy[sklearn]'``).
"""
from __future__ import annotations

import inspect
from typing import Any

import numpy as np

from .._checks import as_rng, choice, finite_array, positive_int, real
from .activations import ActivationLike
from .levenberg_marquardt import train_lm
from .network import fitnet

__all__ = ["FitnetRegressor"]


def _sklearn(what: str) -> Any:
    try:
        import sklearn.utils.validation as validation
    except ImportError:
        raise ImportError(f"FitnetRegressor.{what} needs scikit-learn: pip install "
                          "'uavstudy[sklearn]'") from None
    return validation


class FitnetRegressor:
    """A one-hidden-layer ``fitnet`` trained by ``trainlm``, as a scikit-learn regressor.

    Parameters
    ----------
    hidden : int
        Hidden units (the paper's 15).
    activation : str or Activation
        A registered name or an instance (``uavstudy.prediction.activation_names()``).
    epochs : int
        Maximum Levenberg-Marquardt epochs (the paper's 1000).
    random_state : int, numpy.random.Generator or None
        Source of the validation split and the initial weights (scikit-learn's
        name; an int seeds ``numpy.random.default_rng``).
    validation_fraction : float
        Share of the samples held out for the validation stop, in (0, 1).
    max_fail, min_grad : int, float
        ``trainlm``'s validation-failure limit and minimum gradient.
    fit_scaling : {'train', 'all'}
        Fit ``removeconstantrows`` and ``mapminmax`` on the training samples or
        on all samples given to ``fit``.

    Attributes
    ----------
    network_ : uavstudy.prediction.Network
        The trained network (``network_.save(path)`` keeps it).
    record_ : uavstudy.prediction.TrainingRecord
    n_features_in_ : int
    n_outputs_ : int

    Examples
    --------
    >>> import numpy as np
    >>> X = np.random.default_rng(0).uniform(-1, 1, size=(80, 2))
    >>> y = X[:, 0] - 2 * X[:, 1]
    >>> model = FitnetRegressor(hidden=3, epochs=50, random_state=0).fit(X, y)
    >>> model.predict(X[:2]).shape, model.score(X, y) > 0.99
    ((2,), True)
    >>> model
    FitnetRegressor(hidden=3, epochs=50, random_state=0)
    """

    _estimator_type = "regressor"

    def __init__(self, hidden: int = 15, activation: ActivationLike = "tanh", epochs: int = 1000,
                 random_state: Any = None, validation_fraction: float = 0.15,
                 max_fail: int = 6, min_grad: float = 1e-7, fit_scaling: str = "train") -> None:
        self.hidden = hidden
        self.activation = activation
        self.epochs = epochs
        self.random_state = random_state
        self.validation_fraction = validation_fraction
        self.max_fail = max_fail
        self.min_grad = min_grad
        self.fit_scaling = fit_scaling

    # --- scikit-learn's estimator protocol ---------------------------------------------------
    @classmethod
    def _param_names(cls) -> list:
        return [p for p in inspect.signature(cls.__init__).parameters if p != "self"]

    def get_params(self, deep: bool = True) -> dict:
        """The hyperparameters, by name (scikit-learn's ``get_params``)."""
        return {name: getattr(self, name) for name in self._param_names()}

    def set_params(self, **params: Any) -> "FitnetRegressor":
        """Set hyperparameters by name (scikit-learn's ``set_params``); returns the estimator."""
        valid = self._param_names()
        for name, value in params.items():
            if name not in valid:
                raise ValueError(f"invalid parameter {name!r} for FitnetRegressor; valid: "
                                 f"{', '.join(valid)}")
            setattr(self, name, value)
        return self

    def __sklearn_tags__(self) -> Any:
        from sklearn.utils import InputTags, RegressorTags, Tags, TargetTags

        return Tags(estimator_type="regressor",
                    target_tags=TargetTags(required=True, multi_output=True, single_output=True),
                    regressor_tags=RegressorTags(), input_tags=InputTags())

    def __repr__(self) -> str:
        defaults = {p.name: p.default for p in
                    inspect.signature(type(self).__init__).parameters.values() if p.name != "self"}
        changed = [f"{k}={v!r}" for k, v in self.get_params().items()
                   if not (v is defaults[k] or (type(v) is type(defaults[k]) and v == defaults[k]))]
        return f"{type(self).__name__}({', '.join(changed)})"

    # --- training and prediction -----------------------------------------------------------------
    def fit(self, X: Any, y: Any) -> "FitnetRegressor":
        """Train on ``X`` (samples x features) and ``y`` (samples, or samples x outputs)."""
        validation = _sklearn("fit")
        X, y = validation.validate_data(self, X, y, multi_output=True, y_numeric=True,
                                        dtype=np.float64, ensure_all_finite=False)
        X, y = finite_array(X, "X", ndim=2), finite_array(y, "y")  # a NaN: one line
        hidden = positive_int(self.hidden, "hidden")
        epochs = positive_int(self.epochs, "epochs")
        vf = real(self.validation_fraction, "validation_fraction", minimum=0.0, maximum=1.0,
                  strict_minimum=True)
        choice(self.fit_scaling, "fit_scaling", ("train", "all"))
        n = X.shape[0]
        if n < 2:
            raise ValueError(f"FitnetRegressor needs >= 2 samples (one to train on, one to "
                             f"validate on), got {n} sample")
        gen = as_rng(self.random_state, "random_state")
        perm = gen.permutation(n)
        n_val = min(max(int(np.floor(vf * n + 0.5)), 1), n - 1)
        val, train = np.sort(perm[:n_val]), np.sort(perm[n_val:])
        targets = y.reshape(n, -1)
        net = fitnet(X, targets, hidden=hidden, activation=self.activation, train_index=train,
                     rng=gen, fit_scaling=self.fit_scaling)
        self.network_, self.record_ = train_lm(net, X, targets, (train, val, np.array([], int)),
                                               epochs=epochs, max_fail=self.max_fail,
                                               min_grad=self.min_grad)
        self.n_outputs_ = targets.shape[1]
        self._y_1d = y.ndim == 1
        return self

    def predict(self, X: Any) -> np.ndarray:
        """Predictions for ``X``: shape (samples,) if ``y`` was 1-D, else (samples, outputs)."""
        validation = _sklearn("predict")
        validation.check_is_fitted(self, "network_")
        X = finite_array(validation.validate_data(self, X, reset=False, dtype=np.float64,
                                                  ensure_all_finite=False), "X", ndim=2)
        out = self.network_.predict(X)
        return out[:, 0] if self._y_1d else out

    def score(self, X: Any, y: Any) -> float:
        """R^2 of ``predict(X)`` against ``y``, averaged uniformly over the outputs."""
        _sklearn("score")
        from sklearn.metrics import r2_score

        return float(r2_score(y, self.predict(X)))
