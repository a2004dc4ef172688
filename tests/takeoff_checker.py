"""An independent checker of a take-off schedule, from its launch.json and paths.npz alone.

It imports numpy and json only, never uavstudy, and checks every pair of UAVs
its own way:

1. *Dense resampling.* Every UAV is placed on one absolute clock with a step
   ``dt`` (linear interpolation on its own flight clock, only while it is in
   the air: from its launch to its landing). A pair whose distance at every
   common grid instant is at least ``D + (v_i + v_j) dt`` (``v``: the UAVs'
   largest speeds between samples) cannot come closer than ``D`` between
   grid instants either, because every instant of the common flight is
   within ``dt`` of a grid instant inside it. Pairs whose common flight is
   shorter than ``dt`` are kept.
2. *Exact segment minima.* For each pair kept, the two shifted clocks'
   breakpoints are merged; between two consecutive breakpoints both UAVs
   fly straight, so the relative position is linear and the smallest
   distance on that piece has a closed form.

3. *Grounded UAVs* (``ground`` ``"present"`` or ``"occupied"`` in
   launch.json). A UAV waiting before its launch, or landed after its
   landing, is its column: the vertical segment from its pad (or its landing
   point) up ``occupied_height_m`` (0 for ``"present"``). For every flying
   UAV and every other UAV, the flyer's flight is cut at its own samples and
   at the other's launch (or landing); each piece flown while the other is
   on the ground is straight, and its distance to the column is the
   distance of two segments in space (Ericson's clamped closest points).

Use: ``check("DIR")`` returns the closest approach, the pairs closer than the
threshold and how many pairs the second step examined;
``check("DIR", launch_s=...)`` checks the same paths with other launch times.
"""
import json
import os

import numpy as np


def ground_of(folder):
    """The ground rule of launch.json and its column height (None under "absent")."""
    with open(os.path.join(folder, "launch.json"), encoding="utf-8") as fh:
        record = json.load(fh)
    rule = record.get("ground", "absent")
    if rule == "absent":
        return rule, None
    return rule, 0.0 if rule == "present" else float(record["occupied_height_m"])


def read(folder):
    """launch.json and paths.npz: launches, flights, clock, paths, threshold."""
    with open(os.path.join(folder, "launch.json"), encoding="utf-8") as fh:
        record = json.load(fh)
    with np.load(os.path.join(folder, "paths.npz"), allow_pickle=False) as z:
        positions = np.array(z["positions"], dtype=float)
        times = np.array(z["times"], dtype=float)
    return (np.array(record["launch_s"], dtype=float), np.array(record["flight_s"], dtype=float),
            times, positions, float(record["threshold_m"]))


def _interp(times, path, tau):
    """The path at flight times ``tau`` (straight between samples)."""
    return np.stack([np.interp(tau, times, path[:, c]) for c in range(3)], axis=-1)


def _piece_minimum(d0, d1):
    """Smallest distance of a relative position moving linearly from d0 to d1 (rows)."""
    v = d1 - d0
    vv = np.einsum("ij,ij->i", v, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(vv > 0, -np.einsum("ij,ij->i", d0, v) / vv, 0.0)
    u = np.clip(u, 0.0, 1.0)
    p = d0 + u[:, None] * v
    return np.sqrt(np.einsum("ij,ij->i", p, p))


def exact_pair(launch, flight, times, positions, i, j):
    """The exact smallest distance of UAVs i and j while both are in the air (inf: never)."""
    a = max(launch[i], launch[j])
    b = min(launch[i] + flight[i], launch[j] + flight[j])
    if a > b:
        return np.inf
    marks = np.concatenate([launch[i] + times, launch[j] + times, [a, b]])
    marks = np.unique(marks[(marks >= a) & (marks <= b)])
    pi = _interp(times, positions[i], marks - launch[i])
    pj = _interp(times, positions[j], marks - launch[j])
    d = pj - pi
    if marks.size == 1:
        return float(np.sqrt(d[0] @ d[0]))
    return float(_piece_minimum(d[:-1], d[1:]).min())


def segment_distance(p0, p1, q0, q1):
    """Distance in space of segments p0-p1 and q0-q1 (rows), by clamped closest points."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    den = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-15 * np.maximum(a * e, 1e-300),
                     np.clip((b * f - c * e) / den, 0.0, 1.0), 0.0)
        s = np.where(e > 0, s, np.clip(-c / a, 0.0, 1.0))  # q a point
        s = np.where(a > 0, s, 0.0)  # p a point
        t = np.where(e > 0, (b * s + f) / e, 0.0)
        # t outside [0, 1]: clamp it and recompute s for it
        t_c = np.clip(t, 0.0, 1.0)
        s = np.where((t != t_c) & (a > 0), np.clip((b * t_c - c) / a, 0.0, 1.0), s)
    t = t_c
    w = (p0 + s[:, None] * d1) - (q0 + t[:, None] * d2)
    return np.sqrt(np.einsum("ij,ij->i", w, w))


def ground_check(launch, flight, times, positions, thr, height):
    """Flights against the columns of the grounded UAVs (module notes, step 3).

    Returns the closest distance and the pairs (i, j), i < j, closer than thr.
    """
    n = launch.size
    pads = positions[:, 0]
    land = np.stack([_interp(times, positions[i], np.array([flight[i]]))[0] for i in range(n)])
    best, below = np.inf, set()
    step = np.sqrt((np.diff(positions, axis=1) ** 2).sum(axis=-1)).max()
    for i in range(n):
        air = times <= flight[i]
        tau_i = np.concatenate([times[air], [flight[i]]])
        pts = _interp(times, positions[i], tau_i)
        for j in range(n):
            if j == i:
                continue
            for foot, start, end in ((pads[j], -np.inf, launch[j]),
                                     (land[j], launch[j] + flight[j], np.inf)):
                horiz = np.sqrt(((pts[:, :2] - foot[:2]) ** 2).sum(axis=-1)).min()
                if horiz > thr + step:
                    continue
                # i's flight while j is on the ground, on the absolute clock
                a = max(launch[i], start)
                b = min(launch[i] + flight[i], end)
                if a >= b:
                    continue
                marks = np.concatenate([launch[i] + tau_i, [a, b]])
                marks = np.unique(marks[(marks >= a) & (marks <= b)])
                if marks.size < 2:
                    continue
                q = _interp(times, positions[i], marks - launch[i])
                top = foot + np.array([0.0, 0.0, height])
                d = segment_distance(q[:-1], q[1:], np.broadcast_to(foot, q[:-1].shape),
                                     np.broadcast_to(top, q[:-1].shape)).min()
                best = min(best, float(d))
                if d < thr:
                    below.add((min(i, j), max(i, j)))
    return best, sorted(below)


def check(folder, launch_s=None, dt=0.25, threshold=None):
    """Check every pair of a schedule's UAVs (see the module notes).

    Returns
    -------
    dict
        ``closest_m``, ``closest_pair``, ``pairs_below`` (list of (i, j)),
        ``threshold_m`` and ``n_examined``; with a grounded rule also
        ``ground``, ``closest_ground_m`` and ``pairs_below_ground``.
    """
    launch, flight, times, positions, thr = read(folder)
    if launch_s is not None:
        launch = np.asarray(launch_s, dtype=float)
    if threshold is not None:
        thr = float(threshold)
    n = launch.size
    # the largest speed of each UAV between samples while it is in the air
    step = np.diff(positions, axis=1)
    speed = np.sqrt((step ** 2).sum(axis=-1)) / np.diff(times)[None, :]
    speed = np.where(times[None, :-1] < flight[:, None], speed, 0.0).max(axis=1)
    grid = np.arange(launch.min(), (launch + flight).max() + dt, dt)
    dense = np.full((n, grid.size, 3), np.nan)
    for i in range(n):
        tau = grid - launch[i]
        air = (tau >= 0) & (tau <= flight[i])
        dense[i, air] = _interp(times, positions[i], tau[air])
    best, best_pair, below, examined = np.inf, (-1, -1), [], 0
    for i in range(n - 1):
        d = dense[i + 1:] - dense[i]
        dist = np.sqrt((d ** 2).sum(axis=-1))  # NaN where one is not in the air
        with np.errstate(invalid="ignore"):
            near = np.nanmin(np.where(np.isnan(dist), np.inf, dist), axis=1)
        js = np.arange(i + 1, n)
        a = np.maximum(launch[i], launch[js])
        b = np.minimum(launch[i] + flight[i], launch[js] + flight[js])
        short = (b >= a) & (b - a < dt)
        keep = (near < thr + (speed[i] + speed[js]) * dt) | short
        for j in js[keep].tolist():
            examined += 1
            m = exact_pair(launch, flight, times, positions, i, j)
            if m < best:
                best, best_pair = m, (i, j)
            if m < thr:
                below.append((i, j))
    out = {"closest_m": best, "closest_pair": best_pair, "pairs_below": below,
           "threshold_m": thr, "n_examined": examined}
    rule, height = ground_of(folder)
    if rule != "absent":
        g_best, g_below = ground_check(launch, flight, times, positions, thr, height)
        out.update(ground=rule, closest_ground_m=g_best, pairs_below_ground=g_below,
                   pairs_below=sorted(set(below) | set(g_below)))
    return out


# --- a kept draw of the flown acceptance test (uavstudy fly --keep K) -------------------------
def read_draw(path):
    """draw_K.npz: the global clock, every UAV's true position at every step, 2R, the rule."""
    with np.load(path, allow_pickle=False) as z:
        return (np.array(z["times"], dtype=float), np.array(z["positions"], dtype=float),
                float(z["collision_radius_m"]), str(z["ground"]))


def _step_pair_minimum(pi, pj):
    """Exact smallest distance of two UAVs over their common steps (rows: steps, NaN: absent).

    Straight flight between consecutive steps where both take part; an instant shared by
    the two alone (one's last step is the other's first) counts at that instant.
    """
    both = ~(np.isnan(pi[:, 0]) | np.isnan(pj[:, 0]))
    if not both.any():
        return np.inf
    d = pj - pi
    seg = both[:-1] & both[1:]
    best = np.inf
    if seg.any():
        best = float(_piece_minimum(d[:-1][seg], d[1:][seg]).min())
    lone = both.copy()
    lone[:-1] &= ~seg
    lone[1:] &= ~seg
    if lone.any():
        best = min(best, float(np.sqrt((d[lone] ** 2).sum(axis=-1)).min()))
    return best


def recount_draw(path, every=25, threshold=None):
    """Recount a kept draw's pairs closer than 2R from its file alone (see the notes below).

    1. *Coarse instants.* Every ``every``-th step (and the last) the distance of every pair
       taking part is taken. A UAV moves at most ``v dt`` between steps ``dt`` apart (``v``
       its largest speed between consecutive steps); every instant of a pair's common
       flight lies within ``every`` steps of a coarse instant inside it, or the common flight
       is shorter than ``every`` steps. So a pair whose every coarse distance is at least
       ``D + (v_i + v_j) every dt`` never comes closer than ``D``; the others are kept.
    2. *Exact step minima.* For each pair kept, the closed form over every common step.

    Returns
    -------
    dict
        ``pairs_below`` (list of (i, j)), ``pair_min_m`` (their closest approaches),
        ``closest_m`` and ``closest_pair`` among the pairs examined, ``threshold_m`` and
        ``n_examined``.
    """
    times, pos, radius, ground = read_draw(path)
    thr = 2.0 * radius if threshold is None else float(threshold)
    n, m, _ = pos.shape
    present = ~np.isnan(pos[..., 0])
    dt = float(np.max(np.diff(times)))
    step = np.sqrt((np.diff(pos, axis=1) ** 2).sum(axis=-1)) / np.diff(times)[None, :]
    speed = np.nanmax(np.where(np.isnan(step), 0.0, step), axis=1)
    coarse = np.unique(np.r_[np.arange(0, m, every), m - 1])
    first = np.argmax(present, axis=1)
    last = m - 1 - np.argmax(present[:, ::-1], axis=1)
    best, best_pair, below, mins, examined = np.inf, (-1, -1), [], [], 0
    for i in range(n - 1):
        d = pos[i + 1:, coarse] - pos[i, coarse]
        dist = np.sqrt((d ** 2).sum(axis=-1))
        with np.errstate(invalid="ignore"):
            near = np.min(np.where(np.isnan(dist), np.inf, dist), axis=1)
        js = np.arange(i + 1, n)
        lo = np.maximum(first[i], first[js])
        hi = np.minimum(last[i], last[js])
        short = (hi >= lo) & (hi - lo < every)
        keep = (hi >= lo) & ((near < thr + (speed[i] + speed[js]) * every * dt) | short)
        for j in js[keep].tolist():
            examined += 1
            mn = _step_pair_minimum(pos[i], pos[j])
            if mn < best:
                best, best_pair = mn, (i, j)
            if mn < thr:
                below.append((i, j))
                mins.append(mn)
    return {"pairs_below": below, "pair_min_m": mins, "closest_m": best,
            "closest_pair": best_pair, "threshold_m": thr, "n_examined": examined,
            "ground": ground}
