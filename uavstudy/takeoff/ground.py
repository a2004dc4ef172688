"""The ground rule of a take-off: what a UAV is before its launch and after its landing.

Beyond the paper. Three rules, the threshold ``D = 2R + margin`` throughout:

``"absent"`` (the take-off chapters' default)
    A waiting or landed UAV is not there: it is brought to its pad at its
    launch and cleared from its destination on landing.
``"present"`` (chapter 4's rule)
    A waiting UAV is a point on its pad and a landed one a point on its
    destination; a flying UAV must keep ``D`` from it, as from any UAV.
``"occupied"``
    A UAV on its pad -- waiting, or landed on its destination -- is an
    obstacle: a vertical cylinder of radius ``R`` above the pad up to the
    height ``occupied_height`` (:data:`OCCUPIED_HEIGHT_M`, 1 m: the vehicle
    and the air its rotors stir), with round ends, the union of the spheres
    of radius ``R`` centred on its *column*, the vertical segment from the
    pad to that height. A flying UAV (a sphere of radius ``R``) meets it when
    its centre comes closer than ``D`` to the column. ``"present"`` is the
    same rule with a column of height 0.

Under a rule where grounded UAVs count, two pads (or two destinations)
closer than ``D`` can never both be kept: the first UAV to launch (or the
last to land) is within ``D`` of the other's column. :func:`check_pads`
refuses such swarms with one line.

*Forbidden shifts.* With ``s = L_j - L_i``, UAV ``j`` waits on its pad at
UAV ``i``'s flight time ``tau`` when ``tau < s``, and sits on its
destination when ``tau > s + F_j`` (``F_j``: its flight). Let ``E`` be the
flight times at which ``i`` is within ``D`` of ``j``'s pad column, and
``E'`` of its destination column (:func:`column_windows`: exact, straight
flight between samples). Then ``i`` meets the waiting ``j`` exactly when
``s > min E`` and the landed ``j`` when ``s < max E' - F_j``: each column a
UAV's path passes forbids a half-line of shifts -- ``j`` must launch before
``i`` reaches its pad, and land after ``i`` has passed its destination.
:func:`ground_intervals` gives them, with infinite ends, in the format of
:class:`.shifts.ForbiddenShifts`, where they join the pairs' conflicts in
the air.

*Exact windows.* Over one straight segment ``A + u V`` (``0 <= u <= d``),
the points within ``D`` of a vertical column from ``P`` to ``P + H z`` form
a convex set (a capsule): the part of the infinite cylinder of radius ``D``
around the column's axis with ``P_z <= z <= P_z + H``, and the two balls of
radius ``D`` at its ends. Each piece meets the line in an interval of ``u``
(a quadratic inequality, with a linear one for the slab), and their union,
the capsule's, is one interval.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import InputError, choice, real

__all__ = ["GROUND_RULES", "OCCUPIED_HEIGHT_M", "GroundRule", "check_pads",
           "column_distance", "column_windows", "ground_intervals", "ground_rule"]

#: The ground rules of a take-off.
GROUND_RULES = ("absent", "present", "occupied")
#: Height of a grounded UAV's column under the ``"occupied"`` rule, metres.
OCCUPIED_HEIGHT_M = 1.0


@dataclass(frozen=True)
class GroundRule:
    """A ground rule: its name and the height of a grounded UAV's column (0 for ``"present"``).

    Attributes
    ----------
    name : {'absent', 'present', 'occupied'}
    height_m : float or None
        The column's height, metres (None under ``"absent"``).
    """

    name: str = "absent"
    height_m: float | None = None

    @property
    def grounded_count(self) -> bool:
        """Whether waiting and landed UAVs count."""
        return self.name != "absent"

    def settings(self) -> dict:
        """JSON-able: ``ground`` and, where grounded UAVs count, ``occupied_height_m``."""
        out = {"ground": self.name}
        if self.grounded_count:
            out["occupied_height_m"] = self.height_m
        return out


def ground_rule(name="absent", height: float | None = None) -> GroundRule:
    """A :class:`GroundRule` from its name (or a rule) and, for ``"occupied"``, its height.

    Examples
    --------
    >>> ground_rule("occupied")
    GroundRule(name='occupied', height_m=1.0)
    >>> ground_rule("present").height_m
    0.0
    """
    if isinstance(name, GroundRule):
        if height is not None and name.height_m != height:
            raise InputError("give the ground rule's height once")
        return name
    rule = choice(name, "ground", GROUND_RULES)
    if rule == "absent":
        if height is not None:
            raise InputError("occupied_height applies only to the 'occupied' ground rule")
        return GroundRule("absent", None)
    if rule == "present":
        if height not in (None, 0, 0.0):
            raise InputError("the 'present' ground rule has no height (use 'occupied')")
        return GroundRule("present", 0.0)
    h = OCCUPIED_HEIGHT_M if height is None else real(height, "occupied_height", minimum=0.0,
                                                      maximum=100.0)
    return GroundRule("occupied", float(h))


def _landing_points(positions, times, flight_s) -> np.ndarray:
    """Each UAV's position at its landing (interpolated when it lands between samples)."""
    t = np.asarray(times, dtype=float)
    out = np.empty((positions.shape[0], 3))
    for c in range(3):
        out[:, c] = [np.interp(f, t, positions[i, :, c]) for i, f in enumerate(flight_s)]
    return out


def check_pads(positions, times, flight_s, threshold: float, rule: GroundRule) -> None:
    """Refuse, with one line, pads or destinations closer than the threshold where they count."""
    if not rule.grounded_count:
        return
    from scipy.spatial import cKDTree

    pos = np.asarray(positions, dtype=float)
    for what, points in (("pads", pos[:, 0]),
                         ("destinations", _landing_points(pos, times, flight_s))):
        pairs = cKDTree(points).query_pairs(threshold, output_type="ndarray")
        if pairs.size:
            d = np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1)
            pairs, d = pairs[d < threshold], d[d < threshold]
        if pairs.size:
            k = int(np.argmin(d))
            a, b = sorted(pairs[k].tolist())
            raise InputError(
                f"under the '{rule.name}' ground rule no schedule keeps {len(d)} pairs of "
                f"{what} closer than the threshold {threshold:g} m (UAVs {a} and {b}: "
                f"{d[k]:.3f} m apart); lay them out at least that far apart (uavstudy "
                f"generate --pads grid:SPACING) or use the 'absent' rule")


def _inside(alpha, beta, gamma, length):
    from ._kernel import inside_range

    return inside_range(alpha, beta, gamma, length)


def column_windows(a0, da, A, V, P, height: float, threshold: float):
    """The flight times at which straight segments come within ``threshold`` of columns.

    Parameters
    ----------
    a0, da : numpy.ndarray, shape (p,)
        Each segment's start on its UAV's flight clock, and its duration.
    A, V : numpy.ndarray, shape (p, 3)
        Its start point and velocity.
    P : numpy.ndarray, shape (p, 3)
        The foot of the column it is paired with (the column rises ``height``).
    height, threshold : float

    Returns
    -------
    (lo, hi, ok)
        The closed range ``[lo, hi]`` of flight times (``a0 + u``) at which the
        segment is within ``threshold`` of the column (strictly closer inside
        it), and whether there is one (module notes).

    Examples
    --------
    A UAV 0.5 m beside a 1 m column, climbing at 1 m/s from its foot: within
    1 m of it from its launch until it is 1.866 m up (0.866 m above the top).

    >>> lo, hi, ok = column_windows(np.zeros(1), np.full(1, 4.0), np.array([[0.5, 0, 0]]),
    ...                             np.array([[0, 0, 1.0]]), np.zeros((1, 3)), 1.0, 1.0)
    >>> float(lo[0]), round(float(hi[0]), 3), bool(ok[0])
    (0.0, 1.866, True)
    """
    d2 = threshold * threshold
    rel = A - P
    lo = np.full(a0.shape, np.inf)
    hi = np.full(a0.shape, -np.inf)
    # the balls at the column's two ends
    for top in ((0.0, height) if height > 0 else (0.0,)):
        c = rel - np.array([0.0, 0.0, top])
        b_lo, b_hi, b_ok = _inside((V * V).sum(-1), (c * V).sum(-1), (c * c).sum(-1) - d2, da)
        lo = np.where(b_ok, np.minimum(lo, b_lo), lo)
        hi = np.where(b_ok, np.maximum(hi, b_hi), hi)
    if height > 0:  # the cylinder around the axis, between the ends
        h_lo, h_hi, h_ok = _inside((V[:, :2] ** 2).sum(-1), (rel[:, :2] * V[:, :2]).sum(-1),
                                   (rel[:, :2] ** 2).sum(-1) - d2, da)
        vz, z = V[:, 2], rel[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u1 = np.where(vz != 0.0, -z / vz, 0.0)
            u2 = np.where(vz != 0.0, (height - z) / vz, da)
        flat = vz == 0.0
        s_lo = np.where(flat, 0.0, np.maximum(np.minimum(u1, u2), 0.0))
        s_hi = np.where(flat, da, np.minimum(np.maximum(u1, u2), da))
        s_ok = np.where(flat, (z >= 0.0) & (z <= height), s_lo <= s_hi)
        c_lo, c_hi = np.maximum(h_lo, s_lo), np.minimum(h_hi, s_hi)
        c_ok = h_ok & s_ok & (c_lo <= c_hi)
        lo = np.where(c_ok, np.minimum(lo, c_lo), lo)
        hi = np.where(c_ok, np.maximum(hi, c_hi), hi)
    ok = lo <= hi
    return a0 + lo, a0 + hi, ok


def column_distance(A, B, P, height: float) -> np.ndarray:
    """Distance in space of each segment ``A``-``B`` to the column from ``P`` up ``height``.

    The squared distance to a vertical segment, along a straight segment, is
    the horizontal part (a quadratic) plus the vertical overshoot below the
    foot or above the top (piecewise linear, squared): the smallest value of
    each of the three quadratic pieces over its own range of the segment.
    """
    d = B - A
    rel = A - P
    out = np.full(A.shape[0], np.inf)
    hz = (rel[:, :2] ** 2).sum(-1), 2.0 * (rel[:, :2] * d[:, :2]).sum(-1), (d[:, :2] ** 2).sum(-1)
    z0, dz = rel[:, 2], d[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        cuts = [np.where(dz != 0, (level - z0) / dz, np.nan) for level in (0.0, height)]
    edges = np.sort(np.column_stack([np.zeros_like(z0), np.clip(np.nan_to_num(cuts[0], nan=0.0),
                                                                  0, 1),
                                     np.clip(np.nan_to_num(cuts[1], nan=0.0), 0, 1),
                                     np.ones_like(z0)]), axis=1)
    for k in range(3):
        u_lo, u_hi = edges[:, k], edges[:, k + 1]
        mid = 0.5 * (u_lo + u_hi)
        z_mid = z0 + mid * dz
        below, above = z_mid < 0.0, z_mid > height
        # overshoot o(u) = o0 + o1 u on this piece
        o0 = np.where(below, -z0, np.where(above, z0 - height, 0.0))
        o1 = np.where(below, -dz, np.where(above, dz, 0.0))
        a = hz[2] + o1 * o1
        b = hz[1] + 2.0 * o0 * o1
        c = hz[0] + o0 * o0
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(a > 0, np.clip(-b / (2.0 * a), u_lo, u_hi), u_lo)
        val = np.minimum(np.minimum(a * u * u + b * u + c, a * u_lo * u_lo + b * u_lo + c),
                         a * u_hi * u_hi + b * u_hi + c)
        out = np.minimum(out, np.maximum(val, 0.0))
    return np.sqrt(out)


def _candidate_pairs(seg, columns: np.ndarray, owner: np.ndarray, reach: float, height: float):
    """Segment-column pairs of two different UAVs that may come within ``reach``.

    Only segments lower than the highest column's top plus the reach can;
    among those, the balls around the segments' and the columns' midpoints.
    """
    from scipy.spatial import cKDTree

    low = np.minimum(seg.p0[:, 2], seg.p1[:, 2]) < columns[:, 2].max() + height + reach
    idx = np.flatnonzero(low)
    if idx.size == 0 or columns.shape[0] == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    mid = 0.5 * (seg.p0[idx] + seg.p1[idx])
    half = 0.5 * seg.length[idx]
    centre = columns + np.array([0.0, 0.0, 0.5 * height])
    radius = reach + 0.5 * height + float(half.max())
    found = cKDTree(mid).sparse_distance_matrix(cKDTree(centre), radius, output_type="ndarray")
    e, c = idx[found["i"]], found["j"].astype(np.int64)
    keep = (found["v"] < reach + 0.5 * height + half[found["i"]] + 1e-9) & \
        (seg.uav[e] != owner[c])
    return e[keep], c[keep]


def ground_windows(positions, times, flight_s, threshold: float, rule: GroundRule):
    """Every flight's windows near the other UAVs' pad and destination columns.

    Returns
    -------
    dict
        ``flyer``, ``other``, ``kind`` (0: the other's pad, 1: its
        destination), ``lo``, ``hi`` (flight times of the flyer, the closed
        window of one segment), ``segment`` (index into the air segments)
        and ``segments`` (:func:`._segments.air_segments`).
    """
    from ._segments import air_segments

    pos = np.asarray(positions, dtype=float)
    flight = np.asarray(flight_s, dtype=float)
    n = pos.shape[0]
    seg = air_segments(pos, np.asarray(times, dtype=float), flight)
    columns = np.concatenate([pos[:, 0], _landing_points(pos, times, flight)])
    owner = np.concatenate([np.arange(n), np.arange(n)])
    e, c = _candidate_pairs(seg, columns, owner, threshold, rule.height_m)
    dur = np.where(seg.duration > 0, seg.duration, 1.0)
    vel = (seg.p1 - seg.p0) / dur[:, None]
    lo, hi, ok = column_windows(seg.start[e], seg.duration[e], seg.p0[e], vel[e], columns[c],
                                rule.height_m, threshold)
    return {"flyer": seg.uav[e][ok], "other": owner[c][ok], "kind": (c >= n)[ok].astype(np.int64),
            "lo": lo[ok], "hi": hi[ok], "segment": e[ok], "column": c[ok], "segments": seg,
            "columns": columns}


def ground_intervals(positions, times, flight_s, threshold: float, rule: GroundRule):
    """The shifts ``s = L_j - L_i`` (pairs ``i < j``) at which a flight meets a grounded UAV.

    Module notes: each pad column a flight passes forbids ``(min E, inf)``
    of its pair's shift, each destination column ``(-inf, max E' - F_j)``,
    written for the pair ``i < j`` (the side that waits or has landed may be
    either).

    Returns
    -------
    (i, j, lo, hi)
        Open intervals with one infinite end; not merged.
    """
    flight = np.asarray(flight_s, dtype=float)
    w = ground_windows(positions, times, flight, threshold, rule)
    n = np.asarray(positions).shape[0]
    out_i, out_j, out_lo, out_hi = [], [], [], []
    for kind in (0, 1):
        at = w["kind"] == kind
        f, o = w["flyer"][at], w["other"][at]
        key = f * n + o
        if key.size == 0:
            continue
        uniq, inv = np.unique(key, return_inverse=True)
        if kind == 0:  # the first time the flyer comes near the other's pad
            edge = np.full(uniq.size, np.inf)
            np.minimum.at(edge, inv, w["lo"][at])
        else:  # the last time it leaves the other's destination
            edge = np.full(uniq.size, -np.inf)
            np.maximum.at(edge, inv, w["hi"][at])
        fly, other = uniq // n, uniq % n
        if kind == 0:  # forbidden: s = L_other - L_fly > edge
            s_lo, s_hi = edge, np.full(edge.size, np.inf)
        else:  # forbidden: s < edge - F_other
            s_lo, s_hi = np.full(edge.size, -np.inf), edge - flight[other]
        first = fly < other  # the pair (fly, other) as (i, j) ...
        out_i.append(np.where(first, fly, other))
        out_j.append(np.where(first, other, fly))
        out_lo.append(np.where(first, s_lo, -s_hi))  # ... or as (other, fly): -s
        out_hi.append(np.where(first, s_hi, -s_lo))
    if not out_i:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, np.zeros(0), np.zeros(0)
    return tuple(np.concatenate(x) for x in (out_i, out_j, out_lo, out_hi))
