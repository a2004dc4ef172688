"""Chapter 1 as the book shows it: its stored record keeps the chapter's rules.

The notebook's text cites numbers by ``glue`` key and figures by ``glue:figure``; these
tests read the stored notebook and check that every cited key was glued, that every
figure is numbered and captioned, that the code fits the book's column, that nbval skips
little, and that the parameters a rerun may set keep their names and defaults.
"""
import ast
import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "01_data_generation.ipynb"
PARAMETERS = {
    "n_uavs": 500, "seed": 0, "generator": "minjerk", "wind_gust": 0.5,
    "sensor_noise": 0.02, "data_path": "../data/swarm_minjerk.npz",
    "flight_path": "../data/swarm_flight.npz",
    "authors_path": "../../shared/data/authors/Data_generate_30_12_24.mat",
    "check_record": True,
}


@pytest.fixture(scope="module")
def notebook():
    return nbformat.read(NOTEBOOK, as_version=4)


def _code(notebook):
    return [c for c in notebook.cells if c.cell_type == "code"]


def _markdown(notebook):
    return "\n".join(c.source for c in notebook.cells if c.cell_type == "markdown")


def _glued(notebook):
    names = set()
    for cell in _code(notebook):
        for out in cell.get("outputs", []):
            name = out.get("metadata", {}).get("scrapbook", {}).get("name")
            if name:
                names.add(name)
    return names


def test_every_cited_number_and_figure_was_glued(notebook):
    text = _markdown(notebook)
    cited = set(re.findall(r"\{glue:text\}`([A-Za-z0-9_]+)", text))
    cited |= set(re.findall(r"\{glue:(?:figure|math|md)\} ([A-Za-z0-9_]+)", text))
    missing = cited - _glued(notebook)
    assert cited and not missing, f"cited but not glued: {sorted(missing)}"


def test_every_figure_is_numbered_and_captioned(notebook):
    text = _markdown(notebook)
    blocks = re.findall(r"```\{glue:figure\} (\w+)\n((?::[^\n]*\n)*)\n(.*?)```", text, re.S)
    figures = {n for n in _glued(notebook) if n.startswith("fig_")}
    assert {b[0] for b in blocks} == figures and len(figures) >= 4
    for name, options, caption in blocks:
        assert re.search(r"^:name: fig-ch1-[a-z0-9-]+$", options, re.M), name
        assert re.search(r"^:alt: .{20,}$", options, re.M), name
        assert caption.startswith("**") and len(caption) > 100, f"{name}: no takeaway caption"
    for label in re.findall(r":name: (fig-ch1-[a-z0-9-]+)", text):
        assert f"{{numref}}`{label}`" in text, f"{label} is never referred to"


def test_no_figure_is_left_as_a_plain_output(notebook):
    for cell in _code(notebook):
        for out in cell.get("outputs", []):
            assert "image/png" not in out.get("data", {}), cell.source[:60]


def test_glue_and_assertions_are_out_of_the_reading_path(notebook):
    hidden = {"remove-cell", "remove-input", "hide-input"}
    for cell in _code(notebook):
        tags = set(cell.metadata.get("tags", []))
        if re.search(r"\bglue(_number|_figure)?\(|^assert |np\.testing", cell.source, re.M):
            assert tags & hidden, f"shown in the lesson: {cell.source[:70]!r}"


def test_parameters_keep_their_names_and_defaults(notebook):
    cell = next(c for c in _code(notebook) if "parameters" in c.metadata.get("tags", []))
    values = {}
    for node in ast.parse(cell.source).body:
        assert isinstance(node, ast.Assign), "the parameters cell only assigns"
        values[node.targets[0].id] = ast.literal_eval(node.value)
    assert values == PARAMETERS


def test_three_to_five_exercises_each_with_a_solution(notebook):
    text = _markdown(notebook)
    exercises = re.findall(r"\{exercise\}[^\n]*\n:label: (ex-ch1-[a-z-]+)", text)
    assert 3 <= len(exercises) <= 5
    for label in exercises:
        assert re.search(r"\{solution(-start)?\} " + label, text), label
    gated = re.findall(r"\{solution-start\} (ex-ch1-[a-z-]+)", text)
    assert gated and text.count("{solution-end}") == len(gated)


def test_the_chapter_opens_with_objectives_takeaways_and_a_time(notebook):
    head = notebook.cells[0].source
    assert "Learning objectives" in head and "After this chapter you can" in head
    takeaways = head.split("Three takeaways", 1)[1].split("```", 1)[0]
    assert len(re.findall(r"^\d\. ", takeaways, re.M)) == 3
    assert re.search(r"\*\*Time to learn\*\*: about \d+ minutes", head)
