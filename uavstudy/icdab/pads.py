"""The floor under any avoidance: pairs that collide on their pads (beyond the paper).

A UAV's first and last samples are its take-off and landing points, which no
change of path moves. Two UAVs whose pads are closer than the distance
threshold collide there whatever avoidance does, so these pairs are a floor
under the paper's "collisions after avoidance" (its 41, or 47 in Table 9).

The study's pads are uniform in squares (chapter 1: start x, y in [10, 50],
destination x, y in [200, 300], z = 0 at both), so the expected number of such
pairs has a closed form: ``n (n - 1) / 2`` times the probability that two
independent uniform points of a square of side ``a`` lie closer than ``d``.
For ``r = d / a <= 1`` that probability is

.. math::  F(r) = \\pi r^2 - \\tfrac{8}{3} r^3 + \\tfrac{1}{2} r^4 ,

the integral of the product of the two triangular densities of
``|x_1 - x_2|`` and ``|y_1 - y_2|`` over the quarter disc; for
``1 < r <= sqrt(2)`` the same integral is evaluated by quadrature.
"""
from __future__ import annotations

import math

import numpy as np

from .._checks import positive, positive_int
from ..data import as_positions
from .._kernels.grid import _sq

__all__ = [
    "close_pair_probability",
    "expected_pad_pairs",
    "pad_pairs",
]


def close_pair_probability(distance: float, side: float) -> float:
    """P(two independent uniform points of a square of side ``side`` are closer than ``distance``).

    Parameters
    ----------
    distance : float
        ``d``, metres (> 0).
    side : float
        ``a``, metres (> 0).

    Returns
    -------
    float
        Exact for ``d <= a`` (closed form); by adaptive quadrature of the same
        integral for ``a < d < a sqrt(2)``; 1 beyond.

    Examples
    --------
    >>> round(close_pair_probability(1.0, 40.0), 7)
    0.001922
    >>> close_pair_probability(2.0, 1.0)
    1.0
    """
    d = positive(distance, "distance")
    a = positive(side, "side")
    r = d / a
    if r <= 1.0:
        return math.pi * r * r - 8.0 * r ** 3 / 3.0 + 0.5 * r ** 4
    if r >= math.sqrt(2.0):
        return 1.0
    from scipy.integrate import quad

    def inner(u):  # P(|dy| < sqrt(r^2 - u^2)) times the density of |dx| = u
        w = math.sqrt(max(r * r - u * u, 0.0))
        return 2.0 * (1.0 - u) * (1.0 if w >= 1.0 else 2.0 * w - w * w)

    kink = math.sqrt(r * r - 1.0)  # where sqrt(r^2 - u^2) drops below 1
    value = quad(inner, 0.0, kink)[0] + quad(inner, kink, 1.0)[0]
    return min(1.0, value)


def expected_pad_pairs(n_uavs: int, distance: float, side: float) -> float:
    """Expected pairs of ``n_uavs`` uniform pads (square of side ``side``) closer than ``distance``.

    Examples
    --------
    >>> round(expected_pad_pairs(500, 1.0, 40.0), 1)
    239.8
    """
    n = positive_int(n_uavs, "n_uavs")
    return n * (n - 1) / 2.0 * close_pair_probability(distance, side)


def pad_pairs(data, threshold: float) -> dict:
    """The pairs that collide at the fixed take-off and at the fixed landing samples.

    Parameters
    ----------
    data : TrajectorySet, path or array_like, shape (n_uavs, n_samples, 3)
    threshold : float
        Distance threshold, metres (> 0); the same strict test as detection.

    Returns
    -------
    dict
        ``takeoff`` and ``landing``: arrays of pairs ``(i, j)``, ``i < j``;
        ``either``: the pairs in at least one of them (sorted, unique).

    Examples
    --------
    >>> p = np.zeros((3, 4, 3)); p[1, :, 0] = 0.5; p[2, :, 0] = 9.0; p[2, -1, 0] = 0.2
    >>> {k: v.tolist() for k, v in pad_pairs(p, 1.0).items()}
    {'takeoff': [[0, 1]], 'landing': [[0, 1], [0, 2], [1, 2]], 'either': [[0, 1], [0, 2], [1, 2]]}
    """
    from scipy.spatial import cKDTree

    pos = as_positions(data)
    thr = positive(threshold, "threshold")
    out = {}
    for name, sample in (("takeoff", 0), ("landing", -1)):
        pts = pos[:, sample]
        cand = cKDTree(pts).query_pairs(r=thr, p=np.inf, output_type="ndarray")
        if cand.size:
            d = pts[cand[:, 1]] - pts[cand[:, 0]]
            cand = cand[_sq(d[:, 0], d[:, 1], d[:, 2]) < thr * thr]
            cand = np.sort(cand, axis=1)
            cand = cand[np.lexsort((cand[:, 1], cand[:, 0]))]
        out[name] = cand.reshape(-1, 2).astype(np.int64)
    both = np.concatenate([out["takeoff"], out["landing"]])
    out["either"] = np.unique(both, axis=0) if both.size else both.reshape(0, 2)
    return out
