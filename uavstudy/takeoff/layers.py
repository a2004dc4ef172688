r"""Altitude layers as a baseline: crossing tracks at different altitudes (beyond the paper).

The other method a practitioner would try first: give every UAV a cruise
altitude of its own layer, so that two UAVs whose horizontal tracks cross
never meet. Here:

*The horizontal conflict graph.* Each UAV's horizontal track is its planned
path seen from above, a polyline (simplified where straight: a minimum-jerk
path's track is one segment). Two UAVs conflict when their tracks come
closer than the threshold :math:`2R + m` anywhere, whenever each is there.

*Layers.* A colouring of that graph: UAVs of one colour share a layer, the
cruise altitude ``base_altitude`` :math:`+ k\,` ``layer_spacing`` of colour
:math:`k`. The spacing defaults to the threshold, so two UAVs on different
layers are never closer than it in cruise. Launched all at once, the
colouring is DSatur's (Brelaz 1979, as ``networkx`` gives it).

*Flyable climbs and descents.* A UAV climbs vertically on its pad to its
layer with a trapezoidal speed profile (``climb_speed``, ``climb_acceleration``,
within the flight model's limits, :mod:`uavstudy.icdab.flyability`), cruises
along its planned horizontal track with its planned horizontal timing, and
descends vertically on its destination with the mirrored profile. Every
climb has the same profile up to its layer, so UAVs climbing together are at
one altitude, on pads at least the threshold apart (or in different waves).

*Landing order.* Two destinations closer than the threshold are the pads'
problem at the other end: the lower UAV lands first, and the higher one holds
over its destination, at its layer, until ``wave_delay`` after that landing
(the climb argument below, run backwards).

*Launch waves.* Pads closer than the threshold make two UAVs conflict on the
ground at launch, whatever their layers. The fewest launch waves are a
colouring of the pad graph (DSatur; its largest clique is a lower bound,
reported beside it). Waves launch ``wave_delay`` apart, by default the
shortest whole number of samples after which a UAV of the earlier wave has
climbed the threshold. Of two UAVs on close pads, the earlier one must then
cruise *above* the later one, or the later one would climb through the
earlier one's layer while that one is still over the pads (a minimum-jerk
cruise starts at rest); the layers are assigned greedily under that order
(later waves first, each UAV the lowest layer that no conflicting UAV holds
and that lies below every earlier-wave pad neighbour's).

*Altitude cap.* The layers stack up from the base altitude one spacing
apart; with ``altitude_cap`` (metres, e.g. a regulator's 120 m) a colouring
that needs a layer above it is refused with one line naming the layers
needed and those that fit. The figures that show what the layers cost are
the time until every UAV is at its cruise layer (``formation_s``: the last
end of a climb) and the longest time a UAV is in the air
(``longest_flight_s``), besides the take-off and mission makespans.

What is checked is the schedule as planned, in continuous time
(:class:`.baselines.BaselineRun`); what it does as flown is
:func:`.flown.fly_takeoff`'s question.
"""
from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from .._checks import InputError, choice, finite_array, positive, real
from ..paper import COLLISION_RADIUS
from .baselines import BaselineRun, flown_lengths, pad_pairs_below

__all__ = [
    "LAUNCH_MODES",
    "assign_layers",
    "climb_profile",
    "horizontal_tracks",
    "layer_takeoff",
    "track_conflicts",
]

#: ``'waves'``: the fewest launch waves the pads require; ``'at_once'``: every UAV at 0.
LAUNCH_MODES = ("waves", "at_once")


def climb_profile(height: float, period: float, speed: float, acceleration: float) -> np.ndarray:
    """A vertical climb from 0 to ``height`` at the samples: trapezoidal speed, held at the top.

    Parameters
    ----------
    height : float
        Metres (>= 0).
    period : float
        Sample period, seconds (> 0).
    speed, acceleration : float
        Largest climb rate (m/s) and acceleration (m/s^2), > 0.

    Returns
    -------
    numpy.ndarray
        Altitudes at ``0, period, 2 period, ...``: the first 0, the last the
        first sample at ``height``.

    Examples
    --------
    >>> climb_profile(4.0, 1.0, 1.0, 0.5).tolist()
    [0.0, 0.25, 1.0, 2.0, 3.0, 3.75, 4.0]
    """
    h = real(height, "height", minimum=0.0)
    v, a = positive(speed, "speed"), positive(acceleration, "acceleration")
    if h == 0.0:
        return np.zeros(1)
    ramp = v / a
    if h <= v * ramp:                       # a triangle: never reaches the speed
        ramp = math.sqrt(h / a)
        v = a * ramp
    total = 2.0 * ramp + (h - v * ramp) / v
    k = int(math.ceil(total / period - 1e-9))
    t = period * np.arange(k + 1)
    z = np.where(t < ramp, 0.5 * a * t ** 2,
                 np.where(t <= total - ramp, 0.5 * a * ramp ** 2 + v * (t - ramp),
                          h - 0.5 * a * np.maximum(total - t, 0.0) ** 2))
    z[-1] = h
    return np.minimum(z, h)


def horizontal_tracks(positions: np.ndarray, flight_index: np.ndarray,
                      tolerance: float = 1e-6) -> list:
    """Each UAV's horizontal track, a polyline simplified where it is straight.

    Douglas-Peucker with point-to-segment distances, so a path that turns
    back on itself keeps its turning points; every sample lies within
    ``tolerance`` of the simplified track.

    Examples
    --------
    >>> p = np.zeros((1, 5, 3)); p[0, :, 0] = [0.0, 1.0, 2.0, 2.0, 3.0]; p[0, 4, 1] = 1.0
    >>> [t.tolist() for t in horizontal_tracks(p, np.array([4]))]
    [[[0.0, 0.0], [2.0, 0.0], [3.0, 1.0]]]
    """
    out = []
    for i in range(positions.shape[0]):
        xy = positions[i, :int(flight_index[i]) + 1, :2]
        keep = np.r_[True, np.any(np.diff(xy, axis=0) != 0, axis=1)]
        out.append(_simplify(xy[keep], tolerance))
    return out


def _simplify(xy: np.ndarray, tol: float) -> np.ndarray:
    if len(xy) <= 2:
        return xy.copy()
    keep = np.zeros(len(xy), dtype=bool)
    keep[[0, -1]] = True
    stack = [(0, len(xy) - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        d = _point_segment(xy[a + 1:b], xy[a], xy[b])
        k = int(np.argmax(d))
        if d[k] > tol:
            keep[a + 1 + k] = True
            stack += [(a, a + 1 + k), (a + 1 + k, b)]
    return xy[keep]


def _point_segment(p, s0, s1):
    d = s1 - s0
    length2 = (d * d).sum(-1)
    u = np.clip(((p - s0) * d).sum(-1) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    return np.linalg.norm(s0 + u[..., None] * d - p, axis=-1)


def _segment_distance(p0, p1, q0, q1):
    """2-D distance of segments ``p0 p1`` and ``q0 q1`` (arrays of shape (k, 2))."""
    def side(a, b, c):
        return np.sign((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                       - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))

    crossing = ((side(p0, p1, q0) * side(p0, p1, q1) < 0)
                & (side(q0, q1, p0) * side(q0, q1, p1) < 0))
    ends = np.minimum.reduce([_point_segment(p0, q0, q1), _point_segment(p1, q0, q1),
                              _point_segment(q0, p0, p1), _point_segment(q1, p0, p1)])
    return np.where(crossing, 0.0, ends)


def track_conflicts(tracks: list, threshold: float, chunk: int = 512) -> np.ndarray:
    """Pairs of UAVs whose horizontal tracks come closer than ``threshold``, shape (k, 2).

    Examples
    --------
    >>> t = [np.array([[0.0, 0.0], [10.0, 0.0]]), np.array([[5.0, -5.0], [5.0, 5.0]]),
    ...      np.array([[0.0, 3.0], [10.0, 3.0]])]
    >>> track_conflicts(t, 1.0).tolist()
    [[0, 1], [1, 2]]
    """
    thr = positive(threshold, "threshold")
    owner = np.concatenate([np.full(max(len(t) - 1, 1), i) for i, t in enumerate(tracks)])
    s0 = np.concatenate([t[:-1] if len(t) > 1 else t for t in tracks])
    s1 = np.concatenate([t[1:] if len(t) > 1 else t for t in tracks])
    lo, hi = np.minimum(s0, s1) - thr, np.maximum(s0, s1) + thr
    found = set()
    for start in range(0, len(owner), chunk):
        rows = np.arange(start, min(start + chunk, len(owner)))
        a, b = np.meshgrid(rows, np.arange(len(owner)), indexing="ij")
        a, b = a.ravel(), b.ravel()
        pick = (owner[a] < owner[b]) & np.all(lo[a] <= hi[b], axis=1) & np.all(lo[b] <= hi[a],
                                                                                  axis=1)
        a, b = a[pick], b[pick]
        close = _segment_distance(s0[a], s1[a], s0[b], s1[b]) < thr
        found.update(zip(owner[a[close]].tolist(), owner[b[close]].tolist()))
    return np.array(sorted(found), dtype=np.int64).reshape(-1, 2)


def assign_layers(n_uavs: int, conflicts: Any, waves: Any = None,
                  pad_conflicts: Any = None) -> np.ndarray:
    """A layer per UAV: no two conflicting UAVs on one layer.

    Without ``waves``, DSatur. With them, greedily, later waves first: each
    UAV takes the lowest layer that no conflicting UAV already holds and that
    lies below every layer of a ``pad_conflicts`` partner in an earlier wave
    (the module notes say why).

    Returns
    -------
    numpy.ndarray of int, shape (n_uavs,)

    Examples
    --------
    >>> assign_layers(3, [[0, 1], [1, 2], [0, 2]]).tolist()
    [0, 1, 2]
    >>> assign_layers(2, [[0, 1]], waves=[0, 1], pad_conflicts=[[0, 1]]).tolist()
    [1, 0]
    """
    import networkx as nx

    edges = np.asarray(conflicts, dtype=np.int64).reshape(-1, 2)
    if waves is None:
        graph = nx.Graph()
        graph.add_nodes_from(range(n_uavs))
        graph.add_edges_from(edges.tolist())
        colour = nx.greedy_color(graph, strategy="DSATUR")
        return np.array([colour[i] for i in range(n_uavs)], dtype=np.int64)
    wave = np.asarray(waves, dtype=np.int64)
    neighbours = [[] for _ in range(n_uavs)]
    for i, j in edges.tolist():
        neighbours[i].append(j)
        neighbours[j].append(i)
    above = [[] for _ in range(n_uavs)]       # pad partners that must cruise above
    for i, j in np.asarray(pad_conflicts if pad_conflicts is not None else [],
                           dtype=np.int64).reshape(-1, 2).tolist():
        if wave[i] != wave[j]:
            early, late = (i, j) if wave[i] < wave[j] else (j, i)
            above[early].append(late)
    degree = np.array([len(x) for x in neighbours])
    order = np.lexsort((np.arange(n_uavs), -degree, -wave))   # later waves, then busier
    layer = np.full(n_uavs, -1, dtype=np.int64)
    for u in order.tolist():
        floor = max([layer[v] + 1 for v in above[u] if layer[v] >= 0], default=0)
        taken = {int(layer[v]) for v in neighbours[u] if layer[v] >= 0}
        k = floor
        while k in taken:
            k += 1
        layer[u] = k
    return layer


def layer_takeoff(positions: Any, times: Any, collision_radius: float = COLLISION_RADIUS,
                  margin: float = 0.0, *, launch: str = "waves", flight_s: Any = None,
                  base_altitude: float | None = None, layer_spacing: float | None = None,
                  climb_speed: float = 1.5, climb_acceleration: float = 0.5,
                  wave_delay: float | None = None,
                  altitude_cap: float | None = None) -> BaselineRun:
    """Altitude layers for the planned horizontal tracks, climbs and descents on the pads.

    Beyond the paper (the module notes).

    Parameters
    ----------
    positions : array_like, shape (n_uavs, n_samples, 3)
        The planned paths, metres; their horizontal tracks and timing are kept.
    times : array_like, shape (n_samples,)
        Their clock, seconds, uniform, starting at 0.
    collision_radius, margin : float
        ``R`` (> 0) and the planning margin ``m`` (>= 0), metres; the
        threshold is ``2R + m``.
    launch : {'waves', 'at_once'}
        The fewest launch waves the pads require, or every UAV at 0.
    flight_s : array_like, shape (n_uavs,), optional
        Each planned flight's duration (default: the whole clock).
    base_altitude : float, optional
        The lowest layer, metres (default: the lowest planned top altitude).
    layer_spacing : float, optional
        Metres between layers (default: the threshold).
    climb_speed, climb_acceleration : float
        Of the vertical climbs and descents, m/s and m/s^2 (default 1.5 and
        0.5: below the flight model's 2 m/s and its acceleration limits).
    wave_delay : float, optional
        Seconds between waves, a whole number of samples (default: the first
        sample at which a climb has risen the threshold).
    altitude_cap : float, optional
        The highest layer allowed, metres (default: none); a colouring that
        needs a higher one is refused (module notes).

    Returns
    -------
    BaselineRun
        ``planner='layers'``; ``extra`` holds ``n_layers``, ``top_altitude_m``,
        ``altitude_cap_m``, ``n_waves``, ``wave_clique_bound``,
        ``wave_delay_s``, ``n_landing_holds`` and ``share_unflyable``;
        ``in_formation_s`` each UAV's climb to its layer (the metrics'
        ``formation_s``).

    Examples
    --------
    Two crossing tracks get two layers:

    >>> p = np.zeros((2, 41, 3)); u = np.linspace(0, 1, 41)
    >>> p[0, :, 0] = 40 * u; p[1, :, 0] = 20.0; p[1, :, 1] = -20 + 40 * u
    >>> p[0, :, 1] = 0.0; p[:, :, 2] = 20 * np.sin(np.pi * u)
    >>> run = layer_takeoff(p, np.arange(41.0))
    >>> run.extra["n_layers"], run.n_pairs_below_2r, run.extra["share_unflyable"]
    (2, 0, 0.0)
    """
    from ..icdab.flyability import flyability

    started = time.perf_counter()
    plan, t, plan_flight, period = _inputs(positions, times, flight_s)
    radius = positive(collision_radius, "collision_radius")
    margin = real(margin, "margin", minimum=0.0, maximum=100.0)
    mode = choice(launch, "launch", LAUNCH_MODES)
    thr = 2.0 * radius + margin
    n = plan.shape[0]
    end = np.rint(plan_flight / period).astype(np.int64)
    spacing = thr if layer_spacing is None else positive(layer_spacing, "layer_spacing")
    base = (float(min(plan[i, :end[i] + 1, 2].max() for i in range(n)))
            if base_altitude is None else real(base_altitude, "base_altitude", minimum=0.0))
    v, a = positive(climb_speed, "climb_speed"), positive(climb_acceleration,
                                                          "climb_acceleration")
    conflicts = track_conflicts(horizontal_tracks(plan, end), thr)
    pads = _pad_edges(plan[:, 0, :2], thr)
    if mode == "waves":
        waves, clique = _waves(n, pads)
        delay = _wave_delay(wave_delay, thr, period, v, a)
        layer = assign_layers(n, conflicts, waves, pads)
    else:
        waves, clique, delay = np.zeros(n, dtype=np.int64), 1, 0.0
        layer = assign_layers(n, conflicts)
    heights = base + spacing * layer
    cap = None if altitude_cap is None else real(altitude_cap, "altitude_cap", minimum=0.0)
    if cap is not None and heights.max() > cap + 1e-9:
        fit = max(int(np.floor((cap - base) / spacing + 1e-9)) + 1, 0)
        raise InputError(f"altitude layers need {int(layer.max()) + 1} layers, up to "
                         f"{heights.max():.1f} m; the altitude cap of {cap:g} m holds {fit} "
                         f"from the base at {base:.1f} m, {spacing:g} m apart")
    launch_out = delay * waves
    gap = _wave_delay(wave_delay, thr, period, v, a)
    pos, own_t, flight_out, hold, climb_s = _layered_paths(plan, end, heights, period, v, a,
                                                           launch_out, layer, (gap, thr))
    run_seconds = time.perf_counter() - started
    from .flown import closest_on_one_clock

    started = time.perf_counter()
    check = closest_on_one_clock(launch_out, pos, own_t, flight_out, 2.0 * radius)
    check_seconds = time.perf_counter() - started
    land = np.rint(flight_out / period).astype(np.int64)
    inc = flown_lengths(pos, own_t, flight_out) - flown_lengths(plan, t, plan_flight)
    delay_s = launch_out + flight_out - plan_flight
    settings = {"collision_radius_m": radius, "margin_m": margin, "threshold_m": thr,
                "ground": "absent", "launch": mode, "base_altitude_m": base,
                "layer_spacing_m": spacing, "climb_speed_m_s": v,
                "climb_acceleration_m_s2": a, "wave_delay_s": delay, "altitude_cap_m": cap}
    extra = {"n_layers": int(layer.max()) + 1, "top_altitude_m": float(heights.max()),
             "altitude_cap_m": cap,
             "n_waves": int(waves.max()) + 1, "wave_clique_bound": int(clique),
             "wave_delay_s": float(delay), "n_landing_holds": int(np.count_nonzero(hold)),
             "share_unflyable": float(flyability(pos, times=own_t)["share_unflyable"])}
    return BaselineRun("layers", launch_out, pos, own_t, flight_out, settings,
                       np.ones(n, dtype=bool), delay_s, inc, float(check["closest_m"]),
                       check["pairs"], pad_pairs_below(pos, land, 2.0 * radius),
                       check["pair_last_s"], run_seconds, check_seconds, extra, climb_s)


def _inputs(positions, times, flight_s):
    plan = finite_array(positions, "positions")
    if plan.ndim != 3 or plan.shape[2] != 3 or plan.shape[1] < 2:
        raise InputError(f"positions must have shape (n_uavs, n_samples >= 2, 3), "
                         f"got {plan.shape}")
    t = finite_array(times, "times", ndim=1)
    m = plan.shape[1]
    if t.size != m or t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise InputError(f"times must hold {m} strictly increasing values starting at 0 s")
    period = float(t[1] - t[0])
    if not np.allclose(np.diff(t), period, rtol=1e-9, atol=0.0):
        raise InputError("times must be uniformly spaced")
    flight = (np.full(plan.shape[0], t[-1]) if flight_s is None
              else finite_array(flight_s, "flight_s", shape=(plan.shape[0],)))
    k = flight / period
    if np.any(flight <= 0) or np.any(k > m - 1 + 1e-9) or np.any(np.abs(k - np.rint(k)) > 1e-9):
        raise InputError(f"flight_s must be whole samples in (0, {t[-1]:g}] s")
    return plan, t, flight, period


def _pad_edges(pads: np.ndarray, thr: float) -> np.ndarray:
    from scipy.spatial import cKDTree

    pairs = [(i, j) for i, j in cKDTree(pads).query_pairs(thr)
             if np.linalg.norm(pads[i] - pads[j]) < thr]
    return np.array(sorted((min(p), max(p)) for p in pairs), dtype=np.int64).reshape(-1, 2)


def _waves(n: int, pads: np.ndarray) -> tuple:
    """Launch waves: a DSatur colouring of the pad graph, and its largest clique."""
    import networkx as nx

    graph = nx.Graph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from(pads.tolist())
    colour = nx.greedy_color(graph, strategy="DSATUR")
    clique = max((len(c) for c in nx.find_cliques(graph)), default=1)
    return np.array([colour[i] for i in range(n)], dtype=np.int64), clique


def _wave_delay(given, thr: float, period: float, v: float, a: float) -> float:
    if given is not None:
        d = real(given, "wave_delay", minimum=0.0)
        if abs(d / period - round(d / period)) > 1e-9:
            raise InputError(f"wave_delay must be a whole number of samples ({period:g} s)")
        return d
    z = climb_profile(thr + v * period, period, v, a)
    return period * int(np.argmax(z >= thr))


def _layered_paths(plan, end, heights, period, v, a, launch, layer, gap):
    """Climb on the pad, cruise the planned track at the layer, hold if the landing order
    needs it, descend on the destination."""
    n = plan.shape[0]
    rows = np.arange(n)
    start, dest = plan[:, 0], plan[rows, end]
    if np.any(heights < np.maximum(start[:, 2], dest[:, 2])):
        raise InputError("base_altitude must lie above every take-off and landing point")
    ups = [climb_profile(h - z, period, v, a) for h, z in zip(heights, start[:, 2])]
    downs = [climb_profile(h - z, period, v, a)[::-1] for h, z in zip(heights, dest[:, 2])]
    base = np.array([len(u) - 1 + int(e) + len(d) - 1 for u, d, e in zip(ups, downs, end)])
    hold = _landing_holds(dest[:, :2], launch, base * period, layer, gap, period)
    lengths = base + hold
    out = np.empty((n, int(lengths.max()) + 1, 3))
    for i in range(n):
        k, e, w = len(ups[i]) - 1, int(end[i]), int(hold[i])
        out[i, :k + 1, :2] = start[i, :2]
        out[i, :k + 1, 2] = start[i, 2] + ups[i]
        out[i, k:k + e + 1, :2] = plan[i, :e + 1, :2]
        out[i, k:k + e + w + 1, 2] = heights[i]
        out[i, k + e:k + e + w + 1, :2] = dest[i, :2]
        out[i, k + e + w:lengths[i] + 1, :2] = dest[i, :2]
        out[i, k + e + w:lengths[i] + 1, 2] = dest[i, 2] + downs[i]
        out[i, lengths[i]:] = out[i, lengths[i]]
    climb_s = period * np.array([len(u) - 1 for u in ups], dtype=float)
    return out, period * np.arange(out.shape[1]), period * lengths.astype(float), hold, climb_s


def _landing_holds(dest, launch, flight, layer, gap, period):
    """Samples each UAV holds over its destination: of two destinations closer than the
    threshold, the lower UAV lands first and the higher one ``gap`` seconds later at least."""
    close = _pad_edges(dest, gap[1])
    below = [[] for _ in range(len(layer))]
    for i, j in close.tolist():
        lo, hi = (i, j) if layer[i] < layer[j] else (j, i)
        below[hi].append(lo)
    land = launch + flight
    hold = np.zeros(len(layer), dtype=np.int64)
    for u in np.argsort(layer, kind="stable").tolist():
        need = max([land[v] + gap[0] for v in below[u]], default=-np.inf)
        if need > land[u] + 1e-9:
            hold[u] = int(math.ceil((need - land[u]) / period - 1e-9))
            land[u] += hold[u] * period
    return hold
