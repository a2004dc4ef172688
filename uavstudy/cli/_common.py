"""Small helpers shared by the command groups: one dialect for every command.

The dialect: ``--data PATH`` is a command's input; ``--out FILE`` a file it
writes; ``--out-dir DIR`` a folder it writes into; ``--seeds`` a range
(``0:5``) or a list (``3,7``); ``--json`` one object on standard output with a
``schema_version``.

No command replaces a file without being asked: every writer refuses an
existing target with one line (exit status 2), before any work, and leaves it
as it was, unless ``--force`` (:func:`add_force_flag`, :func:`writable_targets`).
Every write goes to a temporary name and is then renamed.
"""
from __future__ import annotations

import argparse
import json
import sys

#: Version of the JSON records the commands print (``--json``).
JSON_SCHEMA_VERSION = 1


def emit_json(obj) -> None:
    """Print ``obj`` as one JSON object on standard output, ``schema_version`` first."""
    from .._io import json_default

    if isinstance(obj, dict) and "schema_version" not in obj:
        obj = {"schema_version": JSON_SCHEMA_VERSION, **obj}
    json.dump(obj, sys.stdout, default=json_default, sort_keys=False)
    sys.stdout.write("\n")
    sys.stdout.flush()


def add_force_flag(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--force``: replace ``what`` where it exists (refused otherwise, and left as it is)."""
    parser.add_argument("--force", action="store_true",
                        help=f"replace {what} if it exists (without it, an existing one is "
                             f"refused with one line and left as it is)")


def writable_targets(paths, flag: str, force: bool, *, folder=None):
    """The files a command will write, checked before any work: one line if one is refused.

    Each path must be a file name in a folder that exists (``folder``, when
    given, is the ``--out-dir`` they go into, named in the messages); an
    existing file is refused unless ``force``. Returns the paths, as ``Path``.
    """
    from pathlib import Path

    from .._checks import InputError

    out = [Path(p) for p in paths]
    for p in out:
        parent = p.parent if str(p.parent) else Path(".")
        where = f"{flag} {str(folder)!r}" if folder is not None else f"{flag} {str(p)!r}"
        if not parent.is_dir():
            raise InputError(f"{flag}: output folder {str(parent)!r} does not exist")
        if p.is_dir():
            raise InputError(f"{where} is a folder; give a file name"
                             if folder is None else f"{where} holds a folder {p.name!r}")
        if p.exists() and not force:
            held = f" already holds {p.name}" if folder is not None else " exists"
            raise InputError(f"{where}{held}; pass --force to replace it")
    return out


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    """Add the common ``--json`` flag."""
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object instead of text (no progress bar)")


def show_progress(args) -> bool:
    """A progress bar only on a terminal, never with ``--json`` or ``--no-progress``."""
    if getattr(args, "json", False) or getattr(args, "progress", True) is False:
        return False
    return sys.stderr.isatty()


def int_arg(text: str) -> int:
    """argparse type: an integer, with a one-line message otherwise."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def float_arg(text: str) -> float:
    """argparse type: a number, with a one-line message otherwise."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def seeds_arg(text: str) -> list:
    """argparse type: seeds as ``START:STOP`` or ``3,7`` (see :func:`uavstudy._checks.seed_list`)."""
    from .._checks import InputError, seed_list

    try:
        return seed_list(text, "--seeds")
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
