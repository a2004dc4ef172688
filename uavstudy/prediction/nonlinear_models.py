"""The models compared on the task that is not linear: the paper's network and six baselines.

Beyond the paper (chapter 10). Every model is fitted on one seed's training
UAVs; what needs choosing (a ridge penalty, a kernel width, an MLP's size and
step) is chosen by the lowest MSE on the same seed's validation UAVs, from
the grids of :data:`TUNING`, stated here before any result. The test UAVs
are never seen. Errors are in metres.

``network``
    The paper's network, as chapters 2 and 3 train it: MATLAB ``fitnet``
    (:func:`uavstudy.prediction.fitnet`: ``removeconstantrows``,
    ``mapminmax`` on the training UAVs, Nguyen-Widrow weights from the
    seed's weight stream) trained by the package's ``trainlm``
    (:func:`uavstudy.prediction.train_lm`, its defaults; the validation UAVs
    stop it), one hidden layer of 15 and 201 linear outputs.
``linear``
    Least squares with an intercept (``numpy.linalg.lstsq``).
``poly2``, ``poly3``
    Ridge regression on every monomial of the standardised inputs up to
    degree 2 or 3, with an intercept; the penalty tuned.
``kernel_ridge``
    Kernel ridge regression with an RBF kernel on the standardised inputs,
    the centred outputs; kernel width and penalty tuned.
``gp``
    A Gaussian process (scikit-learn's ``GaussianProcessRegressor``), an
    amplitude times an ARD RBF kernel (one length scale per input) plus white
    noise, on the standardised inputs, each output normalised. Its
    hyperparameters maximise the marginal likelihood of every tenth output
    (21 of 201 samples: a tenth of the cost, the outputs being close
    neighbours in time), and the posterior mean of all 201 uses them.
``mlp_adam``
    A multilayer perceptron trained by Adam (scikit-learn's ``MLPRegressor``)
    on the standardised inputs and outputs; its size, activation and step
    tuned.

The scikit-learn models need the ``book`` extra (``pip install -e '.[book]'``).
"""
from __future__ import annotations

import itertools
import json
import time
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from .._checks import InputError, choice, positive_int
from ._blas import single_threaded_blas
from .activations import ActivationLike, get_activation
from .training import seed_streams

__all__ = [
    "BASELINES",
    "MODELS",
    "TUNING",
    "ModelFit",
    "fit_model",
]

#: The baselines of the comparison, in the order the chapter shows them.
BASELINES = ("linear", "poly2", "poly3", "kernel_ridge", "gp", "mlp_adam")
#: Every model: the paper's network, then the baselines.
MODELS = ("network", *BASELINES)

#: The settings tried on the validation UAVs, per model (stated before any result).
TUNING = {
    "poly2": {"alpha": [10.0 ** k for k in range(-10, 3)]},
    "poly3": {"alpha": [10.0 ** k for k in range(-10, 3)]},
    "kernel_ridge": {"gamma": [0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0],
                     "alpha": [10.0 ** k for k in range(-11, 1)]},
    "mlp_adam": {"hidden_layer_sizes": [(15,), (64,)], "activation": ["tanh", "relu"],
                 "learning_rate_init": [3e-4, 1e-3, 3e-3, 1e-2]},
}
#: What the MLP keeps fixed: Adam, minibatches of 32, at most 1000 epochs, a stop when the
#: training loss has not fallen by 1e-7 in 30 epochs, a small L2 penalty.
MLP_FIXED = {"solver": "adam", "batch_size": 32, "max_iter": 1000, "n_iter_no_change": 30,
             "tol": 1e-7, "alpha": 1e-5}
#: The GP's kernel bounds and the share of outputs its hyperparameters are fitted on.
GP_FIXED = {"length_scale_bounds": (1e-2, 1e5), "noise_level_bounds": (1e-10, 1e1),
            "constant_value_bounds": (1e-3, 1e3), "output_stride": 10,
            "n_restarts_optimizer": 0}


@dataclass(frozen=True, eq=False)
class ModelFit:
    """A fitted model: its predictions, what was chosen, and what it cost.

    Attributes
    ----------
    model : str
        One of :data:`MODELS`.
    predict : callable
        ``predict(inputs) -> outputs``, metres, shape (n, n_outputs).
    settings : dict
        What was chosen or fitted (JSON values): a penalty, a width, the GP's
        kernel, the network's stop.
    seconds : float
        Wall time of the fit, the search over :data:`TUNING` included.
    n_epochs, best_epoch : int
        The network's epochs run and best validation epoch (0 otherwise).
    stop_reason : str
    """

    model: str
    predict: Callable
    settings: dict = field(default_factory=dict)
    seconds: float = 0.0
    n_epochs: int = 0
    best_epoch: int = 0
    stop_reason: str = ""

    def mse(self, inputs: Any, outputs: Any) -> float:
        """The mean squared error (m^2) over every UAV and sample of ``outputs``."""
        return float(np.mean((self.predict(inputs) - np.asarray(outputs, dtype=float)) ** 2))

    def settings_text(self) -> str:
        """:attr:`settings` as one line of JSON (the record's ``settings`` column)."""
        return json.dumps(self.settings, sort_keys=True)


def _random_state(seed: int) -> int:
    """A seed's weight stream as scikit-learn's ``random_state``: new initial weights per seed."""
    return int(seed_streams(seed)[1].integers(2**31 - 1))


def _sklearn() -> None:
    try:
        import sklearn  # noqa: F401
    except ImportError:
        raise InputError("the scikit-learn baselines need scikit-learn: pip install -e "
                         "'.[book]'") from None


class _Standard:
    """Column scaling fitted on the training rows: zero mean, unit spread (spread 0 kept 1)."""

    def __init__(self, rows: np.ndarray) -> None:
        self.mean = rows.mean(axis=0)
        sd = rows.std(axis=0)
        self.scale = np.where(sd > 0, sd, 1.0)

    def apply(self, rows: np.ndarray) -> np.ndarray:
        return (np.asarray(rows, dtype=float) - self.mean) / self.scale

    def reverse(self, rows: np.ndarray) -> np.ndarray:
        return np.asarray(rows, dtype=float) * self.scale + self.mean


def _best(candidates: Sequence[dict], fit_one: Callable, x_val: np.ndarray,
          y_val: np.ndarray) -> tuple:
    """The candidate with the lowest validation MSE (the first of equals): (settings, predict)."""
    best = None
    for setting in candidates:
        predict = fit_one(**setting)
        err = float(np.mean((predict(x_val) - y_val) ** 2))
        if best is None or err < best[0]:
            best = (err, setting, predict)
    return best[1], best[2]


def _grid(name: str) -> list:
    grid = TUNING[name]
    return [dict(zip(grid, values)) for values in itertools.product(*grid.values())]


# --- the models ---------------------------------------------------------------------------------
def _linear(x, y, split, seed) -> tuple:
    design = np.column_stack([x[split[0]], np.ones(split[0].size)])
    coef, *_ = np.linalg.lstsq(design, y[split[0]], rcond=None)
    return {}, lambda q: np.column_stack([q, np.ones(q.shape[0])]) @ coef


def _poly(degree: int):
    def fit(x, y, split, seed) -> tuple:
        from sklearn.linear_model import Ridge
        from sklearn.preprocessing import PolynomialFeatures

        tr, va, _ = split
        scale = _Standard(x[tr])
        features = PolynomialFeatures(degree, include_bias=False).fit(scale.apply(x[tr]))
        f_tr = features.transform(scale.apply(x[tr]))

        def fit_one(alpha):
            ridge = Ridge(alpha=alpha).fit(f_tr, y[tr])
            return lambda q: ridge.predict(features.transform(scale.apply(q)))

        return _best(_grid(f"poly{degree}"), fit_one, x[va], y[va])
    return fit


def _kernel_ridge(x, y, split, seed) -> tuple:
    from sklearn.kernel_ridge import KernelRidge

    tr, va, _ = split
    scale = _Standard(x[tr])
    mean = y[tr].mean(axis=0)
    x_tr, y_tr = scale.apply(x[tr]), y[tr] - mean

    def fit_one(gamma, alpha):
        krr = KernelRidge(kernel="rbf", gamma=gamma, alpha=alpha).fit(x_tr, y_tr)
        return lambda q: krr.predict(scale.apply(q)) + mean

    return _best(_grid("kernel_ridge"), fit_one, x[va], y[va])


def _gp(x, y, split, seed) -> tuple:
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    tr = split[0]
    scale = _Standard(x[tr])
    x_tr = scale.apply(x[tr])
    g = GP_FIXED
    kernel = (ConstantKernel(1.0, g["constant_value_bounds"])
              * RBF(np.ones(x.shape[1]), g["length_scale_bounds"])
              + WhiteKernel(1e-2, g["noise_level_bounds"]))
    with warnings.catch_warnings():  # a length scale at its bound: an input that does not matter
        warnings.simplefilter("ignore", ConvergenceWarning)
        tuned = GaussianProcessRegressor(kernel, normalize_y=True,
                                         n_restarts_optimizer=g["n_restarts_optimizer"],
                                         random_state=_random_state(seed)).fit(
            x_tr, y[tr][:, ::g["output_stride"]])
    gp = GaussianProcessRegressor(tuned.kernel_, normalize_y=True, optimizer=None).fit(x_tr,
                                                                                      y[tr])
    fitted = tuned.kernel_.get_params()
    settings = {"amplitude": float(np.sqrt(fitted["k1__k1__constant_value"])),
                "length_scales": [float(v) for v in np.atleast_1d(
                    fitted["k1__k2__length_scale"])],
                "white_noise": float(fitted["k2__noise_level"])}
    return settings, lambda q: gp.predict(scale.apply(q))


def _mlp_adam(x, y, split, seed) -> tuple:
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPRegressor

    tr, va, _ = split
    sx, sy = _Standard(x[tr]), _Standard(y[tr])
    x_tr, y_tr = sx.apply(x[tr]), sy.apply(y[tr])
    state = _random_state(seed)

    def fit_one(hidden_layer_sizes, activation, learning_rate_init):
        mlp = MLPRegressor(hidden_layer_sizes=hidden_layer_sizes, activation=activation,
                           learning_rate_init=learning_rate_init, random_state=state,
                           **MLP_FIXED)
        with warnings.catch_warnings():  # max_iter reached: the fixed budget, stated
            warnings.simplefilter("ignore", ConvergenceWarning)
            mlp.fit(x_tr, y_tr)
        return lambda q: sy.reverse(mlp.predict(sx.apply(q)))

    settings, predict = _best(_grid("mlp_adam"), fit_one, x[va], y[va])
    settings = {**settings, "hidden_layer_sizes": list(settings["hidden_layer_sizes"])}
    return settings, predict


_FITTERS = {"linear": _linear, "poly2": _poly(2), "poly3": _poly(3),
            "kernel_ridge": _kernel_ridge, "gp": _gp, "mlp_adam": _mlp_adam}


def _network(x, y, split, seed, activation, hidden, trainlm) -> ModelFit:
    from .levenberg_marquardt import train_lm
    from .network import fitnet

    _, init_rng, _ = seed_streams(seed)
    net = fitnet(x, y, hidden=hidden, activation=activation, train_index=split[0],
                 rng=init_rng)
    best, record = train_lm(net, x, y, split, **trainlm)
    return ModelFit("network", best.predict,
                    {"hidden": int(hidden), "activation": best.activation.config()},
                    record.seconds, record.epochs, record.best_epoch, record.stop_reason)


def _check_split(split: Sequence[Any], n: int) -> tuple:
    if len(split) != 3:
        raise InputError("split must hold three index arrays: train, validation, test")
    out = []
    for name, idx in zip(("training", "validation", "test"), split):
        idx = np.asarray(idx)
        if idx.size == 0 or idx.dtype.kind not in "iu" or idx.min() < 0 or idx.max() >= n:
            raise InputError(f"the {name} indices must be a non-empty set of integers in "
                             f"[0, {n - 1}]")
        out.append(idx)
    return tuple(out)


def fit_model(model: str, inputs: Any, outputs: Any, split: Sequence[Any], seed: int = 0, *,
              activation: ActivationLike = "tanh", hidden: int = 15,
              **trainlm: Any) -> ModelFit:
    """Fit one model of the comparison on one seed's division (the module notes say how).

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.
    inputs : array_like, shape (n_uavs, n_inputs)
    outputs : array_like, shape (n_uavs, n_outputs)
    split : (train, val, test) index arrays
        The test UAVs are not used.
    seed : int
        The training seed: the network's initial weights (its weight stream,
        as chapter 2's), the GP's and the MLP's random state.
    activation : str or Activation
        The network's hidden activation (the network only).
    hidden : int
        The network's hidden units (paper: 15).
    **trainlm
        ``trainlm`` parameters of the network (``epochs``, ``max_fail``, ...).

    Returns
    -------
    ModelFit

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> x = rng.uniform(-1, 1, (40, 2)); y = np.column_stack([x @ [1.0, 2.0] + 3.0, x[:, 0]])
    >>> split = (np.arange(30), np.arange(30, 35), np.arange(35, 40))
    >>> fit = fit_model("linear", x, y, split)
    >>> bool(fit.mse(x[split[2]], y[split[2]]) < 1e-20)
    True
    """
    model = choice(model, "model", MODELS)
    seed = positive_int(seed, "seed", minimum=0)
    x = np.asarray(inputs, dtype=float)
    y = np.asarray(outputs, dtype=float)
    if x.ndim != 2 or y.ndim != 2 or x.shape[0] != y.shape[0]:
        raise InputError(f"inputs and outputs must be 2-D with one row per UAV, got "
                         f"{x.shape} and {y.shape}")
    split = _check_split(split, x.shape[0])
    if model == "network":
        return _network(x, y, split, seed, get_activation(activation),
                        positive_int(hidden, "hidden"), trainlm)
    if trainlm:
        raise InputError(f"trainlm parameters ({', '.join(sorted(trainlm))}) apply only to "
                         f"the network, not to {model!r}")
    if model != "linear":
        _sklearn()
    start = time.perf_counter()
    with single_threaded_blas():  # small matrices; threads only slow them on a shared machine
        settings, predict = _FITTERS[model](x, y, split, seed)
    return ModelFit(model, predict, _plain(settings), time.perf_counter() - start)


def _plain(settings: dict) -> dict:
    return json.loads(json.dumps(settings))
