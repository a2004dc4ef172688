"""The acceptance record's two readings: the passing margins and the frontier of risk."""
import numpy as np
import pandas as pd
import pytest
from scipy.stats import beta

from uavstudy import InputError
from uavstudy.studies.acceptance_tables import frontier, passing_table


def record():
    rows = []
    for m, seeds, draws, failed in ((0.0, [0], 10, [7]), (0.1, [0, 1], 10, [0, 2]),
                                    (0.2, range(20), 50, [0] * 20)):
        for s, k in zip(seeds, failed):
            rows.append({"planner": "launch-offsets", "envelope": "default", "pads": "paper",
                         "margin_m": m, "seed": s, "n_draws": draws, "n_failed": k,
                         "takeoff_makespan_s": 50.0 + 100 * m + s,
                         "formation_s": 50.0 + 100 * m + s,
                         "min_separation_m": 0.9 + m + 0.001 * s,
                         "passing_margin_m": 0.2})
    return pd.DataFrame(rows)


def test_the_passing_margin_has_its_missions_and_an_exact_bound():
    t = passing_table(record()).iloc[0]
    assert t["passing_margin_m"] == 0.2 and t["n_swarms"] == 20
    assert t["missions"] == 1000 and t["failed"] == 0
    # 0 of 1,000: the one-sided 95 % bound is 1 - 0.05 ** (1 / 1000)
    assert t["risk_upper_95"] == pytest.approx(1 - 0.05 ** (1 / 1000), rel=1e-9)
    assert t["risk_high"] == pytest.approx(beta.ppf(0.975, 1, 1000), rel=1e-9)
    # the study's range over twenty swarms leaves one out at each end
    assert (t["takeoff_median_s"], t["takeoff_low_s"], t["takeoff_high_s"]) == \
        (np.median(70.0 + np.arange(20)), 71.0, 88.0)
    assert t["min_separation_m"] == pytest.approx(1.1)
    assert (t["margin_below_m"], t["failed_below"], t["missions_below"]) == (0.1, 2, 20)


def test_the_frontier_counts_every_margin_flown():
    f = frontier(record())
    assert f["margin_m"].tolist() == [0.0, 0.1, 0.2]
    assert f["missions"].tolist() == [10, 20, 1000]
    assert f["risk"].tolist() == [0.7, 0.1, 0.0]
    low, high = beta.ppf(0.025, 7, 4), beta.ppf(0.975, 8, 3)
    assert f.loc[0, "risk_low"] == pytest.approx(low) and \
        f.loc[0, "risk_high"] == pytest.approx(high)


def test_a_record_without_its_columns_is_refused_in_one_line():
    with pytest.raises(InputError, match="lacks the column"):
        passing_table(record().drop(columns="n_failed"))


def test_a_confirmation_in_progress_says_how_far_it_was_flown():
    r = record()
    r = r[~((r["margin_m"] == 0.2) & (r["seed"] >= 12))].assign(passing_margin_m=np.nan)
    t = passing_table(r).iloc[0]
    assert np.isnan(t["passing_margin_m"])
    assert (t["last_margin_m"], t["last_swarms"], t["last_missions"], t["last_failed"]) == \
        (0.2, 12, 600, 0)
    assert t["last_risk_upper_95"] == pytest.approx(1 - 0.05 ** (1 / 600), rel=1e-9)
