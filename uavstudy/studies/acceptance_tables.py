"""The flown acceptance record read as chapter 6 shows it: the passing margins and the frontier.

Beyond the paper (issue 26, items 4 and 7); :ref:`methods-flown`. The record
``data/results/flown_acceptance.csv`` (:func:`uavstudy.studies.acceptance_rows`)
holds one row per planner, envelope, pads, margin and swarm. Two readings:

* :func:`passing_table` -- per planner, envelope and pads, the passing margin
  (the smallest with no failed mission on any swarm flown at it) with its
  missions, its risk (estimate, exact one-sided 95 % bound and two-sided
  interval, :func:`uavstudy.takeoff.mission_risk`), and the take-off and
  formation times at it (median and the study's 5-95 % range);
* :func:`frontier` -- per planner, envelope, pads and margin, the take-off
  time against the flown risk, every margin the search flew.

The missions of a row are independent trials: every draw of a swarm has a
flight seed of its own, the same for every planner (common random numbers),
and no two swarms share one. A margin of the search that failed was flown on
the swarms up to its first failed one only, so its risk comes from fewer
missions and is an estimate of the risk at that margin, not a bound.
"""
from __future__ import annotations

import numpy as np

from .._checks import InputError
from .._stats import observed_range

__all__ = ["frontier", "passing_table"]

_KEYS = ["planner", "envelope", "pads"]
_NEEDED = ("planner", "envelope", "pads", "margin_m", "seed", "n_draws", "n_failed",
           "takeoff_makespan_s", "formation_s", "min_separation_m", "passing_margin_m")


def _check(rows):
    missing = [c for c in _NEEDED if c not in rows.columns]
    if missing:
        raise InputError(f"the acceptance record lacks the column(s) {', '.join(missing)}")


def _risk(failed: int, missions: int) -> dict:
    from ..takeoff import mission_risk

    r = mission_risk(int(failed), int(missions))
    return {"missions": int(missions), "failed": int(failed), "risk": r["estimate"],
            "risk_low": r["interval_95"][0], "risk_high": r["interval_95"][1],
            "risk_upper_95": r["upper_95_one_sided"]}


def frontier(rows):
    """Take-off time against flown risk: one row per planner, envelope, pads and margin.

    Returns
    -------
    pandas.DataFrame
        ``planner, envelope, pads, margin_m, n_swarms, missions, failed, risk,
        risk_low, risk_high, risk_upper_95`` (exact Clopper-Pearson bounds),
        ``takeoff_median_s`` and ``formation_median_s`` (over the swarms flown).

    Examples
    --------
    >>> import pandas as pd
    >>> t = pd.DataFrame({"planner": ["a"] * 3, "envelope": ["default"] * 3,
    ...                   "pads": ["paper"] * 3, "margin_m": [0.0, 0.5, 0.5],
    ...                   "seed": [0, 0, 1], "n_draws": [10, 50, 50],
    ...                   "n_failed": [4, 0, 0], "takeoff_makespan_s": [40.0, 80.0, 90.0],
    ...                   "formation_s": [40.0, 80.0, 90.0],
    ...                   "min_separation_m": [0.8, 1.2, 1.3], "passing_margin_m": 0.5})
    >>> f = frontier(t)
    >>> f[["margin_m", "missions", "failed", "risk"]].values.tolist()
    [[0.0, 10.0, 4.0, 0.4], [0.5, 100.0, 0.0, 0.0]]
    """
    import pandas as pd

    _check(rows)
    out = []
    for key, group in rows.groupby([*_KEYS, "margin_m"], sort=False):
        out.append({**dict(zip([*_KEYS, "margin_m"], key)), "n_swarms": int(len(group)),
                    **_risk(group["n_failed"].sum(), group["n_draws"].sum()),
                    "takeoff_median_s": float(group["takeoff_makespan_s"].median()),
                    "formation_median_s": float(group["formation_s"].median())})
    return pd.DataFrame(out)


def passing_table(rows):
    """Per planner, envelope and pads: the passing margin and what it costs.

    Returns
    -------
    pandas.DataFrame
        ``planner, envelope, pads, passing_margin_m, n_swarms, missions,
        failed, risk_upper_95`` (one-sided 95 %), ``risk_low``, ``risk_high``
        (two-sided), ``takeoff_median_s``, ``takeoff_low_s``,
        ``takeoff_high_s``, ``formation_median_s``, ``formation_low_s``,
        ``formation_high_s``, ``min_separation_m`` (over every mission) and
        ``margin_below_m``, the search's last failing margin, with its
        ``failed_below`` of ``missions_below``. Where no margin passes (a
        search or confirmation not finished), ``passing_margin_m`` is NaN and
        ``last_margin_m``, ``last_swarms``, ``last_missions``, ``last_failed``
        and ``last_risk_upper_95`` say how far the last margin was flown.
    """
    import pandas as pd

    _check(rows)
    out = []
    for key, group in rows.groupby(_KEYS, sort=False):
        m = float(group["passing_margin_m"].iloc[0])
        entry = dict(zip(_KEYS, key))
        if not np.isfinite(m):  # the search's last margin, as far as it was flown
            last = float(group["margin_m"].max())
            at = group[np.isclose(group["margin_m"], last)]
            risk = _risk(at["n_failed"].sum(), at["n_draws"].sum())
            out.append({**entry, "passing_margin_m": np.nan, "last_margin_m": last,
                        "last_swarms": int(len(at)), "last_missions": risk["missions"],
                        "last_failed": risk["failed"],
                        "last_risk_upper_95": risk["risk_upper_95"]})
            continue
        at = group[np.isclose(group["margin_m"], m)]
        below = group[group["margin_m"] < m - 1e-9]
        t, f = observed_range(at["takeoff_makespan_s"]), observed_range(at["formation_s"])
        risk = _risk(at["n_failed"].sum(), at["n_draws"].sum())
        last = float(below["margin_m"].max()) if len(below) else np.nan
        worst = below[np.isclose(below["margin_m"], last)] if len(below) else below
        out.append({**entry, "passing_margin_m": m, "n_swarms": int(len(at)),
                    **{k: risk[k] for k in ("missions", "failed", "risk_upper_95",
                                            "risk_low", "risk_high")},
                    "takeoff_median_s": t[0], "takeoff_low_s": t[1], "takeoff_high_s": t[2],
                    "formation_median_s": f[0], "formation_low_s": f[1],
                    "formation_high_s": f[2],
                    "min_separation_m": float(at["min_separation_m"].min()),
                    "margin_below_m": last,
                    "failed_below": int(worst["n_failed"].sum()) if len(worst) else 0,
                    "missions_below": int(worst["n_draws"].sum()) if len(worst) else 0})
    return pd.DataFrame(out)
