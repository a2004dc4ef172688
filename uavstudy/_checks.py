"""Shared input validation: every refusal is one line naming the problem and the valid range."""
from __future__ import annotations

import math
import numbers
from pathlib import Path

import numpy as np


class InputError(ValueError):
    """Bad input to a uavstudy function or command.

    The message is a single line that names the problem and the valid range.
    The command line prints it and exits with status 2.
    """


def positive_int(value, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """Return ``value`` as an int in ``[minimum, maximum]`` or raise :class:`InputError`."""
    valid = f"an integer >= {minimum}" if maximum is None else f"an integer in [{minimum}, {maximum}]"
    if isinstance(value, bool):
        raise InputError(f"{name} must be {valid}, got {value!r}")
    if not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and math.isfinite(value) and float(value).is_integer():
            value = int(value)
        else:
            raise InputError(f"{name} must be {valid}, got {value!r}")
    value = int(value)
    if value < minimum or (maximum is not None and value > maximum):
        raise InputError(f"{name} must be {valid}, got {value}")
    return value


def real(value, name: str, *, minimum: float | None = None, maximum: float | None = None,
         strict_minimum: bool = False) -> float:
    """Return ``value`` as a finite float in the stated range or raise :class:`InputError`."""
    lo = "-inf" if minimum is None else f"{minimum:g}"
    hi = "inf" if maximum is None else f"{maximum:g}"
    valid = f"a finite number in {'(' if strict_minimum else '['}{lo}, {hi}]"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} must be {valid}, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{name} must be {valid}, got {value}")
    if minimum is not None and (value < minimum or (strict_minimum and value == minimum)):
        raise InputError(f"{name} must be {valid}, got {value:g}")
    if maximum is not None and value > maximum:
        raise InputError(f"{name} must be {valid}, got {value:g}")
    return value


def positive(value, name: str) -> float:
    """Return ``value`` as a finite float > 0 or raise :class:`InputError`."""
    return real(value, name, minimum=0.0, strict_minimum=True)


def choice(value, name: str, options) -> str:
    """Return ``value`` if it is one of ``options`` or raise :class:`InputError`."""
    options = list(options)
    if value not in options:
        raise InputError(f"unknown {name} {value!r}; valid: {', '.join(map(str, options))}")
    return value


def finite_array(value, name: str, shape: tuple | None = None, ndim: int | None = None) -> np.ndarray:
    """Return ``value`` as a float64 array, checking its shape and that it is finite.

    ``shape`` may hold ``None`` for a free axis, e.g. ``(None, 3)``.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers, got {type(value).__name__}") from None
    want = len(shape) if shape is not None else ndim
    if want is not None and arr.ndim != want:
        raise InputError(f"{name} must be {_shape_text(shape, want)}, got shape {arr.shape}")
    if shape is not None:
        for got, need in zip(arr.shape, shape):
            if need is not None and got != need:
                raise InputError(f"{name} must be {_shape_text(shape, want)}, got shape {arr.shape}")
    if arr.size == 0:
        raise InputError(f"{name} must not be empty, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise InputError(f"{name} must be finite: {bad} NaN or infinite value(s) found")
    return arr


def _shape_text(shape, ndim) -> str:
    if shape is None:
        return f"a {ndim}-D array"
    return "an array of shape (" + ", ".join("n" if s is None else str(s) for s in shape) + ")"


def existing_file(path, name: str = "input file") -> Path:
    """Return ``path`` as a Path to a readable file or raise :class:`InputError`."""
    p = Path(path)
    if not p.exists():
        raise InputError(f"{name} {str(p)!r} does not exist")
    if not p.is_file():
        raise InputError(f"{name} {str(p)!r} is not a file")
    return p


def writable_dir(path, name: str = "output folder") -> Path:
    """Return ``path`` as a Path to an existing writable folder or raise :class:`InputError`."""
    import os

    p = Path(path)
    if not p.is_dir():
        raise InputError(f"{name} {str(p)!r} does not exist or is not a folder")
    if not os.access(p, os.W_OK):
        raise InputError(f"{name} {str(p)!r} is not writable")
    return p


def seed_list(value, name: str = "seeds") -> list:
    """Seeds as a list of distinct non-negative ints, from a range, a sequence or text.

    Text is ``START:STOP`` (STOP excluded, as ``range``), a comma-separated
    list such as ``3,7``, or one integer. An empty, reversed or negative range
    is refused with one line.

    Examples
    --------
    >>> seed_list("0:5"), seed_list("3,7"), seed_list(range(2)), seed_list(4)
    ([0, 1, 2, 3, 4], [3, 7], [0, 1], [4])
    """
    form = "START:STOP (e.g. 0:5), a list (e.g. 3,7) or one integer >= 0"
    if isinstance(value, str):
        text = value.strip()
        head, colon, tail = text.partition(":")
        try:
            parts = [int(head), int(tail)] if colon else [int(p) for p in text.split(",") if p.strip()]
        except ValueError:
            raise InputError(f"{name} must be {form}, got {value!r}") from None
        if colon:
            if parts[0] < 0 or parts[1] <= parts[0]:
                raise InputError(f"{name} {value!r} is an empty, reversed or negative range; "
                                 f"give START:STOP with STOP > START >= 0")
            parts = list(range(parts[0], parts[1]))
        items = parts
    elif isinstance(value, numbers.Integral) and not isinstance(value, bool):
        items = [value]
    else:
        try:
            items = list(value)
        except TypeError:
            raise InputError(f"{name} must be {form}, got {value!r}") from None
    if not items:
        raise InputError(f"{name} must not be empty; give {form}")
    out = [positive_int(s, f"each of {name}", minimum=0) for s in items]
    if len(set(out)) != len(out):
        raise InputError(f"{name} must not repeat a seed, got {value!r}")
    return out


def as_rng(rng, name: str = "rng") -> np.random.Generator:
    """A ``numpy.random.Generator`` from an int seed (>= 0), a Generator or None.

    The same convention as scipy's ``rng`` arguments: an int or a
    ``SeedSequence`` seeds a new ``default_rng``; a Generator is used as it is;
    None draws fresh entropy (not reproducible).

    Examples
    --------
    >>> int(as_rng(7).integers(100)) == int(as_rng(7).integers(100))
    True
    """
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or isinstance(rng, np.random.SeedSequence):
        return np.random.default_rng(rng)
    if isinstance(rng, numbers.Integral) and not isinstance(rng, bool):
        return np.random.default_rng(positive_int(rng, name, minimum=0))
    raise InputError(f"{name} must be an int >= 0, a numpy.random.Generator or None, "
                     f"got {type(rng).__name__}")
