"""Exercises are named and numbered after their chapter, and every link to one says which.

A chapter's exercises carry labels ``ex-chN-...`` and titles ``N.k ...`` (k their order in
the chapter), with sphinx-exercise's book-wide numbering off (``:nonumber:``): the book is
not numbered by chapter, so a number of its own would count exercises across chapters. A
link to an exercise, from a chapter or from a page of the book, gives its text explicitly,
``Exercise N.k (title)``, so that the built book shows the chapter and the title.
"""
import itertools
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
PAGES = sorted((ROOT / "book").glob("*.md"))
EXERCISE = re.compile(r"`{3,4}\{exercise\} (?P<title>[^\n]*)\n:label: (?P<label>[\w-]+)\n"
                      r"(?P<options>(?::[\w-]+:[^\n]*\n)*)")
REF = re.compile(r"\{(?:ref|numref)\}`(?P<body>[^`]*)`")


def _markdown(path: Path) -> str:
    if path.suffix == ".md":
        return path.read_text(encoding="utf-8")
    nb = nbformat.read(path, as_version=4)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")


def exercises() -> dict:
    """{label: (chapter, k, title without its number, options)} of every chapter."""
    out = {}
    for path in NOTEBOOKS:
        for m in EXERCISE.finditer(_markdown(path)):
            out[m.group("label")] = (int(path.name[:2]), m.group("title"), m.group("options"))
    return out


def test_labels_and_titles_follow_their_chapter():
    found = exercises()
    assert len(found) >= 9 * 3
    for path in NOTEBOOKS:
        chapter = int(path.name[:2])
        mine = [(lab, t, o) for lab, (c, t, o) in found.items() if c == chapter]
        assert mine, path.name
        for k, (label, title, options) in enumerate(mine, start=1):
            assert re.fullmatch(rf"ex-ch{chapter}-[a-z0-9-]+", label), label
            assert title.startswith(f"{chapter}.{k} "), (label, title)
            assert ":nonumber:" in options, label  # no book-wide number beside N.k


def test_no_old_label_is_left():
    text = "\n".join(_markdown(p) for p in [*NOTEBOOKS, *PAGES])
    text += "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "tests").glob("*.py")
                      if p.name != Path(__file__).name)
    assert not re.search(r"ex-(takeoff|ext)-|ex-ch5-(after|tolerance|machine)", text)


@pytest.mark.parametrize("path", [*NOTEBOOKS, *PAGES], ids=lambda p: p.stem)
def test_every_link_to_an_exercise_names_its_chapter_and_title(path):
    found = exercises()
    wrong = []
    for m in REF.finditer(_markdown(path)):
        body = m.group("body")
        explicit = re.fullmatch(r"(?s)(.*?)\s*<([\w-]+)>", body)
        label = explicit.group(2) if explicit else body.strip()
        if not label.startswith("ex-"):
            continue
        if label not in found:
            wrong.append(f"{label}: no such exercise")
            continue
        number, _, title = found[label][1].partition(" ")
        want = f"Exercise {number} ({title})"
        if not explicit or " ".join(explicit.group(1).split()) != want:
            wrong.append(f"{body!r} should read {want!r}")
    assert not wrong, wrong


def test_the_bound_exercise_tells_the_bound_from_the_optimum():
    from uavstudy.takeoff import ordering_bound

    nb = nbformat.read(ROOT / "notebooks" / "05_takeoff_planner.ipynb", as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    exercise = text[text.index(":label: ex-ch5-bound"):]
    waits = {(int(i), int(j)): float(v) for i, j, v in
             re.findall(r"\$g_\{(\d)(\d)\} = (\d+)\$", exercise.split("```")[0])}
    assert len(waits) == 6
    gap = np.zeros((3, 3))
    for (i, j), v in waits.items():
        gap[i, j] = v
    # brute force over the orders, every pair's wait enforced: the optimum
    best = float("inf")
    for order in itertools.permutations(range(3)):
        launch = {}
        for j in order:
            launch[j] = max([launch[i] + gap[i, j] for i in launch], default=0.0)
        best = min(best, max(launch.values()))
    assert best == 9.0
    assert ordering_bound(gap) == 7.0  # the bound: consecutive waits only
    code = next(c for c in nb.cells if c.cell_type == "code" and "ordering_bound(gap)" in c.source)
    shown = "".join(o.get("text", "") for o in code.outputs)
    assert f"shortest take-off: {best:g} s" in shown and "ordering_bound: 7 s" in shown
    solution = text[text.index("{solution-start} ex-ch5-bound"):]
    assert "9 s" in solution.split("{solution-end}")[0] and "lower bound" in solution


def test_the_built_book_shows_chapter_numbers_in_exercise_links(html_dir):
    page = (html_dir / "book" / "teaching.html").read_text(encoding="utf-8")
    found = exercises()
    number, _, title = found["ex-ch5-bound"][1].partition(" ")
    assert f"Exercise {number} ({title})" in page
    # no link text with a book-wide number (an integer alone) is left
    texts = re.findall(r'<span class="std std-ref">(Exercise [^<]*)</span>', page)
    assert texts and all(re.match(r"Exercise \d+\.\d+ \(", t) for t in texts), texts
