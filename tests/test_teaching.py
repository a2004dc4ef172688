"""The course plan of ``book/teaching.md`` keeps its arithmetic and its measurements.

Every session's activities in class add up to 90 minutes; every exercise of every chapter
is in the page's table of workloads; and the words of each assigned reading, counted
again on the chapters by the page's rule (the prose, the text of the tables a chapter
prints and the captions; code, mathematics and directive options left out), are within a
tenth of what the table says, so that a chapter that grows is re-timed.
"""
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "book" / "teaching.md"

#: Each reading of the page's table: (chapter, first heading, heading it stops before).
READINGS = {
    "R2": ("08", "# Chapter 8", "## Imports"),
    "R3": ("08", "## 8.1", "## 8.3"),
    "R4": ("08", "## 8.3", "## 8.4"),
    "R5": ("08", "## 8.4", "## Exercises"),
    "R6": ("01", "## 1.1", "## 1.3"),
    "R7": ("01", "## 1.3", "## 1.4"),
    "R8": ("01", "## 1.4", "## Exercises"),
    "R10": ("02", "## 2.4", "## 2.6"),
    "R11": ("02", "## 2.6", "## 2.9"),
    "R12": ("02", "## 2.9", "## Exercises"),
    "R14": ("03", "## 3.2", "## 3.4"),
    "R15": ("03", "## 3.4", "## Exercises"),
    "R18": ("04", "## Batching", "## Flyable"),
    "R19": ("04", "## Flyable", "## The authors'"),
    "R20": ("04", "## The authors'", "## Exercises"),
    "R22": ("07", "## The record", "## Exercises"),
    "R23": ("10", "# Chapter 10", "## Exercises"),
}


def words(text: str) -> int:
    """Words a reader reads in MyST text, by the page's rule."""
    text = re.sub(r"```\{glue:figure\}[^\n]*\n(:[^\n]*\n)*", " ", text)
    text = re.sub(r"^```(bash|python)?\n.*?^```", " ", text, flags=re.S | re.M)
    text = re.sub(r"^\s*:[\w-]+:.*$", " ", text, flags=re.M)
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.S)
    text = re.sub(r"\{glue:text\}`[^`]*`", " N ", text)
    text = re.sub(r"\{(term|ref|doc|numref|cite)\}`([^`<]*)(<[^`]*>)?`", r" \2 ", text)
    text = re.sub(r"^\([\w-]+\)=$", " ", text, flags=re.M)
    text = re.sub(r"```\{?[\w:-]*\}?", " ", text)
    return len(re.findall(r"[A-Za-z0-9][\w'.,%-]*", text))


def counted(chapter: str, start: str, stop: str) -> int:
    path = next((ROOT / "notebooks").glob(f"{chapter}_*.ipynb"))
    nb = nbformat.read(path, as_version=4)
    total, on = 0, False
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for part in re.split(r"^(#{1,3} [^\n]*)$", cell.source, flags=re.M):
                if re.match(r"^#{1,3} ", part):
                    on = (on or part.startswith(start)) and not part.startswith(stop)
                    continue
                total += words(part) if on else 0
        elif on and "remove-cell" not in cell.metadata.get("tags", []):
            for out in cell.get("outputs", []):
                total += words(out.get("data", {}).get("text/markdown", ""))
    return total


def page() -> str:
    return PAGE.read_text(encoding="utf-8")


def test_every_session_in_class_adds_up_to_90_minutes():
    sessions = re.findall(r"^### Session (\d)\..*?\n(.*?)(?=^### |^## )", page(),
                          flags=re.S | re.M)
    assert [n for n, _ in sessions] == list("123456")
    for n, body in sessions:
        in_class = re.search(r"\*\*In class \(90 min\)\*\*:(.*?)(?=\n- \*\*)", body, flags=re.S)
        assert in_class, n
        text = re.sub(r"\{ref\}`[^`]*`", "", in_class.group(1))  # exercise titles hold digits
        minutes = [int(m) for m in re.findall(r"\((\d+)\)", text)]
        assert sum(minutes) == 90, (n, minutes)


def test_every_exercise_is_timed():
    table = page().split("| exercise | session |", 1)[1].split("\n\n", 1)[0]
    timed = set(re.findall(r"<(ex-ch\d+-[\w-]+)>", table))
    labels = set()
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        labels |= {m for c in nb.cells if c.cell_type == "markdown"
                   for m in re.findall(r":label: (ex-[\w-]+)", c.source)}
    assert timed == labels
    for row in table.splitlines()[2:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert re.fullmatch(r"\d+", cells[-1]) and int(cells[-1]) % 5 == 0, row


@pytest.mark.parametrize("reading", READINGS)
def test_each_reading_has_the_words_the_table_says(reading):
    row = re.search(rf"^\| {reading} \| [^|]* \| (\d+) \|", page(), flags=re.M)
    assert row, reading
    stated = int(row.group(1))
    found = counted(*READINGS[reading])
    assert abs(found - stated) <= 0.1 * stated, (reading, found, stated)
