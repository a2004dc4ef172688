"""One input type: every public function that takes trajectories accepts the same three forms.

A :class:`~uavstudy.data.TrajectorySet`, a path to a trajectory file (``.npz``,
``.csv`` or the authors' ``.mat``), or an array of positions of shape
``(n_uavs, n_samples, 3)``. A bare array carries no clock and no waypoints:

* :func:`as_positions` takes it as it is (detection and avoidance work on
  sample indices and need no clock);
* :func:`as_trajectories` needs the sample times to give delays and speeds in
  seconds. Without ``times`` it assumes samples 1 s apart and says so in an
  :class:`AssumptionWarning`. Its waypoints are unknown, so prediction, which
  learns from the waypoints, refuses it with one line.
"""
from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING, Union

import numpy as np

from .._checks import InputError, finite_array
from .trajectory_set import TrajectorySet, load_trajectories

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

#: What every function that takes trajectories accepts.
Trajectories = Union[TrajectorySet, str, os.PathLike, "ArrayLike"]

__all__ = ["AssumptionWarning", "Trajectories", "as_positions", "as_trajectories", "has_waypoints"]


class AssumptionWarning(UserWarning):
    """An input left something unsaid, and the study assumed a value (stated in the message)."""


def _loaded(data: Trajectories) -> TrajectorySet | None:
    if isinstance(data, TrajectorySet):
        return data
    if isinstance(data, (str, os.PathLike)):
        return load_trajectories(data)
    return None


def as_positions(data: Trajectories, name: str = "positions") -> np.ndarray:
    """Positions of shape ``(n_uavs, n_samples, 3)`` from a set, a path or an array.

    Examples
    --------
    >>> as_positions(np.zeros((2, 3, 3))).shape
    (2, 3, 3)
    """
    loaded = _loaded(data)
    if loaded is not None:
        return loaded.positions
    if hasattr(data, "positions"):
        raise InputError(f"{name} must be a TrajectorySet, a trajectory file or an array of shape "
                         f"(n_uavs, n_samples, 3), got {type(data).__name__}")
    return finite_array(data, name, shape=(None, None, 3))


def as_trajectories(data: Trajectories, *, times: ArrayLike | None = None) -> TrajectorySet:
    """A :class:`TrajectorySet` from a set, a path or an array of positions.

    Parameters
    ----------
    data : TrajectorySet, str, Path or array_like, shape (n_uavs, n_samples, 3)
    times : array_like, shape (n_samples,), optional
        Sample times of a bare array, seconds, strictly increasing. Without
        them the samples are taken as 1 s apart, with an
        :class:`AssumptionWarning`. Not allowed with a set or a file, which
        carry their own.

    Returns
    -------
    TrajectorySet
        For a bare array: waypoints are the first and last samples only, and
        ``metadata['waypoints_known']`` is False.

    Examples
    --------
    >>> ts = as_trajectories(np.zeros((2, 5, 3)), times=np.arange(5) * 0.5)
    >>> float(ts.times[-1]), has_waypoints(ts)
    (2.0, False)
    """
    loaded = _loaded(data)
    if loaded is not None:
        if times is not None:
            raise InputError("times is only for a bare positions array; a TrajectorySet or a file "
                             "carries its own sample times")
        return loaded
    pos = as_positions(data)
    n, s, _ = pos.shape
    if times is None:
        warnings.warn("positions given as a bare array: samples assumed 1 s apart "
                      "(pass times=... to give the real clock)", AssumptionWarning, stacklevel=2)
        t = np.arange(s, dtype=float)
    else:
        t = finite_array(times, "times", shape=(s,))
    ends = [0, s - 1] if s > 1 else [0]
    return TrajectorySet(pos, t, pos[:, ends], t[ends],
                         {"generator": "array", "waypoints_known": False})


def has_waypoints(trajectories: TrajectorySet) -> bool:
    """Whether a set knows the waypoints it was made from (a bare array does not)."""
    return bool(trajectories.metadata.get("waypoints_known", True))
