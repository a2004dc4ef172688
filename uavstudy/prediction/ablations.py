"""Chapter 3: AdaptoSwelliGauss taken apart, swept, and tested on noisy targets.

Paper, sections 3.2 (the function, its parts, its claimed properties) and 4.1
(its hyperparameters); SPEC section 2. What this module adds to
:mod:`uavstudy.prediction.activations`:

* **The parts**: :class:`ElliottGauss`, the upper branch alone
  (``elliott(x) * scale * exp(-(x - shift)^2 / 2)`` for every ``x``), and
  :class:`ContinuousAdaptoSwelliGauss`, the study's continuous variant (not
  the paper's): the upper branch offset (or rescaled) so that the two branches
  meet at ``alpha``. :func:`ablation_activation` builds them, and every name
  of :func:`uavstudy.prediction.activation_names`, by name.
* **Shape measures** for the paper's claims: :func:`branch_jump` (the jump of
  the value and of the derivative at a point), :func:`shape_properties`
  (largest and smallest values, far-field values, monotonicity) and
  :func:`batch_dependence` (whether an output depends on anything but its own
  net input, as in the authors' median and index variants).
* **Experiments**: :func:`train_activation` trains one axis's network as
  :func:`uavstudy.prediction.train_axis` does (same seeds, same splits), but
  takes an :class:`~uavstudy.prediction.Activation` instance, can add seeded
  Gaussian noise to the training targets, and measures the test error against
  clean reference targets too; :func:`run_ablation` runs a grid of them,
  :func:`hyperparameter_sweeps` the one-at-a-time sweeps, and
  :func:`ablation_summary` / :func:`noise_table` tabulate the results.
* :func:`noise_free_flight`: the same routes flown without gusts and sensor
  noise, the clean reference for the ``flight`` data.

Plot helpers (``plot_*``) import matplotlib only when called.
"""
from __future__ import annotations

import time

import numpy as np
import pandas as pd

from .._checks import InputError, choice, finite_array, positive, positive_int, real
from .activations import (ADAPTOSWELLIGAUSS_VARIANTS, Activation, AdaptoSwelliGauss, _sigmoid,
                          activation_names, get_activation)
from .experiments import AXES, RESULT_COLUMNS, SPLITS, TrainedRun, aggregate_over_seeds, seed_streams
from .levenberg_marquardt import train_lm
from .metrics import METRICS, regression_metrics
from .network import INPUT_MODES, dividerand, fitnet, prediction_problem

__all__ = [
    "ABLATION_COLUMNS",
    "ABLATION_LABELS",
    "ABLATION_PARTS",
    "CODED_VARIANTS",
    "ContinuousAdaptoSwelliGauss",
    "ElliottGauss",
    "HYPERPARAMETERS",
    "ablation_activation",
    "ablation_names",
    "ablation_summary",
    "batch_dependence",
    "branch_jump",
    "hidden_net_inputs",
    "hyperparameter_sweeps",
    "noise_free_flight",
    "noise_table",
    "plot_functions",
    "plot_sweeps",
    "plot_variants_on_matrix",
    "run_ablation",
    "shape_properties",
    "train_activation",
]

#: The ablation of section 3.2: each part alone, the whole, and the continuous variant.
ABLATION_PARTS = ("swish", "elliott", "elliott_gauss", "adaptoswelligauss", "adaptoswelligauss_continuous")

#: The authors' coded variants (SPEC section 2), after the paper's formula.
CODED_VARIANTS = tuple(ADAPTOSWELLIGAUSS_VARIANTS)

#: The four hyperparameters of section 4.1 with the paper's values.
HYPERPARAMETERS = {"alpha": 0.14, "beta": 0.5, "scale": 0.5, "shift": 0.25}

#: The split holding the test error against the clean (reference) targets.
CLEAN_TEST = "test_clean"

#: Columns of the tidy ablation tables: those of chapter 2 plus the noise level.
ABLATION_COLUMNS = (*RESULT_COLUMNS, "noise")

_JOINS = ("offset", "scale")

#: Display names of the ablation's functions.
ABLATION_LABELS = {
    "swish": "swish alone",
    "elliott": "Elliott alone",
    "elliott_gauss": "Elliott x Gaussian alone",
    "adaptoswelligauss": "AdaptoSwelliGauss (formula)",
    "adaptoswelligauss_continuous": "continuous variant (ours)",
    "adaptoswelligauss_median": "median switch",
    "adaptoswelligauss_beta014": "sigma(0.14 x) in swish",
    "adaptoswelligauss_index": "index, not value",
    "adaptoswelligauss_as_coded": "as coded (all three)",
    "tanh": "tanh",
    "linear": "linear (least squares)",
}


def _elliott(x):
    return x / (1.0 + np.abs(x))


def _gauss(x, scale, shift):
    return scale * np.exp(-((x - shift) ** 2) / 2.0)


def _eg(x, scale, shift):
    return _elliott(x) * _gauss(x, scale, shift)


def _eg_derivative(x, scale, shift):
    g = _gauss(x, scale, shift)
    return g / (1.0 + np.abs(x)) ** 2 - _elliott(x) * (x - shift) * g


def _swish(x, beta):
    return x * _sigmoid(beta * x)


def _swish_derivative(x, beta):
    s = _sigmoid(beta * x)
    return s + beta * x * s * (1.0 - s)


class ElliottGauss(Activation):
    """AdaptoSwelliGauss's upper branch on its own: Elliott times the scaled, shifted Gaussian.

    ``elliott(x) * scale * exp(-(x - shift)^2 / 2)`` for every ``x`` (paper,
    section 3.2: the part that "combines Elliott and SSGaussian"; the
    Gaussian's form is the authors' ``AdaptoSwelliGauss.m``). The ablation
    "no swish branch".

    Parameters
    ----------
    scale, shift : float
        The paper's 0.5 and 0.25.

    Examples
    --------
    >>> f = ElliottGauss()
    >>> round(float(f(1.0)), 4), float(f(0.0))
    (0.1887, 0.0)
    """

    name = "elliott_gauss"
    active_range = (-2.0, 2.0)  # as the other custom transfer functions

    def __init__(self, scale: float = 0.5, shift: float = 0.25):
        self.scale = real(scale, "elliott_gauss scale")
        self.shift = real(shift, "elliott_gauss shift")

    def hyperparameters(self):
        return {"scale": self.scale, "shift": self.shift}

    def _value(self, x):
        return _eg(x, self.scale, self.shift)

    def _derivative(self, x):
        return _eg_derivative(x, self.scale, self.shift)


class ContinuousAdaptoSwelliGauss(Activation):
    """AdaptoSwelliGauss with its upper branch moved to meet the swish branch at ``alpha``.

    The study's variant, not the paper's. The paper's function (section 3.2)
    jumps at ``alpha``; here the upper branch ``u(x) = elliott(x) * scale *
    exp(-(x - shift)^2 / 2)`` is joined to ``swish(alpha)``:

    * ``join="offset"``: ``u(x) + (swish(alpha) - u(alpha))`` for ``x > alpha``,
      the branch's shape kept, its limit for large ``x`` moved from 0 to the
      offset;
    * ``join="scale"``: ``u(x) * swish(alpha) / u(alpha)`` for ``x > alpha``,
      the limit 0 kept (at ``alpha = 0``, where both branches are 0, the
      factor is its limit ``0.5 / (scale * exp(-shift^2 / 2))``).

    The value is continuous at ``alpha``; the derivative still jumps.

    Parameters
    ----------
    alpha, beta, scale, shift : float
        The paper's 0.14, 0.5, 0.5 and 0.25 (``scale > 0`` for ``join="scale"``).
    join : {'offset', 'scale'}

    Examples
    --------
    >>> f = ContinuousAdaptoSwelliGauss()
    >>> a = f.alpha
    >>> abs(float(f(np.nextafter(a, 1.0)) - f(a))) < 1e-15
    True
    """

    name = "adaptoswelligauss_continuous"
    active_range = (-2.0, 2.0)

    def __init__(self, alpha: float = 0.14, beta: float = 0.5, scale: float = 0.5, shift: float = 0.25,
                 join: str = "offset"):
        self.alpha = real(alpha, "adaptoswelligauss_continuous alpha")
        self.beta = real(beta, "adaptoswelligauss_continuous beta")
        self.shift = real(shift, "adaptoswelligauss_continuous shift")
        self.join = choice(join, "adaptoswelligauss_continuous join", _JOINS)
        if self.join == "scale":
            self.scale = positive(scale, "adaptoswelligauss_continuous scale (join='scale')")
        else:
            self.scale = real(scale, "adaptoswelligauss_continuous scale")
        lower = float(_swish(np.array([self.alpha]), self.beta)[0])
        upper = float(_eg(np.array([self.alpha]), self.scale, self.shift)[0])
        self.offset, self.factor = 0.0, 1.0
        if self.join == "offset":
            self.offset = lower - upper
        elif self.alpha == 0.0:
            self.factor = 0.5 / (self.scale * np.exp(-self.shift ** 2 / 2.0))
        else:  # u(alpha) and swish(alpha) share the sign of alpha, and u(alpha) != 0
            self.factor = lower / upper

    def hyperparameters(self):
        return {"alpha": self.alpha, "beta": self.beta, "scale": self.scale, "shift": self.shift,
                "join": self.join}

    def _value(self, x):
        upper = self.factor * _eg(x, self.scale, self.shift) + self.offset
        return np.where(x <= self.alpha, _swish(x, self.beta), upper)

    def _derivative(self, x):
        upper = self.factor * _eg_derivative(x, self.scale, self.shift)
        return np.where(x <= self.alpha, _swish_derivative(x, self.beta), upper)


_ABLATION_CLASSES = {"elliott_gauss": ElliottGauss,
                     "adaptoswelligauss_continuous": ContinuousAdaptoSwelliGauss}


def ablation_names() -> tuple:
    """Every name :func:`ablation_activation` accepts."""
    return activation_names() + tuple(_ABLATION_CLASSES)


def ablation_activation(name, **hyperparameters) -> Activation:
    """An activation of the ablation by name: the package's, or one of this module's.

    Parameters
    ----------
    name : str or Activation
        A name of :func:`uavstudy.prediction.activation_names`, ``'elliott_gauss'``
        or ``'adaptoswelligauss_continuous'``; an Activation is returned as is.
    **hyperparameters
        Keyword arguments of the activation's class.

    Returns
    -------
    Activation

    Examples
    --------
    >>> ablation_activation("adaptoswelligauss_continuous", join="scale").join
    'scale'
    """
    if isinstance(name, Activation):
        if hyperparameters:
            raise InputError("hyperparameters apply only to an activation given by name")
        return name
    name = choice(name, "activation", ablation_names())
    if name not in _ABLATION_CLASSES:
        return get_activation(name, **hyperparameters)
    try:
        return _ABLATION_CLASSES[name](**hyperparameters)
    except TypeError:
        raise InputError(f"unknown hyperparameter(s) {', '.join(sorted(hyperparameters))} "
                         f"for activation {name!r}") from None


# --- shape measures: the paper's claims about the function ---------------------------------------
def branch_jump(activation, at: float) -> dict:
    """The jump of the value and of the derivative of ``activation`` at ``at``.

    Evaluated at ``at`` and at the next float above it (the paper's function
    switches branches between the two).

    Returns
    -------
    dict
        ``left``, ``right`` (values), ``jump = right - left``, ``left_slope``,
        ``right_slope`` (derivatives), ``slope_jump``.

    Examples
    --------
    >>> j = branch_jump(AdaptoSwelliGauss(), 0.14)
    >>> round(j["jump"], 4)
    -0.0114
    """
    f = ablation_activation(activation)
    if not f.elementwise or f.pieces != 1:
        raise InputError("branch_jump needs an elementwise activation of one net input")
    at = real(at, "point")
    x = np.array([at, np.nextafter(at, np.inf)])
    v, d = f(x), f.derivative(x)
    return {"left": float(v[0]), "right": float(v[1]), "jump": float(v[1] - v[0]),
            "left_slope": float(d[0]), "right_slope": float(d[1]), "slope_jump": float(d[1] - d[0])}


def shape_properties(activation, x=None, far=(1e3, 1e6)) -> dict:
    """Largest and smallest values, far-field values and monotonicity of an activation.

    Parameters
    ----------
    activation : str or Activation
        Elementwise, of one net input.
    x : array_like, optional
        Grid for the extremes and the monotonicity (default: 200,001 points on
        [-20, 20]).
    far : (float, float)
        Points at which to read the values for large ``|x|`` (both signs).

    Returns
    -------
    dict
        ``max``, ``argmax``, ``min``, ``argmin`` on the grid; ``far_plus`` and
        ``far_minus`` (values at ``+far`` and ``-far``); ``increases`` and
        ``decreases`` (some step of the grid goes up / down by more than 1e-12);
        ``monotonic`` (not both).

    Examples
    --------
    >>> p = shape_properties("swish")
    >>> p["monotonic"], round(p["min"], 3)
    (False, -0.557)
    """
    f = ablation_activation(activation)
    if not f.elementwise or f.pieces != 1:
        raise InputError("shape_properties needs an elementwise activation of one net input")
    x = np.linspace(-20.0, 20.0, 200_001) if x is None else finite_array(x, "grid", ndim=1)
    if x.size < 2:
        raise InputError(f"the grid needs >= 2 points, got {x.size}")
    far = np.asarray([real(v, "far point", minimum=0.0, strict_minimum=True) for v in far])
    x = np.sort(x)
    v = f(x)
    step = np.diff(v)
    up, down = bool(np.any(step > 1e-12)), bool(np.any(step < -1e-12))
    return {"max": float(v.max()), "argmax": float(x[np.argmax(v)]), "min": float(v.min()),
            "argmin": float(x[np.argmin(v)]), "far_plus": f(far).tolist(), "far_minus": f(-far).tolist(),
            "increases": up, "decreases": down, "monotonic": not (up and down)}


def batch_dependence(activation, n, rng=None) -> dict:
    """Does an element's output depend on anything but its own net input?

    Two tests on a net-input matrix ``n`` (neurons x samples, MATLAB's layout):
    the columns (samples) are shuffled, and the first quarter of the columns is
    evaluated on its own. An elementwise function gives the same outputs
    either way; the authors' index variant changes under the shuffle (the
    output depends on the element's position), the median variant under the
    subset (the switch depends on the other samples).

    Returns
    -------
    dict
        ``shuffled``: largest ``|f(n[:, p]) - f(n)[:, p]|``; ``subset``:
        largest ``|f(n[:, :q]) - f(n)[:, :q]|``; ``changed_shuffled`` and
        ``changed_subset``: the fractions of elements whose output changed.

    Examples
    --------
    >>> n = np.random.default_rng(0).normal(size=(15, 40))
    >>> batch_dependence("adaptoswelligauss", n)["shuffled"]
    0.0
    """
    f = ablation_activation(activation)
    n = finite_array(n, "net-input matrix", ndim=2)
    if n.shape[1] < 4:
        raise InputError(f"the net-input matrix needs >= 4 columns (samples), got {n.shape[1]}")
    rng = np.random.default_rng(rng)
    whole = f.forward(n, derivative=False)[0]
    p = rng.permutation(n.shape[1])
    shuffled = f.forward(n[:, p], derivative=False)[0] - whole[:, p]
    q = n.shape[1] // 4
    subset = f.forward(n[:, :q], derivative=False)[0] - whole[:, :q]
    return {"shuffled": float(np.abs(shuffled).max()), "subset": float(np.abs(subset).max()),
            "changed_shuffled": float(np.mean(shuffled != 0)), "changed_subset": float(np.mean(subset != 0))}


def hidden_net_inputs(network, inputs) -> np.ndarray:
    """The net-input matrix of a network's hidden layer, neurons x samples (MATLAB's layout).

    What the activation is applied to: ``W1 @ x + b1`` for the processed inputs
    ``x`` of every sample, in sample order.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> x, t = prediction_problem(generate_swarm(8, seed=0), "x")
    >>> hidden_net_inputs(fitnet(x, t, hidden=4, rng=0), x).shape
    (4, 8)
    """
    return network.W1 @ network.normalised_inputs(inputs) + network.b1[:, None]


# --- training with noisy targets, measured against clean ones ------------------------------------
def _noise_rng(seed: int) -> np.random.Generator:
    # The third child of the seed: independent of the split and the initial weights.
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[2])


def _reference_targets(trajectories, reference, axis, inputs):
    if reference is None:
        return None
    if reference.n_uavs != trajectories.n_uavs or reference.n_samples != trajectories.n_samples \
            or not np.array_equal(reference.waypoints, trajectories.waypoints):
        raise InputError("the reference set must have the same UAVs, waypoints and samples as the "
                         "training set")
    return prediction_problem(reference, axis, inputs)[1]


def _problem(trajectories, axis, inputs, seed, noise, reference, ratios):
    axis = choice(axis, "axis", AXES)
    noise = real(noise, "noise", minimum=0.0)
    x, clean = prediction_problem(trajectories, axis, inputs)
    ref = _reference_targets(trajectories, reference, axis, inputs)
    ref = clean if ref is None else ref
    t = clean + noise * _noise_rng(seed).standard_normal(clean.shape) if noise > 0 else clean
    split_rng, init_rng = seed_streams(seed)
    split = dividerand(x.shape[0], ratios, split_rng)
    return axis, noise, x, t, ref, split, init_rng


def _metrics(t, ref, pred, split):
    out = {name: regression_metrics(t[idx], pred[idx]) for name, idx in zip(SPLITS, split)}
    out[CLEAN_TEST] = regression_metrics(ref[split[2]], pred[split[2]])
    return out


def _rows(metrics, dataset, axis, label, seed, noise, epochs, best_epoch, stop, seconds):
    keys = (*METRICS, "n", "mape_left_out", "smape_left_out")
    return [{"dataset": dataset, "axis": axis, "activation": label, "seed": int(seed), "split": name,
             **{k: m[k] for k in keys}, "epochs": epochs, "best_epoch": best_epoch, "stop_reason": stop,
             "seconds": seconds, "noise": noise} for name, m in metrics.items()]


def train_activation(trajectories, axis: str, activation="adaptoswelligauss", *, seed: int = 0,
                     noise: float = 0.0, reference=None, hidden: int = 15, epochs: int = 1000,
                     inputs: str = "axis", ratios=(0.7, 0.15, 0.15), fit_scaling: str = "train",
                     error_units: str = "original", **trainlm) -> TrainedRun:
    """Train one axis's network with any activation, optionally on noisy targets (section 4.1).

    The seed fixes the split and the initial weights exactly as in
    :func:`uavstudy.prediction.train_axis`, so both see the same UAVs. With
    ``noise > 0`` the targets the network is trained and validated on are
    the positions plus independent Gaussian noise of that standard deviation
    (metres), drawn from a third stream of the seed: the same noise for every
    activation of a seed. The predictions are made for all UAVs at once, in
    sample order (MATLAB's ``net(inputs)``; it matters only for the authors'
    whole-matrix variants), and measured against the training targets
    (``'train'``, ``'val'``, ``'test'``) and, on the test UAVs, against the
    clean targets (``'test_clean'``: the positions without the added noise, or
    those of ``reference``).

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet
    axis : {'x', 'y', 'z'}
    activation : str or Activation
        See :func:`ablation_activation`.
    seed : int
    noise : float
        Standard deviation of the noise added to the targets, metres (>= 0).
    reference : uavstudy.data.TrajectorySet, optional
        Clean positions of the same UAVs (e.g. :func:`noise_free_flight`).
    hidden, epochs, inputs, ratios, fit_scaling, error_units, **trainlm
        As for :func:`uavstudy.prediction.train_axis`.

    Returns
    -------
    TrainedRun
        ``metrics`` has the keys ``'train'``, ``'val'``, ``'test'`` and ``'test_clean'``.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> run = train_activation(generate_swarm(40, seed=0), "x", ElliottGauss(), hidden=3, epochs=5,
    ...                        noise=0.1)
    >>> sorted(run.metrics)
    ['test', 'test_clean', 'train', 'val']
    """
    act = ablation_activation(activation)
    inputs = choice(inputs, "input mode", INPUT_MODES)
    axis, noise, x, t, ref, split, init_rng = _problem(trajectories, axis, inputs, seed, noise, reference,
                                                       ratios)
    net = fitnet(x, t, hidden=hidden, activation=act, train_index=split[0], rng=init_rng,
                 fit_scaling=fit_scaling)
    best, record = train_lm(net, x, t, split, epochs=epochs, error_units=error_units, **trainlm)
    return TrainedRun(axis, act.name, int(seed), best, record, split, _metrics(t, ref, best.predict(x), split))


def _linear_rows(trajectories, axis, seed, noise, reference, inputs, ratios, dataset):
    """The least-squares baseline of chapter 2, fitted on the (noisy) training targets."""
    axis, noise, x, t, ref, split, _ = _problem(trajectories, axis, inputs, seed, noise, reference, ratios)
    start = time.perf_counter()
    design = np.column_stack([x, np.ones(x.shape[0])])
    coef, *_ = np.linalg.lstsq(design[split[0]], t[split[0]], rcond=None)
    seconds = time.perf_counter() - start
    return _rows(_metrics(t, ref, design @ coef, split), dataset, axis, "linear", seed, noise, 0, 0,
                 "least squares", seconds)


# --- the grid -----------------------------------------------------------------------------------
_WORKER = {}


def _worker_init(trajectories, reference):
    _WORKER["trajectories"], _WORKER["reference"] = trajectories, reference


def _task(task):
    label, activation, axis, seed, noise, dataset, options = task
    run = train_activation(_WORKER["trajectories"], axis, activation, seed=seed, noise=noise,
                           reference=_WORKER["reference"], **options)
    rec = run.record
    return _rows(run.metrics, dataset, axis, label, seed, noise, rec.epochs, rec.best_epoch,
                 rec.stop_reason, rec.seconds)


def _labelled(activations) -> dict:
    if isinstance(activations, dict):
        items = list(activations.items())
    else:
        items = [(a if isinstance(a, str) else a.name, a) for a in activations]
    out = {}
    for label, act in items:
        if not isinstance(label, str) or not label or label == "linear":
            raise InputError(f"activation labels must be non-empty strings other than 'linear', got {label!r}")
        if label in out:
            raise InputError(f"activation label {label!r} appears twice; labels must be unique")
        out[label] = ablation_activation(act)
    if not out:
        raise InputError("the ablation needs at least one activation")
    return out


def run_ablation(trajectories, activations=ABLATION_PARTS, *, axes=("x",), seeds=range(3),
                 noise_levels=(0.0,), reference=None, hidden: int = 15, epochs: int = 1000,
                 inputs: str = "axis", ratios=(0.7, 0.15, 0.15), baseline: bool = True, dataset: str = "",
                 workers: int = 1, **options) -> pd.DataFrame:
    """Train every (axis, activation, noise level, seed) and tabulate every split's metrics.

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet
    activations : sequence of names / Activations, or dict label -> name / Activation
        A dict gives each its label in the ``activation`` column (e.g. one
        label per hyperparameter value).
    axes, seeds, noise_levels : iterables
        The grid; noise levels are standard deviations in metres.
    reference : uavstudy.data.TrajectorySet, optional
        Clean targets for ``'test_clean'`` (default: the un-noised positions).
    hidden, epochs, inputs, ratios, **options
        As for :func:`train_activation`.
    baseline : bool
        Add the linear least-squares baseline (``'linear'``), fitted on the
        same (noisy) training targets.
    dataset : str
        Label put in the ``dataset`` column.
    workers : int
        Processes to train in (1: in this process). Results do not depend on it.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`ABLATION_COLUMNS`; splits ``train``, ``val``, ``test``
        and ``test_clean``.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> df = run_ablation(generate_swarm(40, seed=0), ["swish"], seeds=[0], hidden=3, epochs=3)
    >>> sorted(df["activation"].unique()), sorted(df["split"].unique())
    (['linear', 'swish'], ['test', 'test_clean', 'train', 'val'])
    """
    labelled = _labelled(activations)
    axes = [choice(a, "axis", AXES) for a in axes]
    seeds = [positive_int(s, "seed", minimum=0) for s in seeds]
    levels = [real(v, "noise level", minimum=0.0) for v in noise_levels]
    if not (axes and seeds and levels):
        raise InputError("the ablation needs at least one axis, one seed and one noise level")
    workers = positive_int(workers, "workers")
    opts = {"hidden": positive_int(hidden, "hidden"), "epochs": positive_int(epochs, "epochs"),
            "inputs": choice(inputs, "input mode", INPUT_MODES), "ratios": tuple(ratios), **options}
    dividerand(trajectories.n_uavs, ratios, 0)  # refuse a bad split before any work starts
    for a in axes:
        _reference_targets(trajectories, reference, a, opts["inputs"])
    tasks = [(label, act, a, s, v, dataset, opts) for a in axes for v in levels
             for label, act in labelled.items() for s in seeds]
    rows = []
    try:
        if workers == 1 or len(tasks) == 1:
            _worker_init(trajectories, reference)
            for task in tasks:
                rows.extend(_task(task))
        else:
            import concurrent.futures as cf
            import multiprocessing as mp

            with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                        initializer=_worker_init, initargs=(trajectories, reference)) as pool:
                for result in pool.map(_task, tasks, chunksize=1):
                    rows.extend(result)
    finally:
        _WORKER.clear()
    if baseline:
        for a in axes:
            for v in levels:
                for s in seeds:
                    rows.extend(_linear_rows(trajectories, a, s, v, reference, opts["inputs"], ratios, dataset))
    return pd.DataFrame(rows, columns=list(ABLATION_COLUMNS))


def hyperparameter_sweeps(trajectories, grids, *, axis: str = "x", seeds=range(3), base=None,
                          workers: int = 1, **options) -> pd.DataFrame:
    """One-at-a-time sweeps of AdaptoSwelliGauss's hyperparameters (section 4.1).

    Each value of each swept hyperparameter replaces the paper's value, the
    others kept at ``base`` (default: the paper's 0.14, 0.5, 0.5, 0.25).

    Parameters
    ----------
    trajectories : uavstudy.data.TrajectorySet
    grids : dict
        Hyperparameter name (``alpha``, ``beta``, ``scale``, ``shift``) -> values.
    axis : {'x', 'y', 'z'}
    seeds : iterable of int
    base : dict, optional
        The values of the hyperparameters not swept.
    workers, **options
        As for :func:`run_ablation`.

    Returns
    -------
    pandas.DataFrame
        As :func:`run_ablation` (no baseline), plus ``parameter`` and ``value``;
        the ``activation`` column reads e.g. ``'alpha=0.14'``.
    """
    base = dict(HYPERPARAMETERS if base is None else base)
    bad = sorted(set(base) - set(HYPERPARAMETERS)) + sorted(set(grids) - set(HYPERPARAMETERS))
    if bad:
        raise InputError(f"unknown hyperparameter(s) {', '.join(bad)}; valid: {', '.join(HYPERPARAMETERS)}")
    if not grids:
        raise InputError("the sweep needs at least one hyperparameter with values")
    labelled, what = {}, {}
    for parameter, values in grids.items():
        values = [real(v, f"{parameter} value") for v in values]
        if not values:
            raise InputError(f"the sweep of {parameter} has no values")
        for v in values:
            label = f"{parameter}={v:g}"
            labelled[label] = AdaptoSwelliGauss(**{**base, parameter: v})
            what[label] = (parameter, v)
    df = run_ablation(trajectories, labelled, axes=(axis,), seeds=seeds, baseline=False, workers=workers,
                      **options)
    df["parameter"] = df["activation"].map(lambda s: what[s][0])
    df["value"] = df["activation"].map(lambda s: what[s][1])
    return df


# --- summaries ----------------------------------------------------------------------------------
def ablation_summary(results: pd.DataFrame, by=("activation",), split: str = "test") -> pd.DataFrame:
    """Median, minimum and maximum over seeds of every metric, grouped by ``by``.

    The columns match :func:`uavstudy.prediction.experiments.summary_table`,
    so :func:`uavstudy.prediction.format_summary` formats them.

    Parameters
    ----------
    results : pandas.DataFrame
        From :func:`run_ablation` or :func:`hyperparameter_sweeps`.
    by : sequence of str
        Grouping columns, in the order of first appearance.
    split : {'train', 'val', 'test', 'test_clean'}

    Returns
    -------
    pandas.DataFrame
        Index ``by``; ``<metric>_median``, ``<metric>_min``, ``<metric>_max``,
        ``seeds``, ``epochs_median``.
    """
    split = choice(split, "split", (*SPLITS, CLEAN_TEST))
    by = list(by)
    missing = [c for c in by if c not in results.columns]
    if missing:
        raise InputError(f"unknown grouping column(s) {', '.join(missing)}; valid: {', '.join(results.columns)}")
    sub = results[results["split"] == split]
    if sub.empty:
        raise InputError(f"no results for split {split!r}")
    return aggregate_over_seeds(sub, by)


def noise_table(results: pd.DataFrame, metric: str = "mse", split: str = CLEAN_TEST) -> pd.DataFrame:
    """Median ``metric`` over seeds, one row per noise level, one column per activation."""
    metric = choice(metric, "metric", METRICS)
    s = ablation_summary(results, by=("noise", "activation"), split=split)
    return s[f"{metric}_median"].unstack("activation")[list(dict.fromkeys(results["activation"]))]


# --- the clean reference of the flight data -----------------------------------------------------
def noise_free_flight(flight):
    """The routes of a ``flight`` set flown again without wind gusts and sensor noise.

    SPEC section 1: the ``flight`` positions carry the gusts and the sensor
    noise on top of what the waypoints determine; this is that deterministic
    part, the clean reference for :func:`train_activation`. Regenerated from
    the set's metadata (seed, ranges, flight parameters) with
    ``wind_gust = 0`` and ``sensor_noise = 0``; the waypoints are checked to be
    the same.

    Parameters
    ----------
    flight : uavstudy.data.TrajectorySet
        Made by ``generate_swarm(..., generator="flight")``.

    Returns
    -------
    uavstudy.data.TrajectorySet
    """
    from ..data import generate_swarm

    meta = dict(flight.metadata or {})
    if meta.get("generator") != "flight":
        raise InputError(f"noise_free_flight needs a set made by the flight generator, got generator "
                         f"{meta.get('generator')!r}")
    params = {**meta.get("flight", {}), "wind_gust": 0.0, "sensor_noise": 0.0}
    calm = generate_swarm(int(meta["n_uavs"]), seed=int(meta["seed"]), generator="flight",
                          start_range=tuple(meta["start_range"]),
                          destination_range=tuple(meta["destination_range"]),
                          altitude_range=tuple(meta["altitude_range"]),
                          time_points=tuple(meta["time_points"]), n_samples=int(meta["n_samples"]), **params)
    if not np.array_equal(calm.waypoints, flight.waypoints):
        raise InputError("the flight set's metadata does not reproduce its waypoints")
    return calm


# --- figures ------------------------------------------------------------------------------------
def _plot_branches(ax, f, x, alpha=None, **style):
    y = f(x)
    if alpha is None:
        return ax.plot(x, y, **style)
    lines = []
    for part in (x <= alpha, x > alpha):
        lines += ax.plot(x[part], y[part], **style)
        style.pop("label", None)
    return lines


def plot_functions(activations, x=None, axes=None, labels=None):
    """Each activation and its derivative (dashed), one panel each; a jump drawn as a gap.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    x = np.linspace(-4.0, 4.0, 1601) if x is None else np.asarray(x, dtype=float)
    acts = _labelled(activations)
    labels = labels or {}
    if axes is None:
        fig, axes = plt.subplots(1, len(acts), figsize=(2.9 * len(acts), 2.6), squeeze=False,
                                 constrained_layout=True, sharey=True)
    else:
        fig = np.ravel(axes)[0].figure
    for ax, (name, f) in zip(np.ravel(axes), acts.items()):
        alpha = getattr(f, "alpha", None)
        _plot_branches(ax, f, x, alpha, color="C0", label="f(x)")
        yd = f.derivative(x)
        if alpha is None:
            ax.plot(x, yd, color="C1", ls="--", label="f'(x)")
        else:
            for part in (x <= alpha, x > alpha):
                ax.plot(x[part], yd[part], color="C1", ls="--", label="f'(x)" if part[0] else None)
            ax.axvline(alpha, color="0.7", lw=0.8)
        ax.axhline(0, color="0.85", lw=0.8, zorder=0)
        ax.set_title(labels.get(name, name), fontsize=9)
        ax.set_xlabel("x", fontsize=8)
        ax.tick_params(labelsize=8)
    np.ravel(axes)[0].legend(fontsize=8, loc="upper left")
    return fig


def plot_sweeps(summary: pd.DataFrame, paper=HYPERPARAMETERS, metric: str = "mse", axes=None):
    """One panel per hyperparameter: median test ``metric`` (min-max bars) against its value.

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`ablation_summary` of :func:`hyperparameter_sweeps` grouped by
        ``("parameter", "value")``.
    paper : dict
        The paper's values, marked by a vertical line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    parameters = list(dict.fromkeys(summary.index.get_level_values("parameter")))
    if axes is None:
        fig, axes = plt.subplots(1, len(parameters), figsize=(3.3 * len(parameters), 2.9), squeeze=False,
                                 constrained_layout=True, sharey=True)
    else:
        fig = np.ravel(axes)[0].figure
    for ax, p in zip(np.ravel(axes), parameters):
        s = summary.xs(p, level="parameter").sort_index()
        v = s.index.to_numpy(dtype=float)
        med = s[f"{metric}_median"].to_numpy()
        ax.errorbar(v, med, yerr=[med - s[f"{metric}_min"].to_numpy(), s[f"{metric}_max"].to_numpy() - med],
                    fmt="o-", color="C0", ms=4, capsize=2)
        if p in paper:
            ax.axvline(paper[p], color="C3", ls=":", label=f"paper: {paper[p]:g}")
            ax.legend(fontsize=8)
        ax.set_yscale("log")
        ax.set_xlabel(p)
        ax.set_title(f"sweep of {p}", fontsize=9)
    np.ravel(axes)[0].set_ylabel("test MSE (m$^2$)" if metric == "mse" else f"test {metric}")
    return fig


def plot_variants_on_matrix(n, variants=CODED_VARIANTS, shown_index: int = 40, labels=None):
    """What each coded variant computes on a net-input matrix ``n`` (neurons x samples).

    Top row: output against net input for every element, the paper's formula
    in grey. Bottom: the index variant's output against the element's linear
    index (column-major, 1-based) for the first ``shown_index`` elements,
    beside the formula's output for the same elements. ``labels`` maps
    variant names to panel titles.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    n = finite_array(n, "net-input matrix", ndim=2)
    names = list(variants)
    formula = AdaptoSwelliGauss()
    x = np.linspace(n.min(), n.max(), 801)
    fig = plt.figure(figsize=(3.0 * len(names), 5.6), constrained_layout=True)
    grid = fig.add_gridspec(2, len(names))
    flat = n.ravel(order="F")
    for k, name in enumerate(names):
        ax = fig.add_subplot(grid[0, k])
        f = get_activation(name)
        a = f.forward(n, derivative=False)[0].ravel(order="F")
        _plot_branches(ax, formula, x, formula.alpha, color="0.6", lw=1)
        ax.plot(flat, a, ".", ms=1.5, color="C0")
        if f.threshold == "median":  # MATLAB median(median(n)): over neurons, then samples
            ax.axvline(float(np.median(np.median(n, axis=0))), color="C3", ls=":", lw=1)
        ax.set_title((labels or {}).get(name, name), fontsize=9)
        ax.set_xlabel("net input", fontsize=8)
        ax.tick_params(labelsize=8)
    ax = fig.add_subplot(grid[1, :])
    idx = np.arange(1, shown_index + 1)
    index_variant = get_activation("adaptoswelligauss_index")
    ax.plot(idx, index_variant.forward(n, derivative=False)[0].ravel(order="F")[:shown_index], "o-", ms=3,
            label="adaptoswelligauss_index")
    ax.plot(idx, formula.forward(n, derivative=False)[0].ravel(order="F")[:shown_index], "s", ms=3,
            mfc="none", label="formula (value)")
    ax.plot(idx, np.where(flat[:shown_index] <= formula.alpha, flat[:shown_index], 0.0), "x", ms=4,
            color="C3", label="x if x <= alpha else 0")
    ax.set_xlabel("linear index i of the element (column-major, 1-based)")
    ax.set_ylabel("output")
    ax.legend(fontsize=8, ncol=3)
    return fig
