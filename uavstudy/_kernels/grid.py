"""Pieces shared by both time models of collision detection (:ref:`methods-icdab-detection`).

* :func:`_sq`: the squared distance, always summed in one order, so that every
  method -- and both time models at the samples -- compute the same bits;
* :func:`_cell_pairs`: candidate pairs of points from a uniform grid in (x, y, z),
  the broad phase of the ``grid`` methods.
"""
from __future__ import annotations

import numpy as np


def _half_neighbours(dims: int) -> tuple:
    """The neighbour offsets each cell looks at: half of the ``3**dims - 1`` around it.

    The lexicographically positive offsets (e.g. in 2-D ``(1, -1), (1, 0),
    (1, 1), (0, 1)``): of two adjacent cells, exactly one looks at the other.
    """
    import itertools

    return tuple(o for o in itertools.product((-1, 0, 1), repeat=dims)
                 if any(o) and o[next(k for k, v in enumerate(o) if v)] > 0)


def _sq(dx, dy, dz):
    """Squared distance, always summed in this order so that every method agrees."""
    return dx * dx + dy * dy + dz * dz


def _cell_pairs(group, coords, cells, chunk: int = 4_000_000):
    """Candidate pairs from a uniform grid, one grid per ``group``.

    Two points of the same group whose distance along every axis ``c`` is
    below their group's ``cells[c]`` lie in the same or in adjacent cells,
    so each point meets the later points of its own cell and every point of
    half of its neighbour cells (the other half see it from their side).
    Every such pair is proposed exactly once.

    Parameters
    ----------
    group : numpy.ndarray of int, shape (p,)
        Points meet only points of the same group (a sample, or an interval).
    coords : sequence of numpy.ndarray, shape (p,)
        The coordinates the grid cuts (x, y; or x, y, z).
    cells : sequence of float or numpy.ndarray, shape (p,)
        The cell width along each axis of each point's group (the same for
        all points of a group).
    chunk : int
        Candidate pairs per yielded block (bounds memory).

    Returns
    -------
    order : numpy.ndarray of int, shape (p,)
        The points sorted by cell; the pairs index into this order.
    blocks : iterator of (numpy.ndarray, numpy.ndarray)
        Candidate pairs ``(a, b)``, positions in ``order``, unordered.
    """
    key, offsets = _grid_keys(group, coords, cells)
    order = np.argsort(key, kind="stable")
    key = key[order]
    cells_, starts, counts = np.unique(key, return_index=True, return_counts=True)
    return order, _blocks(key, cells_, starts, counts, offsets, chunk)


def _grid_keys(group, coords, cells):
    """Each point's cell key (its group first), and the key offsets of half its neighbours.

    Arguments as :func:`_cell_pairs`. Every cell has one empty cell of margin
    on every side, so a neighbour's key never wraps into another row.
    """
    key = group.astype(np.int64)
    sizes = []
    for x, cell in zip(coords, cells):
        c = np.floor(x / cell).astype(np.int64)
        c -= c.min() - 1
        size = int(c.max()) + 2
        key = key * size + c
        sizes.append(size)
    strides = [int(np.prod(sizes[k + 1:], dtype=np.int64)) for k in range(len(sizes))]
    offsets = [sum(o * st for o, st in zip(off, strides))
               for off in _half_neighbours(len(sizes))]
    return key, np.asarray(offsets, dtype=np.int64)


def _blocks(key, cells, starts, counts, offsets, chunk):
    ends = starts + counts
    cell_of = np.repeat(np.arange(cells.size), counts)
    idx = np.arange(key.size)
    # own cell: each point meets the points after it
    yield from _expand(idx, idx + 1, ends[cell_of] - idx - 1, chunk)
    for offset in offsets:
        want = key + offset
        at = np.minimum(np.searchsorted(cells, want), cells.size - 1)
        found = cells[at] == want
        first = np.where(found, starts[at], 0)
        count = np.where(found, counts[at], 0)
        yield from _expand(idx, first, count, chunk)


def _expand(a_idx, first, count, chunk):
    """Pairs (a, first[a] + m) for m < count[a], in blocks of about ``chunk`` pairs."""
    keep = count > 0
    a_idx, first, count = a_idx[keep], first[keep], count[keep]
    if a_idx.size == 0:
        return
    csum = np.cumsum(count)
    lo = 0
    while lo < a_idx.size:
        base = csum[lo - 1] if lo else 0
        hi = max(int(np.searchsorted(csum, base + chunk, side="right")), lo + 1)
        c = count[lo:hi]
        a = np.repeat(a_idx[lo:hi], c)
        offs = np.arange(a.size) - np.repeat(np.cumsum(c) - c, c)
        b = np.repeat(first[lo:hi], c) + offs
        yield a, b
        lo = hi
