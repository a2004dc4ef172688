"""How linear the trajectories are in their waypoints (Methods and decisions: :ref:`methods-prediction-baselines`).

With fixed waypoint times a ``minjerk`` trajectory is a polynomial whose
coefficients are linear in the waypoints, so every sampled position is an
exact linear function of them. This shapes the activation comparison of
chapter 2: a linear map fits ``minjerk`` data to rounding error.
"""
from __future__ import annotations

import numpy as np

from .trajectory_set import TrajectorySet

__all__ = ["linear_fit_residual"]


def linear_fit_residual(swarm: TrajectorySet, inputs: str = "all") -> dict:
    """Largest residual of the least-squares affine map from waypoints to positions.

    Parameters
    ----------
    swarm : TrajectorySet
    inputs : {'all', 'axis'}
        ``all``: every position from all nine waypoint values (plus a constant);
        ``axis``: each axis from its own three waypoint values, as chapter 2's
        networks see it.

    Returns
    -------
    dict
        ``{'x': float, 'y': float, 'z': float}``, the largest absolute in-sample
        residual in metres over all UAVs and samples.

    Examples
    --------
    >>> from uavstudy.data.swarm import generate_swarm
    >>> r = linear_fit_residual(generate_swarm(40, seed=0))
    >>> all(v < 1e-8 for v in r.values())
    True
    """
    from .._checks import choice

    choice(inputs, "inputs", ("all", "axis"))
    n = swarm.n_uavs
    out = {}
    for a, name in enumerate("xyz"):
        if inputs == "all":
            features = swarm.waypoints.reshape(n, -1)
        else:
            features = swarm.waypoints[:, :, a]
        A = np.column_stack([features, np.ones(n)])
        target = swarm.positions[:, :, a]
        coef, *_ = np.linalg.lstsq(A, target, rcond=None)
        out[name] = float(np.abs(A @ coef - target).max())
    return out
