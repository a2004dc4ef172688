"""A climb-first profile an autopilot can track: its clock, its joins and the checks on it.

References: the profile's own quintics rebuilt here from a 6 x 6 Hermite system and
checked densely, the array implementation of the forbidden shifts (against the compiled
one), and the independent checker (numpy and json only) on the non-uniform clock.
"""
import json

import numpy as np
import pytest

import takeoff_checker
from cli_runner import run_cli
from uavstudy.data import generate_swarm, minimum_jerk_basis
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.takeoff import climb_first_paths, forbidden_shifts, verify_takeoff
from uavstudy.takeoff.climb import TRACKING_LIMITS, trackable_limits


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(40, seed=3, start_range=(10, 18), destination_range=(200, 215))


def test_the_joins_are_sampled_at_10_hz_and_their_polyline_barely_turns(swarm):
    c = climb_first_paths(swarm)
    steps = np.diff(c.times)
    assert set(np.round(steps, 9).tolist()) == {0.1, 1.0}
    vel = np.diff(c.positions, axis=1) / steps[None, :, None]
    for i in range(swarm.n_uavs):
        for lo, hi in ((0.0, c.join_s[i]), (c.flight_s[i] - c.landing_s[i], c.flight_s[i])):
            inside = (c.times[:-1] >= lo - 1e-9) & (c.times[1:] <= hi + 1e-9)
            assert np.all(steps[inside] <= 0.1 + 1e-9)  # every join on the fine clock
            k = np.flatnonzero(inside)
            jump = np.linalg.norm(vel[i, k[1:]] - vel[i, k[:-1]], axis=-1)
            # the polyline's velocity changes by at most the acceleration limit x 0.1 s
            assert jump.max() <= 0.1 * trackable_limits()["climb_acceleration"] * 1.01
    # the 1 s polyline of the old profile turned by metres per second at its samples
    assert 0.0 < c.join_s.min() and (c.join_s - c.climb_s).min() >= 5.0


def _hermite(p0, p1, v1, a1, T):
    """The quintic from rest at p0 to (p1, v1, a1) at T, by solving its 6 x 6 system."""
    M = np.array([[T ** k if d == 0 else (np.prod(range(k - d + 1, k + 1)) * T ** (k - d)
                                          if k >= d else 0.0) for k in range(6)]
                  for d in range(3)])
    A = np.vstack([np.eye(6)[:3] * [1, 1, 2, 0, 0, 0], M])
    rhs = np.vstack([p0, np.zeros(3), np.zeros(3), p1, v1, a1])
    return np.linalg.solve(A, rhs)  # coefficients of t^k, (6, 3)


def _keeps(coef, T, lim, floor):
    t = np.linspace(0.0, T, 2001)
    out = []
    for d in range(4):
        out.append(sum(coef[k] * (np.prod(range(k - d + 1, k + 1)) if d else 1)
                       * t[:, None] ** (k - d) for k in range(d, 6)))
    p, v, a, j = out
    return (np.hypot(v[:, 0], v[:, 1]).max() <= lim["horizontal_speed"]
            and np.abs(v[:, 2]).max() <= lim["vertical_speed"]
            and np.hypot(a[:, 0], a[:, 1]).max() <= lim["horizontal_acceleration"]
            and a[:, 2].max() <= lim["climb_acceleration"]
            and -a[:, 2].min() <= lim["descent_acceleration"]
            and np.hypot(j[:, 0], j[:, 1]).max() <= lim["horizontal_jerk"]
            and np.abs(j[:, 2]).max() <= lim["vertical_jerk"] and p[:, 2].min() >= floor - 1e-9)


def test_each_uav_joins_at_the_latest_join_time_not_after_the_default_that_a_join_keeps():
    """With a low speed limit the paths are too fast at the default join time; each UAV then
    joins earlier, at the first time (going back) at which some whole-second join keeps the
    limits, rebuilt here from the Hermite system."""
    swarm = generate_swarm(6, seed=1, destination_range=(600, 700))
    lim = trackable_limits(speed_share=0.35)
    c = climb_first_paths(swarm, 0.0, 30.0, limits=lim)
    assert (c.join_time < 30.0).any() and (c.join_time <= 30.0).all()
    strict = {k: 0.99 * v for k, v in lim.items()}
    for i in range(6):
        def feasible(tj):
            state = [np.einsum("w,wc->c", minimum_jerk_basis(swarm.time_points, [tj], d)[0],
                               swarm.waypoints[i]) for d in range(3)]
            for k in range(1, int(tj) + 1):
                if _keeps(_hermite(swarm.positions[i, 0], *state, float(k)), float(k), strict,
                          swarm.positions[i, 0, 2]):
                    return k
            return None
        got = int(c.join_time[i])
        assert feasible(float(got)) == int(round(c.join_s[i]))
        for later in range(got + 1, 31):
            assert feasible(float(later)) is None, (i, later)


def test_the_forbidden_shifts_on_the_fine_clock_are_the_same_bits_both_ways(swarm):
    c = climb_first_paths(swarm)
    a = forbidden_shifts(c.positions, c.times, c.flight_s, 1.0, method="compiled")
    b = forbidden_shifts(c.positions, c.times, c.flight_s, 1.0, method="array")
    np.testing.assert_array_equal(a.lo, b.lo)
    np.testing.assert_array_equal(a.hi, b.hi)
    assert a.n_intervals > 0


def test_the_plan_on_the_fine_clock_passes_the_independent_checker(swarm, tmp_path, capsys):
    data = tmp_path / "small.npz"
    swarm.save(data)
    code, out, _ = run_cli(capsys, "takeoff", "--data", data, "--planner", "climb-offsets",
                           "--budget", "5", "--out-dir", tmp_path / "plan", "--json")
    summary = json.loads(out)
    assert code == 0 and summary["safe_as_planned"]
    assert summary["climb"]["trackable_limits"]["horizontal_jerk"] == TRACKING_LIMITS["jerk"]
    assert summary["time_grid"].startswith("non-uniform: steps of 0.1 and 1 s")
    check = takeoff_checker.check(tmp_path / "plan")
    assert check["pairs_below"] == []
    assert check["closest_m"] == pytest.approx(summary["closest_planned_m"], abs=1e-9)
    # a schedule that launches everyone at once is caught by both, pair for pair
    launch = np.zeros(swarm.n_uavs)
    mine = verify_takeoff(_at(summary, tmp_path / "plan", launch))
    theirs = takeoff_checker.check(tmp_path / "plan", launch_s=launch)
    assert [tuple(p) for p in mine.pairs_below.tolist()] == theirs["pairs_below"] != []
    assert summary["formation_s"] > summary["takeoff_makespan_s"]  # the joins come after


def _at(summary, folder, launch):
    from uavstudy.takeoff import read_schedule

    return read_schedule(folder).with_launches(launch)


@pytest.mark.slow
def test_the_constant_density_swarm_of_2000_uavs_gets_a_profile():
    """The former profile refused it; its cruise breaks 5 m/s (the data's), not its joins."""
    swarm = generate_swarm(2000, seed=0, ranges="constant_density")
    c = climb_first_paths(swarm)
    fly = c.flyable()
    assert fly["n_unflyable"] > 0 and fly["worst"]["horizontal_speed"] > 5.0
    seg = np.linalg.norm(np.diff(swarm.positions, axis=1)[..., :2], axis=-1)
    assert seg.max() > 5.0  # the minimum-jerk cruise itself is that fast
    sw = Swarm(swarm, SafetyParams())
    assert sw.n_uavs == 2000 and (c.join_s - c.climb_s).max() <= 12.0
