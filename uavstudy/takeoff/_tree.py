"""A bounding-box hierarchy over every path's segments, for the forbidden shifts.

Beyond the paper. On the shared flight clock, the segments of a UAV are
grouped in aligned binary blocks: level 0 is one segment, level ``l`` the
``2**l`` segments from ``c 2**l``. Each block has the bounding box of its
samples, and every point it flies lies in the ball around the box's centre
through its corners (radius: half the box's diagonal). For two blocks of two
UAVs, with ``d`` the distance of the centres and ``r_a``, ``r_b`` the radii:

* ``d - r_a - r_b >= D``: no point of one comes closer than ``D`` to any of
  the other -- the pair forbids no shift;
* ``d + r_a + r_b < D``: every point of one is closer than ``D`` to every
  point of the other -- the pair forbids every shift at which both blocks
  are flown at once, ``t0_a - t1_b <= s <= t1_a - t0_b`` (``t0``, ``t1``:
  the block's span on its flight clock);
* otherwise the larger block is split in two and both halves are tried;
  two single segments go to the exact closed form.

So pairs of slow segments deep inside each other's reach (two pads side by
side, where the minimum-jerk path moves a few centimetres a second) cost one
interval, and the work goes to where the distance crosses ``D``.
"""
from __future__ import annotations

import numpy as np

from .._kernels.cells import cell_runs
from .._kernels.grid import _grid_keys
from ._segments import _pieces_of, _slab_pairs

__all__ = ["PathTree"]


def _sorted_unique(key: np.ndarray) -> np.ndarray:
    """``numpy.unique`` of integer keys by sorting (the hash table it may use is slower here)."""
    key = np.sort(key)
    if key.size:
        key = key[np.r_[True, key[1:] != key[:-1]]]
    return key


class PathTree:
    """The block hierarchy of every UAV's air segments (see the module notes).

    Parameters
    ----------
    positions : numpy.ndarray, shape (n, m, 3)
    times : numpy.ndarray, shape (m,)
    flight_s : numpy.ndarray, shape (n,)
    """

    def __init__(self, positions, times, flight_s):
        pos = np.asarray(positions, dtype=float)
        t = np.asarray(times, dtype=float)
        flight = np.asarray(flight_s, dtype=float)
        n, m, _ = pos.shape
        self.n, self.times, self.flight = n, t, flight
        self.n_seg = np.count_nonzero(t[None, :-1] < flight[:, None], axis=1)  # air segments
        levels = max(int(np.ceil(np.log2(max(m - 1, 1)))), 0)
        width = 2 ** levels
        # the air samples, the landing point (cut at the landing) repeated after it
        pts = np.empty((n, width + 1, 3))
        k = np.minimum(np.arange(width + 1)[None, :], self.n_seg[:, None])  # (n, width + 1)
        last = self.n_seg - 1
        t_end = t[last + 1]
        frac = ((flight - t[last]) / (t_end - t[last]))[:, None]
        rows = np.arange(n)
        landing = pos[rows, last] + frac * (pos[rows, last + 1] - pos[rows, last])
        pts[:] = pos[rows[:, None], np.minimum(k, m - 1)]
        pts[k >= self.n_seg[:, None]] = np.repeat(landing, width + 1 - self.n_seg, axis=0)
        self.points = pts
        lo = np.minimum(pts[:, :-1], pts[:, 1:])
        hi = np.maximum(pts[:, :-1], pts[:, 1:])
        self.centre, self.radius = [], []  # of each level's boxes (the boxes themselves go)
        for level in range(levels + 1):
            if level:
                lo = np.minimum(lo[:, 0::2], lo[:, 1::2])
                hi = np.maximum(hi[:, 0::2], hi[:, 1::2])
            self.centre.append(0.5 * (lo + hi))
            self.radius.append(0.5 * np.sqrt(((hi - lo) ** 2).sum(axis=-1)))
        self.levels = levels

    def exists(self, uav, level, block):
        """Whether a block holds at least one air segment."""
        return block * (2 ** level) < self.n_seg[uav]

    def span(self, uav, level, block):
        """Start and end of a block on its UAV's flight clock, seconds."""
        size = 2 ** level
        first = block * size
        end = np.minimum(first + size, self.n_seg[uav])
        return self.times[first], np.minimum(self.times[end], self.flight[uav])

    def tops(self, small: float):
        """The largest blocks of radius at most ``small``, and the single segments wider.

        Together they cover every air segment once. Returns ``(uav, level, block)``.
        """
        out = []
        for level in range(self.levels + 1):
            nb = self.radius[level].shape[1]
            uav, block = np.meshgrid(np.arange(self.n), np.arange(nb), indexing="ij")
            alive = self.exists(uav, level, block)
            fits = alive & (self.radius[level] <= small)
            if level < self.levels:
                parent = self.radius[level + 1][uav, block // 2] <= small
                top = fits & ~parent
            else:
                top = fits
            if level == 0:
                top |= alive & ~fits
            u, b = np.nonzero(top)
            out.append((u, np.full(u.size, level), b))
        return tuple(np.concatenate(x) for x in zip(*out))

    def candidate_pairs(self, reach: float, small: float = 0.5, slab: float = 8.0):
        """Top-block pairs of two UAVs whose balls come closer than ``reach``, slab by slab.

        Yields ``((uav, level, block), (uav, level, block))`` arrays, each
        pair once per slab. A top block wider than ``small`` (a single long
        segment) is looked up by pieces at most ``2 * small`` long, whose
        balls have radius at most ``small``.
        """
        (uav, level, block), (keys, points, balls) = self._balls(small)
        for a, b in _slab_pairs(points, reach + 2.0 * small, max(slab, 4.0 * (reach + small)),
                                p=2.0):
            d = np.sqrt(((points[a] - points[b]) ** 2).sum(axis=-1))
            close = d < reach + balls[a] + balls[b]
            a, b = keys[a], keys[b]
            keep = close & (uav[a] != uav[b])
            pair = _sorted_unique(np.minimum(a[keep], b[keep]) * uav.size
                                  + np.maximum(a[keep], b[keep]))
            a, b = pair // uav.size, pair % uav.size
            if a.size:
                yield (uav[a], level[a], block[a]), (uav[b], level[b], block[b])

    def _balls(self, small: float):
        """The top blocks, and the balls that stand for them in the broad phase.

        Returns ``(uav, level, block)`` of the tops and ``(keys, points,
        balls)``: each ball's top block, centre and radius; a top wider than
        ``small`` is stood for by the balls of its pieces (radius ``small``).
        """
        uav, level, block = self.tops(small)
        centre = self._gather(self.centre, uav, level, block)
        radius = self._gather(self.radius, uav, level, block)
        wide = radius > small
        idx = np.flatnonzero(wide)
        p0 = self.points[uav[idx], block[idx]]
        p1 = self.points[uav[idx], block[idx] + 1]
        owner, mid = _pieces_of(p0, p1, 2.0 * small)
        keys = np.concatenate([np.flatnonzero(~wide), idx[owner]])
        points = np.concatenate([centre[~wide], mid])
        balls = np.concatenate([radius[~wide], np.full(owner.size, small)])
        return (uav, level, block), (keys, points, balls)

    def intervals(self, threshold: float, small: float = 0.5, width: float = 4.0,
                  chunk: int = 1_000_000):
        """The forbidden intervals of every pair, compiled (:mod:`._shift_kernel`), in parts.

        The same tops and refinement as :meth:`candidate_pairs` and
        :meth:`forbidden`, the array reference; the broad phase differs. Each
        top has a box widened by ``threshold / 2`` (a single segment's own,
        a block's ball's); a uniform grid of cells ``width`` metres wide
        lists the boxes of every cell it meets, and two boxes of two UAVs
        that overlap are paired once (two tops closer than ``threshold`` have
        overlapping boxes), ``chunk`` entries at a time. Yields ``(i, j, lo,
        hi)``; intervals may overlap.
        """
        from ._shift_kernel import cell_entries, pair_intervals

        uav, level, block = self.tops(small)
        if uav.size < 2:
            return
        centre = self._gather(self.centre, uav, level, block)
        radius = self._gather(self.radius, uav, level, block)
        single = level == 0
        ends = np.zeros((uav.size, 2, 3))
        ends[single, 0] = self.points[uav[single], block[single]]
        ends[single, 1] = self.points[uav[single], block[single] + 1]
        lo = np.where(single[:, None], ends.min(axis=1), centre - radius[:, None])
        hi = np.where(single[:, None], ends.max(axis=1), centre + radius[:, None])
        pad = 0.5 * threshold * (1.0 + 1e-9) + 1e-12 * (float(np.abs(centre).max()) + 1.0)
        lo, hi = lo - pad, hi + pad
        cell, box, origin, ny, nz = cell_entries(lo, hi, float(width))
        order = np.argsort(cell)
        cells, starts, counts = cell_runs(cell[order])
        box = box[order]
        tops = np.column_stack([uav, level, block]).astype(np.int64)
        flat = self._flat()
        cuts = np.searchsorted(np.cumsum(counts), np.arange(chunk, box.size, chunk))
        edges = np.unique(np.r_[0, cuts, cells.size])
        for c_lo, c_hi in zip(edges[:-1].tolist(), edges[1:].tolist()):
            yield pair_intervals(cells, starts, counts, c_lo, c_hi, box, lo, hi, origin,
                                 float(width), ny, nz, tops, ends, self.points, self.times,
                                 self.flight, self.n_seg, *flat, float(threshold))

    def _flat(self):
        """Every level's balls in one array: ``(centre, radius, level_off, n_blocks)``."""
        n_blocks = np.array([r.shape[1] for r in self.radius], dtype=np.int64)
        level_off = np.r_[0, np.cumsum(self.n * n_blocks)[:-1]].astype(np.int64)
        centre = np.ascontiguousarray(np.concatenate([c.reshape(-1, 3) for c in self.centre]))
        radius = np.ascontiguousarray(np.concatenate([r.reshape(-1) for r in self.radius]))
        return centre, radius, level_off, n_blocks

    def _gather(self, arrays, uav, level, block):
        out = np.empty((uav.size,) + arrays[0].shape[2:])
        for lv in np.unique(level):
            at = level == lv
            out[at] = arrays[lv][uav[at], block[at]]
        return out

    def segment(self, uav, k):
        """Start, duration, start point and velocity of air segment ``k`` of each ``uav``."""
        p0 = self.points[uav, k]
        p1 = self.points[uav, k + 1]
        start = self.times[k]
        dur = np.minimum(self.times[k + 1], self.flight[uav]) - start
        return start, dur, p0, (p1 - p0) / dur[:, None]

    def forbidden(self, first, second, threshold: float):
        """The shifts forbidden by block pairs, refined down to the segments (module notes).

        Parameters
        ----------
        first, second : tuple of (uav, level, block) arrays
            Blocks of two different UAVs.
        threshold : float

        Returns
        -------
        (i, j, lo, hi)
            Intervals of ``s = L_j - L_i``, ``i < j``; they may overlap.
        """
        from ._kernel import forbidden_interval

        (ua, la, ba), (ub, lb, bb) = first, second
        swap = ua > ub
        ua, ub = np.where(swap, ub, ua), np.where(swap, ua, ub)
        la, lb = np.where(swap, lb, la), np.where(swap, la, lb)
        ba, bb = np.where(swap, bb, ba), np.where(swap, ba, bb)
        out = []
        while ua.size:
            ca, ra = self._gather(self.centre, ua, la, ba), self._gather(self.radius, ua, la, ba)
            cb, rb = self._gather(self.centre, ub, lb, bb), self._gather(self.radius, ub, lb, bb)
            d = np.sqrt(((cb - ca) ** 2).sum(axis=-1))
            near = d + ra + rb < threshold
            if np.any(near):
                t0a, t1a = self.span(ua[near], la[near], ba[near])
                t0b, t1b = self.span(ub[near], lb[near], bb[near])
                out.append((ua[near], ub[near], t0a - t1b, t1a - t0b))
            open_ = ~near & (d - ra - rb < threshold)
            leaf = open_ & (la == 0) & (lb == 0)
            if np.any(leaf):
                a = (ua[leaf], ba[leaf])
                b = (ub[leaf], bb[leaf])
                lo, hi, ok = forbidden_interval(*self.segment(*a), *self.segment(*b), threshold)
                out.append((a[0][ok], b[0][ok], lo[ok], hi[ok]))
            split = open_ & ~leaf
            ua, la, ba, ub, lb, bb = (x[split] for x in (ua, la, ba, ub, lb, bb))
            on_a = la >= lb  # split the larger block (ties: the first)
            parts = []
            for child in (0, 1):
                na, nb_ = np.where(on_a, 2 * ba + child, ba), np.where(on_a, bb, 2 * bb + child)
                nla, nlb = np.where(on_a, la - 1, la), np.where(on_a, lb, lb - 1)
                alive = np.where(on_a, self.exists(ua, nla, na), self.exists(ub, nlb, nb_))
                parts.append((ua[alive], nla[alive], na[alive], ub[alive], nlb[alive], nb_[alive]))
            ua, la, ba, ub, lb, bb = (np.concatenate(x) for x in zip(*parts))
        if not out:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, np.zeros(0), np.zeros(0)
        return tuple(np.concatenate(x) for x in zip(*out))
