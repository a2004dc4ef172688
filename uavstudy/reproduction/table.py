"""The verdict table: one row per claim (and per table cell), its file, its counts, its rendering.

Chapter 5 writes the table to ``data/results/verdicts.csv`` with the columns
:data:`VERDICT_COLUMNS`, so that readers and tests can use it.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import pandas as pd

from .._checks import InputError, choice
from .policy import KINDS, VERDICTS

__all__ = [
    "LEVELS",
    "VERDICT_COLUMNS",
    "Claim",
    "by_section",
    "verdict_counts",
    "verdict_markdown",
    "verdict_table",
    "write_verdicts",
]

#: A row is a claim of the paper, or one cell of one of its tables (counted apart).
LEVELS = ("claim", "table cell")

#: Columns of ``data/results/verdicts.csv``, in order.
VERDICT_COLUMNS = ("id", "section", "claim", "kind", "level", "paper", "ours", "verdict",
                   "alternative_verdict", "alternative_reading", "rule", "evidence",
                   "evidence_ref", "authors_data", "note")


@dataclass(frozen=True)
class Claim:
    """One row of the verdict table: a claim, both numbers and verdicts, the rule, the evidence.

    Attributes
    ----------
    id : str
        Stable identifier, numbered by the paper's section (e.g. ``"4.2-3"``).
    section : str
        Where the paper makes the claim.
    claim : str
        What it says, in short.
    kind : {'value', 'comparison', 'ranking', 'property'}
    paper, ours : str
        The paper's value and ours (median and range where seeds enter), as text.
    verdict, alternative_verdict : str
        By the main rule and by the second reading.
    alternative_reading : str
        What the second reading changes.
    rule : str
        The rule applied, in words.
    evidence : str
        The chapter section that shows the evidence, in words.
    evidence_ref : str
        Its MyST label (the book links it).
    authors_data : str
        What the authors' dataset shows, where it was present ('' otherwise).
    note : str
        Anything else the verdict depends on (e.g. an accidental agreement).
    level : {'claim', 'table cell'}
    """

    id: str
    section: str
    claim: str
    kind: str
    paper: str
    ours: str
    verdict: str
    alternative_verdict: str
    alternative_reading: str
    rule: str
    evidence: str
    evidence_ref: str = ""
    authors_data: str = ""
    note: str = ""
    level: str = "claim"

    def __post_init__(self):
        if not isinstance(self.claim, str) or not self.claim:
            raise InputError("a claim needs its text")
        choice(self.kind, "kind", KINDS)
        choice(self.verdict, "verdict", VERDICTS)
        choice(self.alternative_verdict, "alternative_verdict", VERDICTS)
        choice(self.level, "level", LEVELS)


_SECTIONS = ("abstract", "1", "2", "3.2", "4", "4.1", "4.2")


def by_section(claims) -> list:
    """The claims in the order of the paper's sections (abstract, 1, 2, 3.2, 4, 4.1, 4.2), the
    table cells after every claim; the order within a section is kept.

    Examples
    --------
    >>> c = [Claim(id=i, section=s, claim="c", kind="property", paper="", ours="",
    ...            verdict="reproduced", alternative_verdict="reproduced",
    ...            alternative_reading="", rule="", evidence="")
    ...      for i, s in (("a", "4.2"), ("b", "abstract, 1"), ("c", "4.1, Table 5"))]
    >>> [x.id for x in by_section(c)]
    ['b', 'c', 'a']
    """
    def rank(c):
        head = c.section.split(",")[0].split(" ")[0]
        return (c.level != "claim", _SECTIONS.index(head) if head in _SECTIONS else 99)

    return sorted(claims, key=rank)


def verdict_table(claims) -> pd.DataFrame:
    """The claims as a table with the columns of :data:`VERDICT_COLUMNS`, ids unique."""
    rows = [asdict(c) if isinstance(c, Claim) else dict(c) for c in claims]
    table = pd.DataFrame(rows, columns=list(VERDICT_COLUMNS)).fillna("")
    dup = table["id"][table["id"].duplicated()].tolist()
    if dup:
        raise InputError(f"claim ids must be unique; repeated: {', '.join(map(str, dup))}")
    return table


def verdict_counts(table: pd.DataFrame, column: str = "verdict",
                   level: str | None = "claim") -> pd.Series:
    """How many rows got each verdict (every verdict listed, zeros included).

    ``level`` keeps the claims (default) or the table cells; None counts both.
    """
    if level is not None and "level" in table.columns:
        table = table[table["level"] == choice(level, "level", LEVELS)]
    return table[column].value_counts().reindex(list(VERDICTS), fill_value=0)


def write_verdicts(table: pd.DataFrame, path) -> None:
    """Write the verdict table to ``path`` (CSV) atomically."""
    from .._io import write_text_atomic

    missing = [c for c in VERDICT_COLUMNS if c not in table.columns]
    if missing:
        raise InputError(f"the verdict table lacks column(s) {', '.join(missing)}")
    write_text_atomic(path, table[list(VERDICT_COLUMNS)].to_csv(index=False, lineterminator="\n"))


def _link(ref: str) -> str:
    """A MyST link: ``doc:PATH`` to a document, anything else to a label."""
    if not ref:
        return ""
    if ref.startswith("doc:"):
        return f"{{doc}}`{ref[4:]}`"
    return f"{{ref}}`{ref}`"


def _cell(text) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def verdict_markdown(table: pd.DataFrame, columns=("id", "claim", "paper", "ours", "verdicts",
                                                   "evidence_ref"),
                     headers=None, css_class: str | None = None) -> str:
    """A MyST pipe table of the rows, every text in full; ``evidence_ref`` becomes a link.

    An ``evidence_ref`` of the form ``doc:PATH`` links a document (a chapter),
    any other a label (a section). The column ``verdicts`` is the verdict with
    the second reading's beside it, in one cell (one column fewer to fit the
    page). With ``css_class`` the table is wrapped in a ``{container}`` of
    that class, which the book's stylesheet sets in a smaller type.

    Examples
    --------
    >>> t = pd.DataFrame([{"id": "1", "claim": "a | b", "evidence_ref": "methods"}])
    >>> print(verdict_markdown(t, columns=("id", "claim", "evidence_ref")))
    | id | claim | evidence |
    |---|---|---|
    | 1 | a \\| b | {ref}`methods` |
    """
    names = {"alternative_verdict": "second reading", "evidence_ref": "evidence",
             "verdicts": "verdict (second reading)",
             "alternative_reading": "what the second reading changes",
             "authors_data": "the authors' dataset"}
    headers = list(headers) if headers is not None else [names.get(c, c) for c in columns]
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(columns)]
    for _, row in table.iterrows():
        cells = []
        for c in columns:
            if c == "verdicts":
                cells.append(f"**{row['verdict']}** ({row['alternative_verdict']})")
                continue
            v = row[c]
            if c == "evidence_ref":
                cells.append(_link(v))
            elif c in ("verdict", "alternative_verdict"):
                cells.append(f"**{v}**" if c == "verdict" else str(v))
            else:
                cells.append(_cell(v))
        lines.append("| " + " | ".join(cells) + " |")
    if css_class:
        lines = [f"```{{container}} {css_class}", "", *lines, "```"]
    return "\n".join(lines)
