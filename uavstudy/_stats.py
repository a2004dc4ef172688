"""Statistics over seeds, shared by every layer: percentiles, decades, Spearman intervals, formats.

Beyond the paper, which reports single runs: the study reports every figure
over seeds (training seeds or independently drawn swarms), and the numbers
here are how it does so, stated once:

* :func:`percentile_of`: where a single value (the paper's) falls in ours;
* :func:`observed_range`: the median and the 5-95 % range as observed values;
* :func:`decades`: how many orders of magnitude one value is above another;
* :func:`spearman_interval`: Spearman's rho between two rankings, with a
  bootstrap interval over the seeds;
* :func:`stable_number` and :func:`stable_range`: numbers printed in a form
  that does not change with the machine's floating-point library, below the
  training resolution of a trained network's MSE (:data:`TRAINING_RESOLUTION_M2`).

Nothing here knows the paper, the networks or the swarms: the verdict rules
(:mod:`uavstudy.reproduction.policy`) and the tables of the chapters build on it.
"""
from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from ._checks import InputError, as_rng, positive_int, real

__all__ = [
    "LINEAR_FLOOR_M2",
    "RANGE_PERCENTILES",
    "TRAINING_RESOLUTION_M2",
    "decades",
    "observed_range",
    "percentile_of",
    "spearman_interval",
    "stable_number",
    "stable_range",
]

#: The training resolution of a trained network's test MSE (m^2): how far Levenberg-Marquardt
#: training moves when the data change in their last bit (chapter 2 shows it). It is not
#: floating-point rounding (the least-squares map reaches below 1e-20 m^2 on the same data);
#: below it a result varies from one machine's floating-point library to another's, so it is
#: shown as "< 1e-12" and compared as "at most 1e-12".
TRAINING_RESOLUTION_M2 = 1e-12

#: The linear least-squares map on ``minjerk`` data fits to rounding level of the positions
#: themselves, far below any network: it is stated as below this (m^2).
LINEAR_FLOOR_M2 = 1e-20

#: The range over seeds a figure is given with: the 5th to the 95th percentile, as observed
#: values (no interpolation, the same number left out at each end, :func:`observed_range`):
#: with five seeds the smallest and the largest, with twenty the second of each end.
RANGE_PERCENTILES = (5.0, 95.0)


def _finite(values: Any, name: str = "values") -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"{name} must be one number or a 1-D sequence of numbers, got shape "
                         f"{arr.shape}")
    return arr[np.isfinite(arr)]


def percentile_of(value: Any, values: Any) -> float:
    """Where ``value`` falls in ``values``: the share of them below it, percent.

    Ties count half, so a value equal to all of them sits at 50 %. NaNs in
    ``values`` are left out; none left gives NaN.

    Examples
    --------
    >>> percentile_of(7, [6, 7, 8, 9])
    37.5
    """
    vals = _finite(values)
    if vals.size == 0:
        return float("nan")
    p = float(value)
    return float(100.0 * (np.count_nonzero(vals < p) + 0.5 * np.count_nonzero(vals == p))
                 / vals.size)


def observed_range(values: Any) -> tuple:
    """``(median, p5, p95)`` of the finite ``values``; the percentiles are observed values.

    The study's one percentile method, symmetric and without interpolation
    (values spread over decades would otherwise give a bound no seed
    reached): of ``n`` sorted values it leaves out ``floor(0.05 n)`` at each
    end. With five values the range is [smallest, largest]; with twenty it
    leaves out one at each end. NaNs when none is finite.

    Examples
    --------
    >>> observed_range([1.0, 2.0, 3.0, 4.0, 50.0])
    (3.0, 1.0, 50.0)
    >>> observed_range(range(20))[1:]
    (1.0, 18.0)
    """
    v = np.sort(_finite(values))
    if v.size == 0:
        return (math.nan, math.nan, math.nan)
    low, high = RANGE_PERCENTILES
    cut_lo = int(math.floor(v.size * low / 100.0 + 1e-9))
    cut_hi = int(math.floor(v.size * (100.0 - high) / 100.0 + 1e-9))
    return float(np.median(v)), float(v[cut_lo]), float(v[v.size - 1 - cut_hi])


def decades(value: Any, reference: Any, *, names: tuple = ("value", "reference")) -> float:
    """log10(value / reference): how many orders of magnitude ``value`` is above ``reference``.

    Both must be > 0; ``names`` are how a refusal names them.

    Examples
    --------
    >>> decades(1e-9, 1e-12)
    3.0
    """
    return math.log10(real(value, names[0], minimum=0, strict_minimum=True)
                      / real(reference, names[1], minimum=0, strict_minimum=True))


def spearman_interval(ours, paper, n_boot: int = 2000, rng=0, level: float = 0.95,
                      clip: float | None = None) -> dict:
    """Spearman's rho between our ranking and a reference one, with a bootstrap interval.

    Parameters
    ----------
    ours : pandas.DataFrame
        One row per seed, one column per item (e.g. activation), values to rank
        (lower is better).
    paper : pandas.Series
        The reference value per item (same items).
    n_boot : int
        Bootstrap resamples of the seeds (rows drawn with replacement; rho of
        the resample's medians each time).
    rng : int, Generator or None
    level : float
        Coverage of the interval.
    clip : float, optional
        Our values below this tie at it (the training resolution of MSEs).

    Returns
    -------
    dict
        ``rho`` (of our medians), ``low``, ``high`` and ``n_seeds``.

    Examples
    --------
    >>> import pandas as pd
    >>> paper = pd.Series([1.0, 2.0, 3.0], index=list("abc"))
    >>> ours = pd.DataFrame([[1, 2, 3], [1, 3, 2], [1, 2, 3]], columns=list("abc"))
    >>> r = spearman_interval(ours, paper, n_boot=100)
    >>> r["rho"], r["n_seeds"]
    (1.0, 3)
    """
    from scipy.stats import rankdata, spearmanr

    n_boot = positive_int(n_boot, "n_boot")
    level = real(level, "level", minimum=0.0, maximum=1.0, strict_minimum=True)
    items = list(paper.index)
    missing = [c for c in items if c not in ours.columns]
    if missing:
        raise InputError(f"ours has no column for {', '.join(map(str, missing))}")
    table = ours[items].to_numpy(dtype=float)
    if clip is not None:
        table = np.maximum(table, clip)
    ref = paper.to_numpy(dtype=float)
    with warnings.catch_warnings():  # constant ranks: rho is undefined, NaN says so
        warnings.simplefilter("ignore")
        rho = float(spearmanr(np.median(table, axis=0), ref).statistic)
    gen = as_rng(rng)
    picks = gen.integers(0, table.shape[0], (n_boot, table.shape[0]))
    meds = np.median(table[picks], axis=1)                      # (n_boot, items)
    # Spearman's rho of each resample: Pearson's r of the ranks, ties averaged (as spearmanr)
    boots = _pearson_rows(rankdata(meds, axis=1), rankdata(ref))
    if np.isnan(boots).all():
        lo = hi = float("nan")
    else:
        lo, hi = np.nanpercentile(boots, [50 * (1 - level), 50 * (1 + level)])
    return {"rho": rho, "low": float(lo), "high": float(hi), "n_seeds": int(table.shape[0])}


def _pearson_rows(rows: np.ndarray, ref: np.ndarray) -> np.ndarray:
    a = rows - rows.mean(axis=1, keepdims=True)
    b = ref - ref.mean()
    den = np.sqrt((a * a).sum(axis=1) * (b * b).sum())
    with np.errstate(invalid="ignore", divide="ignore"):
        return (a @ b) / den


def stable_number(value: Any, floor: float = TRAINING_RESOLUTION_M2, digits: int = 2,
                  unit: str = "") -> str:
    """A number in a form that does not change with the machine's floating-point library.

    Values below ``floor`` (:data:`TRAINING_RESOLUTION_M2` by default: a
    trained network's MSE there changes with the last bit of the data) read
    ``"< floor"``; others get ``digits`` significant digits in scientific
    notation. NaN reads ``"n/a"``.

    Examples
    --------
    >>> stable_number(2.2430017e-26), stable_number(3.0612e-06), stable_number(float("nan"))
    ('< 1e-12', '3.1e-06', 'n/a')
    >>> stable_number(0.1357, floor=0, unit=" %")
    '1.4e-01 %'
    """
    if value is None or not np.isfinite(value):
        return "n/a"
    if floor and abs(value) < floor:
        return f"< {floor:.0e}".replace("e-0", "e-").replace("e+0", "e+") + unit
    return f"{value:.{digits - 1}e}" + unit


def stable_range(values: Any, floor: float = TRAINING_RESOLUTION_M2, digits: int = 2,
                 percent: bool = False) -> str:
    """Median [5th, 95th percentile] of ``values`` in the form of :func:`stable_number`.

    The percentiles are observed values (:func:`observed_range`). With
    ``percent``, plain decimals at ``digits`` significant digits and a % sign.

    Examples
    --------
    >>> stable_range([1e-26, 2e-13, 3e-12, 4e-9, 5e-9])
    '3.0e-12 [< 1e-12, 5.0e-09]'
    >>> stable_range([0.13, 0.15, 0.2], percent=True)
    '0.15 % [0.13, 0.2]'
    """
    v = np.asarray(values, dtype=float).ravel()
    if not np.isfinite(v).any():
        return "n/a"
    med, lo, hi = observed_range(v)
    if percent:
        f = (lambda x: f"{x:.{digits}g}")
        return f"{f(med)} % [{f(lo)}, {f(hi)}]"
    f = (lambda x: stable_number(x, floor, digits))
    return f"{f(med)} [{f(lo)}, {f(hi)}]"
