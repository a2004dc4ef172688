"""Compiled forbidden shifts: the block hierarchy's refinement and the closed form, pair by pair.

Beyond the paper; the loops of :mod:`._tree` and :mod:`._kernel`, compiled by
numba (cached on disk after the first call). :func:`block_pairs` is the broad
phase: a uniform grid over the top blocks' balls (and the pieces of single
long segments) meets each ball with those of its own and of half its
neighbour cells. :func:`refine` takes each top-block pair down the hierarchy
(the rules of :meth:`._tree.PathTree.forbidden`) to the exact interval of
:func:`._kernel.forbidden_interval`. Every operation is that of the array
code, in the same order -- numpy's ``minimum`` and ``maximum`` included
(:func:`_mn`, :func:`_mx`: on a tie, the second argument) -- so the
intervals are the same bits.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["cell_entries", "pair_intervals", "union_by_pair"]

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_JIT)
def _mn(a, b):
    return a if a < b else b


@njit(**_JIT)
def _mx(a, b):
    return a if a > b else b


@njit(**_JIT)
def _roots(alpha, beta, gamma):
    disc = beta * beta - alpha * gamma
    real = alpha > 0.0 and disc > 0.0
    root = math.sqrt(disc if real else 1.0)
    q = -(beta + math.copysign(root, beta))
    r1 = q / (alpha if real else 1.0)
    r2 = gamma / (q if real else 1.0)
    return _mn(r1, r2), _mx(r1, r2), real


@njit(**_JIT)
def _inside(alpha, beta, gamma, length):
    r_lo, r_hi, real = _roots(alpha, beta, gamma)
    if alpha > 0.0:
        lo, hi = _mx(r_lo, 0.0), _mn(r_hi, length)
        return lo, hi, real and lo <= hi
    return 0.0, length, gamma < 0.0


@njit(**_JIT)
def _edge(f_lo, f_hi, s0, s1, s2, v0, v1, v2, vv, length, f0, rate, d2):
    lo, hi, ok = _inside(vv, s0 * v0 + s1 * v1 + s2 * v2, (s0 * s0 + s1 * s1 + s2 * s2) - d2,
                         length)
    e0, e1 = f0 + rate * lo, f0 + rate * hi
    f_lo = _mn(f_lo, _mn(e0, e1) if ok else np.inf)
    f_hi = _mx(f_hi, _mx(e0, e1) if ok else -np.inf)
    return f_lo, f_hi


@njit(**_JIT)
def _interval(a0, da, A0, A1, A2, V0, V1, V2, b0, db, B0, B1, B2, W0, W1, W2, d2):
    """:func:`._kernel._interval` for one pair (``V``: segment a's velocity, ``W``: b's)."""
    c0, c1, c2 = B0 - A0, B1 - A1, B2 - A2
    f_lo, f_hi = np.inf, -np.inf
    n0, n1, n2 = -V0, -V1, -V2
    ww = W0 * W0 + W1 * W1 + W2 * W2
    vv = V0 * V0 + V1 * V1 + V2 * V2
    m = -da
    f_lo, f_hi = _edge(f_lo, f_hi, c0, c1, c2, W0, W1, W2, ww, db, 0.0, -1.0, d2)
    f_lo, f_hi = _edge(f_lo, f_hi, c0 + m * V0, c1 + m * V1, c2 + m * V2, W0, W1, W2, ww, db,
                       da, -1.0, d2)
    f_lo, f_hi = _edge(f_lo, f_hi, c0, c1, c2, n0, n1, n2, vv, da, 0.0, 1.0, d2)
    f_lo, f_hi = _edge(f_lo, f_hi, c0 + db * W0, c1 + db * W1, c2 + db * W2, n0, n1, n2, vv, da,
                       -db, 1.0, d2)
    e0, e1, e2 = W0 - V0, W1 - V1, W2 - V2
    ee = e0 * e0 + e1 * e1 + e2 * e2
    if ee > 0.0:
        inv = 1.0 / ee
        kc = -(c0 * e0 + c1 * e1 + c2 * e2) * inv
        p0, p1, p2 = c0 + kc * e0, c1 + kc * e1, c2 + kc * e2
        kv = -(V0 * e0 + V1 * e1 + V2 * e2) * inv
        q0, q1, q2 = V0 + kv * e0, V1 + kv * e1, V2 + kv * e2
        k_lo, k_hi, good = _roots(q0 * q0 + q1 * q1 + q2 * q2, -(p0 * q0 + p1 * q1 + p2 * q2),
                                  (p0 * p0 + p1 * p1 + p2 * p2) - d2)
        for side in range(2):
            k = (k_lo if side == 0 else k_hi) if good else 0.0
            mk = -k
            w = -((c0 + mk * V0) * e0 + (c1 + mk * V1) * e1 + (c2 + mk * V2) * e2) * inv
            u = w + k
            hit = good and u >= 0.0 and u <= da and w >= 0.0 and w <= db
            f_lo = _mn(f_lo, k if hit else np.inf)
            f_hi = _mx(f_hi, k if hit else -np.inf)
    base = a0 - b0
    return base + f_lo, base + f_hi


@njit(**_JIT)
def _span(times, flight, n_seg, uav, level, block):
    size = 1 << level
    first = block * size
    end = min(first + size, n_seg[uav])
    return times[first], _mn(times[end], flight[uav])


@njit(**_JIT)
def _segment(points, times, flight, uav, k):
    start = times[k]
    dur = _mn(times[k + 1], flight[uav]) - start
    v0 = (points[uav, k + 1, 0] - points[uav, k, 0]) / dur
    v1 = (points[uav, k + 1, 1] - points[uav, k, 1]) / dur
    v2 = (points[uav, k + 1, 2] - points[uav, k, 2]) / dur
    return start, dur, v0, v1, v2


@njit(**_JIT)
def _push(buf, m, i, j, lo, hi):
    """Append one interval to ``buf`` (i, j, lo, hi arrays), growing it when full."""
    oi, oj, olo, ohi = buf
    if m == oi.size:
        oi = np.concatenate((oi, np.empty(oi.size, np.int64)))
        oj = np.concatenate((oj, np.empty(oj.size, np.int64)))
        olo = np.concatenate((olo, np.empty(olo.size)))
        ohi = np.concatenate((ohi, np.empty(ohi.size)))
    oi[m], oj[m], olo[m], ohi[m] = i, j, lo, hi
    return (oi, oj, olo, ohi), m + 1


@njit(**_JIT)
def _refine(buf, m, stack, ua, la, ba, ub, lb, bb, points, times, flight, n_seg, centre, radius,
            level_off, n_blocks, threshold, d2):
    """One pair of blocks of UAVs ``ua < ub`` down the hierarchy (as ``PathTree.forbidden``).

    ``centre`` and ``radius`` hold every block's ball, level after level:
    block ``b`` of UAV ``u`` at level ``l`` is row ``level_off[l] + u *
    n_blocks[l] + b``.
    """
    stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3] = la, ba, lb, bb
    top = 1
    while top:
        top -= 1
        la, ba, lb, bb = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3]
        ia = level_off[la] + ua * n_blocks[la] + ba
        ib = level_off[lb] + ub * n_blocks[lb] + bb
        ra, rb = radius[ia], radius[ib]
        x = centre[ib, 0] - centre[ia, 0]
        y = centre[ib, 1] - centre[ia, 1]
        z = centre[ib, 2] - centre[ia, 2]
        d = math.sqrt(x * x + y * y + z * z)
        if d + ra + rb < threshold:
            t0a, t1a = _span(times, flight, n_seg, ua, la, ba)
            t0b, t1b = _span(times, flight, n_seg, ub, lb, bb)
            buf, m = _push(buf, m, ua, ub, t0a - t1b, t1a - t0b)
        elif d - ra - rb < threshold:
            if la == 0 and lb == 0:
                a0, da, v0, v1, v2 = _segment(points, times, flight, ua, ba)
                b0, db, w0, w1, w2 = _segment(points, times, flight, ub, bb)
                lo, hi = _interval(a0, da, points[ua, ba, 0], points[ua, ba, 1], points[ua, ba, 2],
                                   v0, v1, v2, b0, db, points[ub, bb, 0], points[ub, bb, 1],
                                   points[ub, bb, 2], w0, w1, w2, d2)
                if lo < hi:
                    buf, m = _push(buf, m, ua, ub, lo, hi)
            else:
                on_a = la >= lb  # split the larger block (ties: the first)
                for child in range(2):
                    if on_a:
                        nl, nb, u_ = la - 1, 2 * ba + child, ua
                    else:
                        nl, nb, u_ = lb - 1, 2 * bb + child, ub
                    if nb * (1 << nl) < n_seg[u_]:
                        row = (nl, nb, lb, bb) if on_a else (la, ba, nl, nb)
                        for c in range(4):
                            stack[top, c] = row[c]
                        top += 1
    return buf, m


@njit(**_JIT)
def _union_into(slo, shi, lo, hi, k):
    """The union of open intervals sorted by start, written to ``lo[k:]``, ``hi[k:]``.

    Touching intervals stay apart (the union leaves the common end out), as in
    :func:`.shifts._merge`. Returns the end of what was written.
    """
    lo[k], hi[k] = slo[0], shi[0]
    for e in range(1, slo.size):
        if slo[e] < hi[k]:
            if shi[e] > hi[k]:
                hi[k] = shi[e]
        else:
            k += 1
            lo[k], hi[k] = slo[e], shi[e]
    return k + 1


@njit(**_JIT)
def _union(buf, m0, m):
    """The intervals ``m0:m`` of one pair as their union, in place; returns the new end."""
    slo, shi = _by_start(buf[2][m0:m], buf[3][m0:m])
    return _union_into(slo, shi, buf[2], buf[3], m0)


@njit(**_JIT)
def _dot3(ax, ay, az, bx, by, bz):
    return ax * bx + ay * by + az * bz


@njit(**_JIT)
def _point_segment2(px, py, pz, ax, ay, az, bx, by, bz):
    """Squared distance from a point to the segment ``a``-``b``."""
    dx, dy, dz = bx - ax, by - ay, bz - az
    dd = _dot3(dx, dy, dz, dx, dy, dz)
    t = 0.0
    if dd > 0.0:
        t = min(max(_dot3(px - ax, py - ay, pz - az, dx, dy, dz) / dd, 0.0), 1.0)
    ex, ey, ez = ax + t * dx - px, ay + t * dy - py, az + t * dz - pz
    return _dot3(ex, ey, ez, ex, ey, ez)


@njit(**_JIT)
def _segments2(p, q):
    """Squared distance of two segments ``p[0]``-``p[1]`` and ``q[0]``-``q[1]``, in space.

    The smallest of the four end-to-segment distances and, for segments not
    parallel, the distance at the interior critical point when it lies in
    both; every candidate is a true distance between two points of the
    segments, and the smallest is the segments' distance.
    """
    best = min(_point_segment2(p[0, 0], p[0, 1], p[0, 2], q[0, 0], q[0, 1], q[0, 2], q[1, 0],
                               q[1, 1], q[1, 2]),
               _point_segment2(p[1, 0], p[1, 1], p[1, 2], q[0, 0], q[0, 1], q[0, 2], q[1, 0],
                               q[1, 1], q[1, 2]),
               _point_segment2(q[0, 0], q[0, 1], q[0, 2], p[0, 0], p[0, 1], p[0, 2], p[1, 0],
                               p[1, 1], p[1, 2]),
               _point_segment2(q[1, 0], q[1, 1], q[1, 2], p[0, 0], p[0, 1], p[0, 2], p[1, 0],
                               p[1, 1], p[1, 2]))
    ux, uy, uz = p[1, 0] - p[0, 0], p[1, 1] - p[0, 1], p[1, 2] - p[0, 2]
    vx, vy, vz = q[1, 0] - q[0, 0], q[1, 1] - q[0, 1], q[1, 2] - q[0, 2]
    rx, ry, rz = p[0, 0] - q[0, 0], p[0, 1] - q[0, 1], p[0, 2] - q[0, 2]
    a, b, e = _dot3(ux, uy, uz, ux, uy, uz), _dot3(ux, uy, uz, vx, vy, vz), _dot3(vx, vy, vz,
                                                                                   vx, vy, vz)
    c, f = _dot3(ux, uy, uz, rx, ry, rz), _dot3(vx, vy, vz, rx, ry, rz)
    den = a * e - b * b
    if den > 1e-12 * a * e:
        s = (b * f - c * e) / den
        t = (a * f - b * c) / den
        if 0.0 < s < 1.0 and 0.0 < t < 1.0:
            ex, ey, ez = rx + s * ux - t * vx, ry + s * uy - t * vy, rz + s * uz - t * vz
            best = min(best, _dot3(ex, ey, ez, ex, ey, ez))
    return best


@njit(**_JIT)
def cell_entries(lo, hi, width):
    """Every cell of a uniform grid that each box ``lo``-``hi`` (shape (q, 3)) meets.

    Returns ``(cell, box, origin, ny, nz)``: the cell key and box of every
    entry, unsorted; keys are ``(x * ny + y) * nz + z`` of the cell indices
    counted from the grid's origin, the boxes' smallest corner.
    """
    q = lo.shape[0]
    o = np.empty(3)
    for c in range(3):
        o[c] = lo[:, c].min()
    top = np.zeros(3, np.int64)
    total = 0
    for k in range(q):
        span = 1
        for c in range(3):
            a = int(math.floor((lo[k, c] - o[c]) / width))
            b = int(math.floor((hi[k, c] - o[c]) / width))
            top[c] = max(top[c], b)
            span *= b - a + 1
        total += span
    ny, nz = top[1] + 1, top[2] + 1
    cell = np.empty(total, np.int64)
    box = np.empty(total, np.int64)
    m = 0
    for k in range(q):
        first = np.empty(3, np.int64)
        last = np.empty(3, np.int64)
        for c in range(3):
            first[c] = int(math.floor((lo[k, c] - o[c]) / width))
            last[c] = int(math.floor((hi[k, c] - o[c]) / width))
        for x in range(first[0], last[0] + 1):
            for y in range(first[1], last[1] + 1):
                for z in range(first[2], last[2] + 1):
                    cell[m] = (x * ny + y) * nz + z
                    box[m] = k
                    m += 1
    return cell, box, o, ny, nz


@njit(**_JIT)
def pair_intervals(cells, starts, counts, c_lo, c_hi, box, lo, hi, origin, width, ny, nz,
                   tops, ends, points, times, flight, n_seg, centre, radius, level_off,
                   n_blocks, threshold):
    """The forbidden intervals of every pair of top blocks first met in cells ``c_lo:c_hi``.

    Parameters
    ----------
    cells, starts, counts : numpy.ndarray of int
        The grid's cells, sorted, and the first entry and count of each
        (:func:`uavstudy._kernels.cells.cell_runs`); ``box`` is each entry's top.
    lo, hi : numpy.ndarray, shape (q, 3)
        Each top's box, widened by half the threshold.
    origin, width, ny, nz
        As :func:`cell_entries`.
    tops : numpy.ndarray of int, shape (q, 3)
        Each top's ``(uav, level, block)``; ``ends`` (q, 2, 3) the end points
        of the single segments (level 0).
    points, times, flight, n_seg, centre, radius, level_off, n_blocks
        The hierarchy (:func:`_refine`).
    threshold : float

    Returns
    -------
    (i, j, lo, hi)
        Intervals of ``s = L_j - L_i``, ``i < j``; they may overlap.

    Notes
    -----
    Two tops of two UAVs are met in every cell both boxes meet and taken in
    one, the cell of the smallest corner of their boxes' overlap, so each
    pair once. Before the refinement, a pair whose closest points in space
    are farther than the threshold (with a relative hair of 1e-6) is left
    out: no shift brings it closer. Every other pair goes to :func:`_refine`
    exactly as the array code takes it.
    """
    d2 = threshold * threshold
    far2 = (threshold * (1.0 + 1e-6) + 1e-9) ** 2
    buf = (np.empty(4096, np.int64), np.empty(4096, np.int64), np.empty(4096), np.empty(4096))
    m = 0
    stack = np.empty((128, 4), np.int64)
    for c in range(c_lo, c_hi):
        here = cells[c]
        for e in range(starts[c], starts[c] + counts[c]):
            a = box[e]
            for f in range(e + 1, starts[c] + counts[c]):
                b = box[f]
                if tops[a, 0] == tops[b, 0]:
                    continue
                if (lo[a, 0] > hi[b, 0] or lo[b, 0] > hi[a, 0] or lo[a, 1] > hi[b, 1]
                        or lo[b, 1] > hi[a, 1] or lo[a, 2] > hi[b, 2] or lo[b, 2] > hi[a, 2]):
                    continue
                x = int(math.floor((max(lo[a, 0], lo[b, 0]) - origin[0]) / width))
                y = int(math.floor((max(lo[a, 1], lo[b, 1]) - origin[1]) / width))
                z = int(math.floor((max(lo[a, 2], lo[b, 2]) - origin[2]) / width))
                if (x * ny + y) * nz + z != here:
                    continue
                i, j = (a, b) if tops[a, 0] < tops[b, 0] else (b, a)
                li, lj = tops[i, 1], tops[j, 1]
                if li == 0 and lj == 0:
                    if _segments2(ends[i], ends[j]) >= far2:
                        continue
                elif li == 0 or lj == 0:
                    s, o = (i, j) if li == 0 else (j, i)
                    ix = level_off[tops[o, 1]] + tops[o, 0] * n_blocks[tops[o, 1]] + tops[o, 2]
                    dd = math.sqrt(_point_segment2(centre[ix, 0], centre[ix, 1], centre[ix, 2],
                                                   ends[s, 0, 0], ends[s, 0, 1], ends[s, 0, 2],
                                                   ends[s, 1, 0], ends[s, 1, 1], ends[s, 1, 2]))
                    if (dd - radius[ix]) ** 2 >= far2 and dd > radius[ix]:
                        continue
                m0 = m
                buf, m = _refine(buf, m, stack, tops[i, 0], li, tops[i, 2], tops[j, 0], lj,
                                 tops[j, 2], points, times, flight, n_seg, centre, radius,
                                 level_off, n_blocks, threshold, d2)
                if m - m0 > 1:
                    m = _union(buf, m0, m)
    return buf[0][:m], buf[1][:m], buf[2][:m], buf[3][:m]


@njit(**_JIT)
def _by_start(lo, hi):
    """Copies of ``lo`` and ``hi`` sorted by ``lo`` (insertion sort for short runs)."""
    if lo.size > 32:
        order = np.argsort(lo)
        return lo[order], hi[order]
    slo, shi = lo.copy(), hi.copy()
    for e in range(1, slo.size):
        a, b = slo[e], shi[e]
        k = e - 1
        while k >= 0 and slo[k] > a:
            slo[k + 1], shi[k + 1] = slo[k], shi[k]
            k -= 1
        slo[k + 1], shi[k + 1] = a, b
    return slo, shi


@njit(**_JIT)
def union_by_pair(key, lo, hi):
    """Each pair's open intervals as their union, sorted by pair key, then start.

    Returns ``(key, lo, hi)`` of the disjoint intervals; touching intervals
    stay apart (the union of open intervals leaves the common end out).
    """
    order = np.argsort(key)
    key, lo, hi = key[order], lo[order], hi[order]
    ok, olo, ohi = np.empty_like(key), np.empty_like(lo), np.empty_like(hi)
    m = 0
    start = 0
    while start < key.size:
        end = start + 1
        while end < key.size and key[end] == key[start]:
            end += 1
        slo, shi = _by_start(lo[start:end], hi[start:end])
        k = _union_into(slo, shi, olo, ohi, m)
        ok[m:k] = key[start]
        m, start = k, end
    return ok[:m], olo[:m], ohi[:m]
