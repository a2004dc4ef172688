"""The ``uavstudy`` command line: argument parsing and messages only.

Each command group lives in its own module with a ``register(subparsers)``
function. Bad input ends with one line on standard error and exit status 2.
Building the parser imports argparse and the command modules only (no numpy,
pandas or scipy), so that ``uavstudy --help`` answers at once; each command
imports the science it needs when it runs.
"""
from __future__ import annotations

import argparse
import sys
from typing import NoReturn

# One module per command group, in the order --help lists them.
COMMAND_GROUPS = (
    "uavstudy.cli.data",
    "uavstudy.cli.book",
    "uavstudy.cli.icdab",
    "uavstudy.cli.prediction",
    "uavstudy.cli.nonlinear",   # chapter 10: a prediction task that is not linear
    "uavstudy.cli.sweep",
    "uavstudy.cli.takeoff",
    "uavstudy.cli.fly",
)


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message: str) -> NoReturn:  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


class _Version(argparse.Action):
    """``--version``: the installed version, looked up only when asked for."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS,
                 default: str = argparse.SUPPRESS, help: str = "show the version and exit") -> None:
        super().__init__(option_strings, dest, nargs=0, default=default, help=help)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        from .._version import package_version

        parser.exit(0, f"uavstudy {package_version()}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the full parser with every command group registered."""
    import importlib

    parser = Parser(
        prog="uavstudy",
        description="A reproducible study of Raj, Ahuja and Busnel (2024): UAV swarm "
                    "trajectories, their prediction, and ICDAB collision handling.",
    )
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    for name in COMMAND_GROUPS:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``uavstudy`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    from .._checks import InputError

    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"uavstudy {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"uavstudy {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (``uavstudy icdab --json | head``): end quietly
        _silence_stdout()
        return 0


def _silence_stdout() -> None:
    """Point standard output at /dev/null so that the interpreter's final flush is quiet."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    finally:
        os.close(devnull)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
