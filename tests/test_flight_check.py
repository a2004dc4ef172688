"""The 50 Hz flight check against brute force, a dense-time reference and the independent checker."""
import numpy as np
import pytest

import takeoff_checker
from uavstudy.data import generate_swarm
from uavstudy.takeoff.acceptance import write_draw
from uavstudy.takeoff.flight_check import check_tracked
from uavstudy.takeoff.tracked import fly_tracked


@pytest.fixture(scope="module")
def crowded():
    """Twelve UAVs on close pads and routes, launched close together: many close pairs."""
    swarm = generate_swarm(12, seed=5, start_range=(10, 14), destination_range=(30, 34))
    launch = np.random.default_rng(3).uniform(0.0, 6.0, 12)
    clock = swarm.times - swarm.times[0]
    flight = np.full(12, float(clock[-1]))
    schedule = (launch, swarm.positions, clock, flight)
    return schedule, fly_tracked(schedule, "gusty", 4)


def brute_minima(dense, sub=0):
    """Every pair's smallest distance: closed form per step (sub = 0) or sub points per step."""
    n, m, _ = dense.shape
    out = np.full((n, n), np.inf)
    for i in range(n):
        for j in range(i + 1, n):
            d = dense[j] - dense[i]
            both = ~np.isnan(d[:, 0])
            if not both.any():
                continue
            if sub:
                seg = both[:-1] & both[1:]
                u = np.linspace(0.0, 1.0, sub + 1)[:, None, None]
                pts = d[:-1][seg][None] + u * (d[1:][seg] - d[:-1][seg])[None]
                best = np.sqrt((pts ** 2).sum(-1)).min() if seg.any() else np.inf
                out[i, j] = min(best, np.sqrt((d[both] ** 2).sum(-1)).min())
            else:
                out[i, j] = takeoff_checker._step_pair_minimum(dense[i], dense[j])
    return out


def test_the_check_finds_what_brute_force_finds(crowded):
    _, flight = crowded
    exact = brute_minima(flight.dense())
    check = check_tracked(flight, 0.5, reach=3.0)
    found = {tuple(p): m for p, m in zip(check.pairs.tolist(), check.pair_min_m)}
    expected = {(i, j): exact[i, j] for i, j in zip(*np.nonzero(exact < 3.0))}
    assert set(found) == set(expected) and len(found) > 5
    for pair, m in expected.items():
        assert found[pair] == pytest.approx(m, abs=1e-12)
    assert check.closest_m == pytest.approx(exact.min(), abs=1e-12)
    below = {p for p, m in expected.items() if m < 1.0}
    assert set(map(tuple, check.pairs_below_2r.tolist())) == below and below


def test_exact_between_steps_against_a_dense_time_reference(crowded):
    _, flight = crowded
    dense = flight.dense()
    exact = brute_minima(dense)
    sampled = brute_minima(dense, sub=40)
    # dense sampling can only miss the minimum, by at most the relative motion over 1/40 step
    speed = np.nanmax(np.sqrt((np.diff(dense, axis=1) ** 2).sum(-1)), axis=1)
    slack = (speed[:, None] + speed[None, :]) / 40.0
    finite = np.isfinite(exact)
    assert np.all(sampled[finite] >= exact[finite] - 1e-12)
    assert np.all(sampled[finite] - exact[finite] <= slack[finite] + 1e-12)


@pytest.mark.parametrize("slab_steps", [1, 7, 25, 200])
def test_the_candidate_filter_never_changes_the_answer(crowded, slab_steps):
    _, flight = crowded
    ref = check_tracked(flight, 0.5, reach=2.0)
    got = check_tracked(flight, 0.5, reach=2.0, slab_steps=slab_steps)
    np.testing.assert_array_equal(got.pairs, ref.pairs)
    np.testing.assert_allclose(got.pair_min_m, ref.pair_min_m, rtol=0, atol=1e-12)


def test_a_kept_draw_is_recounted_by_the_independent_checker(crowded, tmp_path):
    _, flight = crowded
    check = check_tracked(flight, 0.5)
    path = write_draw(tmp_path / "draw_0.npz", flight, check)
    recount = takeoff_checker.recount_draw(path)
    assert sorted(recount["pairs_below"]) == sorted(map(tuple, check.pairs_below_2r.tolist()))
    assert recount["closest_m"] == pytest.approx(check.closest_m, abs=1e-9)
    assert recount["n_examined"] < 12 * 11 // 2  # the coarse filter left some pairs out


def _pad_then_flight():
    """UAV 0 waits on its pad until 30 s; UAV 1 passes 0.5 m above that pad at about 10 s."""
    t = np.arange(61.0)
    p = np.zeros((2, 61, 3))
    p[1, :, 0] = np.interp(t, [0, 5, 15, 20], [-10.0, -10.0, 10.0, 10.0])
    p[1, :, 2] = np.interp(t, [0, 3, 17, 20], [0.0, 0.5, 0.5, 0.0])
    p[1, :, 1] = 5.0 * (t > 60)  # unused samples after landing
    p[1, 21:] = p[1, 20]
    p[0, :, 2] = np.interp(t, [0, 10, 20, 30], [0.0, 3.0, 3.0, 0.0])
    return (np.array([30.0, 0.0]), p, t, np.array([30.0, 20.0]))


def test_the_ground_rules():
    flight = fly_tracked(_pad_then_flight(), "calm", 0)
    absent = check_tracked(flight, 0.5, "absent")
    present = check_tracked(flight, 0.5, "present")
    assert absent.n_pairs_below_2r == 0  # UAV 0 is not there before its launch
    assert present.n_pairs_below_2r == 1 and present.closest_m < 0.6  # a point on its pad
    assert 8.0 < present.closest_s < 12.0


def test_an_instant_shared_at_a_landing_and_a_launch_counts():
    # UAV 0 lands on a pad at 10 s, the very step UAV 1 launches from it
    t = np.arange(21.0)
    p = np.zeros((2, 21, 3))
    p[0, :, 2] = np.interp(t, [0, 4, 6, 10], [0.0, 2.0, 2.0, 0.0])
    p[1, :, 2] = np.interp(t, [0, 4, 6, 10], [0.0, 2.0, 2.0, 0.0])
    flight = fly_tracked((np.array([0.0, 10.0]), p, t, np.array([10.0, 10.0])), "calm", 0)
    check = check_tracked(flight, 0.5)
    assert check.n_pairs_below_2r == 1 and check.closest_m < 0.05
    later = fly_tracked((np.array([0.0, 10.02]), p, t, np.array([10.0, 10.0])), "calm", 0)
    assert check_tracked(later, 0.5).n_pairs_below_2r == 0


def test_the_closest_approach_beyond_the_reach_is_found():
    p = np.zeros((2, 11, 3))
    p[:, :, 2] = 5.0
    p[1, :, 0] = 9.0
    check = check_tracked(fly_tracked(([0.0, 1.0], p, np.arange(11.0), [10.0, 10.0]), "calm"))
    assert check.closest_m == pytest.approx(9.0, abs=1e-9) and check.reach_m > 9.0
    assert check.n_pairs_below_2r == 0 and check.depths_m.size == 0


def test_run_takeoff_flies_one_draw_with_its_own_seed():
    from uavstudy.takeoff import run_takeoff

    swarm = generate_swarm(8, seed=2, start_range=(10, 13), destination_range=(30, 33))
    run = run_takeoff(swarm, "dsatur", fly=True, envelope="calm", flight_seed=5)
    flown = run.summary()["flown_one_draw"]
    assert flown["envelope"] == "calm" and flown["flight_seed"] == 5
    again = check_tracked(fly_tracked(run.schedule, "calm", 5), 0.5)
    assert flown["pairs_below_2r"] == again.n_pairs_below_2r
    assert flown["min_separation_m"] == pytest.approx(again.closest_m, abs=1e-12)
