"""``uavstudy reproduce`` and ``uavstudy book``: run the notebooks, build the book."""
from __future__ import annotations


def register(sub) -> None:
    """Add the book commands to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "reproduce", help="run every notebook of the book, then build it",
        description="Execute every chapter notebook in order with papermill at its default "
                    "parameters, in place (the committed record), then build the HTML book. "
                    "With --param KEY=VALUE the notebooks run with new values into a separate "
                    "output folder, so the committed record is never overwritten.")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="override a notebook parameter (repeatable); VALUE is read as YAML")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="folder for custom runs (default: reruns/<timestamp>); needs --param")
    p.add_argument("--only", action="append", default=[], metavar="NOTEBOOK",
                   help="run only this notebook (file name or stem, repeatable)")
    p.add_argument("--no-build", action="store_true", help="run the notebooks but do not build the book")
    p.set_defaults(func=_reproduce)

    b = sub.add_parser("book", help="build the HTML book from the stored notebooks",
                       description="Build the Jupyter Book (execution off: the stored outputs "
                                   "are the record) with warnings as errors.")
    b.set_defaults(func=_book)


def _reproduce(args) -> int:
    from ..book import build_book, parse_params, reproduce

    params = parse_params(args.param)
    reproduce(params=params, out=args.out, only=args.only or None)
    if not args.no_build and not params:
        build_book()
    return 0


def _book(args) -> int:
    from ..book import build_book

    build_book()
    return 0
