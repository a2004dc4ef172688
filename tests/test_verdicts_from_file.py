"""A referee's check: every verdict of ``verdicts.csv`` recomputed from the file alone.

Written from the policy's words (chapter 8, section 8.1), not from the code that wrote the
file: nothing of ``uavstudy`` is imported here, only pandas and the standard library. Each
row's main verdict, second verdict and sensitivity verdict (where it has one) follow from
its own numbers, or from those of its parts (rows whose ``part_of`` names it):

* a **value** is reproduced when the paper's number lies inside our 5-95 % range
  (``ours_low`` to ``ours_high``) and our median is within the tolerance of it (an MSE
  within a factor of 10, a percentage within a factor of 2, a count within 10 %); one value
  alone is read by the tolerance. An MSE below the training resolution (1e-12 m²) counts
  as 1e-12, and where the paper's value and our median are both below it the verdict is
  *not determinable*. The second reading is the paper's run as one draw of ours (inside
  our range), or, where the row gives other numbers for it (``second_median``, ...), the
  main rule on those. A SMAPE that agrees while our MSE beside it is more than two decades
  from the paper's agrees by accident and is not reproduced.
* a **comparison** is reproduced when the median of the paired differences A - B is on
  A's better side of 0 (``better``) and A wins at least 80 % of the pairs
  (``share_better``); the second reading is the median alone. Without pairs it is not
  determinable.
* a **property** holds when its number (``ours_value``; ``second_value`` for the second
  reading) is below (``better`` lower) or above (higher) its ``threshold``; without a
  number it is not determinable.
* a **ranking** is reproduced when the paper's best ``threshold`` items (the lowest of
  their ``paper_value``) are among our best (the lowest ``ours_median``, every item tied
  with our ``threshold``-th kept, MSEs below the resolution tied at it); its second
  reading is rho's bootstrap interval (``second_low``) above 0. Its items carry its
  verdicts.
* a claim made of parts is reproduced, by each reading, when every part is.

A sensitivity reading is read by the row's own main rule, on its ``sensitivity_*``
numbers.
"""
import json
import math
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "data" / "results"

RESOLUTION = 1e-12
FACTOR = {"mse": 10.0, "percent": 2.0}
COUNT_SHARE = 0.10
ACCIDENT = 2.0
MAJORITY = 0.8
WORDS = {True: "reproduced", False: "not reproduced", None: "not determinable"}
CONTRIBUTIONS = {"prediction", "the activation", "ICDAB", "take-off"}


@pytest.fixture(scope="module")
def table():
    t = pd.read_csv(RESULTS / "verdicts.csv", keep_default_na=False, dtype=str)
    return t.set_index("id", drop=False)


def number(text):
    return math.nan if text == "" else float(text)


def every(flags):
    """A claim of parts: reproduced when every part is (None, a part not determinable, is not)."""
    return all(f is True for f in flags)


# --- values -------------------------------------------------------------------------------

def close(ours, paper, quantity):
    if quantity == "count":
        return abs(ours - paper) <= COUNT_SHARE * abs(paper) + 1e-12
    if ours <= 0 or paper <= 0:
        return ours == paper
    return abs(math.log10(ours / paper)) <= math.log10(FACTOR[quantity]) + 1e-12


def value_rule(paper, med, lo, hi, n, quantity):
    """(main, range alone) as True / False / None (not determinable)."""
    if quantity == "mse":
        if paper < RESOLUTION and med <= RESOLUTION:
            return None, None
        med, lo, hi = (max(v, RESOLUTION) for v in (med, lo, hi))
    near = close(med, paper, quantity)
    inside = near if n == 1 else lo <= paper <= hi
    return near and inside, inside


def accidental(row, table):
    """A SMAPE cell whose MSE, beside it in the same table, misses the paper's by > 2 decades."""
    if row["quantity"] != "percent":
        return False
    beside = table.loc[row["id"].replace("-smape-", "-mse-")]
    ours_mse = max(number(beside["ours_median"]), RESOLUTION)
    paper_mse = max(number(beside["paper_value"]), RESOLUTION)
    return abs(math.log10(ours_mse / paper_mse)) > ACCIDENT


def value(row, table):
    q, paper, n = row["quantity"], number(row["paper_value"]), int(row["n_seeds"])
    main, second = value_rule(paper, number(row["ours_median"]), number(row["ours_low"]),
                              number(row["ours_high"]), n, q)
    if row["second_median"] != "":
        second, _ = value_rule(paper, number(row["second_median"]), number(row["second_low"]),
                               number(row["second_high"]), n, q)
    if accidental(row, table):
        main, second = (False if main else main), (False if second else second)
    sens = None
    if row["sensitivity_median"] != "":
        sens, _ = value_rule(paper, number(row["sensitivity_median"]),
                             number(row["sensitivity_low"]), number(row["sensitivity_high"]),
                             n, q)
    return main, second, sens


# --- comparisons, properties, rankings ----------------------------------------------------

def wins(median, better):
    return median < 0 if better == "lower" else median > 0


def comparison(row):
    if row["n_seeds"] in ("", "0"):
        return None, None, None  # no pairs: what is compared was measured on other data
    assert row["quantity"] == "difference" and row["better"] in ("lower", "higher")
    med, share = number(row["ours_median"]), number(row["share_better"])
    main, second = wins(med, row["better"]) and share >= MAJORITY, wins(med, row["better"])
    sens = None
    if row["sensitivity_median"] != "":
        s_med, s_share = number(row["sensitivity_median"]), number(row["sensitivity_share_better"])
        sens = wins(s_med, row["better"]) and s_share >= MAJORITY
    return main, second, sens


def holds(text, row):
    if text == "":
        return None
    v, threshold = float(text), number(row["threshold"])
    return v < threshold if row["better"] == "lower" else v > threshold


def prop(row):
    if row["ours_value"] == row["second_value"] == "":
        return None, None, None  # nothing measurable is stated
    assert row["better"] in ("lower", "higher") and row["threshold"] != "", row["id"]
    return holds(row["ours_value"], row), holds(row["second_value"], row), None


def best(values, k, quantity):
    """The k lowest of {item: value}, with every item tied with the k-th."""
    if quantity == "mse":
        values = {i: max(v, RESOLUTION) for i, v in values.items()}
    cut = sorted(values.values())[k - 1]
    return {i for i, v in values.items() if v <= cut}


def ranking(row, items):
    k, q = int(float(row["threshold"])), row["quantity"]
    assert row["better"] == "lower" and len(items) > k
    paper = set(pd.Series({i: number(r["paper_value"]) for i, r in items.iterrows()})
                .sort_values(kind="stable").index[:k])

    def placed(column):
        ours = best({i: number(r[column]) for i, r in items.iterrows()}, k, q)
        return paper <= ours  # ours holds at least k items: equal, or the paper's among ties

    sens = placed("sensitivity_median") if (items["sensitivity_median"] != "").all() else None
    return placed("ours_median"), number(row["second_low"]) > 0, sens


def recomputed(row, table):
    """(main, second, sensitivity) verdicts of one row, in words."""
    parts = table[table["part_of"] == row["id"]]
    if row["kind"] == "ranking" and row["level"] != "part":
        out = ranking(row, parts)
    elif len(parts):
        flags = [recomputed(p, table) for _, p in parts.iterrows()]
        out = tuple(every(f == WORDS[True] for f in column) for column in zip(*flags))
    elif row["kind"] == "value":
        out = value(row, table)
    elif row["kind"] == "comparison":
        out = comparison(row)
    elif row["kind"] == "property":
        out = prop(row)
    else:  # a ranked item carries its ranking's verdicts
        parent = table.loc[row["part_of"]]
        return parent["verdict"], parent["second_verdict"], parent["sensitivity_verdict"]
    main, second, sens = (WORDS[v] for v in out)
    return main, second, sens if row["sensitivity_verdict"] != "" else ""


def test_every_verdict_follows_from_the_file(table):
    wrong = []
    for _, row in table.iterrows():
        got = recomputed(row, table)
        have = (row["verdict"], row["second_verdict"], row["sensitivity_verdict"])
        if got != have:
            wrong.append((row["id"], got, have))
    assert not wrong, wrong


def test_the_recomputation_reads_numbers_not_prose(table):
    # every row that is not determinable by its own rule has numbers behind its verdicts
    kinds = table["kind"].value_counts()
    assert {"value", "comparison", "property", "ranking"} <= set(kinds.index)
    comparisons = table[(table["kind"] == "comparison")
                        & ~table["id"].isin(table["part_of"])]
    with_pairs = comparisons[comparisons["n_seeds"] != ""]
    assert len(with_pairs) >= 12  # every comparison and every quantity it compares
    for column in ("ours_median", "ours_low", "ours_high", "share_better", "n_seeds"):
        assert (with_pairs[column] != "").all(), column
    for _, r in table[table["quantity"] == "difference"].iterrows():
        n, share = int(r["n_seeds"]), number(r["share_better"])
        assert abs(share * n - round(share * n)) < 1e-6, r["id"]  # a share of n pairs
        assert number(r["ours_low"]) <= number(r["ours_median"]) <= number(r["ours_high"])
    properties = table[table["kind"] == "property"]
    decided = properties[properties["verdict"] != "not determinable"]
    assert (decided["ours_value"] != "").all() and (decided["threshold"] != "").all()
    # the verdict words are not copied from the prose: a changed number changes a verdict
    row = with_pairs.iloc[0].copy()
    row["ours_median"] = str(-number(row["ours_median"]))
    assert recomputed(row, table)[1] != row["second_verdict"]


def test_every_value_row_carries_its_numbers(table):
    values = table[table["kind"] == "value"]
    assert len(values) >= 72 + 6  # the cells of Tables 5-7 and 9, and the claims
    assert set(values["quantity"]) <= {"mse", "percent", "count", "other"}
    measured = values[values["quantity"] != "other"]
    for column in ("paper_value", "ours_median", "ours_low", "ours_high", "n_seeds"):
        assert (measured[column] != "").all(), column
    lows, meds, highs = (measured[c].astype(float) for c in
                         ("ours_low", "ours_median", "ours_high"))
    assert ((lows <= meds) & (meds <= highs)).all()
    assert set(measured["n_seeds"].astype(int)) <= {1, 5, 20}
    assert set(table["contribution"]) <= CONTRIBUTIONS
    assert set(table["by_construction"]) <= {"True", "False"}


def test_ids_are_unique_and_no_id_is_another_claims_prefix(table):
    assert table["id"].is_unique
    claims = table[table["level"] == "claim"]["id"]
    for cid in claims:
        # a row whose id starts with a claim's id is that claim's part, nothing else
        starts = table[table["id"].str.startswith(cid + "-") | table["id"].str.startswith(
            cid + "/")]
        assert (starts["part_of"] == cid).all(), (cid, starts["id"].tolist())
    assert set(table["part_of"]) - {""} <= set(table["id"])


def test_a_row_of_rows_is_reproduced_when_every_cell_is(table):
    for cid in [f"4.1-T{t}-{m}" for t in "567" for m in ("mse", "smape")] + [
            "4.2-11", "4.2-12", "4.2-13"]:
        row = table.loc[cid]
        assert row["quantity"] == "other"
        cells = table[table["part_of"] == cid]
        assert len(cells) == 8 and (cells["level"] == "table cell").all(), cid


def test_the_counts_leave_out_what_holds_by_construction(table):
    claims = table[table["level"] == "claim"]
    built = claims[claims["by_construction"] == "True"]
    assert set(built["id"]) == {"1-1", "1-2", "4-2", "4.2-3", "4.2-5"}
    assert built["note"].str.startswith("holds by construction").all()
    tested = claims[claims["by_construction"] == "False"]
    findings = json.loads((RESULTS / "findings.json").read_text())
    assert findings["verdict_counts"] == {v: int((tested["verdict"] == v).sum())
                                          for v in WORDS.values()}
    assert sorted(findings["by_construction"]) == sorted(built["id"])
    for contribution, levels in findings["by_contribution"].items():
        assert set(levels) <= {"claim", "table cell"}  # parts are never counted
        for level, counts in levels.items():
            rows = table[(table["contribution"] == contribution) & (table["level"] == level)]
            assert counts["holds by construction"] == int((rows["by_construction"]
                                                           == "True").sum())
            kept = rows[rows["by_construction"] == "False"]
            for v in WORDS.values():
                assert counts[v] == int((kept["verdict"] == v).sum()), (contribution, level, v)
