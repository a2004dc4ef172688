"""``uavstudy train`` and ``uavstudy compare``: chapter 2 from the command line."""
from __future__ import annotations

from pathlib import Path

from .._checks import InputError, positive_int
from ._common import add_json_flag, emit_json, int_arg

_DEFAULT_SPLIT = "0.7,0.15,0.15"


def _split_arg(text: str):
    import argparse

    try:
        parts = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers TRAIN,VAL,TEST, got {text!r}") from None
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected three numbers TRAIN,VAL,TEST, got {text!r}")
    return parts


def _list_arg(valid):
    import argparse

    def parse(text: str):
        items = [p.strip() for p in text.split(",") if p.strip()]
        bad = [p for p in items if p not in valid]
        if bad or not items:
            raise argparse.ArgumentTypeError(
                f"unknown {', '.join(map(repr, bad)) or 'empty list'}; valid: {', '.join(valid)}")
        return items
    return parse


def register(sub) -> None:
    """Add the prediction commands to the ``uavstudy`` parser."""
    from ..prediction.activations import ACTIVATIONS, activation_names
    from ..prediction.network import INPUT_MODES

    names = activation_names()

    def common(p):
        p.add_argument("--data", required=True, metavar="PATH",
                       help="trajectory file: .npz, .csv or the authors' .mat layout")
        p.add_argument("--hidden", type=int_arg, default=15, metavar="N",
                       help="hidden neurons, >= 1 (default: 15, the paper's)")
        p.add_argument("--epochs", type=int_arg, default=1000, metavar="N",
                       help="maximum Levenberg-Marquardt epochs, >= 1 (default: 1000)")
        p.add_argument("--inputs", choices=INPUT_MODES, default="axis",
                       help="axis: that axis's start, intermediate and destination; all: the "
                            "nine waypoint coordinates (default: axis)")
        p.add_argument("--split", type=_split_arg, default=_split_arg(_DEFAULT_SPLIT),
                       metavar="TRAIN,VAL,TEST",
                       help=f"dividerand ratios; every set must get >= 1 UAV (default: {_DEFAULT_SPLIT})")

    p = sub.add_parser(
        "train", help="train one axis's network and report its test metrics",
        description="Train the network of one axis (inputs: that axis's start, intermediate and "
                    "destination; 201 linear outputs) with MATLAB trainlm's Levenberg-Marquardt "
                    "and defaults, on a seeded 70/15/15 dividerand split, and report MSE, RMSE, "
                    "MAE, MAPE and SMAPE on the test UAVs, in metres (paper, section 4.1). "
                    "MAPE and SMAPE leave out terms whose denominator is 0.")
    common(p)
    p.add_argument("--axis", required=True, choices=("x", "y", "z"), help="the axis to predict")
    p.add_argument("--activation", required=True, choices=names, metavar="NAME",
                   help="hidden-layer activation: " + ", ".join(names))
    p.add_argument("--seed", type=int_arg, default=0, metavar="S",
                   help="seed of the division and the initial weights, >= 0 (default: 0)")
    add_json_flag(p)
    p.set_defaults(func=_train)

    c = sub.add_parser(
        "compare", help="train every (axis, activation, seed) and write a results table",
        description="Run the activation comparison of chapter 2 (the paper's Tables 5-7): every "
                    "axis and activation over seeds 0 .. SEEDS-1, plus a linear least-squares "
                    "baseline on the same splits, into a tidy CSV (one row per axis, activation, "
                    "seed and split; metrics in metres). The file is written atomically, once "
                    "every training has finished. A progress bar goes to standard error.")
    common(c)
    c.add_argument("--seeds", type=int_arg, default=5, metavar="N",
                   help="number of seeds, >= 1; seeds 0 .. N-1 (default: 5)")
    c.add_argument("--out", required=True, metavar="PATH",
                   help="output CSV file; its folder must exist")
    c.add_argument("--axes", type=_list_arg(("x", "y", "z")), default=["x", "y", "z"],
                   metavar="LIST", help="comma-separated axes (default: x,y,z)")
    c.add_argument("--activations", type=_list_arg(names), default=list(ACTIVATIONS), metavar="LIST",
                   help="comma-separated activations (default: the paper's eight: "
                        + ",".join(ACTIVATIONS) + ")")
    c.add_argument("--workers", type=int_arg, default=1, metavar="N",
                   help="processes to train in, >= 1; results do not depend on it (default: 1)")
    c.add_argument("--no-progress", action="store_true", help="do not show the progress bar")
    add_json_flag(c)
    c.set_defaults(func=_compare)


def _check_common(args) -> None:
    positive_int(args.hidden, "hidden")
    positive_int(args.epochs, "epochs")


def _load(path):
    from ..data.trajectory_set import load_trajectories

    return load_trajectories(path)


def _train(args) -> int:
    from ..prediction.experiments import train_axis

    _check_common(args)
    seed = positive_int(args.seed, "seed", minimum=0)
    data = _load(args.data)
    run = train_axis(data, args.axis, args.activation, seed=seed, hidden=args.hidden,
                     epochs=args.epochs, inputs=args.inputs, ratios=args.split)
    m = run.metrics["test"]
    record = {
        "data": str(args.data), "axis": args.axis, "activation": args.activation, "seed": seed,
        "hidden": args.hidden, "inputs": args.inputs, "n_parameters": run.network.n_parameters,
        "split": {"train": int(run.split[0].size), "val": int(run.split[1].size),
                  "test": int(run.split[2].size)},
        "metrics": {k: m[k] for k in ("mse", "rmse", "mae", "mape", "smape")},
        "left_out": {"mape": m["mape_left_out"], "smape": m["smape_left_out"], "of": m["n"]},
        "epochs": run.record.epochs, "best_epoch": run.record.best_epoch,
        "stop_reason": run.record.stop_reason, "seconds": run.record.seconds,
    }
    if args.json:
        emit_json(record)
        return 0
    print(f"{args.axis} axis, {args.activation}, {args.hidden} hidden, seed {seed}: "
          f"{run.network.n_parameters} parameters, {record['split']['train']}/"
          f"{record['split']['val']}/{record['split']['test']} UAVs")
    print(f"  stopped after {run.record.epochs} epochs ({run.record.stop_reason}); best epoch "
          f"{run.record.best_epoch}; {run.record.seconds:.2f} s")
    print(f"  test MSE   {m['mse']:.3e} m^2")
    print(f"  test RMSE  {m['rmse']:.3e} m")
    print(f"  test MAE   {m['mae']:.3e} m")
    print(f"  test MAPE  {m['mape']:.4g} %  ({m['mape_left_out']} of {m['n']} terms left out: target 0)")
    print(f"  test SMAPE {m['smape']:.4g} %  ({m['smape_left_out']} of {m['n']} terms left out: 0/0)")
    return 0


def _compare(args) -> int:
    from .._io import atomic_path
    from ..prediction.experiments import run_grid
    from ..prediction.network import dividerand

    _check_common(args)
    seeds = positive_int(args.seeds, "seeds")
    workers = positive_int(args.workers, "workers")
    out = Path(args.out)
    if not out.parent.is_dir():
        raise InputError(f"output folder {str(out.parent)!r} does not exist")
    if out.is_dir():
        raise InputError(f"--out {str(out)!r} is a folder; give a file name")
    data = _load(args.data)
    dividerand(data.n_uavs, args.split, 0)
    table = run_grid(data, axes=args.axes, activations=args.activations, seeds=range(seeds),
                     hidden=args.hidden, epochs=args.epochs, inputs=args.inputs, ratios=args.split,
                     dataset=Path(args.data).stem, workers=workers, progress=not args.no_progress)
    with atomic_path(out, suffix=".csv") as tmp:
        table.to_csv(tmp, index=False, float_format="%.17g")
    if args.json:
        emit_json({"out": str(out), "rows": int(len(table)), "seeds": seeds, "axes": args.axes,
                   "activations": args.activations,
                   "seconds": float(table.drop_duplicates(["axis", "activation", "seed"])["seconds"].sum())})
    else:
        print(f"wrote {len(table)} rows ({len(args.axes)} axes x {len(args.activations)} activations "
              f"+ linear baseline x {seeds} seeds x 3 splits) to {out}")
    return 0
