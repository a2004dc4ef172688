"""Chapter 10's grids: the non-linearity survey and the comparison on the task, as sweep tasks.

Beyond the paper. Two tasks of the grid runner :func:`uavstudy.sweep.run_grid`,
so that both resume from a store folder and run on a local pool or a Dask
cluster:

``"nonlinear"``
    One model on the task of ``uavstudy.prediction.nonlinear_task`` for one
    training seed (its division and initial weights): the paper's network
    with one activation, or a baseline of ``uavstudy.prediction.nonlinear_models``.
    Keys: ``NONLINEAR_DEFAULTS``. The task comes from a file (``data``,
    checked by its SHA-256) or is flown in the worker (``duration_s``,
    ``n_uavs``, ``data_seed``, ``flight``) without its repeats, which a cell
    does not need; both give the same arrays.
``"nonlinear_survey"``
    The non-linearity of the task at one duration: the noise floor and the
    linear least-squares map's validation MSE over the training seeds, with
    the five free inputs and with the x axis's own three. The seed is the
    data seed. Keys: ``SURVEY_DEFAULTS``.

:func:`nonlinear_comparison` and :func:`nonlinearity_survey` lay out their
grids and return tidy tables (``RECORD_COLUMNS``, ``SURVEY_COLUMNS``);
:func:`choose_duration` applies the chapter's rule for ``T``.
"""
from __future__ import annotations

import functools
import json
from typing import Any, Mapping, Sequence

import numpy as np

from .._checks import InputError, choice, existing_file, positive_int, real, seed_list

__all__ = [
    "ABLATION_ACTIVATIONS",
    "NONLINEAR_DEFAULTS",
    "RECORD_COLUMNS",
    "SURVEY_COLUMNS",
    "SURVEY_DEFAULTS",
    "choose_duration",
    "nonlinear_cell",
    "nonlinear_comparison",
    "nonlinear_tasks",
    "nonlinearity_survey",
    "survey_cell",
    "write_record",
]

#: Inputs of a cell: the five free waypoint numbers, or the x axis's own three (the paper's).
INPUTS = ("free", "axis")

#: The keys of the ``nonlinear`` task and their defaults.
NONLINEAR_DEFAULTS = {
    "model": "network",          # "network" or a baseline (uavstudy.prediction.nonlinear_models)
    "activation": "tanh",        # the network's; None for a baseline
    "inputs": "free",            # "free": the five free numbers; "axis": x's own three
    "hidden": 15,                # the paper's
    "epochs": 1000,              # trainlm's maximum (the paper's)
    "duration_s": None,          # T, s; needed unless data names a task file
    "n_uavs": 500,
    "data_seed": 0,
    "ratios": [0.7, 0.15, 0.15],
    "flight": {},                # knobs of the flight model (chapter 1's defaults)
    "data": None,                # a task file (.npz) instead of flying
    "data_sha256": None,
}

#: The keys of the ``nonlinear_survey`` task and their defaults (the seed is the data seed).
SURVEY_DEFAULTS = {
    "duration_s": 200.0,
    "n_uavs": 500,
    "n_repeats": 3,
    "split_seeds": "0:10",       # the training seeds whose validation UAVs are measured
    "ratios": [0.7, 0.15, 0.15],
    "flight": {},
}

#: Columns of the comparison's record, in order (``data/results/nonlinear_prediction.csv``).
RECORD_COLUMNS = ("model", "activation", "seed", "test_mse_m2", "train_seconds", "experiment",
                  "inputs", "val_mse_m2", "train_mse_m2", "n_epochs", "best_epoch",
                  "stop_reason", "settings", "duration_s", "n_uavs")
#: Columns of the survey's record, in order.
SURVEY_COLUMNS = ("duration_s", "data_seed", "n_uavs", "n_repeats", "split_seeds",
                  "noise_floor_m2", "saturated_share",
                  "linear_val_mse_m2", "linear_ratio_median", "linear_ratio_low",
                  "linear_ratio_high", "axis_ratio_median", "axis_ratio_low",
                  "axis_ratio_high", "n_split_seeds")

#: The ablation of chapter 3 rerun on this task (label -> activation), after the paper's eight.
ABLATION_ACTIVATIONS = ("elliott_gauss", "adaptoswelligauss_continuous",
                        "adaptoswelligauss_continuous_scale", "adaptoswelligauss_alpha0")


def nonlinear_tasks() -> tuple:
    """The sweep tasks ``nonlinear`` and ``nonlinear_survey`` (registered by :mod:`uavstudy.studies`)."""
    from ..sweep import Task

    return (Task("nonlinear", nonlinear_cell, lambda: dict(NONLINEAR_DEFAULTS), _validate,
                 "chapter 10: one model on the task that is not linear; seed = training "
                 "seed"),
            Task("nonlinear_survey", survey_cell, lambda: dict(SURVEY_DEFAULTS),
                 _validate_survey, "chapter 10: the noise floor and the linear map at one "
                 "flight duration; seed = data seed"))


# --- the activations of the comparison --------------------------------------------------------
def activation_of(label: Any) -> Any:
    """The activation a label names: a registered name, an ablation label, or an instance."""
    from ..prediction.ablation_experiments import ablation_parts
    from ..prediction.activations import get_activation

    if isinstance(label, str):
        if label == "adaptoswelligauss_alpha0":
            return get_activation("adaptoswelligauss", alpha=0.0)
        if label == "adaptoswelligauss_continuous_scale":
            return ablation_parts("both")[label]
    return get_activation(label)


# --- the data of a cell -------------------------------------------------------------------------
@functools.lru_cache(maxsize=2)
def _flown(duration_s: float, n_uavs: int, data_seed: int, flight: str):
    from ..prediction.nonlinear_task import make_nonlinear_task

    return make_nonlinear_task(duration_s, n_uavs, seeds=[0], data_seed=data_seed,
                               repeats=False, **json.loads(flight))


@functools.lru_cache(maxsize=2)
def _loaded(path: str, mtime_ns: int, size: int):
    from ..prediction.nonlinear_task import load_nonlinear_task

    return load_nonlinear_task(path)


def _task_of(p: Mapping[str, Any]):
    import os

    if p["data"] is not None:
        path = os.path.realpath(p["data"])
        st = os.stat(path)
        if p["data_sha256"] is not None:
            from .._io import sha256

            if sha256(path) != p["data_sha256"]:
                raise InputError(f"the task file {p['data']!r} here is not the one the grid "
                                 f"was checked with")
        return _loaded(path, st.st_mtime_ns, st.st_size)
    return _flown(float(p["duration_s"]), int(p["n_uavs"]), int(p["data_seed"]),
                  json.dumps(p["flight"], sort_keys=True))


def _validate(params: dict) -> dict:
    from ..data.flight import flight_parameters
    from ..prediction.network import dividerand
    from ..prediction.nonlinear_models import MODELS
    from ..prediction.nonlinear_task import check_duration

    p = dict(params)
    p["model"] = choice(p["model"], "model", MODELS)
    p["inputs"] = choice(p["inputs"], "inputs", INPUTS)
    if p["model"] == "network":
        activation_of(p["activation"])  # a bad name: one line now
    elif p["activation"] not in (None, "tanh"):
        raise InputError(f"activation applies only to the network, not to {p['model']!r}")
    else:
        p["activation"] = None
    p["hidden"] = positive_int(p["hidden"], "hidden")
    p["epochs"] = positive_int(p["epochs"], "epochs")
    if not isinstance(p["flight"], dict):
        raise InputError(f"flight must be an object of flight-model knobs, got {p['flight']!r}")
    flight_parameters(**p["flight"])
    p["n_uavs"] = positive_int(p["n_uavs"], "n_uavs")
    p["data_seed"] = positive_int(p["data_seed"], "data_seed", minimum=0)
    p["ratios"] = [real(r, "each ratio", minimum=0.0) for r in p["ratios"]]
    if p["data"] is None:
        if p["duration_s"] is None:
            raise InputError("give duration_s (a flight duration, s) or data (a task file)")
        p["duration_s"] = check_duration(p["duration_s"])
        dividerand(p["n_uavs"], p["ratios"], 0)  # a split that leaves a set empty: now
        if p["data_sha256"] is not None:
            raise InputError("data_sha256 applies only with data (a task file)")
    else:
        from .._io import sha256

        if p["duration_s"] is not None:
            raise InputError("give either data (a task file) or duration_s, not both")
        digest = sha256(existing_file(p["data"], "data"))
        if p["data_sha256"] not in (None, digest):
            raise InputError(f"data_sha256 does not match the task file {p['data']!r}")
        p["data_sha256"] = digest
    return p


def nonlinear_cell(params: Mapping[str, Any], seed: int) -> dict:
    """The ``nonlinear`` task: one model, one training seed, one flat record (module notes).

    Returns
    -------
    dict
        ``train_mse_m2``, ``val_mse_m2``, ``test_mse_m2`` (over every UAV of the
        split and every sample), ``train_seconds`` (the fit, the validation
        search included), ``n_epochs``, ``best_epoch``, ``stop_reason`` and
        ``settings`` (JSON text of what was chosen).
    """
    from ..prediction.nonlinear_models import fit_model
    from ..prediction.nonlinear_task import axis_inputs

    p = {**NONLINEAR_DEFAULTS, **params}
    task = _task_of(p)
    split = task.split(seed, p["ratios"])
    x = task.inputs if p["inputs"] == "free" else axis_inputs(task.inputs)
    y = task.outputs
    options = {}
    if p["model"] == "network":
        options = {"activation": activation_of(p["activation"]), "hidden": p["hidden"],
                   "epochs": p["epochs"]}
    fit = fit_model(p["model"], x, y, split, seed, **options)
    record = {f"{name}_mse_m2": fit.mse(x[idx], y[idx])
              for name, idx in zip(("train", "val", "test"), split)}
    record.update(train_seconds=float(fit.seconds), n_epochs=int(fit.n_epochs),
                  best_epoch=int(fit.best_epoch), stop_reason=fit.stop_reason,
                  settings=fit.settings_text())
    return record


# --- the comparison --------------------------------------------------------------------------
def _rows(models: Sequence[str], activations: Sequence[str], ablation: Sequence[str],
          per_axis: bool) -> list:
    """(experiment, model label, activation label, cell keys) of every row of the grid."""
    from ..prediction.nonlinear_models import BASELINES

    rows = [("comparison", "network", a, {"model": "network", "activation": a})
            for a in activations]
    rows += [("ablation", "network", a, {"model": "network", "activation": a})
             for a in ablation]
    for m in models:
        choice(m, "baseline", BASELINES)
        rows.append(("comparison", m, "none", {"model": m, "activation": None}))
    if per_axis:
        rows += [("per-axis", "network_axis", "tanh",
                  {"model": "network", "activation": "tanh", "inputs": "axis"}),
                 ("per-axis", "linear_axis", "none",
                  {"model": "linear", "activation": None, "inputs": "axis"})]
    return rows


def nonlinear_comparison(*, data: Any = None, duration_s: float | None = None,
                         seeds: Any = range(10), baselines: Sequence[str] | None = None,
                         activations: Sequence[str] | None = None,
                         ablation: Sequence[str] = ABLATION_ACTIVATIONS,
                         per_axis: bool = True, workers: int | None = 1,
                         scheduler: str | None = None, executor: Any = None,
                         store: Any = None, progress: Any = False, **keys: Any) -> Any:
    """Every model of chapter 10 on the task, over the training seeds, as one tidy table.

    Parameters
    ----------
    data : path, optional
        A task file (``nonlinear_task.npz``); else the task is flown from
        ``duration_s`` and the other ``keys`` (``NONLINEAR_DEFAULTS``).
    duration_s : float, optional
    seeds : range, list or text
        Training seeds (a new division and new initial weights each).
    baselines : list of str, optional
        Default: every baseline (``uavstudy.prediction.nonlinear_models``).
    activations : list of str, optional
        The network's activations; default the paper's eight.
    ablation : list of str
        Chapter 3's variants rerun on the task (``ABLATION_ACTIVATIONS``).
    per_axis : bool
        Add the tanh network and the linear map on the x axis's own three
        inputs (models ``network_axis`` and ``linear_axis``).
    workers, scheduler, executor, store, progress
        As for :func:`uavstudy.sweep.run_grid`.
    **keys
        Other keys of the task (``hidden``, ``epochs``, ``n_uavs``, ...).

    Returns
    -------
    pandas.DataFrame
        ``RECORD_COLUMNS``, one row per (model, activation, seed), in the
        order: the networks, the ablation, the baselines, the per-axis pair.
    """
    from ..prediction.activations import PAPER_ACTIVATIONS
    from ..prediction.nonlinear_models import BASELINES
    from ..sweep import run_grid

    seeds = seed_list(seeds, "seeds")
    acts = list(PAPER_ACTIVATIONS if activations is None else activations)
    rows = _rows(list(BASELINES if baselines is None else baselines), acts, list(ablation),
                 per_axis)
    base = {**keys, "data": None if data is None else str(data), "duration_s": duration_s}
    grid = [{**base, **cell} for *_, cell in rows]
    kw = {"store": store, "progress": progress}
    if executor is not None:
        kw["executor"] = executor
    elif scheduler is not None:
        kw["scheduler"] = scheduler
        if scheduler == "local":
            kw["workers"] = workers
    else:
        kw["workers"] = workers
    out = run_grid("nonlinear", grid, seeds, **kw)
    bad = out.failures()
    if len(bad):
        first = bad.iloc[0]
        raise RuntimeError(f"{len(bad)} of {out.cells} cells failed; the first (model "
                           f"{first['model']}, seed {first['seed']}): {first['error']}")
    table = out.table
    if data is not None:  # the duration the file was flown at
        from ..prediction.nonlinear_task import load_nonlinear_task

        held = load_nonlinear_task(data)
        table = table.assign(duration_s=held.duration_s, n_uavs=held.n_uavs)
    return _record(table, rows, seeds)


def _record(table: Any, rows: list, seeds: list) -> Any:
    import pandas as pd

    frames = []
    for i, (experiment, model, activation, cell) in enumerate(rows):
        part = table.iloc[i * len(seeds):(i + 1) * len(seeds)].copy()
        part["experiment"], part["model"], part["activation"] = experiment, model, activation
        frames.append(part)
    df = pd.concat(frames, ignore_index=True)
    return df[list(RECORD_COLUMNS)].reset_index(drop=True)


# --- the survey ------------------------------------------------------------------------------
def _validate_survey(params: dict) -> dict:
    from ..data.flight import flight_parameters
    from ..prediction.network import dividerand
    from ..prediction.nonlinear_task import check_duration

    p = dict(params)
    p["duration_s"] = check_duration(p["duration_s"])
    p["n_uavs"] = positive_int(p["n_uavs"], "n_uavs")
    p["n_repeats"] = positive_int(p["n_repeats"], "n_repeats", minimum=2)
    seed_list(p["split_seeds"], "split_seeds")
    p["ratios"] = [real(r, "each ratio", minimum=0.0) for r in p["ratios"]]
    dividerand(p["n_uavs"], p["ratios"], 0)
    if not isinstance(p["flight"], dict):
        raise InputError(f"flight must be an object of flight-model knobs, got {p['flight']!r}")
    flight_parameters(**p["flight"])
    return p


def _linear_val_mse(x: np.ndarray, y: np.ndarray, split: tuple) -> float:
    design = np.column_stack([x, np.ones(x.shape[0])])
    coef, *_ = np.linalg.lstsq(design[split[0]], y[split[0]], rcond=None)
    return float(np.mean((design[split[1]] @ coef - y[split[1]]) ** 2))


def survey_cell(params: Mapping[str, Any], seed: int) -> dict:
    """The ``nonlinear_survey`` task: the noise floor and the linear map at one duration.

    The task is flown exactly as ``make_nonlinear_task`` flies it (the seed
    is the data seed). For each training seed the least-squares map with an
    intercept is fitted on its training UAVs and measured on its validation
    UAVs; the record holds the median, smallest and largest of that
    validation MSE over the noise floor, for the five free inputs
    (``linear_*``) and for the x axis's own three (``axis_*``).
    """
    from .._stats import observed_range
    from ..prediction.nonlinear_task import axis_inputs, make_nonlinear_task, saturated_share

    p = {**SURVEY_DEFAULTS, **params}
    seeds = seed_list(p["split_seeds"], "split_seeds")
    task = make_nonlinear_task(p["duration_s"], p["n_uavs"], seeds, data_seed=seed,
                               n_repeats=p["n_repeats"], ratios=p["ratios"], **p["flight"])
    floor = task.noise_floor_m2
    free = [_linear_val_mse(task.inputs, task.outputs, task.split(s)) for s in seeds]
    axis = [_linear_val_mse(axis_inputs(task.inputs), task.outputs, task.split(s))
            for s in seeds]
    params_ = task.metadata["flight"]
    med, lo, hi = observed_range(np.asarray(free) / floor)
    amed, alo, ahi = observed_range(np.asarray(axis) / floor)
    return {"noise_floor_m2": floor,
            "saturated_share": saturated_share(task.waypoints(), task.duration_s,
                                               params_["max_horizontal_speed"],
                                               params_["max_vertical_speed"]),
            "linear_val_mse_m2": float(np.median(free)), "linear_ratio_median": med,
            "linear_ratio_low": lo, "linear_ratio_high": hi, "axis_ratio_median": amed,
            "axis_ratio_low": alo, "axis_ratio_high": ahi, "n_split_seeds": len(seeds)}


def nonlinearity_survey(durations: Sequence[float], *, data_seed: int = 0,
                        workers: int | None = 1, scheduler: str | None = None,
                        executor: Any = None, store: Any = None, progress: Any = False,
                        **keys: Any) -> Any:
    """The survey over flight durations (task ``nonlinear_survey``), one row per duration.

    Returns
    -------
    pandas.DataFrame
        ``SURVEY_COLUMNS``, in the order of ``durations``.
    """
    from ..sweep import run_grid

    grid = [{**keys, "duration_s": float(T)} for T in durations]
    if not grid:
        raise InputError("durations must hold at least one flight duration, s")
    kw = {"store": store, "progress": progress}
    if executor is not None:
        kw["executor"] = executor
    elif scheduler is not None:
        kw["scheduler"] = scheduler
        if scheduler == "local":
            kw["workers"] = workers
    else:
        kw["workers"] = workers
    out = run_grid("nonlinear_survey", grid, [positive_int(data_seed, "data_seed", minimum=0)],
                   **kw)
    bad = out.failures()
    if len(bad):
        raise RuntimeError(f"{len(bad)} survey cells failed; the first: {bad.iloc[0]['error']}")
    df = out.table.rename(columns={"seed": "data_seed"})
    return df[list(SURVEY_COLUMNS)].reset_index(drop=True)


def choose_duration(survey: Any, factor: float = 10.0) -> float:
    """The chapter's rule for ``T``: the largest duration whose linear validation MSE is >= ``factor`` floors.

    The linear map's validation MSE is the median over the training seeds
    (``linear_ratio_median`` of :func:`nonlinearity_survey`).

    Raises
    ------
    InputError
        No duration of the survey meets the rule.
    """
    factor = real(factor, "factor", minimum=0.0, strict_minimum=True)
    ok = survey[survey["linear_ratio_median"] >= factor]
    if ok.empty:
        raise InputError(f"no duration of the survey has a linear validation MSE of at least "
                         f"{factor:g} times the noise floor; survey shorter durations")
    return float(ok["duration_s"].max())


def write_record(table: Any, path: Any) -> Any:
    """Write a table of this module as CSV, atomically, every float to the bit (``%.17g``).

    Returns
    -------
    Path
        The file written (elsewhere than ``path`` only under a read-only record).
    """
    from .._io import atomic_path, write_target

    with atomic_path(path, suffix=".csv") as tmp:
        table.to_csv(tmp, index=False, float_format="%.17g")
    return write_target(path)
