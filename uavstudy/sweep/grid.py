"""A sweep's cells: the grid expanded in order, each value's JSON description, and the cell key.

A grid value is a JSON value (null, true/false, a number, text, a list or an
object) or an object with a ``config()`` method that returns a JSON-able dict
of its settings (e.g. ``{"name": "softplus", "beta": 1.0}``); such an object is
described by its class, its name and that dict. The key of a cell hashes the
task name, the descriptions of all its parameters (defaults filled in), the
seed and the package version, so that it names one computation and nothing
else.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import numbers
from typing import Any

from .._checks import InputError

__all__ = ["cell_key", "describe", "expand_grid", "label"]

#: The tag of an object described by its ``config()``, so that it never hashes like a plain dict.
OBJECT_TAG = "$object"

_SEQUENCES = (list, tuple, range)


def expand_grid(grid: dict | list | None) -> list:
    """The grid's parameter combinations, in order.

    Parameters
    ----------
    grid : dict, list of dict or None
        ``{key: [values]}``: the cartesian product, the first key outermost
        (a value that is not a list, tuple, range or array counts as one
        value); a list of dicts: one combination each, as given; None: one
        combination of defaults.

    Returns
    -------
    list of dict

    Examples
    --------
    >>> expand_grid({"a": [1, 2], "b": ["x", "y"]})
    [{'a': 1, 'b': 'x'}, {'a': 1, 'b': 'y'}, {'a': 2, 'b': 'x'}, {'a': 2, 'b': 'y'}]
    >>> expand_grid([{"a": 1}, {"b": 2}])
    [{'a': 1}, {'b': 2}]
    """
    if grid is None:
        return [{}]
    if isinstance(grid, dict):
        keys, columns = [], []
        for key, values in grid.items():
            if not isinstance(key, str):
                raise InputError(f"grid keys must be text, got {key!r}")
            values = _values(values)
            if not values:
                raise InputError(f"grid key {key!r} has no values; give at least one")
            keys.append(key)
            columns.append(values)
        return [dict(zip(keys, combo)) for combo in itertools.product(*columns)]
    if isinstance(grid, _SEQUENCES):
        combos = list(grid)
        if not combos:
            raise InputError("the grid is an empty list; give at least one dict of parameters")
        for c in combos:
            if not isinstance(c, dict) or not all(isinstance(k, str) for k in c):
                raise InputError(f"a grid given as a list must hold dicts of parameters, got {c!r}")
        return [dict(c) for c in combos]
    raise InputError(f"grid must be a dict of key -> values, a list of dicts or None, "
                     f"got {type(grid).__name__}")


def _values(values) -> list:
    if isinstance(values, _SEQUENCES):
        return list(values)
    if type(values).__module__ == "numpy" and getattr(values, "ndim", 0):
        return list(values)  # a 1-D array of values
    return [values]


def describe(value: Any, key: str = "value") -> Any:
    """The JSON description of a grid value, what its cell key hashes.

    JSON values describe themselves (numpy scalars become Python numbers,
    tuples lists). An object with ``config()`` is ``{"$object": its class
    (module.qualname), "name": its name, "config": config()}``: two classes with
    the same settings are two values. Its name is the ``name`` in its config,
    else its ``name`` attribute, else its class's name. Anything else is refused
    with one line.

    Examples
    --------
    >>> describe((0.7, 0.15, 0.15))
    [0.7, 0.15, 0.15]
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        v = float(value)
        if not math.isfinite(v):
            raise InputError(f"{key} must be a finite number, got {v}")
        return v
    if isinstance(value, (list, tuple)):
        return [describe(v, key) for v in value]
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise InputError(f"{key}: the keys of an object value must be text, got {value!r}")
        return {k: describe(v, key) for k, v in value.items()}
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        return describe(value.tolist(), key)
    config = getattr(value, "config", None)
    if callable(config):
        desc = config()
        if not isinstance(desc, dict):
            raise InputError(f"{key}: {value!r}.config() must return a dict, got "
                             f"{type(desc).__name__}")
        cls = type(value)
        name = desc.get("name")
        if not (isinstance(name, str) and name):
            name = getattr(value, "name", None)
        if not (isinstance(name, str) and name):
            name = cls.__name__
        return {OBJECT_TAG: f"{cls.__module__}.{cls.__qualname__}", "name": name,
                "config": describe(desc, key)}
    raise InputError(f"{key} value {value!r} is not a JSON value (null, true/false, a number, "
                     f"text, a list or an object) and has no config() method")


def label(description: Any) -> Any:
    """What the table shows for a described value.

    A scalar shows itself; an object with ``config()`` its name; a list or a
    JSON object its JSON text.

    Examples
    --------
    >>> label({"$object": "mymodule.Softplus", "name": "softplus", "config": {"beta": 1.0}})
    'softplus'
    >>> label([1, 2])
    '[1, 2]'
    """
    if isinstance(description, dict) and set(description) == {OBJECT_TAG, "name", "config"}:
        return description["name"]
    if isinstance(description, (list, dict)):
        return _canonical(description, sort=False, compact=False)
    return description


def _canonical(obj, sort: bool = True, compact: bool = True) -> str:
    return json.dumps(obj, sort_keys=sort, separators=(",", ":") if compact else None,
                      allow_nan=False)


def cell_key(task: str, described_params: dict, seed: int, version: str) -> str:
    """The key of one cell: a hash of the task, its described parameters, the seed and the version.

    Twenty hex digits of SHA-256 over canonical JSON (sorted keys, no spaces).

    Examples
    --------
    >>> k = cell_key("icdab", {"safe_distance": 0.5}, 0, "0.1.0")
    >>> len(k), k == cell_key("icdab", {"safe_distance": 0.5}, 0, "0.1.0")
    (20, True)
    >>> k == cell_key("icdab", {"safe_distance": 0.5}, 1, "0.1.0")
    False
    """
    text = _canonical({"task": task, "params": described_params, "seed": int(seed),
                       "package_version": version})
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]
