"""The avoided paths as flown: the closed-loop flight model tracks them (beyond the paper).

A path that avoidance changed is a reference for the autopilot, not a flight.
:func:`fly_schedule` gives every UAV's avoided path to chapter 1's closed-loop
multirotor (:func:`uavstudy.data.flight.track_path`: the straight segments
between samples, each at its velocity) and measures

* the *tracking error*: the distance between where the UAV is recorded and
  where its path says it should be, at the samples (largest and RMS, per UAV
  and over the swarm);
* whether the *separation still holds as flown*: detection in continuous
  time -- straight flight between the flown positions recorded at the same
  samples -- within each batch (its UAVs take off together), and over the
  whole schedule, each batch launched at its delay.

A check of the flown positions at the samples, with straight flight between
them, is what this measures; the flown path between two samples is smooth, not
straight, and at the flight model's defaults the recorded positions include its
2 cm position-sensor noise.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .swarm import as_swarm
from .batching import Batches
from .detection import _detect
from .timeline import sample_period, verify_schedule

__all__ = ["fly_schedule", "tracking_error"]


def fly_schedule(swarm: Any, batches: Batches, delay_s: float | None, *, rng: Any = 0,
                 **flight_params: float) -> dict:
    """Fly the paths of a take-off schedule and check them as flown.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path or array_like (n_uavs, n_samples, 3)
        The paths to fly (after avoidance), their clock and their safety
        parameters (:class:`~uavstudy.icdab.Swarm`).
    batches : Batches or sequence of sequences of int
        In launch order.
    delay_s : float or None
        Delay between consecutive batches, seconds (a whole number of
        samples); None checks the batches only.
    rng : int, numpy.random.Generator or None
        The gusts and the sensor noise (default 0).
    **flight_params
        Flight parameters (:func:`uavstudy.data.flight.flight_parameters`),
        e.g. ``wind_gust=0, sensor_noise=0`` for the deterministic loop.

    Returns
    -------
    dict
        ``flown`` (positions as flown, the paths' shape), ``error_max_m`` and
        ``error_rms_m`` (over every UAV and sample), ``error_max_per_uav_m``
        (shape (n_uavs,)), ``within_batch_pairs`` (conflicting pairs inside
        batches, in continuous time between the flown samples),
        ``within_batch_closest_m`` (their closest approach, or None),
        ``schedule_pairs`` (the same over the whole schedule at ``delay_s``;
        None without a delay) and ``checked`` (what was checked, in words).
    """
    from ..data.flight import track_path

    swarm = as_swarm(swarm)
    pos, t = swarm.positions, swarm.trajectories.times
    radius, thr = swarm.safety.collision_radius, swarm.threshold
    groups = batches.batches if isinstance(batches, Batches) else batches
    flown = track_path(pos, t, rng, **flight_params)
    track = tracking_error(pos, flown)
    within, closest = 0, np.inf
    for members in groups:
        members = np.asarray(members, dtype=np.int64)
        if members.size > 1:
            rep = _detect(flown[members], threshold=thr, radius=radius, time_model="linear")
            within += rep.n_pairs
            if rep.n_pairs:
                closest = min(closest, float(rep.closest_distances.min()))
    sched = None
    if delay_s is not None:
        m = delay_s / sample_period(t)
        sched = verify_schedule(swarm.with_positions(flown), groups, int(round(m)),
                                time_model="linear").n_pairs
    return {"flown": flown, **track, "within_batch_pairs": int(within),
            "within_batch_closest_m": None if not np.isfinite(closest) else closest,
            "schedule_pairs": sched,
            "checked": "in continuous time, for straight flight between the flown positions "
                       "recorded at the paths' samples"}


def tracking_error(planned: Any, flown: Any, in_air: Any = None) -> dict:
    """How far the flown positions stray from the planned ones, at the samples.

    Parameters
    ----------
    planned, flown : array_like, shape (n_uavs, n_samples, 3)
        The paths and the positions recorded as flown, metres.
    in_air : array_like of bool, shape (n_uavs, n_samples), optional
        The samples that count (default: all); a UAV with none counts 0.

    Returns
    -------
    dict
        ``error_max_m`` and ``error_rms_m`` (over every counted sample of
        every UAV) and ``error_max_per_uav_m`` (shape (n_uavs,)).

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); q = p.copy(); q[1, 2, 0] = 0.3
    >>> e = tracking_error(p, q)
    >>> e["error_max_m"], e["error_max_per_uav_m"].tolist()
    (0.3, [0.0, 0.3])
    """
    err = np.sqrt(((np.asarray(flown, dtype=float) - np.asarray(planned, dtype=float)) ** 2)
                  .sum(axis=-1))
    mask = np.ones(err.shape, dtype=bool) if in_air is None else np.asarray(in_air, dtype=bool)
    counted = np.where(mask, err, 0.0)
    n = int(mask.sum())
    return {"error_max_m": float(counted.max()) if n else 0.0,
            "error_rms_m": float(np.sqrt((counted ** 2).sum() / n)) if n else 0.0,
            "error_max_per_uav_m": counted.max(axis=1)}
