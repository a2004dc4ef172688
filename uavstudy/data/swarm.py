"""Sampling the swarm's waypoints and generating its trajectories (paper section 4; :ref:`methods-data-dataset`).

The authors' ``main.m`` / ``Input_generation.m``: start x, y ~ U[10, 50],
start z = 0; destination x, y ~ U[200, 300], destination z = 0; the
intermediate waypoint's x, y are the mean of start and destination, its z
~ U[30, 40] (the maximum altitude of the paper, section 4). The waypoints
are reached at t = 0, 100 and 200 s and the path is sampled 201 times.
"""
from __future__ import annotations

import numbers
from typing import Any, Sequence

import numpy as np

from .._checks import InputError, as_rng, choice, positive_int, real
from .minjerk import minimum_jerk_trajectory
from .trajectory_set import TrajectorySet

__all__ = ["GENERATORS", "RANGE_RULES", "range_rule", "sample_waypoints", "generate_swarm",
           "swarm_memory"]

GENERATORS = ("minjerk", "flight")
#: How the pad and goal areas follow the number of UAVs (:func:`~uavstudy.data.range_rule`).
RANGE_RULES = ("paper", "constant_density")
#: The swarm size whose density ``constant_density`` keeps: the paper's 500 UAVs.
DENSITY_REFERENCE_UAVS = 500

DEFAULT_START_RANGE = (10.0, 50.0)
DEFAULT_DESTINATION_RANGE = (200.0, 300.0)
DEFAULT_ALTITUDE_RANGE = (30.0, 40.0)
DEFAULT_TIME_POINTS = (0.0, 100.0, 200.0)
DEFAULT_N_SAMPLES = 201


def _range(value: Any, name: str) -> tuple[float, float]:
    try:
        lo, hi = (real(v, name) for v in value)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{name} must be a pair (low, high) of finite numbers, "
                         f"got {value!r}") from None
    if not lo <= hi:
        raise InputError(f"{name} must be a pair (low, high) with low <= high, "
                         f"got ({lo:g}, {hi:g})")
    return lo, hi


def range_rule(n_uavs: int, ranges: str = "paper",
               start_range: Sequence[float] = DEFAULT_START_RANGE,
               destination_range: Sequence[float] = DEFAULT_DESTINATION_RANGE
               ) -> tuple[tuple[float, float], tuple[float, float]]:
    """The start and destination ranges of ``n_uavs`` UAVs under a range rule.

    Beyond the paper, which has 500 UAVs only (section 4). ``"paper"`` keeps
    the given areas whatever the count, so the density of pads and goals
    grows with ``n``. ``"constant_density"`` widens each horizontal range by
    ``k = sqrt(n / 500)`` from its low end, ``(lo, lo + k (hi - lo))``: the
    square areas then hold as many UAVs per square metre as the paper's 500
    do. The altitude range is never scaled.

    Parameters
    ----------
    n_uavs : int
    ranges : {'paper', 'constant_density'}
    start_range, destination_range : (float, float)
        The areas at 500 UAVs (default: the paper's).

    Returns
    -------
    (start_range, destination_range)

    Examples
    --------
    >>> range_rule(2000, "constant_density")
    ((10.0, 90.0), (200.0, 400.0))
    >>> range_rule(2000)
    ((10.0, 50.0), (200.0, 300.0))
    """
    n_uavs = positive_int(n_uavs, "n_uavs")
    rule = _rule(ranges)
    s_lo, s_hi = _range(start_range, "start_range")
    d_lo, d_hi = _range(destination_range, "destination_range")
    if rule == "paper":
        return (s_lo, s_hi), (d_lo, d_hi)
    k = float(np.sqrt(n_uavs / DENSITY_REFERENCE_UAVS))
    return (s_lo, s_lo + k * (s_hi - s_lo)), (d_lo, d_lo + k * (d_hi - d_lo))


def _rule(ranges: Any) -> str:
    """The range rule, with the command line's spelling (``constant-density``) accepted."""
    if isinstance(ranges, str):
        ranges = ranges.replace("-", "_")
    return choice(ranges, "ranges", RANGE_RULES)


def sample_waypoints(n_uavs: int, rng: int | np.random.Generator | None,
                     start_range: Sequence[float] = DEFAULT_START_RANGE,
                     destination_range: Sequence[float] = DEFAULT_DESTINATION_RANGE,
                     altitude_range: Sequence[float] = DEFAULT_ALTITUDE_RANGE) -> np.ndarray:
    """Draw each UAV's [start, intermediate, destination] as the authors do.

    Parameters
    ----------
    n_uavs : int
        Number of UAVs (>= 1).
    rng : int, numpy.random.Generator or None
        Source of randomness (an int seeds ``numpy.random.default_rng``); draws
        are start (x, y), destination (x, y), then altitude.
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
    rng = as_rng(rng)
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


def swarm_memory(n_uavs: int, n_samples: int = DEFAULT_N_SAMPLES,
                 generator: str = "minjerk") -> int:
    """Bytes that generating a swarm of this size needs at least.

    ``minjerk``: the positions (one copy); ``flight``: the simulation's
    states, references and gusts besides them (seven copies). ``tracemalloc``
    measures 1.14 and 7.3 copies at 1000 to 3000 UAVs.
    """
    copies = 1 if generator == "minjerk" else 7
    return copies * int(n_uavs) * int(n_samples) * 3 * 8


def _streams(seed: Any) -> tuple[np.random.Generator, np.random.Generator, int | None]:
    """The waypoint and flight streams of a seed, and the seed to record (None: not an int)."""
    if isinstance(seed, numbers.Integral) and not isinstance(seed, bool):
        seed = positive_int(seed, "seed", minimum=0)
        waypoint_seq, flight_seq = np.random.SeedSequence(seed).spawn(2)
        return np.random.default_rng(waypoint_seq), np.random.default_rng(flight_seq), seed
    if isinstance(seed, np.random.Generator):
        waypoint_rng, flight_rng = seed.spawn(2)
        return waypoint_rng, flight_rng, None
    if seed is None:
        waypoint_seq, flight_seq = np.random.SeedSequence().spawn(2)
        return np.random.default_rng(waypoint_seq), np.random.default_rng(flight_seq), None
    raise InputError(f"seed must be an integer >= 0, a numpy.random.Generator or None, "
                     f"got {seed!r}")


def generate_swarm(n_uavs: int = 500, seed: int | np.random.Generator | None = 0,
                   generator: str = "minjerk", *,
                   start_range: Sequence[float] = DEFAULT_START_RANGE,
                   destination_range: Sequence[float] = DEFAULT_DESTINATION_RANGE,
                   altitude_range: Sequence[float] = DEFAULT_ALTITUDE_RANGE,
                   time_points: Sequence[float] = DEFAULT_TIME_POINTS,
                   n_samples: int = DEFAULT_N_SAMPLES,
                   ranges: str = "paper", pads: Any = None, destinations: Any = None,
                   **flight_parameters: Any) -> TrajectorySet:
    """Generate the study's swarm dataset.

    Implements the dataset of the paper, section 4 (paper section 4; :ref:`methods-data-dataset`). The same
    ``seed`` gives the same waypoints for both generators and the same bytes.

    Parameters
    ----------
    n_uavs : int
        Number of UAVs (paper: 500).
    seed : int, numpy.random.Generator or None
        An int (>= 0) seeds ``numpy.random.SeedSequence``, whose two children
        draw the waypoints and the flight's gusts and noise: the same int gives
        the same bytes. A Generator gives two children of its own
        (``Generator.spawn``: a fresh ``default_rng(s)`` gives the swarm of
        ``seed=s``, and each further call a new one); None fresh entropy. Only an int is recorded in
        the metadata (``seed``; otherwise None).
    generator : {'minjerk', 'flight'}
        ``minjerk``: MATLAB ``minjerkpolytraj`` through the waypoints (the
        authors' pipeline). ``flight``: the closed-loop multirotor simulation
        of :func:`uavstudy.data.flight.simulate_flight` tracking the same path.
    start_range, destination_range, altitude_range : (float, float)
        See :func:`sample_waypoints`. Under ``ranges="constant_density"`` the
        start and destination ranges are those of 500 UAVs, widened.
    time_points : sequence of float
        Times of the start, intermediate and destination waypoints, seconds.
    n_samples : int
        Samples per trajectory (paper: 201).
    ranges : {'paper', 'constant_density'}
        How the areas follow ``n_uavs`` (beyond the paper; :func:`~uavstudy.data.range_rule`):
        ``paper`` (the default) keeps them, so density grows with the count;
        ``constant_density`` widens the horizontal ranges by sqrt(n / 500).
        The default leaves the metadata as it was; the other rule is
        recorded in it (``ranges``), beside the ranges it drew from.
    pads : str, Path or array_like (k, 2), optional
        Take-off pads a practitioner lays out (beyond the paper;
        :mod:`uavstudy.data.layout`): ``"grid:SPACING"``, a CSV file of pad
        ``x, y`` or the pads themselves, at least one per UAV. The
        destinations and altitudes are drawn as without them (the same
        seed gives the same ones), and each destination gets a pad by the
        matching of smallest total distance; the start waypoints are the
        pads and the intermediate ones the means of pad and destination.
        Recorded in the metadata (``pads``, ``pad_assignment``). Default: the
        paper's random pads.
    destinations : str, Path or array_like (k, 2), optional
        Landing pads laid out the same way (a grid is centred on the
        destination area), at least one per UAV: each drawn destination
        moves to one of them by the matching of smallest total distance, and
        the take-off pads are matched to those. Recorded as
        ``destinations``. Default: the paper's random destinations.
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
    from .._version import package_version

    n_uavs = positive_int(n_uavs, "n_uavs")
    if isinstance(seed, numbers.Integral) and not isinstance(seed, bool):
        positive_int(seed, "seed", minimum=0)
    generator = choice(generator, "generator", GENERATORS)
    n_samples = positive_int(n_samples, "n_samples", minimum=2)
    rule = _rule(ranges)
    start_range, destination_range = range_rule(n_uavs, rule, start_range, destination_range)
    tp = np.asarray([real(t, "time_points") for t in time_points])
    if tp.size != 3:
        raise InputError(f"time_points must hold 3 times (start, intermediate, destination), "
                         f"got {tp.size}")
    if generator == "minjerk" and flight_parameters:
        raise InputError(f"flight parameters ({', '.join(sorted(flight_parameters))}) "
                         "apply only to generator 'flight'")
    if generator == "flight":
        from .flight import flight_parameters as _flight_parameters

        params = _flight_parameters(**flight_parameters)
    from .._memory import require_memory

    require_memory(swarm_memory(n_uavs, n_samples, generator),
                   f"generate_swarm: {n_uavs} UAVs x {n_samples} samples ({generator})",
                   "use fewer UAVs or samples")
    waypoint_rng, flight_rng, seed = _streams(seed)
    waypoints = sample_waypoints(n_uavs, waypoint_rng, start_range, destination_range,
                                 altitude_range)
    layout = landing = None
    if destinations is not None:
        from .layout import assign_pads, pad_layout

        dest_xy, landing = pad_layout(destinations, n_uavs, destination_range)
        try:
            waypoints[:, 2, :2] = dest_xy[assign_pads(waypoints[:, 2, :2], dest_xy)]
        except InputError as exc:
            raise InputError(f"destinations ({landing}): {exc}") from None
        waypoints[:, 1, :2] = 0.5 * (waypoints[:, 0, :2] + waypoints[:, 2, :2])
    if pads is not None:
        from .layout import assign_pads, pad_layout

        pad_xy, layout = pad_layout(pads, n_uavs, start_range)
        try:
            chosen = pad_xy[assign_pads(waypoints[:, 2, :2], pad_xy)]
        except InputError as exc:
            raise InputError(f"pads ({layout}): {exc}") from None
        waypoints[:, 0, :2] = chosen
        waypoints[:, 1, :2] = 0.5 * (chosen + waypoints[:, 2, :2])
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
        "uavstudy_version": package_version(),
    }
    if rule != "paper":  # the default's metadata (and so its bytes) stay as they were
        metadata["ranges"] = rule
    if landing is not None:
        metadata["destinations"] = landing
    if layout is not None:
        metadata["pads"] = layout
        metadata["pad_assignment"] = ("minimum total horizontal distance from pad to "
                                      "destination (scipy.optimize.linear_sum_assignment)")
    if generator == "minjerk":
        positions = reference
    else:
        from .flight import simulate_flight

        positions = simulate_flight(waypoints, tp, times, rng=flight_rng, **params)
        metadata["flight"] = params
    for arr in (positions, times, waypoints, tp):
        arr.setflags(write=False)  # the set takes them over without a copy
    return TrajectorySet(positions, times, waypoints, tp, metadata)
