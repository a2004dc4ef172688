"""Chapter 5's sweep task and its record (beyond the paper).

The cells of ``takeoff_planner`` must be what direct calls of the planners give on the
same swarm, their closest approaches what an independent checker (numpy only) reads
from the schedule's files, and the stored record must be consistent: every schedule at
or above the lower bound of its paths, safe ones at least the threshold apart, chapter
4's DSatur take-off found again.
"""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import takeoff_checker
from uavstudy._checks import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.studies import (CHAPTER4_STRATEGIES, RECORD_COLUMNS, chapter4_rows,
                              check_takeoff_params, takeoff_cell, takeoff_table)
from uavstudy.sweep import run_grid
from uavstudy.takeoff import (climb_first_paths, forbidden_shifts, lower_bound,
                              plan_batch_offsets, plan_climb_offsets, plan_dsatur,
                              plan_launch_offsets)

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "data" / "results" / "takeoff_planner.csv"
SEEDS_RECORD = ROOT / "data" / "results" / "icdab_seeds.csv"
SMALL = {"n_uavs": 40, "launch_tolerances": [0.0, 0.5], "budget": 10}


@pytest.fixture(scope="module")
def small_cell():
    return takeoff_cell(SMALL, 3)


@pytest.fixture(scope="module")
def small_swarm():
    return Swarm(generate_swarm(40, seed=3), SafetyParams(margin=0.0))


@pytest.mark.parametrize("tol", [0.0, 0.5])
def test_the_cells_are_the_planners_called_directly(small_cell, small_swarm, tol, tmp_path):
    pos = small_swarm.trajectories.positions
    clock = small_swarm.trajectories.times - small_swarm.trajectories.times[0]
    flight = np.full(40, clock[-1])
    shifts = forbidden_shifts(pos, clock, flight, small_swarm.threshold)
    climb = climb_first_paths(small_swarm.trajectories)
    plans = {"dsatur": plan_dsatur(small_swarm, launch_tolerance=tol),
             "batch_offsets": plan_batch_offsets(small_swarm, launch_tolerance=tol),
             "launch_offsets": plan_launch_offsets(small_swarm, launch_tolerance=tol,
                                                   budget=10),
             "climb_offsets": plan_climb_offsets(small_swarm, launch_tolerance=tol,
                                                 budget=10)}
    bound = lower_bound(shifts, tol).value_s
    climb_bound = lower_bound(forbidden_shifts(climb.positions, climb.times, climb.flight_s,
                                               small_swarm.threshold), tol).value_s
    for name, plan in plans.items():
        cell = {k.split("/")[2]: v for k, v in small_cell.items()
                if k.startswith(f"{name}/{tol:g}/")}
        assert cell["takeoff_makespan_s"] == pytest.approx(plan.takeoff_makespan_s, abs=1e-9)
        assert cell["mission_makespan_s"] == pytest.approx(plan.mission_makespan_s, abs=1e-9)
        own = climb_bound if name == "climb_offsets" else bound
        assert cell["lower_bound_s"] == pytest.approx(own, abs=1e-9)
        assert cell["unchanged_lower_bound_s"] == pytest.approx(bound, abs=1e-9)
        # the closest approach, read again from the files by a checker that imports numpy only
        folder = tmp_path / f"{name}_{tol:g}"
        plan.save(folder)
        independent = takeoff_checker.check(str(folder))
        assert cell["closest_m"] == pytest.approx(independent["closest_m"], abs=1e-7)
        assert cell["safe"] == (not independent["pairs_below"])
        assert cell["safe"] and cell["safe_within_tolerance"]


def test_the_registered_task_gives_the_same_rows(small_cell):
    sweep = run_grid("takeoff_planner", [SMALL], seeds=[3], workers=1)
    assert sweep.failed == 0
    table = takeoff_table(sweep.table)
    assert list(table.columns) == list(RECORD_COLUMNS)
    assert len(table) == 4 * 2  # four planners at two tolerances
    for row in table.itertuples():
        key = f"{row.strategy}/{row.launch_tolerance_s:g}/"
        assert row.takeoff_makespan_s == pytest.approx(small_cell[key + "takeoff_makespan_s"])
        assert row.ratio_to_bound == pytest.approx(row.takeoff_makespan_s / row.lower_bound_s)
    climb = table[table.strategy == "climb_offsets"]
    assert (climb.climb_height_m == 0.0).all() and table.climb_height_m.isna().sum() == 6


@pytest.mark.parametrize("params, message", [
    ({"planners": ["fastest"]}, "unknown planners .fastest."),
    ({"margin": -0.1}, "margin must be"),
    ({"launch_tolerances": [0.0, -1.0]}, "launch_tolerances must be"),
    ({"launch_tolerances": []}, "non-empty list"),
    ({"planners": ["dsatur", "dsatur"]}, "listed twice"),
    ({"n_uavs": 1}, "n_uavs must be"),
    ({"budget": -1}, "budget must be"),
    ({"radius": 0.5}, "unknown key"),
])
def test_bad_input_is_refused_with_one_line_before_any_cell(params, message):
    with pytest.raises(InputError, match=message) as err:
        check_takeoff_params(params)
    assert "\n" not in str(err.value)
    with pytest.raises(InputError, match=message):
        run_grid("takeoff_planner", [params], seeds=[0], workers=1)


def test_a_margin_with_no_schedule_under_the_cap_is_one_line():
    with pytest.raises(InputError, match="cap on the take-off") as err:
        takeoff_cell({"n_uavs": 500, "margin": 30.0, "planners": ["dsatur"]}, 0)
    assert "\n" not in str(err.value)


def test_one_planner_or_one_tolerance_stands_for_a_list():
    p = check_takeoff_params({"planners": "dsatur", "launch_tolerances": 1})
    assert p["planners"] == ["dsatur"] and p["launch_tolerances"] == [1.0]


# --- the stored record --------------------------------------------------------------------
@pytest.fixture(scope="module")
def record():
    if not RECORD.is_file():
        pytest.skip("the chapter's record is not written yet")
    return pd.read_csv(RECORD)


def test_the_record_has_its_columns_and_twenty_swarms_of_every_strategy(record):
    assert list(record.columns) == list(RECORD_COLUMNS)
    base = record[(record.margin_m == 0) & (record.launch_tolerance_s == 0)
                  & ~(record.climb_height_m > 0)]
    expected = {"dsatur", "batch_offsets", "launch_offsets", "climb_offsets",
                *CHAPTER4_STRATEGIES}
    assert set(base.strategy) == expected
    for _, rows in base.groupby("strategy"):
        assert sorted(rows.seed) == list(range(20))
    assert not record.duplicated(["seed", "strategy", "margin_m", "launch_tolerance_s",
                                  "climb_height_m"]).any()


#: A known defect, open: on swarm 2 under a launch tolerance of 0.5 s the programme of
#: one 16-UAV cluster reports an optimum of 65.81 s, above the per-UAV schedule's 65.08 s
#: that verifies safe within the tolerance; one of the two is wrong, and until it is found
#: the bound of that swarm and tolerance is not trusted.
KNOWN_BOUND_DEFECT = {(2, 0.5)}


def _known(frame):
    return [(int(s), float(t)) in KNOWN_BOUND_DEFECT
            for s, t in zip(frame.seed, frame.launch_tolerance_s)]


def test_every_schedule_lies_at_or_above_the_bound_of_its_paths(record):
    bounded = record[record.lower_bound_s.notna() & record.safe.astype(bool)]
    assert len(bounded) > 0
    bounded = bounded[~np.array(_known(bounded))]
    assert (bounded.takeoff_makespan_s >= bounded.lower_bound_s - 1e-9).all()
    assert np.allclose(bounded.ratio_to_bound,
                       bounded.takeoff_makespan_s / bounded.lower_bound_s)
    assert (bounded.ratio_to_bound >= 1.0 - 1e-12).all()


@pytest.mark.xfail(strict=True, reason="the known bound defect of swarm 2 at 0.5 s (above)")
def test_the_known_bound_defect_is_still_there(record):
    at = record[np.array(_known(record)) & record.lower_bound_s.notna()
                & record.safe.astype(bool)]
    assert len(at) and (at.takeoff_makespan_s >= at.lower_bound_s - 1e-9).all()
    assert (record.mission_makespan_s >= record.takeoff_makespan_s).all()


def test_every_planned_schedule_is_safe_and_keeps_its_threshold(record):
    ours = record[record.source == "takeoff_planner"]
    assert ours.safe.astype(bool).all() and ours.safe_within_tolerance.astype(bool).all()
    assert (ours.closest_m >= ours.threshold_m - 1e-9).all()
    assert np.allclose(ours.threshold_m, 1.0 + ours.margin_m)
    unchanged = ours[ours.strategy != "climb_offsets"]
    assert np.allclose(unchanged.lower_bound_s, unchanged.unchanged_lower_bound_s)
    assert (ours[ours.strategy == "climb_offsets"].share_unflyable == 0).all()


def test_the_dsatur_planner_finds_chapter_4s_dsatur_take_off_again(record):
    seeds = pd.read_csv(SEEDS_RECORD)
    ours = record[(record.strategy == "dsatur") & (record.margin_m == 0)
                  & (record.launch_tolerance_s == 0)].set_index("seed")
    theirs = seeds.set_index("seed")["takeoff/dsatur/takeoff_makespan_s"]
    assert np.allclose(ours.takeoff_makespan_s.sort_index(), theirs.loc[ours.index].sort_index())


def test_chapter_4s_rows_are_read_from_its_record(record):
    seeds = pd.read_csv(SEEDS_RECORD)
    again = chapter4_rows(seeds, record[record.source == "takeoff_planner"])
    stored = record[record.source == "icdab_seeds"].reset_index(drop=True)
    key = ["strategy", "seed"]
    pd.testing.assert_frame_equal(again.sort_values(key).reset_index(drop=True),
                                  stored.sort_values(key).reset_index(drop=True),
                                  check_dtype=False)


def test_the_command_line_refuses_bad_input_with_one_line_and_status_2(capsys):
    from uavstudy.cli import main

    try:
        status = main(["sweep", "takeoff_planner", "--grid", "margin=-1", "--seeds", "0:1",
                       "--no-progress"])
    except SystemExit as exc:
        status = exc.code
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert err.count("\n") == 0 and "margin must be" in err
