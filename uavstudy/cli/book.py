"""``uavstudy reproduce`` and ``uavstudy book``: run the notebooks, build the book."""
from __future__ import annotations



def register(sub) -> None:
    """Add the book commands to the ``uavstudy`` parser."""
    p = sub.add_parser(
        "reproduce", help="run every notebook of the book, then build it",
        description="Execute every chapter notebook in order with papermill at its default "
                    "parameters, in place (the committed record), then build the HTML book. "
                    "With --param KEY=VALUE or --out-dir DIR the notebooks run in a rerun "
                    "folder (default reruns/<time>) with its own copy of the book, built into "
                    "DIR/_build/html with a banner naming the changed parameters; the committed "
                    "record is never overwritten. A rerun folder can be reused: each run keeps "
                    "the chapters and data the earlier ones wrote.")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="override a notebook parameter (repeatable); VALUE is read as YAML")
    p.add_argument("--out-dir", default=None, metavar="DIR",
                   help="rerun folder: new, empty, or an earlier rerun's (reused); "
                        "default with --param: reruns/<timestamp>")
    p.add_argument("--only", action="append", default=[], metavar="CHAPTER",
                   help="run only this chapter: its file name, stem or a unique prefix "
                        "such as 04 (repeatable)")
    p.add_argument("--no-build", action="store_true",
                   help="run the notebooks but do not build the book")
    p.add_argument("--list-params", action="store_true",
                   help="print each chapter's parameters with their defaults and comments; "
                        "run nothing")
    p.set_defaults(func=_reproduce)

    b = sub.add_parser("book", help="build the HTML book from the stored notebooks",
                       description="Build the Jupyter Book (execution off: the stored outputs "
                                   "are the record) with warnings as errors, into _build/html.")
    b.add_argument("--student", action="store_true",
                   help="the student edition, without solutions or instructor notes, into "
                        "_build/student: html/ and the notebooks to hand out (notebooks/)")
    b.add_argument("--pdf", action="store_true",
                   help="a PDF with Jupyter Book's LaTeX builder (needs TeX), into _build/latex")
    b.set_defaults(func=_book)


def _reproduce(args) -> int:
    from ..book import (build_book, chapter_notebooks, parameter_table, parse_params,
                        project_root, reproduce, select_chapters)

    root = project_root()
    chosen = select_chapters(chapter_notebooks(root), args.only, argument="--only")
    if args.list_params:
        for nb in chosen:
            print(nb.stem)
            rows = parameter_table(nb)
            # align the comments, but not behind one long default (a dict, say)
            width = min(56, max((len(f"{r['name']} = {r['default']}") for r in rows),
                                default=0))
            for r in rows:
                left = f"{r['name']} = {r['default']}"
                print(f"  {left:<{width}}   # {r['help']}" if r["help"] else f"  {left}")
        return 0
    params = parse_params(args.param)
    done = reproduce(params=params, out_dir=args.out_dir,
                     only=[nb.stem for nb in chosen] if args.only else None, root=root)
    if args.no_build:
        return 0
    folder = done[0].parents[1]  # the study, or the rerun folder the notebooks ran in
    # A rerun's book is built as strictly as the record's (-W -n): a warning there is a
    # chapter that does not hold for the new parameters, which the reader should see.
    build_book(root=folder)
    return 0


def _book(args) -> int:
    from ..book import build_book

    build_book(student=args.student, pdf=args.pdf)
    return 0
