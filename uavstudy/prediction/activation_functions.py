"""Hidden-layer activation functions: the base class and the paper's standard seven.

Paper, section 3.1; :ref:`methods-prediction-activations`. The base class
:class:`Activation` and sigmoid, tanh, ReLU, leaky ReLU, swish, maxout and
Elliott; the paper's new function and its variants are in
:mod:`uavstudy.prediction.adaptoswelligauss`, the registry of names in
:mod:`uavstudy.prediction.activations`.

**Writing a new activation.** Subclass :class:`Activation` and define
``__call__(x)`` and ``derivative(x)`` on float arrays; that is all::

    class Softplus(Activation):
        def __init__(self, beta=1.0):
            self.beta = beta
        def __call__(self, x):
            return np.logaddexp(0.0, self.beta * x) / self.beta
        def derivative(self, x):
            return 1.0 / (1.0 + np.exp(-self.beta * x))

Its name is the class attribute ``name`` or, without one, the class name in
snake case (``"softplus"``); its hyperparameters are its public attributes
(:meth:`Activation.config` gives ``{"name": "softplus", "beta": 1.0}``).
An instance can be passed wherever an activation is expected;
:func:`~uavstudy.prediction.register_activation` also makes it known by name,
to :func:`~uavstudy.prediction.get_activation`, the grids and the command line.

Two optional class attributes tune how the network uses it:
``active_range``, the interval where the function changes appreciably (the
Nguyen-Widrow initialisation uses it as MATLAB's ``initnw`` uses a transfer
function's active input range; an infinite range gives uniform [-1, 1]
weights), and ``elementwise = False`` for a function whose value at an
element depends on the whole net-input matrix (the trainer then evaluates it
on all samples at once, as MATLAB does).

**Layers that are not elementwise functions.** Maxout gives each hidden unit
``k`` affine pieces and outputs their maximum: such an activation sets
``pieces = k`` and overrides ``forward(n)``, which receives ``k`` rows of net
inputs per unit (rows ``j*k .. j*k+k-1`` belong to unit ``j``) and returns the
layer output (one row per unit) and ``da/dn`` (one row per net input), as
:class:`Maxout` does.

The hyperparameters' defaults are the paper's (section 4.1), written once in
:data:`uavstudy.paper.ACTIVATION_HYPERPARAMETERS`.
"""
from __future__ import annotations

import numbers
import re
from typing import Any

import numpy as np

from .._checks import InputError, positive_int, real
from ..paper import ACTIVATION_HYPERPARAMETERS as _PAPER

__all__ = [
    "PAPER_ACTIVATIONS",
    "RESERVED_NAMES",
    "Activation",
    "Elliott",
    "LeakyReLU",
    "Maxout",
    "ReLU",
    "Sigmoid",
    "Swish",
    "Tanh",
]

#: The eight activations of the paper's Tables 5-7, in the paper's order: the default grid.
PAPER_ACTIVATIONS = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
                     "adaptoswelligauss")

#: The label of the least-squares baseline in result tables; no activation may take it.
RESERVED_NAMES = ("linear",)


def _snake_case(name: str) -> str:
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name).lower()


def _jsonable(value: Any, where: str) -> Any:
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, where) for v in value]
    raise InputError(f"{where} is a {type(value).__name__}, not a number, string or list; "
                     "give the activation a config() that returns JSON values")


class Activation:
    """Base class of the hidden-layer activations: a function and its derivative.

    A subclass defines ``__call__(x)`` (the function on an array of net
    inputs) and ``derivative(x)`` (its derivative with respect to the net
    input, same shape); see the module docstring for an example and for the
    optional attributes.

    Attributes
    ----------
    name : str
        The activation's name in tables and files (default: the class name in
        snake case).
    active_range : (float, float)
        MATLAB's active input range of the matching transfer function
        (``initnw``); default (-2, 2), that of ``tansig``.
    pieces : int
        Net inputs per hidden unit (maxout: ``k``; 1 for a function).
    elementwise : bool
        False when an element's value depends on the whole net-input matrix.
    """

    name: str = "activation"
    active_range: tuple = (-2.0, 2.0)
    pieces: int = 1
    elementwise: bool = True

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "name" not in cls.__dict__:
            cls.name = _snake_case(cls.__name__)

    def __call__(self, x: Any) -> np.ndarray:
        """The activation applied to an array of net inputs."""
        raise NotImplementedError(f"{type(self).__name__} must define __call__(x)")

    def derivative(self, x: Any) -> np.ndarray:
        """Derivative of the activation with respect to its net input."""
        raise NotImplementedError(f"{type(self).__name__} must define derivative(x)")

    def forward(self, n: np.ndarray, derivative: bool = True) -> tuple:
        """Layer output and ``da/dn`` for net inputs ``n`` of shape (units * pieces, samples).

        Returns
        -------
        a : numpy.ndarray, shape (units, samples)
        dadn : numpy.ndarray, shape (units * pieces, samples), or None
            ``dadn[r, q]`` is the derivative of unit ``r // pieces``'s output
            with respect to net input ``r`` for sample ``q`` (None when
            ``derivative`` is False).
        """
        a = self(n)
        if np.shape(a) != n.shape:
            raise InputError(f"activation {self.name!r} returned shape {np.shape(a)} from "
                             f"__call__ for net inputs of shape {n.shape}; it must keep the shape")
        if not derivative:
            return a, None
        d = self.derivative(n)
        if np.shape(d) != n.shape:
            raise InputError(f"activation {self.name!r} returned shape {np.shape(d)} from "
                             f"derivative for net inputs of shape {n.shape}; it must keep the "
                             "shape")
        return a, d

    def hyperparameters(self) -> dict:
        """The activation's hyperparameters as keyword arguments of its class.

        The default: every public attribute of the instance (set in ``__init__``).
        """
        return {k: v for k, v in vars(self).items() if not k.startswith("_")}

    def config(self) -> dict:
        """A JSON-able record that identifies the instance: its name and hyperparameters.

        Examples
        --------
        >>> Swish(beta=1.0).config()
        {'name': 'swish', 'beta': 1.0}
        """
        params = {k: _jsonable(v, f"hyperparameter {k!r} of activation {self.name!r}")
                  for k, v in self.hyperparameters().items()}
        return {"name": self.name, **params}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.hyperparameters().items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.config() == other.config()  # type: ignore

    def __hash__(self) -> int:
        return hash((type(self).__qualname__, repr(sorted(self.config().items()))))


def _sigmoid(x: np.ndarray) -> np.ndarray:
    # Split by sign so that exp never overflows.
    x = np.asarray(x, dtype=float)
    out = np.empty_like(x)
    pos = x >= 0
    out[pos] = 1.0 / (1.0 + np.exp(-x[pos]))
    ex = np.exp(x[~pos])
    out[~pos] = ex / (1.0 + ex)
    return out


def _elliott(x: np.ndarray) -> np.ndarray:
    return x / (1.0 + np.abs(x))


def _gauss(x: np.ndarray, scale: float, shift: float) -> np.ndarray:
    return scale * np.exp(-((x - shift) ** 2) / 2.0)


def _eg(x: np.ndarray, scale: float, shift: float) -> np.ndarray:
    return _elliott(x) * _gauss(x, scale, shift)


def _eg_derivative(x: np.ndarray, scale: float, shift: float) -> np.ndarray:
    g = _gauss(x, scale, shift)
    return g / (1.0 + np.abs(x)) ** 2 - _elliott(x) * (x - shift) * g


def _swish(x: np.ndarray, beta: float) -> np.ndarray:
    return x * _sigmoid(beta * x)


def _swish_derivative(x: np.ndarray, beta: float) -> np.ndarray:
    s = _sigmoid(beta * x)
    return s + beta * x * s * (1.0 - s)


def _f(x: Any) -> np.ndarray:
    return np.asarray(x, dtype=float)


# --- the paper's eight ------------------------------------------------------------------
class Sigmoid(Activation):
    """Logistic sigmoid ``1 / (1 + exp(-x))`` (paper eq. 1; MATLAB ``logsig``).

    Examples
    --------
    >>> float(Sigmoid()(0.0))
    0.5
    """

    name = "sigmoid"
    active_range = (-4.0, 4.0)  # logsig's active input range

    def __call__(self, x: Any) -> np.ndarray:
        return _sigmoid(_f(x))

    def derivative(self, x: Any) -> np.ndarray:
        s = _sigmoid(_f(x))
        return s * (1.0 - s)


class Tanh(Activation):
    """Hyperbolic tangent (paper eq. 2; MATLAB ``tansig``).

    Examples
    --------
    >>> float(Tanh().derivative(0.0))
    1.0
    """

    name = "tanh"
    active_range = (-2.0, 2.0)  # tansig's active input range

    def __call__(self, x: Any) -> np.ndarray:
        return np.tanh(_f(x))

    def derivative(self, x: Any) -> np.ndarray:
        return 1.0 - np.tanh(_f(x)) ** 2


class ReLU(Activation):
    """Rectified linear unit ``max(0, x)`` (paper eq. 3; MATLAB ``poslin``).

    The derivative at 0 is taken as 0.

    Examples
    --------
    >>> ReLU()(np.array([-1.0, 2.0])).tolist()
    [0.0, 2.0]
    """

    name = "relu"
    active_range = (0.0, np.inf)  # poslin's: infinite, so initnw falls back to rands

    def __call__(self, x: Any) -> np.ndarray:
        return np.maximum(_f(x), 0.0)

    def derivative(self, x: Any) -> np.ndarray:
        return (_f(x) > 0).astype(float)


class LeakyReLU(Activation):
    """Leaky ReLU ``max(a x, x)`` with ``a = 0.01`` (paper eq. 4).

    Parameters
    ----------
    a : float
        Slope for negative inputs, in [0, 1).

    Examples
    --------
    >>> LeakyReLU()(np.array([-1.0, 2.0])).tolist()
    [-0.01, 2.0]
    """

    name = "leaky_relu"
    active_range = (-np.inf, np.inf)

    def __init__(self, a: float = 0.01) -> None:
        self.a = real(a, "leaky_relu a", minimum=0.0, maximum=1.0)
        if self.a == 1.0:
            raise InputError("leaky_relu a must be a finite number in [0, 1), got 1")

    def __call__(self, x: Any) -> np.ndarray:
        x = _f(x)
        return np.where(x > 0, x, self.a * x)

    def derivative(self, x: Any) -> np.ndarray:
        return np.where(_f(x) > 0, 1.0, self.a)


class Swish(Activation):
    """Swish ``x * sigmoid(beta x)`` with ``beta = 0.5`` fixed (paper eq. 5).

    The paper calls beta trainable but reports a value (section 4.1); the
    study keeps it fixed at that value.

    Examples
    --------
    >>> float(Swish()(0.0))
    0.0
    """

    name = "swish"
    active_range = (-2.0, 2.0)  # a custom MATLAB transfer function copied from tansig's

    def __init__(self, beta: float = _PAPER["beta"]) -> None:
        self.beta = real(beta, "swish beta")

    def __call__(self, x: Any) -> np.ndarray:
        return _swish(_f(x), self.beta)

    def derivative(self, x: Any) -> np.ndarray:
        return _swish_derivative(_f(x), self.beta)


class Elliott(Activation):
    """Elliott activation ``x / (1 + |x|)`` (paper eq. 7; MATLAB ``elliotsig``).

    Examples
    --------
    >>> float(Elliott()(1.0))
    0.5
    """

    name = "elliott"
    active_range = (-2.0, 2.0)

    def __call__(self, x: Any) -> np.ndarray:
        return _elliott(_f(x))

    def derivative(self, x: Any) -> np.ndarray:
        return 1.0 / (1.0 + np.abs(_f(x))) ** 2


class Maxout(Activation):
    """Maxout: each hidden unit outputs the largest of ``k`` affine pieces (paper eq. 6).

    The layer's net inputs hold ``k`` rows per unit (rows ``j*k .. j*k+k-1``
    belong to unit ``j``); its output has one row per unit. The derivative of
    a unit's output is 1 with respect to its winning piece and 0 for the
    others (ties go to the first piece).

    Parameters
    ----------
    k : int
        Affine pieces per hidden unit (>= 2).

    Examples
    --------
    >>> a, dadn = Maxout(k=2).forward(np.array([[1.0], [3.0]]))
    >>> a.tolist(), dadn.ravel().tolist()
    ([[3.0]], [0.0, 1.0])
    """

    name = "maxout"
    active_range = (-np.inf, np.inf)  # piecewise linear: initnw falls back to rands

    def __init__(self, k: int = 2) -> None:
        self.k = positive_int(k, "maxout k", minimum=2)

    @property
    def pieces(self) -> int:  # type: ignore[override]  # noqa: D401 - attribute-like
        """Affine pieces per unit."""
        return self.k

    def forward(self, n: np.ndarray, derivative: bool = True) -> tuple:
        n = _f(n)
        if n.shape[0] % self.k:
            raise InputError(f"maxout needs k = {self.k} net inputs per unit, got {n.shape[0]} "
                             "rows")
        units = n.shape[0] // self.k
        pieces = n.reshape(units, self.k, -1)
        win = np.argmax(pieces, axis=1)
        a = np.take_along_axis(pieces, win[:, None, :], axis=1)[:, 0, :]
        if not derivative:
            return a, None
        dadn = np.zeros_like(pieces)
        np.put_along_axis(dadn, win[:, None, :], 1.0, axis=1)
        return a, dadn.reshape(n.shape)

    def __call__(self, x: Any) -> np.ndarray:
        """Maxout of an array whose first axis holds the ``k`` pieces."""
        return np.max(_f(x), axis=0)

    def derivative(self, x: Any) -> np.ndarray:
        """One-hot of the winning piece along the first axis."""
        x = _f(x)
        win = np.argmax(x, axis=0)
        out = np.zeros_like(x)
        np.put_along_axis(out, win[None], 1.0, axis=0)
        return out
