"""The sweep task ``flown_acceptance``: one plan per cell, flown over its draws."""
import math

import numpy as np
import pandas as pd
import pytest

from uavstudy import InputError
from uavstudy.studies import (ACCEPTANCE_COLUMNS, ACCEPTANCE_DEFAULTS, acceptance_cell,
                              acceptance_rows, passing_margins)
from uavstudy.sweep import get_task, run_grid
from uavstudy.takeoff import clopper_pearson

SMALL = {"n_uavs": 10, "n_draws": 2, "budget": 3}


@pytest.fixture(scope="module")
def layers_cell():
    return acceptance_cell({**SMALL, "planner": "layers"}, 3)


def test_the_task_is_registered_and_refuses_bad_cells_in_one_line():
    task = get_task("flown_acceptance")
    assert task.defaults() == ACCEPTANCE_DEFAULTS
    for bad, message in (({"planner": "orca"}, "planner"), ({"envelope": "stormy"}, "envelope"),
                         ({"n_draws": 1001}, "n_draws"), ({"pads": "hex"}, "pads"),
                         ({"planner": "layers", "launch_tolerance": 0.5}, "launch_tolerance"),
                         ({"planner": "icdab", "launch_tolerance": 0.5}, "launch_tolerance"),
                         ({"margin": -0.1}, "margin")):
        with pytest.raises(InputError, match=message) as info:
            task.check({**ACCEPTANCE_DEFAULTS, **bad})
        assert "\n" not in str(info.value)


def test_a_cell_records_its_draws_and_its_plan(layers_cell):
    c = layers_cell
    assert "n_draws" not in c and 0 <= c["n_failed"] <= 2  # n_draws is the cell's key
    assert c["first_flight_seed"] == 3000  # flight seed 0 + 1000 x swarm seed 3
    assert c["min_separation_m"] <= c["min_separation_p50_m"]
    assert c["takeoff_makespan_s"] >= 0 and c["mission_makespan_s"] > c["takeoff_makespan_s"]
    expected = 1.0 if c["n_failed"] == 2 else clopper_pearson(c["n_failed"], 2)["upper_one_sided"]
    assert c["risk_upper_95"] == pytest.approx(expected, rel=1e-12)
    assert c["n_failed"] > 0 or c["risk_upper_95"] == pytest.approx(1 - 0.05 ** 0.5)


def test_the_same_air_for_every_planner_of_a_swarm():
    # common random numbers: the first flight seed depends on the swarm, not on the planner
    a = acceptance_cell({**SMALL, "planner": "dsatur", "n_draws": 1}, 5)
    b = acceptance_cell({**SMALL, "planner": "batch-offsets", "n_draws": 1}, 5)
    c = acceptance_cell({**SMALL, "planner": "dsatur", "n_draws": 1}, 6)
    assert a["first_flight_seed"] == b["first_flight_seed"] != c["first_flight_seed"]
    assert a["formation_s"] == a["takeoff_makespan_s"]  # the unchanged paths: on them at launch


def test_icdab_flies_its_batches_at_their_smallest_safe_delay():
    # against chapter 4's own table of the strategies on the same swarm
    from uavstudy.data import generate_swarm
    from uavstudy.icdab import SafetyParams, Swarm, takeoff_strategies

    c = acceptance_cell({**SMALL, "n_uavs": 30, "planner": "icdab", "n_draws": 1}, 4)
    swarm = Swarm(generate_swarm(30, seed=4), SafetyParams(collision_radius=0.5))
    row = takeoff_strategies(swarm, time_model="linear", ground="absent").loc["icdab"]
    assert c["takeoff_makespan_s"] == pytest.approx(row["takeoff_makespan_s"], abs=1e-9)
    assert c["planned_closest_m"] >= 1.0 - 1e-9  # safe as planned, at 2R
    assert c["formation_s"] == c["takeoff_makespan_s"]


def test_climb_first_formation_is_the_last_join():
    c = acceptance_cell({**SMALL, "planner": "climb-offsets", "n_draws": 1}, 2)
    assert c["formation_s"] > c["takeoff_makespan_s"]


def test_the_same_cell_gives_the_same_record(layers_cell):
    again = acceptance_cell({**SMALL, "planner": "layers"}, 3)
    timing = ("plan_seconds", "fly_seconds")
    for key, value in layers_cell.items():
        if key not in timing:
            assert again[key] == value or (math.isnan(value) and math.isnan(again[key])), key


def test_the_record_rows_and_the_passing_margins():
    r = run_grid("flown_acceptance", [{**SMALL, "n_draws": 1, "planner": "layers", "margin": m}
                                      for m in (0.0, 1.0)], seeds=[0, 1])
    rows = acceptance_rows(r.table)
    assert list(rows.columns[:len(ACCEPTANCE_COLUMNS)]) == list(ACCEPTANCE_COLUMNS)
    assert len(rows) == 4 and rows["passes"].dtype == bool
    passing = passing_margins(rows)[("layers", "default", "paper")]
    failed = rows.groupby("margin_m")["n_failed"].sum()
    expected = next((m for m, k in failed.items() if k == 0), math.nan)
    assert passing == expected or (math.isnan(passing) and math.isnan(expected))
    assert rows["passes"].sum() == (0 if math.isnan(expected) else 2)


def test_passing_needs_every_swarm():
    t = pd.DataFrame({"planner": ["p"] * 6, "envelope": ["gusty"] * 6, "pads": ["paper"] * 6,
                      "margin_m": [0.0, 0.0, 0.25, 0.25, 0.5, 0.5],
                      "n_failed": [0, 3, 0, 1, 0, 0]})
    assert passing_margins(t) == {("p", "gusty", "paper"): 0.5}
    assert np.isnan(passing_margins(t.iloc[:4])[("p", "gusty", "paper")])


def test_the_record_from_sweep_folders_is_the_grids_rows(tmp_path):
    # two folders, one margin flown twice for a swarm: the row with more draws is kept
    from uavstudy.studies.acceptance_record import main, record_from_stores

    a, b = tmp_path / "a", tmp_path / "b"
    base = {**SMALL, "planner": "dsatur", "n_draws": 1}
    first = run_grid("flown_acceptance", [base], [0, 1], store=a).table
    more = run_grid("flown_acceptance", [{**base, "n_draws": 2}], [1], store=b).table
    got = record_from_stores([a, b], min_swarms=1)
    assert record_from_stores([a, b])["passing_margin_m"].isna().all()  # 2 of 20 swarms
    assert got["seed"].tolist() == [0, 1] and got["n_draws"].tolist() == [1, 2]
    want = acceptance_rows(pd.concat([first.iloc[:1], more], ignore_index=True))
    pd.testing.assert_frame_equal(got[list(ACCEPTANCE_COLUMNS)],
                                  want[list(ACCEPTANCE_COLUMNS)], check_dtype=False)
    out = tmp_path / "record.csv"
    assert main([str(out), str(a), str(b)]) == 0 and len(pd.read_csv(out)) == 2
    assert main([str(tmp_path / "x.csv"), str(tmp_path / "none")]) == 2
    assert not (tmp_path / "x.csv").exists()


def test_the_search_confirms_its_first_passing_step_on_every_confirmation_swarm(monkeypatch):
    import uavstudy.studies.acceptance_search as search

    monkeypatch.setattr(search, "SEARCH_SWARMS", range(2))
    monkeypatch.setattr(search, "CONFIRM_SWARMS", range(3))
    monkeypatch.setattr(search, "SEARCH_DRAWS", 2)
    said = []
    rows = search.search_passing_margin("layers", "calm", "paper", workers=1, n_uavs=8,
                                        confirm_draws=2, log=said.append)
    table = pd.DataFrame(rows)
    m = float(table["margin"].max())  # the confirmed margin is the last one flown
    confirmed = table[(table["margin"] == m) & (table["n_draws"] == 2)]
    assert set(confirmed["seed"]) == {0, 1, 2}  # every swarm of the confirmation
    assert (table.loc[table["margin"] == m, "n_failed"] == 0).all()
    assert said[-1].endswith(f"margin {m:.2f} m confirmed")
    tidy = acceptance_rows(table.drop_duplicates(["margin", "seed"], keep="last"), 3)
    assert set(tidy["passing_margin_m"]) == {m}
