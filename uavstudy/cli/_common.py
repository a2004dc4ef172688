"""Small helpers shared by the command groups."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def emit_json(obj) -> None:
    """Print ``obj`` as one JSON object on standard output."""
    def default(o):
        if isinstance(o, np.integer):
            return int(o)
        if isinstance(o, np.floating):
            return float(o)
        if isinstance(o, np.ndarray):
            return o.tolist()
        raise TypeError(f"cannot serialise {type(o).__name__}")

    json.dump(obj, sys.stdout, default=default, sort_keys=False)
    sys.stdout.write("\n")


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    """Add the common ``--json`` flag."""
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")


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
