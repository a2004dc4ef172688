"""Closed forms for one pair of straight segments: closest approach and forbidden shifts.

Beyond the paper. Segment ``a`` of UAV ``i`` starts at ``a0`` on its flight
clock, lasts ``da`` and moves from ``A`` at velocity ``Va``; segment ``b`` of
UAV ``j`` likewise (``b0``, ``db``, ``B``, ``Vb``). With ``u`` and ``w`` the
time elapsed on each segment, the relative position is affine,

    d(u, w) = c + w Vb - u Va,      c = B - A,   (u, w) in [0, da] x [0, db],

and the two are flown at the same instant when the launch shift
``s = L_j - L_i`` is ``s = a0 - b0 + u - w``. So the shifts at which the two
segments come closer than ``D`` are the values of ``u - w`` over the convex
set ``{|d| < D}`` of the rectangle: an interval. Its ends are extremes of a
linear function over a convex set, reached on its boundary: at the ends of
the parts of the four edges inside the ellipse (a quadratic on each edge), or
where a line ``u - w = k`` touches the ellipse inside the rectangle (a
quadratic in ``k``: the closest approach along the line, ``|(c - k Va)_perp|``
with ``perp`` orthogonal to the relative velocity ``e = Vb - Va``, equals
``D``). No sampling of the shift or of the time is involved.
"""
from __future__ import annotations

import numpy as np

__all__ = ["closest_at_shift", "forbidden_interval", "inside_range"]


def _dot(a, b):
    """Dot product of two vectors given as (x, y, z) tuples of arrays."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _axpy(x, k, y):
    """``x + k y`` for (x, y, z) tuples (``k`` an array or a number)."""
    return (x[0] + k * y[0], x[1] + k * y[1], x[2] + k * y[2])


def _cols(v):
    """An array of shape (p, 3) as a tuple of three contiguous columns."""
    v = np.asarray(v, dtype=float)
    return tuple(np.ascontiguousarray(v[:, c]) for c in range(3))


def _roots(alpha, beta, gamma):
    """Roots of ``alpha x^2 + 2 beta x + gamma`` (``alpha > 0``), low and high, and whether real.

    The stable pair ``q / alpha`` and ``gamma / q``, ``q = -(beta + sign(beta) root)``,
    so that neither root loses its digits to cancellation.
    """
    disc = beta * beta - alpha * gamma
    real = (alpha > 0.0) & (disc > 0.0)
    root = np.sqrt(np.where(real, disc, 1.0))
    q = -(beta + np.copysign(root, beta))  # |q| >= root > 0 where real
    with np.errstate(divide="ignore", invalid="ignore"):
        r1 = q / np.where(real, alpha, 1.0)
        r2 = gamma / np.where(real, q, 1.0)
    return np.minimum(r1, r2), np.maximum(r1, r2), real


def inside_range(alpha, beta, gamma, length):
    """The part of ``[0, length]`` where ``alpha x^2 + 2 beta x + gamma < 0`` (``alpha >= 0``).

    Returns ``(lo, hi, ok)``: the closed range and whether it is non-empty.
    ``alpha = 0`` is a hovering segment: the distance does not change along it.
    """
    r_lo, r_hi, real = _roots(alpha, beta, gamma)
    moving = alpha > 0.0
    lo = np.where(moving, np.maximum(r_lo, 0.0), 0.0)
    hi = np.where(moving, np.minimum(r_hi, length), length)
    ok = np.where(moving, real & (lo <= hi), gamma < 0.0)
    return lo, hi, ok


def forbidden_interval(a0, da, A, Va, b0, db, B, Vb, threshold, chunk: int = 8192):
    """Launch shifts ``s = L_j - L_i`` at which two segments come closer than ``threshold``.

    Parameters
    ----------
    a0, da : numpy.ndarray, shape (p,)
        Start on UAV i's flight clock and duration of each segment of UAV i.
    A, Va : numpy.ndarray, shape (p, 3)
        Its start position and velocity.
    b0, db, B, Vb
        The same for the segments of UAV j.
    threshold : float
    chunk : int
        Pairs computed at once (small blocks stay in the processor's cache).

    Returns
    -------
    (lo, hi, ok)
        The open interval ``(lo, hi)`` of forbidden shifts of each pair, and
        whether it is non-empty.
    """
    p = np.asarray(a0).size
    lo, hi = np.empty(p), np.empty(p)
    for k in range(0, p, chunk):
        sl = slice(k, k + chunk)
        lo[sl], hi[sl] = _interval(a0[sl], da[sl], _cols(A[sl]), _cols(Va[sl]), b0[sl], db[sl],
                                   _cols(B[sl]), _cols(Vb[sl]), threshold * threshold)
    return lo, hi, lo < hi


def _interval(a0, da, A, Va, b0, db, B, Vb, d2):
    """:func:`forbidden_interval` on one block, vectors as (x, y, z) tuples; empty: lo >= hi."""
    c = (B[0] - A[0], B[1] - A[1], B[2] - A[2])
    f_lo = np.full(a0.shape, np.inf)
    f_hi = np.full(a0.shape, -np.inf)
    neg_va = (-Va[0], -Va[1], -Va[2])
    vbvb, vava = _dot(Vb, Vb), _dot(Va, Va)
    # the four edges: (start of d, its velocity along the edge, |velocity|^2, edge length,
    # u - w at the edge's start and its rate along the edge)
    edges = ((c, Vb, vbvb, db, 0.0, -1.0), (_axpy(c, -da, Va), Vb, vbvb, db, da, -1.0),
             (c, neg_va, vava, da, 0.0, 1.0), (_axpy(c, db, Vb), neg_va, vava, da, -db, 1.0))
    for start, vel, vv, length, f0, rate in edges:
        lo, hi, ok = inside_range(vv, _dot(start, vel), _dot(start, start) - d2, length)
        ends = (f0 + rate * lo, f0 + rate * hi)
        np.minimum(f_lo, np.where(ok, np.minimum(*ends), np.inf), out=f_lo)
        np.maximum(f_hi, np.where(ok, np.maximum(*ends), -np.inf), out=f_hi)

    # a line u - w = k touching the ellipse inside the rectangle
    e = (Vb[0] - Va[0], Vb[1] - Va[1], Vb[2] - Va[2])
    ee = _dot(e, e)
    m = np.flatnonzero(ee > 0.0)
    if m.size:
        em, cm, vm = tuple(x[m] for x in e), tuple(x[m] for x in c), tuple(x[m] for x in Va)
        inv = 1.0 / ee[m]
        c_perp = _axpy(cm, -_dot(cm, em) * inv, em)
        v_perp = _axpy(vm, -_dot(vm, em) * inv, em)
        k_lo, k_hi, good = _roots(_dot(v_perp, v_perp), -_dot(c_perp, v_perp),
                                  _dot(c_perp, c_perp) - d2)
        dam, dbm = da[m], db[m]
        for k in (k_lo, k_hi):
            k = np.where(good, k, 0.0)
            w = -_dot(_axpy(cm, -k, vm), em) * inv
            u = w + k
            hit = good & (u >= 0.0) & (u <= dam) & (w >= 0.0) & (w <= dbm)
            f_lo[m] = np.minimum(f_lo[m], np.where(hit, k, np.inf))
            f_hi[m] = np.maximum(f_hi[m], np.where(hit, k, -np.inf))
    base = a0 - b0
    return base + f_lo, base + f_hi


def closest_at_shift(a0, da, A, Va, b0, db, B, Vb, shift):
    """Smallest squared distance of two segments flown at launch shift ``shift`` (s = L_j - L_i).

    Returns ``(sq, t, ok)``: the smallest squared distance over the time both
    segments are flown, when it is reached (on UAV i's flight clock), and
    whether they are flown at a common instant at all.
    """
    from .._kernels.continuous import segment_closest_approach

    # on UAV i's clock, segment b is flown over [b0 + s, b0 + s + db]
    lo = np.maximum(a0, b0 + shift)
    hi = np.minimum(a0 + da, b0 + shift + db)
    ok = lo <= hi
    lo = np.where(ok, lo, a0)
    hi = np.where(ok, hi, a0)

    def at(tau):
        u = np.clip(tau - a0, 0.0, da)[:, None]
        w = np.clip(tau - shift - b0, 0.0, db)[:, None]
        return (B + w * Vb) - (A + u * Va)

    sq, frac = segment_closest_approach(at(lo), at(hi))
    return sq, lo + frac * (hi - lo), ok
