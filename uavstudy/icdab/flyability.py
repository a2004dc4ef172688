"""Can the avoided paths be flown? Their speeds and accelerations against the flight model's limits.

Beyond the paper. The limits are those of chapter 1's closed-loop multirotor
(:data:`uavstudy.data.flight.FLIGHT_DEFAULTS`): the autopilot never commands a
ground speed above ``max_horizontal_speed`` nor a climb or descent rate above
``max_vertical_speed``, and its thrust-vector geometry bounds the accelerations:

* horizontal: :math:`|a_{xy}| \\le g \\tan\\alpha_{max}` (level flight at the tilt limit);
* climbing: :math:`a_z \\le (T_{max}/m) \\cos\\alpha_{max} - g`;
* descending: :math:`a_z \\ge 0.1 g - g` (the autopilot keeps 0.1 g of vertical force).

A path is given at its samples. Between two samples a waypoint follower flies
the straight segment, so a segment's velocity is the difference of its ends
over the sample period, and the acceleration at a sample is the change of the
segment velocity across it over the period (the acceleration of the smoothest
path through three consecutive samples). A path is *flyable* when every segment
speed and every such acceleration is within the limits.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .._checks import finite_array
from ..data import as_trajectories

__all__ = [
    "LIMIT_NAMES",
    "flight_limits",
    "flyability",
    "path_kinematics",
]

#: The limits, in the order reported.
LIMIT_NAMES = ("horizontal_speed", "vertical_speed", "horizontal_acceleration",
               "climb_acceleration", "descent_acceleration")


def flight_limits(**overrides) -> dict:
    """The speed and acceleration limits of the flight model, m/s and m/s^2.

    Parameters
    ----------
    **overrides
        Overrides of :data:`uavstudy.data.flight.FLIGHT_DEFAULTS`.

    Returns
    -------
    dict
        ``horizontal_speed``, ``vertical_speed``, ``horizontal_acceleration``,
        ``climb_acceleration``, ``descent_acceleration`` (all > 0).

    Examples
    --------
    >>> {k: round(v, 2) for k, v in flight_limits().items()}  # doctest: +NORMALIZE_WHITESPACE
    {'horizontal_speed': 5.0, 'vertical_speed': 2.0, 'horizontal_acceleration': 5.66,
     'climb_acceleration': 7.18, 'descent_acceleration': 8.83}
    """
    from ..data.flight import _MIN_VERTICAL_FORCE, GRAVITY, flight_parameters

    p = flight_parameters(**overrides)
    tilt = math.radians(p["max_tilt_deg"])
    return {
        "horizontal_speed": p["max_horizontal_speed"],
        "vertical_speed": p["max_vertical_speed"],
        "horizontal_acceleration": GRAVITY * math.tan(tilt),
        "climb_acceleration": GRAVITY * (p["thrust_to_weight"] * math.cos(tilt) - 1.0),
        "descent_acceleration": GRAVITY * (1.0 - _MIN_VERTICAL_FORCE),
    }


def path_kinematics(data, times=None) -> pd.DataFrame:
    """The largest segment speeds and sample accelerations of every UAV's sampled path.

    Parameters
    ----------
    data : TrajectorySet, path or array_like, shape (n_uavs, n_samples, 3)
    times : array_like, optional
        Sample times of a bare array (see :func:`uavstudy.data.as_trajectories`).

    Returns
    -------
    pandas.DataFrame
        One row per UAV: ``horizontal_speed``, ``vertical_speed`` (largest
        absolute climb or descent rate), ``horizontal_acceleration``,
        ``climb_acceleration`` (largest upward), ``descent_acceleration``
        (largest downward, as a positive number), in m/s and m/s^2.

    Examples
    --------
    >>> p = np.zeros((1, 4, 3)); p[0, :, 2] = [0.0, 1.0, 3.0, 3.0]
    >>> path_kinematics(p, times=[0.0, 1.0, 2.0, 3.0]).iloc[0].tolist()
    [0.0, 2.0, 0.0, 1.0, 2.0]
    """
    ts = as_trajectories(data, times=times)
    pos = ts.positions
    dt = np.diff(ts.times)
    vel = np.diff(pos, axis=1) / dt[None, :, None]  # (n, s - 1, 3): each segment's velocity
    out = {"horizontal_speed": np.hypot(vel[..., 0], vel[..., 1]).max(axis=1),
           "vertical_speed": np.abs(vel[..., 2]).max(axis=1)}
    if pos.shape[1] >= 3:
        mid = 0.5 * (dt[1:] + dt[:-1])
        acc = np.diff(vel, axis=1) / mid[None, :, None]
        out["horizontal_acceleration"] = np.hypot(acc[..., 0], acc[..., 1]).max(axis=1)
        out["climb_acceleration"] = np.maximum(acc[..., 2].max(axis=1), 0.0)
        out["descent_acceleration"] = np.maximum(-acc[..., 2].min(axis=1), 0.0)
    else:
        for name in LIMIT_NAMES[2:]:
            out[name] = np.zeros(pos.shape[0])
    frame = pd.DataFrame(out, columns=list(LIMIT_NAMES))
    frame.index.name = "uav"
    return frame


def flyability(data, times=None, limits: dict | None = None) -> dict:
    """Which UAVs' paths break the flight model's limits, and by how much.

    Parameters
    ----------
    data : TrajectorySet, path or array_like
    times : array_like, optional
        Sample times of a bare array.
    limits : dict, optional
        As :func:`flight_limits` (default: the flight model's defaults).

    Returns
    -------
    dict
        ``kinematics`` (:func:`path_kinematics`), ``breaks`` (a boolean
        DataFrame, one column per limit), ``n_uavs``, ``n_unflyable`` (UAVs
        breaking at least one limit), ``share_unflyable``, ``worst`` (the
        largest value of each quantity over the swarm) and ``limits``.
    """
    lim = flight_limits() if limits is None else {k: float(limits[k]) for k in LIMIT_NAMES}
    finite_array(list(lim.values()), "limits")
    kin = path_kinematics(data, times)
    tol = 1e-9  # rounding of the finite differences never counts as a break
    breaks = pd.DataFrame({k: kin[k] > lim[k] * (1 + tol) for k in LIMIT_NAMES})
    bad = breaks.any(axis=1)
    return {"kinematics": kin, "breaks": breaks, "n_uavs": int(len(kin)),
            "n_unflyable": int(bad.sum()), "share_unflyable": float(bad.mean()),
            "worst": {k: float(kin[k].max()) for k in LIMIT_NAMES}, "limits": lim}
