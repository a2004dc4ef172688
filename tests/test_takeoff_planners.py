"""The take-off planners: their schedules are safe, as planned and under launch errors."""
import numpy as np
import pytest

import takeoff_checker
from uavstudy._checks import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import SafetyParams, Swarm, takeoff_strategies
from uavstudy.takeoff import (PLANNERS, earliest_launch, eject_latest, forbidden_shifts,
                              greedy_launches, plan_batch_offsets, plan_climb_offsets,
                              plan_dsatur, plan_launch_offsets, plan_takeoff, squeaky_wheel,
                              verify_takeoff)


@pytest.fixture(scope="module")
def crowded():
    """Forty UAVs on pads within 8 m, landing within 15 m: many conflicts."""
    return generate_swarm(40, seed=3, start_range=(10, 18), destination_range=(200, 215))


def _plan(name, swarm, **kw):
    if name == "climb-offsets":
        kw.setdefault("climb_height", 1.5)
    return plan_takeoff(swarm, name, **kw)


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize("margin, tol", [(0.0, 0.0), (0.25, 0.5)])
def test_every_planner_is_safe_from_its_files_alone(crowded, name, margin, tol, tmp_path):
    swarm = Swarm(crowded, SafetyParams(margin=margin))
    sched = _plan(name, swarm, launch_tolerance=tol)
    assert sched.planner == name and sched.launch_s.min() == 0.0
    check = verify_takeoff(sched)
    assert check.safe and check.safe_within_tolerance
    assert check.closest_m >= 1.0 + margin
    sched.save(tmp_path / "s")
    out = takeoff_checker.check(tmp_path / "s")
    assert out["pairs_below"] == [] and out["threshold_m"] == 1.0 + margin
    assert out["closest_m"] >= 1.0 + margin


@pytest.mark.parametrize("name", list(PLANNERS))
def test_random_launch_errors_within_the_tolerance_stay_safe(crowded, name, tmp_path):
    tol = 0.5
    sched = _plan(name, crowded, launch_tolerance=tol)
    sched.save(tmp_path / "s")
    rng = np.random.default_rng(0)
    for draw in range(8):
        err = rng.uniform(-tol, tol, sched.n_uavs)
        if draw == 0:
            err = np.where(rng.random(sched.n_uavs) < 0.5, -tol, tol)  # the extremes
        out = takeoff_checker.check(tmp_path / "s", launch_s=sched.launch_s + err)
        assert out["pairs_below"] == [], (draw, out["closest_m"])


def test_without_tolerance_some_launch_error_breaks_the_per_uav_schedule(crowded, tmp_path):
    """The planned schedules touch 2R: the tolerance is what keeps launch errors safe."""
    sched = plan_launch_offsets(crowded)
    sched.save(tmp_path / "s")
    rng = np.random.default_rng(1)
    broken = [takeoff_checker.check(tmp_path / "s", launch_s=sched.launch_s
                                    + rng.uniform(-0.5, 0.5, 40))["pairs_below"]
              for _ in range(3)]
    assert all(broken)


def test_dsatur_is_chapter_4s_dsatur(crowded):
    table = takeoff_strategies(crowded)
    sched = plan_dsatur(crowded)
    assert sched.takeoff_makespan_s == table.loc["dsatur", "takeoff_makespan_s"]
    assert sched.settings["n_batches"] == table.loc["dsatur", "n_batches"]
    assert sched.settings["delay_s"] == table.loc["dsatur", "delay_s"]


def test_per_uav_launch_times_are_no_longer_than_per_batch_ones(crowded):
    dsatur = plan_dsatur(crowded).takeoff_makespan_s
    batch = plan_batch_offsets(crowded).takeoff_makespan_s
    launch = plan_launch_offsets(crowded).takeoff_makespan_s
    climb = plan_climb_offsets(crowded).takeoff_makespan_s
    assert launch <= batch <= dsatur and climb < launch


def test_the_same_seed_gives_the_same_schedule(crowded):
    a = plan_launch_offsets(crowded, seed=4, budget=10)
    b = plan_launch_offsets(crowded, seed=4, budget=10)
    assert a.launch_s.tobytes() == b.launch_s.tobytes() and a.settings == b.settings


def test_a_uav_that_cannot_launch_by_the_cap_is_named(crowded):
    with pytest.raises(InputError, match=r"UAV \d+ cannot launch by the 5 s cap") as err:
        plan_launch_offsets(crowded, cap=5.0)
    assert "\n" not in str(err.value)
    with pytest.raises(InputError, match="no uniform delay"):
        plan_dsatur(crowded, cap=5.0)


def test_earliest_launch_matches_a_scan_of_the_clock():
    rng = np.random.default_rng(2)
    for _ in range(300):
        k = int(rng.integers(0, 12))
        starts = rng.uniform(-5, 20, k)
        ends = starts + rng.uniform(0.01, 6, k)
        t0 = float(rng.uniform(-2, 5))
        got = earliest_launch(starts, ends, t0)
        assert got >= t0
        assert not np.any((starts < got) & (ends > got))
        # nothing earlier is free: the candidates are t0 and the ends
        cands = np.r_[t0, ends[ends >= t0]]
        free = [c for c in cands if not np.any((starts < c) & (ends > c))]
        assert got == min(free)


def test_the_compiled_placement_is_the_sorted_sweep_to_the_bit():
    from uavstudy.takeoff._placement import place

    rng = np.random.default_rng(5)
    for trial in range(400):
        k = int(rng.integers(1, 30))
        launch = np.round(rng.uniform(0, 10, k + 1), 1)  # ties and touching intervals
        lo = np.round(rng.uniform(-6, 4, k), 1)
        hi = lo + np.round(rng.uniform(0.1, 4, k), 1)
        placed = rng.random(k + 1) < 0.7
        indptr = np.array([0, k, k], dtype=np.int64)  # UAV 0 against UAVs 1..k
        other = np.arange(1, k + 1, dtype=np.int64)
        got = place(indptr, other, lo, hi, 0, launch, placed, 0.0)
        mask = placed[other]
        ends = launch[other] + hi
        want = earliest_launch(launch[other][mask] + lo[mask], ends[mask], 0.0)
        assert got == want, trial


def test_squeaky_wheel_and_ejection_never_make_it_worse(crowded):
    shifts = forbidden_shifts(crowded.positions, crowded.times, np.full(40, 200.0), 1.0)
    order = np.arange(40)
    first = greedy_launches(shifts, order).max()
    result = squeaky_wheel(shifts, order, budget=20, seed=1)
    assert result["launch_s"].max() <= result["squeaky_s"] <= first + 1e-9
    assert result["first_s"] <= first + 1e-9 and len(result["history"]) == 21
    moved = eject_latest(shifts, greedy_launches(shifts, order), seed=0)
    assert moved.max() <= first + 1e-9
    assert shifts.violations(moved, slack=1e-9).size == 0
