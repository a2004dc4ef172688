"""Hidden-layer activation functions, their derivatives, and the registry of names.

Paper, sections 3.1 (the standard activations) and 3.2 (AdaptoSwelliGauss);
:ref:`methods-prediction-activations`. This module holds every activation the study trains:

* the paper's eight (:data:`PAPER_ACTIVATIONS`, the order of Tables 5-7);
* the parts of AdaptoSwelliGauss for the ablation of chapter 3:
  :class:`ElliottGauss` (its upper branch alone) and
  :class:`ContinuousAdaptoSwelliGauss` (the study's continuous variant);
* the authors' coded variants of AdaptoSwelliGauss
  (:data:`ADAPTOSWELLIGAUSS_VARIANTS`).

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
:func:`register_activation` also makes it known by name, to
:func:`get_activation`, the grids and the command line.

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

AdaptoSwelliGauss is discontinuous at ``x = alpha`` (the swish branch gives
0.0724 there, the Elliott-Gaussian branch 0.0610 with the default
hyperparameters): its derivative is defined piecewise, branch by branch, and
the jump is ignored, as a Jacobian-based trainer must. The authors' MATLAB
file ``AdaptoSwelliGauss.m`` differs from the paper in three ways, each
available as an option and together as named variants (:ref:`methods-ags-as-coded`):

* ``threshold="median"``: switch at ``median(median(n))`` (MATLAB: the median
  over samples of each sample's median over neurons) instead of ``alpha``;
* ``beta=0.14``: the sigmoid inside swish is ``1 / (1 + exp(-0.14 x))``;
* ``evaluate_at="index"``: the sigmoid and the Gaussian are evaluated at the
  element's 1-based, column-major linear index ``i`` instead of its value.

The hyperparameters' defaults are the paper's (section 4.1), written once in
:data:`uavstudy.paper.ACTIVATION_HYPERPARAMETERS`.
"""
from __future__ import annotations

import functools
import numbers
import re
from typing import Any, Callable, Mapping, Union

import numpy as np

from .._checks import InputError, choice, positive, positive_int, real
from ..paper import ACTIVATION_HYPERPARAMETERS as _PAPER

__all__ = [
    "ACTIVATIONS",
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "PAPER_ACTIVATIONS",
    "Activation",
    "ActivationLike",
    "AdaptoSwelliGauss",
    "ContinuousAdaptoSwelliGauss",
    "Elliott",
    "ElliottGauss",
    "LeakyReLU",
    "Maxout",
    "ReLU",
    "Sigmoid",
    "Swish",
    "Tanh",
    "activation_from_config",
    "activation_names",
    "get_activation",
    "register_activation",
]

#: The eight activations of the paper's Tables 5-7, in the paper's order: the default grid.
PAPER_ACTIVATIONS = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
                     "adaptoswelligauss")

#: The former name of :data:`PAPER_ACTIVATIONS`, kept for old scripts. It is the paper's eight,
#: not the registry: :func:`activation_names` lists every registered name.
ACTIVATIONS = PAPER_ACTIVATIONS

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


class AdaptoSwelliGauss(Activation):
    """AdaptoSwelliGauss, the paper's novel activation (section 3.2, eq. 8).

    ``swish(x)`` if ``x <= alpha``, else
    ``elliott(x) * scale * exp(-(x - shift)^2 / 2)``, where
    ``swish(x) = x * sigmoid(beta x)`` (:ref:`methods-ags-definition`; the Gaussian's form is
    the authors' ``AdaptoSwelliGauss.m``).

    The function jumps at ``alpha`` (the branches do not meet) and tends to 0
    for large ``x``, so it is neither smooth nor unbounded above, contrary to
    the paper's description. The derivative is the derivative of the branch
    each element is on; the jump is ignored.

    Parameters
    ----------
    alpha, beta, scale, shift : float
        The paper's 0.14, 0.5, 0.5 and 0.25 (section 4.1).
    threshold : {'alpha', 'median'}
        Where to switch: at ``alpha`` (paper) or at MATLAB's
        ``median(median(n))`` of the net-input matrix (the authors' code).
    evaluate_at : {'value', 'index'}
        Evaluate the sigmoid and the Gaussian at the element's value (paper)
        or at its 1-based column-major linear index ``i`` (the authors' code).

    Examples
    --------
    >>> f = AdaptoSwelliGauss()
    >>> round(float(f(0.14)), 4), round(float(f(0.1400001)), 4)
    (0.0724, 0.061)
    """

    name = "adaptoswelligauss"
    active_range = (-2.0, 2.0)  # a custom MATLAB transfer function copied from tansig's

    def __init__(self, alpha: float = _PAPER["alpha"], beta: float = _PAPER["beta"],
                 scale: float = _PAPER["scale"], shift: float = _PAPER["shift"],
                 threshold: str = "alpha", evaluate_at: str = "value") -> None:
        self.alpha = real(alpha, "adaptoswelligauss alpha")
        self.beta = real(beta, "adaptoswelligauss beta")
        self.scale = real(scale, "adaptoswelligauss scale")
        self.shift = real(shift, "adaptoswelligauss shift")
        self.threshold = choice(threshold, "adaptoswelligauss threshold", ("alpha", "median"))
        self.evaluate_at = choice(evaluate_at, "adaptoswelligauss evaluate_at",
                                  ("value", "index"))
        self.elementwise = self.threshold == "alpha" and self.evaluate_at == "value"

    def hyperparameters(self) -> dict:
        return {"alpha": self.alpha, "beta": self.beta, "scale": self.scale, "shift": self.shift,
                "threshold": self.threshold, "evaluate_at": self.evaluate_at}

    def _switch(self, n: np.ndarray) -> float:
        if self.threshold == "alpha":
            return self.alpha
        m = n.reshape(n.shape[0], -1) if n.ndim > 1 else n.reshape(-1, 1)
        # MATLAB median(median(n)): per column (sample) over rows, then over columns.
        return float(np.median(np.median(m, axis=0)))

    def _argument(self, n: np.ndarray) -> np.ndarray:
        if self.evaluate_at == "value":
            return n
        m = n.reshape(n.shape[0], -1) if n.ndim > 1 else n.reshape(-1, 1)
        index = np.arange(1, m.size + 1, dtype=float).reshape(m.shape, order="F")
        return index.reshape(n.shape)

    def _parts(self, n: np.ndarray) -> tuple:
        low = n <= self._switch(n)
        u = self._argument(n)
        s = _sigmoid(self.beta * u)
        g = _gauss(u, self.scale, self.shift)
        return low, u, s, g

    def __call__(self, x: Any) -> np.ndarray:
        n = _f(x)
        shape = n.shape
        n = np.atleast_1d(n)
        low, _, s, g = self._parts(n)
        return np.where(low, n * s, n / (1.0 + np.abs(n)) * g).reshape(shape)

    def derivative(self, x: Any) -> np.ndarray:
        n = _f(x)
        shape = n.shape
        n = np.atleast_1d(n)
        low, u, s, g = self._parts(n)
        if self.evaluate_at == "value":
            d_swish = s + self.beta * n * s * (1.0 - s)
            d_gauss = -(n - self.shift) * g
        else:  # sigmoid and Gaussian depend on the index, not on n
            d_swish = s
            d_gauss = 0.0
        d_high = g / (1.0 + np.abs(n)) ** 2 + n / (1.0 + np.abs(n)) * d_gauss
        return np.where(low, d_swish, d_high).reshape(shape)


# --- the parts of AdaptoSwelliGauss (chapter 3) -------------------------------------------
class ElliottGauss(Activation):
    """AdaptoSwelliGauss's upper branch on its own: Elliott times the scaled, shifted Gaussian.

    ``elliott(x) * scale * exp(-(x - shift)^2 / 2)`` for every ``x`` (paper,
    section 3.2: the part that "combines Elliott and SSGaussian"; the
    Gaussian's form is the authors' ``AdaptoSwelliGauss.m``). The ablation
    "no swish branch".

    Parameters
    ----------
    scale, shift : float
        The paper's 0.5 and 0.25.

    Examples
    --------
    >>> f = ElliottGauss()
    >>> round(float(f(1.0)), 4), float(f(0.0))
    (0.1887, 0.0)
    """

    name = "elliott_gauss"
    active_range = (-2.0, 2.0)  # as the other custom transfer functions

    def __init__(self, scale: float = _PAPER["scale"], shift: float = _PAPER["shift"]) -> None:
        self.scale = real(scale, "elliott_gauss scale")
        self.shift = real(shift, "elliott_gauss shift")

    def __call__(self, x: Any) -> np.ndarray:
        return _eg(_f(x), self.scale, self.shift)

    def derivative(self, x: Any) -> np.ndarray:
        return _eg_derivative(_f(x), self.scale, self.shift)


_JOINS = ("offset", "scale")


class ContinuousAdaptoSwelliGauss(Activation):
    """AdaptoSwelliGauss with its upper branch moved to meet the swish branch at ``alpha``.

    The study's variant, not the paper's. The paper's function (section 3.2)
    jumps at ``alpha``; here the upper branch ``u(x) = elliott(x) * scale *
    exp(-(x - shift)^2 / 2)`` is joined to ``swish(alpha)``:

    * ``join="offset"``: ``u(x) + (swish(alpha) - u(alpha))`` for ``x > alpha``,
      the branch's shape kept, its limit for large ``x`` moved from 0 to the
      offset;
    * ``join="scale"``: ``u(x) * swish(alpha) / u(alpha)`` for ``x > alpha``,
      the limit 0 kept (at ``alpha = 0``, where both branches are 0, the
      factor is its limit ``0.5 / (scale * exp(-shift^2 / 2))``).

    The value is continuous at ``alpha``; the derivative still jumps.

    Parameters
    ----------
    alpha, beta, scale, shift : float
        The paper's 0.14, 0.5, 0.5 and 0.25 (``scale > 0`` for ``join="scale"``).
    join : {'offset', 'scale'}

    Examples
    --------
    >>> f = ContinuousAdaptoSwelliGauss()
    >>> a = f.alpha
    >>> abs(float(f(np.nextafter(a, 1.0)) - f(a))) < 1e-15
    True
    """

    name = "adaptoswelligauss_continuous"
    active_range = (-2.0, 2.0)

    def __init__(self, alpha: float = _PAPER["alpha"], beta: float = _PAPER["beta"],
                 scale: float = _PAPER["scale"], shift: float = _PAPER["shift"],
                 join: str = "offset") -> None:
        where = "adaptoswelligauss_continuous"
        self.alpha = real(alpha, f"{where} alpha")
        self.beta = real(beta, f"{where} beta")
        self.shift = real(shift, f"{where} shift")
        self.join = choice(join, f"{where} join", _JOINS)
        if self.join == "scale":
            self.scale = positive(scale, f"{where} scale (join='scale')")
        else:
            self.scale = real(scale, f"{where} scale")
        lower = float(_swish(np.array([self.alpha]), self.beta)[0])
        upper = float(_eg(np.array([self.alpha]), self.scale, self.shift)[0])
        self._offset, self._factor = 0.0, 1.0
        if self.join == "offset":
            self._offset = lower - upper
        elif self.alpha == 0.0:
            self._factor = 0.5 / (self.scale * np.exp(-self.shift ** 2 / 2.0))
        else:  # u(alpha) and swish(alpha) share the sign of alpha, and u(alpha) != 0
            self._factor = lower / upper

    def hyperparameters(self) -> dict:
        return {"alpha": self.alpha, "beta": self.beta, "scale": self.scale, "shift": self.shift,
                "join": self.join}

    def __call__(self, x: Any) -> np.ndarray:
        x = _f(x)
        upper = self._factor * _eg(x, self.scale, self.shift) + self._offset
        return np.where(x <= self.alpha, _swish(x, self.beta), upper)

    def derivative(self, x: Any) -> np.ndarray:
        x = _f(x)
        upper = self._factor * _eg_derivative(x, self.scale, self.shift)
        return np.where(x <= self.alpha, _swish_derivative(x, self.beta), upper)


#: Named AdaptoSwelliGauss variants of the ablation, the authors' code
#: (:ref:`methods-ags-as-coded`).
ADAPTOSWELLIGAUSS_VARIANTS: dict[str, dict[str, Any]] = {
    "adaptoswelligauss": {},
    "adaptoswelligauss_median": {"threshold": "median"},
    "adaptoswelligauss_beta014": {"beta": 0.14},
    "adaptoswelligauss_index": {"evaluate_at": "index"},
    "adaptoswelligauss_as_coded": {"threshold": "median", "beta": 0.14, "evaluate_at": "index"},
}


# --- the registry -----------------------------------------------------------------------------
#: An activation as the API accepts it: a registered name, an instance, or a subclass.
ActivationLike = Union[str, Activation, type]

# name -> a class, an instance, or a factory (the named variants)
_REGISTRY: dict = {}
# an activation's own name (Activation.name) -> its class, to rebuild one from its config()
_CLASSES: dict = {}


def _same_definition(old: Any, new: Any) -> bool:
    # Re-running a notebook cell defines the class again: same module and name, a new object.
    if isinstance(old, type) and isinstance(new, type):
        return (old.__module__, old.__qualname__) == (new.__module__, new.__qualname__)
    if isinstance(old, Activation) and isinstance(new, Activation):
        return _same_definition(type(old), type(new)) and old.config() == new.config()
    return False


def _check_methods(cls: type[Activation]) -> None:
    own_forward = cls.forward is not Activation.forward
    missing = [m for m in ("__call__", "derivative") if getattr(cls, m) is getattr(Activation, m)]
    if missing and not own_forward:
        raise InputError(f"activation class {cls.__name__} must define {' and '.join(missing)}"
                         "(x); see help(uavstudy.prediction.Activation)")


def register_activation(name: str, activation: Any = None, *, replace: bool = False) -> Any:
    """Make an activation known by ``name`` to :func:`get_activation`, the grids and the CLI.

    Parameters
    ----------
    name : str
        A new name: letters, digits and underscores, starting with a letter
        (``'linear'`` is the baseline's label and cannot be taken).
    activation : Activation subclass or instance, optional
        A class is instantiated with the keyword arguments given to
        :func:`get_activation`; an instance is returned as it is. Without it,
        ``register_activation(name)`` is a class decorator.
    replace : bool
        Replace an activation already registered under ``name``. Registering
        the same definition again (a notebook cell run twice) needs no
        ``replace``.

    Returns
    -------
    The activation registered (so that the decorator form returns the class).

    Examples
    --------
    >>> class Softsign(Activation):
    ...     def __call__(self, x):
    ...         return x / (1 + abs(x))
    ...     def derivative(self, x):
    ...         return 1 / (1 + abs(x)) ** 2
    >>> _ = register_activation("softsign", Softsign)
    >>> get_activation("softsign")
    Softsign()
    >>> register_activation("tanh", Softsign)
    Traceback (most recent call last):
    ...
    uavstudy._checks.InputError: activation 'tanh' is already registered; pass replace=True to \
replace it
    """
    if activation is None:
        return functools.partial(register_activation, name, replace=replace)
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        raise InputError(f"an activation name must be letters, digits and underscores, starting "
                         f"with a letter, got {name!r}")
    if name in RESERVED_NAMES:
        raise InputError(f"{name!r} is the label of the least-squares baseline; choose another "
                         "activation name")
    if isinstance(activation, type) and issubclass(activation, Activation):
        cls = activation
    elif isinstance(activation, Activation):
        cls = type(activation)
    else:
        raise InputError(f"register_activation needs an Activation subclass or instance, got "
                         f"{type(activation).__name__}")
    _check_methods(cls)
    old = _REGISTRY.get(name)
    if old is not None and not replace and not _same_definition(old, activation):
        raise InputError(f"activation {name!r} is already registered; pass replace=True to "
                         "replace it")
    _REGISTRY[name] = activation
    _CLASSES[cls.name] = cls
    return activation


def activation_names() -> tuple:
    """Every registered name: the paper's eight, the coded variants, the parts, then yours.

    Examples
    --------
    >>> activation_names()[:3]
    ('sigmoid', 'tanh', 'relu')
    """
    return tuple(_REGISTRY)


def get_activation(name: ActivationLike, **hyperparameters: Any) -> Activation:
    """The activation called ``name``, with optional hyperparameters.

    Parameters
    ----------
    name : str, Activation or Activation subclass
        A name of :func:`activation_names`; an instance is returned as it is;
        a subclass is instantiated.
    **hyperparameters
        Keyword arguments of the activation's class (e.g. ``beta`` for swish).

    Returns
    -------
    Activation

    Examples
    --------
    >>> get_activation("swish", beta=1.0)
    Swish(beta=1.0)
    >>> get_activation("adaptoswelligauss_as_coded").elementwise
    False
    """
    if isinstance(name, Activation):
        if hyperparameters:
            raise InputError("hyperparameters apply only to an activation given by name or class")
        _check_methods(type(name))
        return name
    if isinstance(name, type) and issubclass(name, Activation):
        _check_methods(name)
        return _instantiate(name, name.__name__, hyperparameters)
    if not isinstance(name, str):
        raise InputError(f"activation must be a registered name or an Activation instance, got "
                         f"{type(name).__name__}")
    entry = _REGISTRY.get(name)
    if entry is None:
        raise InputError(f"unknown activation {name!r}; valid: {', '.join(_REGISTRY)} "
                         "(or register_activation)")
    if isinstance(entry, Activation):
        if hyperparameters:
            raise InputError(f"activation {name!r} was registered as an instance; hyperparameters "
                             "apply only to an activation registered as a class")
        return entry
    return _instantiate(entry, name, hyperparameters)


def _instantiate(factory: Callable[..., Activation], name: str,
                 hyperparameters: Mapping[str, Any]) -> Activation:
    try:
        return factory(**hyperparameters)
    except TypeError as exc:
        detail = str(exc).splitlines()[0] if str(exc) else "bad arguments"
        raise InputError(f"cannot make activation {name!r} with hyperparameter(s) "
                         f"{', '.join(sorted(hyperparameters)) or '(none)'}: {detail}") from None


def activation_from_config(config: Mapping[str, Any]) -> Activation:
    """The activation a :meth:`Activation.config` record describes (e.g. read from a file).

    Its class must be registered (under any name) in this session.

    Examples
    --------
    >>> activation_from_config({"name": "swish", "beta": 1.0})
    Swish(beta=1.0)
    """
    if not isinstance(config, Mapping) or not isinstance(config.get("name"), str):
        raise InputError(f"an activation config must be a dict with a 'name', got {config!r}")
    params = {k: v for k, v in config.items() if k != "name"}
    cls = _CLASSES.get(config["name"])
    if cls is None:
        raise InputError(f"activation {config['name']!r} is not registered in this session; "
                         f"define its class and call register_activation({config['name']!r}, ...)")
    return _instantiate(cls, config["name"], params)


def _register_built_ins() -> None:
    paper: tuple[type[Activation], ...] = (Sigmoid, Tanh, ReLU, LeakyReLU, Swish, Maxout, Elliott,
                                           AdaptoSwelliGauss)
    for cls in paper:
        register_activation(cls.name, cls)
    for name, options in ADAPTOSWELLIGAUSS_VARIANTS.items():
        if options:  # the authors' coded variants: AdaptoSwelliGauss with options
            _REGISTRY[name] = functools.partial(AdaptoSwelliGauss, **options)
    for cls in (ElliottGauss, ContinuousAdaptoSwelliGauss):
        register_activation(cls.name, cls)


_register_built_ins()
