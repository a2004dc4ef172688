"""The time until every UAV is in formation, the longest flight, and the layers' altitude cap.

References: the schedules' own positions, read independently (the first sample at which
a layered UAV reaches its cruise altitude; the time a climb-first UAV's samples first
coincide with its minimum-jerk path's).
"""
import json

import numpy as np
import pytest

from cli_runner import run_cli
from uavstudy._checks import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.takeoff import run_takeoff
from uavstudy.takeoff.layers import layer_takeoff


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(40, seed=3, start_range=(10, 18), destination_range=(200, 215))


def test_the_layers_formation_is_the_last_arrival_at_a_cruise_layer(swarm):
    clock = swarm.times - swarm.times[0]
    run = layer_takeoff(swarm.positions, clock)
    top = run.positions[:, :, 2].max(axis=1)
    reach = np.array([clock[np.argmax(run.positions[i, :, 2] >= top[i] - 1e-9)]
                      for i in range(40)])
    row = run.metrics()
    assert row["formation_s"] == pytest.approx((run.launch_s + reach).max() - run.launch_s.min())
    assert row["longest_flight_s"] == pytest.approx(run.flight_s.max())
    assert row["formation_s"] > row["takeoff_makespan_s"]


def test_an_altitude_cap_below_the_top_layer_is_refused_with_one_line(swarm, tmp_path, capsys):
    clock = swarm.times - swarm.times[0]
    free = layer_takeoff(swarm.positions, clock)
    top = free.extra["top_altitude_m"]
    capped = layer_takeoff(swarm.positions, clock, altitude_cap=top)
    np.testing.assert_array_equal(capped.positions, free.positions)
    assert capped.extra["altitude_cap_m"] == top
    with pytest.raises(InputError, match="the altitude cap of") as err:
        layer_takeoff(swarm.positions, clock, altitude_cap=top - 1.5)
    assert "\n" not in str(err.value) and f"{free.extra['n_layers']} layers" in str(err.value)
    data = tmp_path / "s.npz"
    swarm.save(data)
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "layers",
                           "--altitude-cap", str(top - 1.5), "--out-dir", tmp_path / "p")
    assert code == 2 and "--altitude-cap" in err and err.count("\n") == 1
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "dsatur",
                           "--altitude-cap", "50", "--out-dir", tmp_path / "q")
    assert code == 2 and "only to --planner layers" in err
    code, out, _ = run_cli(capsys, "takeoff", "--data", data, "--planner", "layers",
                           "--altitude-cap", str(top), "--out-dir", tmp_path / "r", "--json")
    summary = json.loads(out)
    assert code == 0 and summary["formation_s"] == pytest.approx(free.metrics()["formation_s"])


def test_the_climb_first_formation_is_when_the_last_uav_is_on_its_path(swarm):
    run = run_takeoff(Swarm(swarm, SafetyParams()), "climb-offsets", budget=5)
    summary = run.summary()
    sched, climb = run.schedule, run.climb
    on_path = np.empty(40)
    for i in range(40):  # the first sample from which the profile is the data's path
        k = climb.kept[i, 0]
        at = np.flatnonzero(np.all(sched.positions[i] == swarm.positions[i, k], axis=1))
        on_path[i] = sched.times[at[0]]
    assert summary["formation_s"] == pytest.approx((sched.launch_s + on_path).max()
                                                   - sched.launch_s.min())
    assert summary["longest_flight_s"] == pytest.approx(sched.flight_s.max())
    assert summary["ratio_to_bound"] >= 1.0 and "unchanged_lower_bound_s" not in summary
    lo = run_takeoff(Swarm(swarm, SafetyParams()), "launch-offsets", budget=5).summary()
    assert lo["formation_s"] == lo["takeoff_makespan_s"]  # on its path from its launch


def test_the_bounds_horizon_without_a_schedule_is_the_planners_cap():
    from uavstudy.takeoff import TAKEOFF_CAP_S
    from uavstudy.takeoff.bounds import NO_SCHEDULE_HORIZON_S

    assert NO_SCHEDULE_HORIZON_S == TAKEOFF_CAP_S


def test_the_search_seed_is_its_own_flag(swarm, tmp_path, capsys):
    data = tmp_path / "s.npz"
    swarm.save(data)
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "launch-offsets",
                           "--budget", "5", "--search-seed", "7", "--out-dir", tmp_path / "new")
    assert code == 0 and err == ""
    summary = json.loads((tmp_path / "new" / "summary.json").read_text())
    assert summary["settings"]["seed"] == 7
    code, _, err = run_cli(capsys, "takeoff", "--data", data, "--planner", "launch-offsets",
                           "--seed", "1", "--out-dir", tmp_path / "x")
    assert code == 2 and "unrecognized arguments: --seed" in err and err.count("\n") == 1
