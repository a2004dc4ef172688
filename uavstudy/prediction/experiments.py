"""One training run and the grid of runs: chapter 2's comparison and chapter 3's ablation.

Paper, section 4.1 and Tables 5-7; SPEC section 2. One run trains the network
of one axis with one activation, from one seed: the seed fixes the division
(``dividerand``, 70 / 15 / 15), the initial weights and the noise on the
targets, as three independent streams, so every activation and every axis of
a seed sees the same training, validation and test UAVs (and, for one noise
level, the same noise). Beyond the paper: several seeds per cell, reported as
median and spread; a linear least-squares baseline on the same splits; and
training on noisy targets, measured against clean ones (the paper's claim
that AdaptoSwelliGauss "mitigates noisy data", chapter 3).

There is one trainer, :func:`train_axis`, and one grid, :func:`run_grid`. The
grid is a list of cells, each a call of the pure function
:func:`prediction_cell` on ``(params, seed)`` that returns one flat record;
an executor runs them (this process, a local process pool, or any
``concurrent.futures.Executor``, such as a Dask client's
``client.get_executor()``), and the records become a tidy table, one row per
(dataset, axis, activation, seed, split).
"""
from __future__ import annotations

import dataclasses
import functools
import numbers
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from .._checks import InputError, choice, positive_int, real, seed_list
from .._display import SummaryDisplay
from ..data.convert import Trajectories
from ..data.trajectory_set import TrajectorySet
from .activations import RESERVED_NAMES, Activation, ActivationLike, PAPER_ACTIVATIONS
from .activations import get_activation
from .levenberg_marquardt import (TrainingRecord, check_training_memory, train_lm,
                                  trainlm_parameters)
from .metrics import METRICS, regression_metrics
from .network import INPUT_MODES, Network, as_prediction_set, dividerand, fitnet
from .network import prediction_problem

__all__ = [
    "AXES",
    "BASELINE",
    "CLEAN_TEST",
    "NOISE_COLUMNS",
    "RESULT_COLUMNS",
    "SPLITS",
    "TrainedRun",
    "linear_baseline",
    "prediction_cell",
    "run_grid",
    "seed_streams",
    "tidy_rows",
    "train_axis",
]

AXES = ("x", "y", "z")
SPLITS = ("train", "val", "test")
#: The split of the test UAVs measured against clean targets (noise experiments).
CLEAN_TEST = "test_clean"
#: The least-squares baseline's label in the ``activation`` column.
BASELINE = RESERVED_NAMES[0]

#: Columns of the tidy result tables, in order (chapter 2's record).
RESULT_COLUMNS = ("dataset", "axis", "activation", "seed", "split", *METRICS, "n",
                  "mape_left_out", "smape_left_out", "epochs", "best_epoch", "stop_reason",
                  "seconds")
#: Columns of a grid with noise levels or a reference: those of chapter 2 plus the noise (m).
NOISE_COLUMNS = (*RESULT_COLUMNS, "noise")

_ROW_METRICS = (*METRICS, "n", "mape_left_out", "smape_left_out")
_UNITS = {"mse": "m2", "rmse": "m", "mae": "m", "mape": "pct", "smape": "pct"}
_RATIOS = (0.7, 0.15, 0.15)


def seed_streams(seed: int) -> tuple:
    """The three generators a seed gives: (division, initial weights, noise), independent.

    Every (axis, activation) of one seed sees the same division of the UAVs,
    and every activation the same noise.
    """
    seed = positive_int(seed, "seed", minimum=0)
    return tuple(np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3))


@dataclass(frozen=True, repr=False)
class TrainedRun(SummaryDisplay):
    """One trained network with its split, record and metrics.

    Attributes
    ----------
    axis : str
    activation : str
        The activation's label: the name it was given by, or the instance's ``name``.
    seed : int
    network : Network
        The weights of the best validation epoch.
    record : TrainingRecord
    split : (train, val, test) index arrays
    metrics : dict
        ``{'train': {...}, 'val': {...}, 'test': {...}}``, each from
        :func:`uavstudy.prediction.regression_metrics` (metres), and
        ``'test_clean'`` (the test UAVs against the clean targets) when the
        run had noise or a reference.
    noise : float
        Standard deviation of the noise added to the targets, metres.
    """

    axis: str
    activation: str
    seed: int
    network: Network
    record: TrainingRecord
    split: tuple
    metrics: dict
    noise: float = 0.0

    def rows(self, dataset: str = "") -> list:
        """Tidy rows, one per split (with a ``noise`` column)."""
        rec = self.record
        return [{"dataset": dataset, "axis": self.axis, "activation": self.activation,
                 "seed": self.seed, "split": name, **{k: m[k] for k in _ROW_METRICS},
                 "epochs": rec.epochs, "best_epoch": rec.best_epoch,
                 "stop_reason": rec.stop_reason, "seconds": rec.seconds, "noise": self.noise}
                for name, m in self.metrics.items()]

    def to_frame(self) -> Any:
        """The metrics of every split as a DataFrame: one row per split, metres."""
        import pandas as pd

        frame = pd.DataFrame([{k: m[k] for k in _ROW_METRICS} for m in self.metrics.values()],
                             index=pd.Index(list(self.metrics), name="split"))
        return frame

    def summary(self) -> dict:
        """The run as one flat JSON-able dict: units in the names, ``n_`` for counts."""
        out: dict = {"axis": self.axis, "activation": self.activation,
                     "activation_config": self.network.activation.config(), "seed": self.seed,
                     "noise_m": self.noise, "hidden": self.network.hidden,
                     "n_parameters": self.network.n_parameters,
                     "inputs": self.network.metadata.get("inputs", "axis")}
        for name, idx in zip(("train", "val", "test"), self.split):
            out[f"n_{name}_uavs"] = int(np.asarray(idx).size)
        for name, m in self.metrics.items():
            out.update({f"{name}_{k}_{_UNITS[k]}": m[k] for k in METRICS})
        test = self.metrics["test"]
        out.update({"n_test_terms": test["n"], "n_mape_left_out": test["mape_left_out"],
                    "n_smape_left_out": test["smape_left_out"], "n_epochs": self.record.epochs,
                    "best_epoch": self.record.best_epoch,
                    "stop_reason": self.record.stop_reason, "seconds": self.record.seconds})
        return out

    def _display_items(self) -> list:
        test = self.metrics["test"]
        items = [("axis", self.axis), ("activation", self.activation), ("seed", self.seed),
                 ("hidden", self.network.hidden), ("epochs", self.record.epochs),
                 ("stop", self.record.stop_reason), ("test MSE (m^2)", test["mse"]),
                 ("test SMAPE (%)", test["smape"])]
        if CLEAN_TEST in self.metrics:
            items += [("noise (m)", self.noise),
                      ("clean test MSE (m^2)", self.metrics[CLEAN_TEST]["mse"])]
        return items


def _label(activation: ActivationLike) -> str:
    return activation if isinstance(activation, str) else get_activation(activation).name


def _check_reference(trajectories: TrajectorySet,
                     reference: Optional[Trajectories]) -> Optional[TrajectorySet]:
    if reference is None:
        return None
    ref = as_prediction_set(reference, "reference")
    if (ref.n_uavs != trajectories.n_uavs or ref.n_samples != trajectories.n_samples
            or not np.array_equal(ref.waypoints, trajectories.waypoints)):
        raise InputError("the reference set must have the same UAVs, waypoints and samples as "
                         "the training set")
    return ref


def _problem(trajectories: Trajectories, axis: str, inputs: str, seed: int, noise: float,
             reference: Optional[Trajectories], ratios: Sequence[float]) -> tuple:
    """Inputs, (noisy) targets, clean reference targets or None, split, init generator."""
    ts = as_prediction_set(trajectories)
    axis = choice(axis, "axis", AXES)
    inputs = choice(inputs, "inputs", INPUT_MODES)
    noise = real(noise, "noise", minimum=0.0)
    ref_set = _check_reference(ts, reference)
    x, clean = prediction_problem(ts, axis, inputs)
    split_rng, init_rng, noise_rng = seed_streams(seed)
    split = dividerand(x.shape[0], ratios, split_rng)
    t = clean + noise * noise_rng.standard_normal(clean.shape) if noise > 0 else clean
    ref = None
    if noise > 0 or ref_set is not None:
        ref = clean if ref_set is None else prediction_problem(ref_set, axis, inputs)[1]
    return axis, inputs, noise, x, t, ref, split, init_rng


def _split_predictions(predict: Any, x: np.ndarray, split: tuple, elementwise: bool) -> list:
    # A UAV's prediction by an elementwise network does not depend on the UAVs predicted with
    # it, so each split is predicted alone; the authors' whole-matrix variants see every UAV
    # at once, in sample order, as MATLAB's net(inputs) does.
    if elementwise:
        return [predict(x[idx]) for idx in split]
    p = predict(x)
    return [p[idx] for idx in split]


def _metrics(t: np.ndarray, ref: Optional[np.ndarray], predictions: list, split: tuple) -> dict:
    out = {name: regression_metrics(t[idx], p) for name, idx, p in zip(SPLITS, split, predictions)}
    if ref is not None:
        out[CLEAN_TEST] = regression_metrics(ref[split[2]], predictions[2])
    return out


def train_axis(trajectories: Trajectories, axis: str, activation: ActivationLike = "tanh", *,
               seed: int = 0, noise: float = 0.0, reference: Optional[Trajectories] = None,
               hidden: int = 15,
               epochs: int = 1000, inputs: str = "axis", ratios: Sequence[float] = _RATIOS,
               fit_scaling: str = "train", error_units: str = "original",
               **trainlm: Any) -> TrainedRun:
    """Train one axis's network as the paper does and measure it (section 4.1).

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet or path
        A set or a trajectory file; not a bare positions array (prediction
        needs the waypoints).
    axis : {'x', 'y', 'z'}
    activation : str or Activation
        A registered name (:func:`uavstudy.prediction.activation_names`) or an
        instance of an :class:`~uavstudy.prediction.Activation` subclass.
    seed : int
        Fixes the division, the initial weights and the noise, independently.
    noise : float
        Standard deviation (m, >= 0) of Gaussian noise added to the targets
        the network is trained and validated on; the test error is then also
        measured against the clean targets (``metrics['test_clean']``).
    reference : uavstudy.data.TrajectorySet or path, optional
        Clean positions of the same UAVs (e.g.
        :func:`uavstudy.prediction.ablation_experiments.noise_free_flight`),
        the targets of ``'test_clean'`` instead of the un-noised positions.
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
    >>> noisy = train_axis(generate_swarm(40, seed=0), "x", hidden=3, epochs=5, noise=0.1)
    >>> sorted(noisy.metrics)
    ['test', 'test_clean', 'train', 'val']
    """
    label = _label(activation)
    act = get_activation(activation)
    axis, inputs, noise, x, t, ref, split, init_rng = _problem(
        trajectories, axis, inputs, seed, noise, reference, ratios)
    net = fitnet(x, t, hidden=hidden, activation=act, train_index=split[0], rng=init_rng,
                 fit_scaling=fit_scaling)
    best, record = train_lm(net, x, t, split, epochs=epochs, error_units=error_units, **trainlm)
    best = dataclasses.replace(best, metadata={**best.metadata, "axis": axis, "inputs": inputs,
                                               "seed": int(seed), "noise": noise})
    predictions = _split_predictions(best.predict, x, split, act.elementwise)
    return TrainedRun(axis, label, int(seed), best, record, split,
                      _metrics(t, ref, predictions, split), noise)


def linear_baseline(trajectories: Trajectories, axis: str, *, seed: int = 0, noise: float = 0.0,
                    reference: Optional[Trajectories] = None, inputs: str = "axis",
                    ratios: Sequence[float] = _RATIOS, dataset: str = "") -> list:
    """An affine least-squares map from the inputs to the 201 positions, on the same split.

    Fitted on the (noisy, with ``noise``) training targets with
    ``numpy.linalg.lstsq`` (minimum-norm where the inputs are dependent, as
    the intermediate x, y are the mean of start and destination). On
    ``minjerk`` data every position is an exact linear function of the
    waypoints, so without noise this fits to rounding error.

    Returns
    -------
    list of dict
        Tidy rows (activation ``'linear'``), one per split (and ``'test_clean'``
        with noise or a reference).
    """
    axis, inputs, noise, x, t, ref, split, _ = _problem(trajectories, axis, inputs, seed, noise,
                                                        reference, ratios)
    start = time.perf_counter()
    design = np.column_stack([x, np.ones(x.shape[0])])
    coef, *_ = np.linalg.lstsq(design[split[0]], t[split[0]], rcond=None)
    seconds = time.perf_counter() - start
    predictions = [design[idx] @ coef for idx in split]
    metrics = _metrics(t, ref, predictions, split)
    return [{"dataset": dataset, "axis": axis, "activation": BASELINE, "seed": int(seed),
             "split": name, **{k: m[k] for k in _ROW_METRICS}, "epochs": 0, "best_epoch": 0,
             "stop_reason": "least squares", "seconds": seconds, "noise": noise}
            for name, m in metrics.items()]


# --- the grid ----------------------------------------------------------------------------------
@functools.lru_cache(maxsize=4)
def _load_cached(path: str, mtime_ns: int, size: int) -> TrajectorySet:
    return as_prediction_set(path)


def _data(value: Any, name: str) -> Any:
    if value is None or not isinstance(value, (str, Path)):
        return value
    p = Path(value).resolve()
    try:
        st = p.stat()
    except OSError:
        return as_prediction_set(value, name)  # the one-line "does not exist"
    return _load_cached(str(p), st.st_mtime_ns, st.st_size)


def prediction_cell(params: Mapping[str, Any], seed: int) -> dict:
    """One cell of a grid: a pure function of ``(params, seed)`` returning one flat record.

    Parameters
    ----------
    params : dict
        ``data`` (a TrajectorySet or a path), ``axis``, ``activation`` (a
        name, an instance, or ``'linear'`` for the least-squares baseline);
        optional: ``label`` (the ``activation`` column; default its name),
        ``noise``, ``reference``, ``clean_test`` (record ``test_clean``),
        ``dataset``, and every keyword of :func:`train_axis`.
    seed : int

    Returns
    -------
    dict
        ``dataset``, ``axis``, ``activation``, ``seed``, ``noise``, ``epochs``,
        ``best_epoch``, ``stop_reason``, ``seconds``, and ``<split>_<metric>``
        for every split and metric (:func:`tidy_rows` turns it into rows).

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> rec = prediction_cell({"data": generate_swarm(30, seed=1), "axis": "z",
    ...                        "activation": "tanh", "hidden": 2, "epochs": 3}, 0)
    >>> rec["activation"], rec["epochs"] <= 3, "test_mse" in rec
    ('tanh', True, True)
    """
    p = dict(params)
    data, reference = _data(p.pop("data", None), "data"), _data(p.pop("reference", None),
                                                                 "reference")
    if data is None:
        raise InputError("params must give the trajectories as 'data'")
    axis, activation = p.pop("axis"), p.pop("activation")
    label = p.pop("label", None)
    dataset, clean = p.pop("dataset", ""), bool(p.pop("clean_test", False))
    noise = p.pop("noise", 0.0)
    common = {"seed": seed, "noise": noise, "reference": reference}
    if isinstance(activation, str) and activation == BASELINE:
        rows = linear_baseline(data, axis, inputs=p.get("inputs", "axis"),
                               ratios=p.get("ratios", _RATIOS), **common)
        metrics = {r["split"]: r for r in rows}
        out = {"epochs": 0, "best_epoch": 0, "stop_reason": "least squares",
               "seconds": rows[0]["seconds"]}
        label = BASELINE
    else:
        run = train_axis(data, axis, activation, **common, **p)
        metrics, rec = run.metrics, run.record
        out = {"epochs": rec.epochs, "best_epoch": rec.best_epoch,
               "stop_reason": rec.stop_reason, "seconds": rec.seconds}
        label = run.activation if label is None else label
    splits = (*SPLITS, CLEAN_TEST) if clean else SPLITS
    record = {"dataset": dataset, "axis": axis, "activation": label, "seed": int(seed),
              "noise": float(noise), **out}
    for name in splits:
        m = metrics.get(name, metrics["test"])  # clean targets: test_clean is the test
        record.update({f"{name}_{k}": m[k] for k in _ROW_METRICS})
    return record


def tidy_rows(record: Mapping[str, Any]) -> list:
    """The rows of one :func:`prediction_cell` record: one per split, the metric names plain."""
    splits = [s for s in (*SPLITS, CLEAN_TEST) if f"{s}_mse" in record]
    head = {k: record[k] for k in ("dataset", "axis", "activation", "seed")}
    tail = {k: record[k] for k in ("epochs", "best_epoch", "stop_reason", "seconds", "noise")}
    return [{**head, "split": s, **{k: record[f"{s}_{k}"] for k in _ROW_METRICS}, **tail}
            for s in splits]


def _labelled(activations: Union[Iterable[Any], Mapping[str, Any]]) -> dict:
    if isinstance(activations, (str, Activation)):
        activations = [activations]
    items = (list(activations.items()) if isinstance(activations, Mapping)
             else [(_label(a), a) for a in activations])
    out: dict = {}
    for label, act in items:
        if not isinstance(label, str) or not label or label == BASELINE:
            raise InputError(f"activation labels must be non-empty strings other than "
                             f"{BASELINE!r}, got {label!r}")
        if label in out:
            raise InputError(f"activation {label!r} appears twice; give each a distinct label "
                             "(a dict label -> activation)")
        out[label] = get_activation(act)
    if not out:
        raise InputError("activations must hold at least one activation")
    return out


def _levels(noise: Any) -> list:
    values = [noise] if isinstance(noise, numbers.Real) else list(noise)
    levels = [real(v, "each noise level", minimum=0.0) for v in values]
    if not levels:
        raise InputError("noise must hold at least one level (m), e.g. [0.0, 0.1]")
    if len(set(levels)) != len(levels):
        raise InputError(f"noise must not repeat a level, got {values!r}")
    return levels


def _process_pool(workers: int, activations: Iterable[Activation]) -> Any:
    import concurrent.futures as cf
    import multiprocessing as mp

    # Spawned workers import what they run; a class defined in __main__ (a notebook cell or a
    # script) is importable only in a forked copy of this process.
    in_main = [a for a in activations if type(a).__module__ == "__main__"]
    method = "spawn"
    if in_main:
        if "fork" not in mp.get_all_start_methods():
            raise InputError(f"activation {in_main[0].name!r} is defined in __main__, which worker "
                             "processes cannot import here; define it in a module, or use "
                             "workers=1")
        method = "fork"
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context(method))


def run_grid(trajectories: Trajectories, *, axes: Iterable[str] = AXES,
             activations: Union[Iterable[Any], Mapping[str, Any]] = PAPER_ACTIVATIONS,
             seeds: Any = range(5), noise: Any = None,
             reference: Optional[Trajectories] = None, hidden: int = 15,
             epochs: int = 1000, inputs: str = "axis", ratios: Sequence[float] = _RATIOS,
             baseline: bool = True, dataset: str = "", workers: int = 1, executor: Any = None,
             progress: bool = False, **options: Any) -> Any:
    """Train every (axis, noise level, activation, seed) and tabulate every split's metrics.

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet or path
    axes : iterable of {'x', 'y', 'z'}
    activations : iterable of names / Activations, or dict label -> name / Activation
        Default: the paper's eight. A dict gives each its label in the
        ``activation`` column (e.g. one label per hyperparameter value);
        otherwise the label is the name given, or the instance's ``name``.
    seeds : range, list of int or text such as ``"0:5"``
    noise : float or list of float, optional
        Noise levels (standard deviations, m) added to the training targets.
        With noise or a ``reference``, the table also has a ``noise`` column
        and the split ``'test_clean'`` (the test UAVs against clean targets).
    reference : uavstudy.data.TrajectorySet or path, optional
        Clean targets for ``'test_clean'`` (default: the un-noised positions).
    hidden, epochs, inputs, ratios, **options
        As for :func:`train_axis` (``options``: ``fit_scaling``,
        ``error_units`` and ``trainlm`` parameters).
    baseline : bool
        Add the linear least-squares baseline (``'linear'``), fitted on the
        same (noisy) training targets.
    dataset : str
        Label put in the ``dataset`` column.
    workers : int
        Processes to train in (1: in this process). Results do not depend on it.
    executor : concurrent.futures.Executor, optional
        Runs the cells instead (e.g. a Dask client's ``get_executor()``);
        ``workers`` must then be 1.
    progress : bool
        Show a tqdm progress bar on standard error.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`RESULT_COLUMNS` (:data:`NOISE_COLUMNS` with noise or a
        reference), one row per (axis, noise, activation, seed, split), in
        the order of the arguments, the baseline last.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> df = run_grid(generate_swarm(40, seed=0), axes=["z"], activations=["swish"], seeds=[0],
    ...               hidden=3, epochs=3)
    >>> sorted(df["activation"].unique()), sorted(df["split"].unique())
    (['linear', 'swish'], ['test', 'train', 'val'])
    """
    import pandas as pd

    ts = as_prediction_set(trajectories)
    ref = _check_reference(ts, reference)
    labelled = _labelled(activations)
    axes = [choice(a, "axis", AXES) for a in axes]
    if not axes or len(set(axes)) != len(axes):
        raise InputError(f"axes must hold at least one of x, y, z, each once, got {axes!r}")
    seeds = seed_list(seeds, "seeds")
    noisy = noise is not None or ref is not None
    levels = _levels(0.0 if noise is None else noise)
    hidden = positive_int(hidden, "hidden")
    epochs = positive_int(epochs, "epochs")
    inputs = choice(inputs, "inputs", INPUT_MODES)
    workers = positive_int(workers, "workers")
    if executor is not None and workers != 1:
        raise InputError("give workers or an executor, not both")
    extra = {k: v for k, v in options.items() if k not in ("fit_scaling", "error_units")}
    trainlm_parameters(epochs=epochs, **extra)  # refuse an unknown or bad option now
    choice(options.get("fit_scaling", "train"), "fit_scaling", ("train", "all"))
    choice(options.get("error_units", "original"), "error_units", ("original", "normalised"))
    train, *_ = dividerand(ts.n_uavs, ratios, 0)  # refuse a bad split before any work starts
    check_training_memory(hidden, 3 if inputs == "axis" else 9, ts.n_samples, train.size,
                          ts.n_uavs, max(a.pieces for a in labelled.values()),
                          workers=workers if executor is None else 1)

    base = {"data": ts, "reference": ref, "noise": 0.0, "clean_test": noisy, "dataset": dataset,
            "hidden": hidden, "epochs": epochs, "inputs": inputs, "ratios": tuple(ratios),
            **options}
    cells = [({**base, "axis": a, "noise": v, "activation": act, "label": label}, s)
             for a in axes for v in levels for label, act in labelled.items() for s in seeds]
    if baseline:
        cells += [({**base, "axis": a, "noise": v, "activation": BASELINE}, s)
                  for a in axes for v in levels for s in seeds]
    records = _run_cells(cells, workers, executor, progress, labelled.values())
    rows = [row for rec in records for row in tidy_rows(rec)]
    df = pd.DataFrame(rows, columns=list(NOISE_COLUMNS if noisy else RESULT_COLUMNS))
    order = {"axis": axes, "noise": levels, "activation": [*labelled, BASELINE], "seed": seeds,
             "split": [*SPLITS, CLEAN_TEST]}

    def position(column: Any) -> Any:  # the order of the arguments, not alphabetical
        return column.map({v: i for i, v in enumerate(order[column.name])})

    by = [c for c in ("axis", "noise", "activation", "seed", "split") if c in df.columns]
    return df.sort_values(by, key=position, kind="stable").reset_index(drop=True)


def _run_cells(cells: list, workers: int, executor: Any, progress: bool,
               activations: Iterable[Activation]) -> list:
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(cells), desc="training", unit="net")
    params, seeds = [c[0] for c in cells], [c[1] for c in cells]
    records = []
    own = None
    try:
        if executor is None and workers > 1 and len(cells) > 1:
            executor = own = _process_pool(workers, activations)
        results = (map(prediction_cell, params, seeds) if executor is None
                   else executor.map(prediction_cell, params, seeds))
        for rec in results:
            records.append(rec)
            if bar is not None:
                bar.update()
    finally:
        if own is not None:
            own.shutdown(cancel_futures=True)
        if bar is not None:
            bar.close()
    return records
