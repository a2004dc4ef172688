"""Flyability: speeds and accelerations of sampled paths against the flight model's limits."""
import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.data.flight import FLIGHT_DEFAULTS, GRAVITY
from uavstudy.icdab.flyability import LIMIT_NAMES, flight_limits, flyability, path_kinematics


def test_limits_follow_the_flight_model():
    lim = flight_limits()
    assert lim["horizontal_speed"] == FLIGHT_DEFAULTS["max_horizontal_speed"]
    assert lim["vertical_speed"] == FLIGHT_DEFAULTS["max_vertical_speed"]
    assert lim["horizontal_acceleration"] == pytest.approx(GRAVITY * np.tan(np.radians(30)))
    assert lim["climb_acceleration"] == pytest.approx(GRAVITY * (2 * np.cos(np.radians(30)) - 1))
    assert flight_limits(max_vertical_speed=3.0)["vertical_speed"] == 3.0


def test_kinematics_by_hand_with_an_uneven_clock():
    # straight climb at 2 m/s for 1 s, then level flight at 3 m/s east for 2 s
    p = np.array([[[0, 0, 0], [0, 0, 2], [6, 0, 2]]], dtype=float)
    k = path_kinematics(p, times=[0.0, 1.0, 3.0]).iloc[0]
    assert k["vertical_speed"] == 2.0 and k["horizontal_speed"] == 3.0
    # the velocity changes by (3, 0, -2) across the middle sample, over a mean period of 1.5 s
    assert k["horizontal_acceleration"] == pytest.approx(2.0)
    assert k["descent_acceleration"] == pytest.approx(2 / 1.5) and k["climb_acceleration"] == 0.0


def test_the_generated_paths_are_flyable_and_a_step_is_not():
    swarm = generate_swarm(50, seed=1)
    f = flyability(swarm)
    assert f["n_unflyable"] == 0 and f["n_uavs"] == 50
    lifted = np.array(swarm.positions)
    lifted[7, 1, 2] += 3.0  # a 3 m jump one second after take-off
    g = flyability(lifted, times=swarm.times)
    assert g["n_unflyable"] == 1 and g["breaks"].loc[7, "vertical_speed"]
    assert g["worst"]["vertical_speed"] > 3.0
    assert list(g["breaks"].columns) == list(LIMIT_NAMES)
