"""One training run and the grid of runs: chapter 2's comparison and chapter 3's ablation.

Paper, section 4.1 and Tables 5-7; :ref:`methods-prediction`. One run trains the network
of one axis with one activation, from one seed: the seed fixes the division
(``dividerand``, 70 / 15 / 15), the initial weights and the noise on the
targets, as three independent streams, so every activation and every axis of
a seed sees the same training, validation and test UAVs (and, for one noise
level, the same noise). Beyond the paper: several seeds per cell, reported as
median and spread; a linear least-squares baseline on the same splits; and
training on noisy targets, measured against clean ones (the paper's claim
that AdaptoSwelliGauss "mitigates noisy data", chapter 3).

There is one trainer, :func:`train_axis`, and one cell, :func:`prediction_cell`:
a pure function of ``(params, seed)`` that returns one flat record. It is the
``"train"`` task of the grid runner :func:`uavstudy.sweep.run_grid`, so a cell
gives the same record whether a chapter, ``uavstudy sweep train`` or a Dask
cluster runs it. :func:`run_grid` (and :func:`run_grids`, several grids in one
sweep, each cell computed once) lays out the cells of a comparison, runs them
through that runner (this process, a local process pool, a Dask scheduler;
with a ``store`` folder a rerun reuses the finished cells) and returns a tidy
table, one row per (dataset, axis, activation, seed, split).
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
    "CELL_METRICS",
    "CLEAN_TEST",
    "NOISE_COLUMNS",
    "RESULT_COLUMNS",
    "SPLITS",
    "InMemoryTrajectories",
    "TrainedRun",
    "cell_keys",
    "cell_record",
    "linear_baseline",
    "prediction_cell",
    "run_grid",
    "run_grids",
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

#: What a cell records of each split: the five metrics, the literal SMAPE and the term counts.
CELL_METRICS = (*METRICS, "smape_with_near_zero", "n", "mape_left_out", "smape_left_out")
#: Columns of the tidy result tables, in order (chapter 2's record).
RESULT_COLUMNS = ("dataset", "axis", "activation", "seed", "split", *CELL_METRICS, "epochs",
                  "best_epoch", "stop_reason", "seconds")
#: Columns of a grid with noise levels or a reference: those of chapter 2 plus the noise (m).
NOISE_COLUMNS = (*RESULT_COLUMNS, "noise")

_ROW_METRICS = CELL_METRICS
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
        out["test_smape_with_near_zero_pct"] = test["smape_with_near_zero"]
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
               init: str = "initnw", **trainlm: Any) -> TrainedRun:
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
    fit_scaling, init, error_units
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
                 fit_scaling=fit_scaling, init=init)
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


# --- the cell -----------------------------------------------------------------------------------
class InMemoryTrajectories:
    """A trajectory set given as an object, described in a grid by the SHA-256 of its content.

    A grid's cell key hashes its parameters (:func:`uavstudy.sweep.describe`);
    a set held in memory (a generated swarm, chapter 3's noise-free flight) is
    described by its ``config()``: the digest of its positions, waypoints and
    times, so that two equal sets make one cell and a changed set another.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> a = InMemoryTrajectories(generate_swarm(5, seed=0))
    >>> a.config() == InMemoryTrajectories(generate_swarm(5, seed=0)).config()
    True
    """

    def __init__(self, trajectories: Trajectories) -> None:
        import hashlib

        self.trajectories = as_prediction_set(trajectories)
        digest = hashlib.sha256()
        for arr in (self.trajectories.positions, self.trajectories.waypoints,
                    self.trajectories.times, self.trajectories.time_points):
            a = np.ascontiguousarray(arr, dtype=float)
            digest.update(str(a.shape).encode())
            digest.update(a.tobytes())
        self.sha256 = digest.hexdigest()
        self.name = f"sha256:{self.sha256[:16]}"

    def config(self) -> dict:
        """What identifies the set: its content digest and its size."""
        ts = self.trajectories
        return {"name": self.name, "sha256": self.sha256, "n_uavs": int(ts.n_uavs),
                "n_samples": int(ts.n_samples)}

    def __repr__(self) -> str:
        return f"InMemoryTrajectories({self.name}, n_uavs={self.trajectories.n_uavs})"


@functools.lru_cache(maxsize=4)
def _load_cached(path: str, mtime_ns: int, size: int) -> TrajectorySet:
    return as_prediction_set(path)


@functools.lru_cache(maxsize=2)
def _generated(n_uavs: int, seed: int, generator: str) -> TrajectorySet:
    from ..data.swarm import generate_swarm

    return generate_swarm(n_uavs, seed=seed, generator=generator)


def _data(value: Any, name: str, sha256: Optional[str] = None) -> Any:
    """The trajectories a cell parameter names: a path (loaded once per process), a set."""
    if value is None:
        return None
    if isinstance(value, InMemoryTrajectories):
        return value.trajectories
    if not isinstance(value, (str, Path)):
        return value
    p = Path(value).resolve()
    try:
        st = p.stat()
    except OSError:
        return as_prediction_set(value, name)  # the one-line "does not exist"
    if sha256 is not None:
        from .._io import sha256 as file_sha256

        digest = file_sha256(p)
        if digest != sha256:
            raise ValueError(f"the data file {str(value)!r} here is not the one the grid was "
                             f"checked with (sha256 {digest}, expected {sha256})")
    return _load_cached(str(p), st.st_mtime_ns, st.st_size)


#: The parameters of a cell that say which data it trains on (the ``"train"`` task's keys).
DATA_KEYS = ("data", "data_sha256", "n_uavs", "data_seed", "generator")
_DATA_DEFAULTS = {"data": None, "data_sha256": None, "n_uavs": 500, "data_seed": 0,
                  "generator": "minjerk"}


def cell_keys() -> dict:
    """The parameters of :func:`prediction_cell` and their defaults (the ``"train"`` task's keys).

    ``axis`` (required) and ``activation`` (default ``'tanh'``; ``'linear'``:
    the least-squares baseline), every keyword of :func:`train_axis` but ``seed``, every ``trainlm``
    parameter, and the data: ``data`` (a path, or an
    :class:`InMemoryTrajectories`) with its ``data_sha256``, or a generated
    swarm (``n_uavs``, ``data_seed``, ``generator``; default the study's
    500-UAV ``minjerk`` set).
    """
    import inspect

    from ..sweep.tasks import REQUIRED
    from .levenberg_marquardt import train_lm

    keys: dict = {}
    for i, prm in enumerate(inspect.signature(train_axis).parameters.values()):
        if i == 0 or prm.name == "seed" or prm.kind is prm.VAR_KEYWORD:
            continue
        keys[prm.name] = REQUIRED if prm.default is prm.empty else prm.default
    for prm in inspect.signature(train_lm).parameters.values():
        if prm.kind is prm.KEYWORD_ONLY and prm.name not in keys:
            keys[prm.name] = prm.default
    keys["ratios"] = list(keys["ratios"])
    return {**keys, **_DATA_DEFAULTS}


def cell_record(metrics: Mapping[str, Mapping[str, Any]], n_epochs: int, best_epoch: int,
                stop_reason: str) -> dict:
    """The flat record of one cell: ``<split>_<metric>`` of every split, then the training's end.

    Splits ``train``, ``val``, ``test`` and ``test_clean`` (the test UAVs
    against clean targets; the test itself when the targets had no noise),
    each with :data:`CELL_METRICS`; then ``n_epochs`` (epochs run),
    ``best_epoch`` and ``stop_reason``.
    """
    record: dict = {}
    for split in (*SPLITS, CLEAN_TEST):
        m = metrics.get(split, metrics["test"])
        record.update({f"{split}_{k}": m[k] for k in CELL_METRICS})
    record.update(n_epochs=int(n_epochs), best_epoch=int(best_epoch), stop_reason=str(stop_reason))
    return record


def prediction_cell(params: Mapping[str, Any], seed: int) -> dict:
    """One cell of a grid: a pure function of ``(params, seed)`` returning one flat record.

    The ``"train"`` task of :func:`uavstudy.sweep.run_grid` is this function,
    and :func:`run_grid` runs its cells through that runner, so a cell's record
    is the same whichever path runs it.

    Parameters
    ----------
    params : dict
        ``axis``, ``activation`` (a name, an instance, or ``'linear'`` for the
        least-squares baseline), the data (``data``: a TrajectorySet, an
        :class:`InMemoryTrajectories` or a path, optionally with its
        ``data_sha256``; or ``n_uavs``, ``data_seed`` and ``generator``), and
        any keyword of :func:`train_axis` (``noise``, ``reference``,
        ``hidden``, ``epochs``, ``inputs``, ``ratios``, ``fit_scaling``,
        ``init``, ``error_units`` and the ``trainlm`` parameters).
    seed : int
        The training seed: division, initial weights and noise.

    Returns
    -------
    dict
        :func:`cell_record`: ``<split>_<metric>`` for every split and metric,
        ``n_epochs``, ``best_epoch`` and ``stop_reason``.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> rec = prediction_cell({"data": generate_swarm(30, seed=1), "axis": "z",
    ...                        "activation": "tanh", "hidden": 2, "epochs": 3}, 0)
    >>> rec["n_epochs"] <= 3, "test_mse" in rec, rec["test_clean_mse"] == rec["test_mse"]
    (True, True, True)
    """
    p = dict(params)
    keys = {k: p.pop(k, _DATA_DEFAULTS[k]) for k in DATA_KEYS}
    data = _data(keys["data"], "data", keys["data_sha256"])
    if data is None:
        data = _generated(positive_int(keys["n_uavs"], "n_uavs"),
                          positive_int(keys["data_seed"], "data_seed", minimum=0),
                          keys["generator"])
    reference = _data(p.pop("reference", None), "reference")
    axis, activation = p.pop("axis"), p.pop("activation")
    noise = p.pop("noise", 0.0)
    if isinstance(activation, str) and activation == BASELINE:
        lm_only = set(trainlm_parameters()) | {"hidden", "epochs", "fit_scaling", "init",
                                               "error_units"}
        unknown = sorted(set(p) - lm_only - {"inputs", "ratios"})
        if unknown:
            raise InputError(f"unknown parameter(s) {', '.join(unknown)} for the linear baseline")
        rows = linear_baseline(data, axis, seed=seed, noise=noise, reference=reference,
                               inputs=p.get("inputs", "axis"), ratios=p.get("ratios", _RATIOS))
        return cell_record({r["split"]: r for r in rows}, 0, 0, "least squares")
    run = train_axis(data, axis, activation, seed=seed, noise=noise, reference=reference, **p)
    return cell_record(run.metrics, run.record.epochs, run.record.best_epoch,
                       run.record.stop_reason)


def tidy_rows(record: Mapping[str, Any], splits: Sequence[str] = SPLITS,
              **columns: Any) -> list:
    """The rows of one :func:`prediction_cell` record: one per split, the metric names plain.

    ``columns`` (``dataset``, ``axis``, ``activation``, ``seed``, ``noise``,
    ``seconds``, ...) are put in every row; ``epochs`` is the record's
    ``n_epochs``.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> rec = prediction_cell({"data": generate_swarm(30, seed=1), "axis": "z",
    ...                        "activation": "linear"}, 0)
    >>> [r["split"] for r in tidy_rows(rec, axis="z", activation="linear", seed=0)]
    ['train', 'val', 'test']
    """
    head = {k: columns.pop(k) for k in ("dataset", "axis", "activation", "seed")
            if k in columns}
    tail = {"epochs": record["n_epochs"], "best_epoch": record["best_epoch"],
            "stop_reason": record["stop_reason"], **columns}
    return [{**head, "split": s, **{k: record[f"{s}_{k}"] for k in CELL_METRICS}, **tail}
            for s in splits]


# --- the grid ---------------------------------------------------------------------------------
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


def _grid_data(value: Any, name: str) -> tuple:
    """(the set, what a cell is given): a path stays a path, an object is described by content."""
    if value is None:
        return None, None
    ts = as_prediction_set(value, name)
    if isinstance(value, (str, Path)):
        return ts, str(value)
    return ts, value if isinstance(value, InMemoryTrajectories) else InMemoryTrajectories(ts)


@dataclass
class _Plan:
    """The cells of one grid, the columns each cell's rows get, and how to order the table."""

    cells: list        # [(params, seed)]
    columns: list      # [dict of label columns], one per cell
    splits: tuple
    table_columns: tuple
    order: dict


def _plan(trajectories: Trajectories, *, axes: Iterable[str] = AXES,
          activations: Union[Iterable[Any], Mapping[str, Any]] = PAPER_ACTIVATIONS,
          seeds: Any = range(5), noise: Any = None,
          reference: Optional[Trajectories] = None, hidden: int = 15,
          epochs: int = 1000, inputs: str = "axis", ratios: Sequence[float] = _RATIOS,
          baseline: bool = True, dataset: str = "", workers: int = 1,
          **options: Any) -> _Plan:
    ts, data = _grid_data(trajectories, "trajectories")
    ref_set = _check_reference(ts, reference)
    ref = None if ref_set is None else _grid_data(reference, "reference")[1]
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
    extra = {k: v for k, v in options.items()
             if k not in ("fit_scaling", "error_units", "init")}
    trainlm_parameters(epochs=epochs, **extra)  # refuse an unknown or bad option now
    choice(options.get("fit_scaling", "train"), "fit_scaling", ("train", "all"))
    choice(options.get("error_units", "original"), "error_units", ("original", "normalised"))
    from .network import INITS

    choice(options.get("init", "initnw"), "init", INITS)
    train, *_ = dividerand(ts.n_uavs, ratios, 0)  # refuse a bad split before any work starts
    check_training_memory(hidden, 3 if inputs == "axis" else 9, ts.n_samples, train.size,
                          ts.n_uavs, max(a.pieces for a in labelled.values()),
                          workers=workers)
    base = {"data": data, "reference": ref, "hidden": hidden, "epochs": epochs,
            "inputs": inputs, "ratios": [float(r) for r in ratios], **options}
    cells, columns = [], []
    for a in axes:
        for v in levels:
            for label, act in labelled.items():
                for s in seeds:
                    cells.append(({**base, "axis": a, "noise": v, "activation": act}, s))
                    columns.append({"dataset": dataset, "axis": a, "activation": label,
                                    "seed": s, "noise": v})
    if baseline:
        for a in axes:
            for v in levels:
                for s in seeds:
                    cells.append(({**base, "axis": a, "noise": v, "activation": BASELINE}, s))
                    columns.append({"dataset": dataset, "axis": a, "activation": BASELINE,
                                    "seed": s, "noise": v})
    order = {"axis": axes, "noise": levels, "activation": [*labelled, BASELINE], "seed": seeds,
             "split": [*SPLITS, CLEAN_TEST]}
    return _Plan(cells, columns, (*SPLITS, CLEAN_TEST) if noisy else SPLITS,
                 NOISE_COLUMNS if noisy else RESULT_COLUMNS, order)


def _table(plan: _Plan, outcomes: list) -> Any:
    import pandas as pd

    rows = []
    for cols, (record, wall) in zip(plan.columns, outcomes):
        rows += tidy_rows(record, plan.splits, **cols, seconds=wall)
    df = pd.DataFrame(rows)
    df = df[[c for c in plan.table_columns if c in df.columns]
            + [c for c in df.columns if c not in plan.table_columns]]
    if "noise" not in plan.table_columns:
        df = df.drop(columns="noise")

    def position(column: Any) -> Any:  # the order of the arguments, not alphabetical
        return column.map({v: i for i, v in enumerate(plan.order[column.name])})

    by = [c for c in ("axis", "noise", "activation", "seed", "split") if c in df.columns]
    return df.sort_values(by, key=position, kind="stable").reset_index(drop=True)


def _canonical(params: dict, keys: dict) -> tuple:
    """The cell's parameters with every key filled in, and their JSON text (to find repeats)."""
    import json

    from ..sweep.grid import describe

    filled = {k: params.get(k, d) for k, d in keys.items()}
    for k in params:
        if k not in keys:
            raise InputError(f"unknown option {k!r}; valid: {', '.join(keys)}")
    text = json.dumps({k: describe(v, k) for k, v in filled.items() if k in params
                       or not _is_required(v)}, sort_keys=True)
    return filled, text


def _is_required(value: Any) -> bool:
    from ..sweep.tasks import REQUIRED

    return value is REQUIRED


def _execute(cells: list, *, workers: int, executor: Any, scheduler: Optional[str],
             store: Any, progress: Any) -> list:
    """Run the cells (each distinct one once) through the grid runner; (record, seconds) each."""
    from ..sweep import run_grid as sweep

    keys = cell_keys()
    unique: dict = {}      # JSON text -> (params, {seed: None})
    where = []
    for params, seed in cells:
        filled, text = _canonical(params, keys)
        unique.setdefault(text, (filled, {}))[1].setdefault(int(seed), None)
        where.append((text, int(seed)))
    # One sweep per distinct list of seeds (usually one): the grid runner runs grid x seeds.
    groups: dict = {}
    for text, (_, seeds) in unique.items():
        groups.setdefault(tuple(seeds), []).append(text)
    results: dict = {}
    for seeds, texts in groups.items():
        grid = [unique[t][0] for t in texts]
        kw: dict = {"store": store, "progress": progress}
        if executor is not None:
            kw["executor"] = executor
        elif scheduler is not None:
            kw.update(scheduler=scheduler, workers=None if scheduler != "local" else workers)
        else:
            kw["workers"] = workers
        out = sweep("train", grid, list(seeds), **kw)
        bad = out.failures()
        if len(bad):
            first = bad.iloc[0]
            raise RuntimeError(f"{len(bad)} of {out.cells} cells failed; the first (axis "
                               f"{first['axis']}, activation {first['activation']}, seed "
                               f"{first['seed']}): {first['error']}")
        table = out.table
        fields = [c for c in table.columns if c.startswith(tuple(f"{s}_" for s in
                                                                 (*SPLITS, CLEAN_TEST)))]
        fields += ["n_epochs", "best_epoch", "stop_reason"]
        records = table[fields].to_dict("records")
        walls = table["wall_time_s"].tolist()
        for i, text in enumerate(texts):
            for j, s in enumerate(seeds):
                k = i * len(seeds) + j
                results[(text, s)] = (records[k], float(walls[k]))
    return [results[w] for w in where]


def _runner_options(workers: int, executor: Any, scheduler: Optional[str]) -> int:
    workers = positive_int(workers, "workers")
    if executor is not None and (workers != 1 or scheduler is not None):
        raise InputError("give workers, an executor or a scheduler, not two of them: an "
                         "executor has its own workers")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise InputError(f"scheduler must be 'local' or a Dask scheduler address such as "
                         f"'tcp://host:8786', got {scheduler!r}")
    return workers


def run_grid(trajectories: Trajectories, *, axes: Iterable[str] = AXES,
             activations: Union[Iterable[Any], Mapping[str, Any]] = PAPER_ACTIVATIONS,
             seeds: Any = range(5), noise: Any = None,
             reference: Optional[Trajectories] = None, hidden: int = 15,
             epochs: int = 1000, inputs: str = "axis", ratios: Sequence[float] = _RATIOS,
             baseline: bool = True, dataset: str = "", workers: int = 1, executor: Any = None,
             scheduler: Optional[str] = None, store: Any = None, progress: Any = False,
             **options: Any) -> Any:
    """Train every (axis, noise level, activation, seed) and tabulate every split's metrics.

    The cells (:func:`prediction_cell`) run through the grid runner
    :func:`uavstudy.sweep.run_grid` (task ``"train"``).

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet or path
        A path is what the cells are given (each process reads it once); a set
        is described by its content (:class:`InMemoryTrajectories`).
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
        As for :func:`train_axis` (``options``: ``fit_scaling``, ``init``,
        ``error_units`` and ``trainlm`` parameters).
    baseline : bool
        Add the linear least-squares baseline (``'linear'``), fitted on the
        same (noisy) training targets.
    dataset : str
        Label put in the ``dataset`` column.
    workers : int
        Processes of the local pool (1: in this process). Results do not depend on it.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Runs the cells instead; ``workers`` must then be 1.
    scheduler : str, optional
        ``'local'`` (a Dask ``LocalCluster`` of ``workers`` processes) or the
        address of a running Dask scheduler (``'tcp://host:8786'``).
    store : path, optional
        A folder that keeps every finished cell (:func:`uavstudy.sweep.run_grid`):
        a rerun computes only the missing ones. None keeps nothing.
    progress : bool
        Show a progress bar of cells on standard error.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`~uavstudy.prediction.RESULT_COLUMNS` (:data:`NOISE_COLUMNS` with noise or a
        reference), one row per (axis, noise, activation, seed, split), in
        the order of the arguments, the baseline last; ``seconds`` is each
        cell's wall time.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> df = run_grid(generate_swarm(40, seed=0), axes=["z"], activations=["swish"], seeds=[0],
    ...               hidden=3, epochs=3)
    >>> sorted(df["activation"].unique()), sorted(df["split"].unique())
    (['linear', 'swish'], ['test', 'train', 'val'])
    """
    return run_grids({"grid": dict(trajectories=trajectories, axes=axes,
                                   activations=activations, seeds=seeds, noise=noise,
                                   reference=reference, hidden=hidden, epochs=epochs,
                                   inputs=inputs, ratios=ratios, baseline=baseline,
                                   dataset=dataset, **options)},
                     workers=workers, executor=executor, scheduler=scheduler, store=store,
                     progress=progress)["grid"]


def run_grids(grids: Mapping[str, Mapping[str, Any]], *, workers: int = 1,
              executor: Any = None, scheduler: Optional[str] = None, store: Any = None,
              progress: Any = False) -> dict:
    """Several grids in one sweep: every distinct cell is trained once, whichever grids share it.

    Parameters
    ----------
    grids : dict
        Name -> the keyword arguments of :func:`run_grid` (``trajectories``
        included; not the executor arguments).
    workers, executor, scheduler, store, progress
        As for :func:`run_grid`.

    Returns
    -------
    dict
        Name -> the table :func:`run_grid` would return for that grid.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> swarm = generate_swarm(40, seed=0)
    >>> out = run_grids({"small": dict(trajectories=swarm, axes=["z"], activations=["swish"],
    ...                                seeds=[0], hidden=3, epochs=3),
    ...                  "same": dict(trajectories=swarm, axes=["z"], activations=["swish"],
    ...                               seeds=[0], hidden=3, epochs=3, baseline=False)})
    >>> out["same"]["mse"].tolist() == out["small"].query("activation == 'swish'")["mse"].tolist()
    True
    """
    if not isinstance(grids, Mapping) or not grids:
        raise InputError("grids must be a non-empty dict of name -> run_grid arguments")
    workers = _runner_options(workers, executor, scheduler)
    plans = {}
    for name, kwargs in grids.items():
        kw = dict(kwargs)
        bad = sorted(set(kw) & {"workers", "executor", "scheduler", "store", "progress"})
        if bad:
            raise InputError(f"grid {name!r}: {', '.join(bad)} apply to all the grids; give "
                             "them to run_grids")
        if "trajectories" not in kw:
            raise InputError(f"grid {name!r} needs its trajectories")
        plans[name] = _plan(kw.pop("trajectories"), workers=workers if executor is None
                            and scheduler is None else 1, **kw)
    cells = [c for plan in plans.values() for c in plan.cells]
    outcomes = _execute(cells, workers=workers, executor=executor, scheduler=scheduler,
                        store=store, progress=progress)
    out, i = {}, 0
    for name, plan in plans.items():
        out[name] = _table(plan, outcomes[i:i + len(plan.cells)])
        i += len(plan.cells)
    return out
