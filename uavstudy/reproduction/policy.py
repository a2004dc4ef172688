"""The verdict policy of the reproduction summary, stated once, before any number.

Every claim of the paper gets a **main verdict** by one rule fixed in advance
for its kind, and a **second verdict** under the strongest reasonable
alternative reading, so that a reader sees which verdicts are solid and which
turn on a choice. The words:

* **reproduced**: our measurement meets the claim's rule;
* **not reproduced**: it does not;
* **not determinable**: the paper does not say enough to fix what is
  compared, or only an optional file (the authors' dataset) could decide it.

Kinds of claim and their rules (:data:`POLICY` holds them as data,
:func:`policy_markdown` as the prose chapter 5 shows):

``value``
    A number the paper reports (an MSE, a SMAPE, a count). Our number is the
    distribution over seeds (training seeds, or independently drawn swarms).
    Reproduced when the paper's value lies within our 5-95 % range over the
    seeds **and** our median is within the tolerance of the paper's value.
    The range alone would accept anything where our spread is wide (test
    MSEs span many decades); the median alone would ignore a spread that
    rules the paper's value out. With one value (one swarm) there is no
    spread, and the rule is the tolerance alone. A claimed interval ("of
    the order 1e-11 to 1e-14") is met when our median lies in it, widened
    by the tolerance at both ends.
``comparison``
    "A is better than B" (a lower error, a shorter take-off). Reproduced when
    A is better in the median of the paired differences **and** in at least
    :data:`MAJORITY` of the paired seeds. With one pair, that pair decides.
``ranking``
    "these are the best". Reproduced when our best ones, by median, are
    exactly the paper's (as a set, as many as the paper names).
``property``
    A property of a function or an algorithm (bounded, smooth, loops).
    Reproduced when it holds by the test the claim's row states.

The second reading, fixed by kind and never chosen after the fact:

* a value over seeds: the paper's single run read as one draw of ours,
  reproduced when it lies within our 5-95 % range (the median's tolerance
  dropped; an MSE below the training resolution read as it); where the row
  gives other numbers for it, the main rule on those (a SMAPE's literal
  formula, near-zero terms kept, with the check for an accidental agreement;
  a count whose rule the text leaves open, the authors' rule and threshold);
* a comparison: the median alone (its side of 0, whatever the share);
* a ranking: Spearman's rho between our ranking and the paper's, with a
  bootstrap interval over the seeds (:func:`spearman_interval`); reproduced
  when the interval's lower end is above 0;
* a property: the other reading the row names (the authors' coded variant,
  the other time model), by the same test on its own number;
* a claim that only the authors' dataset can decide: that dataset.

A claim made of parts (several quantities compared, several cells) is
reproduced, by each reading, when every part is.

Tolerances (:data:`TOLERANCES`): an MSE within a factor of 10 (one decade),
a percentage within a factor of 2, a count within 10 % (for counts below 10
that is an exact match). The counting rule and threshold of every count are
fixed from the paper's text; the authors' coded choices appear only as the
second reading. A main verdict never depends on an optional file: evidence
from the authors' dataset has its own column (``authors_data``).

Two more columns keep apart what must not enter the counts:

* a claim that **holds by construction** (the study's setup makes it true
  whatever is measured: a generator that draws from the stated ranges, an
  algorithm that ends because its steps are bounded) keeps its verdict but is
  marked and left out of the counts (:data:`BY_CONSTRUCTION`);
* a **sensitivity reading** (continuous time instead of the samples, the pads
  left out, the flight model's limits) is shown in a column of its own,
  labelled, and never replaces the main verdict or the second reading.

Three refinements keep the numbers from misleading:

* a trained network's test MSE below the training resolution,
  :data:`TRAINING_RESOLUTION_M2` (1e-12 m^2: how far Levenberg-Marquardt
  training moves when the data change in their last bit, chapter 2; not
  floating-point rounding, which the least-squares map reaches below 1e-20
  m^2) is read as "at most the resolution", so MSEs below it tie, and a cell
  where the paper's value and our median are both below it is not
  determinable (:func:`clip_floor`, :func:`best_of`);
* a SMAPE that agrees while our MSE beside it misses the paper's by more
  than :data:`ACCIDENT_DECADES` decades agrees *by accident*: it is flagged
  and not counted as a reproduction (:func:`smape_verdict`);
* targets below 1e-9 m (rounding residue) count as zero and leave MAPE and
  SMAPE (:func:`uavstudy.prediction.regression_metrics`).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .._checks import InputError, choice, real
from .._stats import RANGE_PERCENTILES, TRAINING_RESOLUTION_M2, observed_range, percentile_of
from .._stats import decades as _decades
from .._stats import spearman_interval as _spearman

__all__ = [
    "ACCIDENT_DECADES",
    "BY_CONSTRUCTION",
    "KINDS",
    "MAJORITY",
    "POLICY",
    "RANGE_PERCENTILES",
    "TRAINING_RESOLUTION_M2",
    "TOLERANCES",
    "VERDICTS",
    "agrees",
    "best_of",
    "clip_floor",
    "comparison_verdict",
    "decades",
    "interval_verdict",
    "percentile_of",
    "policy_markdown",
    "policy_table",
    "property_verdict",
    "ranking_verdict",
    "smape_verdict",
    "spearman_interval",
    "value_verdict",
    "verdict",
]

VERDICTS = ("reproduced", "not reproduced", "not determinable")

#: measure -> (rule, tolerance): 'factor' compares ratios, 'relative' differences.
TOLERANCES = {"mse": ("factor", 10.0), "percent": ("factor", 2.0), "count": ("relative", 0.10)}

#: Share of paired seeds in which A must beat B for a comparison to be reproduced.
MAJORITY = 0.8

#: A SMAPE agreement is accidental when the MSE beside it is off by more decades than this.
ACCIDENT_DECADES = 2.0

KINDS = ("value", "comparison", "ranking", "property")

#: Claims that hold by construction, and why: marked, kept in the table, left out of the counts.
BY_CONSTRUCTION = {
    "1-1": "the limit caps every UAV's manipulations while standard avoidance runs to its "
           "budget, so fewer manipulations follows from the setting, not from a measurement",
    "1-2": "with the pads in, standard avoidance cannot end (claim 4.2-2) and stacks lifts on "
           "the UAVs of the pad pairs until its budget, while the limit caps every UAV's, so "
           "fewer lifts and shorter paths follow from the setting; the measurement is the "
           "sensitivity reading with the pads left out, where unlimited avoidance ends",
    "4-2": "the study's generator draws from the stated ranges, so they hold by construction",
    "4.2-3": "each UAV's manipulations are bounded by the limit, so modified avoidance ends by "
             "construction",
    "4.2-5": "a batch is built of UAVs that collide with none already in it: a colouring is "
             "conflict-free by definition",
}


#: The policy as data: what is compared, the tolerance, how the seeds enter, the second reading.
POLICY = {
    "value": {
        "compared": "the paper's number against our distribution over seeds (training seeds or "
                    "independently drawn swarms); a count uses the counting rule and the "
                    "threshold of the paper's text",
        "tolerance": "an MSE within a factor of 10, a percentage within a factor of 2, a count "
                     "within 10 % (below 10, exactly)",
        "seeds": "reproduced when the paper's value lies within our 5-95 % range (observed "
                 "values, as many left out at each end: with five seeds the smallest and the "
                 "largest, with twenty the second of each end) and our median is "
                 "within the tolerance of it; with one value, the tolerance alone; an MSE "
                 f"below the training resolution of {TRAINING_RESOLUTION_M2:.0e} m² "
                 f"counts as {TRAINING_RESOLUTION_M2:.0e}, and where the paper's value and "
                 "our median are both below it the cell is not determinable",
        "second reading": "the paper's single run as one draw of ours: reproduced when the "
                          "paper's value lies inside our 5-95 % range, the median's tolerance "
                          "dropped (an MSE below the training resolution read as it, and not "
                          "determinable where the main rule is); where the row carries other "
                          "numbers for it (second_median, second_low, second_high: for a "
                          "SMAPE the literal formula with the near-zero terms kept, for a "
                          "count whose rule the text leaves open the authors' coded rule and "
                          "threshold), the main rule itself, range and tolerance (and for a "
                          "SMAPE the check for an accidental agreement), on those numbers",
    },
    "comparison": {
        "compared": "A against B on the same seeds or swarms (paired)",
        "tolerance": "none: a strict improvement",
        "seeds": f"reproduced when A is better in the median of the paired differences and in "
                 f"at least {MAJORITY:.0%} of the pairs (ties count as not better); a claim "
                 f"that compares several quantities is reproduced when every one is",
        "second reading": "the median alone: reproduced when the median of the paired "
                          "differences is on A's better side of 0, whatever the share",
    },
    "ranking": {
        "compared": "our best activations by median against the ones the paper names",
        "tolerance": "the same set; MSEs below the training resolution tie",
        "seeds": "medians over the seeds; Spearman's rho between the two rankings, with a "
                 "bootstrap interval over the seeds",
        "second reading": "Spearman's rho between our ranking and the paper's: reproduced when "
                          "the lower end of its 95 % bootstrap interval over the seeds is "
                          "above 0",
    },
    "property": {
        "compared": "the property, tested as the claim's row states: one number against a "
                    "threshold",
        "tolerance": "none",
        "seeds": "not applicable (a property of a function or an algorithm); where swarms "
                 "enter, the number is taken over all of them (the fewest, the most)",
        "second reading": "the other reading the row names (the authors' coded version, the "
                          "other time model), by the same test on its own number",
    },
}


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
    """log10(ours / paper): how many orders of magnitude ours is above the paper's (both > 0)."""
    return _decades(ours, paper, names=("ours", "paper"))


def _values(ours, name: str = "ours") -> np.ndarray:
    arr = np.atleast_1d(np.asarray(ours, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"{name} must be one number or a 1-D sequence of numbers, got shape "
                         f"{arr.shape}")
    return arr[np.isfinite(arr)]


def _undetermined(n: int = 0) -> dict:
    nan = float("nan")
    return {"verdict": VERDICTS[2], "alternative_verdict": VERDICTS[2], "median": nan,
            "p5": nan, "p95": nan, "n": n, "in_range": None, "median_agrees": None,
            "percentile": nan}


def clip_floor(values, measure: str):
    """Our values as the rules read them: an MSE below the training resolution counts as it.

    A trained network's test MSE below :data:`TRAINING_RESOLUTION_M2` changes with
    the last bit of the data; all that is known of it is that it is at most
    the floor.
    """
    v = np.asarray(values, dtype=float)
    return np.maximum(v, TRAINING_RESOLUTION_M2) if measure == "mse" else v


def value_verdict(paper, ours, measure: str) -> dict:
    """The ``value`` rule: the paper's number against our distribution over seeds.

    An MSE below the training resolution (:data:`TRAINING_RESOLUTION_M2`) is read as the
    floor: a paper's MSE below it cannot be told from ours there, and such a
    cell is not determinable.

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
        ``verdict`` (the main rule), ``alternative_verdict`` (the range alone:
        the paper's run as one draw of ours), ``median``, ``p5``, ``p95``,
        ``n`` (seeds), ``in_range``, ``median_agrees`` and ``percentile`` (the
        paper's value in ours). With one value, both verdicts are the
        tolerance's.

    Examples
    --------
    >>> v = value_verdict(7, [6, 7, 7, 8, 9], "count")
    >>> v["verdict"], v["alternative_verdict"]
    ('reproduced', 'reproduced')
    >>> v = value_verdict(1e-9, [1e-12, 1e-11, 1e-11, 1e-8, 1e-6], "mse")
    >>> v["verdict"], v["alternative_verdict"]
    ('not reproduced', 'reproduced')
    >>> value_verdict(262, 252, "count")["verdict"]  # one swarm: the tolerance alone
    'reproduced'
    """
    vals = clip_floor(_values(ours), choice(measure, "measure", TOLERANCES))
    if vals.size == 0:
        return _undetermined()
    med = float(np.median(vals))
    _, p5, p95 = observed_range(vals)
    res = TRAINING_RESOLUTION_M2
    if measure == "mse" and float(paper) < res and med <= res:
        out = _undetermined(int(vals.size))
        out.update(median=med, p5=p5, p95=p95, percentile=percentile_of(paper, vals))
        return out
    close = agrees(med, paper, measure)
    if vals.size == 1:
        inside = close
    else:
        inside = bool(p5 <= float(paper) <= p95) or bool(
            np.isclose(float(paper), [p5, p95], rtol=1e-9, atol=0.0).any())
    return {"verdict": verdict(close and inside), "alternative_verdict": verdict(inside),
            "median": med, "p5": p5, "p95": p95, "n": int(vals.size), "in_range": inside,
            "median_agrees": close, "percentile": percentile_of(paper, vals)}


def smape_verdict(paper_smape, ours_smape, paper_mse, ours_mse, ours_smape_literal=None) -> dict:
    """A SMAPE cell: the ``value`` rule, and an agreement with a far-off MSE flagged as accidental.

    Parameters
    ----------
    paper_smape, paper_mse : float
        The paper's SMAPE (%) and the MSE beside it (m^2).
    ours_smape, ours_mse : float or sequence of float
        Ours per seed: SMAPE without the near-zero terms, and the MSE.
    ours_smape_literal : float or sequence of float, optional
        Ours with the near-zero terms (the second reading).

    Returns
    -------
    dict
        As :func:`value_verdict`, plus ``mse_decades`` (our median MSE against
        the paper's, in decades), ``accidental`` (the SMAPE agrees by the main
        rule but the MSE is more than :data:`ACCIDENT_DECADES` decades off:
        not reproduced) and ``accidental_alternative``.

    Examples
    --------
    >>> mse = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3]
    >>> v = smape_verdict(0.15, [0.13, 0.14, 0.15, 0.2, 0.3], 5.1e-11, mse)
    >>> v["verdict"], v["accidental"]
    ('not reproduced', True)
    """
    v = value_verdict(paper_smape, ours_smape, "percent")
    mse = clip_floor(_values(ours_mse, "ours_mse"), "mse")
    ref = max(float(paper_mse), TRAINING_RESOLUTION_M2)
    off = abs(decades(float(np.median(mse)), ref)) if mse.size else math.inf
    v["mse_decades"] = off
    if ours_smape_literal is not None:
        lit = value_verdict(paper_smape, ours_smape_literal, "percent")
        v["alternative_verdict"] = lit["verdict"]
        v["literal_median"] = lit["median"]
    v["accidental"] = v["verdict"] == VERDICTS[0] and off > ACCIDENT_DECADES
    v["accidental_alternative"] = v["alternative_verdict"] == VERDICTS[0] and off > ACCIDENT_DECADES
    if v["accidental"]:
        v["verdict"] = VERDICTS[1]
    if v["accidental_alternative"]:
        v["alternative_verdict"] = VERDICTS[1]
    return v


def interval_verdict(low, high, ours, measure: str = "mse") -> dict:
    """A claimed interval ("of the order 1e-11 to 1e-14"): ours in it, widened by the tolerance.

    Parameters
    ----------
    low, high : float
        The claimed interval.
    ours : float or sequence of float
        Our values, each of which must lie in it (e.g. one median per axis).
    measure : {'mse', 'percent'}

    Returns
    -------
    dict
        ``verdict`` (every value inside ``[low / tol, high * tol]``),
        ``alternative_verdict`` (the interval read as an upper bound: every
        value at most ``high * tol``), ``median``.

    Examples
    --------
    >>> interval_verdict(1e-14, 1e-11, [2e-26, 3e-25, 8e-15])["verdict"]
    'not reproduced'
    >>> interval_verdict(1e-14, 1e-11, [2e-12, 3e-13])["verdict"]
    'reproduced'
    """
    rule, tol = TOLERANCES[choice(measure, "measure", TOLERANCES)]
    if rule != "factor":
        raise InputError("an interval claim is read on a measure with a factor tolerance")
    lo, hi = sorted((real(low, "low", minimum=0, strict_minimum=True),
                     real(high, "high", minimum=0, strict_minimum=True)))
    vals = _values(ours)
    if vals.size == 0:
        return {"verdict": VERDICTS[2], "alternative_verdict": VERDICTS[2],
                "median": float("nan")}
    slack = 1 + 1e-12  # the ends themselves belong to the interval
    inside = bool(np.all((vals * slack >= lo / tol) & (vals <= hi * tol * slack)))
    below = bool(np.all(vals <= hi * tol * slack))
    return {"verdict": verdict(inside), "alternative_verdict": verdict(below),
            "median": float(np.median(vals))}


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
        alone), ``median_difference`` (A - B), ``low_difference`` and
        ``high_difference`` (its 5-95 % range, observed values),
        ``share_better`` (ties count as not better), ``n`` and ``better``.

    Examples
    --------
    >>> comparison_verdict([1, 2, 3, 4, 5], [2, 3, 4, 5, 6])["verdict"]
    'reproduced'
    >>> comparison_verdict([270, 300], [144, 150])["verdict"]
    'not reproduced'
    """
    better = choice(better, "better", ("lower", "higher"))
    majority = real(majority, "majority", minimum=0.5, maximum=1.0, strict_minimum=True)
    a_ = np.atleast_1d(np.asarray(a, dtype=float))
    b_ = np.atleast_1d(np.asarray(b, dtype=float))
    if a_.shape != b_.shape or a_.ndim != 1 or a_.size == 0:
        raise InputError(f"a and b must be 1-D and of the same length, got {a_.shape} and "
                         f"{b_.shape}")
    ok = np.isfinite(a_) & np.isfinite(b_)
    nan = float("nan")
    if not ok.any():
        return {"verdict": VERDICTS[2], "alternative_verdict": VERDICTS[2],
                "median_difference": nan, "low_difference": nan, "high_difference": nan,
                "share_better": nan, "n": 0, "better": better}
    diff = a_[ok] - b_[ok]
    wins = diff < 0 if better == "lower" else diff > 0
    med, low, high = observed_range(diff)
    med_better = med < 0 if better == "lower" else med > 0
    share = float(np.mean(wins))
    return {"verdict": verdict(med_better and share >= majority),
            "alternative_verdict": verdict(med_better), "median_difference": med,
            "low_difference": low, "high_difference": high, "share_better": share,
            "n": int(diff.size), "better": better}


def ranking_verdict(ours_best, paper_best) -> str:
    """The ``ranking`` rule: our best ones are exactly the paper's (order ignored).

    ``ours_best`` may hold more than the paper names when ours tie (e.g. below
    the training resolution): then the paper's must be among them.

    Examples
    --------
    >>> ranking_verdict(["a", "b"], ["b", "a"]), ranking_verdict(["a", "b", "c"], ["a", "b"])
    ('reproduced', 'reproduced')
    >>> ranking_verdict(["a", "c"], ["a", "b"])
    'not reproduced'
    """
    ours, paper = set(ours_best), set(paper_best)
    return verdict(ours == paper or (len(ours) > len(paper) and paper <= ours))


def best_of(medians, k: int = 1, measure: str = "mse") -> list:
    """The ``k`` best (lowest) by median, and every one tied with the ``k``-th.

    MSEs below the training resolution tie at the floor (their order is the
    machine's rounding, not a result).

    Examples
    --------
    >>> best_of(pd.Series({"a": 1e-26, "b": 3e-20, "c": 5e-9, "d": 2e-3}), k=1)
    ['a', 'b']
    >>> best_of(pd.Series({"a": 4e-9, "b": 3e-9, "c": 5e-9}), k=2)
    ['b', 'a']
    """
    s = pd.Series(medians, dtype=float)
    s = pd.Series(clip_floor(s.to_numpy(), measure), index=s.index).sort_values(kind="stable")
    cut = s.iloc[min(k, len(s)) - 1]
    return list(s.index[s.to_numpy() <= cut])


def property_verdict(holds) -> str:
    """The ``property`` rule: True, False, or None (cannot be tested)."""
    return verdict(holds)


def spearman_interval(ours: pd.DataFrame, paper: pd.Series, n_boot: int = 2000,
                      rng=0, level: float = 0.95, clip: float | None = None) -> dict:
    """The ranking rule's second reading: Spearman's rho with its bootstrap interval over seeds.

    :func:`uavstudy._stats.spearman_interval` (the statistic, its parameters and
    its keys ``rho``, ``low``, ``high``, ``n_seeds``), plus ``verdict``:
    reproduced when the interval lies above 0.

    Examples
    --------
    >>> paper = pd.Series([1.0, 2.0, 3.0], index=list("abc"))
    >>> ours = pd.DataFrame([[1, 2, 3], [1, 3, 2], [1, 2, 3]], columns=list("abc"))
    >>> r = spearman_interval(ours, paper, n_boot=100)
    >>> r["rho"], r["n_seeds"], r["verdict"]
    (1.0, 3, 'reproduced')
    """
    out = _spearman(ours, paper, n_boot=n_boot, rng=rng, level=level, clip=clip)
    return {**out, "verdict": verdict(bool(out["low"] > 0))}


def policy_table() -> pd.DataFrame:
    """The policy as a table (one row per kind), to show before any verdict."""
    out = pd.DataFrame(POLICY).T
    out.index.name = "kind"
    return out


def policy_markdown() -> str:
    """The policy as prose (MyST Markdown), built from :data:`POLICY` and the tolerances.

    Chapter 5 shows it before its first verdict, so the text and the rules
    the verdicts are computed by cannot drift apart.
    """
    lo, hi = RANGE_PERCENTILES
    lines = [
        "Each claim gets a **main verdict** by a rule fixed in advance for its kind, and a "
        "**second verdict** under the strongest reasonable alternative reading, fixed by kind "
        "as well. *Reproduced*: our measurement meets the rule. *Not reproduced*: it does not. "
        "*Not determinable*: the paper does not say enough to fix what is compared, or only "
        "an optional file (the authors' dataset) could decide it.",
        "",
    ]
    names = {"value": "A reported value", "comparison": "A comparison",
             "ranking": "A ranking", "property": "A property"}
    for kind, rule in POLICY.items():
        lines.append(f"- **{names[kind]}** (`{kind}`). Compared: {rule['compared']}. "
                     f"Tolerance: {rule['tolerance']}. Seeds: {rule['seeds']}. "
                     f"Second reading: {rule['second reading']}.")
    lines += [
        "",
        "A claim made of parts (several quantities compared, the cells of a table) is "
        "reproduced, by each reading, when every one of its parts is.",
        "",
        f"Why both the range and the median for a value: the paper reports one run, and our "
        f"test errors spread over many decades from seed to seed. The {lo:g}-{hi:g} % range "
        f"alone would accept almost anything where the spread is wide; the median alone "
        f"would ignore a spread that rules the paper's value out.",
        "",
        f"Three rules keep the numbers from misleading. A trained network's test MSE below "
        f"the {{term}}`training resolution` of {TRAINING_RESOLUTION_M2:.0e} m² is how far "
        f"Levenberg-Marquardt training moves when the data change in their last bit (not "
        f"floating-point rounding: the least-squares map reaches below 1e-20 m² on the same "
        f"data), so it is read as *at most* that. Targets smaller than "
        f"$10^{{-9}}$ m (rounding residue at landing) count as zero and leave MAPE and SMAPE; "
        f"the count is reported. A SMAPE that agrees while our MSE beside it misses the "
        f"paper's by more than {ACCIDENT_DECADES:g} decades agrees *by accident* and is not "
        f"counted as a reproduction.",
        "",
        "A main verdict never depends on an optional file: what the authors' published "
        "dataset shows is given in its own column, and it is the second reading only where "
        "nothing else can decide.",
        "",
        "A claim that *holds by construction* (the study's setup makes it true whatever is "
        "measured) keeps its verdict in the table but is marked and left out of the counts: "
        + "; ".join(f"{cid}, {why}" for cid, why in BY_CONSTRUCTION.items()) + ". A "
        "*sensitivity reading* (continuous time instead of the samples, the pads left out, "
        "the flight model's limits) has a column of its own and never replaces a verdict.",
    ]
    return "\n".join(lines)
