"""Figures of chapter 2: the activations, the network, training curves, the comparison.

Plot helpers live beside the science they draw; the rest of
:mod:`uavstudy.prediction` imports without matplotlib.
"""
from __future__ import annotations

import numpy as np

from .activations import ACTIVATIONS, get_activation

__all__ = [
    "draw_network",
    "plot_activations",
    "plot_metric_comparison",
    "plot_training_record",
]

_LABELS = {
    "sigmoid": "Sigmoid", "tanh": "Tanh", "relu": "ReLU", "leaky_relu": "Leaky ReLU",
    "swish": "Swish", "maxout": "Maxout", "elliott": "Elliott",
    "adaptoswelligauss": "AdaptoSwelliGauss", "linear": "linear (least squares)",
}


def label(name: str) -> str:
    """The display name of an activation (the paper's spelling, Elliott with two t)."""
    return _LABELS.get(name, name)


def plot_activations(names=ACTIVATIONS, x=None, maxout_pieces=((1.0, 0.0), (-0.5, 0.0)), axes=None):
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
            alpha = act.alpha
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


def draw_network(n_inputs: int = 3, hidden: int = 15, n_outputs: int = 201, activation: str = "activation",
                 input_labels=("start", "intermediate", "destination"), shown_outputs: int = 9, ax=None):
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
    layers = [list(range(n_inputs)), list(range(hidden)), out_idx]
    xs = (0.0, 1.0, 2.0)

    def ys(n, gap_at=None):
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
    for y, text in zip(pos[0], list(input_labels)[:n_inputs] + [f"input {i + 1}" for i in range(len(input_labels), n_inputs)]):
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


def plot_training_record(record, ax=None, title: str = ""):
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


def plot_metric_comparison(summary, metric: str = "mse", ax=None, title: str = ""):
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
        ax.plot(summary[f"paper_{metric}"].to_numpy(), y, "s", color="C3", mfc="none", label="paper")
    ax.set_yticks(y, [label(n) for n in names], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("test MSE (m$^2$)" if metric == "mse" else "test SMAPE (%)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    return ax
