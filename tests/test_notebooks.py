"""The standards every notebook of the book meets, read from the committed records.

Each chapter is a lesson (issue 10): it opens with objectives, three takeaways and a time,
keeps its code within the book's column, declares its parameters in one tagged cell, ends
with three to five exercises that each have a solution, and leaves at most a tenth of what
it shows unchecked by nbval. Chapter-specific checks live in ``test_chapter1_notebook.py``
and ``test_chapter_records.py``.
"""
import ast
import re
from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
COLUMN = 88


def _read(path):
    return nbformat.read(path, as_version=4)


def _code(nb):
    return [c for c in nb.cells if c.cell_type == "code"]


def _markdown(nb):
    return "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")


def _toc_files():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    found = set()

    def walk(entries):
        for entry in entries:
            if "file" in entry:
                found.add(entry["file"])
            walk(entry.get("sections", []))

    for part in toc["parts"]:
        walk(part["chapters"])
    return found


def test_there_are_notebooks_and_each_is_in_the_table_of_contents():
    assert len(NOTEBOOKS) >= 6
    missing = {f"notebooks/{p.stem}" for p in NOTEBOOKS} - _toc_files()
    assert not missing, missing


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_code_line_fits_the_books_column(path):
    long = [(i, len(line)) for i, cell in enumerate(_read(path).cells)
            if cell.cell_type == "code"
            for line in cell.source.splitlines() if len(line) > COLUMN]
    assert not long, f"(cell, length) of code lines over {COLUMN} characters: {long}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_one_parameters_cell_of_plain_assignments(path):
    cells = [c for c in _code(_read(path)) if "parameters" in c.metadata.get("tags", [])]
    assert len(cells) == 1
    body = ast.parse(cells[0].source).body
    assert body and all(isinstance(node, ast.Assign) for node in body)
    names = [t.id for node in body for t in node.targets]  # papermill overrides names
    assert len(names) == len(set(names)), names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_a_chapter_that_asserts_can_turn_its_record_checks_off(path):
    # a rerun on other data must not fail on what the stored text says of the record
    from uavstudy.book import RECORD_CHECKS, declared_parameters

    code = "\n".join(c.source for c in _code(_read(path)))
    if re.search(r"^\s*assert ", code, re.M):
        assert declared_parameters(path).get(RECORD_CHECKS) == "True"
        assert f"if {RECORD_CHECKS}" in code or f"{RECORD_CHECKS} and" in code


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_record_has_no_error_and_was_executed_in_order(path):
    code = _code(_read(path))
    errors = [i for i, c in enumerate(code) for o in c.get("outputs", [])
              if o.get("output_type") == "error" or o.get("name") == "stderr"]
    assert not errors, f"code cells with an error or a warning in the record: {errors}"
    counts = [c.get("execution_count") for c in code if c.source.strip()]
    assert None not in counts, "a code cell of the record was never executed"
    assert counts == sorted(counts)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_it_opens_with_objectives_three_takeaways_and_a_time(path):
    head = _read(path).cells[0].source
    assert head.startswith("# ")
    assert "Learning objectives" in head and "you can" in head
    takeaways = head.split("Three takeaways", 1)[1].split("```", 1)[0]
    assert len(re.findall(r"^\d\. ", takeaways, re.M)) == 3
    assert re.search(r"\*\*Time to learn\*\*: [^\n]*\d+ minutes", head)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_three_to_five_exercises_each_with_one_solution(path):
    text = _markdown(_read(path))
    labels = re.findall(r"\{exercise\}[^\n]*\n:label: ([\w-]+)", text)
    assert 3 <= len(labels) <= 5, labels
    assert len(set(labels)) == len(labels)
    for label in labels:
        assert len(re.findall(r"\{solution(?:-start)?\} " + label + r"\n", text)) == 1, label
    assert text.count("{solution-start}") == text.count("{solution-end}")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_nbval_checks_nine_tenths_of_what_the_notebook_shows(path):
    shown = [c for c in _code(_read(path)) if c.get("outputs")]
    ignored = [c for c in shown if "nbval-ignore-output" in c.metadata.get("tags", [])]
    assert len(ignored) <= max(1, len(shown) // 10), (len(ignored), len(shown))


def test_nbval_checks_nine_tenths_of_the_book():
    shown = [c for p in NOTEBOOKS for c in _code(_read(p)) if c.get("outputs")]
    ignored = [c for c in shown if "nbval-ignore-output" in c.metadata.get("tags", [])]
    assert len(ignored) <= 0.1 * len(shown), (len(ignored), len(shown))


def test_exercise_labels_are_unique_across_the_book():
    labels = [label for p in NOTEBOOKS for label in
              re.findall(r"\{exercise\}[^\n]*\n:label: ([\w-]+)", _markdown(_read(p)))]
    assert len(labels) == len(set(labels))
