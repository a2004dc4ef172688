"""The flown acceptance record from the sweep folders that flew it (beyond the paper).

Chapter 6's record, ``data/results/flown_acceptance.csv``, holds every cell the
acceptance search flew (:mod:`.acceptance_search`), whichever folder and
process flew it: one search per envelope, and ICDAB's schedule at margin 0,
may each run in a folder of its own. :func:`record_from_stores` reads every
finished cell of the given folders and makes the record's tidy rows
(:func:`.acceptance_cells.acceptance_rows`); where one margin of one swarm was
flown twice (in the search and again in the confirmation, whose draws include
the search's), the row with more draws is kept, as the search does. A margin
passes only when it was flown on every swarm of the confirmation.

From a shell::

    python -m uavstudy.studies.acceptance_record data/results/flown_acceptance.csv \\
        acceptance-default acceptance-gusty acceptance-icdab
"""
from __future__ import annotations

import json
from pathlib import Path

from .._checks import InputError

__all__ = ["record_from_stores"]

_TASK = "flown_acceptance"


def _cells(store: Path) -> list:
    folder = Path(store) / "cells"
    if not folder.is_dir():
        raise InputError(f"{str(store)!r} is not a sweep folder (it has no cells/)")
    rows = []
    for path in sorted(folder.glob("*.json")):
        try:
            cell = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot read the cell {path}: {exc}") from None
        if cell.get("task") != _TASK:
            raise InputError(f"{path} is a cell of task {cell.get('task')!r}, not {_TASK!r}")
        if cell.get("error"):
            continue  # a failed cell is not flown; the search reruns it
        rows.append({**cell["params"], "seed": int(cell["seed"]), **cell["record"],
                     "package_version": cell.get("package_version"),
                     "wall_time_s": cell.get("wall_time_s")})
    return rows


def record_from_stores(stores, min_swarms: int | None = None) -> "pd.DataFrame":
    """The acceptance record's tidy rows from every finished cell of ``stores``.

    Parameters
    ----------
    stores : sequence of path
        Sweep folders of the task ``flown_acceptance``.
    min_swarms : int, optional
        The swarms a passing margin must have been flown on (default: the
        confirmation's, ``len(CONFIRM_SWARMS)``), so that a confirmation still
        in progress, or stopped, does not pass.

    Returns
    -------
    pandas.DataFrame
        :func:`.acceptance_cells.acceptance_rows` of the cells, one row per
        planner, envelope, pads, margin and swarm.
    """
    import pandas as pd

    from .acceptance_cells import acceptance_rows

    rows = [row for store in stores for row in _cells(store)]
    if not rows:
        raise InputError("the sweep folders hold no finished flown_acceptance cell")
    table = pd.DataFrame(rows)
    keys = ["planner", "envelope", "pads", "margin", "seed"]
    table = table.sort_values(["n_draws", *keys], kind="stable")
    table = table.drop_duplicates(keys, keep="last").reset_index(drop=True)
    if min_swarms is None:
        from .acceptance_search import CONFIRM_SWARMS

        min_swarms = len(CONFIRM_SWARMS)
    return acceptance_rows(table, min_swarms)


def main(argv=None) -> int:
    """Write the record from sweep folders (the module notes); 2 on bad input."""
    import argparse
    import sys

    from .._io import write_text_atomic

    p = argparse.ArgumentParser(prog="python -m uavstudy.studies.acceptance_record",
                                description="The flown acceptance record from sweep folders.")
    p.add_argument("out", help="the record's CSV (data/results/flown_acceptance.csv)")
    p.add_argument("stores", nargs="+", help="sweep folders of the task flown_acceptance")
    args = p.parse_args(argv)
    try:
        table = record_from_stores(args.stores)
    except InputError as exc:
        print(f"acceptance_record: error: {exc}", file=sys.stderr)
        return 2
    csv = table.to_csv(index=False, lineterminator="\n", float_format="%.10g")
    written = write_text_atomic(args.out, csv)
    print(f"wrote {written}: {len(table)} rows")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
