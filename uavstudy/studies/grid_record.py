"""The kept record of a chapter's prediction grids, and when it may stand for a new run.

Beyond the paper; :ref:`methods-record`. Levenberg-Marquardt training is
chaotic at the scale of rounding: the same network trained on data changed in
the last bit, or on another processor whose BLAS sums in another order, can
end many decades apart (chapter 2, section on the training resolution). A
chapter that retrained its grids whenever it ran would show another number on
every machine, so chapters 2 and 3 keep their grids' results as their record
(a tidy CSV) and rebuild from it when it holds exactly the grids asked for.

What "exactly" means is written beside the CSV, in ``<name>.grids.json``:
the grids' parameters as the grid runner describes them
(:func:`uavstudy.sweep.describe`), with each dataset named by what it is
rather than by its bits: a file by the SHA-256 of its bytes, a set held in
memory by its metadata (generator, seed, parameters). A run with other
parameters, other data files or ``recompute=True`` trains the grids again.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Mapping

from .._checks import InputError
from .._io import sha256, write_text_atomic
from ..data.trajectory_set import TrajectorySet
from ..prediction.activations import Activation, get_activation
from ..sweep import describe
from .prediction_cells import InMemoryTrajectories

__all__ = ["grid_spec", "record_fits", "write_grid_record", "split_record"]

#: The suffix of the file that says which grids a record holds.
SPEC_SUFFIX = ".grids.json"


def _data(value: Any) -> Any:
    """A dataset named by what it is: a file by its digest, a set by its metadata."""
    if isinstance(value, (str, Path)):
        return {"file": Path(value).name, "sha256": sha256(value)}
    if isinstance(value, InMemoryTrajectories):
        value = value.trajectories
    if isinstance(value, TrajectorySet):
        return {"metadata": {k: v for k, v in value.metadata.items()
                             if k != "package_version"}}
    raise InputError(f"a grid's trajectories must be a path or a TrajectorySet, "
                     f"got {type(value).__name__}")


def _activation(value: Any) -> dict:
    """An activation by its name and settings (not its module: the record outlives a move)."""
    desc = describe(get_activation(value), "activation")
    return {"name": desc["name"], "config": desc["config"]}


def _activations(value: Any) -> Any:
    if isinstance(value, (str, Activation)):
        value = [value]
    if isinstance(value, Mapping):
        return {k: _activation(v) for k, v in value.items()}
    return [_activation(v) for v in value]


def grid_spec(grids: Mapping[str, Mapping[str, Any]]) -> dict:
    """What a set of grids (the argument of :func:`run_grids`) computes, as JSON.

    Examples
    --------
    >>> from uavstudy.data import generate_swarm
    >>> spec = grid_spec({"g": dict(trajectories=generate_swarm(5, seed=0), axes=["z"],
    ...                             activations=["tanh"], seeds=range(2))})
    >>> spec["g"]["seeds"], spec["g"]["activations"][0]["name"]
    ([0, 1], 'tanh')
    """
    spec = {}
    for name, kwargs in grids.items():
        entry = {}
        for key, value in sorted(kwargs.items()):
            if key in ("trajectories", "reference"):
                entry[key] = None if value is None else _data(value)
            elif key == "activations":
                entry[key] = _activations(value)
            elif isinstance(value, range):
                entry[key] = list(value)
            else:
                entry[key] = describe(value, key)
        spec[name] = entry
    return spec


def _spec_path(path) -> Path:
    path = Path(path)
    return path.with_name(path.stem + SPEC_SUFFIX)


def _digest(spec: dict) -> str:
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()


def record_fits(path, grids: Mapping[str, Mapping[str, Any]]) -> bool:
    """Whether the record at ``path`` holds exactly these grids (module notes).

    False when the CSV or its ``.grids.json`` is missing, unreadable, or
    written for other grids.
    """
    try:
        held = json.loads(_spec_path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return Path(path).is_file() and held.get("digest") == _digest(grid_spec(grids))


def write_grid_record(path, table, grids: Mapping[str, Mapping[str, Any]]) -> Path:
    """Write the record's CSV and the grids it holds (``.grids.json``), each atomically.

    Returns
    -------
    Path
        The CSV written.
    """
    spec = grid_spec(grids)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    written = write_text_atomic(path, table.to_csv(index=False))
    write_text_atomic(_spec_path(path), json.dumps(
        {"digest": _digest(spec), "n_rows": int(len(table)), "grids": spec},
        indent=1, sort_keys=True) + "\n")
    return written


def split_record(table, selections: Mapping[str, Mapping[str, Any]], drop=(),
                 sparse=("noise",)) -> dict:
    """The record's rows of each grid: name -> the rows whose columns equal its selection.

    ``drop`` names columns the chapter added to the grids' tables (labels),
    removed again so that each table is what :func:`run_grids` returned;
    ``sparse`` names columns that only some grids have (empty in the others'
    rows), removed where a grid's rows leave them empty.
    """
    out = {}
    for name, where in selections.items():
        mask = None
        for column, value in where.items():
            hit = table[column] == value
            mask = hit if mask is None else mask & hit
        rows = table[mask] if mask is not None else table
        if rows.empty:
            raise InputError(f"the record holds no rows of grid {name!r}")
        gone = [c for c in drop if c in rows.columns]
        gone += [c for c in sparse if c in rows.columns and rows[c].isna().all()]
        out[name] = rows.drop(columns=gone).reset_index(drop=True)
    return out
