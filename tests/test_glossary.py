"""The glossary defines every term the course uses before the chapter that explains it, and
every chapter links the first use of each glossary term to its entry.

The course reads chapter 8 first, then chapters 1 to 7 and 9 (``book/teaching.md``), so
the terms of the take-off and flight chapters (DSatur, flyable, per-UAV, as flown, ...)
reach a reader before their chapters do: each must be in ``book/glossary.md``. A chapter's
*first use* of a term is its first occurrence in the chapter's prose (Markdown cells, code,
mathematics, headings, link targets and directive options left out; a plural counts): it
must be a ``{term}`` link to that entry.
"""
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
GLOSSARY = ROOT / "book" / "glossary.md"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

#: Terms chapter 8 and the course's first sessions use before the chapters that explain them.
REQUIRED = ("DSatur", "standard batching", "flyable", "per-UAV", "climb-first", "as flown",
            "planned against flown", "forbidden shift", "launch tolerance", "margin",
            "lower bound", "conflict graph", "take-off makespan", "in continuous time",
            "at the samples", "pad", "pads left out", "holds by construction", "main verdict",
            "second reading", "sensitivity reading", "paired comparison", "constant density")

#: Words a chapter uses in another sense than the glossary's, never as the term.
OTHER_SENSE = {
    "01_data_generation": {"cascade"},  # a cascaded control loop, not a cascade of lifts
    # the examples a network is evaluated on together (its UAVs), not the take-off's
    # batches nor a trajectory's samples
    "03_adaptoswelligauss_ablations": {"batch", "sample"},
    # a multirotor aircraft, or chapter 1's flight model: not MATLAB's guidance model
    "04_icdab_safe_radius": {"multirotor"},
    "06_safe_as_flown": {"multirotor"},
    "10_nonlinear_prediction": {"multirotor"},
}

ROLE = re.compile(r"\{term\}`([^`]*)`")


def glossary_terms() -> dict:
    """{term: its definition} of every ``{glossary}`` block of the glossary page."""
    text = GLOSSARY.read_text(encoding="utf-8")
    terms = {}
    for block in re.findall(r"```\{glossary\}\n(.*?)\n```", text, flags=re.S):
        term = None
        for line in block.splitlines():
            if line and not line.startswith(" "):
                term = line.strip()
                terms[term] = ""
            elif term and line.strip():
                terms[term] += line.strip() + " "
    return terms


def target(role_text: str) -> str:
    m = re.match(r"^(.*?)\s*<([^<>]+)>$", role_text, flags=re.S)
    return (m.group(2) if m else role_text).strip()


def _blank(m: re.Match) -> str:
    return re.sub(r"[^\n]", " ", m.group(0))


def prose(markdown: str) -> str:
    """The chapter's running text, position for position: what is not words a reader reads
    (code, mathematics, headings, directive lines and options, labels, roles other than
    ``{term}``, link targets) is blanked out, ``{term}`` roles are kept as they are."""
    out, fences = [], []  # the open fences: (backticks, a directive whose body is prose)
    for line in markdown.split("\n"):
        stripped = line.strip()
        fence = re.match(r"^(`{3,}|~{3,})(.*)$", stripped)
        keep = False
        if fence and fences and not fence.group(2).strip() and \
                len(fence.group(1)) >= len(fences[-1][0]):
            fences.pop()
        elif fence and (not fences or fences[-1][1]):
            rest = fence.group(2).strip()
            # a directive keeps its body (exercise, solution, admonition, glue:figure);
            # a code block goes whole
            fences.append((fence.group(1), rest.startswith("{") and not rest.startswith(
                ("{code", "{math"))))
        elif not (fences and not fences[-1][1]):
            keep = not (stripped.startswith(("#", ":")) or re.match(r"^\(.*\)=$", stripped)
                        or line.startswith("    "))
        out.append(line if keep else " " * len(line))
    text = "\n".join(out)
    # the {term} roles stand aside (same length, no backtick) while the rest is blanked
    roles = [(m.start(), m.group(0)) for m in ROLE.finditer(text)]
    for start, role in roles:
        text = text[:start] + "\0" * len(role) + text[start + len(role):]
    text = re.sub(r"\$\$.*?\$\$", _blank, text, flags=re.S)
    text = re.sub(r"(?<!\\)\$[^$\n]+\$", _blank, text)
    # every role but {term} loses its content; inline code goes
    text = re.sub(r"\{(?!term\})[\w:-]+\}`[^`]*`", _blank, text)
    text = re.sub(r"(?<!\})`[^`\n]*`", _blank, text)
    text = re.sub(r"\]\([^)]*\)", lambda m: "]" + " " * (len(m.group(0)) - 1), text)
    for start, role in roles:
        text = text[:start] + role + text[start + len(role):]
    return text


def pattern(term: str) -> re.Pattern:
    """The term, a plural of it, across a line break; a hyphen stays a hyphen."""
    parts = re.split(r"(\s+)", term)
    body = "".join(r"\s+" if p.isspace() else re.escape(p) for p in parts)
    return re.compile(r"(?<![\w-])" + body + r"(?:s|es)?(?![\w-])", flags=re.I)


def chapter_text(path: Path) -> str:
    nb = nbformat.read(path, as_version=4)
    return "\n".join(prose(c.source) for c in nb.cells if c.cell_type == "markdown")


def unlinked_first_uses(text: str, terms) -> list:
    """Terms whose first use in ``text`` is not a ``{term}`` link to them."""
    roles = [(m.start(), target(m.group(1))) for m in ROLE.finditer(text)]
    # a role's text is not a bare use; mask it, keeping its position
    bare = ROLE.sub(lambda m: " " * len(m.group(0)), text)
    wrong = []
    for term in terms:
        linked = [p for p, t in roles if t.lower() == term.lower()]
        found = pattern(term).search(bare)
        if found is None:
            continue
        if not linked or found.start() < linked[0]:
            line = text[:found.start()].count("\n") + 1
            wrong.append((term, line, bare[max(0, found.start() - 40):found.end() + 20]))
    return wrong


def test_the_required_terms_are_defined():
    terms = {t.lower(): d for t, d in glossary_terms().items()}
    missing = [t for t in REQUIRED if t.lower() not in terms]
    assert not missing, f"not in the glossary: {missing}"
    short = [t for t in REQUIRED if len(terms[t.lower()].split()) < 12]
    assert not short, f"defined in under a dozen words: {short}"


def test_every_term_role_names_an_entry():
    terms = {t.lower() for t in glossary_terms()}
    pages = [*NOTEBOOKS, *sorted((ROOT / "book").glob("*.md"))]
    unknown = set()
    for path in pages:
        raw = (chapter_text(path) if path.suffix == ".ipynb"
               else path.read_text(encoding="utf-8"))
        unknown |= {(path.name, target(m.group(1))) for m in ROLE.finditer(raw)
                    if target(m.group(1)).lower() not in terms}
    assert not unknown, unknown


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_each_chapter_links_the_first_use_of_every_glossary_term(path):
    terms = [t for t in glossary_terms() if t not in OTHER_SENSE.get(path.stem, ())]
    wrong = unlinked_first_uses(chapter_text(path), terms)
    assert not wrong, "\n".join(f"{t!r} first used unlinked near line {n}: ...{s}..."
                                for t, n, s in wrong)


def test_the_check_finds_an_unlinked_first_use():
    text = prose("The {term}`pads <pad>` stay.\n\nA DSatur colouring, then {term}`DSatur`.\n"
                 "```python\nmargin = 1\n```\nThe pad floor.")
    assert [t for t, *_ in unlinked_first_uses(text, ["pad", "DSatur", "margin"])] == [
        "DSatur"]
    assert unlinked_first_uses(prose("A `DSatur` call and $margin$."), ["DSatur", "margin"]) == []
    assert [t for t, *_ in unlinked_first_uses(prose("Two margins."), ["margin"])] == ["margin"]
