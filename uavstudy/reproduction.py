"""The verdict policy of the reproduction summary, stated once, before any number.

Every claim of the paper gets a **main verdict** by one rule fixed in advance
for its kind, and a **second verdict** under the strongest reasonable
alternative reading, so that a reader sees which verdicts are solid and which
turn on a choice. The words:

* **reproduced**: our measurement meets the claim's rule;
* **not reproduced**: it does not;
* **not determinable**: the paper does not say enough to fix what is
  compared, or the study cannot measure it.

Kinds of claim and their rules (:data:`POLICY` holds them as data):

``value``
    A number the paper reports (an MSE, a SMAPE, a count). Our number is the
    distribution over seeds (training seeds, or independently drawn swarms).
    Reproduced when the paper's value lies within our 5-95 % range over the
    seeds **and** within the tolerance of our median. The range alone would
    accept anything where our spread is wide (test MSEs span many decades);
    the median alone would ignore a spread that rules the paper's value out.
    With one value (no seeds) the rule reduces to the tolerance.
``comparison``
    "A is better than B" (a lower error, a shorter take-off). Reproduced when
    A is better in the median of the paired seeds **and** in at least
    :data:`MAJORITY` of them.
``ranking``
    "these are the best". Reproduced when our best ones, by median, are
    exactly the paper's.
``property``
    A property of a function or an algorithm (bounded, smooth, loops).
    Reproduced when it holds by the test the claim's row states.

Tolerances (:data:`TOLERANCES`): an MSE within a factor of 10 (one decade),
a percentage within a factor of 2, a count within 10 % (for counts below 10
that is an exact match). The counting rule and threshold of every count are
fixed from the paper's text; the authors' coded choices appear only as the
second reading. A main verdict never depends on an optional file: evidence
from the authors' dataset has its own column.

Two refinements keep the metrics from misleading:

* a SMAPE that agrees while the MSE beside it misses by more than
  :data:`ACCIDENT_DECADES` decades agrees *by accident* (it is flagged and
  not counted as a reproduction);
* near-zero targets (rounding residue) leave MAPE and SMAPE
  (:func:`uavstudy.prediction.metrics.regression_metrics`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from ._checks import InputError, choice, real

__all__ = [
    "ACCIDENT_DECADES",
    "KINDS",
    "MAJORITY",
    "POLICY",
    "TOLERANCES",
    "VERDICTS",
    "VERDICT_COLUMNS",
    "Claim",
    "agrees",
    "comparison_verdict",
    "decades",
    "percentile_of",
    "policy_table",
    "property_verdict",
    "ranking_verdict",
    "spearman_interval",
    "value_verdict",
    "verdict",
    "verdict_counts",
    "verdict_table",
    "write_verdicts",
]

VERDICTS = ("reproduced", "not reproduced", "not determinable")

#: measure -> (rule, tolerance): 'factor' compares ratios, 'relative' differences.
TOLERANCES = {"mse": ("factor", 10.0), "percent": ("factor", 2.0), "count": ("relative", 0.10)}

#: Share of paired seeds in which A must beat B for a comparison to be reproduced.
MAJORITY = 0.8

#: A SMAPE agreement is accidental when the MSE beside it is off by more decades than this.
ACCIDENT_DECADES = 2.0

KINDS = ("value", "comparison", "ranking", "property")

#: The policy as data: what is compared, the tolerance, how the seeds enter.
POLICY = {
    "value": {
        "compared": "the paper's number against our distribution over seeds; counts use the "
                    "counting rule and threshold of the paper's text",
        "tolerance": "MSE: factor 10; percentages: factor 2; counts: 10 %",
        "seeds": "reproduced when the paper's value is inside our 5-95 % range and within the "
                 "tolerance of our median",
        "second reading": "the median alone, or the authors' coded counting rule and threshold",
    },
    "comparison": {
        "compared": "A against B on the same seeds (paired)",
        "tolerance": "none: a strict improvement",
        "seeds": f"reproduced when A is better in the median and in at least {MAJORITY:.0%} of "
                 "the seeds",
        "second reading": "the median alone",
    },
    "ranking": {
        "compared": "our best activations by median against the paper's",
        "tolerance": "the same set",
        "seeds": "medians over the seeds; Spearman's rho with a bootstrap interval beside it",
        "second reading": "the ranking holds in rho (its 95 % interval above 0)",
    },
    "property": {
        "compared": "the property, tested as the claim's row states",
        "tolerance": "none",
        "seeds": "not applicable (a property of a function or an algorithm)",
        "second reading": "the authors' coded version where it differs",
    },
}

#: Columns of ``data/results/verdicts.csv``, in order.
VERDICT_COLUMNS = ("id", "section", "claim", "kind", "paper", "ours", "verdict",
                   "alternative_verdict", "alternative_reading", "rule", "evidence",
                   "authors_data", "note")


def verdict(ok) -> str:
    """'reproduced' for True, 'not reproduced' for False, 'not determinable' for None."""
    if ok is None:
        return VERDICTS[2]
    return VERDICTS[0] if bool(ok) else VERDICTS[1]


def agrees(ours, paper, measure: str) -> bool | None:
    """Whether ``ours`` agrees with ``paper`` under the tolerance of ``measure``.

    Parameters
    ----------
    ours, paper : float or None
        None or NaN (a number we could not compute) gives None.
    measure : {'mse', 'percent', 'count'}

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
    rule, tol = TOLERANCES[choice(measure, "measure", TOLERANCES)]
    if ours is None or paper is None:
        return None
    ours, paper = float(ours), float(paper)
    if math.isnan(ours) or math.isnan(paper):
        return None
    if rule == "relative":
        return abs(ours - paper) <= tol * abs(paper) + 1e-12
    if ours <= 0 or paper <= 0:
        return ours == paper
    return abs(math.log10(ours / paper)) <= math.log10(tol) + 1e-12


def decades(ours, paper) -> float:
    """log10(ours / paper): how many orders of magnitude ours is above the paper's."""
    return math.log10(real(ours, "ours", minimum=0, strict_minimum=True)
                      / real(paper, "paper", minimum=0, strict_minimum=True))


def _values(ours, name: str = "ours") -> np.ndarray:
    arr = np.atleast_1d(np.asarray(ours, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"{name} must be one number or a 1-D sequence of numbers, got shape "
                         f"{arr.shape}")
    return arr[np.isfinite(arr)]


def percentile_of(paper, ours) -> float:
    """Where the paper's value falls in our distribution: the share of ours below it, percent.

    Ties count half, so a value equal to all of ours sits at 50 %.

    Examples
    --------
    >>> percentile_of(7, [6, 7, 8, 9])
    37.5
    """
    vals = _values(ours)
    if vals.size == 0:
        return float("nan")
    p = float(paper)
    return float(100.0 * (np.count_nonzero(vals < p) + 0.5 * np.count_nonzero(vals == p)) / vals.size)


def value_verdict(paper, ours, measure: str) -> dict:
    """The ``value`` rule: the paper's number against our distribution over seeds.

    Parameters
    ----------
    paper : float
        The paper's reported value.
    ours : float or sequence of float
        Our value per seed (NaNs are dropped; none left gives 'not determinable').
    measure : {'mse', 'percent', 'count'}

    Returns
    -------
    dict
        ``verdict`` (the main rule), ``alternative_verdict`` (the median alone),
        ``median``, ``p5``, ``p95``, ``n`` (seeds), ``in_range``,
        ``median_agrees`` and ``percentile`` (the paper's value in ours).

    Examples
    --------
    >>> v = value_verdict(7, [6, 7, 7, 8, 9], "count")
    >>> v["verdict"], v["alternative_verdict"]
    ('reproduced', 'reproduced')
    >>> value_verdict(1e-9, [1e-12, 1e-11, 1e-6], "mse")["verdict"]
    'not reproduced'
    """
    vals = _values(ours)
    if vals.size == 0:
        return {"verdict": VERDICTS[2], "alternative_verdict": VERDICTS[2], "median": float("nan"),
                "p5": float("nan"), "p95": float("nan"), "n": 0, "in_range": None,
                "median_agrees": None, "percentile": float("nan")}
    med = float(np.median(vals))
    p5, p95 = (float(v) for v in np.percentile(vals, [5, 95]))
    close = agrees(med, paper, measure)
    inside = bool(p5 <= float(paper) <= p95) or bool(
        np.isclose(float(paper), [p5, p95], rtol=1e-9, atol=0.0).any())
    return {"verdict": verdict(close and inside), "alternative_verdict": verdict(close),
            "median": med, "p5": p5, "p95": p95, "n": int(vals.size), "in_range": inside,
            "median_agrees": close, "percentile": percentile_of(paper, vals)}


def comparison_verdict(a, b, better: str = "lower", majority: float = MAJORITY) -> dict:
    """The ``comparison`` rule: A better than B on paired seeds.

    Parameters
    ----------
    a, b : sequence of float
        The same measure for A and for B, seed by seed (same length).
    better : {'lower', 'higher'}
    majority : float
        Share of seeds in which A must be better, in (0.5, 1].

    Returns
    -------
    dict
        ``verdict`` (median and majority), ``alternative_verdict`` (median
        alone), ``median_difference`` (A - B), ``share_better``, ``n``.

    Examples
    --------
    >>> comparison_verdict([1, 2, 3, 4, 5], [2, 3, 4, 5, 6])["verdict"]
    'reproduced'
    >>> comparison_verdict([270, 300], [144, 150])["verdict"]
    'not reproduced'
    """
    better = choice(better, "better", ("lower", "higher"))
    majority = real(majority, "majority", minimum=0.5, maximum=1.0, strict_minimum=True)
    a_ = np.asarray(a, dtype=float)
    b_ = np.asarray(b, dtype=float)
    if a_.shape != b_.shape or a_.ndim != 1 or a_.size == 0:
        raise InputError(f"a and b must be 1-D and of the same length, got {a_.shape} and {b_.shape}")
    ok = np.isfinite(a_) & np.isfinite(b_)
    if not ok.any():
        return {"verdict": VERDICTS[2], "alternative_verdict": VERDICTS[2],
                "median_difference": float("nan"), "share_better": float("nan"), "n": 0}
    diff = a_[ok] - b_[ok]
    wins = diff < 0 if better == "lower" else diff > 0
    med = float(np.median(diff))
    med_better = med < 0 if better == "lower" else med > 0
    share = float(np.mean(wins))
    return {"verdict": verdict(med_better and share >= majority),
            "alternative_verdict": verdict(med_better), "median_difference": med,
            "share_better": share, "n": int(diff.size)}


def ranking_verdict(ours_best, paper_best) -> str:
    """The ``ranking`` rule: our best ones are exactly the paper's (order ignored)."""
    return verdict(set(ours_best) == set(paper_best))


def property_verdict(holds) -> str:
    """The ``property`` rule: True, False, or None (cannot be tested)."""
    return verdict(holds)


def spearman_interval(ours: pd.DataFrame, paper: pd.Series, n_boot: int = 2000,
                      rng=0, level: float = 0.95) -> dict:
    """Spearman's rho between our ranking and the paper's, with a bootstrap interval over seeds.

    Parameters
    ----------
    ours : pandas.DataFrame
        One row per seed, one column per item (e.g. activation), values to rank
        (lower is better).
    paper : pandas.Series
        The paper's value per item (same items).
    n_boot : int
        Bootstrap resamples of the seeds.
    rng : int, Generator or None
    level : float
        Coverage of the interval.

    Returns
    -------
    dict
        ``rho`` (of our medians), ``low``, ``high``, ``n_seeds``.
    """
    from scipy.stats import spearmanr

    from ._checks import as_rng, positive_int

    n_boot = positive_int(n_boot, "n_boot")
    level = real(level, "level", minimum=0.0, maximum=1.0, strict_minimum=True)
    items = list(paper.index)
    missing = [c for c in items if c not in ours.columns]
    if missing:
        raise InputError(f"ours has no column for {', '.join(map(str, missing))}")
    table = ours[items].to_numpy(dtype=float)
    ref = paper.to_numpy(dtype=float)
    rho = float(spearmanr(np.median(table, axis=0), ref).statistic)
    gen = as_rng(rng)
    boots = np.empty(n_boot)
    for b in range(n_boot):
        pick = gen.integers(0, table.shape[0], table.shape[0])
        boots[b] = spearmanr(np.median(table[pick], axis=0), ref).statistic
    lo, hi = np.nanpercentile(boots, [50 * (1 - level), 50 * (1 + level)])
    return {"rho": rho, "low": float(lo), "high": float(hi), "n_seeds": int(table.shape[0])}


@dataclass(frozen=True)
class Claim:
    """One row of the verdict table: a claim, both numbers, both verdicts, the rule and the evidence.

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
        The chapter section that shows the evidence (a book link).
    authors_data : str
        What the authors' dataset shows, where it was present ('' otherwise).
    note : str
        Anything else the verdict depends on (e.g. an accidental agreement).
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
    authors_data: str = ""
    note: str = ""

    def __post_init__(self):
        if not isinstance(self.claim, str) or not self.claim:
            raise InputError("a claim needs its text")
        choice(self.kind, "kind", KINDS)
        choice(self.verdict, "verdict", VERDICTS)
        choice(self.alternative_verdict, "alternative_verdict", VERDICTS)


def verdict_table(claims) -> pd.DataFrame:
    """The claims as a table with the columns of :data:`VERDICT_COLUMNS`, ids unique."""
    rows = [asdict(c) if isinstance(c, Claim) else dict(c) for c in claims]
    table = pd.DataFrame(rows, columns=list(VERDICT_COLUMNS))
    dup = table["id"][table["id"].duplicated()].tolist()
    if dup:
        raise InputError(f"claim ids must be unique; repeated: {', '.join(map(str, dup))}")
    return table


def verdict_counts(table: pd.DataFrame, column: str = "verdict") -> pd.Series:
    """How many claims got each verdict (every verdict listed, zeros included)."""
    return table[column].value_counts().reindex(list(VERDICTS), fill_value=0)


def write_verdicts(table: pd.DataFrame, path) -> None:
    """Write the verdict table to ``path`` (CSV) atomically."""
    from ._io import write_text_atomic

    missing = [c for c in VERDICT_COLUMNS if c not in table.columns]
    if missing:
        raise InputError(f"the verdict table lacks column(s) {', '.join(missing)}")
    write_text_atomic(path, table[list(VERDICT_COLUMNS)].to_csv(index=False, lineterminator="\n"))


def policy_table() -> pd.DataFrame:
    """The policy as a table (one row per kind), to show before any verdict."""
    out = pd.DataFrame(POLICY).T
    out.index.name = "kind"
    return out


# --- the first summary's one-line rows (chapter 5 before the policy above) -----------------
def claim(section: str, text: str, paper, ours, ok, reason: str) -> dict:
    """One row of the first summary table: section, claim, both values, verdict, reason."""
    if not isinstance(text, str) or not text:
        raise InputError("a claim needs its text")
    return {"section": section, "claim": text, "paper": paper, "ours": ours,
            "verdict": verdict(ok), "reason": reason}


def claims_table(rows) -> pd.DataFrame:
    """The first summary's rows as a table, numbered in the order given."""
    table = pd.DataFrame(list(rows), columns=["section", "claim", "paper", "ours", "verdict", "reason"])
    table.index = pd.RangeIndex(1, len(table) + 1, name="no.")
    return table
