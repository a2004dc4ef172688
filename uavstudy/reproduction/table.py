"""The verdict table: one row per claim (and per table cell), its file, its counts, its rendering.

Chapter 8 writes the table to ``data/results/verdicts.csv`` with the columns
:data:`VERDICT_COLUMNS`, so that readers and tests can use it. Every row carries
the numbers its rule reads, not only its prose, so that a referee can recompute
each of its verdicts from the file alone:

* a ``value``: ``quantity``, ``paper_value``, ``ours_median``, ``ours_low``,
  ``ours_high`` (the 5-95 % range over the seeds), ``n_seeds``, and the numbers
  of its second reading where that reading uses other numbers
  (``second_median``, ``second_low``, ``second_high``);
* a ``comparison``: ``quantity`` ``difference``, ``better`` (``lower`` or
  ``higher``: which side of 0 is A's win), ``ours_median``, ``ours_low``,
  ``ours_high`` of the paired differences A - B, ``share_better`` (the share of
  the pairs A wins) and ``n_seeds`` (the pairs);
* a ``property``: the number its test reads, ``ours_value`` (and
  ``second_value`` for the second reading), the ``threshold`` and ``better``
  (``lower``: it holds below the threshold; ``higher``: above);
* a ``ranking``: its ranked items as parts (each with ``paper_value`` and
  ``ours_median``), ``threshold`` (how many best ones the paper names),
  ``better`` (``lower``: the lowest is best) and rho with its bootstrap interval
  as ``second_median``, ``second_low``, ``second_high``.

A claim that compares several quantities, or a table's row of cells, is made of
*parts*: rows whose ``part_of`` names it, each with its own numbers and
verdicts (level ``part``, or ``table cell`` for the cells of the paper's
tables); the claim is reproduced, by each reading, when every part is. A
sensitivity reading that the row's own rule reads has its numbers in
``sensitivity_median``, ``sensitivity_low``, ``sensitivity_high`` and, for a
comparison, ``sensitivity_share_better``. Every row names the contribution of
the paper it bears on and whether it holds by construction.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import pandas as pd

import math

from .._checks import InputError, choice
from .policy import BY_CONSTRUCTION, KINDS, VERDICTS

__all__ = [
    "CONTRIBUTIONS",
    "COUNTED_LEVELS",
    "LEVELS",
    "NUMERIC_COLUMNS",
    "QUANTITIES",
    "VERDICT_COLUMNS",
    "Claim",
    "by_section",
    "comparison_numbers",
    "contribution_of",
    "counts_by_contribution",
    "rule_numbers",
    "verdict_counts",
    "verdict_markdown",
    "verdict_table",
    "write_verdicts",
]

#: A row is a claim of the paper, one cell of one of its tables (counted apart), or a part of
#: a claim (one quantity of several it compares, one item it ranks; never counted).
LEVELS = ("claim", "table cell", "part")

#: The levels the counts are given for.
COUNTED_LEVELS = ("claim", "table cell")

#: The paper's contributions a claim bears on (its abstract and section 1), and the study's.
CONTRIBUTIONS = ("prediction", "the activation", "ICDAB", "take-off")

#: What a row's numbers measure: a value's tolerance (``other``: a row of rows), a
#: comparison's paired ``difference``, a ranked item's ``rank``.
QUANTITIES = ("mse", "percent", "count", "other", "difference", "rank")

#: Columns of ``data/results/verdicts.csv``, in order.
VERDICT_COLUMNS = ("id", "section", "claim", "contribution", "kind", "level", "part_of",
                   "by_construction", "paper", "ours", "quantity", "better", "threshold",
                   "paper_value", "ours_median", "ours_low", "ours_high", "n_seeds",
                   "share_better", "ours_value", "second_median", "second_low",
                   "second_high", "second_value", "sensitivity_median", "sensitivity_low",
                   "sensitivity_high", "sensitivity_share_better", "verdict",
                   "second_verdict", "second_reading", "sensitivity_verdict",
                   "sensitivity_reading", "rule", "evidence", "evidence_ref", "authors_data",
                   "note")

#: The numeric columns (written empty where a row has no such number).
NUMERIC_COLUMNS = ("threshold", "paper_value", "ours_median", "ours_low", "ours_high",
                   "n_seeds", "share_better", "ours_value", "second_median", "second_low",
                   "second_high", "second_value", "sensitivity_median", "sensitivity_low",
                   "sensitivity_high", "sensitivity_share_better")

#: The claims of the paper's new activation (section 3.2 and its comparisons in 4.1).
_ACTIVATION_IDS = ("4.1-3", "4.1-5", "4.1-7", "4.1-9", "4.1-10", "4.1-11")


def contribution_of(claim_id: str) -> str:
    """The contribution a claim bears on, from its id (section 1 names them).

    Examples
    --------
    >>> [contribution_of(i) for i in ("1-3", "4.2-7", "3.2-1", "4.1-T5-mse-relu", "2-1")]
    ['take-off', 'ICDAB', 'the activation', 'prediction', 'prediction']
    >>> contribution_of("4.1-T5-mse-adaptoswelligauss"), contribution_of("4.1-3/relu")
    ('the activation', 'the activation')
    """
    cid = str(claim_id).split("/")[0]  # a part bears on its claim's contribution
    if cid == "1-3":
        return "take-off"
    if cid.startswith(("1-", "4.2")):
        return "ICDAB"
    if cid.startswith("3.2") or cid in _ACTIVATION_IDS or "adaptoswelligauss" in cid:
        return "the activation"
    return "prediction"


def comparison_numbers(result: dict, sensitivity: dict | None = None) -> dict:
    """A comparison row's numbers, from :func:`~uavstudy.reproduction.comparison_verdict`.

    ``result`` gives the main reading's (the paired differences' median and 5-95 %
    range, the share A wins, the pairs, the better side); ``sensitivity``, where
    given, the sensitivity reading's, read by the same rule.

    Examples
    --------
    >>> from uavstudy.reproduction import comparison_verdict
    >>> n = comparison_numbers(comparison_verdict([1, 2, 3, 4, 5], [2, 4, 3, 6, 7]))
    >>> n["ours_median"], n["share_better"], n["n_seeds"], n["better"]
    (-2.0, 0.8, 5, 'lower')
    """
    out = {"quantity": "difference", "better": result["better"],
           "ours_median": result["median_difference"], "ours_low": result["low_difference"],
           "ours_high": result["high_difference"], "share_better": result["share_better"],
           "n_seeds": int(result["n"]) if result["n"] else None}
    if sensitivity is not None:
        out.update(sensitivity_median=sensitivity["median_difference"],
                   sensitivity_low=sensitivity["low_difference"],
                   sensitivity_high=sensitivity["high_difference"],
                   sensitivity_share_better=sensitivity["share_better"])
    return out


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
    verdict, second_verdict : str
        By the main rule and by the second reading (named as the policy names it).
    second_reading : str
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
    level : {'claim', 'table cell', 'part'}
    part_of : str
        The id of the claim this row is a part of ('' for none).
    contribution : str
        One of :data:`CONTRIBUTIONS` (default: :func:`contribution_of` the id).
    by_construction : bool or None
        The claim holds by construction (default: listed in
        :data:`~uavstudy.reproduction.policy.BY_CONSTRUCTION`); its reason joins the note.
    quantity : str
        What the row's numbers measure, one of :data:`QUANTITIES` ('' where it has none).
    better : str
        A comparison's better side of the difference A - B, a property's side of its
        threshold, a ranking's best end: ``'lower'`` or ``'higher'`` ('' for a value).
    threshold : float
        A property's threshold; a ranking's count of best ones (how many the paper
        names). NaN elsewhere.
    paper_value, ours_median, ours_low, ours_high : float
        The paper's number, and our median and 5-95 % range over the seeds (observed
        values: with five seeds the extremes): of the value for a ``value`` row or a
        ranked item, of the paired differences for a comparison. NaN elsewhere.
    n_seeds : int or None
        Seeds (or swarms, or pairs) behind ours.
    share_better : float
        A comparison's share of the pairs in which A is better.
    ours_value, second_value : float
        The one number a property's test reads, by the main and the second reading.
    second_median, second_low, second_high : float
        The numbers of a second reading that measures something else (the literal
        SMAPE, the authors' counting rule, a ranking's rho and its interval); NaN
        where the second reading reads the same numbers (the range alone, the median
        alone).
    sensitivity_median, sensitivity_low, sensitivity_high, sensitivity_share_better : float
        The numbers of the sensitivity reading, read by the row's own rule.
    sensitivity_verdict, sensitivity_reading : str
        A labelled sensitivity reading (continuous time, the pads left out, the study's
        flyable padding) and its verdict by the main rule; never counted.
    """

    id: str
    section: str
    claim: str
    kind: str
    paper: str
    ours: str
    verdict: str
    second_verdict: str
    second_reading: str
    rule: str
    evidence: str
    evidence_ref: str = ""
    authors_data: str = ""
    note: str = ""
    level: str = "claim"
    contribution: str = ""
    by_construction: bool | None = None
    quantity: str = ""
    paper_value: float = math.nan
    ours_median: float = math.nan
    ours_low: float = math.nan
    ours_high: float = math.nan
    n_seeds: int | None = None
    second_median: float = math.nan
    second_low: float = math.nan
    second_high: float = math.nan
    sensitivity_verdict: str = ""
    sensitivity_reading: str = ""
    part_of: str = ""
    better: str = ""
    threshold: float = math.nan
    share_better: float = math.nan
    ours_value: float = math.nan
    second_value: float = math.nan
    sensitivity_median: float = math.nan
    sensitivity_low: float = math.nan
    sensitivity_high: float = math.nan
    sensitivity_share_better: float = math.nan

    def __post_init__(self):
        if not isinstance(self.claim, str) or not self.claim:
            raise InputError("a claim needs its text")
        choice(self.kind, "kind", KINDS)
        choice(self.verdict, "verdict", VERDICTS)
        choice(self.second_verdict, "second_verdict", VERDICTS)
        choice(self.level, "level", LEVELS)
        if self.sensitivity_verdict:
            choice(self.sensitivity_verdict, "sensitivity_verdict", VERDICTS)
        if not self.contribution:
            object.__setattr__(self, "contribution", contribution_of(self.id))
        choice(self.contribution, "contribution", CONTRIBUTIONS)
        if self.by_construction is None:
            built = self.id in BY_CONSTRUCTION
            object.__setattr__(self, "by_construction", built)
            if built:
                why = f"holds by construction: {BY_CONSTRUCTION[self.id]}"
                object.__setattr__(self, "note", f"{why}; {self.note}" if self.note else why)
        if self.kind == "value" or self.quantity:
            choice(self.quantity, "quantity", QUANTITIES)
        if self.better:
            choice(self.better, "better", ("lower", "higher"))
        if self.level == "part" and not self.part_of:
            raise InputError(f"part {self.id!r} must name the claim it is part of")

_SECTIONS = ("abstract", "1", "2", "3.2", "4", "4.1", "4.2")


def by_section(claims) -> list:
    """The claims in the order of the paper's sections (abstract, 1, 2, 3.2, 4, 4.1, 4.2), the
    table cells after every claim; the order within a section is kept, so a claim's
    parts stay after it.

    Examples
    --------
    >>> c = [Claim(id=i, section=s, claim="c", kind="property", paper="", ours="",
    ...            verdict="reproduced", second_verdict="reproduced",
    ...            second_reading="", rule="", evidence="")
    ...      for i, s in (("a", "4.2"), ("b", "abstract, 1"), ("c", "4.1, Table 5"))]
    >>> [x.id for x in by_section(c)]
    ['b', 'c', 'a']
    """
    def rank(c):
        head = c.section.split(",")[0].split(" ")[0]
        return (c.level == "table cell", _SECTIONS.index(head) if head in _SECTIONS else 99)

    return sorted(claims, key=rank)


def verdict_table(claims) -> pd.DataFrame:
    """The claims as a table with the columns of :data:`VERDICT_COLUMNS`, ids unique.

    Text columns are '' where empty; the numeric columns are NaN where a row has no
    number (written empty to the file).
    """
    rows = [asdict(c) if isinstance(c, Claim) else dict(c) for c in claims]
    table = pd.DataFrame(rows, columns=list(VERDICT_COLUMNS))
    numeric = list(NUMERIC_COLUMNS)
    table[numeric] = table[numeric].astype(float)
    text = [c for c in table.columns if c not in numeric and c != "by_construction"]
    table[text] = table[text].fillna("")
    table["by_construction"] = table["by_construction"].fillna(False).astype(bool)
    table["n_seeds"] = pd.array(table["n_seeds"], dtype="Int64")
    dup = table["id"][table["id"].duplicated()].tolist()
    if dup:
        raise InputError(f"claim ids must be unique; repeated: {', '.join(map(str, dup))}")
    orphans = sorted(set(table["part_of"]) - {""} - set(table["id"]))
    if orphans:
        raise InputError(f"parts name claims the table does not hold: {', '.join(orphans)}")
    return table


def _as_bool(series: pd.Series) -> pd.Series:
    """``by_construction`` as booleans, from the table or from the file ('True'/'False')."""
    return series.map(lambda v: v if isinstance(v, bool) else str(v).strip().lower() == "true")


def verdict_counts(table: pd.DataFrame, column: str = "verdict",
                   level: str | None = "claim", by_construction: bool = False) -> pd.Series:
    """How many rows got each verdict (every verdict listed, zeros included).

    ``level`` keeps the claims (default) or the table cells; None counts both (parts,
    never). Rows that hold by construction are left out, unless ``by_construction``.
    """
    if "level" in table.columns:
        if level is None:
            table = table[table["level"].isin(COUNTED_LEVELS)]
        else:
            table = table[table["level"] == choice(level, "level", LEVELS)]
    if not by_construction and "by_construction" in table.columns:
        table = table[~_as_bool(table["by_construction"])]
    return table[column].value_counts().reindex(list(VERDICTS), fill_value=0)


def counts_by_contribution(table: pd.DataFrame, column: str = "verdict") -> pd.DataFrame:
    """The verdicts per contribution of the paper, claims and table cells apart.

    Returns
    -------
    pandas.DataFrame
        Indexed by (contribution, level): one column per verdict (the rows that
        hold by construction left out) and ``holds by construction``; the
        contributions of :data:`CONTRIBUTIONS` in order, levels without rows left out.
    """
    built = _as_bool(table["by_construction"])
    rows = {}
    for contribution in CONTRIBUTIONS:
        for level in COUNTED_LEVELS:
            sub = table[(table["contribution"] == contribution) & (table["level"] == level)]
            if sub.empty:
                continue
            counts = verdict_counts(sub, column, level=level).to_dict()
            counts["holds by construction"] = int(built[sub.index].sum())
            rows[(contribution, level)] = counts
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index.names = ["contribution", "level"]
    return out


def write_verdicts(table: pd.DataFrame, path) -> None:
    """Write the verdict table to ``path`` (CSV) atomically; numbers at ten significant digits."""
    from .._io import write_text_atomic

    missing = [c for c in VERDICT_COLUMNS if c not in table.columns]
    if missing:
        raise InputError(f"the verdict table lacks column(s) {', '.join(missing)}")
    write_text_atomic(path, table[list(VERDICT_COLUMNS)].to_csv(
        index=False, lineterminator="\n", float_format="%.10g"))


def _g(x) -> str:
    return f"{float(x):.4g}"


def rule_numbers(row, table: pd.DataFrame | None = None) -> str:
    """The numbers a row's rule reads, in words: what a referee recomputes its verdicts from.

    ``table`` (the whole verdict table) lets a claim made of parts summarise them.

    Examples
    --------
    >>> from uavstudy.reproduction import comparison_verdict
    >>> c = Claim(id="x", section="1", claim="c", kind="comparison", paper="", ours="",
    ...           verdict="reproduced", second_verdict="reproduced", second_reading="",
    ...           rule="", evidence="",
    ...           **comparison_numbers(comparison_verdict([1, 2, 3, 4, 5], [2, 4, 3, 6, 7])))
    >>> rule_numbers(verdict_table([c]).iloc[0])
    'A - B: -2 [-2, 0] (median [5-95 %]); A better (lower) in 80% of 5 pairs'
    """
    def has(column):
        v = row.get(column, math.nan)
        return v is not None and v != "" and not pd.isna(v)

    kind = row["kind"]
    if table is not None and kind != "ranking" and (table["part_of"] == row["id"]).any():
        parts = table[table["part_of"] == row["id"]]
        what = "cells" if (parts["level"] == "table cell").all() else "parts"
        if len(parts) <= 2:
            return f"its {len(parts)} {what}: " + "; ".join(
                f"{p['id']}: {rule_numbers(p)}" for _, p in parts.iterrows())
        return f"its {len(parts)} {what}, each with its numbers"
    if kind == "value" and has("ours_median"):
        over = "swarms" if row["quantity"] == "count" else "seeds"
        out = (f"paper {_g(row['paper_value'])}; ours {_g(row['ours_median'])} "
               f"[{_g(row['ours_low'])}, {_g(row['ours_high'])}] over {int(row['n_seeds'])} "
               f"{over} ({row['quantity']})")
        if has("second_median"):
            out += (f"; second reading's {_g(row['second_median'])} "
                    f"[{_g(row['second_low'])}, {_g(row['second_high'])}]")
    elif kind == "comparison" and has("share_better"):
        out = (f"A - B: {_g(row['ours_median'])} [{_g(row['ours_low'])}, "
               f"{_g(row['ours_high'])}] (median [5-95 %]); A better ({row['better']}) in "
               f"{float(row['share_better']):.0%} of {int(row['n_seeds'])} pairs")
        if has("sensitivity_share_better"):
            out += (f"; sensitivity {_g(row['sensitivity_median'])}, better in "
                    f"{float(row['sensitivity_share_better']):.0%}")
    elif kind == "property" and (has("ours_value") or has("second_value")):
        side = "below" if row["better"] == "lower" else "above"
        got = [f"{name} {_g(row[c])}" for name, c in (("ours", "ours_value"),
                                                      ("second reading's", "second_value"))
               if has(c)]
        out = f"{', '.join(got)}; holds {side} {_g(row['threshold'])}"
    elif kind == "ranking" and has("threshold"):
        out = (f"the best {int(row['threshold'])} of its items (lowest {row['quantity']}); "
               f"rho {_g(row['second_median'])} [{_g(row['second_low'])}, "
               f"{_g(row['second_high'])}]")
    else:
        return "none: not determinable by its rule"
    return out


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
    names = {"second_verdict": "second verdict", "evidence_ref": "evidence",
             "verdicts": "verdict (second verdict)",
             "second_reading": "what the second reading changes",
             "sensitivity_verdict": "sensitivity verdict",
             "sensitivity_reading": "sensitivity reading",
             "authors_data": "the authors' dataset"}
    headers = list(headers) if headers is not None else [names.get(c, c) for c in columns]
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(columns)]
    for _, row in table.iterrows():
        cells = []
        for c in columns:
            if c == "verdicts":
                built = " *(holds by construction)*" if _as_bool(
                    pd.Series([row.get("by_construction", False)])).iloc[0] else ""
                cells.append(f"**{row['verdict']}** ({row['second_verdict']}){built}")
                continue
            v = row[c]
            if c == "evidence_ref":
                cells.append(_link(v))
            elif c in ("verdict", "second_verdict"):
                cells.append(f"**{v}**" if c == "verdict" else str(v))
            else:
                cells.append(_cell(v))
        lines.append("| " + " | ".join(cells) + " |")
    if css_class:
        lines = [f"```{{container}} {css_class}", "", *lines, "```"]
    return "\n".join(lines)
