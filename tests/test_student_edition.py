"""The student edition holds no solution and no instructor note, in any file it writes.

The solutions are collected here from the chapters' own sources, by the two forms the book
uses (a ``{solution}`` block; ``{solution-start}`` ... ``{solution-end}`` around executed
cells) and the hidden cells that glue numbers only solutions show, with code of this file
only; the instructor notes are the teaching page's "Instructor notes" section, found by its
heading. Every file of the student edition (``_build/student``: pages, downloads,
doctrees, the notebooks to hand out) is then searched for every run of eight words of
them, its search index for their words, and its images for their figures. The same
search run on the teacher's book finds every solution there, so it is not blind.
"""
from __future__ import annotations

import ast
import base64
import hashlib
import html
import json
import re
from pathlib import Path

import nbformat
import pytest

from uavstudy import InputError
from uavstudy.book import build_book, chapter_notebooks
from uavstudy.edition import strip_notebook, strip_page

REPO = Path(__file__).resolve().parents[1]
N = 8  # words in a run: long enough that only a copy of the text repeats it

_OPEN = r"^(?P<fence>`{3,}|:{3,})\{NAME\}[^\n]*\n"


def _fence(name):
    return _OPEN.replace("NAME", re.escape(name))


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower())


def _cell_text(cell) -> str:
    """A cell's source with what its outputs print (text, HTML, Markdown)."""
    parts = [cell.source]
    for out in cell.get("outputs", []):
        if "text" in out:
            parts.append(out["text"])
        for mime in ("text/plain", "text/markdown", "text/html"):
            if mime in out.get("data", {}):
                parts.append(out["data"][mime])
    return "\n".join(parts)


def _images(cell) -> list[bytes]:
    return [base64.b64decode(out["data"][mime]) for out in cell.get("outputs", [])
            for mime in ("image/png", "image/jpeg") if mime in out.get("data", {})]


def _glue_names(cell) -> set:
    return {out["metadata"]["scrapbook"]["name"] for out in cell.get("outputs", [])
            if "scrapbook" in out.get("metadata", {})}


def collect(nb):
    """(solutions, the rest): each solution a dict of its text and images, the rest the
    text of everything else. Read from the notebook alone."""
    solutions, rest = [], []
    gated = None
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            (gated["cells"] if gated else rest).append(cell)
            continue
        text = cell.source
        while text:
            if gated is not None:
                end = re.search(_fence("solution-end"), text, re.M)
                if end is None:
                    gated["text"].append(text)
                    text = ""
                    continue
                gated["text"].append(text[:end.start()])
                solutions.append(gated)
                gated = None
                text = text[end.end():].split("\n", 1)[1] if "\n" in text[end.end():] else ""
                continue
            start = re.search(_fence("solution-start") + r"(?:(?!(?P=fence)).*\n)*?(?P=fence)"
                              r"\s*(\n|$)", text, re.M)
            block = re.search(_fence("solution") + r"(?P<body>.*?)^(?P=fence)\s*$", text,
                              re.M | re.S)
            first = min((m for m in (start, block) if m), key=lambda m: m.start(),
                        default=None)
            if first is None:
                rest.append(text)
                break
            rest.append(text[:first.start()])
            if first is block:
                solutions.append({"text": [block.group("body")], "cells": []})
            else:
                gated = {"text": [], "cells": []}
            text = text[first.end():]
    assert gated is None, "a solution-start without its solution-end"
    # a hidden cell that computes only numbers the solutions show belongs to them
    refs = re.compile(r"\{glue(?::\w+)?\}`([^`:]+)")
    in_solutions = {k for s in solutions for k in refs.findall("\n".join(s["text"]))}
    shown = set(refs.findall("\n".join(r for r in rest if isinstance(r, str))))
    kept = []
    for part in rest:
        names = _glue_names(part) if not isinstance(part, str) else set()
        if names and names <= in_solutions - shown:
            solutions.append({"text": [], "cells": [part]})
        else:
            kept.append(part)
    for s in solutions:
        text = re.sub(r"^:[\w-]+:.*$", "", "\n".join(s["text"]), flags=re.M)  # the options
        s["text"] = "\n".join([text] + [_cell_text(c) for c in s["cells"]])
        s["images"] = [image for c in s["cells"] for image in _images(c)]
    return solutions, "\n".join(p if isinstance(p, str) else _cell_text(p) for p in kept)


def _instructor_notes(page: str) -> str:
    """The section "Instructor notes" of a page, by its heading, to the next one of its level."""
    found = re.search(r"^## Instructor notes\n(.*?)(?=^## |\Z)", page, re.M | re.S)
    return found.group(1) if found else ""


@pytest.fixture(scope="module")
def sources():
    """The solutions and instructor notes, and the words that may appear anyway (what every
    student may read: the rest of the chapters and pages, the bibliography, the package)."""
    solutions, allowed = [], []
    for path in chapter_notebooks(REPO):
        found, rest = collect(nbformat.read(path, as_version=4))
        solutions += [{"where": path.name, **s} for s in found]
        allowed.append(rest)
    notes = []
    for page in sorted((REPO / "book").rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        note = _instructor_notes(text)
        if note:
            notes.append({"where": page.name, "text": note, "images": []})
        allowed.append(text.replace(note, "") if note else text)
    others = [*sorted((REPO / "uavstudy").rglob("*.py")), *sorted((REPO / "book").glob("*.bib")),
              REPO / "_config.yml", REPO / "_toc.yml"]
    allowed += [path.read_text(encoding="utf-8") for path in others]
    allowed_runs = _runs(_words("\n".join(allowed)))
    for item in solutions + notes:
        item["runs"] = _runs(_words(item["text"])) - allowed_runs
    return {"solutions": solutions, "notes": notes, "allowed": allowed}


def _runs(words) -> set:
    """The runs of ``N`` words, but those of mostly numbers or short tokens (``0 1 2 3``)."""
    runs = (words[i:i + N] for i in range(len(words) - N + 1))
    return {" ".join(run) for run in runs
            if sum(w.isalpha() and len(w) >= 3 for w in run) >= N // 2}


def _file_words(path: Path) -> list[str]:
    """The words a reader of the file sees: the text of a page, a notebook's cells, else
    every UTF-8 run of its bytes (scripts, the search index, the pickled doctrees)."""
    data = path.read_bytes()
    if path.suffix == ".ipynb":
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
        return _words("\n".join(_cell_text(c) for c in nb.cells))
    text = data.decode("utf-8", errors="ignore")
    if path.suffix in (".html", ".htm"):
        text = html.unescape(re.sub(r"<[^>]+>", " ", text))
    return _words(text)


def found_runs(folder: Path, items) -> dict:
    """For each item (by index), the runs of its words found in some file of ``folder``."""
    wanted = {}
    for k, item in enumerate(items):
        for run in item["runs"]:
            wanted.setdefault(run, []).append(k)
    images = {hashlib.sha256(image).hexdigest(): k for k, item in enumerate(items)
              for image in item["images"]}
    firsts = {run.split(" ", 1)[0] for run in wanted}
    found = {k: set() for k in range(len(items))}
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        if digest in images:
            found[images[digest]].add(f"the figure {path.name}")
        if path.suffix in (".png", ".jpg", ".jpeg", ".gif", ".woff", ".woff2", ".ttf",
                           ".eot", ".ico"):
            continue
        words = _file_words(path)
        for i in range(len(words) - N + 1):
            if words[i] not in firsts:
                continue
            run = " ".join(words[i:i + N])
            for k in wanted.get(run, ()):
                found[k].add(f"{run!r} in {path.relative_to(folder)}")
    return found


@pytest.fixture(scope="module")
def student():
    """The student edition, built once for this module (about 45 s on two idle cores)."""
    index = build_book(root=REPO, student=True, log=lambda *_: None)
    return index.parents[1]


def test_the_sources_have_solutions_and_notes_to_look_for(sources):
    solutions, notes = sources["solutions"], sources["notes"]
    assert len(solutions) >= 25 and len({s["where"] for s in solutions}) == 10  # chapters
    assert [n["where"] for n in notes] == ["teaching.md"]
    assert all(item["runs"] for item in solutions + notes), \
        [item["text"][:60] for item in solutions + notes if not item["runs"]]


@pytest.mark.slow
def test_the_search_finds_every_solution_in_the_teachers_book(sources, html_dir):
    """The search is not blind: in the book with solutions it finds each one, and the
    instructor notes."""
    items = sources["solutions"] + sources["notes"]
    found = found_runs(html_dir, items)
    missed = [item["text"][:80] for k, item in enumerate(items) if not found[k]]
    assert not missed


@pytest.mark.slow
def test_no_file_of_the_student_edition_holds_a_solution_or_an_instructor_note(sources,
                                                                                student):
    assert {p.name for p in student.iterdir()} >= {"html", "notebooks", "data"}
    assert (student / "html" / "_sources" / "notebooks").is_dir()  # the downloads
    items = sources["solutions"] + sources["notes"]
    found = found_runs(student, items)
    leaks = {items[k]["where"]: sorted(hits)[:3] for k, hits in found.items() if hits}
    assert not leaks


@pytest.mark.slow
def test_the_search_index_holds_no_word_only_solutions_use(sources, student, html_dir):
    """Sphinx indexes word stems; the stems of words that only solutions and instructor
    notes use are in the teacher's index and none is in the student's."""
    import snowballstemmer

    stem = snowballstemmer.stemmer("porter").stemWord
    allowed = {stem(w) for w in set(_words("\n".join(sources["allowed"])))}
    own = {stem(w) for item in sources["solutions"] + sources["notes"]
           for w in set(_words(item["text"])) if len(w) > 3 and not w.isdigit()} - allowed

    def terms(folder):
        text = (folder / "searchindex.js").read_text(encoding="utf-8")
        index = json.loads(text[text.index("(") + 1:text.rindex(")")])
        return set(index["terms"]) | {stem(w) for t in index["alltitles"] for w in set(_words(t))}

    assert len(own) >= 10
    assert len(own & terms(html_dir)) >= 0.9 * len(own)
    assert not own & terms(student / "html")


@pytest.mark.slow
def test_the_handout_keeps_every_exercise_and_every_other_cell(student):
    for path in chapter_notebooks(REPO):
        record = nbformat.read(path, as_version=4)
        handout = nbformat.read(student / "notebooks" / path.name, as_version=4)
        nbformat.validate(handout)
        text = "\n".join(c.source for c in record.cells if c.cell_type == "markdown")
        given = "\n".join(c.source for c in handout.cells if c.cell_type == "markdown")
        labels = re.findall(r"\{exercise\}.*\n:label: (\S+)", text)
        assert labels and labels == re.findall(r"\{exercise\}.*\n:label: (\S+)", given)
        assert "{solution" not in given
        # every code cell kept is the record's, outputs included, in the record's order
        ids = [c.get("id") for c in record.cells if c.cell_type == "code"]
        kept = [c for c in handout.cells if c.cell_type == "code"]
        assert [c.get("id") for c in kept] == [i for i in ids if i in {c.get("id") for c in kept}]
        by_id = {c.get("id"): c for c in record.cells}
        assert all(c == by_id[c.get("id")] for c in kept)
        assert handout.metadata == record.metadata


@pytest.mark.slow
def test_every_name_a_handout_cell_uses_is_defined_in_the_handout(student):
    """A student runs the hand-out top to bottom: no kept cell needs a solution's names."""
    for path in chapter_notebooks(REPO):
        handout = nbformat.read(student / "notebooks" / path.name, as_version=4)
        record = nbformat.read(path, as_version=4)
        kept = {c.get("id") for c in handout.cells}
        defined_in_solutions = set()
        for cell in record.cells:
            if cell.cell_type == "code" and cell.get("id") not in kept:
                defined_in_solutions |= _assigned(cell.source)
        for cell in handout.cells:
            if cell.cell_type == "code":
                defined_in_solutions -= _assigned(cell.source)
        used = set()
        for cell in handout.cells:
            if cell.cell_type == "code":
                used |= {n.id for n in ast.walk(_parse(cell.source))
                         if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
        assert not used & defined_in_solutions, path.name


def _parse(source):
    return ast.parse("\n".join(line for line in source.splitlines()
                               if not line.lstrip().startswith(("%", "!"))))


def _assigned(source) -> set:
    tree = _parse(source)
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)
             and isinstance(n.ctx, ast.Store)}
    names |= {n.name for n in ast.walk(tree)
              if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    names |= {(a.asname or a.name).split(".")[0] for n in ast.walk(tree)
              if isinstance(n, (ast.Import, ast.ImportFrom)) for a in n.names}
    return names


# --- the stripping itself, on small texts -------------------------------------------------

def test_a_gated_solution_goes_with_its_cells_and_the_text_after_it_stays():
    nb = nbformat.v4.new_notebook()
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    nb.cells = [md("````{exercise} Twice\n:label: ex-a\n\n```bash\nuavstudy info\n```\n````\n\n"
                   "```{solution-start} ex-a\n:class: dropdown\n```\nHIDDEN text"),
                code("print('HIDDEN')"), md("HIDDEN too\n\n```{solution-end}\n```\nAfter."),
                code("print('shown')")]
    kept = strip_notebook(nb)
    assert [c.source for c in kept.cells] == [
        "````{exercise} Twice\n:label: ex-a\n\n```bash\nuavstudy info\n```\n````",
        "After.", "print('shown')"]
    assert len(nb.cells) == 4  # the notebook given is left as it was


def test_an_instructor_section_ends_at_the_next_heading_of_its_level():
    page = ("# Page\n\n(instructor-notes)=\n## Instructor notes\n\nA NOTE.\n\n### Deeper\n\n"
            "```bash\n# not a heading\n```\n\n(next)=\n## Next\n\nKept.\n")
    assert strip_page(page) == "# Page\n\n(next)=\n## Next\n\nKept.\n"
    assert strip_page("# Page\n\nNothing to leave out.\n") == "# Page\n\nNothing to leave out.\n"


@pytest.mark.parametrize("text, message", [
    ("```{solution-start} ex-a\n```\nnever ended", "has no solution-end after it"),
    ("```{solution-end}\n```", "a solution-end without its solution-start"),
    ("```{solution} ex-a\nopen", "is not closed"),
    ("(instructor-x)=\nNo heading.", "must stand right above a heading"),
])
def test_markers_that_do_not_close_are_refused_in_one_line(text, message):
    with pytest.raises(InputError, match=message) as caught:
        strip_page(text, "book/x.md")
    assert str(caught.value).startswith("book/x.md: ") and "\n" not in str(caught.value)
