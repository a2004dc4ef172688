"""The exact equivalent of MATLAB ``minjerkpolytraj`` with its default options.

MATLAB's ``minjerkpolytraj(waypoints, timePoints, numSamples)`` joins the
waypoints with one polynomial piece of order 8 (degree 7) per segment. Each
piece is the degree-7 Hermite polynomial fixed by position, velocity,
acceleration and jerk at its two ends. At the first and last waypoint the
velocity, acceleration and jerk are zero (MATLAB's default boundary
conditions); at each interior waypoint they are free, and take the values
that minimise the integral of squared jerk over the whole trajectory. The
result is sampled at ``linspace(timePoints[0], timePoints[-1], numSamples)``.

Because the times are fixed, every sample is a fixed linear combination of
the waypoints: :func:`minimum_jerk_basis` returns that matrix, and
:func:`minimum_jerk_trajectory` applies it. This is the data pipeline of the
authors' code (paper, section 4; :ref:`methods-data-minjerk`).

For comparison, :func:`rest_to_rest_quintic` is the classic minimum-jerk
curve of Flash and Hogan (1985) on every segment: the quintic that starts and
stops at rest (zero velocity and acceleration) at each waypoint. It is not
what ``minjerkpolytraj`` computes; :func:`jerk_cost` gives the integrated
squared jerk of either curve.
"""
from __future__ import annotations

from functools import lru_cache
from math import factorial
from typing import TYPE_CHECKING

import numpy as np

from .._checks import InputError, choice, finite_array, positive_int

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "minimum_jerk_basis",
    "minimum_jerk_trajectory",
    "minimum_jerk_pp_coefs",
    "rest_to_rest_quintic",
    "jerk_cost",
]

_DEGREE = 7
_N_COEF = _DEGREE + 1
_N_DERIV = 4  # position, velocity, acceleration, jerk
#: Flash and Hogan's rest-to-rest profile 10 tau^3 - 15 tau^4 + 6 tau^5, ascending powers.
_QUINTIC = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])
#: Its integrated squared jerk over [0, 1]: J = 720 (Delta x)^2 / T^5 on a segment.
_QUINTIC_COST = 720.0


def _hermite_inverse() -> np.ndarray:
    """Map end states (in local normalised time) to monomial coefficients on [0, 1]."""
    A = np.zeros((2 * _N_DERIV, _N_COEF))
    for d in range(_N_DERIV):
        A[d, d] = factorial(d)  # value of the d-th derivative at tau = 0
        for k in range(d, _N_COEF):
            A[_N_DERIV + d, k] = factorial(k) / factorial(k - d)  # at tau = 1
    return np.linalg.inv(A)


_HERMITE_INV = _hermite_inverse()


def _jerk_gram() -> np.ndarray:
    """Gram matrix of the third derivatives of the monomials on [0, 1]."""
    Q = np.zeros((_N_COEF, _N_COEF))
    for k in range(3, _N_COEF):
        for m in range(3, _N_COEF):
            ck = k * (k - 1) * (k - 2)
            cm = m * (m - 1) * (m - 2)
            Q[k, m] = ck * cm / (k + m - 5)
    return Q


_STATE_COST = _HERMITE_INV.T @ _jerk_gram() @ _HERMITE_INV  # cost of end states, tau-units


def _check_time_points(time_points: ArrayLike) -> np.ndarray:
    tp = finite_array(time_points, "time_points", ndim=1)
    if tp.size < 2:
        raise InputError(f"time_points must hold at least 2 values, got {tp.size}")
    if np.any(np.diff(tp) <= 0):
        raise InputError("time_points must be strictly increasing")
    return tp


@lru_cache(maxsize=32)
def _jerk_hessian(time_points: tuple) -> np.ndarray:
    """H of shape (4 n, 4 n): the integrated squared jerk is ``xi @ H @ xi``.

    ``xi`` stacks every waypoint's physical state (position, velocity,
    acceleration, jerk), waypoint by waypoint.
    """
    tp = np.asarray(time_points)
    n_state = _N_DERIV * tp.size
    H = np.zeros((n_state, n_state))
    for s, T in enumerate(np.diff(tp)):
        scale = np.tile(T ** np.arange(_N_DERIV), 2)  # physical state -> tau-units
        idx = np.arange(_N_DERIV * s, _N_DERIV * (s + 2))
        H[np.ix_(idx, idx)] += (scale[:, None] * _STATE_COST * scale[None, :]) / T**5
    H.setflags(write=False)
    return H


@lru_cache(maxsize=32)
def _state_map(time_points: tuple) -> np.ndarray:
    """Return M of shape (4 * n_waypoints, n_waypoints): all waypoint states from positions."""
    tp = np.asarray(time_points)
    n_wp = tp.size
    n_state = _N_DERIV * n_wp
    H = _jerk_hessian(time_points)
    position = _N_DERIV * np.arange(n_wp)
    free = np.array([_N_DERIV * w + d for w in range(1, n_wp - 1) for d in (1, 2, 3)], dtype=int)
    M = np.zeros((n_state, n_wp))
    M[position, np.arange(n_wp)] = 1.0
    if free.size:
        M[free] = -np.linalg.solve(H[np.ix_(free, free)], H[np.ix_(free, position)])
    return M


@lru_cache(maxsize=32)
def _basis(time_points: tuple, sample_times: tuple, derivative: int) -> np.ndarray:
    tp = np.asarray(time_points)
    t = np.asarray(sample_times)
    M = _state_map(time_points)
    B = np.zeros((t.size, tp.size))
    segment = np.clip(np.searchsorted(tp, t, side="right") - 1, 0, tp.size - 2)
    powers = np.arange(_N_COEF)
    for s in np.unique(segment):
        sel = segment == s
        T = tp[s + 1] - tp[s]
        tau = (t[sel] - tp[s]) / T
        scale = np.tile(T ** np.arange(_N_DERIV), 2)
        coef = _HERMITE_INV @ (scale[:, None] * M[_N_DERIV * s:_N_DERIV * (s + 2)])  # (8, n_wp)
        k = powers[derivative:]
        falling = np.array([factorial(j) / factorial(j - derivative) for j in k])
        V = falling * tau[:, None] ** (k - derivative)
        B[sel] = V @ coef[derivative:] / T**derivative
    B.setflags(write=False)
    return B


def minimum_jerk_basis(time_points: ArrayLike, sample_times: ArrayLike,
                       derivative: int = 0) -> np.ndarray:
    """Linear map from waypoint positions to sampled positions (or derivatives).

    Implements the ``minjerkpolytraj`` pipeline of the paper's dataset (section 4).

    Parameters
    ----------
    time_points : array_like, shape (n_waypoints,)
        Strictly increasing waypoint times, seconds.
    sample_times : array_like, shape (n_samples,)
        Times to evaluate, within ``[time_points[0], time_points[-1]]``.
    derivative : int, optional
        0 position, 1 velocity, 2 acceleration, 3 jerk.

    Returns
    -------
    numpy.ndarray, shape (n_samples, n_waypoints)
        ``B`` with ``q = B @ waypoints`` for each spatial dimension.

    Examples
    --------
    >>> B = minimum_jerk_basis([0, 100, 200], [0, 50, 100, 200])
    >>> B.shape
    (4, 3)
    >>> bool(np.allclose(B.sum(axis=1), 1.0))  # a constant path stays constant
    True
    """
    tp = _check_time_points(time_points)
    t = finite_array(sample_times, "sample_times", ndim=1)
    if t.min() < tp[0] or t.max() > tp[-1]:
        raise InputError(f"sample_times must lie in [{tp[0]:g}, {tp[-1]:g}]")
    derivative = positive_int(derivative, "derivative", minimum=0, maximum=3)
    return _basis(tuple(tp.tolist()), tuple(t.tolist()), derivative)


def minimum_jerk_trajectory(waypoints: ArrayLike, time_points: ArrayLike, n_samples: int,
                            derivative: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """MATLAB ``minjerkpolytraj(waypoints.T, time_points, n_samples)`` with default options.

    Implements the trajectory generator of the paper's dataset (section 4;
    :ref:`methods-data-minjerk`).

    Parameters
    ----------
    waypoints : array_like, shape (n_waypoints, dim) or (n_uavs, n_waypoints, dim)
        Waypoint positions; a leading UAV axis generates many trajectories at once.
    time_points : array_like, shape (n_waypoints,)
        Strictly increasing waypoint times, seconds.
    n_samples : int
        Number of samples, evenly spaced from the first to the last time point (>= 2).
    derivative : int, optional
        0 positions (default), 1 velocities, 2 accelerations, 3 jerks.

    Returns
    -------
    positions : numpy.ndarray, shape (n_samples, dim) or (n_uavs, n_samples, dim)
    times : numpy.ndarray, shape (n_samples,)

    Examples
    --------
    >>> q, t = minimum_jerk_trajectory([[0, 0], [5, 2], [10, 0]], [0, 100, 200], 201)
    >>> q.shape, float(t[-1])
    ((201, 2), 200.0)
    >>> bool(np.allclose(q[[0, 100, 200]], [[0, 0], [5, 2], [10, 0]]))
    True
    """
    tp = _check_time_points(time_points)
    wp = finite_array(waypoints, "waypoints")
    if wp.ndim not in (2, 3) or wp.shape[-2] != tp.size:
        raise InputError(
            f"waypoints must have shape (n_waypoints={tp.size}, dim) or "
            f"(n_uavs, {tp.size}, dim), got {wp.shape}"
        )
    n_samples = positive_int(n_samples, "n_samples", minimum=2)
    times = np.linspace(tp[0], tp[-1], n_samples)
    B = minimum_jerk_basis(tp, times, derivative)
    return np.matmul(B, wp), times


def minimum_jerk_pp_coefs(waypoints: ArrayLike, time_points: ArrayLike) -> np.ndarray:
    """Piecewise-polynomial coefficients in MATLAB ``pp`` layout.

    Parameters
    ----------
    waypoints : array_like, shape (n_waypoints, dim)
    time_points : array_like, shape (n_waypoints,)

    Returns
    -------
    numpy.ndarray, shape (dim * n_segments, 8)
        Row ``s * dim + d`` holds segment ``s``, dimension ``d``, in descending
        powers of local time ``t - time_points[s]``, as ``pp.coefs`` does.
    """
    tp = _check_time_points(time_points)
    wp = finite_array(waypoints, "waypoints", shape=(tp.size, None))
    M = _state_map(tuple(tp.tolist()))
    rows = []
    for s, T in enumerate(np.diff(tp)):
        scale = np.tile(T ** np.arange(_N_DERIV), 2)
        block = M[_N_DERIV * s:_N_DERIV * (s + 2)]
        coef_tau = _HERMITE_INV @ (scale[:, None] * block) @ wp  # (8, dim)
        coef_t = coef_tau / T ** np.arange(_N_COEF)[:, None]
        rows.append(coef_t[::-1].T)
    return np.concatenate(rows, axis=0)


def _check_waypoints(waypoints: ArrayLike, tp: np.ndarray) -> np.ndarray:
    wp = finite_array(waypoints, "waypoints")
    if wp.ndim not in (2, 3) or wp.shape[-2] != tp.size:
        raise InputError(
            f"waypoints must have shape (n_waypoints={tp.size}, dim) or "
            f"(n_uavs, {tp.size}, dim), got {wp.shape}"
        )
    return wp


def rest_to_rest_quintic(waypoints: ArrayLike, time_points: ArrayLike, n_samples: int,
                         derivative: int = 0) -> tuple[np.ndarray, np.ndarray]:
    r"""Flash and Hogan's minimum-jerk curve, at rest at every waypoint.

    On each segment, of duration :math:`T`, from :math:`w_s` to :math:`w_{s+1}`:
    :math:`p(t) = w_s + (w_{s+1} - w_s)(10\tau^3 - 15\tau^4 + 6\tau^5)`,
    :math:`\tau = (t - t_s)/T`: the quintic that minimises the integrated squared
    jerk between two points with zero velocity and acceleration at both ends
    (Flash and Hogan 1985). The UAV stops at every waypoint. Chapter 1 sets it
    beside the ``minjerkpolytraj`` curve of the paper's dataset (section 4).

    Parameters
    ----------
    waypoints : array_like, shape (n_waypoints, dim) or (n_uavs, n_waypoints, dim)
        Waypoint positions.
    time_points : array_like, shape (n_waypoints,)
        Strictly increasing waypoint times, seconds.
    n_samples : int
        Number of samples, evenly spaced from the first to the last time point (>= 2).
    derivative : int, optional
        0 positions (default), 1 velocities, 2 accelerations, 3 jerks. A sample
        at an interior waypoint belongs to the segment that starts there, as in
        :func:`minimum_jerk_trajectory`.

    Returns
    -------
    positions : numpy.ndarray, shape (n_samples, dim) or (n_uavs, n_samples, dim)
    times : numpy.ndarray, shape (n_samples,)

    Examples
    --------
    >>> q, t = rest_to_rest_quintic([[0.0], [10.0], [0.0]], [0, 100, 200], 5)
    >>> q[:, 0].tolist()  # at 50 s: halfway in time and in distance
    [0.0, 5.0, 10.0, 5.0, 0.0]
    >>> v, _ = rest_to_rest_quintic([[0.0], [10.0], [0.0]], [0, 100, 200], 5, derivative=1)
    >>> bool(v[2, 0] == 0)  # at rest on the waypoint
    True
    """
    tp = _check_time_points(time_points)
    wp = _check_waypoints(waypoints, tp)
    n_samples = positive_int(n_samples, "n_samples", minimum=2)
    derivative = positive_int(derivative, "derivative", minimum=0, maximum=3)
    times = np.linspace(tp[0], tp[-1], n_samples)
    segment = np.clip(np.searchsorted(tp, times, side="right") - 1, 0, tp.size - 2)
    T = np.diff(tp)[segment]
    tau = (times - tp[segment]) / T
    profile = np.polynomial.Polynomial(_QUINTIC).deriv(derivative)(tau) / T**derivative
    start = wp[..., segment, :]
    out = profile[:, None] * (wp[..., segment + 1, :] - start)
    if derivative == 0:
        out = out + start
    return out, times


def jerk_cost(waypoints: ArrayLike, time_points: ArrayLike,
              curve: str = "minjerk") -> np.ndarray:
    r"""The integrated squared jerk :math:`J = \int \dddot p(t)^2 \, dt` of a curve, per axis.

    Exact, in closed form. ``minjerk``, the ``minjerkpolytraj`` curve of the
    paper's dataset (section 4): :math:`J = \xi^\top H \xi`, with :math:`\xi`
    every waypoint's position, velocity, acceleration and jerk and :math:`H`
    the jerk cost of the degree-7 Hermite pieces. ``quintic``
    (:func:`rest_to_rest_quintic`): :math:`J = \sum_s 720 (w_{s+1} - w_s)^2 / T_s^5`.

    Parameters
    ----------
    waypoints : array_like, shape (n_waypoints, dim) or (n_uavs, n_waypoints, dim)
        Waypoint positions, metres.
    time_points : array_like, shape (n_waypoints,)
        Strictly increasing waypoint times, seconds.
    curve : {'minjerk', 'quintic'}
        Which curve through the waypoints.

    Returns
    -------
    numpy.ndarray, shape (dim,) or (n_uavs, dim)
        :math:`J`, in m^2/s^5.

    Examples
    --------
    >>> float(jerk_cost([[0.0], [1.0]], [0, 1], curve="quintic")[0])
    720.0
    >>> round(float(jerk_cost([[0.0], [1.0]], [0, 1])[0]), 6)  # jerk 0 at the ends costs more
    1120.0
    """
    tp = _check_time_points(time_points)
    wp = _check_waypoints(waypoints, tp)
    curve = choice(curve, "curve", ("minjerk", "quintic"))
    if curve == "quintic":
        T = np.diff(tp)[:, None]
        return (_QUINTIC_COST * np.diff(wp, axis=-2) ** 2 / T**5).sum(axis=-2)
    key = tuple(tp.tolist())
    xi = np.matmul(_state_map(key), wp)  # (..., 4 n_waypoints, dim)
    return np.einsum("...id,ij,...jd->...d", xi, _jerk_hessian(key), xi)
