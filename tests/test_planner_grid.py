"""The planners decide the same on any machine: a few ulps, or 1e-12, of the paths change
no take-off, and the launch times agree to the planners' grid (1e-6 s).

Another processor rounds the generated positions differently in the last digits. Before
the planners rounded the forbidden shifts outward to their grid, such a change moved
chapter 6's small schedule at a 0.5 m margin between 132.8 s and 140.1 s.
"""
import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.icdab import SafetyParams, Swarm
from uavstudy.takeoff import forbidden_shifts, flight_paths, plan_takeoff
from uavstudy.takeoff.shifts import GRID_GUARD_S, PLAN_GRID_S


def nudged(paths, relative, seed):
    rng = np.random.default_rng(seed)
    return paths.with_positions(
        paths.positions * (1 + relative * rng.choice((-1.0, 1.0), paths.positions.shape)))


@pytest.fixture(scope="module")
def small():
    return generate_swarm(40, seed=3, start_range=(10, 17), destination_range=(200, 212))


@pytest.mark.parametrize("planner, margin", [("dsatur", 0.5), ("batch-offsets", 0.5),
                                             ("launch-offsets", 0.0),
                                             ("launch-offsets", 0.5),
                                             ("climb-offsets", 0.0)])
def test_a_last_digit_changes_no_schedule(small, planner, margin):
    options = {"budget": 5} if planner in ("launch-offsets", "climb-offsets") else {}
    plans = [plan_takeoff(Swarm(p, SafetyParams(margin=margin)), planner, **options)
             for p in (small, nudged(small, 4e-16, 1), nudged(small, 1e-12, 2))]
    first = plans[0]
    for other in plans[1:]:
        assert f"{other.takeoff_makespan_s:.6f}" == f"{first.takeoff_makespan_s:.6f}"
        np.testing.assert_allclose(other.launch_s, first.launch_s, rtol=0, atol=1e-6)


def test_the_grid_rounds_outward_past_the_guard():
    sw = generate_swarm(40, seed=0)
    _, pos, clock, flight = flight_paths(sw)
    exact = forbidden_shifts(pos, clock, flight, 1.0)
    grid = exact.on_grid()
    q = 1.0 / PLAN_GRID_S
    assert np.array_equal(grid.lo * q, np.round(grid.lo * q))  # on the grid, exactly
    assert np.array_equal(grid.hi * q, np.round(grid.hi * q))
    # every exact interval lies inside one grid interval of its pair, a guard away
    for i, j, lo, hi in zip(exact.pair_i, exact.pair_j, exact.lo, exact.hi):
        mine = (grid.pair_i == i) & (grid.pair_j == j)
        assert ((grid.lo[mine] <= lo - GRID_GUARD_S) & (grid.hi[mine] >= hi + GRID_GUARD_S)).any()
    # an end on a grid value is pushed past it; one a grid step inside stays within a step
    assert grid.n_intervals <= exact.n_intervals
