"""One draw of the air: random streams, launch jitter and the shared gust (beyond the paper).

A *draw* is one mission in the envelope's air (:mod:`.envelopes`): every
UAV's launch error, local gust and navigation error, and the gust the whole
swarm shares. Its randomness comes from its flight seed alone, never from
the planner's search seed:

* ``numpy.random.SeedSequence(flight_seed)`` spawns two children: the first
  spawns one stream per UAV (UAV ``i``'s is child ``i``, whatever the swarm's
  size), the second is the shared gust's stream;
* UAV ``i``'s stream gives first one standard normal, its launch error (in
  units of the jitter), then one row of nine per navigation fix from its
  launch on: local gust (3), navigation noise (3), navigation bias (3). Row
  ``r`` is the same whatever the envelope and however long the flight, so
  two envelopes, or two planners, flown with one flight seed meet the same
  normals (common random numbers);
* a launch is executed at the autopilot's first step at or after the
  commanded time plus its error (a controller acts at its ticks): the flown
  launch is a whole number of 0.02 s steps.

Draw ``d`` of an acceptance test with flight seed ``S`` has flight seed
``S + d`` (:mod:`.acceptance`), so one draw can be flown again alone.
"""
from __future__ import annotations

import math

import numpy as np

from .._checks import InputError, positive_int

__all__ = ["air_streams", "flown_launch_ticks", "gauss_markov", "ticks_per_fix"]

#: Columns of a UAV's row of normals per fix: local gust, navigation noise, navigation bias.
NORMALS_PER_FIX = 9


def air_streams(flight_seed: int, n_uavs: int) -> tuple:
    """The draw's random streams: one per UAV and one for the shared gust (module notes).

    Examples
    --------
    >>> a, shared = air_streams(7, 3)
    >>> b, _ = air_streams(7, 10)
    >>> float(a[2].standard_normal()) == float(b[2].standard_normal())
    True
    """
    seed = positive_int(flight_seed, "flight_seed", minimum=0)
    n = positive_int(n_uavs, "n_uavs")
    uavs, shared = np.random.SeedSequence(seed).spawn(2)
    return [np.random.default_rng(s) for s in uavs.spawn(n)], np.random.default_rng(shared)


def ticks_per_fix(fix_rate_hz: float, time_step: float) -> int:
    """Autopilot steps per navigation fix; the step must divide the fix period.

    Examples
    --------
    >>> ticks_per_fix(10.0, 0.02)
    5
    """
    k = 1.0 / (float(fix_rate_hz) * float(time_step))
    near = round(k)
    if near < 1 or abs(k - near) > 1e-9 * k:
        raise InputError(f"fix_rate_hz {fix_rate_hz:g} must be the autopilot's "
                         f"{1 / time_step:g} Hz divided by a whole number")
    return int(near)


def flown_launch_ticks(launch_s, errors_s, time_step: float) -> np.ndarray:
    """The autopilot step at which each launch is flown: the first at or after launch + error.

    Examples
    --------
    >>> flown_launch_ticks([0.0, 1.0, 1.01], [0.0, -0.005, 0.0], 0.02).tolist()
    [0, 50, 51]
    """
    t = (np.asarray(launch_s, dtype=float) + np.asarray(errors_s, dtype=float)) / time_step
    return np.ceil(t - 1e-9).astype(np.int64)


def gauss_markov(normals: np.ndarray, sigma: float, a: float) -> np.ndarray:
    """A stationary first-order Gauss-Markov series from standard normals, along axis 0.

    ``x_0 = sigma n_0``, ``x_{k+1} = a x_k + sigma sqrt(1 - a^2) n_{k+1}``:
    the exact step of an Ornstein-Uhlenbeck process of standard deviation
    ``sigma`` sampled every ``-tau log a`` seconds.

    Examples
    --------
    >>> gauss_markov(np.array([[1.0], [0.0], [0.0]]), 2.0, 0.5).ravel().tolist()
    [2.0, 1.0, 0.5]
    """
    from scipy.signal import lfilter

    u = np.asarray(normals, dtype=float) * (sigma * math.sqrt(max(0.0, 1.0 - a * a)))
    if u.shape[0]:
        u[0] = sigma * np.asarray(normals, dtype=float)[0]
    return lfilter([1.0], [1.0, -a], u, axis=0)
