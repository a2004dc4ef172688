"""Shape measures of an activation: the paper's claims about AdaptoSwelliGauss, by computation.

Paper, section 3.2 ("unbounded above and bounded below ... smooth ...
non-monotonic"); :ref:`methods-ags-definition`. Chapter 3 checks each claim with these:

* :func:`branch_jump`: the jump of the value and of the derivative at a point;
* :func:`shape_properties`: largest and smallest values on a grid, the values
  far out, and whether the function is monotonic;
* :func:`batch_dependence`: whether an element's output depends on anything
  but its own net input (the authors' median and index variants do);
* :func:`derivative_error`: a new activation's ``derivative`` against central
  differences of its ``__call__``, the check to run before training with it.
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from .._checks import InputError, as_rng, finite_array, real
from .activations import Activation, ActivationLike, get_activation

__all__ = ["batch_dependence", "branch_jump", "derivative_error", "shape_properties"]


def _elementwise(activation: ActivationLike, what: str) -> Activation:
    f = get_activation(activation)
    if not f.elementwise or f.pieces != 1:
        raise InputError(f"{what} needs an elementwise activation of one net input, got {f.name!r}")
    return f


def branch_jump(activation: ActivationLike, at: float) -> dict:
    """The jump of the value and of the derivative of ``activation`` at ``at``.

    Evaluated at ``at`` and at the next float above it (the paper's function
    switches branches between the two).

    Returns
    -------
    dict
        ``left``, ``right`` (values), ``jump = right - left``, ``left_slope``,
        ``right_slope`` (derivatives), ``slope_jump``.

    Examples
    --------
    >>> j = branch_jump("adaptoswelligauss", 0.14)
    >>> round(j["jump"], 4)
    -0.0114
    """
    f = _elementwise(activation, "branch_jump")
    at = real(at, "at")
    x = np.array([at, np.nextafter(at, np.inf)])
    v, d = f(x), f.derivative(x)
    return {"left": float(v[0]), "right": float(v[1]), "jump": float(v[1] - v[0]),
            "left_slope": float(d[0]), "right_slope": float(d[1]),
            "slope_jump": float(d[1] - d[0])}


def shape_properties(activation: ActivationLike, x: Any = None,
                     far: Sequence[float] = (1e3, 1e6)) -> dict:
    """Largest and smallest values, far-field values and monotonicity of an activation.

    Parameters
    ----------
    activation : str or Activation
        Elementwise, of one net input.
    x : array_like, optional
        Grid for the extremes and the monotonicity (default: 200,001 points on
        [-20, 20]).
    far : (float, float)
        Points at which to read the values for large ``|x|`` (both signs).

    Returns
    -------
    dict
        ``max``, ``argmax``, ``min``, ``argmin`` on the grid; ``far_plus`` and
        ``far_minus`` (values at ``+far`` and ``-far``); ``increases`` and
        ``decreases`` (some step of the grid goes up / down by more than 1e-12);
        ``monotonic`` (not both).

    Examples
    --------
    >>> p = shape_properties("swish")
    >>> p["monotonic"], round(p["min"], 3)
    (False, -0.557)
    """
    f = _elementwise(activation, "shape_properties")
    x = np.linspace(-20.0, 20.0, 200_001) if x is None else finite_array(x, "x", ndim=1)
    if x.size < 2:
        raise InputError(f"the grid x needs >= 2 points, got {x.size}")
    far_points = np.asarray([real(v, "each far point", minimum=0.0, strict_minimum=True)
                             for v in far])
    x = np.sort(x)
    v = f(x)
    step = np.diff(v)
    up, down = bool(np.any(step > 1e-12)), bool(np.any(step < -1e-12))
    return {"max": float(v.max()), "argmax": float(x[np.argmax(v)]), "min": float(v.min()),
            "argmin": float(x[np.argmin(v)]), "far_plus": f(far_points).tolist(),
            "far_minus": f(-far_points).tolist(), "increases": up, "decreases": down,
            "monotonic": not (up and down)}


def batch_dependence(activation: ActivationLike, n: Any, rng: Any = None) -> dict:
    """Does an element's output depend on anything but its own net input?

    Two tests on a net-input matrix ``n`` (neurons x samples, MATLAB's layout):
    the columns (samples) are shuffled, and the first quarter of the columns is
    evaluated on its own. An elementwise function gives the same outputs
    either way; the authors' index variant changes under the shuffle (the
    output depends on the element's position), the median variant under the
    subset (the switch depends on the other samples).

    Parameters
    ----------
    activation : str or Activation
    n : array_like, shape (neurons, samples)
    rng : int, numpy.random.Generator or None
        Source of the shuffle.

    Returns
    -------
    dict
        ``shuffled``: largest ``|f(n[:, p]) - f(n)[:, p]|``; ``subset``:
        largest ``|f(n[:, :q]) - f(n)[:, :q]|``; ``changed_shuffled`` and
        ``changed_subset``: the fractions of elements whose output changed.

    Examples
    --------
    >>> n = np.random.default_rng(0).normal(size=(15, 40))
    >>> batch_dependence("adaptoswelligauss", n)["shuffled"]
    0.0
    """
    f = get_activation(activation)
    n = finite_array(n, "n", ndim=2)
    if n.shape[1] < 4:
        raise InputError(f"the net-input matrix n needs >= 4 columns (samples), got {n.shape[1]}")
    gen = as_rng(rng)
    whole = f.forward(n, derivative=False)[0]
    p = gen.permutation(n.shape[1])
    shuffled = f.forward(n[:, p], derivative=False)[0] - whole[:, p]
    q = n.shape[1] // 4
    subset = f.forward(n[:, :q], derivative=False)[0] - whole[:, :q]
    return {"shuffled": float(np.abs(shuffled).max()), "subset": float(np.abs(subset).max()),
            "changed_shuffled": float(np.mean(shuffled != 0)),
            "changed_subset": float(np.mean(subset != 0))}


def derivative_error(activation: ActivationLike, x: Any = None, h: float = 1e-6) -> float:
    """Largest difference between ``derivative(x)`` and a central difference of ``f``.

    The difference is relative to ``max(1, |derivative|)`` and taken on a grid
    (default: 2,001 points on [-5, 5]) at points where no kink or jump lies
    within ``h``: a value near ``1e-8`` means the derivative is right; a value
    near 1 means it is not. Run it on a new activation before training: the
    Levenberg-Marquardt step trusts ``derivative`` as given.

    Parameters
    ----------
    activation : str or Activation
        Elementwise, of one net input.
    x : array_like, optional
        Points to check.
    h : float
        Step of the central difference.

    Returns
    -------
    float

    Examples
    --------
    >>> derivative_error("tanh") < 1e-8
    True
    """
    f = _elementwise(activation, "derivative_error")
    x = np.linspace(-5.0, 5.0, 2001) if x is None else finite_array(x, "x", ndim=1)
    h = real(h, "h", minimum=0.0, strict_minimum=True)
    fd = (f(x + h) - f(x - h)) / (2.0 * h)
    # A kink or jump between x - h and x + h shows as a one-sided slope that differs from the
    # central one; such points say nothing about the derivative formula and are skipped.
    right = (f(x + h) - f(x)) / h
    left = (f(x) - f(x - h)) / h
    smooth = np.abs(right - left) <= 1e-3 * np.maximum(1.0, np.abs(fd))
    if not smooth.any():
        raise InputError("derivative_error found no smooth point on the grid x")
    d = np.asarray(f.derivative(x), dtype=float)
    err = np.abs(d - fd)[smooth] / np.maximum(1.0, np.abs(d[smooth]))
    return float(err.max())
