"""The claim builders against synthetic records whose verdicts are known by construction."""
import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.paper import ACTIVATION_TABLES
from uavstudy.prediction import PAPER_ACTIVATIONS
from uavstudy.reproduction import (prediction_claims, sensitivity_summary, verdict_markdown,
                                   verdict_table)

SEEDS = range(5)


def _record(mse_of, settings=("default",), smape=0.2):
    """A record of test rows: mse_of(axis, activation, seed, setting) per cell."""
    rows = []
    for setting in settings:
        for axis in "xyz":
            for act in (*PAPER_ACTIVATIONS, "linear"):
                for s in SEEDS:
                    m = mse_of(axis, act, s, setting)
                    rows.append({"dataset": "minjerk", "setting": setting, "axis": axis,
                                 "activation": act, "seed": s, "split": "test", "mse": m,
                                 "smape": smape, "smape_with_near_zero": smape * 2,
                                 "smape_left_out": 75, "epochs": 10, "stop_reason": "x"})
    return pd.DataFrame(rows)


def _paper(axis, act):
    return ACTIVATION_TABLES[axis][act][0]


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(500, seed=0)


def test_the_paper_itself_reproduces_its_own_tables(swarm):
    # our seeds spread around the paper's values by +-20 %: every MSE cell is reproduced
    rec = _record(lambda a, act, s, st: 1e-27 if act == "linear"
                  else _paper(a, act) * (0.8 + 0.1 * s))
    table = verdict_table(prediction_claims(rec, swarm)).set_index("id")
    for t in "567":
        cells = table[table.index.str.startswith(f"4.1-{t}-mse-")]
        below = cells.index.str.endswith(("adaptoswelligauss",)) | cells["paper"].astype(
            float).lt(1e-12)
        assert (cells.loc[~below, "verdict"] == "reproduced").all()
        # a paper value below the rounding floor, with ours below it too, is undecidable
        assert (cells.loc[cells["paper"].astype(float) < 1e-12, "verdict"]
                == "not determinable").all()
    # AdaptoSwelliGauss is the paper's best on every axis, ours too: reproduced
    assert table.loc["4.1-9", "verdict"] == "reproduced"
    assert table.loc["4.1-2", "verdict"] == "reproduced"  # ReLU and Elliott best on X


def test_adaptoswelligauss_worst_everywhere_is_not_reproduced(swarm):
    rec = _record(lambda a, act, s, st: 1e-27 if act == "linear" else
                  (1e-2 if act == "adaptoswelligauss" else 1e-6 * (1 + s)))
    table = verdict_table(prediction_claims(rec, swarm)).set_index("id")
    assert table.loc["4.1-9", "verdict"] == "not reproduced"
    assert "lowest on 0 of 3 axes" in table.loc["4.1-9", "ours"]
    assert table.loc["4.1-3", "verdict"] == "not reproduced"


def test_the_table1_claim_is_not_determinable_and_reads_the_order_as_a_bound(swarm):
    # the earlier work measured other data: a better error here is no better method
    low = _record(lambda a, act, s, st: 1e-27 if act == "linear" else 1e-25)
    high = _record(lambda a, act, s, st: 1e-27 if act == "linear" else 1e-6)
    for rec, own in ((low, "reproduced"), (high, "not reproduced")):
        row = verdict_table(prediction_claims(rec, swarm)).set_index("id").loc["2-1"]
        assert row["verdict"] == row["second_verdict"] == "not determinable"
        assert pd.isna(row["n_seeds"]) and pd.isna(row["share_better"])  # no pairs
        # our own errors against the claimed order: shown in the note, not as a verdict
        assert row["sensitivity_verdict"] == ""
        assert f"on the minjerk data {own}" in row["note"]


def test_claims_without_chapter_3_are_not_determinable(swarm):
    rec = _record(lambda a, act, s, st: 1e-6)
    table = verdict_table(prediction_claims(rec, swarm)).set_index("id")
    for cid in ("3.2-5", "4.1-10", "4.1-11", "3.2-7"):
        assert table.loc[cid, "verdict"] == "not determinable", cid
    # the properties of the function are computed, not read
    assert table.loc["3.2-3", "verdict"] == "not reproduced"
    assert table.loc["3.2-2", "verdict"] == "reproduced"


def test_the_noise_control_compares_the_increase_over_the_noise_free_run(swarm):
    rows = []
    for lv in (0.0, 0.1, 0.5):
        for s in SEEDS:
            for act, base, gain in (("elliott", 1e-6, 1.0), ("elliott_gauss", 2e-2, 0.5)):
                rows.append({"experiment": "noise", "dataset": "minjerk", "axis": "x",
                             "activation": act, "seed": s, "split": "test_clean",
                             "noise": lv, "mse": base + gain * lv ** 2})
    abl = pd.DataFrame(rows)
    rec = _record(lambda a, act, s, st: 1e-6)
    row = verdict_table(prediction_claims(rec, swarm, ablations=abl)).set_index("id").loc[
        "3.2-5"]
    # the Gaussian halves the increase: reproduced, though its noise-free error is larger
    assert row["verdict"] == "reproduced" and "100%" in row["ours"]
    # the policy's second reading of a comparison: the median alone
    assert row["second_verdict"] == "reproduced"
    # read on the clean-target MSE itself, the larger noise-free error decides at sigma 0.1
    assert row["sensitivity_verdict"] == "not reproduced"


def test_sensitivity_summary_says_which_conclusions_survive():
    def mse(a, act, s, setting):
        if act == "linear":
            return 1e-27
        if setting == "flipped" and act == "adaptoswelligauss":
            return 1e-20  # best of eight in this setting
        return {"adaptoswelligauss": 1e-2}.get(act, 1e-8 * (1 + s))
    rec = _record(mse, settings=("default", "flipped"))
    rec = rec[(rec["setting"] == "default") | (rec["axis"] == "z")]
    s = sensitivity_summary(rec, n_boot=200)
    assert list(s.index) == [("default", "z"), ("flipped", "z")]
    assert s.loc[("default", "z"), "last"] and s.loc[("default", "z"), "linear_best"]
    assert not s.loc[("flipped", "z"), "not_best"]
    with pytest.raises(InputError, match="no sensitivity setting"):
        sensitivity_summary(rec[rec["setting"] == "default"])


def test_the_rendered_table_links_chapters_and_sections(swarm):
    rec = _record(lambda a, act, s, st: 1e-6)
    table = verdict_table(prediction_claims(rec, swarm))
    md = verdict_markdown(table[table["id"].isin(["4-2", "2-1"])])
    assert "{doc}`/notebooks/01_data_generation`" in md and "{ref}`ch2-linearity`" in md
    assert md.count("\n") == 3 and np.all([len(line) > 0 for line in md.splitlines()])
