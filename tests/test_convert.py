"""One input type: a TrajectorySet, a path or an array, with the assumptions stated."""
import warnings

import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import (AssumptionWarning, as_positions, as_trajectories, generate_swarm,
                           has_waypoints, load_trajectories)


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(7, seed=2)


def test_a_set_and_its_file_give_the_same_set(tmp_path, swarm):
    path = tmp_path / "s.npz"
    swarm.save(path)
    assert as_trajectories(swarm) is swarm
    assert as_trajectories(path).equals(load_trajectories(path))
    assert as_trajectories(str(path)).equals(swarm)
    assert has_waypoints(as_trajectories(path))
    np.testing.assert_array_equal(as_positions(path), swarm.positions)


def test_a_bare_array_assumes_one_second_and_says_so(swarm):
    with pytest.warns(AssumptionWarning, match="assumed 1 s apart"):
        a = as_trajectories(swarm.positions)
    assert a.times.tolist() == list(range(201))
    assert not has_waypoints(a)
    np.testing.assert_array_equal(a.waypoints[:, 0], swarm.positions[:, 0])
    np.testing.assert_array_equal(a.waypoints[:, -1], swarm.positions[:, -1])


def test_a_bare_array_with_its_clock_needs_no_assumption(swarm):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = as_trajectories(swarm.positions, times=np.arange(201) * 0.1)
        assert as_positions(swarm.positions).shape == (7, 201, 3)
    assert a.times[-1] == pytest.approx(20.0)


@pytest.mark.parametrize("data, times, match", [
    (np.zeros((2, 3)), None, r"shape \(n, n, 3\)"),
    (np.full((2, 3, 3), np.nan), None, "finite"),
    ("missing.npz", None, "does not exist"),
    (np.zeros((2, 3, 3)), [0.0, 1.0], r"times must be an array of shape \(3\)"),
    (np.zeros((2, 3, 3)), [0.0, 2.0, 1.0], "strictly increasing"),
])
def test_bad_input_is_one_line(data, times, match):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AssumptionWarning)
        with pytest.raises(InputError, match=match) as info:
            as_trajectories(data, times=times)
    assert "\n" not in str(info.value)


def test_times_with_a_set_is_refused(swarm):
    with pytest.raises(InputError, match="carries its own sample times"):
        as_trajectories(swarm, times=np.arange(201))
