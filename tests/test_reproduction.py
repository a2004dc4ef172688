"""The verdict policy: one rule per kind of claim, a second reading, and the table it writes."""
import math

import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.reproduction import (ACCIDENT_DECADES, POLICY, TOLERANCES, VERDICT_COLUMNS,
                                   VERDICTS, Claim, agrees, comparison_verdict, decades,
                                   interval_verdict, percentile_of, policy_markdown,
                                   policy_table, ranking_verdict, smape_verdict,
                                   spearman_interval, value_verdict, verdict, verdict_counts,
                                   verdict_markdown, verdict_table, write_verdicts)


@pytest.mark.parametrize("ours, paper, measure, expected", [
    (1.0e-10, 1.0e-9, "mse", True),      # exactly one decade: agrees
    (0.99e-10, 1.0e-9, "mse", False),    # just past it
    (5e-9, 1e-9, "mse", True),
    (2e-26, 1.7e-10, "mse", False),
    (0.30, 0.15, "percent", True),
    (0.31, 0.15, "percent", False),
    (7e-5, 0.16, "percent", False),
    (236, 262, "count", True),           # -9.9 %
    (235, 262, "count", False),          # -10.3 %
    (6, 7, "count", False),              # below 10, a count must match exactly
    (0, 0, "count", True),
    (None, 1.0, "mse", None),
    (float("nan"), 1.0, "count", None),
])
def test_agreement_tolerances(ours, paper, measure, expected):
    assert agrees(ours, paper, measure) is expected


def test_value_rule_needs_the_range_and_the_median():
    # inside the range but the median is 3 decades off: not reproduced; the range alone passes
    v = value_verdict(1e-9, [1e-13, 1e-12, 1e-12, 1e-6, 1e-5], "mse")
    assert v["in_range"] and not v["median_agrees"]
    assert (v["verdict"], v["alternative_verdict"]) == ("not reproduced", "reproduced")
    # the median agrees, but every seed lies above the paper's value: neither reading passes
    v = value_verdict(1.0e-9, [3e-9, 4e-9, 5e-9, 6e-9, 7e-9], "mse")
    assert v["median_agrees"] and not v["in_range"]
    assert (v["verdict"], v["alternative_verdict"]) == ("not reproduced", "not reproduced")
    v = value_verdict(7, [6, 7, 7, 8, 9] * 4, "count")
    assert v["verdict"] == "reproduced" and v["n"] == 20
    assert v["p5"] == 6 and v["p95"] == 9 and v["median"] == 7


def test_the_range_is_of_observed_values():
    # five seeds spread over decades: the range is [smallest, largest], not interpolated
    v = value_verdict(2e-11, [1e-11, 2e-9, 3e-8, 4e-6, 5e-6], "mse")
    assert (v["p5"], v["p95"]) == (1e-11, 5e-6) and v["in_range"]
    # twenty swarms: one value left out at each end
    v = value_verdict(7, list(range(20)), "count")
    assert (v["p5"], v["p95"]) == (1, 18)  # one left out at each end of twenty


def test_mses_below_the_training_resolution_are_read_as_it():
    from uavstudy.reproduction import TRAINING_RESOLUTION_M2, best_of

    assert TRAINING_RESOLUTION_M2 == 1e-12
    # ours at rounding level, the paper's above the floor: compared as 1e-12
    v = value_verdict(5e-12, [1e-26, 3e-20, 2e-18, 4e-22, 1e-25], "mse")
    assert v["median"] == 1e-12 and v["verdict"] == "not reproduced"  # outside [1e-12, 1e-12]
    v = value_verdict(5e-12, [1e-26, 3e-20, 2e-18, 4e-22, 2e-11], "mse")
    assert v["verdict"] == "reproduced"  # inside [1e-12, 2e-11], median within a factor 10
    # both below the floor: cannot be told apart
    v = value_verdict(2e-13, [8e-15, 1e-16, 3e-14, 2e-15, 9e-13], "mse")
    assert v["verdict"] == v["alternative_verdict"] == "not determinable"
    # rankings tie below the floor; the paper's set must then be among the tied
    meds = pd.Series({"relu": 2e-26, "maxout": 1.5e-20, "swish": 8e-15, "elliott": 3e-6})
    assert best_of(meds, 2) == ["relu", "maxout", "swish"]
    assert ranking_verdict(best_of(meds, 2), ("relu", "swish")) == "reproduced"
    assert ranking_verdict(best_of(meds, 2), ("relu", "elliott")) == "not reproduced"
    # counts are never clipped
    assert value_verdict(0, [0, 0, 0], "count")["verdict"] == "reproduced"


def test_value_rule_with_one_value_is_the_tolerance():
    assert value_verdict(262, 252, "count")["verdict"] == "reproduced"      # -3.8 %
    assert value_verdict(262, 229, "count")["verdict"] == "not reproduced"  # -12.6 %
    assert value_verdict(262, [np.nan], "count")["verdict"] == "not determinable"


def test_a_smape_agreement_beside_a_far_off_mse_is_accidental():
    mse = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3]
    v = smape_verdict(0.15, [0.13, 0.14, 0.15, 0.2, 0.3], 5.1e-11, mse)
    assert v["accidental"] and v["verdict"] == "not reproduced"
    assert v["mse_decades"] == pytest.approx(math.log10(3e-3 / 5.1e-11))
    # the same SMAPE beside an MSE within the accident bound agrees
    near = [5.1e-11 * 10 ** (ACCIDENT_DECADES - 0.5)] * 5
    v = smape_verdict(0.15, [0.13, 0.14, 0.15, 0.2, 0.3], 5.1e-11, near)
    assert not v["accidental"] and v["verdict"] == "reproduced"
    # the second reading is the literal formula, by the same rule
    v = smape_verdict(0.15, [0.13, 0.14, 0.15, 0.2, 0.3], 5.1e-11, near, [1.0] * 5)
    assert v["alternative_verdict"] == "not reproduced" and v["literal_median"] == 1.0


def test_an_interval_claim_and_its_upper_bound_reading():
    v = interval_verdict(1e-14, 1e-11, [2e-26, 3e-25, 8e-15])
    assert (v["verdict"], v["alternative_verdict"]) == ("not reproduced", "reproduced")
    assert interval_verdict(1e-14, 1e-11, [1e-15, 1e-10])["verdict"] == "reproduced"
    assert interval_verdict(1e-11, 1e-14, [2e-10])["verdict"] == "not reproduced"
    with pytest.raises(InputError, match="factor tolerance"):
        interval_verdict(1, 2, [1], "count")


def test_percentile_places_the_paper_in_ours():
    assert percentile_of(7, [6, 7, 8, 9]) == 37.5
    assert percentile_of(0, [1, 2]) == 0.0 and percentile_of(3, [1, 2]) == 100.0
    assert math.isnan(percentile_of(1, [np.nan]))


def test_comparison_rule_is_paired_and_needs_a_majority():
    a = np.array([1.0, 1, 1, 1, 9])
    b = np.array([2.0, 2, 2, 2, 2])
    v = comparison_verdict(a, b)
    assert v["share_better"] == 0.8 and v["verdict"] == "reproduced"
    v = comparison_verdict(np.array([1.0, 1, 1, 9, 9]), b)
    assert v["share_better"] == 0.6
    assert (v["verdict"], v["alternative_verdict"]) == ("not reproduced", "reproduced")
    assert comparison_verdict([3.0], [2.0], better="higher")["verdict"] == "reproduced"
    with pytest.raises(InputError, match="same length"):
        comparison_verdict([1, 2], [1])
    with pytest.raises(InputError, match="majority"):
        comparison_verdict([1], [2], majority=0.4)


def test_ranking_and_property_rules():
    assert ranking_verdict(["relu", "swish", "elliott"], ("elliott", "relu", "swish")) == "reproduced"
    assert ranking_verdict(["relu", "swish", "maxout"], ("elliott", "relu", "swish")) == "not reproduced"
    assert [verdict(True), verdict(False), verdict(None)] == list(VERDICTS)


def test_spearman_interval_covers_a_perfect_and_a_reversed_ranking():
    paper = pd.Series([1.0, 2.0, 3.0, 4.0], index=list("abcd"))
    rows = np.tile([1.0, 2.0, 3.0, 4.0], (6, 1)) + np.random.default_rng(0).normal(0, 0.1, (6, 4))
    same = spearman_interval(pd.DataFrame(rows, columns=list("abcd")), paper, n_boot=200)
    assert same["rho"] == pytest.approx(1.0) and same["low"] > 0.5
    assert same["verdict"] == "reproduced"
    rev = spearman_interval(pd.DataFrame(rows[:, ::-1], columns=list("abcd")), paper, n_boot=200)
    assert rev["rho"] == pytest.approx(-1.0) and rev["high"] < 0
    assert rev["verdict"] == "not reproduced"
    with pytest.raises(InputError, match="no column"):
        spearman_interval(pd.DataFrame(rows[:, :3], columns=list("abc")), paper)


def test_the_vectorised_bootstrap_is_spearmans_rho_of_each_resample():
    # against scipy's spearmanr on the same resamples, ties among the medians included
    from scipy.stats import spearmanr

    from uavstudy._checks import as_rng

    gen = np.random.default_rng(3)
    table = np.round(gen.lognormal(0, 3, size=(5, 6)), 1)
    table[:, 2] = table[:, 1]  # a tie in every resample
    paper = pd.Series(gen.permutation(6).astype(float), index=list("abcdef"))
    got = spearman_interval(pd.DataFrame(table, columns=list("abcdef")), paper, n_boot=300,
                            rng=5)
    picks = as_rng(5).integers(0, 5, (300, 5))
    ref = [spearmanr(np.median(table[p], axis=0), paper.to_numpy()).statistic for p in picks]
    lo, hi = np.nanpercentile(ref, [2.5, 97.5])
    assert got["low"] == pytest.approx(lo) and got["high"] == pytest.approx(hi)


def _claim(i, v="reproduced", level="claim"):
    return Claim(id=f"4.2-9{i}", section="4.2", claim=f"c{i}", kind="value", paper="1", ours="1",
                 quantity="count", paper_value=1.0, ours_median=1.0, ours_low=1.0,
                 ours_high=1.0, n_seeds=1,
                 verdict=v, second_verdict=v, second_reading="-", rule="value",
                 evidence="chapter 4", evidence_ref="ch4", level=level)


def test_verdict_table_and_file(tmp_path):
    table = verdict_table([_claim(1), _claim(2, "not reproduced"), _claim(3, "not determinable"),
                           _claim(4, level="table cell")])
    assert list(table.columns) == list(VERDICT_COLUMNS)
    assert verdict_counts(table).to_dict() == {"reproduced": 1, "not reproduced": 1,
                                               "not determinable": 1}
    assert verdict_counts(table, level="table cell")["reproduced"] == 1
    assert verdict_counts(table, level=None)["reproduced"] == 2
    path = tmp_path / "verdicts.csv"
    write_verdicts(table, path)
    back = pd.read_csv(path, keep_default_na=False)
    assert back["verdict"].tolist() == table["verdict"].tolist()
    assert back["contribution"].tolist() == ["ICDAB"] * 4
    # a claim that holds by construction keeps its verdict and leaves the counts
    built = verdict_table([_claim(1), Claim(**{**_claim(3).__dict__, "id": "4.2-3",
                                              "by_construction": None, "note": ""})])
    assert built.set_index("id").loc["4.2-3", "by_construction"]
    assert built.set_index("id").loc["4.2-3", "note"].startswith("holds by construction")
    assert verdict_counts(built)["reproduced"] == 1
    assert verdict_counts(built, by_construction=True)["reproduced"] == 2
    with pytest.raises(InputError, match="unique"):
        verdict_table([_claim(1), _claim(1)])
    with pytest.raises(InputError, match="lacks column"):
        write_verdicts(table.drop(columns="rule"), tmp_path / "x.csv")
    assert not (tmp_path / "x.csv").exists()


def test_claims_are_checked():
    with pytest.raises(InputError, match="claim needs"):
        Claim(id="1", section="1", claim="", kind="value", paper="", ours="", verdict="reproduced",
              second_verdict="reproduced", second_reading="", rule="", evidence="")
    with pytest.raises(InputError, match="unknown verdict"):
        _claim(1, "maybe")


def test_policy_is_stated_for_every_kind():
    table = policy_table()
    assert set(table.index) == set(POLICY) == {"value", "comparison", "ranking", "property"}
    assert table.notna().all().all()


def test_the_policy_prose_is_built_from_the_rules():
    text = policy_markdown()
    for kind, rule in POLICY.items():
        assert f"(`{kind}`)" in text and rule["second reading"] in text
    assert f"more than {ACCIDENT_DECADES:g} decades" in text
    assert "factor of 10" in POLICY["value"]["tolerance"] and TOLERANCES["mse"][1] == 10.0
    assert "..." not in text


def test_the_markdown_table_keeps_every_text_whole():
    long = "a claim " * 40 + "| with a bar"
    table = verdict_table([Claim(id="1-1", section="1", claim=long, kind="property", paper="p",
                                 ours="o", verdict="reproduced",
                                 second_verdict="not reproduced", second_reading="r",
                                 rule="rule", evidence="e", evidence_ref="ch2-ranking")])
    md = verdict_markdown(table)
    row = md.splitlines()[2]
    assert " ".join(long.split()).replace("|", "\\|") in row and "..." not in md
    assert "{ref}`ch2-ranking`" in row and "**reproduced**" in row


def test_the_verdicts_column_sets_both_readings_in_one_cell_and_a_class_wraps_it():
    table = verdict_table([Claim(id="1-1", section="1", claim="c", kind="property", paper="p",
                                 ours="o", verdict="reproduced",
                                 second_verdict="not reproduced", second_reading="r",
                                 rule="rule", evidence="e", evidence_ref="ch2-ranking")])
    md = verdict_markdown(table, columns=("id", "verdicts"))
    # 1-1 holds by construction (the limit caps the manipulations): the cell says so
    assert md.splitlines() == ["| id | verdict (second verdict) |", "|---|---|",
                               "| 1-1 | **reproduced** (not reproduced) *(holds by "
                               "construction)* |"]
    wrapped = verdict_markdown(table, columns=("id", "verdicts"), css_class="narrow")
    assert wrapped.splitlines() == ["```{container} narrow", "", *md.splitlines(), "```"]


def test_decades_and_refusals():
    assert decades(1e-6, 1e-9) == pytest.approx(3.0)
    assert math.isclose(decades(2.0, 2.0), 0.0)
    with pytest.raises(InputError, match="ours"):
        decades(0.0, 1.0)
    with pytest.raises(InputError, match="unknown measure"):
        agrees(1, 1, "ratio")
