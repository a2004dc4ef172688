"""Figures of chapters 2 and 3: activations, the network, training curves, comparisons, sweeps.

Every function imports matplotlib only when called, so the rest of
:mod:`uavstudy.prediction` imports without it.
"""
from __future__ import annotations

from typing import Any, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from .._checks import finite_array
from ..paper import ACTIVATION_HYPERPARAMETERS
from .activations import (ADAPTOSWELLIGAUSS_VARIANTS, PAPER_ACTIVATIONS, AdaptoSwelliGauss,
                          get_activation)

__all__ = [
    "ABLATION_LABELS",
    "draw_network",
    "label",
    "plot_activations",
    "plot_functions",
    "plot_metric_comparison",
    "plot_sweeps",
    "plot_training_record",
    "plot_variants_on_matrix",
]

#: Display names of chapter 3's functions (the ablation's parts and the coded variants).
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

_LABELS = {
    "sigmoid": "Sigmoid", "tanh": "Tanh", "relu": "ReLU", "leaky_relu": "Leaky ReLU",
    "swish": "Swish", "maxout": "Maxout", "elliott": "Elliott",
    "adaptoswelligauss": "AdaptoSwelliGauss", "linear": "linear (least squares)",
}


def label(name: str) -> str:
    """The display name of an activation (the paper's spelling, Elliott with two t)."""
    return _LABELS.get(name, name)


def plot_activations(names: Iterable[str] = PAPER_ACTIVATIONS, x: Any = None,
                     maxout_pieces: Sequence[Sequence[float]] = ((1.0, 0.0), (-0.5, 0.0)),
                     axes: Any = None) -> Any:
    """Each activation and its derivative on one small panel (paper, sections 3.1-3.2).

    Maxout is a layer, not a function of one net input: it is drawn for one
    unit whose ``k = 2`` pieces are ``w x + b`` with ``maxout_pieces``.
    AdaptoSwelliGauss is drawn branch by branch, with its jump at ``alpha``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    x = np.linspace(-4.0, 4.0, 801) if x is None else np.asarray(x, dtype=float)
    names = list(names)
    if axes is None:
        cols = 4
        rows = -(-len(names) // cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 2.4 * rows), squeeze=False,
                                 constrained_layout=True)
    else:
        fig = np.ravel(axes)[0].figure
    flat = np.ravel(axes)
    for ax, name in zip(flat, names):
        act = get_activation(name)
        if name == "maxout":
            w = np.array([p[0] for p in maxout_pieces])[:, None]
            b = np.array([p[1] for p in maxout_pieces])[:, None]
            pieces = w * x[None, :] + b
            y = act(pieces)
            dy = (act.derivative(pieces) * w).sum(axis=0)
            for k in range(pieces.shape[0]):
                ax.plot(x, pieces[k], lw=0.8, ls=":", color="0.5")
        else:
            y, dy = act(x), act.derivative(x)
        if name.startswith("adaptoswelligauss"):
            alpha = getattr(act, "alpha")
            for part in (x <= alpha, x > alpha):
                ax.plot(x[part], y[part], color="C0")
                ax.plot(x[part], dy[part], color="C1", ls="--")
            ax.axvline(alpha, color="0.7", lw=0.8)
        else:
            ax.plot(x, y, color="C0", label="f(x)")
            ax.plot(x, dy, color="C1", ls="--", label="f'(x)")
        ax.axhline(0, color="0.85", lw=0.8, zorder=0)
        ax.set_title(label(name), fontsize=10)
        ax.set_xlabel("x", fontsize=8)
        ax.tick_params(labelsize=8)
    for ax in flat[len(names):]:
        ax.set_visible(False)
    flat[0].legend(fontsize=8, loc="upper left")
    return fig


def draw_network(n_inputs: int = 3, hidden: int = 15, n_outputs: int = 201,
                 activation: str = "activation",
                 input_labels: Sequence[str] = ("start", "intermediate", "destination"),
                 shown_outputs: int = 9, ax: Any = None) -> Any:
    """The architecture of the paper's Figure 1: inputs, one hidden layer, 201 linear outputs.

    Drawn from the sizes of the network (e.g. ``net.input_keep.size``,
    ``net.hidden``, ``net.n_outputs``); only ``shown_outputs`` of the outputs
    are drawn, with an ellipsis for the others.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
    else:
        fig = ax.figure
    shown = min(n_outputs, shown_outputs)
    top = shown // 2
    out_idx = list(range(top)) + list(range(n_outputs - (shown - top), n_outputs))
    xs = (0.0, 1.0, 2.0)

    def ys(n: int, gap_at: Optional[int] = None) -> np.ndarray:
        y = np.linspace(1.0, 0.0, n + (1 if gap_at is not None else 0))
        return np.delete(y, gap_at) if gap_at is not None else y

    pos = [ys(n_inputs), ys(hidden), ys(shown, top if shown < n_outputs else None)]
    for k in range(2):  # every connection, input -> hidden -> output
        for a in pos[k]:
            for b in pos[k + 1]:
                ax.plot([xs[k], xs[k + 1]], [a, b], color="0.8", lw=0.4, zorder=1)
    colours = ("C2", "C0", "C3")
    for x, y, c in zip(xs, pos, colours):
        ax.scatter(np.full(len(y), x), y, s=120, color=c, edgecolor="k", linewidth=0.6, zorder=3)
    names = list(input_labels)[:n_inputs] + [f"input {i + 1}"
                                             for i in range(len(input_labels), n_inputs)]
    for y, text in zip(pos[0], names):
        ax.text(-0.08, y, text, ha="right", va="center", fontsize=9)
    for y, k in zip(pos[2], out_idx):
        ax.text(2.08, y, f"t = {k} s", ha="left", va="center", fontsize=8)
    if shown < n_outputs:
        gap_y = np.linspace(1.0, 0.0, shown + 1)[top]
        ax.text(2.0, gap_y, "...", ha="center", va="center", fontsize=14)
    ax.text(0.0, 1.1, f"input layer\n{n_inputs} values", ha="center", fontsize=9)
    ax.text(1.0, 1.1, f"hidden layer\n{hidden} neurons, {activation}", ha="center", fontsize=9)
    ax.text(2.0, 1.1, f"output layer\n{n_outputs} linear neurons", ha="center", fontsize=9)
    ax.set_xlim(-0.6, 2.5)
    ax.set_ylim(-0.08, 1.25)
    ax.axis("off")
    return fig


def plot_training_record(record: Any, ax: Any = None, title: str = "") -> Any:
    """Training, validation and test MSE per epoch (MATLAB's ``plotperform``).

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.2))
    unit = "m$^2$" if record.error_units == "original" else "normalised"
    for values, name, c in ((record.perf, "train", "C0"), (record.vperf, "validation", "C2"),
                            (record.tperf, "test", "C3")):
        ax.semilogy(record.epoch, values, color=c, label=name, lw=1.2)
    ax.axvline(record.best_epoch, color="0.5", ls=":", lw=1)
    ax.set_xlabel("epoch")
    ax.set_ylabel(f"MSE ({unit})")
    ax.set_title(f"{title}\nbest epoch {record.best_epoch}: {record.stop_reason}", fontsize=9)
    ax.legend(fontsize=8)
    return ax


def plot_metric_comparison(summary: Any, metric: str = "mse", ax: Any = None,
                           title: str = "") -> Any:
    """Our median (bars: min to max over seeds) beside the paper's value, per activation.

    Parameters
    ----------
    summary : pandas.DataFrame
        From :func:`uavstudy.prediction.experiments.summary_table`.
    metric : {'mse', 'smape'}

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.2))
    names = list(summary.index)
    y = np.arange(len(names))
    med = summary[f"{metric}_median"].to_numpy()
    lo = med - summary[f"{metric}_min"].to_numpy()
    hi = summary[f"{metric}_max"].to_numpy() - med
    ax.errorbar(med, y, xerr=[lo, hi], fmt="o", color="C0", label="this study (median, min-max)")
    if f"paper_{metric}" in summary:
        ax.plot(summary[f"paper_{metric}"].to_numpy(), y, "s", color="C3", mfc="none",
                label="paper")
    ax.set_yticks(y, [label(n) for n in names], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("test MSE (m$^2$)" if metric == "mse" else "test SMAPE (%)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    return ax


# --- chapter 3 ------------------------------------------------------------------------------------
def _named(activations: Union[Iterable[Any], Mapping[str, Any]]) -> dict:
    if isinstance(activations, Mapping):
        return {k: get_activation(v) for k, v in activations.items()}
    return {(a if isinstance(a, str) else get_activation(a).name): get_activation(a)
            for a in activations}


def _plot_branches(ax: Any, f: Any, x: np.ndarray, alpha: Optional[float] = None,
                   **style: Any) -> list:
    y = f(x)
    if alpha is None:
        return ax.plot(x, y, **style)
    lines = []
    for part in (x <= alpha, x > alpha):
        lines += ax.plot(x[part], y[part], **style)
        style.pop("label", None)
    return lines


def plot_functions(activations: Union[Iterable[Any], Mapping[str, Any]], x: Any = None,
                   axes: Any = None, labels: Optional[Mapping[str, str]] = None) -> Any:
    """Each activation and its derivative (dashed), one panel each; a jump drawn as a gap.

    Parameters
    ----------
    activations : names / Activations, or dict name -> Activation
        Elementwise, of one net input.
    labels : dict, optional
        Panel titles by name (e.g. :data:`ABLATION_LABELS`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    x = np.linspace(-4.0, 4.0, 1601) if x is None else np.asarray(x, dtype=float)
    acts = _named(activations)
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
                ax.plot(x[part], yd[part], color="C1", ls="--",
                        label="f'(x)" if part[0] else None)
            ax.axvline(alpha, color="0.7", lw=0.8)
        ax.axhline(0, color="0.85", lw=0.8, zorder=0)
        ax.set_title(labels.get(name, name), fontsize=9)
        ax.set_xlabel("x", fontsize=8)
        ax.tick_params(labelsize=8)
    np.ravel(axes)[0].legend(fontsize=8, loc="upper left")
    return fig


def plot_sweeps(summary: Any, paper: Mapping[str, float] = ACTIVATION_HYPERPARAMETERS,
                metric: str = "mse", axes: Any = None) -> Any:
    """One panel per hyperparameter: median test ``metric`` (min-max bars) against its value.

    Parameters
    ----------
    summary : pandas.DataFrame
        :func:`~uavstudy.prediction.aggregate_over_seeds` of
        :func:`~uavstudy.prediction.ablation_experiments.hyperparameter_sweeps`,
        grouped by ``("parameter", "value")``.
    paper : dict
        The paper's values, marked by a vertical line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    parameters = list(dict.fromkeys(summary.index.get_level_values("parameter")))
    if axes is None:
        fig, axes = plt.subplots(1, len(parameters), figsize=(3.3 * len(parameters), 2.9),
                                 squeeze=False, constrained_layout=True, sharey=True)
    else:
        fig = np.ravel(axes)[0].figure
    for ax, p in zip(np.ravel(axes), parameters):
        s = summary.xs(p, level="parameter").sort_index()
        v = s.index.to_numpy(dtype=float)
        med = s[f"{metric}_median"].to_numpy()
        ax.errorbar(v, med, yerr=[med - s[f"{metric}_min"].to_numpy(),
                                  s[f"{metric}_max"].to_numpy() - med],
                    fmt="o-", color="C0", ms=4, capsize=2)
        if p in paper:
            ax.axvline(paper[p], color="C3", ls=":", label=f"paper: {paper[p]:g}")
            ax.legend(fontsize=8)
        ax.set_yscale("log")
        ax.set_xlabel(p)
        ax.set_title(f"sweep of {p}", fontsize=9)
    np.ravel(axes)[0].set_ylabel("test MSE (m$^2$)" if metric == "mse" else f"test {metric}")
    return fig


def plot_variants_on_matrix(n: Any, variants: Iterable[str] = tuple(ADAPTOSWELLIGAUSS_VARIANTS),
                            shown_index: int = 40,
                            labels: Optional[Mapping[str, str]] = None) -> Any:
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

    n = finite_array(n, "n", ndim=2)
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
        if getattr(f, "threshold", None) == "median":  # median(median(n)): neurons, then samples
            ax.axvline(float(np.median(np.median(n, axis=0))), color="C3", ls=":", lw=1)
        ax.set_title((labels or {}).get(name, name), fontsize=9)
        ax.set_xlabel("net input", fontsize=8)
        ax.tick_params(labelsize=8)
    ax = fig.add_subplot(grid[1, :])
    idx = np.arange(1, shown_index + 1)
    index_variant = get_activation("adaptoswelligauss_index")
    ax.plot(idx, index_variant.forward(n, derivative=False)[0].ravel(order="F")[:shown_index],
            "o-", ms=3, label="adaptoswelligauss_index")
    ax.plot(idx, formula.forward(n, derivative=False)[0].ravel(order="F")[:shown_index], "s",
            ms=3, mfc="none", label="formula (value)")
    ax.plot(idx, np.where(flat[:shown_index] <= formula.alpha, flat[:shown_index], 0.0), "x",
            ms=4, color="C3", label="x if x <= alpha else 0")
    ax.set_xlabel("linear index i of the element (column-major, 1-based)")
    ax.set_ylabel("output")
    ax.legend(fontsize=8, ncol=3)
    return fig
