"""``uavstudy train`` and ``uavstudy compare``: chapter 2 from the command line.

Only argparse and the shared dialect are imported here; the science is
imported by the command functions, so that ``uavstudy --help`` stays fast.
The command functions also take an ``argparse.Namespace`` built in Python,
where ``activation`` may be an :class:`~uavstudy.prediction.Activation`
instance or a name registered with ``register_activation``.
"""
from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from ._common import add_json_flag, emit_json, int_arg, seeds_arg
from ._common import add_force_flag, show_progress, writable_targets

_DEFAULT_SPLIT = "0.7,0.15,0.15"
#: The paper's eight (uavstudy.prediction.PAPER_ACTIVATIONS), spelled out for --help.
_PAPER_EIGHT = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott",
                "adaptoswelligauss")
_INPUT_MODES = ("axis", "all")  # uavstudy.prediction.INPUT_MODES

if TYPE_CHECKING:
    from pathlib import Path


def _split_arg(text: str) -> tuple:
    try:
        parts = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers TRAIN,VAL,TEST, got {text!r}") \
            from None
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected three numbers TRAIN,VAL,TEST, got {text!r}")
    return parts


def _axes_arg(text: str) -> list:
    items = [p.strip() for p in text.split(",") if p.strip()]
    bad = [p for p in items if p not in ("x", "y", "z")]
    if bad or not items:
        raise argparse.ArgumentTypeError(
            f"unknown {', '.join(map(repr, bad)) or 'empty list'}; valid: x, y, z")
    return items


def _names_arg(text: str) -> list:
    items = [p.strip() for p in text.split(",") if p.strip()]
    if not items:
        raise argparse.ArgumentTypeError("expected comma-separated activation names")
    return items


def register(sub: Any) -> None:
    """Add the prediction commands to the ``uavstudy`` parser."""
    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--data", required=True, metavar="PATH",
                       help="trajectory file: .npz, .csv or the authors' .mat layout")
        p.add_argument("--hidden", type=int_arg, default=15, metavar="N",
                       help="hidden neurons, >= 1 (default: 15, the paper's)")
        p.add_argument("--epochs", type=int_arg, default=1000, metavar="N",
                       help="maximum Levenberg-Marquardt epochs, >= 1 (default: 1000)")
        p.add_argument("--inputs", choices=_INPUT_MODES, default="axis",
                       help="axis: that axis's start, intermediate and destination; all: the "
                            "nine waypoint coordinates (default: axis)")
        p.add_argument("--split", type=_split_arg, default=_split_arg(_DEFAULT_SPLIT),
                       metavar="TRAIN,VAL,TEST",
                       help="dividerand ratios; every set must get >= 1 UAV "
                            f"(default: {_DEFAULT_SPLIT})")

    names = ", ".join(_PAPER_EIGHT)
    p = sub.add_parser(
        "train", help="train one axis's network, report its test metrics, keep it",
        description="Train the network of one axis (inputs: that axis's start, intermediate and "
                    "destination; 201 linear outputs) with MATLAB trainlm's Levenberg-Marquardt "
                    "and defaults, on a seeded 70/15/15 dividerand split, and report MSE, RMSE, "
                    "MAE, MAPE and SMAPE on the test UAVs, in metres (paper, section 4.1). "
                    "MAPE and SMAPE leave out targets below 1e-9 m (zero up to rounding) and "
                    "count them; SMAPE with those terms is reported beside. --out keeps the "
                    "trained network (uavstudy.prediction.Network.load reads it).")
    common(p)
    p.add_argument("--axis", required=True, choices=("x", "y", "z"), help="the axis to predict")
    p.add_argument("--activation", required=True, metavar="NAME",
                   help=f"hidden-layer activation: one of the paper's eight ({names}), "
                        "AdaptoSwelliGauss's coded variants and parts, or a registered name")
    p.add_argument("--seed", type=int_arg, default=0, metavar="S",
                   help="seed of the division and the initial weights, >= 0 (default: 0)")
    p.add_argument("--out", metavar="FILE", default=None,
                   help="write the trained network to FILE (.npz), atomically; its folder "
                        "must exist")
    add_force_flag(p, "--out")
    add_json_flag(p)
    p.set_defaults(func=_train)

    c = sub.add_parser(
        "compare", help="train every (axis, activation, seed) and write a results table",
        description="Run the activation comparison of chapter 2 (the paper's Tables 5-7): every "
                    "axis and activation over the seeds, plus a linear least-squares baseline "
                    "on the same splits, into a tidy CSV (one row per axis, activation, seed "
                    "and split; metrics in metres). The file is written atomically, once every "
                    "training has finished. A progress bar goes to standard error on a "
                    "terminal.")
    common(c)
    c.add_argument("--seeds", type=seeds_arg, default=list(range(5)), metavar="SEEDS",
                   help="seeds as START:STOP (STOP excluded) or a list such as 3,7 (default: "
                        "0:5); a bare integer N, the old count, means 0:N")
    c.add_argument("--out", required=True, metavar="FILE",
                   help="output CSV file; its folder must exist")
    add_force_flag(c, "--out")
    c.add_argument("--axes", type=_axes_arg, default=["x", "y", "z"],
                   metavar="LIST", help="comma-separated axes (default: x,y,z)")
    c.add_argument("--activations", type=_names_arg, default=list(_PAPER_EIGHT), metavar="LIST",
                   help=f"comma-separated activation names (default: the paper's eight: "
                        f"{','.join(_PAPER_EIGHT)})")
    c.add_argument("--workers", type=int_arg, default=1, metavar="N",
                   help="processes to train in, >= 1; results do not depend on it (default: 1)")
    c.add_argument("--no-progress", dest="progress", action="store_false",
                   help="do not show the progress bar")
    add_json_flag(c)
    c.set_defaults(func=_compare)


def _check_common(args: argparse.Namespace) -> None:
    from .._checks import positive_int

    positive_int(args.hidden, "--hidden")
    positive_int(args.epochs, "--epochs")


def _activation(value: Any, flag: str) -> Any:
    """The activation a flag names, refused with the flag's name."""
    from .._checks import InputError
    from ..prediction import activation_names, get_activation

    if isinstance(value, str) and value not in activation_names():
        raise InputError(f"unknown {flag} {value!r}; valid: {', '.join(activation_names())}")
    return get_activation(value)


def _out_file(path: Any, force: bool) -> Path:
    """``--out``, checked before any training: refused if it exists, unless ``--force``."""
    return writable_targets([path], "--out", force)[0]


def _flagged(flag: str, call: Any, *a: Any, **kw: Any) -> Any:
    """Run ``call``; an InputError it raises is prefixed with the flag the user typed."""
    from .._checks import InputError

    try:
        return call(*a, **kw)
    except InputError as exc:
        raise InputError(f"{flag}: {exc}") from None


def _load(path: Any) -> Any:
    from ..data.trajectory_set import load_trajectories

    return load_trajectories(path)


def _check_request(args: argparse.Namespace, data: Any, workers: int = 1) -> None:
    from ..prediction.levenberg_marquardt import check_training_memory
    from ..prediction.network import dividerand

    train, *_ = _flagged("--split", dividerand, data.n_uavs, args.split, 0)
    check_training_memory(args.hidden, 3 if args.inputs == "axis" else 9, data.n_samples,
                          train.size, data.n_uavs, workers=workers, name="--hidden")


def _train(args: argparse.Namespace) -> int:
    from .._checks import positive_int
    from ..prediction.training import train_axis

    _check_common(args)
    seed = positive_int(args.seed, "--seed", minimum=0)
    _activation(args.activation, "--activation")
    out = _out_file(args.out, args.force) if args.out is not None else None
    data = _load(args.data)
    _check_request(args, data)
    run = train_axis(data, args.axis, args.activation, seed=seed, hidden=args.hidden,
                     epochs=args.epochs, inputs=args.inputs, ratios=args.split)
    if out is not None:
        run.network.save(out)
    label = run.activation
    record = {"data": str(args.data), **run.summary(), "out": None if out is None else str(out)}
    if args.json:
        emit_json(record)
        return 0
    m = run.metrics["test"]
    n_tr, n_va, n_te = (record[f"n_{s}_uavs"] for s in ("train", "val", "test"))
    print(f"{args.axis} axis, {label}, {args.hidden} hidden, seed {seed}: "
          f"{run.network.n_parameters} parameters, {n_tr}/{n_va}/{n_te} UAVs")
    print(f"  stopped after {run.record.epochs} epochs ({run.record.stop_reason}); best epoch "
          f"{run.record.best_epoch}; {run.record.seconds:.2f} s")
    print(f"  test MSE   {m['mse']:.3e} m^2")
    print(f"  test RMSE  {m['rmse']:.3e} m")
    print(f"  test MAE   {m['mae']:.3e} m")
    print(f"  test MAPE  {m['mape']:.4g} %  ({m['mape_left_out']} of {m['n']} terms left out: "
          "|target| < 1e-9 m)")
    print(f"  test SMAPE {m['smape']:.4g} %  ({m['smape_left_out']} of {m['n']} terms left "
          f"out; {m['smape_with_near_zero']:.4g} % with them)")
    if out is not None:
        print(f"  network written to {out}")
    return 0


def _compare(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .._checks import positive_int
    from .._io import atomic_path
    from ..studies import compare_activations

    _check_common(args)
    workers = positive_int(args.workers, "--workers")
    resolved = [(a, _activation(a, "--activations")) for a in args.activations]
    acts = {(a if isinstance(a, str) else act.name): act for a, act in resolved}
    out = _out_file(args.out, args.force)
    data = _load(args.data)
    _check_request(args, data, workers)
    table = compare_activations(data, axes=args.axes, activations=acts, seeds=args.seeds,
                                hidden=args.hidden, epochs=args.epochs, inputs=args.inputs,
                                ratios=args.split, dataset=Path(args.data).stem,
                                workers=workers, progress=show_progress(args))
    with atomic_path(out, suffix=".csv") as tmp:
        table.to_csv(tmp, index=False, float_format="%.17g")
    trainings = table[table["activation"] != "linear"].drop_duplicates(
        ["axis", "activation", "seed"])
    if args.json:
        emit_json({"out": str(out), "n_rows": int(len(table)), "seeds": list(args.seeds),
                   "axes": list(args.axes), "activations": list(acts),
                   "n_trainings": int(len(trainings)),
                   "seconds": float(trainings["seconds"].sum())})
    else:
        print(f"wrote {len(table)} rows ({len(args.axes)} axes x {len(acts)} activations "
              f"+ linear baseline x {len(args.seeds)} seeds x 3 splits) to {out}")
    return 0
