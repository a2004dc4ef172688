"""The activation comparison of chapter 2: every (axis, activation) over seeds.

Paper, section 4.1 and Tables 5-7; SPEC section 2. One run trains the network
of one axis with one activation, from one seed: the seed fixes the division
(``dividerand``, 70 / 15 / 15) and, independently, the initial weights, so
every activation and every axis of a seed sees the same training,
validation and test UAVs. Beyond the paper: several seeds per cell, reported
as median and spread, and a linear least-squares baseline on the same splits.

Everything returns tidy pandas tables: one row per (dataset, axis,
activation, seed, split) with the five metrics of Table 4 in metres, the
epochs run, the stop reason and the seconds the training took.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._checks import InputError, choice, positive_int
from .activations import ACTIVATIONS, activation_names
from .levenberg_marquardt import TrainingRecord, train_lm
from .metrics import METRICS, regression_metrics
from .network import INPUT_MODES, Network, dividerand, fitnet, prediction_problem

__all__ = [
    "AXES",
    "RESULT_COLUMNS",
    "TrainedRun",
    "format_summary",
    "linear_baseline",
    "ranking",
    "run_grid",
    "summary_table",
    "train_axis",
]

AXES = ("x", "y", "z")
SPLITS = ("train", "val", "test")
BASELINE = "linear"

#: Columns of the tidy result tables, in order.
RESULT_COLUMNS = ("dataset", "axis", "activation", "seed", "split", *METRICS, "n",
                  "mape_left_out", "smape_left_out", "epochs", "best_epoch", "stop_reason", "seconds")


def seed_streams(seed):
    """The two generators a seed gives: (division, initial weights), independent streams.

    Every (axis, activation) of one seed sees the same division of the UAVs.
    """
    seed = positive_int(seed, "seed", minimum=0)
    split_seq, init_seq = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(split_seq), np.random.default_rng(init_seq)


@dataclass(frozen=True)
class TrainedRun:
    """One trained network with its split, record and metrics.

    Attributes
    ----------
    network : Network
    record : TrainingRecord
    split : (train, val, test) index arrays
    metrics : dict
        ``{'train': {...}, 'val': {...}, 'test': {...}}``, each from
        :func:`uavstudy.prediction.metrics.regression_metrics` (metres).
    """

    axis: str
    activation: str
    seed: int
    network: Network
    record: TrainingRecord
    split: tuple
    metrics: dict

    def rows(self, dataset: str = "") -> list:
        """Tidy rows, one per split."""
        return [{"dataset": dataset, "axis": self.axis, "activation": self.activation,
                 "seed": self.seed, "split": name, **{k: self.metrics[name][k] for k in
                                                      (*METRICS, "n", "mape_left_out", "smape_left_out")},
                 "epochs": self.record.epochs, "best_epoch": self.record.best_epoch,
                 "stop_reason": self.record.stop_reason, "seconds": self.record.seconds}
                for name in SPLITS]


def train_axis(trajectories, axis: str, activation: str = "tanh", *, seed: int = 0, hidden: int = 15,
               epochs: int = 1000, inputs: str = "axis", ratios=(0.7, 0.15, 0.15),
               fit_scaling: str = "train", error_units: str = "original", **trainlm) -> TrainedRun:
    """Train one axis's network as the paper does and measure it (section 4.1).

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet
    axis : {'x', 'y', 'z'}
    activation : str
        A name of :func:`uavstudy.prediction.activation_names`.
    seed : int
        Fixes the division and, independently, the initial weights.
    hidden : int
        Hidden units (paper: 15).
    epochs : int
        Maximum epochs (paper: 1000).
    inputs : {'axis', 'all'}
        The axis's three waypoint values, or all nine.
    ratios : (float, float, float)
        Train / validation / test ratios of ``dividerand``.
    fit_scaling, error_units
        See :func:`uavstudy.prediction.fitnet` and :func:`uavstudy.prediction.train_lm`.
    **trainlm
        Other ``trainlm`` parameters (``max_fail``, ``min_grad``, ``mu``, ...).

    Returns
    -------
    TrainedRun

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> run = train_axis(generate_swarm(40, seed=0), "z", "tanh", hidden=3, epochs=5)
    >>> sorted(run.metrics), run.record.epochs <= 5
    (['test', 'train', 'val'], True)
    """
    activation = choice(activation, "activation", activation_names())
    x, t = prediction_problem(trajectories, axis, inputs)
    split_rng, init_rng = seed_streams(seed)
    split = dividerand(x.shape[0], ratios, split_rng)
    net = fitnet(x, t, hidden=hidden, activation=activation, train_index=split[0], rng=init_rng,
                 fit_scaling=fit_scaling)
    best, record = train_lm(net, x, t, split, epochs=epochs, error_units=error_units, **trainlm)
    metrics = {name: regression_metrics(t[idx], best.predict(x[idx])) for name, idx in zip(SPLITS, split)}
    return TrainedRun(axis, activation, int(seed), best, record, split, metrics)


def linear_baseline(trajectories, axis: str, *, seed: int = 0, inputs: str = "axis",
                    ratios=(0.7, 0.15, 0.15), dataset: str = "") -> list:
    """An affine least-squares map from the inputs to the 201 positions, on the same split.

    Fitted on the training split with ``numpy.linalg.lstsq`` (minimum-norm
    where the inputs are dependent, as the intermediate x, y are the mean of
    start and destination). On ``minjerk`` data every position is an exact
    linear function of the waypoints, so this fits to rounding error.

    Returns
    -------
    list of dict
        Tidy rows (activation ``'linear'``), one per split.
    """
    x, t = prediction_problem(trajectories, axis, inputs)
    split_rng, _ = seed_streams(seed)
    split = dividerand(x.shape[0], ratios, split_rng)
    start = time.perf_counter()
    design = np.column_stack([x, np.ones(x.shape[0])])
    coef, *_ = np.linalg.lstsq(design[split[0]], t[split[0]], rcond=None)
    seconds = time.perf_counter() - start
    rows = []
    for name, idx in zip(SPLITS, split):
        m = regression_metrics(t[idx], design[idx] @ coef)
        rows.append({"dataset": dataset, "axis": axis, "activation": BASELINE, "seed": int(seed),
                     "split": name, **{k: m[k] for k in (*METRICS, "n", "mape_left_out", "smape_left_out")},
                     "epochs": 0, "best_epoch": 0, "stop_reason": "least squares", "seconds": seconds})
    return rows


# --- the grid ---------------------------------------------------------------------------------
_WORKER_DATA = {}


def _worker_init(trajectories):
    _WORKER_DATA["trajectories"] = trajectories


def _grid_task(task):
    axis, activation, seed, dataset, options = task
    run = train_axis(_WORKER_DATA["trajectories"], axis, activation, seed=seed, **options)
    return run.rows(dataset)


def run_grid(trajectories, *, axes=AXES, activations=ACTIVATIONS, seeds=range(5), hidden: int = 15,
             epochs: int = 1000, inputs: str = "axis", ratios=(0.7, 0.15, 0.15), baseline: bool = True,
             dataset: str = "", workers: int = 1, progress: bool = False, **options) -> pd.DataFrame:
    """Train every (axis, activation, seed) and tabulate the metrics of every split.

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet
    axes, activations, seeds : iterables
        The grid (default: x, y, z; the paper's eight activations; seeds 0-4).
    hidden, epochs, inputs, ratios, **options
        As for :func:`train_axis`.
    baseline : bool
        Add the linear least-squares baseline (activation ``'linear'``).
    dataset : str
        Label put in the ``dataset`` column.
    workers : int
        Processes to train in (1: in this process). Results do not depend on it.
    progress : bool
        Show a tqdm progress bar on standard error.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`RESULT_COLUMNS`, one row per (axis, activation, seed, split).
    """
    axes = [choice(a, "axis", AXES) for a in axes]
    activations = [choice(a, "activation", activation_names()) for a in activations]
    seeds = [positive_int(s, "seed", minimum=0) for s in seeds]
    if not (axes and activations and seeds):
        raise InputError("the grid needs at least one axis, one activation and one seed")
    hidden = positive_int(hidden, "hidden")
    epochs = positive_int(epochs, "epochs")
    inputs = choice(inputs, "input mode", INPUT_MODES)
    workers = positive_int(workers, "workers")
    # Refuse a bad split before any work starts.
    dividerand(trajectories.n_uavs, ratios, 0)
    opts = {"hidden": hidden, "epochs": epochs, "inputs": inputs, "ratios": tuple(ratios), **options}
    tasks = [(a, act, s, dataset, opts) for a in axes for act in activations for s in seeds]
    rows = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(tasks), desc="training", unit="net", file=None)
    try:
        if workers == 1:
            _worker_init(trajectories)
            for task in tasks:
                rows.extend(_grid_task(task))
                if bar is not None:
                    bar.update()
        else:
            import concurrent.futures as cf
            import multiprocessing as mp

            with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                        initializer=_worker_init, initargs=(trajectories,)) as pool:
                for result in pool.map(_grid_task, tasks, chunksize=1):
                    rows.extend(result)
                    if bar is not None:
                        bar.update()
    finally:
        _WORKER_DATA.clear()
        if bar is not None:
            bar.close()
    if baseline:
        for a in axes:
            for s in seeds:
                rows.extend(linear_baseline(trajectories, a, seed=s, inputs=inputs, ratios=ratios,
                                            dataset=dataset))
    df = pd.DataFrame(rows, columns=list(RESULT_COLUMNS))
    order = {name: i for i, name in enumerate([*activations, BASELINE])}
    df = df.sort_values(["axis", "activation", "seed", "split"],
                        key=lambda c: c.map(order) if c.name == "activation" else
                        (c.map({s: i for i, s in enumerate(SPLITS)}) if c.name == "split" else c),
                        kind="stable")
    return df.reset_index(drop=True)


# --- summaries ----------------------------------------------------------------------------------
def summary_table(results: pd.DataFrame, axis: str, split: str = "test", paper: bool = True) -> pd.DataFrame:
    """Median, minimum and maximum over seeds of every metric, per activation, for one axis.

    Parameters
    ----------
    results : pandas.DataFrame
        From :func:`run_grid` (one dataset).
    axis : {'x', 'y', 'z'}
    split : {'train', 'val', 'test'}
    paper : bool
        Add the paper's test MSE and SMAPE (Tables 5-7) as ``paper_mse`` and
        ``paper_smape``.

    Returns
    -------
    pandas.DataFrame
        Index ``activation`` (the paper's order, then ``linear``); columns
        ``<metric>_median``, ``<metric>_min``, ``<metric>_max`` for each metric,
        ``seeds``, ``epochs_median`` and, with ``paper``, the paper's columns.
    """
    axis = choice(axis, "axis", AXES)
    split = choice(split, "split", SPLITS)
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


def aggregate_over_seeds(rows: pd.DataFrame, by) -> pd.DataFrame:
    """Median, min and max of every metric over the seeds, per group of ``by`` columns.

    Groups keep the order of their first appearance. Columns: ``<metric>_median``,
    ``<metric>_min``, ``<metric>_max`` per metric, ``seeds``, ``epochs_median``.
    """
    g = rows.groupby(list(by), sort=False)
    out = pd.DataFrame(index=g.size().index)
    for m in METRICS:
        out[f"{m}_median"] = g[m].median()
        out[f"{m}_min"] = g[m].min()
        out[f"{m}_max"] = g[m].max()
    out["seeds"] = g["seed"].nunique()
    out["epochs_median"] = g["epochs"].median()
    return out


def ranking(summary: pd.DataFrame, metric: str = "mse") -> pd.DataFrame:
    """Ranks by our median and by the paper's value of ``metric`` (1 = lowest error).

    Only the paper's eight activations are ranked (the baseline is not in its tables).
    """
    metric = choice(metric, "metric", ("mse", "smape"))
    s = summary.dropna(subset=[f"paper_{metric}"])
    out = pd.DataFrame({f"ours_{metric}": s[f"{metric}_median"], f"paper_{metric}": s[f"paper_{metric}"]})
    out["our_rank"] = out[f"ours_{metric}"].rank(method="min").astype(int)
    out["paper_rank"] = out[f"paper_{metric}"].rank(method="min").astype(int)
    return out.sort_values("our_rank", kind="stable")


def _sci(v) -> str:
    return "n/a" if v is None or not np.isfinite(v) else f"{v:.2e}"


def _pct(v) -> str:
    return "n/a" if v is None or not np.isfinite(v) else f"{v:.3g}%"


def format_summary(summary: pd.DataFrame) -> pd.DataFrame:
    """The summary as strings at fixed precision: median [min, max], 3 significant digits.

    MSE, RMSE and MAE in scientific notation, MAPE and SMAPE in percent; the
    paper's values beside ours.
    """
    out = pd.DataFrame(index=summary.index)
    for m in METRICS:
        f = _pct if m in ("mape", "smape") else _sci
        out[m] = [f"{f(a)} [{f(b)}, {f(c)}]" for a, b, c in
                  zip(summary[f"{m}_median"], summary[f"{m}_min"], summary[f"{m}_max"])]
    if "paper_mse" in summary:
        out["paper mse"] = [_sci(v) if np.isfinite(v) else "" for v in summary["paper_mse"]]
        out["paper smape"] = [_pct(v) if np.isfinite(v) else "" for v in summary["paper_smape"]]
    return out
