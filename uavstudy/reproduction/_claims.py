"""What the claims of chapters 2 and 3 share: the activations' names, how a claim is made,
and how a ranking or a comparison of AdaptoSwelliGauss is split into parts."""
from __future__ import annotations

import pandas as pd

from .._checks import InputError
from .._stats import stable_number
from ..paper import ACTIVATION_TABLES
from .table import Claim, comparison_numbers

#: The paper's spelling of the activations.
NAMES = {"sigmoid": "Sigmoid", "tanh": "Tanh", "relu": "ReLU", "leaky_relu": "Leaky ReLU",
         "swish": "Swish", "maxout": "Maxout", "elliott": "Elliott",
         "adaptoswelligauss": "AdaptoSwelliGauss", "linear": "the linear map",
         "elliott_gauss": "Elliott x Gaussian"}
#: The paper's seven standard activations (its eighth is AdaptoSwelliGauss).
STANDARD = ("sigmoid", "tanh", "relu", "leaky_relu", "swish", "maxout", "elliott")
_ASG = "adaptoswelligauss"
_TABLES = {"x": "Table 5", "y": "Table 6", "z": "Table 7"}
_SEEDS_NOTE = "5-95 % range over seeds (observed values)"


def _names(items) -> str:
    items = [NAMES.get(i, i) for i in items]
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else "".join(items)


def _claim(**kw) -> Claim:
    return Claim(**kw)


def _ordinal(x: float) -> str:
    """A percentile as an ordinal, rounded: 1st, 2nd, 3rd, 4th, 11th, 22nd, 0th.

    Examples
    --------
    >>> [_ordinal(v) for v in (0, 1.2, 2, 3, 11, 12.4, 22, 50, 101)]
    ['0th', '1st', '2nd', '3rd', '11th', '12th', '22nd', '50th', '101st']
    """
    n = int(round(float(x)))
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def _versus_part(parent: str, axis: str, other: str, c: dict, base: dict,
                 suffix: str | None = None) -> Claim:
    """One part of a comparison of AdaptoSwelliGauss: against ``other`` on ``axis``."""
    return _claim(
        id=f"{parent}/{suffix or other}", level="part", part_of=parent,
        claim=f"{axis.upper()}: AdaptoSwelliGauss's test MSE lower than {NAMES[other]}'s",
        paper=f"{ACTIVATION_TABLES[axis][_ASG][0]:.3e} against "
              f"{ACTIVATION_TABLES[axis][other][0]:.3e}",
        ours=f"AdaptoSwelliGauss minus {NAMES[other]}, paired by seed: "
             f"{stable_number(c['median_difference'])} m² (median), lower in "
             f"{c['share_better']:.0%} of {c['n']} seeds",
        verdict=c["verdict"], second_verdict=c["alternative_verdict"],
        rule="the paired difference of the test MSEs, m², below 0 in the median and in 80 % "
             "of the seeds", **comparison_numbers(c), **base)


def _ranking(id, *, claim, paper_best, paper_values, ours, n_seeds, quantity, item_words,
             ours_text, verdict, rho, second_reading, rule, evidence, evidence_ref,
             section="4.1") -> list:
    """A ranking claim and its ranked items (parts), each with its numbers.

    The paper's best ones must be the lowest of its values (the file derives them so).
    """
    k = len(paper_best)
    lowest = set(pd.Series(paper_values, dtype=float).sort_values(kind="stable").index[:k])
    if lowest != set(paper_best):
        raise InputError(f"claim {id}: the paper names {sorted(paper_best)}, but its lowest "
                         f"{k} are {sorted(lowest)}")
    words = dict(section=section, kind="ranking", second_verdict=rho["verdict"],
                 evidence=evidence, evidence_ref=evidence_ref, verdict=verdict)
    out = [_claim(id=id, claim=claim, paper=_names(paper_best), ours=ours_text,
                  second_reading=second_reading, rule=rule, quantity=quantity,
                  better="lower", threshold=float(k), n_seeds=n_seeds,
                  second_median=rho["rho"], second_low=rho["low"], second_high=rho["high"],
                  **words)]
    for name, value in pd.Series(ours, dtype=float).items():
        out.append(_claim(
            id=f"{id}/{name}", level="part", part_of=id,
            claim=f"{NAMES.get(name, name)}: {item_words}",
            paper=f"{paper_values[name]:.4g}",
            ours=stable_number(value) if quantity == "mse" else f"{value:.4g}",
            second_reading="the ranking's", quantity=quantity, better="lower",
            paper_value=float(paper_values[name]), ours_median=float(value),
            n_seeds=n_seeds, rule="a ranked item: the median over the seeds; it carries its "
                                  "ranking's verdicts", **words))
    return out
