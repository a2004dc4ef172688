"""Collision detection at the samples: four implementations that give the same answer bit for bit.

Paper section 3.3.1, the geometric check; :ref:`methods-icdab-detection`. Each
computes the squared distance the same way, ``dx*dx + dy*dy + dz*dz``
(:func:`uavstudy._kernels.grid._sq`), and compares it with ``threshold**2``:

* ``brute`` -- every pair, every sample: the reference the tests trust;
* ``sweep`` -- same-sample checks only: the points of each sample sorted by x,
  each compared with its followers while their x gap is below the threshold
  (sort and sweep);
* ``grid`` -- same-sample checks only: a uniform grid in (x, y) with cells one
  threshold wide; each point meets the points of its own and adjacent cells;
* ``kdtree`` -- any clocks and time thresholds: a :class:`scipy.spatial.cKDTree`
  over (x, y, z, scaled time) proposes candidate pairs, which are then checked
  exactly.

Each returns its events ``(i, j, sample)`` (``(i, j, sample_i, sample_j)``
with clocks), ``i < j``, unsorted; :mod:`.detection` sorts them and builds
the report.
"""
from __future__ import annotations

import numpy as np

from .._kernels.grid import _cell_pairs, _sq


def _points(pos: np.ndarray, act):
    """Flatten (uav, sample) points, active ones only: (uav, sample, xyz)."""
    n, s, _ = pos.shape
    uav = np.repeat(np.arange(n, dtype=np.int64), s)
    smp = np.tile(np.arange(s, dtype=np.int64), n)
    xyz = pos.reshape(-1, 3)
    if act is not None:
        keep = act.reshape(-1)
        uav, smp, xyz = uav[keep], smp[keep], xyz[keep]
    return uav, smp, xyz


def _orient(ua, ub, sa, sb):
    """Events (i, j, sample_i, sample_j) with i < j from unordered point pairs."""
    swap = ua > ub
    i = np.where(swap, ub, ua)
    j = np.where(swap, ua, ub)
    si = np.where(swap, sb, sa)
    sj = np.where(swap, sa, sb)
    return np.column_stack([i, j, si, sj])


# --- same sample ----------------------------------------------------------------
def _brute_same(pos, thr, act):
    """Reference: every pair (i, j > i) at every sample."""
    n, s, _ = pos.shape
    thr2 = thr * thr
    out = []
    for i in range(n - 1):
        d = pos[i + 1:] - pos[i]
        hit = _sq(d[..., 0], d[..., 1], d[..., 2]) < thr2
        if act is not None:
            hit &= act[i + 1:] & act[i]
        jj, ss = np.nonzero(hit)
        if jj.size:
            out.append(np.column_stack([np.full(jj.size, i), jj + i + 1, ss]))
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _sweep_same(pos, thr, act):
    """Sort and sweep: within each sample, points sorted by x meet their followers."""
    n, s, _ = pos.shape
    if n < 2:
        return np.zeros((0, 3), dtype=np.int64)
    x = np.ascontiguousarray(pos[:, :, 0].T)  # (sample, uav)
    if act is not None:
        x = np.where(act.T, x, np.inf)  # inactive points sort last and meet nobody
    order = np.argsort(x, axis=1, kind="stable")
    x = np.take_along_axis(x, order, axis=1).reshape(-1)
    y = np.take_along_axis(pos[:, :, 1].T, order, axis=1).reshape(-1)
    z = np.take_along_axis(pos[:, :, 2].T, order, axis=1).reshape(-1)
    uav = order.reshape(-1)
    thr2 = thr * thr
    a = np.flatnonzero((np.arange(s * n) % n) < n - 1)
    out = []
    shift = 1
    while a.size:
        a = a[(a % n) + shift < n]  # the follower must be in the same sample's row
        b = a + shift
        with np.errstate(invalid="ignore"):  # inactive points sit at +inf
            dx = x[b] - x[a]
            ok = dx * dx < thr2  # sorted by x: farther followers only widen the gap
        a, b, dx = a[ok], b[ok], dx[ok]
        hit = _sq(dx, y[b] - y[a], z[b] - z[a]) < thr2
        if hit.any():
            ha, hb = a[hit], b[hit]
            ev = _orient(uav[ha], uav[hb], ha // n, hb // n)
            out.append(ev[:, :3])
        shift += 1
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _grid_same(pos, thr, act, block_points: int = 400_000):
    """Uniform grid in (x, y) with cells one threshold wide, per sample.

    Two points closer than the threshold lie in the same or in adjacent cells,
    so each point meets the later points of its own cell and every point of
    four of its eight neighbour cells (the other four see it from their side).
    Samples are processed in blocks to bound memory.
    """
    n, s, _ = pos.shape
    if n < 2:
        return np.zeros((0, 3), dtype=np.int64)
    per_block = max(1, block_points // n)
    out = []
    for lo in range(0, s, per_block):
        hi = min(s, lo + per_block)
        sub_act = None if act is None else act[:, lo:hi]
        ev = _grid_block(pos[:, lo:hi], thr, sub_act)
        if ev.shape[0]:
            ev[:, 2] += lo
            out.append(ev)
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _grid_block(pos, thr, act):
    uav, smp, xyz = _points(pos, act)
    if uav.size < 2:
        return np.zeros((0, 3), dtype=np.int64)
    cell = thr * (1.0 + 1e-9)  # a hair wider than the threshold: rounding never skips a cell
    order, blocks = _cell_pairs(smp, (xyz[:, 0], xyz[:, 1]), (cell, cell))
    uav, smp = uav[order], smp[order]
    x, y, z = (np.ascontiguousarray(xyz[order, c]) for c in range(3))
    thr2 = thr * thr
    out = []
    for a, b in blocks:
        hit = _sq(x[b] - x[a], y[b] - y[a], z[b] - z[a]) < thr2
        if hit.any():
            ha, hb = a[hit], b[hit]
            out.append(_orient(uav[ha], uav[hb], smp[ha], smp[hb])[:, :3])
    return np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)


def _kdtree_same(pos, thr, act):
    """A k-d tree over (x, y, z, sample * 3 * threshold): only same-sample pairs are near."""
    uav, smp, xyz = _points(pos, act)
    key = smp.astype(float) * (3.0 * thr)
    ev4 = _kdtree_pairs(uav, smp, xyz, key, thr, same_key=True, clock=None, tau=None)
    return ev4[:, :3]


# --- per-UAV clocks and time thresholds ---------------------------------------------
def _brute_clock(pos, thr, clock, tau, act):
    """Reference: every pair, every pair of samples whose times are close enough."""
    n, s, _ = pos.shape
    thr2 = thr * thr
    out = []
    for i in range(n - 1):
        for j in range(i + 1, n):
            if tau is None:
                tmatch = clock[i][:, None] == clock[j][None, :]
            else:
                tmatch = np.abs(clock[i][:, None] - clock[j][None, :]) <= tau
            d = pos[j][None, :, :] - pos[i][:, None, :]
            hit = tmatch & (_sq(d[..., 0], d[..., 1], d[..., 2]) < thr2)
            if act is not None:
                hit &= act[i][:, None] & act[j][None, :]
            si, sj = np.nonzero(hit)
            if si.size:
                out.append(np.column_stack([np.full(si.size, i), np.full(si.size, j), si, sj]))
    return np.concatenate(out) if out else np.zeros((0, 4), dtype=np.int64)


def _kdtree_clock(pos, thr, clock, tau, act):
    """A k-d tree over (x, y, z, scaled time); candidates are then checked exactly."""
    n, s, _ = pos.shape
    uav, smp, xyz = _points(pos, act)
    t = clock.reshape(-1) if act is None else clock.reshape(-1)[act.reshape(-1)]
    if tau is None or tau == 0.0:
        # exact time matches: number the distinct times, put them 3 thresholds apart
        _, group = np.unique(t, return_inverse=True)
        key = group.astype(float) * (3.0 * thr)
        return _kdtree_pairs(uav, smp, xyz, key, thr, same_key=True, clock=t, tau=0.0)
    key = t * (thr / tau)  # |dt| <= tau  <=>  |key difference| <= thr
    return _kdtree_pairs(uav, smp, xyz, key, thr, same_key=False, clock=t, tau=tau)


def _kdtree_pairs(uav, smp, xyz, key, thr, *, same_key, clock, tau):
    from scipy.spatial import cKDTree

    if uav.size < 2:
        return np.zeros((0, 4), dtype=np.int64)
    pts = np.column_stack([xyz, key])
    tree = cKDTree(pts, balanced_tree=False, compact_nodes=False)
    # a hair wider than the threshold, so rounding in the scaled time never drops a pair
    cand = tree.query_pairs(r=thr * (1.0 + 1e-9), p=np.inf, output_type="ndarray")
    if cand.size == 0:
        return np.zeros((0, 4), dtype=np.int64)
    a, b = cand[:, 0], cand[:, 1]
    ok = uav[a] != uav[b]
    if same_key:
        ok &= key[a] == key[b]
    else:
        ok &= np.abs(clock[a] - clock[b]) <= tau
    a, b = a[ok], b[ok]
    d = xyz[b] - xyz[a]
    hit = _sq(d[:, 0], d[:, 1], d[:, 2]) < thr * thr
    a, b = a[hit], b[hit]
    return _orient(uav[a], uav[b], smp[a], smp[b])
