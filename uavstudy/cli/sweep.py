"""``uavstudy sweep``: a task on every cell of a grid x seeds, resumable, locally or on Dask."""
from __future__ import annotations

import argparse

from ._common import (add_json_flag, emit_json, float_arg, int_arg, seeds_arg,
                      show_progress)

_EXAMPLES = """\
examples:
  uavstudy sweep icdab --seeds 0:20 --grid safe_distance=0.5,2.3 --grid collision_radius=0.5 \\
      --out-dir sweeps/icdab
  uavstudy sweep train --seeds 0:5 --grid activation=sigmoid,swish --grid axis=x,y,z \\
      --out-dir sweeps/train --scheduler tcp://127.0.0.1:8786
  uavstudy sweep icdab --list-keys
"""


def register(sub) -> None:
    """Add ``uavstudy sweep`` to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "sweep", help="run a task on every cell of a grid of parameters and seeds (resumable)",
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EXAMPLES,
        description="Run TASK on every cell of the grid (the cartesian product of the --grid "
                    "values, in the order given) and every seed, and gather one table with a "
                    "row per cell, in grid order then seed order, whatever the workers or the "
                    "order they finish in. With --out-dir each finished cell is kept in "
                    "DIR/cells/, so a rerun computes only the missing or failed cells, and the "
                    "table goes to DIR/results.csv. Rerunning the same task and grid into DIR "
                    "resumes it, which overwrites nothing; a folder that holds another grid "
                    "is refused unless --force. Tasks: icdab (one ICDAB run on the swarm "
                    "generate_swarm(n_uavs, seed, generator, ranges): the safety parameters "
                    "and every run_icdab parameter are keys), icdab_seeds (every figure of "
                    "chapter 4 on one swarm), takeoff_planner (chapter 5: every take-off planner "
                    "on one swarm at one margin), flown_takeoff (chapter 6: a family of "
                    "take-off strategies flown through the flight model), swarm_scaling "
                    "(chapter 7: detection, five take-off strategies and the time of each step "
                    "on one swarm of n_uavs under a range rule, paper or constant_density) and "
                    "train (one network of chapter 2 on the default 500-UAV dataset or --grid "
                    "data=PATH; the seed is the training seed). Exit status: 0 all "
                    "cells done, 1 some failed, 2 bad input or an unreachable scheduler.")
    p.add_argument("task", metavar="TASK",
                   help="icdab, train, icdab_seeds, takeoff_planner, flown_takeoff or "
                        "swarm_scaling (--list-keys shows its keys)")
    p.add_argument("--seeds", type=seeds_arg, default=None, metavar="SEEDS",
                   help="seeds, a range START:STOP (STOP excluded) or a list 3,7; for icdab "
                        "the swarm's seed, for train the training seed")
    p.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2",
                   help="a grid key and its values, separated by commas; repeat for more keys. "
                        "Values are read as JSON numbers, true, false or null where they "
                        "parse, else as text. Keys not given keep their defaults")
    p.add_argument("--out-dir", dest="out_dir", default=None, metavar="DIR",
                   help="sweep folder: cells/<key>.json, manifest.json and results.csv; "
                        "created if absent; a rerun of the same task and grid resumes it, "
                        "reusing its finished cells and overwriting nothing (without it, "
                        "nothing is written and the table is printed as CSV)")
    p.add_argument("--force", action="store_true",
                   help="run into an --out-dir that holds another grid of the same task: its "
                        "cells are kept and reused where they match, and its results.csv is "
                        "replaced by this grid's (without it, such a folder is refused with "
                        "one line and left as it is)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on Dask: 'local' starts a LocalCluster of --workers processes "
                        "(its dashboard address goes to standard error); tcp://host:port "
                        "connects to a running scheduler (pip install -e '.[cluster]'). "
                        "Default: a local process pool")
    p.add_argument("--workers", type=int_arg, default=None, metavar="N",
                   help="processes of the local pool or of --scheduler local, >= 1 "
                        "(default: the CPUs available; 1 runs in this process)")
    p.add_argument("--retries", type=int_arg, default=2, metavar="N",
                   help="times a cell is run again after its worker died, >= 0 (default: 2)")
    p.add_argument("--connect-timeout", type=float_arg, default=10.0, metavar="S",
                   help="seconds to wait for the Dask scheduler, > 0 (default: 10)")
    p.add_argument("--list-keys", action="store_true",
                   help="print the task's grid keys with their defaults, and exit")
    p.add_argument("--no-progress", dest="progress", action="store_false",
                   help="no progress bar")
    add_json_flag(p)
    p.set_defaults(func=_sweep)


def parse_grid(items) -> dict:
    """``['safe_distance=0.5,2.3', 'mode=standard']`` -> ``{'safe_distance': [0.5, 2.3], ...}``.

    Examples
    --------
    >>> parse_grid(["a=1,2.5,true,null,x"])
    {'a': [1, 2.5, True, None, 'x']}
    """
    from .._checks import InputError

    grid = {}
    for item in items:
        key, eq, text = item.partition("=")
        key = key.strip()
        if not eq or not key:
            raise InputError(f"--grid must be KEY=V1,V2,... (e.g. safe_distance=0.5,2.3), "
                             f"got {item!r}")
        if key in grid:
            raise InputError(f"--grid {key} is given twice; give its values once, separated "
                             f"by commas")
        values = [v.strip() for v in text.split(",")]
        if any(not v for v in values):
            raise InputError(f"--grid {key} needs values separated by commas, got {item!r}")
        grid[key] = [_scalar(v) for v in values]
    return grid


def _scalar(text: str):
    import json

    try:
        value = json.loads(text)
    except ValueError:
        return text
    return value if value is None or isinstance(value, (bool, int, float, str)) else text


def _sweep(args) -> int:
    import sys

    from .. import studies  # noqa: F401 - the hook: the study's tasks join the registry
    from .._checks import InputError, positive_int, real
    from ..sweep import get_task, run_grid

    task = get_task(args.task)
    if args.list_keys:
        return _list_keys(task, args)
    if args.seeds is None:
        raise InputError("--seeds is required, e.g. --seeds 0:20 or --seeds 3,7")
    grid = parse_grid(args.grid)
    if args.out_dir is not None:
        _refuse_another_grid(args.out_dir, task, grid or None, args.seeds, args.force)
    workers = None if args.workers is None else positive_int(args.workers, "--workers")
    retries = positive_int(args.retries, "--retries", minimum=0)
    timeout = real(args.connect_timeout, "--connect-timeout", minimum=0.0, strict_minimum=True)
    if args.scheduler is not None and args.scheduler != "local" and workers is not None:
        raise InputError("--workers sizes the local pool or --scheduler local; a running "
                         "scheduler has its own workers")
    try:
        result = run_grid(task, grid or None, args.seeds, scheduler=args.scheduler,
                          workers=workers, store=args.out_dir, progress=show_progress(args),
                          retries=retries, timeout=timeout)
    except KeyboardInterrupt:
        if args.out_dir is not None:
            print(f"uavstudy sweep: the finished cells are kept in {args.out_dir}; run the "
                  f"same command again to compute the rest", file=sys.stderr)
        raise
    if args.json:
        emit_json(result.summary())
    else:
        if result.path is None:
            result.table.to_csv(sys.stdout, index=False)
        where = f"; table {result.path}" if result.path else ""
        print(f"sweep {task.name}: {result.cells} cells: {result.computed} computed, "
              f"{result.reused} reused, {result.failed} failed{where}",
              file=sys.stderr if result.path is None else sys.stdout)
    _report_failures(result)
    return 1 if result.failed else 0


def _refuse_another_grid(folder, task, grid, seeds, force: bool) -> None:
    """A sweep folder holding another grid is refused (one line) unless ``--force``."""
    from .._checks import InputError
    from ..sweep import grid_digest
    from ..sweep.store import held_grid

    held = held_grid(folder)
    if held is not None and held != grid_digest(task, grid, seeds) and not force:
        raise InputError(f"--out-dir {str(folder)!r} holds a sweep of another grid; give "
                         f"another folder, or pass --force to add this grid's cells to it and "
                         f"replace its results.csv (the same grid resumes without --force)")


def _report_failures(result, limit: int = 10) -> None:
    import sys

    rows = result.failures()
    keys = [c for c in result.table.columns if c in _swept(result.table)]
    for _, row in rows.head(limit).iterrows():
        where = ", ".join(f"{k}={row[k]}" for k in keys)
        print(f"uavstudy sweep: failed: seed {row['seed']}{', ' + where if where else ''}: "
              f"{row['error']}", file=sys.stderr)
    if len(rows) > limit:
        print(f"uavstudy sweep: ... and {len(rows) - limit} more failed cells (see the error "
              f"column)", file=sys.stderr)


def _swept(table) -> list:
    """Parameter columns that take more than one value (the keys the grid varies)."""
    out = []
    for c in table.columns:
        if c == "seed":
            break
        if table[c].astype(str).nunique() > 1:
            out.append(c)
    return out


def _list_keys(task, args) -> int:
    from ..sweep import REQUIRED, describe

    defaults = task.defaults()
    if args.json:
        emit_json({"task": task.name,
                   "keys": {k: None if v is REQUIRED else describe(v, k)
                            for k, v in defaults.items()},
                   "required": [k for k, v in defaults.items() if v is REQUIRED]})
        return 0
    print(f"grid keys of task {task.name} ({task.description}):")
    for k, v in defaults.items():
        print(f"  {k} = {'(required)' if v is REQUIRED else repr(v)}")
    return 0
