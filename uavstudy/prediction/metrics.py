"""The paper's five error measures (Table 4), in metres.

Paper, section 4, Table 4; SPEC section 2. With ``y`` the targets and
``y_hat`` the predictions, over all ``n`` test values (UAVs x samples):

* MSE = mean((y - y_hat)^2), m^2; RMSE = sqrt(MSE), m; MAE = mean|y - y_hat|, m;
* MAPE = mean(|y - y_hat| / |y|) x 100 %;
* SMAPE = mean(2 |y - y_hat| / (|y| + |y_hat|)) x 100 %.

MAPE and SMAPE are undefined where their denominator is 0 (z is exactly 0 at
take-off and landing). The rule used here: **terms whose denominator is 0 are
left out** of the mean, and the number left out is reported with the
metric (``mape_left_out``, ``smape_left_out``). A SMAPE term with
``y = y_hat = 0`` is a perfect prediction, so leaving it out makes SMAPE
larger, never smaller, than counting it as 0.
"""
from __future__ import annotations

from typing import Any, Union

import numpy as np

from .._checks import InputError, finite_array

__all__ = ["METRICS", "regression_metrics", "smape_upper_bound"]

#: The metric names, in the paper's order (Table 4).
METRICS = ("mse", "rmse", "mae", "mape", "smape")


def regression_metrics(targets: Any, predictions: Any) -> dict:
    """MSE, RMSE, MAE, MAPE and SMAPE of ``predictions`` against ``targets``.

    Parameters
    ----------
    targets, predictions : array_like
        Same shape; every value is one term (e.g. test UAVs x 201 samples), metres.

    Returns
    -------
    dict
        ``mse`` (m^2), ``rmse`` (m), ``mae`` (m), ``mape`` (%), ``smape`` (%),
        ``n`` (terms), ``mape_left_out`` and ``smape_left_out`` (terms left
        out for a zero denominator). A percentage is NaN when every term was
        left out.

    Examples
    --------
    >>> m = regression_metrics([0.0, 2.0, 4.0], [0.0, 1.0, 4.0])
    >>> round(m["mse"], 4), round(m["mape"], 1), m["mape_left_out"], m["smape_left_out"]
    (0.3333, 25.0, 1, 1)
    >>> round(m["smape"], 2)
    33.33
    """
    y = finite_array(targets, "targets")
    y_hat = finite_array(predictions, "predictions")
    if y.shape != y_hat.shape:
        raise InputError(f"targets and predictions must have the same shape, got {y.shape} and "
                         f"{y_hat.shape}")
    y, y_hat = y.ravel(), y_hat.ravel()
    err = np.abs(y - y_hat)
    mse = float(np.mean(err ** 2))
    ape_ok = y != 0
    sape_den = np.abs(y) + np.abs(y_hat)
    sape_ok = sape_den != 0
    mape = float(np.mean(err[ape_ok] / np.abs(y[ape_ok])) * 100.0) if ape_ok.any() else float("nan")
    smape = (float(np.mean(2.0 * err[sape_ok] / sape_den[sape_ok]) * 100.0)
             if sape_ok.any() else float("nan"))
    return {
        "mse": mse,
        "rmse": float(np.sqrt(mse)),
        "mae": float(np.mean(err)),
        "mape": mape,
        "smape": smape,
        "n": int(y.size),
        "mape_left_out": int(np.count_nonzero(~ape_ok)),
        "smape_left_out": int(np.count_nonzero(~sape_ok)),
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
