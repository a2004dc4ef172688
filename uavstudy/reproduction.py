"""Verdicts on the paper's claims: the rules of the reproduction summary.

Each claim of the paper gets one of three verdicts, by a rule stated here and
applied to numbers the study computed:

* **reproduced**: our number agrees with the paper's within the claim's
  tolerance, or the stated property holds;
* **not reproduced**: it does not;
* **not determinable**: the paper does not say enough (or the data needed are
  absent) to decide.

Tolerances: an error measure (MSE) agrees when it is within a factor of 10
(the same order of magnitude); a percentage (SMAPE) within a factor of 2; a
count within 10 %. They are deliberately generous: a verdict of "not
reproduced" is then a real disagreement, not a rounding matter.
"""
from __future__ import annotations

import math

import pandas as pd

from ._checks import InputError, choice, real

__all__ = ["VERDICTS", "TOLERANCES", "agrees", "claim", "claims_table", "decades", "verdict",
           "verdict_counts"]

VERDICTS = ("reproduced", "not reproduced", "not determinable")

#: kind -> (rule, tolerance): 'factor' compares ratios, 'relative' differences.
TOLERANCES = {"mse": ("factor", 10.0), "percent": ("factor", 2.0), "count": ("relative", 0.10)}


def agrees(ours, paper, kind: str) -> bool | None:
    """Whether ``ours`` agrees with ``paper`` under the tolerance of ``kind``.

    Parameters
    ----------
    ours, paper : float or None
        None or NaN (a number we could not compute) gives None.
    kind : {'mse', 'percent', 'count'}

    Returns
    -------
    bool or None

    Examples
    --------
    >>> agrees(3e-10, 1.7e-10, "mse"), agrees(2e-26, 1.7e-10, "mse")
    (True, False)
    >>> agrees(252, 262, "count"), agrees(886, 47, "count")
    (True, False)
    """
    rule, tol = TOLERANCES[choice(kind, "kind", TOLERANCES)]
    if ours is None or paper is None:
        return None
    ours, paper = float(ours), float(paper)
    if math.isnan(ours) or math.isnan(paper):
        return None
    if rule == "relative":
        return abs(ours - paper) <= tol * abs(paper)
    if ours <= 0 or paper <= 0:
        return ours == paper
    return abs(math.log10(ours / paper)) <= math.log10(tol)


def verdict(ok) -> str:
    """'reproduced' for True, 'not reproduced' for False, 'not determinable' for None."""
    if ok is None:
        return VERDICTS[2]
    return VERDICTS[0] if bool(ok) else VERDICTS[1]


def claim(section: str, text: str, paper, ours, ok, reason: str) -> dict:
    """One row of the summary: where the paper says it, what it says, both values, the verdict."""
    if not isinstance(text, str) or not text:
        raise InputError("a claim needs its text")
    return {"section": section, "claim": text, "paper": paper, "ours": ours,
            "verdict": verdict(ok), "reason": reason}


def claims_table(rows) -> pd.DataFrame:
    """The claims as a table, numbered in the order given."""
    table = pd.DataFrame(list(rows), columns=["section", "claim", "paper", "ours", "verdict", "reason"])
    table.index = pd.RangeIndex(1, len(table) + 1, name="no.")
    return table


def verdict_counts(table: pd.DataFrame) -> pd.Series:
    """How many claims got each verdict (every verdict listed, zeros included)."""
    return table["verdict"].value_counts().reindex(list(VERDICTS), fill_value=0)


def decades(ours, paper) -> float:
    """log10(ours / paper): how many orders of magnitude ours is above the paper's."""
    return math.log10(real(ours, "ours", minimum=0, strict_minimum=True)
                      / real(paper, "paper", minimum=0, strict_minimum=True))
