"""A take-off schedule: the batches launched one after another, on one clock (beyond the paper).

Batch ``b`` takes off at ``b * delta``: its UAVs fly their paths shifted by
that delay. :func:`schedule_positions` lays every UAV on one clock, and
:func:`verify_schedule` runs detection over all UAVs together; a schedule is
safe, in the time model of that detection, when it finds no collision at
all: "collision-free at the samples" (``time_model='samples'``, the paper's
rule) or "collision-free in continuous time, for straight flight between
samples" (``'linear'``, the default, see :mod:`uavstudy._kernels.continuous`). The search for
the smallest safe delay is :mod:`.schedule`.

What a UAV does outside its flight is a choice (``ground``):

* ``'absent'`` (default): a UAV is in the airspace only from its launch to its
  landing (brought to the pad at launch and cleared from it on landing), as
  in batched take-off, where a UAV on the ground is not a flight conflict. In
  continuous time an interval counts when both its ends are in the air.
* ``'present'``: before its launch it waits on the ground at its start point,
  after landing it stays at its destination, and its collision sphere counts
  there like anywhere else. Two UAVs of different batches whose start (or
  destination) points are closer than the threshold then always collide --
  one is on its pad when the other takes off next to it -- so no delay makes
  such a schedule safe. The study reports it beside the default.

Delays that are whole multiples of the sample period keep every UAV's samples
on one clock, so the shifted paths are checked at the samples they were given
at. A delay that is not a whole number of samples (``'linear'`` only: samples
of different batches are then never at the same time) is checked on the
merged breakpoints -- the union of all UAVs' sample times -- at which every
path is resampled; a path that is straight between its samples is the same
path resampled at extra points.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError, choice, finite_array, positive_int, real
from ..data import as_positions
from ..data.convert import Trajectories
from .swarm import as_swarm
from .batching import Batches
from .detection import _detect
from .report import CollisionReport
from .safety import DEFAULT_TIME_MODEL, TIME_MODELS
from .swarm import Swarm

__all__ = [
    "GROUND_RULES",
    "sample_period",
    "schedule_positions",
    "verify_schedule",
]

GROUND_RULES = ("present", "absent")


def sample_period(times) -> float:
    """The constant time step of ``times`` (raises InputError if not uniform)."""
    t = finite_array(times, "times", ndim=1)
    if t.size < 2:
        raise InputError("times must hold at least 2 samples")
    dt = np.diff(t)
    if np.any(dt <= 0) or not np.allclose(dt, dt[0], rtol=1e-9, atol=1e-12):
        raise InputError("times must be uniformly spaced to shift paths by whole samples")
    return float(dt[0])


def _batch_index(batches, n: int) -> np.ndarray:
    groups = batches.batches if isinstance(batches, Batches) else batches
    bidx = np.full(n, -1, dtype=np.int64)
    for b, members in enumerate(groups):
        members = np.asarray(members, dtype=np.int64).ravel()
        if members.size and (members.min() < 0 or members.max() >= n):
            raise InputError(f"batch {b} holds a UAV index outside [0, {n - 1}]")
        if np.any(bidx[members] >= 0) or np.unique(members).size != members.size:
            raise InputError("every UAV must be in exactly one batch")
        bidx[members] = b
    if np.any(bidx < 0):
        raise InputError(f"{int(np.count_nonzero(bidx < 0))} UAV(s) are in no batch")
    return bidx


def _delay(delay_samples, time_model: str):
    """A whole delay as an int; a fractional one (``'linear'`` only) as a float."""
    if time_model == "samples":
        return positive_int(delay_samples, "delay_samples", minimum=0)
    m = real(delay_samples, "delay_samples", minimum=0.0)
    return int(m) if m.is_integer() else m


def _merged_clock(n_samples: int, launches: np.ndarray) -> np.ndarray:
    """Every UAV's sample times on one clock (sample units), rounding twins merged."""
    t = np.unique((launches[:, None] + np.arange(n_samples)[None, :]).ravel())
    keep = np.r_[True, np.diff(t) > 1e-9 * max(1.0, float(t[-1]))]
    return t[keep]


def _resampled(pos: np.ndarray, bidx: np.ndarray, m: float, clock: np.ndarray, ground: str,
               airborne_only: bool = False):
    """Every path at the merged breakpoints: straight between its own samples."""
    n, s, _ = pos.shape
    out = np.empty((n, clock.size, 3))
    active = np.empty((n, clock.size), dtype=bool)
    for b in np.unique(bidx):
        members = np.flatnonzero(bidx == b)
        local = clock - b * m
        near = np.round(local)
        local = np.where(np.abs(local - near) < 1e-9, near, local)  # its own samples exactly
        inside = (local >= 0) & (local <= s - 1)
        if airborne_only:  # the take-off and landing segments left out
            inside = (local >= 1) & (local <= s - 2)
        at = np.clip(local, 0, s - 1)
        k = np.minimum(np.floor(at).astype(np.int64), s - 1)
        frac = np.where(k == s - 1, 0.0, at - k)[None, :, None]
        nxt = np.minimum(k + 1, s - 1)
        p = pos[members]
        out[members] = p[:, k] + frac * (p[:, nxt] - p[:, k])
        active[members] = inside if ground == "absent" else True
    return out, active


def schedule_positions(positions, batches, delay_samples, ground: str = "absent", *,
                       time_model: str = DEFAULT_TIME_MODEL, return_times: bool = False,
                       airborne_only: bool = False):
    """Every UAV on one clock, batch ``b`` launched ``b * delay_samples`` samples late.

    Parameters
    ----------
    positions : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
    batches : Batches or sequence of sequences of int
    delay_samples : int or float
        Delay between consecutive batches, in samples (>= 0). A whole number
        with ``time_model='samples'``; any with ``'linear'`` (the default),
        where a fractional delay resamples every path at the merged
        breakpoints.
    ground : {'present', 'absent'}
    time_model : {'linear', 'samples'}
    return_times : bool
        Also return the time of each column, in samples from the first
        take-off (``0, 1, 2, ...`` for a whole delay).
    airborne_only : bool
        A UAV is in the airspace from its second to its last-but-one sample
        only: its fixed take-off and landing samples (in continuous time, its
        take-off and landing segments) are left out, the study's sensitivity
        case without pad collisions. Needs ``ground='absent'``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray[, numpy.ndarray])
        Positions of shape ``(n_uavs, n_times, 3)`` (``n_times = n_samples +
        (n_batches - 1) * delay`` for a whole delay), the boolean mask of
        samples where each UAV is in the airspace and, with ``return_times``,
        the clock.

    Examples
    --------
    >>> p = np.zeros((2, 3, 3)); p[:, :, 0] = [0.0, 1.0, 2.0]
    >>> g, act = schedule_positions(p, [[0], [1]], 2, "present")
    >>> g[1, :, 0].tolist(), act[1].tolist()
    ([0.0, 0.0, 0.0, 1.0, 2.0], [True, True, True, True, True])
    >>> schedule_positions(p, [[0], [1]], 2)[1][1].tolist()
    [False, False, True, True, True]

    Half a sample late, on the merged breakpoints:

    >>> g, act, t = schedule_positions(p, [[0], [1]], 0.5, time_model="linear",
    ...                                return_times=True)
    >>> t.tolist(), g[1, :, 0].tolist()
    ([0.0, 0.5, 1.0, 1.5, 2.0, 2.5], [0.0, 0.0, 0.5, 1.0, 1.5, 2.0])
    >>> act[1].tolist()
    [False, True, True, True, True, True]
    """
    pos = positions.positions if isinstance(positions, Swarm) else as_positions(positions)
    n, s, _ = pos.shape
    time_model = choice(time_model, "time_model", TIME_MODELS)
    m = _delay(delay_samples, time_model)
    ground = choice(ground, "ground", GROUND_RULES)
    airborne_only = _airborne(airborne_only, ground)
    bidx = _batch_index(batches, n)
    if isinstance(m, float):
        clock = _merged_clock(s, np.arange(int(bidx.max()) + 1) * m)
        out, active = _resampled(pos, bidx, m, clock, ground, airborne_only)
        return (out, active, clock) if return_times else (out, active)
    total = s + int(bidx.max()) * m
    launch = bidx * m
    idx = np.arange(total)[None, :] - launch[:, None]  # local sample of each UAV
    active = (idx >= 1) & (idx < s - 1) if airborne_only else (idx >= 0) & (idx < s)
    local = np.clip(idx, 0, s - 1)
    out = np.take_along_axis(pos, local[:, :, None], axis=1)
    if ground == "present":
        active = np.ones_like(active)
    return (out, active, np.arange(total, dtype=float)) if return_times else (out, active)


def verify_schedule(swarm: Swarm | Trajectories, batches, delay_samples, *,
                    ground: str = "absent", method: str = "fast",
                    time_model: str = DEFAULT_TIME_MODEL,
                    airborne_only: bool = False) -> CollisionReport:
    """Detection over all UAVs of a schedule together: the schedule's safety check.

    Every statement that a schedule is safe is checked here, from its launch
    times and its paths alone, by one detection over the whole schedule.

    Parameters
    ----------
    swarm : Swarm, TrajectorySet, path, or array_like, shape (n_uavs, n_samples, 3)
        The paths as flown (after avoidance) and their safety parameters.
    batches : Batches or sequence of sequences of int
    delay_samples : int or float
        Delay between consecutive batches, in samples; fractional only with
        ``time_model='linear'`` (checked on the merged breakpoints).
    ground : {'present', 'absent'}
    method : str
        As :func:`detect_collisions`.
    time_model : {'linear', 'samples'}
        In continuous time for straight flight between samples (the default,
        :mod:`.safety`), or at the samples (the paper's rule).
    airborne_only : bool
        Leave every UAV's fixed take-off and landing samples out (see
        :func:`schedule_positions`).

    Returns
    -------
    CollisionReport
        Its events' samples (or intervals) are on the schedule's clock
        (sample 0 = first take-off); its times are seconds from the first
        take-off where the swarm's clock is known (uniform), else samples.
    """
    swarm = as_swarm(swarm)
    g, active, clock = schedule_positions(swarm.positions, batches, delay_samples, ground,
                                          time_model=time_model, return_times=True,
                                          airborne_only=airborne_only)
    if swarm.times is not None:
        clock = clock * sample_period(swarm.times)
    return _detect(g, threshold=swarm.threshold, radius=swarm.safety.collision_radius,
                   active=None if ground == "present" else active, method=method,
                   time_model=time_model, times=clock)


def _airborne(airborne_only, ground: str) -> bool:
    """``airborne_only`` as a bool; it needs UAVs absent from the airspace on the ground."""
    if airborne_only and ground == "present":
        raise InputError("airborne_only leaves the pads out of the checks; it needs "
                         "ground='absent' (a UAV waiting on its pad is not airborne)")
    return bool(airborne_only)
