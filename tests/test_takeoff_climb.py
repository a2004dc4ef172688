"""The climb-first profile: within its limits, and the study's path in between.

Changed on purpose with the trackable profile: the joins keep the trackable limits (a
quarter of the flight model's accelerations, a jerk limit) instead of the flight model's
own, and the paths live on their own clock (0.1 s in the joins), so the kept samples are
found by time, not by index.
"""
import numpy as np
import pytest

from uavstudy._checks import InputError
from uavstudy.data import generate_swarm, minimum_jerk_basis
from uavstudy.icdab.flyability import flyability
from uavstudy.takeoff import climb_first_paths
from uavstudy.takeoff.climb import trackable_limits


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(60, seed=8)


@pytest.mark.parametrize("height", [0.0, 1.5, 3.0])
def test_the_profile_keeps_the_trackable_limits_by_finite_differences(swarm, height):
    """Dense samples of the continuous profile, differenced: speed, acceleration and jerk."""
    paths = climb_first_paths(swarm, height, 30.0)
    lim = trackable_limits()
    step = 1e-3
    for i in range(0, 60, 7):
        for lo, hi in ((0.0, paths.join_s[i]),
                       (paths.flight_s[i] - paths.landing_s[i], paths.flight_s[i])):
            tau = np.arange(lo, hi + step / 2, step)
            p = paths.profile(i, tau)
            v = np.diff(p, axis=0) / step
            a = np.diff(v, axis=0) / step
            j = np.diff(a, axis=0) / step
            assert np.hypot(v[:, 0], v[:, 1]).max() <= lim["horizontal_speed"]
            assert np.abs(v[:, 2]).max() <= lim["vertical_speed"]
            assert np.hypot(a[:, 0], a[:, 1]).max() <= lim["horizontal_acceleration"]
            assert a[:, 2].max() <= lim["climb_acceleration"]
            assert -a[:, 2].min() <= lim["descent_acceleration"]
            assert np.hypot(j[:, 0], j[:, 1]).max() <= 1.001 * lim["horizontal_jerk"]
            assert np.abs(j[:, 2]).max() <= 1.001 * lim["vertical_jerk"]
            assert p[:, 2].min() >= -1e-9  # never below the ground
    assert flyability(paths.positions, times=paths.times)["n_unflyable"] == 0


@pytest.mark.parametrize("height", [0.0, 1.5, 3.0])
def test_the_climb_is_vertical_and_the_join_meets_the_path_smoothly(swarm, height):
    paths = climb_first_paths(swarm, height, 30.0)
    i = 5
    top = paths.profile(i, [paths.climb_s])[0]
    np.testing.assert_allclose(top, swarm.positions[i, 0] + [0, 0, height], atol=1e-12)
    if height > 0:
        rise = paths.profile(i, np.linspace(0, paths.climb_s, 50))
        np.testing.assert_allclose(rise[:, :2], np.broadcast_to(swarm.positions[i, 0, :2],
                                                                (50, 2)), atol=1e-12)
    # the join ends with the minimum-jerk path's position and velocity at its join time
    # (30 s, or later where the path is still below the climb's top there)
    tj = paths.join_time[i]
    assert tj == 30.0 or (height > 0 and swarm.positions[i, 30, 2] < height)
    k = paths.join_s[i]
    end = paths.profile(i, [k - 1e-4, k])
    vel = (end[1] - end[0]) / 1e-4
    B = minimum_jerk_basis(swarm.time_points, [tj], 1)[0]
    np.testing.assert_allclose(end[1], swarm.positions[i, int(tj)], atol=1e-9)
    np.testing.assert_allclose(vel, B @ swarm.waypoints[i], atol=1e-3)
    # and the join never sinks below the top of the climb
    rise = paths.profile(i, np.linspace(paths.climb_s, k, 400))
    assert rise[:, 2].min() >= swarm.positions[i, 0, 2] + height - 1e-9


def test_between_the_joins_the_path_is_the_studys_sample_for_sample(swarm):
    paths = climb_first_paths(swarm, 1.5, 30.0)
    np.testing.assert_array_equal(paths.kept[:, 0], paths.join_time)
    np.testing.assert_array_equal(paths.kept[:, 1], 200 - paths.landing_join_time)
    for i in range(60):
        j0, j1 = paths.kept[i]
        at = np.flatnonzero(np.isin(paths.times, paths.join_s[i] + np.arange(j1 - j0 + 1)))
        assert at.size == j1 - j0 + 1
        np.testing.assert_array_equal(paths.positions[i, at], swarm.positions[i, j0:j1 + 1])
        assert paths.flight_s[i] == paths.join_s[i] + (j1 - j0) + paths.landing_s[i]
        after = paths.times >= paths.flight_s[i]
        np.testing.assert_array_equal(paths.positions[i, after],
                                      np.broadcast_to(swarm.positions[i, -1],
                                                      paths.positions[i, after].shape))


def test_what_the_profile_changes_is_reported(swarm):
    flat, high = climb_first_paths(swarm, 0.0, 30.0), climb_first_paths(swarm, 3.0, 30.0)
    a, b = flat.changes(), high.changes()
    assert (a["arrival_change_s"] < 0).all() and (b["arrival_change_s"] < 0).all()
    assert (b["extra_length_m"] > a["extra_length_m"]).all()  # the climb and descent cost metres
    assert (b["flight_s"] >= a["flight_s"]).all()  # and time
    share = flat.kept_length_m / flat.original_length_m
    np.testing.assert_allclose(a["kept_length_share"], share)
    assert 0.9 < share.min() <= share.max() < 1.0


@pytest.mark.parametrize("kw, message", [
    (dict(height=-1.0), "height"),
    (dict(join_time=30.5), "multiple of 1 s"),
    (dict(join_time=150.0), "join_time"),
    (dict(sample_step=0.3), "sample_step"),
    (dict(sample_step=0.07), "whole number of times"),
    (dict(limits={"horizontal_speed": 5.0}), "missing"),
])
def test_bad_profiles_are_refused_with_one_line(swarm, kw, message):
    with pytest.raises(InputError, match=message) as err:
        climb_first_paths(swarm, **kw)
    assert "\n" not in str(err.value)
