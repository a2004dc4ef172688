"""Tables over seeds: median and spread per activation, the paper beside us, the ranking.

Paper, Tables 5-7; each cell over several seeds, with median and spread
(:ref:`methods-prediction-baselines`). Everything here reads the tidy tables of
:func:`uavstudy.studies.compare_activations`.
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from .._checks import InputError, choice
from .._stats import LINEAR_FLOOR_M2, TRAINING_RESOLUTION_M2, stable_number, stable_range
from .training import AXES, CLEAN_TEST, SPLITS
from .metrics import METRICS

__all__ = ["LINEAR_FLOOR_M2", "TRAINING_RESOLUTION_M2", "aggregate_over_seeds", "format_summary",
           "label", "noise_table", "ranking", "short_table", "stable_number", "stable_range",
           "summary_table"]

#: Display names of the activations (the paper's spelling, Elliott with two t).
_LABELS = {
    "sigmoid": "Sigmoid", "tanh": "Tanh", "relu": "ReLU", "leaky_relu": "Leaky ReLU",
    "swish": "Swish", "maxout": "Maxout", "elliott": "Elliott",
    "adaptoswelligauss": "AdaptoSwelliGauss", "linear": "linear (least squares)",
}


def label(name: str) -> str:
    """The display name of an activation (the paper's spelling, Elliott with two t).

    Examples
    --------
    >>> label("elliott"), label("softplus")
    ('Elliott', 'softplus')
    """
    return _LABELS.get(name, name)


def aggregate_over_seeds(results: Any, by: Sequence[str] = ("activation",),
                         split: str | None = None) -> Any:
    """Median, min and max of every metric over the seeds, per group of ``by`` columns.

    Parameters
    ----------
    results : pandas.DataFrame
        Tidy rows of :func:`uavstudy.studies.compare_activations`.
    by : sequence of str
        Grouping columns; groups keep the order of their first appearance.
    split : {'train', 'val', 'test', 'test_clean'}, optional
        Keep only that split's rows (default: the rows as given).

    Returns
    -------
    pandas.DataFrame
        Index ``by``; ``<metric>_median``, ``<metric>_min``, ``<metric>_max`` per
        metric, ``seeds`` and ``epochs_median``.
    """
    import pandas as pd

    by = list(by)
    missing = [c for c in by if c not in results.columns]
    if missing:
        raise InputError(f"unknown grouping column(s) {', '.join(missing)} in by; valid: "
                         f"{', '.join(results.columns)}")
    if split is not None:
        split = choice(split, "split", (*SPLITS, CLEAN_TEST))
        results = results[results["split"] == split]
        if results.empty:
            raise InputError(f"no results for split {split!r}")
    g = results.groupby(by, sort=False)
    out = pd.DataFrame(index=g.size().index)
    for m in METRICS:
        out[f"{m}_median"] = g[m].median()
        out[f"{m}_min"] = g[m].min()
        out[f"{m}_max"] = g[m].max()
    out["seeds"] = g["seed"].nunique()
    out["epochs_median"] = g["epochs"].median()
    return out


def summary_table(results: Any, axis: str, split: str = "test", paper: bool = True) -> Any:
    """Median, minimum and maximum over seeds of every metric, per activation, for one axis.

    Parameters
    ----------
    results : pandas.DataFrame
        From :func:`uavstudy.studies.compare_activations` (one dataset).
    axis : {'x', 'y', 'z'}
    split : {'train', 'val', 'test', 'test_clean'}
    paper : bool
        Add the paper's test MSE and SMAPE (Tables 5-7) as ``paper_mse`` and
        ``paper_smape``.

    Returns
    -------
    pandas.DataFrame
        Index ``activation`` (the order of the grid, the baseline last); columns
        ``<metric>_median``, ``<metric>_min``, ``<metric>_max`` for each metric,
        ``seeds``, ``epochs_median`` and, with ``paper``, the paper's columns.
    """
    axis = choice(axis, "axis", AXES)
    split = choice(split, "split", (*SPLITS, CLEAN_TEST))
    sub = results[(results["axis"] == axis) & (results["split"] == split)]
    if sub.empty:
        raise InputError(f"no results for axis {axis!r} and split {split!r}")
    if sub["dataset"].nunique() > 1:
        raise InputError("results hold several datasets; select one first")
    out = aggregate_over_seeds(sub, ["activation"])
    if paper:
        from ..paper import activation_table

        out = out.join(activation_table(axis), how="left")
    return out


def noise_table(results: Any, metric: str = "mse", split: str = CLEAN_TEST) -> Any:
    """Median ``metric`` over seeds, one row per noise level, one column per activation."""
    metric = choice(metric, "metric", METRICS)
    if "noise" not in results.columns:
        raise InputError("results have no noise column; run run_grid with noise=[...]")
    s = aggregate_over_seeds(results, by=("noise", "activation"), split=split)
    return s[f"{metric}_median"].unstack("activation")[list(dict.fromkeys(results["activation"]))]


def ranking(summary: Any, metric: str = "mse") -> Any:
    """Ranks by our median and by the paper's value of ``metric`` (1 = lowest error).

    Only the paper's eight activations are ranked (the baseline is not in its tables).
    """
    import pandas as pd

    metric = choice(metric, "metric", ("mse", "smape"))
    s = summary.dropna(subset=[f"paper_{metric}"])
    out = pd.DataFrame({f"ours_{metric}": s[f"{metric}_median"],
                        f"paper_{metric}": s[f"paper_{metric}"]})
    out["our_rank"] = out[f"ours_{metric}"].rank(method="min").astype(int)
    out["paper_rank"] = out[f"paper_{metric}"].rank(method="min").astype(int)
    return out.sort_values("our_rank", kind="stable")


def _sci(v: Any) -> str:
    return "n/a" if v is None or not np.isfinite(v) else f"{v:.2e}"


def _pct(v: Any) -> str:
    return "n/a" if v is None or not np.isfinite(v) else f"{v:.3g}%"


def format_summary(summary: Any) -> Any:
    """The summary as strings at fixed precision: median [min, max], 3 significant digits.

    MSE, RMSE and MAE in scientific notation, MAPE and SMAPE in percent; the
    paper's values beside ours.
    """
    import pandas as pd

    out = pd.DataFrame(index=summary.index)
    for m in METRICS:
        f = _pct if m in ("mape", "smape") else _sci
        out[m] = [f"{f(a)} [{f(b)}, {f(c)}]" for a, b, c in
                  zip(summary[f"{m}_median"], summary[f"{m}_min"], summary[f"{m}_max"])]
    if "paper_mse" in summary:
        out["paper mse"] = [_sci(v) if np.isfinite(v) else "" for v in summary["paper_mse"]]
        out["paper smape"] = [_pct(v) if np.isfinite(v) else "" for v in summary["paper_smape"]]
    return out


def short_table(results: Any, axis: str, split: str = "test", paper: bool = True) -> Any:
    """The numbers that carry chapter 2's argument for one axis, in a form that stays put.

    One row per activation (the linear map last): our median test MSE, the
    paper's, how many decades ours lies from the paper's, and ours as a
    multiple of the linear map's. Values below the training resolution read
    ``"< 1e-12"``; a linear map below :data:`LINEAR_FLOOR_M2` gives a lower
    bound on the multiple (``"> 1e12"``).

    Returns
    -------
    pandas.DataFrame
        Index: the activations' display names; every value a string.
    """
    import pandas as pd

    s = summary_table(results, axis, split, paper=paper)
    lin = float(s.loc["linear", "mse_median"]) if "linear" in s.index else float("nan")
    rows = {}
    for act, r in s.iterrows():
        med = float(r["mse_median"])
        row = {"median test MSE (m²)": stable_number(med, floor=LINEAR_FLOOR_M2
                                                    if act == "linear" else TRAINING_RESOLUTION_M2)}
        if paper:
            p = r.get("paper_mse", np.nan)
            row["paper (m²)"] = "" if not np.isfinite(p) else f"{p:.3e}"
            if not np.isfinite(p):
                row["ours / paper (decades)"] = ""
            elif med < TRAINING_RESOLUTION_M2:
                row["ours / paper (decades)"] = f"< {np.log10(TRAINING_RESOLUTION_M2 / p):+.1f}"
            else:
                row["ours / paper (decades)"] = f"{np.log10(med / p):+.1f}"
        if act == "linear" or not np.isfinite(lin):
            row["× the linear map"] = ""
        elif lin < LINEAR_FLOOR_M2:
            row["× the linear map"] = ("both below their floors" if med < TRAINING_RESOLUTION_M2
                                       else f"> 1e{int(np.floor(np.log10(med / LINEAR_FLOOR_M2)))}")
        else:
            row["× the linear map"] = f"{med / lin:.3g}"
        rows[label(act)] = row
    return pd.DataFrame.from_dict(rows, orient="index")
