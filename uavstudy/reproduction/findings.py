"""The study's findings beyond the paper, and the headline record the book's front page shows.

Beyond the paper. Every chapter beyond the paper (today 5-7: the take-off
planner, the schedules as flown, the scaling study) writes
``data/results/NN_findings.json``, ``NN`` its number::

    {"chapter": "notebooks/NN_name.ipynb",
     "findings": [{"id", "contribution", "paper_claim", "title", "statement", "rule",
                   "quantity", "ours_median", "ours_low", "ours_high", "n_seeds",
                   "reference", "reference_median", "verdict"}, ...]}

:func:`read_findings` reads every such file that exists (none is an empty
table, never an error), :func:`findings_markdown` shows them, and
:func:`beside_claims` puts those with a ``paper_claim`` beside that claim's
verdict (the paper's safety claim as flown, for example). The verdict
chapter (8) calls them, and shows whatever such files exist when it runs.

:func:`write_summary_findings` writes ``data/results/findings.json``, the record
the introduction's box renders: the claims' verdict counts (those that hold by
construction left out, and listed), the headlines, and the counts per
contribution of the paper, claims and table cells apart.
"""
from __future__ import annotations

import json
import math
import numbers
from pathlib import Path

import pandas as pd

from .._checks import InputError, choice
from .table import CONTRIBUTIONS, _as_bool, _cell, counts_by_contribution, verdict_counts

__all__ = [
    "FINDING_FIELDS",
    "beside_claims",
    "findings_markdown",
    "read_findings",
    "write_summary_findings",
]

#: The fields of one finding, in the order the table shows them.
FINDING_FIELDS = ("id", "contribution", "paper_claim", "title", "statement", "rule",
                  "quantity", "ours_median", "ours_low", "ours_high", "n_seeds", "reference",
                  "reference_median", "verdict")

_QUANTITIES = ("seconds", "metres", "count", "ratio", "other")
_NUMBERS = ("ours_median", "ours_low", "ours_high", "reference_median")


def _finding(raw, where: str) -> dict:
    """One finding, checked: every field present, the numbers numbers, the words known."""
    if not isinstance(raw, dict):
        raise InputError(f"{where}: a finding must be a JSON object, got {type(raw).__name__}")
    missing = [f for f in FINDING_FIELDS if f not in raw]
    if missing:
        raise InputError(f"{where}: finding {raw.get('id', '?')!r} lacks {', '.join(missing)}")
    out = {f: raw[f] for f in FINDING_FIELDS}
    name = f"{where}, finding {out['id']!r}"
    choice(out["contribution"], f"{name}: contribution", CONTRIBUTIONS)
    choice(out["quantity"], f"{name}: quantity", _QUANTITIES)
    for f in _NUMBERS:
        v = out[f]
        if v is None:
            out[f] = math.nan
        elif isinstance(v, bool) or not isinstance(v, numbers.Real):
            raise InputError(f"{name}: {f} must be a number or null, got {v!r}")
        else:
            out[f] = float(v)
    n = out["n_seeds"]
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
        raise InputError(f"{name}: n_seeds must be an integer >= 1, got {n!r}")
    for f in ("id", "title", "statement", "rule", "verdict"):
        if not isinstance(out[f], str) or not out[f].strip():
            raise InputError(f"{name}: {f} must be a non-empty string")
    if out["paper_claim"] is not None and not isinstance(out["paper_claim"], str):
        raise InputError(f"{name}: paper_claim must be a claim id of verdicts.csv or null")
    return out


def read_findings(folder, pattern: str = "[0-9][0-9]_findings.json") -> pd.DataFrame:
    """Every finding of the chapters beyond the paper whose file exists in ``folder``.

    Parameters
    ----------
    folder : path
        Where the chapters write their records (``data/results``).
    pattern : str
        The files' glob pattern: by default every chapter's ``NN_findings.json``,
        whatever its number.

    Returns
    -------
    pandas.DataFrame
        One row per finding: ``chapter`` and :data:`FINDING_FIELDS`, in the
        order of the files' names and of the findings in each; empty (with
        those columns) when no file exists. A bad file is refused in one line.

    Examples
    --------
    >>> read_findings("/nonexistent").empty
    True
    """
    rows = []
    for path in sorted(Path(folder).glob(pattern)):
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise InputError(f"{path.name}: not a readable JSON file ({exc})") from None
        if not isinstance(record, dict) or not isinstance(record.get("findings"), list):
            raise InputError(f"{path.name}: must hold {{'chapter': ..., 'findings': [...]}}")
        chapter = str(record.get("chapter") or path.name)
        rows += [{"chapter": chapter, **_finding(f, path.name)} for f in record["findings"]]
    out = pd.DataFrame(rows, columns=["chapter", *FINDING_FIELDS])
    dup = out["id"][out["id"].duplicated()].tolist()
    if dup:
        raise InputError(f"finding ids must be unique; repeated: {', '.join(map(str, dup))}")
    return out


def _number(v, quantity: str) -> str:
    if v is None or pd.isna(v):
        return "–"
    unit = {"seconds": " s", "metres": " m"}.get(quantity, "")
    return f"{v:.3g}{unit}" if quantity != "ratio" else f"{v:.3g}"


def _ours(row) -> str:
    q = row["quantity"]
    rng = (f" [{_number(row['ours_low'], q)}, {_number(row['ours_high'], q)}]"
           if not pd.isna(row["ours_low"]) else "")
    return f"{_number(row['ours_median'], q)}{rng}, {row['n_seeds']} seeds"


def _doc(chapter: str) -> str:
    path = str(chapter)
    if path.endswith(".ipynb"):
        return f"{{doc}}`/{path[:-len('.ipynb')].lstrip('/')}`"
    return _cell(path)


def findings_markdown(findings: pd.DataFrame) -> str:
    """The findings as a MyST pipe table (id, what, ours, compared with, verdict, chapter).

    Examples
    --------
    >>> print(findings_markdown(read_findings("/nonexistent")))
    No chapter beyond the paper has written its findings yet.
    """
    if findings.empty:
        return "No chapter beyond the paper has written its findings yet."
    lines = ["| id | finding | ours (median [5-95 %]) | compared with | verdict | chapter |",
             "|---|---|---|---|---|---|"]
    for _, r in findings.iterrows():
        ref = "–" if pd.isna(r["reference"]) else _cell(r["reference"])
        if not pd.isna(r["reference_median"]):
            ref += f": {_number(r['reference_median'], r['quantity'])}"
        lines.append(f"| {_cell(r['id'])} | **{_cell(r['title'])}**. {_cell(r['statement'])} "
                     f"| {_ours(r)} | {ref} | {_cell(r['verdict'])} | {_doc(r['chapter'])} |")
    return "\n".join(lines)


def beside_claims(findings: pd.DataFrame, table: pd.DataFrame) -> pd.DataFrame:
    """The findings that bear on a claim of the paper, beside that claim and its verdicts.

    Returns
    -------
    pandas.DataFrame
        ``claim_id``, ``claim``, ``verdict``, ``second_verdict`` (the table's),
        ``finding`` (its id), ``title``, ``statement`` and ``finding_verdict``; a
        finding that names a claim the table does not hold is refused in one line.
    """
    columns = ["claim_id", "claim", "verdict", "second_verdict", "finding", "title",
               "statement", "finding_verdict"]
    if findings.empty:
        return pd.DataFrame(columns=columns)
    claims = table.set_index("id")
    rows = []
    for _, f in findings[findings["paper_claim"].notna()].iterrows():  # None or NaN: no claim
        cid = f["paper_claim"]
        if cid not in claims.index:
            raise InputError(f"finding {f['id']!r} names claim {cid!r}, which verdicts.csv "
                             f"does not hold")
        c = claims.loc[cid]
        rows.append({"claim_id": cid, "claim": c["claim"], "verdict": c["verdict"],
                     "second_verdict": c["second_verdict"], "finding": f["id"],
                     "title": f["title"], "statement": f["statement"],
                     "finding_verdict": f["verdict"]})
    return pd.DataFrame(rows, columns=columns)


def write_summary_findings(path, headlines, table: pd.DataFrame, *, source: str = "") -> Path:
    """Write ``findings.json``: the box's record, with the counts per contribution beside it.

    The keys the introduction's box reads (``schema_version``, ``source``,
    ``verdict_counts``, ``headlines``) are those of
    :func:`uavstudy.book.write_findings`; ``verdict_counts`` counts the claims
    that do not hold by construction. Added: ``by_construction`` (their ids),
    ``table_cells`` (the cells' counts) and ``by_contribution``
    (``{contribution: {"claims": counts, "table cells": counts}}``, each with
    ``holds by construction``).

    Parameters
    ----------
    path : path
    headlines : list of str
        One to eight non-empty sentences (MyST), numbers formatted where computed.
    table : pandas.DataFrame
        The verdict table (:func:`uavstudy.reproduction.verdict_table`).
    source : str
        What wrote the record.

    Returns
    -------
    Path
    """
    from .._io import write_text_atomic

    headlines = [h.strip() for h in headlines if isinstance(h, str)]
    if not 1 <= len(headlines) <= 8 or not all(headlines):
        raise InputError("headlines must be 1 to 8 non-empty strings")
    per = counts_by_contribution(table)
    by_contribution = {}
    for (contribution, level), row in per.iterrows():
        by_contribution.setdefault(contribution, {})[level] = {k: int(v) for k, v in
                                                              row.items()}
    claims = table[table["level"] == "claim"]
    record = {
        "schema_version": 1, "source": source,
        "verdict_counts": {k: int(v) for k, v in verdict_counts(table).items()},
        "headlines": headlines,
        "by_construction": claims.loc[_as_bool(claims["by_construction"]), "id"].tolist(),
        "table_cells": {k: int(v) for k, v in
                        verdict_counts(table, level="table cell").items()},
        "by_contribution": by_contribution,
    }
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return write_text_atomic(path, json.dumps(record, indent=2) + "\n")
