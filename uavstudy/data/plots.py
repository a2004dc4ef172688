"""Figures of chapter 1: the swarm's paths, the two minimum-jerk curves, the flown deviation.

Each ``figure_*`` function draws one numbered figure of the chapter and returns
it. They are sized for the book's text column (:data:`FIGURE_WIDTH` inches, at
most three panels a row) and readable there with :data:`STYLE` (150 dpi), and
every axis names its quantity and unit. The ``plot_*`` functions draw one panel
into a given axes. Imported by the notebooks only, so that the science imports
without matplotlib.
"""
from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from .minjerk import minimum_jerk_trajectory, rest_to_rest_quintic
from .trajectory_set import TrajectorySet

__all__ = [
    "STYLE",
    "FIGURE_WIDTH",
    "COLORS",
    "plot_paths_3d",
    "plot_top_view",
    "plot_altitude_profiles",
    "plot_speed_profiles",
    "speed_and_acceleration",
    "path_deviation",
    "figure_paths_3d",
    "figure_top_view_and_altitude",
    "figure_minjerk_vs_quintic",
    "figure_flight_deviation",
    "figure_speed_profiles",
]

#: Matplotlib settings of the chapter's figures: 150 dpi, fonts readable in the book.
STYLE = {
    "figure.dpi": 150,
    "savefig.dpi": 150,
    "font.size": 11,
    "axes.titlesize": 11,
    "axes.labelsize": 11,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "legend.fontsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
}

#: Width of a full-column figure, inches: at 150 dpi the book shows it at about 0.65 of
#: its size (a 690 px column), where 10 pt text is 13-14 px high.
FIGURE_WIDTH = 7.0

#: One colour per curve, the same in every figure of the chapter.
COLORS = {"minjerk": "tab:blue", "flight": "tab:orange", "calm": "tab:purple",
          "quintic": "tab:green", "start": "tab:green", "destination": "tab:red",
          "x": "tab:blue", "y": "tab:orange", "z": "tab:green"}

_AXES = "xyz"


def _style():
    return plt.rc_context(STYLE)


def _panel_letters(axes) -> None:
    """Move each panel's title to the left, after its letter: (a), (b), ..."""
    for letter, ax in zip("abcdef", axes):
        ax.set_title(f"({letter}) {ax.get_title()}", loc="left")
        ax.set_title("")


# --- panels --------------------------------------------------------------------------------

def plot_paths_3d(swarm: TrajectorySet, ax: Any = None, color: str = COLORS["minjerk"],
                  alpha: float = 0.25, max_uavs: int | None = None) -> Any:
    """All paths in 3-D, start and destination marked (the paper's dataset figure, section 4)."""
    if ax is None:
        ax = plt.figure(figsize=(6, 5)).add_subplot(projection="3d")
    n = swarm.n_uavs if max_uavs is None else min(max_uavs, swarm.n_uavs)
    for p in swarm.positions[:n]:
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color, lw=0.5, alpha=alpha)
    ax.scatter(*swarm.positions[:n, 0].T, s=4, color=COLORS["start"], label="start")
    ax.scatter(*swarm.positions[:n, -1].T, s=4, color=COLORS["destination"],
               label="destination")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("altitude z (m)")
    ax.legend(loc="upper left")
    return ax


def plot_top_view(swarm: TrajectorySet, ax: Any = None, color: str = COLORS["minjerk"],
                  alpha: float = 0.2) -> Any:
    """The paths seen from above, with the start and destination areas."""
    if ax is None:
        _, ax = plt.subplots(figsize=(4, 4))
    for p in swarm.positions:
        ax.plot(p[:, 0], p[:, 1], color=color, lw=0.5, alpha=alpha)
    ax.scatter(*swarm.positions[:, 0, :2].T, s=3, color=COLORS["start"], label="start")
    ax.scatter(*swarm.positions[:, -1, :2].T, s=3, color=COLORS["destination"],
               label="destination")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left")
    return ax


def plot_altitude_profiles(swarms: TrajectorySet | dict, ax: Any = None,
                           alpha: float = 0.15) -> Any:
    """Altitude over time of every UAV, one colour per dataset, waypoints marked.

    ``swarms`` is one TrajectorySet or a ``label -> TrajectorySet`` dict; a
    later dataset is drawn over an earlier one.
    """
    if isinstance(swarms, TrajectorySet):
        swarms = {swarms.metadata.get("generator") or "paths": swarms}
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.5))
    for (label, swarm), default in zip(swarms.items(), ("tab:blue", "tab:orange", "tab:green")):
        color = COLORS.get(label, default)
        ax.plot(swarm.times, swarm.positions[:, :, 2].T, color=color, lw=0.5, alpha=alpha)
        ax.plot([], [], color=color, label=label)
    first = next(iter(swarms.values()))
    ax.plot(np.broadcast_to(first.time_points, first.waypoints[..., 2].shape).ravel(),
            first.waypoints[..., 2].ravel(), "k.", ms=2, label="waypoints")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("altitude z (m)")
    ax.legend(loc="upper right")
    return ax


def speed_and_acceleration(swarm: TrajectorySet) -> tuple[np.ndarray, np.ndarray]:
    """Speed and acceleration magnitude per UAV and sample, by central differences.

    Returns
    -------
    speed, acceleration : numpy.ndarray, shape (n_uavs, n_samples)
        m/s and m/s^2.
    """
    v = np.gradient(swarm.positions, swarm.times, axis=1)
    a = np.gradient(v, swarm.times, axis=1)
    return np.linalg.norm(v, axis=2), np.linalg.norm(a, axis=2)


def plot_speed_profiles(swarms: dict, axes: Any = None) -> Any:
    """Median and 5-95 % band over the swarm of speed and acceleration, per dataset.

    The first dataset's band is filled; the others' bands are dotted outlines,
    so that neither hides the other where they overlap.
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(FIGURE_WIDTH, 3))
    for order, (label, swarm) in enumerate(swarms.items()):
        color = COLORS.get(label, f"C{order}")
        for ax, values in zip(axes, speed_and_acceleration(swarm)):
            lo, mid, hi = np.percentile(values, [5, 50, 95], axis=0)
            if order == 0:
                ax.fill_between(swarm.times, lo, hi, color=color, alpha=0.25, lw=0,
                                label=f"{label}, 5-95 %")
            else:
                ax.plot(swarm.times, lo, ":", color=color, lw=1, label=f"{label}, 5-95 %")
                ax.plot(swarm.times, hi, ":", color=color, lw=1)
            ax.plot(swarm.times, mid, color=color, lw=1.5 if order == 0 else 1.0,
                    label=f"{label}, median")
    axes[0].set_ylabel("speed (m/s)")
    axes[1].set_ylabel("acceleration (m/s²)")
    for ax in axes:
        ax.set_xlabel("time t (s)")
    return axes


def path_deviation(reference: TrajectorySet, other: TrajectorySet) -> np.ndarray:
    """Distance, metres, of ``other``'s positions from ``reference``'s, per UAV and sample.

    Returns
    -------
    numpy.ndarray, shape (n_uavs, n_samples)
    """
    if reference.positions.shape != other.positions.shape:
        from .._checks import InputError

        raise InputError(f"the two datasets must have the same shape, got "
                         f"{reference.positions.shape} and {other.positions.shape}")
    return np.linalg.norm(other.positions - reference.positions, axis=2)


# --- the chapter's figures -----------------------------------------------------------------

def figure_paths_3d(swarm: TrajectorySet) -> Any:
    """The swarm's paths in 3-D, as the paper shows its dataset (section 4)."""
    with _style():
        fig = plt.figure(figsize=(0.85 * FIGURE_WIDTH, 4.2), layout="constrained")
        ax = fig.add_subplot(projection="3d")
        plot_paths_3d(swarm, ax=ax)
        ax.set_box_aspect(None, zoom=0.9)
    return fig


def figure_top_view_and_altitude(swarm: TrajectorySet) -> Any:
    """(a) the paths from above; (b) the altitude of every UAV over time."""
    with _style():
        fig, (top, side) = plt.subplots(1, 2, figsize=(FIGURE_WIDTH, 3.5), layout="constrained",
                                        width_ratios=(1, 1.25))
        plot_top_view(swarm, ax=top)
        top.set_title("from above")
        plot_altitude_profiles(swarm, ax=side)
        side.set_title("altitude over time")
        _panel_letters((top, side))
    return fig


def figure_minjerk_vs_quintic(waypoints: np.ndarray, time_points: np.ndarray,
                              n_samples: int = 201, axes_shown: str = "xz") -> Any:
    """One UAV's ``minjerkpolytraj`` curve beside Flash and Hogan's rest-to-rest quintics.

    One row per axis in ``axes_shown``; columns: position, velocity, jerk.

    Parameters
    ----------
    waypoints : array_like, shape (n_waypoints, 3)
        One UAV's waypoints, metres.
    time_points : array_like, shape (n_waypoints,)
        Their times, seconds.
    n_samples : int
        Samples of each curve (dense sampling makes the jerk's jumps visible).
    axes_shown : str
        Which of ``x``, ``y``, ``z``, one row each.
    """
    wp = np.asarray(waypoints, dtype=float)
    tp = np.asarray(time_points, dtype=float)
    curves = {
        "minjerkpolytraj (degree 7)": (minimum_jerk_trajectory, COLORS["minjerk"], "-"),
        "Flash-Hogan quintic, rest to rest": (rest_to_rest_quintic, COLORS["quintic"], "--"),
    }
    quantities = (("position", "m", 1.0), ("velocity", "m/s", 1.0), ("jerk", "mm/s³", 1e3))
    with _style():
        fig, axes = plt.subplots(len(axes_shown), 3, layout="constrained", squeeze=False,
                                 figsize=(FIGURE_WIDTH, 2.8 * len(axes_shown)))
        for row, name in enumerate(axes_shown):
            a = _AXES.index(name)
            for column, d in enumerate((0, 1, 3)):
                ax = axes[row, column]
                quantity, unit, scale = quantities[column]
                for label, (curve, color, style) in curves.items():
                    values, times = curve(wp, tp, n_samples, derivative=d)
                    ax.plot(times, scale * values[:, a], style, color=color, lw=1.5,
                            label=label)
                if d == 0:
                    ax.plot(tp, wp[:, a], "ko", ms=4, label="waypoints")
                ax.set_ylabel(f"{name} {quantity} ({unit})")
                ax.set_xlabel("time t (s)")
                ax.set_title(f"{name} {quantity}")
        _panel_letters(axes.ravel())
        fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center",
                   ncols=2)
    return fig


def figure_flight_deviation(minjerk: TrajectorySet, flight: TrajectorySet,
                            calm: TrajectorySet | None = None, uav: int = 0) -> Any:
    """How far the flown paths stray from the minimum-jerk reference.

    (a) one UAV, ``flight - minjerk`` per axis; (b) the same UAV flown without
    gusts or sensor noise (``calm``), if given; (c) the distance over the whole
    swarm, median and 5-95 % band, for each flown dataset, on a log scale.
    """
    flown = {"flight": flight} if calm is None else {"flight": flight, "calm": calm}
    with _style():
        fig, axes = plt.subplots(1, len(flown) + 1, figsize=(FIGURE_WIDTH, 3.4),
                                 layout="constrained")
        titles = {"flight": f"UAV {uav}, flight", "calm": f"UAV {uav}, calm flight"}
        for ax, (label, swarm) in zip(axes, flown.items()):
            diff = swarm.positions[uav] - minjerk.positions[uav]
            scale = 1e3 if label == "calm" else 1.0
            for a, name in enumerate(_AXES):
                ax.plot(swarm.times, scale * diff[:, a], color=COLORS[name], lw=1,
                        label=f"{name} axis")
            ax.set_ylabel("flown − minjerk (" + ("mm" if scale == 1e3 else "m") + ")")
            ax.set_title(titles[label])
        ax = axes[-1]
        for label, swarm in flown.items():
            dist = path_deviation(minjerk, swarm)[:, 1:]  # t = 0: on the pad, distance 0
            lo, mid, hi = np.percentile(dist, [5, 50, 95], axis=0)
            ax.fill_between(swarm.times[1:], lo, hi, color=COLORS[label], alpha=0.25, lw=0)
            ax.plot(swarm.times[1:], mid, color=COLORS[label], lw=1.5, label=label)
        ax.set_yscale("log")
        ax.set_ylabel("distance from minjerk (m)")
        ax.set_title(f"all {minjerk.n_uavs} UAVs")
        ax.legend(loc="center", bbox_to_anchor=(0.5, 0.3), title="median, 5-95 %")
        for ax in axes:
            ax.set_xlabel("time t (s)")
        _panel_letters(axes)
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=3)
    return fig


def figure_speed_profiles(swarms: dict) -> Any:
    """Speed and acceleration over time, median and 5-95 % band over the swarm, per dataset."""
    with _style():
        fig, axes = plt.subplots(1, 2, figsize=(FIGURE_WIDTH, 3.3), layout="constrained")
        plot_speed_profiles(swarms, axes=axes)
        axes[0].set_title("speed")
        axes[1].set_title("acceleration")
        axes[1].set_yscale("log")
        _panel_letters(axes)
        fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig
