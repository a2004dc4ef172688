"""The paper's five error measures (Table 4), in metres, and the rule for near-zero targets.

Paper, section 4, Table 4 (Methods and decisions: :ref:`methods-prediction-metrics`). With
``y`` the targets and ``y_hat`` the predictions, over all ``n`` test values
(UAVs x samples):

* MSE = mean((y - y_hat)^2), m^2; RMSE = sqrt(MSE), m; MAE = mean|y - y_hat|, m;
* MAPE = mean(|y - y_hat| / |y|) x 100 %;
* SMAPE = mean(2 |y - y_hat| / (|y| + |y_hat|)) x 100 %.

MAPE and SMAPE divide by the size of the target. The altitude is 0 at
take-off and, up to rounding residue of about 1e-12 m, at landing; a term on
such a target is worth up to 200 % whatever the error in metres, so a single
sample can make a SMAPE. The rule used here: **a target whose size is below**
:data:`ZERO_TOLERANCE_M` (1e-9 m, far below any position the study predicts
and far above rounding residue) **counts as zero and leaves MAPE and SMAPE**;
the number left out is reported with the metric (``mape_left_out``,
``smape_left_out``). ``smape_with_near_zero`` is the literal formula over
every term whose denominator is not 0, so that the two can be shown side by
side. MSE, RMSE and MAE keep every term.
"""
from __future__ import annotations

from typing import Any, Union

import numpy as np

from .._checks import InputError, finite_array

__all__ = ["METRICS", "ZERO_TOLERANCE_M", "regression_metrics", "smape_upper_bound"]

#: The metric names, in the paper's order (Table 4).
METRICS = ("mse", "rmse", "mae", "mape", "smape")

#: Targets smaller than this (metres) count as zero: they leave MAPE and SMAPE.
ZERO_TOLERANCE_M = 1e-9


def regression_metrics(targets: Any, predictions: Any,
                       zero_tolerance: float = ZERO_TOLERANCE_M) -> dict:
    """MSE, RMSE, MAE, MAPE and SMAPE of ``predictions`` against ``targets``.

    Parameters
    ----------
    targets, predictions : array_like
        Same shape; every value is one term (e.g. test UAVs x 201 samples), metres.
    zero_tolerance : float
        Targets with ``|y| < zero_tolerance`` (metres, >= 0) count as zero and
        leave MAPE and SMAPE (0 leaves out exact zeros only).

    Returns
    -------
    dict
        ``mse`` (m^2), ``rmse`` (m), ``mae`` (m), ``mape`` (%), ``smape`` (%),
        ``smape_with_near_zero`` (%, the literal formula: only terms whose
        denominator is 0 are left out), ``n`` (terms), ``mape_left_out`` and
        ``smape_left_out`` (terms left out of MAPE and SMAPE: targets below
        the tolerance). A percentage is NaN when every term was left out.

    Examples
    --------
    >>> m = regression_metrics([0.0, 2.0, 4.0], [0.0, 1.0, 4.0])
    >>> round(m["mse"], 4), round(m["mape"], 1), m["mape_left_out"], m["smape_left_out"]
    (0.3333, 25.0, 1, 1)
    >>> round(m["smape"], 2)
    33.33

    A rounding-level target (1e-12 m) predicted as 1e-6 m is a term of 200 %
    in the literal formula; SMAPE leaves it out.

    >>> m = regression_metrics([1e-12, 10.0], [1e-6, 10.0])
    >>> round(m["smape_with_near_zero"], 3), m["smape"], m["smape_left_out"]
    (100.0, 0.0, 1)
    """
    from .._checks import real

    zero_tolerance = real(zero_tolerance, "zero_tolerance", minimum=0.0)
    y = finite_array(targets, "targets")
    y_hat = finite_array(predictions, "predictions")
    if y.shape != y_hat.shape:
        raise InputError(f"targets and predictions must have the same shape, got {y.shape} and "
                         f"{y_hat.shape}")
    y, y_hat = y.ravel(), y_hat.ravel()
    err = np.abs(y - y_hat)
    mse = float(np.mean(err ** 2))
    size = np.abs(y)
    kept = size >= zero_tolerance if zero_tolerance > 0 else size != 0
    den = size + np.abs(y_hat)
    sape_ok = den != 0

    def _percent(mask: np.ndarray, terms: np.ndarray) -> float:
        return float(np.mean(terms[mask]) * 100.0) if mask.any() else float("nan")

    with np.errstate(divide="ignore", invalid="ignore"):
        ape = err / size
        sape = 2.0 * err / den
    return {
        "mse": mse,
        "rmse": float(np.sqrt(mse)),
        "mae": float(np.mean(err)),
        "mape": _percent(kept, ape),
        "smape": _percent(kept & sape_ok, sape),
        "smape_with_near_zero": _percent(sape_ok, sape),
        "n": int(y.size),
        "mape_left_out": int(np.count_nonzero(~kept)),
        "smape_left_out": int(np.count_nonzero(~(kept & sape_ok))),
    }


def smape_upper_bound(mse: Any, targets: Any) -> Union[float, np.ndarray]:
    """The largest SMAPE (%) that an MSE allows on these targets.

    Each SMAPE term is at most ``2 |e| / |y|`` (the denominator ``|y| + |y_hat|``
    is at least ``|y|``), and by the Cauchy-Schwarz inequality their mean is at
    most ``2 sqrt(MSE) sqrt(mean(1 / y^2))``; terms with ``y = 0`` are left out,
    as :func:`regression_metrics` leaves them out. Used to check that a reported
    pair (MSE, SMAPE) can hold together (paper, Tables 5-7).

    Parameters
    ----------
    mse : float or array_like
        Mean squared error(s), m^2 (>= 0).
    targets : array_like
        The target values the errors are measured on, metres.

    Returns
    -------
    float or numpy.ndarray
        The bound, in per cent, one per MSE.

    Examples
    --------
    >>> y = np.array([10.0, 20.0, 40.0])
    >>> p = y + np.array([0.1, -0.2, 0.1])
    >>> m = regression_metrics(y, p)
    >>> bool(m["smape"] <= smape_upper_bound(m["mse"], y))
    True
    """
    y = finite_array(targets, "targets").ravel()
    y = y[y != 0]
    if y.size == 0:
        raise InputError("targets must hold at least one non-zero value")
    m = np.asarray(mse, dtype=float)
    if np.any(~np.isfinite(m)) or np.any(m < 0):
        raise InputError("mse must be finite and >= 0")
    bound = 200.0 * np.sqrt(m) * np.sqrt(np.mean(1.0 / y ** 2))
    return float(bound) if bound.ndim == 0 else bound
