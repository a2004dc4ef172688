"""Take-off time as the outcome: every strategy's batches and smallest safe delay, by hand."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions, greedy_batches, run_icdab
from uavstudy.icdab.takeoff import STRATEGIES, STRATEGY_COLUMNS, takeoff_plans, takeoff_strategies
from uavstudy.icdab import SafetyParams, Swarm


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(70, seed=11, start_range=(10, 20), destination_range=(40, 50))


@pytest.fixture(scope="module")
def plans(swarm):
    return takeoff_plans(swarm)


@pytest.fixture(scope="module")
def table(swarm, plans):
    return takeoff_strategies(swarm, plans=plans)


def _shifted(positions, batches, m):
    """By hand: batch b launched b * m samples late, in the air from launch to landing only."""
    n, s, _ = positions.shape
    total = s + (len(batches) - 1) * m
    g = np.zeros((n, total, 3))
    act = np.zeros((n, total), dtype=bool)
    for b, members in enumerate(batches):
        g[members, b * m:b * m + s] = positions[members]
        act[members, b * m:b * m + s] = True
    return g, act


def test_every_strategy_and_column(table):
    assert table.index.tolist() == list(STRATEGIES)
    assert table.columns.tolist() == list(STRATEGY_COLUMNS)
    assert table.loc["icdab", "strategy"] == STRATEGIES["icdab"]
    assert table["avoidance"].tolist() == [False] * 4 + [True] * 3
    assert (table.loc[~table["avoidance"].astype(bool), "path_increase_total_m"] == 0).all()
    assert (table["n_batches"] >= 1).all()


def test_each_safe_schedule_holds_in_continuous_time_and_is_the_smallest(table, plans):
    for key, row in table.iterrows():
        plan = plans[key]
        batches = [b.tolist() for b in plan.batches.batches]
        assert sorted(u for b in batches for u in b) == list(range(70))
        if key == "all_at_once":
            ref = detect_collisions(plan.positions, method="brute", time_model="linear")
            assert row["n_conflict_pairs"] == ref.n_pairs > 0 and not row["safe"]
            assert row["takeoff_makespan_s"] == 0.0 and row["mission_makespan_s"] == 200.0
            continue
        assert row["safe"], key
        m = int(row["delay_s"])  # samples are 1 s apart
        g, act = _shifted(plan.positions, batches, m)
        assert detect_collisions(g, active=act, method="brute",
                                 time_model="linear").n_pairs == 0, key
        g, act = _shifted(plan.positions, batches, m - 1)
        assert detect_collisions(g, active=act, method="brute", time_model="linear").n_pairs > 0, key
        assert row["takeoff_makespan_s"] == (len(batches) - 1) * m
        assert row["mission_makespan_s"] == row["takeoff_makespan_s"] + 200.0
        assert row["n_batches"] == len(batches)
        assert row["largest_batch"] == max(len(b) for b in batches)


def test_the_batchings_are_what_they_say(swarm, plans):
    report = detect_collisions(swarm, method="brute", time_model="linear")
    adj = report.adjacency()
    # every batch of every strategy is free of conflicts in continuous time
    for plan in plans.values():
        if plan.key == "all_at_once":
            continue
        for b in plan.batches.batches:
            assert detect_collisions(plan.positions[b], method="brute",
                                     time_model="linear").n_pairs == 0
    got = [b.tolist() for b in plans["greedy_all"].batches.batches]
    assert got == greedy_batches(range(70), adj)  # first fit over all UAVs in index order
    assert [b.tolist() for b in plans["standard"].batches.batches][0] == \
        np.setdiff1d(np.arange(70), report.uavs).tolist()  # the UAVs in no conflict first
    # ICDAB with DSatur keeps ICDAB's free batch and colours the same list
    tri, ds = plans["icdab"].batches, plans["icdab_dsatur"].batches
    assert ds.batches[0].tolist() == tri.batches[0].tolist()
    assert sorted(np.concatenate(ds.batches[1:]).tolist()) == \
        sorted(np.concatenate(tri.batches[1:]).tolist())


def test_the_plans_hold_the_runs_the_table_uses(swarm, plans, table):
    one = Swarm(swarm)  # one swarm, its conflicts found once, for the plans and the table
    again = takeoff_strategies(one, plans=takeoff_plans(one))
    assert again.drop(columns="strategy").equals(table.drop(columns="strategy"))
    tri, smooth = plans["icdab"].result, plans["icdab_smooth"].result
    assert (tri.parameters["padding"], smooth.parameters["padding"]) == ("triangle", "smooth")
    assert plans["icdab"].positions is tri.avoidance.positions
    assert table.loc["icdab", "delay_s"] == tri.schedule.delta
    wider = run_icdab(Swarm(swarm, SafetyParams(safe_distance=2.3)))
    assert wider.parameters["safe_distance"] == 2.3 != tri.parameters["safe_distance"]
    with pytest.raises(InputError, match="every strategy"):
        takeoff_strategies(swarm, plans={k: plans[k] for k in list(plans)[:-1]})


def test_the_paper_reading_at_the_samples(swarm):
    plans = takeoff_plans(swarm, time_model="samples")
    t = takeoff_strategies(swarm, time_model="samples", plans=plans)
    assert plans["icdab"].result.parameters["time_model"] == "samples"
    for key, row in t.iloc[1:].iterrows():
        assert row["safe"], key
        batches = [b.tolist() for b in plans[key].batches.batches]
        g, act = _shifted(plans[key].positions, batches, int(row["delay_s"]))
        assert detect_collisions(g, active=act, method="brute",
                                 time_model="samples").n_pairs == 0, key


@pytest.mark.parametrize("kwargs, match", [({"time_model": "exact"}, "time_model"),
                                           ({"limit": 0}, "limit"),
                                           ({"k": 0}, "k must")])
def test_bad_input_is_one_line(swarm, kwargs, match):
    with pytest.raises(InputError, match=match):
        takeoff_strategies(swarm, **kwargs)
