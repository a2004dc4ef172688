"""Atomic file writes: a temporary name in the same folder, then a rename.

The record is read-only under the tests. When the environment variable
:data:`READ_ONLY_RECORD` names a folder (``tests/conftest.py`` sets it for
every test and every notebook nbval executes), a write aimed inside the
study's ``data/`` folder, the record, lands at the same relative path inside
that folder instead. A chapter executed by the tests then writes its records
beside the test run and reads the committed ones; only ``uavstudy
reproduce``, run without the variable, writes the record.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from ._checks import InputError, writable_dir

#: The environment variable that makes the record read-only (module notes).
READ_ONLY_RECORD = "UAVSTUDY_READ_ONLY_RECORD"


def record_folder() -> Path:
    """The study's record: the ``data/`` folder beside the package's source."""
    return Path(__file__).resolve().parents[1] / "data"


def write_target(path) -> Path:
    """Where a write aimed at ``path`` goes: ``path``, or its place outside a read-only record."""
    target = Path(path)
    scratch = os.environ.get(READ_ONLY_RECORD)
    if not scratch:
        return target
    try:
        inside = target.resolve().relative_to(record_folder())
    except ValueError:
        return target
    moved = Path(scratch) / "data" / inside
    moved.parent.mkdir(parents=True, exist_ok=True)
    return moved


@contextlib.contextmanager
def atomic_path(path, suffix: str | None = None):
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    On any error the temporary file is removed and ``path`` is left as it was,
    so a good file is never replaced by a half-written one.
    """
    target = write_target(path)
    folder = writable_dir(target.parent if str(target.parent) else ".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix or target.suffix, dir=folder)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically and return the file written (:func:`write_target`)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return write_target(path)


def sha256(path) -> str:
    """Return the hex SHA-256 of a file's bytes."""
    import hashlib

    h = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    except OSError as exc:
        raise InputError(f"cannot read {str(path)!r}: {exc.strerror}") from None
    return h.hexdigest()


def json_default(o):
    """``json.dumps(default=...)`` for numpy scalars and arrays (one place for every writer)."""
    import numpy as np

    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.floating):
        return float(o)
    if isinstance(o, np.bool_):
        return bool(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"cannot write {type(o).__name__} to JSON")
