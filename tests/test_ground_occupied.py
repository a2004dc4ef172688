"""The ground rules: a grounded UAV's column, its forbidden shifts, and the checks that see it.

References: brute force on a dense clock (1 ms) for the windows and the forbidden shifts,
and the independent checker (tests/takeoff_checker.py, numpy and json only) for the
schedules.
"""
import json

import numpy as np
import pytest

import takeoff_checker
from cli_runner import run_cli
from uavstudy._checks import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.takeoff import (TakeoffSchedule, cluster_optimum, forbidden_shifts,
                              plan_batch_offsets,
                              plan_dsatur, plan_launch_offsets, verify_takeoff)
from uavstudy.takeoff.ground import (column_distance, column_windows, ground_intervals,
                                     ground_rule)

THR = 1.0


def _dense_distance(points, foot, height):
    """Distance of points to the vertical segment from foot up height, by clamping."""
    z = np.clip(points[:, 2], foot[2], foot[2] + height)
    nearest = np.column_stack([np.broadcast_to(foot[:2], (len(points), 2)), z])
    return np.linalg.norm(points - nearest, axis=1)


@pytest.mark.parametrize("height", [0.0, 1.0, 2.0])
def test_the_window_of_a_segment_near_a_column_is_what_dense_sampling_sees(height):
    rng = np.random.default_rng(4)
    A = rng.uniform(-2, 2, (300, 3)) + [0, 0, 1.0]
    V = rng.normal(size=(300, 3))
    P = np.zeros((300, 3))
    da = np.full(300, 2.0)
    lo, hi, ok = column_windows(np.zeros(300), da, A, V, P, height, THR)
    u = np.linspace(0.0, 2.0, 4001)
    for k in range(300):
        inside = _dense_distance(A[k] + u[:, None] * V[k], P[k], height) < THR
        assert ok[k] == inside.any() or (ok[k] and hi[k] - lo[k] < 1e-3)
        if inside.any():
            assert lo[k] <= u[inside].min() + 1e-12 and hi[k] >= u[inside].max() - 1e-12
            assert u[inside].min() - lo[k] < 1e-3 and hi[k] - u[inside].max() < 1e-3
    # and the distance of a whole segment to a column is the dense minimum
    B = A + V
    dense = np.array([_dense_distance(A[k] + np.linspace(0, 1, 20001)[:, None] * V[k], P[k],
                                      height).min() for k in range(300)])
    np.testing.assert_allclose(column_distance(A, B, P, height), dense, atol=1e-3)
    assert (column_distance(A, B, P, height) <= dense + 1e-12).all()


def _two_uavs():
    """UAV 0 climbs slowly east over UAV 1's pad; UAV 1 climbs north; both land far apart."""
    t = np.arange(0.0, 21.0)
    p = np.zeros((2, t.size, 3))
    p[0, :, 0] = 0.4 * t
    p[0, :, 2] = 0.1 * t
    p[1, :, 0] = 3.0
    p[1, :, 1] = 0.5 * t
    p[1, :, 2] = 0.2 * t
    p[:, -1, 2] = 0.0  # both land: 8 m and 10 m away from the pads
    p[0, -2:, :2] = p[0, -1, :2]
    p[1, -2:, :2] = p[1, -1, :2]
    return p, t


def _position(p, t, tau):
    return np.column_stack([np.interp(tau, t, p[:, c]) for c in range(3)])


def _conflict_brute(p, t, flight, shift, rule):
    """Whether the pair conflicts at shift s = L_1 - L_0, on a 1 ms clock (both ways)."""
    clock = np.arange(min(0.0, shift) - 1.0, max(flight[0], shift + flight[1]) + 1.0, 1e-3)
    pos = []
    for u, launch in ((0, 0.0), (1, shift)):
        tau = clock - launch
        air = (tau >= 0) & (tau <= flight[u])
        pos.append((_position(p[u], t, np.clip(tau, 0, flight[u])), air, tau))
    (a, air_a, tau_a), (b, air_b, tau_b) = pos
    both = air_a & air_b
    if np.any(np.linalg.norm(a - b, axis=1)[both] < THR):
        return True
    if not rule.grounded_count:
        return False
    for (x, air_x, _), (_, air_y, tau_y), y in ((pos[0], pos[1], 1), (pos[1], pos[0], 0)):
        for foot, when in ((p[y, 0], tau_y < 0), (p[y, -1], tau_y > flight[y])):
            d = _dense_distance(x, foot, rule.height_m)
            if np.any((d < THR) & air_x & when):
                return True
    return False


@pytest.mark.parametrize("rule", ["absent", "present", "occupied"])
def test_the_forbidden_shifts_under_each_rule_are_those_of_a_dense_brute_force(rule):
    p, t = _two_uavs()
    flight = np.array([20.0, 20.0])
    sh = forbidden_shifts(p, t, flight, THR, ground=rule)
    g = ground_rule(rule)
    if rule != "absent":
        assert np.isinf(sh.hi).any()  # UAV 1 must launch before UAV 0 reaches its pad
    for s in np.arange(-25.0, 25.0, 0.37):
        inside = ((s > sh.lo) & (s < sh.hi)).any()
        near = (np.abs(s - sh.lo) < 2e-3).any() or (np.abs(s - sh.hi) < 2e-3).any()
        if not near:
            assert inside == _conflict_brute(p, t, flight, s, g), s


def test_present_is_occupied_with_a_column_of_height_zero():
    p, t = _two_uavs()
    flight = np.array([20.0, 20.0])
    a = forbidden_shifts(p, t, flight, THR, ground="present")
    b = forbidden_shifts(p, t, flight, THR, ground="occupied", occupied_height=0.0)
    np.testing.assert_array_equal(a.lo, b.lo)
    np.testing.assert_array_equal(a.hi, b.hi)
    # a taller column is met earlier: UAV 1 must launch sooner after UAV 0
    low = ground_intervals(p, t, flight, THR, ground_rule("present"))
    tall = ground_intervals(p, t, flight, THR, ground_rule("occupied"))
    assert np.isinf(low[3]).all() and np.isinf(tall[3]).all()
    assert tall[2].min() < low[2].min() - 0.1


@pytest.fixture(scope="module")
def laid_out():
    """Pads on a 1.5 m grid and destinations on a 4.5 m grid: no two closer than 2R."""
    return generate_swarm(30, seed=2, pads="grid:1.5", destinations="grid:4.5")


def test_verify_and_the_independent_checker_agree_under_occupied(laid_out, tmp_path):
    swarm = Swarm(laid_out, SafetyParams())
    rng = np.random.default_rng(0)
    clock = laid_out.times - laid_out.times[0]
    for k in range(4):
        launch = np.round(rng.uniform(0, 40, 30), 3)
        sched = TakeoffSchedule(launch, laid_out.positions, clock, np.full(30, clock[-1]),
                                "example", {"ground": "occupied", "occupied_height_m": 1.0})
        folder = tmp_path / f"s{k}"
        sched.save(folder)
        mine = verify_takeoff(sched)
        theirs = takeoff_checker.check(folder)
        assert [tuple(x) for x in mine.pairs_below.tolist()] == theirs["pairs_below"]
        assert mine.closest_ground_m == pytest.approx(theirs["closest_ground_m"], abs=1e-9)
        assert json.loads((folder / "launch.json").read_text())["ground"] == "occupied"
    assert swarm.n_uavs == 30


def test_the_planners_keep_the_occupied_rule_as_the_checker_sees_it(laid_out, tmp_path):
    swarm = Swarm(laid_out, SafetyParams(margin=0.25))
    for name, fn in (("dsatur", plan_dsatur), ("batch", plan_batch_offsets),
                     ("launch", plan_launch_offsets)):
        kw = {"budget": 5} if name == "launch" else {}
        sched = fn(swarm, ground="occupied", **kw)
        assert sched.settings["ground"] == "occupied"
        sched.save(tmp_path / name)
        assert verify_takeoff(sched).safe
        out = takeoff_checker.check(tmp_path / name)
        assert out["pairs_below"] == [] and out["closest_ground_m"] >= 1.25 - 1e-9


def test_pads_closer_than_the_threshold_are_refused_with_one_line(tmp_path, capsys):
    paper = generate_swarm(40, seed=3, start_range=(10, 18), destination_range=(200, 215))
    with pytest.raises(InputError, match="pads closer than the threshold") as err:
        plan_launch_offsets(Swarm(paper, SafetyParams()), ground="occupied")
    assert "\n" not in str(err.value)
    data = tmp_path / "paper.npz"
    paper.save(data)
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "launch-offsets",
                           "--ground", "occupied", "--out-dir", tmp_path / "plan")
    assert code == 2 and "occupied" in err and err.count("\n") == 1
    assert not (tmp_path / "plan").exists()


def test_the_command_line_plans_under_occupied_and_says_so(laid_out, tmp_path, capsys):
    data = tmp_path / "grid.npz"
    laid_out.save(data)
    code, out, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "launch-offsets",
                             "--ground", "occupied", "--occupied-height", "0.5", "--budget", "3",
                             "--out-dir", tmp_path / "plan", "--json")
    summary = json.loads(out)
    assert code == 0 and summary["ground"] == "occupied" and summary["safe_as_planned"]
    assert summary["occupied_height_m"] == 0.5 and "obstacle" in summary["checked"]
    launch = json.loads((tmp_path / "plan" / "launch.json").read_text())
    assert launch["ground"] == "occupied" and launch["occupied_height_m"] == 0.5
    assert takeoff_checker.check(tmp_path / "plan")["pairs_below"] == []
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "dsatur",
                           "--occupied-height", "0.5", "--out-dir", tmp_path / "other")
    assert code == 2 and "--ground occupied" in err and err.count("\n") == 1


def test_two_uavs_that_fly_low_over_each_others_pads_have_no_schedule_under_occupied():
    """Face to face, low: each must launch before the other reaches its pad, and their
    paths cross at every shift that allows; under 'absent' they just take turns."""
    t = np.arange(0.0, 21.0)
    p = np.zeros((2, t.size, 3))
    p[0, :, 0] = 0.4 * t
    p[1, :, 0] = 2.0 - 0.4 * t
    p[:, :, 1] = [[0.0], [0.3]]
    p[:, :, 2] = 0.05 * t
    p[:, -1, 2] = 0.0
    flight = np.array([20.0, 20.0])
    occupied = forbidden_shifts(p, t, flight, THR, ground="occupied")
    assert occupied.on_grid().blocked_pairs().tolist() == [[0, 1]]
    for s in np.linspace(-30, 30, 61):  # the brute force agrees: every shift conflicts
        assert _conflict_brute(p, t, flight, s, ground_rule("occupied"))
    assert forbidden_shifts(p, t, flight, THR).blocked_pairs().size == 0
    best = cluster_optimum(occupied, [0, 1])  # no schedule at all: every one is longer
    assert best["infeasible_within_horizon"] and best["bound_s"] == best["horizon_s"] == 3600.0
    sched = TakeoffSchedule(np.zeros(2), p, t, flight, "example")
    with pytest.raises(InputError, match="no safe launch shift at all") as err:
        plan_launch_offsets(sched.trajectories(), ground="occupied", budget=2)
    assert "\n" not in str(err.value)
    assert plan_launch_offsets(sched.trajectories(), budget=2).takeoff_makespan_s > 0
