"""Chapter 10's record read back: medians over seeds, the floor, paired ratios and Wilcoxon tests.

Beyond the paper. The comparison's record (one row per model, activation
and seed, :data:`uavstudy.studies.nonlinear_cells.RECORD_COLUMNS`) is read
here into what the chapter shows: for each model its test MSE over the seeds
(median and range: the study's 5-95 % as observed values, with ten seeds the
smallest and the largest), as a multiple of the noise floor, its train time,
and its test MSE paired by seed with the tanh network's: the median ratio,
the share of seeds on which it is lower, and a two-sided Wilcoxon
signed-rank test of the log ratios (exact for these sizes: it reads only the
signs and ranks of the paired differences).
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from .._checks import InputError
from .._stats import observed_range

__all__ = ["REFERENCE", "comparison_summary", "paired", "wilcoxon_p", "write_json"]

#: The row every other is paired with: the paper's network with tanh, on the five inputs.
REFERENCE = ("network", "tanh")


def wilcoxon_p(a: Sequence[float], b: Sequence[float]) -> float:
    """Two-sided Wilcoxon signed-rank p of ``log(a / b)``, paired (NaN with fewer than 2 pairs).

    Examples
    --------
    >>> round(wilcoxon_p([2.0] * 10, [1.0] * 10), 5)  # ten of ten higher: 2 / 2**10
    0.00195
    """
    from scipy.stats import wilcoxon

    a_, b_ = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = np.log(a_ / b_)
    d = d[np.isfinite(d)]
    if d.size < 2 or np.all(d == 0):
        return math.nan
    return float(wilcoxon(d, alternative="two-sided").pvalue)


def _by_seed(record: Any, model: str, activation: str) -> Any:
    rows = record[(record["model"] == model) & (record["activation"] == activation)]
    if rows.empty:
        raise InputError(f"the record has no rows of model {model!r} with activation "
                         f"{activation!r}")
    return rows.set_index("seed")["test_mse_m2"].sort_index()


def paired(record: Any, model: str, activation: str,
           reference: tuple = REFERENCE) -> dict:
    """One row's test MSE paired by seed with ``reference``'s: ratio, share lower, Wilcoxon p.

    Returns
    -------
    dict
        ``ratio_median``, ``ratio_low``, ``ratio_high`` (of the per-seed ratios),
        ``share_lower`` (seeds where this row's MSE is below the reference's),
        ``wilcoxon_p`` and ``n``.
    """
    a = _by_seed(record, model, activation)
    b = _by_seed(record, *reference)
    seeds = a.index.intersection(b.index)
    if seeds.empty:
        raise InputError(f"{model} {activation} and the reference share no seed")
    a, b = a.loc[seeds].to_numpy(), b.loc[seeds].to_numpy()
    med, lo, hi = observed_range(a / b)
    same = (model, activation) == tuple(reference)
    return {"ratio_median": med, "ratio_low": lo, "ratio_high": hi,
            "share_lower": float(np.mean(a < b)),
            "wilcoxon_p": math.nan if same else wilcoxon_p(a, b), "n": int(seeds.size)}


def comparison_summary(record: Any, noise_floor_m2: float,
                       reference: tuple = REFERENCE) -> Any:
    """One row per (experiment, model, activation) of the record, in its order.

    Columns: ``experiment``, ``model``, ``activation``, ``n_seeds``,
    ``test_mse_median``, ``test_mse_low``, ``test_mse_high`` (m^2),
    ``floor_median``, ``floor_low``, ``floor_high`` (the test MSE over the
    noise floor), ``seconds_median`` (train time, s), then :func:`paired`
    with ``reference``: ``ratio_median``, ``ratio_low``, ``ratio_high``,
    ``share_lower``, ``wilcoxon_p``.
    """
    import pandas as pd

    if not noise_floor_m2 > 0:
        raise InputError(f"noise_floor_m2 must be > 0, got {noise_floor_m2!r}")
    rows = []
    keys = record[["experiment", "model", "activation"]].drop_duplicates()
    for experiment, model, activation in keys.itertuples(index=False):
        sub = record[(record["model"] == model) & (record["activation"] == activation)]
        mse = sub["test_mse_m2"].to_numpy(dtype=float)
        med, lo, hi = observed_range(mse)
        pair = paired(record, model, activation, reference)
        rows.append({"experiment": experiment, "model": model, "activation": activation,
                     "n_seeds": int(sub["seed"].nunique()), "test_mse_median": med,
                     "test_mse_low": lo, "test_mse_high": hi,
                     "floor_median": med / noise_floor_m2, "floor_low": lo / noise_floor_m2,
                     "floor_high": hi / noise_floor_m2,
                     "seconds_median": float(sub["train_seconds"].median()),
                     **{k: v for k, v in pair.items() if k != "n"}})
    return pd.DataFrame(rows)


def write_json(path: Any, record: dict) -> Any:
    """Write ``record`` as JSON, atomically, as chapters 5-7 write their findings.

    Indented by one space, with a final newline; a NaN or infinity is refused
    (``allow_nan=False``). Returns the file written (elsewhere than ``path`` only
    under a read-only record).
    """
    import json

    from .._io import write_text_atomic

    try:
        text = json.dumps(record, indent=1, sort_keys=False, allow_nan=False) + "\n"
    except ValueError as exc:
        raise InputError(f"the record holds a value JSON cannot carry: {exc}") from None
    return write_text_atomic(path, text)
