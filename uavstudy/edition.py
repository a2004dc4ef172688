"""The student edition: the book's notebooks and pages without solutions or instructor notes.

Beyond the paper: the study's course (the book's "Teaching with this book") hands out the
chapters with their exercises and without their answers. The book marks what a student
must not see in two ways (the book's extension, ``book/_ext/studybook.py``, renders both):

* **solutions**: a ``{solution}`` directive (its whole fenced block); a gated solution, a
  ``{solution-start}`` directive, everything after it (text, code cells and their
  outputs) and the ``{solution-end}`` directive that closes it; and a code cell whose
  glued numbers only solutions show (a hidden cell that computes them for a solution);
* **instructor notes**: a section whose label starts with ``instructor-``
  (``(instructor-notes)=`` right above ``## Instructor notes``), down to the next heading
  of the same or a higher level.

:func:`strip_notebook` and :func:`strip_page` leave both out and keep everything else as
written, the exercises included. ``uavstudy book --student`` builds the student edition
from a copy of the book stripped so, and hands out that copy's notebooks
(:func:`hand_out`): no file the build makes (the pages, the downloads in ``_sources``,
the search index, the doctrees) can then hold a solution.
"""
from __future__ import annotations

import copy
import re
import shutil
from pathlib import Path

from ._checks import InputError

__all__ = ["strip_notebook", "strip_page", "strip_book", "hand_out", "INSTRUCTOR_LABEL",
           "EDITION_FOLDER"]

#: A section is for instructors only when its label starts so (``(instructor-notes)=``).
INSTRUCTOR_LABEL = "instructor-"
#: Where ``uavstudy book --student`` writes the edition, in the book's folder: the HTML in
#: ``html/``, the notebooks to hand out in ``notebooks/`` with the ``data/`` they read.
EDITION_FOLDER = Path("_build") / "student"

_SOLUTION, _START, _END = "solution", "solution-start", "solution-end"
_FENCE = re.compile(r"^\s*(?P<fence>`{3,}|~{3,}|:{3,})\s*(?P<info>.*)$")
_DIRECTIVE = re.compile(r"^\{(?P<name>[\w-]+)\}")
_HEADING = re.compile(r"^ {0,3}(?P<level>#{1,6})(\s|$)")
_LABEL = re.compile(r"^\((?P<label>[\w.:-]+)\)=\s*$")
_GLUE = re.compile(r"\{glue(?::\w+)?\}(?:`(?P<role>[^`:]+)|\s+(?P<directive>\S+))")


def _items(lines, where):
    """The top-level items of Markdown lines: ``(directive or None, start, stop)`` for a
    fenced block (``stop`` past its closing fence), ``(False, i, i + 1)`` for a line."""
    i = 0
    while i < len(lines):
        opened = _FENCE.match(lines[i])
        if not opened:
            yield False, i, i + 1
            i += 1
            continue
        fence = opened.group("fence")
        close = re.compile(r"^\s*" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$")
        end = next((j for j in range(i + 1, len(lines)) if close.match(lines[j])), None)
        if end is None:
            raise InputError(f"{where}: the block opened by {lines[i].strip()!r} is not "
                             "closed")
        name = _DIRECTIVE.match(opened.group("info"))
        yield (name.group("name") if name else None), i, end + 1
        i = end + 1


class _Stripper:
    """Reads the cells of a notebook (or one page) in order and keeps what students see."""

    def __init__(self, where):
        self.where = where
        self.gated = None        # the solution-start line, inside a gated solution
        self.instructor = None   # the heading level of the instructor section left out
        self.opening = False     # that section's label is read, its heading comes next
        self.removed = []        # the Markdown lines left out

    def dropping(self) -> bool:
        return self.gated is not None or self.instructor is not None

    def markdown(self, text: str) -> str:
        lines = text.splitlines()
        keep = [False] * len(lines)
        instructor = [False] * len(lines)  # left out as instructor notes
        items = list(_items(lines, self.where))
        for k, (name, start, stop) in enumerate(items):
            if name is not False:
                self._fence(name, lines[start], keep, start, stop)
                continue
            line = lines[start]
            heading = _HEADING.match(line)
            if heading and self.opening:
                self.opening = False
            elif heading and self.instructor is not None \
                    and len(heading.group("level")) <= self.instructor:
                self.instructor = None
                j = start - 1  # the next section's own labels, right above it, stay
                while j >= 0 and instructor[j] and (not lines[j].strip()
                                                     or _LABEL.match(lines[j])):
                    keep[j], instructor[j] = True, False
                    j -= 1
            label = _LABEL.match(line)
            if label and label.group("label").startswith(INSTRUCTOR_LABEL) \
                    and not self.dropping():
                after = next((lines[s] for n, s, _ in items[k + 1:]
                              if n is not False or lines[s].strip()), "")
                level = _HEADING.match(after)
                if not level:
                    raise InputError(f"{self.where}: the label ({label.group('label')})= "
                                     "must stand right above a heading")
                self.instructor, self.opening = len(level.group("level")), True
            keep[start] = not self.dropping()
            instructor[start] = self.instructor is not None
        if all(keep):
            return text
        self.removed += [line for line, kept in zip(lines, keep) if not kept]
        kept = "\n".join(line for line, k in zip(lines, keep) if k)
        return re.sub(r"\n{3,}", "\n\n", kept).strip("\n")

    def _fence(self, name, opening, keep, start, stop):
        if self.gated is not None:
            if name == _START:
                raise InputError(f"{self.where}: {opening.strip()!r} inside the gated "
                                 f"solution {self.gated!r}")
            if name == _END:
                self.gated = None
            return
        if name == _END:
            raise InputError(f"{self.where}: a solution-end without its solution-start")
        if name == _START:
            self.gated = opening.strip()
        elif name != _SOLUTION and self.instructor is None:
            keep[start:stop] = [True] * (stop - start)

    def finish(self):
        if self.gated is not None:
            raise InputError(f"{self.where}: {self.gated!r} has no solution-end after it")


def strip_page(text: str, where: str = "page") -> str:
    """A Markdown page without its solutions and instructor sections.

    Parameters
    ----------
    text : str
        The page's MyST Markdown.
    where : str
        How an error names the page.

    Returns
    -------
    str
        The page as written where nothing is left out, else what remains.

    Raises
    ------
    InputError
        A solution or an instructor section whose markers do not close or match.

    Examples
    --------
    >>> print(strip_page("Twice 21?\\n\\n```{solution} ex-a\\n42.\\n```\\n\\nNext."), end="")
    Twice 21?
    <BLANKLINE>
    Next.
    """
    stripper = _Stripper(where)
    out = stripper.markdown(text)
    stripper.finish()
    if out == text:
        return text
    return out + "\n" if out else ""


def strip_notebook(nb, where: str = "notebook"):
    """A copy of a notebook without its solutions and instructor sections.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook (version 4), left unchanged.
    where : str
        How an error names the notebook.

    Returns
    -------
    nbformat.NotebookNode
        Markdown cells keep what lies outside solutions and instructor sections (a cell
        left empty goes); code and raw cells inside them go with their outputs, and so
        does a code cell whose glued numbers only the solutions show. The metadata stays.

    Raises
    ------
    InputError
        A solution or an instructor section whose markers do not close or match.
    """
    out = copy.deepcopy(nb)
    stripper = _Stripper(where)
    cells = []
    for cell in out.cells:
        if cell.cell_type == "markdown":
            cell.source = stripper.markdown(cell.source)
            if cell.source.strip():
                cells.append(cell)
        elif not stripper.dropping():
            cells.append(cell)
    stripper.finish()
    shown = _glue_keys("\n".join(c.source for c in cells if c.cell_type == "markdown"))
    in_solutions = _glue_keys("\n".join(stripper.removed)) - shown
    out.cells = [c for c in cells if not (_glued(c) and _glued(c) <= in_solutions)]
    return out


def _glue_keys(text: str) -> set:
    """The glue keys a Markdown text shows (``{glue:text}`key:.2f``` and the like)."""
    return {m.group("role") or m.group("directive") for m in _GLUE.finditer(text)}


def _glued(cell) -> set:
    """The keys a code cell's outputs glue (myst-nb keeps each under ``scrapbook``)."""
    return {o.get("metadata", {}).get("scrapbook", {}).get("name")
            for o in cell.get("outputs", []) if o.get("metadata", {}).get("scrapbook")}


def strip_book(folder, notebooks) -> list[Path]:
    """Make a copy of the book (pages in ``folder/book``) the student edition's sources.

    Parameters
    ----------
    folder : path
        The copy: its pages under ``book/`` are stripped in place.
    notebooks : list of path
        The chapters, written stripped into ``folder/notebooks``.

    Returns
    -------
    list of Path
        The stripped notebooks.
    """
    import nbformat

    folder = Path(folder)
    for page in sorted((folder / "book").rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        page.write_text(strip_page(text, page.relative_to(folder).as_posix()), encoding="utf-8")
    (folder / "notebooks").mkdir(parents=True, exist_ok=True)
    written = []
    for nb in map(Path, notebooks):
        kept = strip_notebook(nbformat.read(str(nb), as_version=4), f"notebooks/{nb.name}")
        nbformat.write(kept, str(folder / "notebooks" / nb.name))
        written.append(folder / "notebooks" / nb.name)
    return written


def hand_out(source, built, edition) -> Path:
    """Put a new student edition in the place of the old one, whole.

    Parameters
    ----------
    source : path
        The stripped copy of the book: its ``notebooks/`` and ``data/`` join the edition.
    built : path
        The new edition's folder, with its HTML (``html/``); it replaces ``edition``.
    edition : path
        Where the edition is read (:data:`EDITION_FOLDER` in the book's folder).

    Returns
    -------
    Path
        The folder of the notebooks to hand out, in ``edition``.

    Notes
    -----
    The old edition goes as a whole, by renames: nothing of it stays (a page, an image or a
    word of the search index that Sphinx would keep from an earlier build into the same
    folder), and a reader never finds half of either.
    """
    source, built, edition = Path(source), Path(built), Path(edition)
    for name in ("notebooks", "data"):  # the notebooks read ../data, as in the study
        if (source / name).is_dir():
            (source / name).rename(built / name)
    edition.parent.mkdir(parents=True, exist_ok=True)
    aside = edition.with_name(f".{edition.name}.old")
    shutil.rmtree(aside, ignore_errors=True)
    if edition.exists():
        edition.rename(aside)
    built.rename(edition)
    shutil.rmtree(aside, ignore_errors=True)
    return edition / "notebooks"
