"""Figures of chapter 1: the swarm's paths, altitude, speed and acceleration.

Imported by the notebooks only, so that the science imports without matplotlib.
"""
from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from .trajectory_set import TrajectorySet

__all__ = ["plot_paths_3d", "plot_top_view", "plot_altitude_profiles", "plot_speed_profiles",
           "speed_and_acceleration"]


def plot_paths_3d(swarm: TrajectorySet, ax: Any = None, color: str = "tab:blue",
                  alpha: float = 0.25, max_uavs: int | None = None) -> Any:
    """All paths in 3-D, start and destination marked (the paper's dataset figure, section 4)."""
    if ax is None:
        ax = plt.figure(figsize=(7, 5.5)).add_subplot(projection="3d")
    n = swarm.n_uavs if max_uavs is None else min(max_uavs, swarm.n_uavs)
    for p in swarm.positions[:n]:
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color, lw=0.5, alpha=alpha)
    ax.scatter(*swarm.positions[:n, 0].T, s=4, color="tab:green", label="start")
    ax.scatter(*swarm.positions[:n, -1].T, s=4, color="tab:red", label="destination")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left")
    return ax


def plot_top_view(swarm: TrajectorySet, ax: Any = None, color: str = "tab:blue",
                  alpha: float = 0.2) -> Any:
    """The paths seen from above, with the start and destination areas."""
    if ax is None:
        _, ax = plt.subplots(figsize=(5.5, 5.5))
    for p in swarm.positions:
        ax.plot(p[:, 0], p[:, 1], color=color, lw=0.5, alpha=alpha)
    ax.scatter(*swarm.positions[:, 0, :2].T, s=3, color="tab:green", label="start")
    ax.scatter(*swarm.positions[:, -1, :2].T, s=3, color="tab:red", label="destination")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left")
    return ax


def plot_altitude_profiles(swarms: dict, ax: Any = None, alpha: float = 0.15) -> Any:
    """Altitude over time of every UAV, one colour per dataset."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.5))
    for (label, swarm), color in zip(swarms.items(), ("tab:blue", "tab:orange", "tab:green")):
        ax.plot(swarm.times, swarm.positions[:, :, 2].T, color=color, lw=0.5, alpha=alpha)
        ax.plot([], [], color=color, label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("z (m)")
    ax.legend()
    return ax


def speed_and_acceleration(swarm: TrajectorySet) -> tuple[np.ndarray, np.ndarray]:
    """Speed and acceleration magnitude per UAV and sample, by central differences.

    Returns
    -------
    speed, acceleration : numpy.ndarray, shape (n_uavs, n_samples)
    """
    v = np.gradient(swarm.positions, swarm.times, axis=1)
    a = np.gradient(v, swarm.times, axis=1)
    return np.linalg.norm(v, axis=2), np.linalg.norm(a, axis=2)


def plot_speed_profiles(swarms: dict, axes: Any = None) -> Any:
    """Median and 5-95 % band of speed and acceleration over time, per dataset."""
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 3.5))
    for (label, swarm), color in zip(swarms.items(), ("tab:blue", "tab:orange", "tab:green")):
        for ax, values in zip(axes, speed_and_acceleration(swarm)):
            lo, mid, hi = np.percentile(values, [5, 50, 95], axis=0)
            ax.fill_between(swarm.times, lo, hi, color=color, alpha=0.25, lw=0)
            ax.plot(swarm.times, mid, color=color, label=label)
    axes[0].set_ylabel("speed (m/s)")
    axes[1].set_ylabel("acceleration (m/s²)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.legend()
    return axes
