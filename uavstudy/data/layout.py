"""Pads a practitioner would lay out: a grid or a list of pads, matched to the destinations.

Beyond the paper, whose pads are drawn at random (section 4) and so often lie
closer than ``2R`` (258 pairs closer than 1 m on the study's default swarm).
A practitioner lays the take-off pads out and assigns one to each
destination:

* ``grid:SPACING`` -- one pad per UAV on a square grid ``SPACING`` metres
  apart, ``ceil(sqrt(n))`` pads a row, filled row by row, the full grid
  centred on the centre of the start area (:func:`pad_grid`);
* a CSV file of pad positions, columns ``x`` and ``y`` in metres, with or
  without that header (:func:`read_pads`); it must hold at least one pad per
  UAV, and the pads not needed are left empty;
* the assignment: the destinations are matched to the pads so that the sum
  of the horizontal distances from pad to destination is smallest
  (:func:`assign_pads`, ``scipy.optimize.linear_sum_assignment``, the exact
  optimum of the assignment problem).

The pads stand on the ground (``z = 0``, the paper's start altitude).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._checks import InputError, finite_array, positive, positive_int

__all__ = ["assign_pads", "pad_grid", "pad_layout", "read_pads"]


def pad_grid(n_uavs: int, spacing: float, centre: Sequence[float] = (30.0, 30.0)) -> np.ndarray:
    """``n_uavs`` pads on a square grid ``spacing`` metres apart, centred on ``centre``.

    Examples
    --------
    >>> pad_grid(5, 2.0, (0.0, 0.0)).tolist()
    [[-2.0, -1.0], [0.0, -1.0], [2.0, -1.0], [-2.0, 1.0], [0.0, 1.0]]
    """
    n = positive_int(n_uavs, "n_uavs")
    s = positive(spacing, "spacing")
    cols = int(math.ceil(math.sqrt(n)))
    rows = int(math.ceil(n / cols))
    k = np.arange(n)
    r, c = np.divmod(k, cols)
    cx, cy = (float(v) for v in centre)
    return np.column_stack([cx + s * (c - 0.5 * (cols - 1)), cy + s * (r - 0.5 * (rows - 1))])


def read_pads(path) -> np.ndarray:
    """The pads of a CSV file: columns ``x`` and ``y`` (metres), with or without a header.

    Raises
    ------
    InputError
        A missing or unreadable file, or rows that are not two finite numbers
        (one line).
    """
    from .._checks import existing_file

    file = existing_file(path, "pads file")
    try:
        with open(file, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and any(x.strip() for x in r)]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError(f"cannot read pads file {str(file)!r}: {exc}") from None
    if not rows:
        raise InputError(f"pads file {str(file)!r} holds no pads")
    cols = (0, 1)
    head = [x.strip().lower() for x in rows[0]]
    if "x" in head or "y" in head:
        if not ("x" in head and "y" in head):
            raise InputError(f"pads file {str(file)!r}: its header must name the columns x "
                             f"and y, got {', '.join(head)}")
        cols = (head.index("x"), head.index("y"))
        rows = rows[1:]
    try:
        pads = np.array([[float(r[cols[0]]), float(r[cols[1]])] for r in rows])
    except (ValueError, IndexError):
        raise InputError(f"pads file {str(file)!r}: every row must hold the pad's x and y, "
                         f"metres") from None
    if pads.size == 0:
        raise InputError(f"pads file {str(file)!r} holds no pads")
    return finite_array(pads, f"the pads of {str(file)!r}", shape=(None, 2))


def pad_layout(spec: Any, n_uavs: int, start_range: Sequence[float]) -> tuple[np.ndarray, str]:
    """The pads of ``spec`` and their description for the metadata.

    Parameters
    ----------
    spec : str, Path or array_like (k, 2)
        ``"grid:SPACING"``, a CSV file (:func:`read_pads`) or the pads themselves.
    n_uavs : int
    start_range : (float, float)
        The start area's range in x and in y (the grid is centred on it).

    Returns
    -------
    (pads, description)
    """
    if isinstance(spec, str) and spec.startswith("grid:"):
        try:
            spacing = float(spec[5:])
        except ValueError:
            raise InputError(f"pads {spec!r}: grid:SPACING needs a spacing in metres, e.g. "
                             f"grid:1.5") from None
        centre = 0.5 * (float(start_range[0]) + float(start_range[1]))
        return pad_grid(n_uavs, positive(spacing, "the grid's spacing"), (centre, centre)), spec
    if isinstance(spec, (str, Path)):
        pads = read_pads(spec)
        return pads, f"file {Path(spec).name} ({pads.shape[0]} pads)"
    pads = finite_array(spec, "pads", shape=(None, 2))
    return pads, f"given ({pads.shape[0]} pads)"


def assign_pads(destinations, pads) -> np.ndarray:
    """The pad of each destination: the matching of smallest total horizontal distance.

    Parameters
    ----------
    destinations : array_like, shape (n, 2)
    pads : array_like, shape (k, 2), k >= n

    Returns
    -------
    numpy.ndarray of int, shape (n,)
        The pad of each destination (distinct pads).

    Examples
    --------
    The nearest pad of both destinations is the first; the matching gives it to one.

    >>> assign_pads([[0.0, 0.0], [1.0, 0.0]], [[0.4, 0.0], [5.0, 0.0], [-1.0, 0.0]]).tolist()
    [2, 0]
    """
    from scipy.optimize import linear_sum_assignment

    from .._memory import require_memory

    dest = finite_array(destinations, "destinations", shape=(None, 2))
    pad = finite_array(pads, "pads", shape=(None, 2))
    n, k = dest.shape[0], pad.shape[0]
    if k < n:
        raise InputError(f"{k} pads for {n} UAVs: lay out at least one pad per UAV")
    require_memory(2 * n * k * 8, f"matching {n} destinations to {k} pads",
                   "use fewer UAVs or pads")
    cost = np.sqrt(((dest[:, None, :] - pad[None, :, :]) ** 2).sum(axis=-1))
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(n, dtype=np.int64)
    out[rows] = cols
    return out
