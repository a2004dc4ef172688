"""The authors' sampling of waypoints, seeding, and the swarm generator's refusals."""
import numpy as np
import pytest

from uavstudy import InputError, generate_swarm, minimum_jerk_trajectory, sample_waypoints


def test_waypoints_follow_the_authors_ranges():
    wp = sample_waypoints(2000, np.random.default_rng(1))
    start, mid, dest = wp[:, 0], wp[:, 1], wp[:, 2]
    assert np.all((10 <= start[:, :2]) & (start[:, :2] <= 50)) and np.all(start[:, 2] == 0)
    assert np.all((200 <= dest[:, :2]) & (dest[:, :2] <= 300)) and np.all(dest[:, 2] == 0)
    np.testing.assert_allclose(mid[:, :2], 0.5 * (start[:, :2] + dest[:, :2]))
    assert np.all((30 <= mid[:, 2]) & (mid[:, 2] <= 40))
    # uniform, not clustered: the sample means sit near the middle of each range
    np.testing.assert_allclose(start[:, :2].mean(0), 30, atol=1.0)
    np.testing.assert_allclose(mid[:, 2].mean(), 35, atol=0.3)


def test_minjerk_swarm_is_minjerkpolytraj_of_its_waypoints():
    s = generate_swarm(7, seed=2)
    q, t = minimum_jerk_trajectory(s.waypoints, [0, 100, 200], 201)
    np.testing.assert_array_equal(s.positions, q)
    np.testing.assert_array_equal(s.times, np.arange(201.0))
    np.testing.assert_allclose(s.positions[:, [0, 100, 200]], s.waypoints, rtol=0, atol=1e-9)


def test_same_seed_same_bytes_other_seed_other_data():
    a, b, c = generate_swarm(5, seed=3), generate_swarm(5, seed=3), generate_swarm(5, seed=4)
    assert a.equals(b)
    assert not np.array_equal(a.waypoints, c.waypoints)


def test_metadata_records_every_parameter():
    s = generate_swarm(5, seed=3, altitude_range=(20, 25))
    m = s.metadata
    assert m["generator"] == "minjerk" and m["seed"] == 3 and m["n_uavs"] == 5
    assert m["altitude_range"] == [20.0, 25.0] and m["time_points"] == [0.0, 100.0, 200.0]
    assert "uavstudy_version" in m


@pytest.mark.parametrize("kwargs, message", [
    (dict(n_uavs=0), "n_uavs must be an integer >= 1"),
    (dict(n_uavs=2.5), "n_uavs must be an integer"),
    (dict(n_uavs=True), "n_uavs must be an integer"),
    (dict(n_uavs=3, seed=-1), "seed must be an integer >= 0"),
    (dict(n_uavs=3, seed="zero"), "seed must be an integer >= 0, a numpy.random.Generator or None"),
    (dict(n_uavs=3, seed=1.5), "seed must be an integer >= 0, a numpy.random.Generator"),
    (dict(n_uavs=3, generator="simulink"), "unknown generator 'simulink'; valid: minjerk, flight"),
    (dict(n_uavs=3, altitude_range=(40, 30)), "low <= high"),
    (dict(n_uavs=3, start_range=(0, float("nan"))), "finite"),
    (dict(n_uavs=3, time_points=(0, 100)), "3 times"),
    (dict(n_uavs=3, wind_gust=1.0), "apply only to generator 'flight'"),
])
def test_bad_input_is_one_clear_line(kwargs, message):
    with pytest.raises(InputError, match=message) as info:
        generate_swarm(**kwargs)
    assert "\n" not in str(info.value)


def test_an_int_seed_keeps_its_bytes_and_a_generator_is_accepted():
    # an int seed: the SeedSequence children drawn as before (the committed datasets rely on it)
    wseq, fseq = np.random.SeedSequence(3).spawn(2)
    a = generate_swarm(6, seed=3)
    np.testing.assert_array_equal(a.waypoints, sample_waypoints(6, np.random.default_rng(wseq)))
    assert a.metadata["seed"] == 3
    # a Generator spawns its children: a fresh one is the int seed, a used one moves on
    g = np.random.default_rng(3)
    b, c = generate_swarm(6, seed=g), generate_swarm(6, seed=g)
    assert b.metadata["seed"] is None
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(b.waypoints, c.waypoints)
    assert generate_swarm(6, seed=np.random.default_rng(3)).equals(b)
    f1 = generate_swarm(3, seed=np.random.default_rng(5), generator="flight")
    f2 = generate_swarm(3, seed=np.random.default_rng(5), generator="flight")
    assert f1.equals(f2)
    # None: fresh entropy
    assert not generate_swarm(4, seed=None).equals(generate_swarm(4, seed=None))


def test_sample_waypoints_takes_an_int_or_a_generator():
    np.testing.assert_array_equal(sample_waypoints(5, 7),
                                  sample_waypoints(5, np.random.default_rng(7)))
    with pytest.raises(InputError, match="rng must be an int >= 0"):
        sample_waypoints(5, "seven")


def test_a_swarm_that_cannot_fit_is_refused_before_any_allocation(monkeypatch):
    import tracemalloc

    # 100 million UAVs need about 0.9 TB: refused at once, whatever the machine
    tracemalloc.start()
    try:
        with pytest.raises(InputError, match=r"generate_swarm: 100000000 UAVs x 201 samples "
                                             r"\(minjerk\) needs about [0-9.]+ GB of memory, but "
                                             r"[0-9.]+ [KMGT]?B is available") as info:
            generate_swarm(100_000_000)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert "\n" not in str(info.value) and peak < 1_000_000
    from uavstudy import _memory

    monkeypatch.setattr(_memory, "available_memory", lambda *a: 10_000)
    with pytest.raises(InputError, match="flight"):
        generate_swarm(50, generator="flight")


@pytest.mark.parametrize("generator", ["minjerk", "flight"])
def test_the_memory_estimate_is_a_lower_bound_of_the_peak(generator):
    import tracemalloc

    from uavstudy.data.swarm import swarm_memory

    tracemalloc.start()
    try:
        generate_swarm(300, seed=0, generator=generator)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert swarm_memory(300, 201, generator) <= peak <= 3 * swarm_memory(300, 201, generator)


def test_the_flight_model_takes_an_int_seed_as_its_generator():
    from uavstudy.data.flight import simulate_flight

    wp = sample_waypoints(3, 1)
    st = np.arange(0.0, 201.0, 5.0)
    a = simulate_flight(wp, [0, 100, 200], st, 4)
    b = simulate_flight(wp, [0, 100, 200], st, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)
    with pytest.raises(InputError, match="rng must be an int >= 0"):
        simulate_flight(wp, [0, 100, 200], st, "four")
