"""``uavstudy nonlinear``: chapter 10's task and comparison from the command line.

Beyond the paper. Only argparse and the shared dialect are imported here;
the science is imported when the command runs, so that ``uavstudy --help``
stays fast.
"""
from __future__ import annotations

import argparse
from typing import Any

from ._common import add_force_flag, add_json_flag, emit_json, int_arg, seeds_arg
from ._common import show_progress, writable_targets

TASK_FILE = "nonlinear_task.npz"          # uavstudy.prediction.nonlinear_task.TASK_FILE
RECORD_FILE = "nonlinear_prediction.csv"  # the comparison's record, as chapter 10's
#: The baselines (uavstudy.prediction.nonlinear_models.BASELINES), spelled out for --help.
_BASELINES = ("linear", "poly2", "poly3", "kernel_ridge", "gp", "mlp_adam")


def _list_arg(text: str) -> list:
    items = [p.strip() for p in text.split(",") if p.strip()]
    if not items:
        raise argparse.ArgumentTypeError("expected a comma-separated list of names")
    return items


def _number_arg(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None


def _split_arg(text: str) -> tuple:
    try:
        parts = tuple(float(p) for p in text.split(","))
    except ValueError:
        parts = ()
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected three numbers TRAIN,VAL,TEST, got {text!r}")
    return parts


def register(sub: Any) -> None:
    """Add the ``nonlinear`` command to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "nonlinear", help="a prediction task that is not linear: fly it, compare the models",
        description="Beyond the paper (chapter 10). Fly chapter 1's flight swarm with each route "
                    "squeezed into --duration seconds (waypoint times 0, T/2, T; 201 samples), "
                    "so that the speed limits bind, and write the task (inputs: the five free "
                    "waypoint numbers; outputs: the 201 x positions; one split per seed; "
                    "repeated flights for the noise floor) to DIR/" + TASK_FILE + ". Then fit "
                    "the paper's network with each activation (Levenberg-Marquardt, trainlm's "
                    "defaults) and the baselines on every seed's split and write one row per "
                    "model, activation and seed to DIR/" + RECORD_FILE + ", the columns of the "
                    "chapter's record. Existing files are refused unless --force.")
    p.add_argument("--duration", required=True, type=_number_arg, metavar="T",
                   help="flight duration, s: a multiple of 4 at which not every path is "
                        "saturated (chapter 10 chooses T by its rule)")
    p.add_argument("--seeds", required=True, type=seeds_arg, metavar="SEEDS",
                   help="training seeds as START:STOP (STOP excluded) or a list such as 3,7")
    p.add_argument("--out-dir", required=True, metavar="DIR",
                   help=f"existing folder to write {TASK_FILE} and {RECORD_FILE} into")
    p.add_argument("--baselines", type=_list_arg, default=list(_BASELINES), metavar="LIST",
                   help=f"comma-separated baselines (default: all, {','.join(_BASELINES)})")
    p.add_argument("--activations", type=_list_arg, default=None, metavar="LIST",
                   help="comma-separated activations of the network (default: the paper's "
                        "eight)")
    p.add_argument("--no-ablation", dest="ablation", action="store_false",
                   help="leave out chapter 3's variants of AdaptoSwelliGauss")
    p.add_argument("--no-per-axis", dest="per_axis", action="store_false",
                   help="leave out the tanh network and the linear map on x's own three inputs")
    p.add_argument("--n-uavs", type=int_arg, default=500, metavar="N",
                   help="UAVs of the swarm (default: 500)")
    p.add_argument("--data-seed", type=int_arg, default=0, metavar="S",
                   help="seed of the swarm: waypoints, gusts and noise (default: 0)")
    p.add_argument("--repeats", type=int_arg, default=3, metavar="R",
                   help="repeated flights per UAV for the noise floor, >= 2 (default: 3)")
    p.add_argument("--split", type=_split_arg, default=(0.7, 0.15, 0.15),
                   metavar="TRAIN,VAL,TEST",
                   help="dividerand ratios; every set must get >= 1 UAV (default: "
                        "0.7,0.15,0.15)")
    p.add_argument("--workers", type=int_arg, default=1, metavar="N",
                   help="processes to fit in, >= 1; results do not depend on it (default: 1)")
    p.add_argument("--no-progress", dest="progress", action="store_false",
                   help="do not show the progress bar")
    add_force_flag(p, f"{TASK_FILE} and {RECORD_FILE} in --out-dir")
    add_json_flag(p)
    p.set_defaults(func=_nonlinear)


def _check(args: argparse.Namespace) -> tuple:
    """Every refusal before any flight: the names, the split, the duration, the files."""
    from pathlib import Path

    import numpy as np

    from .._checks import InputError, choice, positive_int
    from ..prediction.network import dividerand
    from ..prediction.nonlinear_models import BASELINES
    from ..prediction.nonlinear_task import check_duration
    from ..data.swarm import sample_waypoints
    from ..studies.nonlinear_cells import activation_of

    for b in args.baselines:
        choice(b, "baseline", BASELINES)
    for a in args.activations or ():
        activation_of(a)
    n = positive_int(args.n_uavs, "--n-uavs")
    seed = positive_int(args.data_seed, "--data-seed", minimum=0)
    positive_int(args.repeats, "--repeats", minimum=2)
    positive_int(args.workers, "--workers")
    try:
        dividerand(n, args.split, 0)
    except InputError as exc:
        raise InputError(f"--split: {exc}") from None
    waypoints = sample_waypoints(n, np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0]))
    try:
        check_duration(args.duration, waypoints)
    except InputError as exc:
        raise InputError(f"--duration: {exc}") from None
    folder = Path(args.out_dir)
    if not folder.is_dir():
        raise InputError(f"--out-dir folder {str(folder)!r} does not exist or is not a folder")
    return tuple(writable_targets([folder / TASK_FILE, folder / RECORD_FILE], "--out-dir",
                                  args.force, folder=folder))


def _nonlinear(args: argparse.Namespace) -> int:
    from ..prediction.nonlinear_task import make_nonlinear_task, write_nonlinear_task
    from ..studies.nonlinear_cells import ABLATION_ACTIVATIONS, nonlinear_comparison
    from ..studies.nonlinear_cells import write_record

    import contextlib
    import os

    task_path, record_path = _check(args)
    task = make_nonlinear_task(args.duration, args.n_uavs, args.seeds,
                               data_seed=args.data_seed, n_repeats=args.repeats,
                               ratios=args.split)
    # the cells read the task from a file; it takes its name once the record is written
    partial = task_path.with_name(f".{task_path.name}.{os.getpid()}.partial.npz")
    try:
        write_nonlinear_task(task, partial.parent, partial.name, manifest=False)
        table = nonlinear_comparison(data=partial, seeds=args.seeds,
                                     baselines=args.baselines, activations=args.activations,
                                     ablation=ABLATION_ACTIVATIONS if args.ablation else (),
                                     per_axis=args.per_axis, workers=args.workers,
                                     progress=show_progress(args), ratios=list(args.split))
        write_record(table, record_path)
        os.replace(partial, task_path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(partial)
    written = task_path
    if args.json:
        emit_json({"task": str(written), "record": str(record_path),
                   "duration_s": task.duration_s, "n_uavs": task.n_uavs,
                   "seeds": list(args.seeds), "noise_floor_m2": task.noise_floor_m2,
                   "n_rows": int(len(table)), "models": sorted(set(table["model"]))})
        return 0
    print(f"T = {task.duration_s:g} s, {task.n_uavs} UAVs, {len(args.seeds)} seeds: noise floor "
          f"{task.noise_floor_m2:.3g} m^2 ({task.repeat_outputs.shape[1]} repeated flights); "
          f"task written to {written}")
    test = table.groupby(["model", "activation"], sort=False)["test_mse_m2"].median()
    for (model, activation), value in test.items():
        label = model if activation == "none" else f"{model} {activation}"
        print(f"  {label:45s} median test MSE {value:.3g} m^2 "
              f"({value / task.noise_floor_m2:.3g} x the floor)")
    print(f"wrote {len(table)} rows to {record_path}")
    return 0
