"""The hidden-layer activation functions of the paper, each with its derivative.

Paper, sections 3.1 (the standard activations) and 3.2 (AdaptoSwelliGauss);
SPEC section 2. Every activation is an object with

* ``forward(n)``: the layer's output ``a`` and the derivative ``da/dn`` for a
  matrix ``n`` of net inputs, shape ``(n_pieces * n_units, n_samples)``
  (MATLAB's layout: one row per neuron, one column per sample);
* ``__call__(x)``: the function applied to an array of net inputs;
* ``derivative(x)``: its derivative;
* ``active_range``: the interval where the function changes appreciably, used
  by the Nguyen-Widrow initialisation exactly as MATLAB's ``initnw`` uses a
  transfer function's active input range.

Hyperparameters are keyword arguments with the paper's defaults (section 4.1:
beta 0.5, alpha 0.14, scale 0.5, shift 0.25). :func:`get_activation` is the
registry by name; :data:`ACTIVATIONS` lists the eight of Tables 5-7.

Maxout is a layer, not an elementwise function: each hidden unit owns ``k``
affine pieces (``k = 2`` by default) and outputs their maximum, so the layer
has ``k`` times as many net inputs as units.

AdaptoSwelliGauss is discontinuous at ``x = alpha`` (the swish branch gives
0.0724 there, the Elliott-Gaussian branch 0.0610 with the default
hyperparameters): its derivative is defined piecewise, branch by branch, and
the jump is ignored, as a Jacobian-based trainer must. The authors' MATLAB
file ``AdaptoSwelliGauss.m`` differs from the paper in three ways, each
available here as an option and together as named variants (SPEC section 2):

* ``threshold="median"``: switch at ``median(median(n))`` (MATLAB: the median
  over samples of each sample's median over neurons) instead of ``alpha``;
* ``beta=0.14``: the sigmoid inside swish is ``1 / (1 + exp(-0.14 x))``;
* ``evaluate_at="index"``: the sigmoid and the Gaussian are evaluated at the
  element's 1-based, column-major linear index ``i`` instead of its value.

The two "as coded" options that look at the whole matrix (median, index) make
the function depend on the batch it is applied to; such activations have
``elementwise = False`` and the trainer evaluates them on the whole data set
at once, in sample order, as MATLAB does.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError, choice, positive_int, real

__all__ = [
    "ACTIVATIONS",
    "ADAPTOSWELLIGAUSS_VARIANTS",
    "Activation",
    "AdaptoSwelliGauss",
    "Elliott",
    "LeakyReLU",
    "Maxout",
    "ReLU",
    "Sigmoid",
    "Swish",
    "Tanh",
    "activation_names",
    "get_activation",
]

#: The eight activations of the paper's Tables 5-7, in the paper's order.
ACTIVATIONS = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
               "adaptoswelligauss")


def _sigmoid(x):
    # Split by sign so that exp never overflows.
    out = np.empty_like(x)
    pos = x >= 0
    out[pos] = 1.0 / (1.0 + np.exp(-x[pos]))
    ex = np.exp(x[~pos])
    out[~pos] = ex / (1.0 + ex)
    return out


class Activation:
    """Base class: an elementwise activation with ``value`` and ``derivative``.

    Subclasses implement ``_value(x)`` and ``_derivative(x)`` on float arrays.
    """

    name = "activation"
    #: MATLAB's active input range of the matching transfer function (initnw).
    active_range = (-2.0, 2.0)
    #: Affine pieces per hidden unit (maxout: k; every other activation: 1).
    pieces = 1
    #: False when the value depends on the whole matrix, not only each element.
    elementwise = True

    def hyperparameters(self) -> dict:
        """The activation's hyperparameters, as keyword arguments."""
        return {}

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return self._value(np.atleast_1d(x)).reshape(x.shape)

    def derivative(self, x):
        """Derivative of the activation with respect to its net input."""
        x = np.asarray(x, dtype=float)
        return self._derivative(np.atleast_1d(x)).reshape(x.shape)

    def forward(self, n, derivative: bool = True):
        """Layer output and ``da/dn`` for net inputs ``n`` of shape (units * pieces, samples).

        Returns
        -------
        a : numpy.ndarray, shape (units, samples)
        dadn : numpy.ndarray, shape (units * pieces, samples), or None
            ``dadn[r, q]`` is the derivative of unit ``r // pieces``'s output
            with respect to net input ``r`` for sample ``q`` (None when
            ``derivative`` is False).
        """
        return self._value(n), (self._derivative(n) if derivative else None)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.hyperparameters().items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.hyperparameters() == other.hyperparameters()

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(sorted(self.hyperparameters().items()))))


class Sigmoid(Activation):
    """Logistic sigmoid ``1 / (1 + exp(-x))`` (paper eq. 1; MATLAB ``logsig``).

    Examples
    --------
    >>> float(Sigmoid()(0.0))
    0.5
    """

    name = "sigmoid"
    active_range = (-4.0, 4.0)  # logsig's active input range

    def _value(self, x):
        return _sigmoid(x)

    def _derivative(self, x):
        s = _sigmoid(x)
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

    def _value(self, x):
        return np.tanh(x)

    def _derivative(self, x):
        return 1.0 - np.tanh(x) ** 2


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

    def _value(self, x):
        return np.maximum(x, 0.0)

    def _derivative(self, x):
        return (x > 0).astype(float)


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

    def __init__(self, a: float = 0.01):
        self.a = real(a, "leaky_relu a", minimum=0.0, maximum=1.0)
        if self.a == 1.0:
            raise InputError("leaky_relu a must be a finite number in [0, 1), got 1")

    def hyperparameters(self):
        return {"a": self.a}

    def _value(self, x):
        return np.where(x > 0, x, self.a * x)

    def _derivative(self, x):
        return np.where(x > 0, 1.0, self.a)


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

    def __init__(self, beta: float = 0.5):
        self.beta = real(beta, "swish beta")

    def hyperparameters(self):
        return {"beta": self.beta}

    def _value(self, x):
        return x * _sigmoid(self.beta * x)

    def _derivative(self, x):
        s = _sigmoid(self.beta * x)
        return s + self.beta * x * s * (1.0 - s)


class Elliott(Activation):
    """Elliott activation ``x / (1 + |x|)`` (paper eq. 7; MATLAB ``elliotsig``).

    Examples
    --------
    >>> float(Elliott()(1.0))
    0.5
    """

    name = "elliott"
    active_range = (-2.0, 2.0)

    def _value(self, x):
        return x / (1.0 + np.abs(x))

    def _derivative(self, x):
        return 1.0 / (1.0 + np.abs(x)) ** 2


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

    def __init__(self, k: int = 2):
        self.k = positive_int(k, "maxout k", minimum=2)

    @property
    def pieces(self) -> int:  # noqa: D401 - attribute-like
        """Affine pieces per unit."""
        return self.k

    def hyperparameters(self):
        return {"k": self.k}

    def forward(self, n, derivative: bool = True):
        n = np.asarray(n, dtype=float)
        if n.shape[0] % self.k:
            raise InputError(f"maxout needs k = {self.k} net inputs per unit, got {n.shape[0]} rows")
        units = n.shape[0] // self.k
        pieces = n.reshape(units, self.k, -1)
        win = np.argmax(pieces, axis=1)
        a = np.take_along_axis(pieces, win[:, None, :], axis=1)[:, 0, :]
        if not derivative:
            return a, None
        dadn = np.zeros_like(pieces)
        np.put_along_axis(dadn, win[:, None, :], 1.0, axis=1)
        return a, dadn.reshape(n.shape)

    def __call__(self, x):
        """Maxout of an array whose first axis holds the ``k`` pieces."""
        x = np.asarray(x, dtype=float)
        return np.max(x, axis=0)

    def derivative(self, x):
        """One-hot of the winning piece along the first axis."""
        x = np.asarray(x, dtype=float)
        win = np.argmax(x, axis=0)
        out = np.zeros_like(x)
        np.put_along_axis(out, win[None], 1.0, axis=0)
        return out


class AdaptoSwelliGauss(Activation):
    """AdaptoSwelliGauss, the paper's novel activation (section 3.2, eq. 8).

    ``swish(x)`` if ``x <= alpha``, else
    ``elliott(x) * scale * exp(-(x - shift)^2 / 2)``, where
    ``swish(x) = x * sigmoid(beta x)`` (SPEC section 2; the Gaussian's form is
    the authors' ``AdaptoSwelliGauss.m``).

    The function jumps at ``alpha`` (the branches do not meet) and tends to 0
    for large ``x``, so it is neither smooth nor unbounded above, contrary to
    the paper's description. The derivative is the derivative of the branch
    each element is on; the jump is ignored.

    Parameters
    ----------
    alpha, beta, scale, shift : float
        The paper's 0.14, 0.5, 0.5 and 0.25.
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

    def __init__(self, alpha: float = 0.14, beta: float = 0.5, scale: float = 0.5,
                 shift: float = 0.25, threshold: str = "alpha", evaluate_at: str = "value"):
        self.alpha = real(alpha, "adaptoswelligauss alpha")
        self.beta = real(beta, "adaptoswelligauss beta")
        self.scale = real(scale, "adaptoswelligauss scale")
        self.shift = real(shift, "adaptoswelligauss shift")
        self.threshold = choice(threshold, "adaptoswelligauss threshold", ("alpha", "median"))
        self.evaluate_at = choice(evaluate_at, "adaptoswelligauss evaluate_at", ("value", "index"))
        self.elementwise = self.threshold == "alpha" and self.evaluate_at == "value"

    def hyperparameters(self):
        return {"alpha": self.alpha, "beta": self.beta, "scale": self.scale, "shift": self.shift,
                "threshold": self.threshold, "evaluate_at": self.evaluate_at}

    def _switch(self, n):
        if self.threshold == "alpha":
            return self.alpha
        m = n.reshape(n.shape[0], -1) if n.ndim > 1 else n.reshape(-1, 1)
        # MATLAB median(median(n)): per column (sample) over rows, then over columns.
        return float(np.median(np.median(m, axis=0)))

    def _argument(self, n):
        if self.evaluate_at == "value":
            return n
        m = n.reshape(n.shape[0], -1) if n.ndim > 1 else n.reshape(-1, 1)
        index = np.arange(1, m.size + 1, dtype=float).reshape(m.shape, order="F")
        return index.reshape(n.shape)

    def _parts(self, n):
        low = n <= self._switch(n)
        u = self._argument(n)
        s = _sigmoid(self.beta * u)
        g = self.scale * np.exp(-((u - self.shift) ** 2) / 2.0)
        return low, u, s, g

    def _value(self, n):
        low, _, s, g = self._parts(n)
        return np.where(low, n * s, n / (1.0 + np.abs(n)) * g)

    def _derivative(self, n):
        low, u, s, g = self._parts(n)
        if self.evaluate_at == "value":
            d_swish = s + self.beta * n * s * (1.0 - s)
            d_gauss = -(n - self.shift) * g
        else:  # sigmoid and Gaussian depend on the index, not on n
            d_swish = s
            d_gauss = 0.0
        d_high = g / (1.0 + np.abs(n)) ** 2 + n / (1.0 + np.abs(n)) * d_gauss
        return np.where(low, d_swish, d_high)


#: Named AdaptoSwelliGauss variants for the ablation (SPEC section 2).
ADAPTOSWELLIGAUSS_VARIANTS = {
    "adaptoswelligauss": {},
    "adaptoswelligauss_median": {"threshold": "median"},
    "adaptoswelligauss_beta014": {"beta": 0.14},
    "adaptoswelligauss_index": {"evaluate_at": "index"},
    "adaptoswelligauss_as_coded": {"threshold": "median", "beta": 0.14, "evaluate_at": "index"},
}

_CLASSES = {
    "sigmoid": Sigmoid,
    "tanh": Tanh,
    "relu": ReLU,
    "leaky_relu": LeakyReLU,
    "swish": Swish,
    "maxout": Maxout,
    "elliott": Elliott,
}


def activation_names() -> tuple:
    """Every name :func:`get_activation` accepts: the eight, then the variants."""
    return ACTIVATIONS + tuple(k for k in ADAPTOSWELLIGAUSS_VARIANTS if k != "adaptoswelligauss")


def get_activation(name, **hyperparameters) -> Activation:
    """The activation called ``name``, with optional hyperparameters.

    Parameters
    ----------
    name : str or Activation
        One of :func:`activation_names`; an :class:`Activation` is returned as is.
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
            raise InputError("hyperparameters apply only to an activation given by name")
        return name
    name = choice(name, "activation", activation_names())
    try:
        if name in ADAPTOSWELLIGAUSS_VARIANTS:
            return AdaptoSwelliGauss(**{**ADAPTOSWELLIGAUSS_VARIANTS[name], **hyperparameters})
        return _CLASSES[name](**hyperparameters)
    except TypeError:
        raise InputError(f"unknown hyperparameter(s) {', '.join(sorted(hyperparameters))} "
                         f"for activation {name!r}") from None
