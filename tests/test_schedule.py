"""The take-off schedule: the fast delay curve equals direct detection over the whole schedule."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm
from uavstudy.icdab.avoidance import avoid_collisions
from uavstudy.icdab.batching import icdab_batches
from uavstudy.icdab.detection import detect_collisions
from uavstudy.icdab.schedule import (collision_curve, sample_period, schedule_positions,
                                     smallest_safe_delay, verify_schedule)


def _scheduled_by_hand(pos, batches, m, ground):
    """Each UAV on one clock, written out sample by sample."""
    n, s, _ = pos.shape
    nb = len(batches)
    total = s + (nb - 1) * m
    out = np.full((n, total, 3), np.nan)
    for b, members in enumerate(batches):
        for u in members:
            for t in range(total):
                local = t - b * m
                if 0 <= local < s:
                    out[u, t] = pos[u, local]
                elif ground == "present":
                    out[u, t] = pos[u, 0] if local < 0 else pos[u, -1]
    return out


def _pairs_by_hand(g):
    """Colliding pairs over all UAVs of a schedule; NaN (absent) samples never collide."""
    n = g.shape[0]
    pairs = set()
    for i in range(n):
        for j in range(i + 1, n):
            d = g[i] - g[j]
            d2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
            if np.any(np.nan_to_num(d2, nan=np.inf) < 1.0):
                pairs.add((i, j))
    return pairs


def _small_case(seed, n=30):
    s = generate_swarm(n, seed=seed, start_range=(10, 15), destination_range=(30, 35))
    pos = s.positions[:, ::8]  # 26 samples keep the hand check fast
    r = avoid_collisions(pos, 0.5, 0.5, limit=3, k=2)
    b = icdab_batches(r.positions, r.batching_list, 0.5)
    return r.positions, b


def test_schedule_positions_matches_hand_made():
    pos, b = _small_case(0)
    groups = [g.tolist() for g in b.batches]
    for ground in ("present", "absent"):
        g, act = schedule_positions(pos, b, 4, ground)
        want = _scheduled_by_hand(pos, groups, 4, ground)
        np.testing.assert_array_equal(np.where(act[:, :, None], g, np.nan), want)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("ground", ["present", "absent"])
def test_curve_equals_direct_detection_at_every_delay(seed, ground):
    pos, b = _small_case(seed)
    assert b.n_batches >= 2
    big_m = pos.shape[1] + 2
    curve, within, pads = collision_curve(pos, b, big_m, 0.5, ground=ground)
    assert within == 0  # batches are collision-free by construction
    groups = [g.tolist() for g in b.batches]
    for m in range(big_m + 1):
        direct = verify_schedule(pos, b, m, 0.5, ground=ground).n_pairs
        assert curve[m] == direct, m
        if m in (0, 1, 3, 7, big_m):  # an independent hand check at a few delays
            hand = _pairs_by_hand(_scheduled_by_hand(pos, groups, m, ground))
            assert len(hand) == direct, m


def test_present_ground_is_never_safe_with_close_pads():
    pos, b = _small_case(1)
    res = smallest_safe_delay(pos, b, collision_radius=0.5, ground="present")
    assert res.pad_conflicts > 0
    assert res.delta is None and not res.safe and np.all(res.curve[1:] > 0)


def test_absent_ground_finds_the_smallest_safe_delay():
    pos, b = _small_case(2)
    times = np.arange(pos.shape[1]) * 8.0
    res = smallest_safe_delay(pos, b, times, 0.5, ground="absent")
    assert res.safe and res.verification.n_pairs == 0
    m = res.delay_samples
    assert res.delta == m * 8.0 and res.takeoff_makespan == (b.n_batches - 1) * res.delta
    assert res.mission_makespan == res.takeoff_makespan + (pos.shape[1] - 1) * 8.0
    for smaller in range(1, m):  # every shorter delay really collides
        assert verify_schedule(pos, b, smaller, 0.5, ground="absent").n_pairs > 0
    # beyond one flight's duration no two flights overlap: always safe when absent
    assert verify_schedule(pos, b, pos.shape[1], 0.5, ground="absent").n_pairs == 0


def test_each_batch_alone_is_safe_at_any_delay():
    pos, b = _small_case(3)
    g, act = schedule_positions(pos, b, 5, "absent")
    for members in b.batches:
        assert detect_collisions(g[members], 0.5, active=act[members], method="brute").n_pairs == 0


def test_bad_input():
    p = np.zeros((3, 5, 3))
    with pytest.raises(InputError, match="exactly one batch"):
        schedule_positions(p, [[0, 1], [1, 2]], 2)
    with pytest.raises(InputError, match="in no batch"):
        schedule_positions(p, [[0, 1]], 2)
    with pytest.raises(InputError, match="outside"):
        schedule_positions(p, [[0, 1, 2, 3]], 2)
    with pytest.raises(InputError, match="delay_samples"):
        schedule_positions(p, [[0, 1, 2]], -1)
    with pytest.raises(InputError, match="ground"):
        schedule_positions(p, [[0, 1, 2]], 1, "air")
    with pytest.raises(InputError, match="uniformly"):
        sample_period([0.0, 1.0, 3.0])
