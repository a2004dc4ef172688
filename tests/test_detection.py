"""Collision detection: the fast methods equal the brute-force reference on random swarms."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.icdab.detection import detect_collisions, distance_threshold


def _random_swarm(rng, n, s, box, step=0.3):
    """Random walks in a cube of side ``box``: dense when the box is small."""
    start = rng.uniform(0, box, size=(n, 1, 3))
    return start + np.cumsum(rng.normal(0, step, size=(n, s, 3)), axis=1)


def _literal_events(pos, thr):
    """Plain loops over pairs and samples, as the paper describes the check."""
    n, s, _ = pos.shape
    out = []
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(s):
                d = pos[i, k] - pos[j, k]
                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < thr * thr:
                    out.append((i, j, k))
    return np.array(out, dtype=np.int64).reshape(-1, 3)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("box", [2.0, 6.0, 40.0])  # dense .. sparse
def test_fast_methods_equal_reference(seed, box):
    rng = np.random.default_rng(seed)
    n, s = int(rng.integers(2, 60)), int(rng.integers(1, 30))
    pos = _random_swarm(rng, n, s, box)
    radius = float(rng.uniform(0.2, 1.0))
    ref = detect_collisions(pos, radius, method="brute")
    for method in ("sweep", "grid", "kdtree", "fast"):
        got = detect_collisions(pos, radius, method=method)
        np.testing.assert_array_equal(got.events, ref.events, err_msg=method)
        np.testing.assert_array_equal(got.pairs, ref.pairs, err_msg=method)
    if box == 2.0:
        assert ref.n_pairs > 0  # the dense case really has collisions


def test_reference_equals_literal_loops(rng):
    pos = _random_swarm(rng, 25, 12, 3.0)
    ref = detect_collisions(pos, 0.5, method="brute")
    np.testing.assert_array_equal(ref.events, _literal_events(pos, 1.0))


@pytest.mark.parametrize("seed", range(6))
def test_active_mask_equals_dropping_points(seed):
    rng = np.random.default_rng(100 + seed)
    pos = _random_swarm(rng, 30, 15, 3.0)
    act = rng.random((30, 15)) < 0.6
    ref = detect_collisions(pos, 0.5, active=act, method="brute")
    lit = [e for e in _literal_events(pos, 1.0).tolist() if act[e[0], e[2]] and act[e[1], e[2]]]
    np.testing.assert_array_equal(ref.events, np.array(lit, dtype=np.int64).reshape(-1, 3))
    for method in ("sweep", "grid", "kdtree"):
        got = detect_collisions(pos, 0.5, active=act, method=method)
        np.testing.assert_array_equal(got.events, ref.events, err_msg=method)


def test_grid_blocks_do_not_change_the_answer(rng):
    from uavstudy.icdab import detection as det

    pos = _random_swarm(rng, 40, 25, 3.0)
    whole = det._sorted_events(det._grid_same(pos, 1.0, None), 40, 25)
    blocked = det._sorted_events(det._grid_same(pos, 1.0, None, block_points=50), 40, 25)
    np.testing.assert_array_equal(whole, blocked)


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("tau", [None, 0.0, 0.7, 2.5])
def test_clocks_and_time_threshold_equal_reference(seed, tau):
    rng = np.random.default_rng(200 + seed)
    n, s = int(rng.integers(2, 14)), int(rng.integers(2, 15))
    pos = _random_swarm(rng, n, s, 3.0)
    clocks = np.round(rng.uniform(0, 3), 1) * rng.integers(0, 3, size=(n, 1)) + np.arange(s)[None, :]
    ref = detect_collisions(pos, 0.5, times=clocks, time_threshold=tau, method="brute")
    got = detect_collisions(pos, 0.5, times=clocks, time_threshold=tau, method="kdtree")
    np.testing.assert_array_equal(got.events, ref.events)
    np.testing.assert_array_equal(got.partner_samples, ref.partner_samples)
    # the reference itself, checked by loops over every pair of samples
    want = set()
    for i in range(n):
        for j in range(i + 1, n):
            for a in range(s):
                for b in range(s):
                    dt = abs(clocks[i, a] - clocks[j, b])
                    if (dt == 0 if tau is None else dt <= tau):
                        d = pos[i, a] - pos[j, b]
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1.0:
                            want.add((i, j, a, b))
    have = {tuple(e) + (p,) for e, p in zip(ref.events.tolist(), ref.partner_samples.tolist())}
    assert have == want


def test_shared_clock_without_threshold_is_the_same_sample(rng):
    pos = _random_swarm(rng, 20, 10, 3.0)
    a = detect_collisions(pos, 0.5)
    b = detect_collisions(pos, 0.5, times=np.arange(10.0), time_threshold=0.0)
    np.testing.assert_array_equal(a.events, b.events)
    c = detect_collisions(pos, 0.5, times=np.arange(10.0), time_threshold=1.0)
    assert c.n_events >= a.n_events  # comparing more sample pairs finds at least as much


def test_threshold_is_strict_and_defaults_to_two_radii():
    p = np.zeros((2, 3, 3))
    p[1, :, 0] = [1.0, 0.999, 1.001]
    r = detect_collisions(p, 0.5)
    assert r.threshold == 1.0 and r.events.tolist() == [[0, 1, 1]]
    assert detect_collisions(p, 0.5, threshold=0.5).n_pairs == 0
    assert detect_collisions(p, 0.25, threshold=1.0005).events.tolist() == [[0, 1, 0], [0, 1, 1]]
    assert distance_threshold(0.7) == pytest.approx(1.4)


def test_counts_and_list_rule():
    # 0-1 and 0-2 collide, 1-2 do not, 3-4 collide; the authors list 0 and 3
    p = np.zeros((5, 2, 3))
    p[:, :, 0] = np.array([0.0, 0.8, -0.8, 10.0, 10.5])[:, None]
    r = detect_collisions(p, 0.5)
    assert r.pairs.tolist() == [[0, 1], [0, 2], [3, 4]]
    assert r.uavs.tolist() == [0, 1, 2, 3, 4]
    assert (r.n_pairs, r.n_uavs, r.n_events, r.list_count) == (3, 5, 6, 2)
    assert r.first_samples().tolist() == [0, 0, 0]
    assert r.adjacency()[0] == {1, 2}


def test_authors_list_rule_by_loops(rng):
    """list_count is the collisionCheck.m rule: UAV i listed once if it meets a later j."""
    pos = _random_swarm(rng, 40, 10, 4.0)
    r = detect_collisions(pos, 0.25, threshold=0.5)
    listed = []
    for i in range(40):
        if any(np.any(np.linalg.norm(pos[i] - pos[j], axis=-1) < 0.5) for j in range(i + 1, 40)):
            listed.append(i)
    assert r.list_count == len(listed) > 0


def test_authors_dataset_gives_their_252(authors_path):
    """The authors' collision_list.mat has 252 UAVs: threshold 0.5 m, their list rule."""
    swarm = load_trajectories(authors_path)
    r = detect_collisions(swarm, 0.5, threshold=0.5)
    assert r.list_count == 252
    ref = detect_collisions(swarm, 0.5, threshold=0.5, method="brute")
    np.testing.assert_array_equal(r.events, ref.events)


def test_trajectory_set_input():
    s = generate_swarm(30, seed=4, start_range=(10, 14), destination_range=(40, 44))
    a = detect_collisions(s, 0.5)
    b = detect_collisions(s.positions, 0.5)
    np.testing.assert_array_equal(a.events, b.events)
    assert a.n_pairs > 0


def test_no_uavs_to_pair():
    p = np.zeros((1, 4, 3))
    r = detect_collisions(p, 0.5)
    assert r.n_pairs == 0 and r.pairs.shape == (0, 2) and r.events.shape == (0, 3)


@pytest.mark.parametrize("kwargs, match", [
    (dict(collision_radius=0.0), "collision_radius"),
    (dict(collision_radius=-1.0), "collision_radius"),
    (dict(collision_radius=0.5, threshold=0.0), "threshold"),
    (dict(collision_radius=0.5, method="magic"), "method"),
    (dict(collision_radius=0.5, time_threshold=-1.0, times=np.arange(3.0)), "time_threshold"),
    (dict(collision_radius=0.5, time_threshold=1.0), "needs the sample times"),
    (dict(collision_radius=0.5, times=np.arange(4.0)), "times must have shape"),
    (dict(collision_radius=0.5, active=np.ones((2, 2), bool)), "active"),
    (dict(collision_radius=0.5, times=np.zeros((2, 3)), method="sweep"), "same sample only"),
])
def test_bad_input_is_one_line(kwargs, match):
    p = np.zeros((2, 3, 3))
    with pytest.raises(InputError, match=match) as exc:
        detect_collisions(p, **kwargs)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("bad", [np.full((2, 3, 3), np.nan), np.zeros((2, 3)), np.zeros((2, 3, 2))])
def test_bad_positions(bad):
    with pytest.raises(InputError, match="positions"):
        detect_collisions(bad, 0.5)
