"""Figures of chapter 4: collision spheres, where and when collisions happen, avoidance,
the cascade of the paper's figure A/B, the schedule and the safe-distance sweep.

Imported by the notebooks only, so that the science imports without matplotlib. Every
function that takes paths accepts a TrajectorySet, a path or an array
(:func:`uavstudy.data.as_positions`); where times are not given, a set's own are used.
"""
from __future__ import annotations

from typing import Any, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle

from ..data import TrajectorySet, as_positions, as_trajectories
from ..data.convert import Trajectories
from ..paper import COLLISION_RADIUS, PADDING_HALF_WIDTH
from .detection import CollisionReport
from .strategies import Padding, get_padding


def _clock(data: Trajectories, times: Any, n_samples: int) -> tuple[np.ndarray, str]:
    """Sample times and the axis label: given, the set's own, or sample indices."""
    if times is not None:
        return np.asarray(times, dtype=float), "t (s)"
    if isinstance(data, (TrajectorySet, str)) or hasattr(data, "__fspath__"):
        return as_trajectories(data).times, "t (s)"
    return np.arange(n_samples, dtype=float), "sample"

__all__ = [
    "animate_takeoff",
    "offline_jshtml",
    "plot_between_samples",
    "plot_cascade",
    "plot_collision_samples",
    "plot_collision_spheres",
    "plot_delay_curves",
    "plot_manipulation_counts",
    "plot_manoeuvre",
    "plot_pad_map",
    "plot_padding_array",
    "plot_paddings",
    "plot_sweep",
    "plot_tracking_errors",
]


def plot_collision_spheres(collision_radius: float,
                           thresholds: Sequence[float | None] = (None, 0.5),
                           axes: Any = None) -> np.ndarray:
    """Two spheres (in section) at the largest distance each threshold calls a collision."""
    if axes is None:
        _, axes = plt.subplots(1, len(thresholds), figsize=(4.2 * len(thresholds), 3.2))
    axes = np.atleast_1d(axes)
    r = collision_radius
    for ax, thr in zip(axes, thresholds):
        d = 2 * r if thr is None else thr
        for x, c in ((0.0, "tab:blue"), (d, "tab:orange")):
            ax.add_patch(Circle((x, 0), r, alpha=0.25, color=c))
            ax.plot(x, 0, "o", color=c)
        ax.annotate("", xy=(d, -1.35 * r), xytext=(0, -1.35 * r),
                    arrowprops={"arrowstyle": "<->"})
        ax.text(d / 2, -1.55 * r, f"{d:g} m", ha="center", va="top")
        label = f"threshold 2R = {2 * r:g} m: the spheres touch" if thr is None else (
            f"threshold {thr:g} m: the spheres overlap by {2 * r - thr:g} m")
        ax.set_title(label, fontsize=9)
        ax.set_xlim(-1.5 * r, d + 1.5 * r)
        ax.set_ylim(-2.0 * r, 1.4 * r)
        ax.set_aspect("equal")
        ax.set_xlabel("m")
        ax.set_yticks([])
    return axes


def plot_collision_samples(report: CollisionReport, n_samples: int, ax: Axes | None = None,
                           label: str | None = None) -> Axes:
    """Histogram of collision events over the sample index (when collisions happen)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    ax.hist(report.events[:, 2], bins=np.arange(0, n_samples + 5, 5).tolist(), alpha=0.7,
            label=label)
    ax.set_xlabel("sample index")
    ax.set_ylabel("collision events per 5 samples")
    if label:
        ax.legend()
    return ax


def plot_pad_map(data: Trajectories, report: CollisionReport, axes: Any = None) -> Any:
    """Take-off and landing points, with the pairs that collide there joined by a line."""
    positions = as_positions(data, "data")
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 4.6))
    last = positions.shape[1] - 1
    for ax, sample, name in ((axes[0], 0, "take-off"), (axes[1], last, "landing")):
        pts = positions[:, sample, :2]
        ax.scatter(*pts.T, s=4, color="0.6", label="UAV")
        ev = report.events[report.events[:, 2] == sample]
        for i, j, _ in ev:
            ax.plot(*pts[[i, j]].T, color="tab:red", lw=1.2)
        ax.scatter(*pts[np.unique(ev[:, :2])].T, s=6, color="tab:red",
                   label=f"{len(ev)} pairs closer than {report.threshold:g} m")
        ax.set_title(f"{name} points")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
        ax.legend(loc="upper left", fontsize=8)
    return axes


def plot_padding_array(padding: np.ndarray | str | Padding, collision_radius: float,
                       safe_distance: float, ax: Axes | None = None, *, k: int = PADDING_HALF_WIDTH,
                       times: np.ndarray | None = None, alignment: str = "centred") -> Axes:
    """The padding: the lift applied around the collision sample.

    ``padding`` is the padding array itself (``2k + 1`` values), or a padding
    strategy (a registered name or an instance), drawn for a collision in the
    middle of a path of 201 samples (or of ``times``).
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 2.8))
    if isinstance(padding, np.ndarray):
        k = (padding.size - 1) // 2
        offsets, lifts = np.arange(-k, k + 1), padding
    else:
        strategy = get_padding(padding)
        n = 201 if times is None else len(times)
        samples, lifts = strategy.checked_profile(
            n // 2, n, height=2.0 * collision_radius + safe_distance, k=k, times=times,
            alignment=alignment)
        offsets = samples - n // 2
    ax.plot(offsets, lifts, "o-")
    ax.axhline(2 * collision_radius + safe_distance, color="0.5", ls=":",
               label=f"2R + safe distance = {2 * collision_radius + safe_distance:g} m")
    ax.set_xlabel("sample offset from the collision")
    ax.set_ylabel("lift (m)")
    ax.legend(fontsize=8)
    return ax


def plot_manoeuvre(before: Trajectories, after: Trajectories, uav1: int, uav2: int, sample: int,
                   times: np.ndarray | None = None, threshold: float = 1.0,
                   half_window: int = 20, axes: Any = None) -> Any:
    """One avoidance manoeuvre: altitudes and the pair's distance, before and after."""
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 3.4))
    clock, xlabel = _clock(before, times, as_positions(before, "before").shape[1])
    before, after = as_positions(before, "before"), as_positions(after, "after")
    times = clock
    lo, hi = max(sample - half_window, 0), min(sample + half_window + 1, before.shape[1])
    t = times[lo:hi]
    ax = axes[0]
    ax.plot(t, before[uav1, lo:hi, 2], "--", color="tab:blue", label=f"UAV1 = {uav1}, before")
    ax.plot(t, after[uav1, lo:hi, 2], color="tab:blue", label=f"UAV1 = {uav1}, after")
    ax.plot(t, after[uav2, lo:hi, 2], color="tab:orange", label=f"UAV2 = {uav2}")
    ax.axvline(times[sample], color="0.6", ls=":")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("z (m)")
    ax.legend(fontsize=8)
    ax = axes[1]
    for pos, style, name in ((before, "--", "before"), (after, "-", "after")):
        d = np.linalg.norm(pos[uav1, lo:hi] - pos[uav2, lo:hi], axis=-1)
        ax.plot(t, d, style, color="tab:purple", label=f"distance, {name}")
    ax.axhline(threshold, color="tab:red", ls=":", label=f"threshold {threshold:g} m")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("distance (m)")
    ax.legend(fontsize=8)
    return axes


def plot_cascade(before: Trajectories, example: dict, times: np.ndarray | None = None,
                 threshold: float = 1.0,
                 labels: Sequence[str] = ("A: small safe distance", "B: large safe distance"),
                 half_window: int = 15, axes: Any = None) -> Any:
    """The paper's figure A/B: one lift clears UAV2; the larger one runs into UAV3.

    Top: altitudes; bottom: UAV1's distance to UAV2 and to UAV3 after the lift.
    """
    if axes is None:
        _, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True, sharey="row")
    times, xlabel = _clock(before, times, as_positions(before, "before").shape[1])
    before = as_positions(before, "before")
    u1, u2, u3, w = example["uav1"], example["uav2"], example["uav3"], example["sample"]
    lo, hi = max(w - half_window, 0), min(w + half_window + 1, before.shape[1])
    t = times[lo:hi]
    pair = (example["small_positions"], example["large_positions"])
    for col, (after, title) in enumerate(zip(pair, labels)):
        ax = axes[0, col]
        ax.plot(t, before[u1, lo:hi, 2], "--", color="tab:blue", lw=1, label=f"UAV1 = {u1}, before")
        ax.plot(t, after[u1, lo:hi, 2], color="tab:blue", label=f"UAV1 = {u1}, after the lift")
        ax.plot(t, after[u2, lo:hi, 2], color="tab:orange", label=f"UAV2 = {u2}")
        ax.plot(t, after[u3, lo:hi, 2], color="tab:green", label=f"UAV3 = {u3}")
        ax.axvline(times[w], color="0.6", ls=":")
        ax.set_title(title, fontsize=10)
        ax = axes[1, col]
        for other, color, name in ((u2, "tab:orange", "UAV2"), (u3, "tab:green", "UAV3")):
            ax.plot(t, np.linalg.norm(before[u1, lo:hi] - before[other, lo:hi], axis=-1), "--",
                    color=color, lw=1, label=f"UAV1 to {name}, before")
            ax.plot(t, np.linalg.norm(after[u1, lo:hi] - after[other, lo:hi], axis=-1),
                    color=color, label=f"UAV1 to {name}, after")
        ax.axhline(threshold, color="tab:red", ls=":", label=f"threshold {threshold:g} m")
        ax.set_xlabel(xlabel)
    axes[0, 0].set_ylabel("z (m)")
    axes[1, 0].set_ylabel("distance (m)")
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=7)
    return axes


def plot_manipulation_counts(counts: dict, ax: Axes | None = None) -> Axes:
    """How many UAVs received how many manipulations, one bar series per run."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    for name, c in counts.items():
        values, freq = np.unique(c, return_counts=True)
        ax.plot(values, freq, "o-", label=name)
    ax.set_xscale("symlog", linthresh=10)
    ax.set_yscale("log")
    ax.set_xlabel("manipulations of one UAV (tracking array)")
    ax.set_ylabel("UAVs")
    ax.legend(fontsize=8)
    return ax


def plot_delay_curves(curves: dict, sample_period: float, ax: Axes | None = None) -> Axes:
    """Colliding pairs of the whole schedule against the delay between batches."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.2))
    for name, curve in curves.items():
        delays = np.arange(curve.size) * sample_period
        ax.plot(delays[1:], np.maximum(curve[1:], 0.8), label=name)
    ax.set_yscale("log")
    ax.set_xlabel("delay between batches (s)")
    ax.set_ylabel("colliding pairs (0 drawn at 0.8)")
    ax.legend(fontsize=8)
    return ax


def plot_sweep(table: Any, paper: Any, axes: Any = None) -> Any:
    """Our safe-distance sweep (:func:`~uavstudy.icdab.sweep_safe_distance`) against Table 9."""
    if axes is None:
        _, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    cols = (("n_remaining_pairs", "paper_collisions", "collisions after avoidance"),
            ("n_batches", "paper_batches", "batches"),
            ("largest_batch", "paper_largest_batch", "largest batch"))
    for ax, (ours, theirs, name) in zip(axes, cols):
        ax.plot(table.index, table[ours], "o-", ms=3, label="this study")
        ax.plot(paper.index, paper[theirs], "s", color="tab:red", label="paper, Table 9")
        ax.set_xlabel("safe distance (m)")
        ax.set_title(name, fontsize=10)
    axes[0].legend(fontsize=8)
    return axes


# --- the figures of the referee-proof chapter (continuous time, take-off time, many swarms)
def plot_between_samples(data: Trajectories, uav1: int, uav2: int, threshold: float = 1.0,
                         times: np.ndarray | None = None, half_window: int = 4,
                         ax: Axes | None = None, per_interval: int = 50) -> Axes:
    """A pair's distance at the samples and in between, for straight flight between them.

    Centred on the pair's closest approach in continuous time; the straight-flight
    distance is drawn from ``per_interval`` points on each interval.
    """
    from .._kernels.continuous import segment_closest_approach

    pos = as_positions(data, "data")
    clock, xlabel = _clock(data, times, pos.shape[1])
    d = pos[uav2] - pos[uav1]
    sq, u = segment_closest_approach(d[:-1], d[1:])
    k = int(np.argmin(sq))
    lo, hi = max(k - half_window, 0), min(k + half_window + 1, pos.shape[1] - 1)
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.4))
    frac = np.linspace(0.0, 1.0, per_interval, endpoint=False)
    tt, dd = [], []
    for j in range(lo, hi):
        seg = d[j][None, :] + frac[:, None] * (d[j + 1] - d[j])[None, :]
        tt.append(clock[j] + frac * (clock[j + 1] - clock[j]))
        dd.append(np.sqrt((seg ** 2).sum(axis=1)))
    ax.plot(np.concatenate(tt), np.concatenate(dd), color="tab:purple",
            label="straight flight between samples")
    at = np.arange(lo, hi + 1)
    ax.plot(clock[at], np.sqrt((d[at] ** 2).sum(axis=1)), "o", color="tab:blue",
            label="at the samples")
    t_min = clock[k] + u[k] * (clock[k + 1] - clock[k])
    ax.plot([t_min], [np.sqrt(sq[k])], "*", ms=12, color="tab:red",
            label=f"closest: {np.sqrt(sq[k]):.2f} m")
    ax.axhline(threshold, color="tab:red", ls=":", label=f"threshold {threshold:g} m")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"distance, UAV {uav1} to UAV {uav2} (m)")
    ax.legend(fontsize=8)
    return ax


def plot_paddings(paddings: dict, collision_radius: float, safe_distance: float, *,
                  k: int = PADDING_HALF_WIDTH, times: np.ndarray | None = None,
                  sample: int | None = None,
                  ax: Axes | None = None) -> Axes:
    """The lift of one manoeuvre of each padding (``name -> Padding``), around one collision."""
    n = 201 if times is None else len(times)
    w = n // 2 if sample is None else int(sample)
    clock = np.arange(n, dtype=float) if times is None else np.asarray(times, dtype=float)
    height = 2.0 * collision_radius + safe_distance
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.2))
    for name, pad in paddings.items():
        samples, lifts = get_padding(pad).checked_profile(w, n, height=height, k=k,
                                                          times=times, alignment="centred")
        full = np.zeros(n)
        full[samples] = lifts
        keep = slice(max(w - 40, 0), min(w + 41, n))
        ax.plot(clock[keep] - clock[w], full[keep], "o-", ms=3, label=name)
    ax.axhline(height, color="0.5", ls=":", label=f"2R + safe distance = {height:g} m")
    ax.set_xlabel("time from the collision (s)" if times is not None else "samples from it")
    ax.set_ylabel("lift (m)")
    ax.legend(fontsize=8)
    return ax


def plot_tracking_errors(errors: dict, ax: Axes | None = None) -> Axes:
    """The largest tracking error of every UAV, one step curve per case (``name -> per-UAV m``)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.4))
    for name, err in errors.items():
        e = np.sort(np.asarray(err, dtype=float))
        ax.step(e, np.arange(1, e.size + 1) / e.size, where="post", label=name)
    ax.set_xscale("log")
    ax.set_xlabel("largest distance from the avoided path, at the samples (m)")
    ax.set_ylabel("share of UAVs at most that far")
    ax.legend(fontsize=8)
    return ax


def animate_takeoff(data: Trajectories, batches: Any, delay_samples: int,
                    collision_radius: float = COLLISION_RADIUS, times: np.ndarray | None = None,
                    every: int = 4, until: float | None = None, box: Sequence[float] | None = None,
                    figsize: tuple = (4.6, 4.2), dpi: int = 72):
    """The take-off schedule as an animation: the batches launching, each UAV a 2R-wide disc.

    A top view of the take-off area. Batch ``b`` leaves ``b * delay_samples``
    samples after the first; a UAV is drawn (a disc of radius ``R``, so two
    discs touch at ``2R``) from its launch to its landing, coloured by batch,
    and grey before its launch. ``every`` keeps one frame in so many samples.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        ``.to_jshtml()`` gives HTML that plays offline.
    """
    from matplotlib.animation import FuncAnimation
    from matplotlib.collections import EllipseCollection

    from .schedule import _batch_index

    pos = as_positions(data, "data")
    clock, _ = _clock(data, times, pos.shape[1])
    n, s, _ = pos.shape
    bidx = _batch_index(batches, n)
    n_batches = int(bidx.max()) + 1
    m = int(delay_samples)
    dt = float(clock[1] - clock[0])
    total = s + (n_batches - 1) * m
    last = total if until is None else min(total, int(round(until / dt)) + 1)
    frames = list(range(0, last, max(1, int(every))))
    start = pos[:, 0, :2]
    if box is None:
        lo, hi = start.min(axis=0) - 3.0, start.max(axis=0) + 3.0
    else:
        lo, hi = np.asarray(box[:2], dtype=float), np.asarray(box[2:], dtype=float)
    colours = plt.get_cmap("tab10")(bidx % 10)
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi)
    size = np.full(n, 2.0 * collision_radius)
    discs = EllipseCollection(size, size, np.zeros(n), units="xy", offsets=start,
                              offset_transform=ax.transData, facecolors=colours,
                              edgecolors="none")
    ax.add_collection(discs)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    title = ax.set_title("", fontsize=9)
    fig.tight_layout()

    def frame(step: int):
        local = np.clip(step - bidx * m, 0, s - 1)
        xy = pos[np.arange(n), local, :2]
        flying = (step >= bidx * m) & (step - bidx * m < s)
        face = np.where(flying[:, None], colours, (0.8, 0.8, 0.8, 0.5))
        discs.set_offsets(xy)
        discs.set_facecolors(face)
        launched = min(n_batches, step // m + 1) if m > 0 else n_batches
        title.set_text(f"t = {step * dt:.0f} s: {launched} of {n_batches} batches launched")
        return discs, title

    anim = FuncAnimation(fig, frame, frames=frames, blit=False)
    plt.close(fig)
    return anim


# the player's icons, as text: matplotlib's player loads an icon font from a CDN
_ICONS = {"fa-fast-backward": "&#x23EE;", "fa-step-backward": "&#x23F4;&#x2223;",
          "fa-play fa-flip-horizontal": "&#x25C0;", "fa-pause": "&#x23F8;",
          "fa-play": "&#x25B6;", "fa-step-forward": "&#x2223;&#x23F5;",
          "fa-fast-forward": "&#x23ED;", "fa-minus": "&#x2212;", "fa-plus": "+"}


def offline_jshtml(anim: Any, name: str = "takeoff", **kwargs: Any) -> str:
    """An animation as HTML that plays offline: JPEG frames, no web font, a fixed element id.

    :meth:`matplotlib.animation.Animation.to_jshtml` links an icon font from a
    CDN and names its elements with a random id; here the icons are text and
    the id is ``anim_<name>`` (the same page every run). ``kwargs`` go to
    ``to_jshtml`` (default ``default_mode='once'``).
    """
    import re

    kwargs.setdefault("default_mode", "once")
    with plt.rc_context({"animation.frame_format": "jpeg"}):
        html = anim.to_jshtml(**kwargs)
    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*"\s*/?>', "", html)
    for icon, text in _ICONS.items():
        html = html.replace(f'<i class="fa {icon}"></i>', text)
    ids = set(re.findall(r"anim([0-9a-f]{32})", html))
    for uid in ids:
        html = html.replace(uid, f"_{name}")
    if "http://" in html or "https://" in html or "fa fa-" in html:
        raise RuntimeError("the animation's HTML still needs the network")
    return html

