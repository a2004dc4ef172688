"""The risk of a mission losing 2R, with its exact binomial interval (beyond the paper).

Over ``n`` independent missions (draws of the air, swarms) of which ``k``
failed, the risk of a mission failing is estimated by ``k / n`` and bounded
with the exact interval of Clopper and Pearson (1934): the one-sided upper
bound at level ``1 - alpha`` is the ``1 - alpha`` quantile of
``Beta(k + 1, n - k)`` (1 when ``k = n``), the two-sided interval runs from
the ``alpha / 2`` quantile of ``Beta(k, n - k + 1)`` (0 when ``k = 0``) to the
``1 - alpha / 2`` quantile of ``Beta(k + 1, n - k)``. With no failure the
one-sided bound is ``1 - alpha^(1/n)``: 0 of 1,000 bounds the risk below
0.30 %, 0 of 100 below 3.0 %, 0 of 3 only below 63 %.
"""
from __future__ import annotations

from .._checks import InputError, positive_int, real

__all__ = ["clopper_pearson", "mission_risk"]


def clopper_pearson(failed: int, missions: int, level: float = 0.95) -> dict:
    """The exact (Clopper-Pearson) bounds of a failure rate (the module notes).

    Parameters
    ----------
    failed : int
        Missions that failed, in ``[0, missions]``.
    missions : int
        Independent missions, >= 1.
    level : float
        Confidence level, in (0, 1).

    Returns
    -------
    dict
        ``upper_one_sided`` and ``interval`` (``(low, high)``, two-sided), at ``level``.

    Examples
    --------
    >>> round(100 * clopper_pearson(0, 1000)["upper_one_sided"], 4)  # per cent
    0.2991
    >>> [round(x, 4) for x in clopper_pearson(3, 10)["interval"]]
    [0.0667, 0.6525]
    """
    from scipy.stats import beta

    n = positive_int(missions, "missions")
    k = positive_int(failed, "failed", minimum=0, maximum=n)
    level = real(level, "level", minimum=0.0, maximum=1.0, strict_minimum=True)
    if level >= 1.0:
        raise InputError(f"level must lie in (0, 1), got {level:g}")
    alpha = 1.0 - level
    upper = 1.0 if k == n else float(beta.ppf(level, k + 1, n - k))
    low = 0.0 if k == 0 else float(beta.ppf(alpha / 2, k, n - k + 1))
    high = 1.0 if k == n else float(beta.ppf(1 - alpha / 2, k + 1, n - k))
    return {"upper_one_sided": upper, "interval": (low, high)}


def mission_risk(failed: int, missions: int, level: float = 0.95) -> dict:
    """The risk of a mission failing: estimate and exact bounds, JSON-able (the module notes).

    Returns
    -------
    dict
        ``failed``, ``missions``, ``estimate`` (``failed / missions``),
        ``upper_95_one_sided`` and ``interval_95`` (at ``level``; the key
        names say 95 only at the default level, else ``upper_one_sided`` and
        ``interval``), ``level`` and ``method``.

    Examples
    --------
    >>> r = mission_risk(0, 100)
    >>> r["estimate"], round(r["upper_95_one_sided"], 4)
    (0.0, 0.0295)
    """
    bounds = clopper_pearson(failed, missions, level)
    tag = "_95" if abs(level - 0.95) < 1e-12 else ""
    return {"failed": int(failed), "missions": int(missions),
            "estimate": int(failed) / int(missions),
            f"upper{tag}_one_sided": bounds["upper_one_sided"],
            f"interval{tag}": list(bounds["interval"]), "level": float(level),
            "method": "Clopper-Pearson (exact binomial)"}
