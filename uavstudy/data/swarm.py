"""Sampling the swarm's waypoints and generating its trajectories (SPEC section 1).

The authors' ``main.m`` / ``Input_generation.m``: start x, y ~ U[10, 50],
start z = 0; destination x, y ~ U[200, 300], destination z = 0; the
intermediate waypoint's x, y are the mean of start and destination, its z
~ U[30, 40] (the maximum altitude of the paper, section 4). The waypoints
are reached at t = 0, 100 and 200 s and the path is sampled 201 times.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError, choice, positive_int, real
from .minjerk import minimum_jerk_trajectory
from .trajectory_set import TrajectorySet

__all__ = ["GENERATORS", "sample_waypoints", "generate_swarm"]

GENERATORS = ("minjerk", "flight")

DEFAULT_START_RANGE = (10.0, 50.0)
DEFAULT_DESTINATION_RANGE = (200.0, 300.0)
DEFAULT_ALTITUDE_RANGE = (30.0, 40.0)
DEFAULT_TIME_POINTS = (0.0, 100.0, 200.0)
DEFAULT_N_SAMPLES = 201


def _range(value, name):
    try:
        lo, hi = (real(v, name) for v in value)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{name} must be a pair (low, high) of finite numbers, got {value!r}") from None
    if not lo <= hi:
        raise InputError(f"{name} must be a pair (low, high) with low <= high, got ({lo:g}, {hi:g})")
    return lo, hi


def sample_waypoints(n_uavs: int, rng: np.random.Generator,
                     start_range=DEFAULT_START_RANGE,
                     destination_range=DEFAULT_DESTINATION_RANGE,
                     altitude_range=DEFAULT_ALTITUDE_RANGE) -> np.ndarray:
    """Draw each UAV's [start, intermediate, destination] as the authors do.

    Parameters
    ----------
    n_uavs : int
        Number of UAVs (>= 1).
    rng : numpy.random.Generator
        Source of randomness; draws are start (x, y), destination (x, y), then altitude.
    start_range, destination_range, altitude_range : (float, float)
        Uniform ranges of the start x, y, destination x, y and intermediate z, metres.

    Returns
    -------
    numpy.ndarray, shape (n_uavs, 3, 3)
        ``[uav, waypoint, axis]``.

    Examples
    --------
    >>> wp = sample_waypoints(4, np.random.default_rng(0))
    >>> wp.shape
    (4, 3, 3)
    >>> bool(np.allclose(wp[:, 1, :2], wp[:, [0, 2], :2].mean(axis=1)))
    True
    """
    n_uavs = positive_int(n_uavs, "n_uavs")
    s_lo, s_hi = _range(start_range, "start_range")
    d_lo, d_hi = _range(destination_range, "destination_range")
    a_lo, a_hi = _range(altitude_range, "altitude_range")
    start = rng.uniform(s_lo, s_hi, size=(n_uavs, 2))
    destination = rng.uniform(d_lo, d_hi, size=(n_uavs, 2))
    altitude = rng.uniform(a_lo, a_hi, size=n_uavs)
    wp = np.zeros((n_uavs, 3, 3))
    wp[:, 0, :2] = start
    wp[:, 2, :2] = destination
    wp[:, 1, :2] = 0.5 * (start + destination)
    wp[:, 1, 2] = altitude
    return wp


def generate_swarm(n_uavs: int = 500, seed: int = 0, generator: str = "minjerk", *,
                   start_range=DEFAULT_START_RANGE,
                   destination_range=DEFAULT_DESTINATION_RANGE,
                   altitude_range=DEFAULT_ALTITUDE_RANGE,
                   time_points=DEFAULT_TIME_POINTS,
                   n_samples: int = DEFAULT_N_SAMPLES,
                   **flight_parameters) -> TrajectorySet:
    """Generate the study's swarm dataset.

    Implements the dataset of the paper, section 4 (SPEC section 1). The same
    ``seed`` gives the same waypoints for both generators and the same bytes.

    Parameters
    ----------
    n_uavs : int
        Number of UAVs (paper: 500).
    seed : int
        Seed of ``numpy.random.default_rng`` (>= 0).
    generator : {'minjerk', 'flight'}
        ``minjerk``: MATLAB ``minjerkpolytraj`` through the waypoints (the
        authors' pipeline). ``flight``: the closed-loop multirotor simulation
        of :func:`uavstudy.data.flight.simulate_flight` tracking the same path.
    start_range, destination_range, altitude_range : (float, float)
        See :func:`sample_waypoints`.
    time_points : sequence of float
        Times of the start, intermediate and destination waypoints, seconds.
    n_samples : int
        Samples per trajectory (paper: 201).
    **flight_parameters
        Knobs of the flight model (``flight`` only); see
        :data:`uavstudy.data.flight.FLIGHT_DEFAULTS`.

    Returns
    -------
    TrajectorySet

    Examples
    --------
    >>> swarm = generate_swarm(10, seed=1)
    >>> swarm.positions.shape
    (10, 201, 3)
    """
    from .. import __version__

    n_uavs = positive_int(n_uavs, "n_uavs")
    seed = positive_int(seed, "seed", minimum=0)
    generator = choice(generator, "generator", GENERATORS)
    n_samples = positive_int(n_samples, "n_samples", minimum=2)
    tp = np.asarray([real(t, "time_points") for t in time_points])
    if tp.size != 3:
        raise InputError(f"time_points must hold 3 times (start, intermediate, destination), got {tp.size}")
    if generator == "minjerk" and flight_parameters:
        raise InputError(f"flight parameters ({', '.join(sorted(flight_parameters))}) "
                         "apply only to generator 'flight'")
    waypoint_seq, flight_seq = np.random.SeedSequence(seed).spawn(2)
    waypoints = sample_waypoints(n_uavs, np.random.default_rng(waypoint_seq),
                                 start_range, destination_range, altitude_range)
    reference, times = minimum_jerk_trajectory(waypoints, tp, n_samples)
    metadata = {
        "generator": generator,
        "seed": seed,
        "n_uavs": n_uavs,
        "n_samples": n_samples,
        "time_points": tp.tolist(),
        "start_range": list(map(float, start_range)),
        "destination_range": list(map(float, destination_range)),
        "altitude_range": list(map(float, altitude_range)),
        "uavstudy_version": __version__,
    }
    if generator == "minjerk":
        positions = reference
    else:
        from .flight import flight_parameters as _flight_parameters, simulate_flight

        params = _flight_parameters(**flight_parameters)
        positions = simulate_flight(waypoints, tp, times, rng=np.random.default_rng(flight_seq), **params)
        metadata["flight"] = params
    return TrajectorySet(positions, times, waypoints, tp, metadata)
