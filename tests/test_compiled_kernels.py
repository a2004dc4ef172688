"""The compiled loops (numba) against the array code and brute force.

The compiled forbidden shifts must be the array reference's bits, on swarms of
several sizes, thresholds, tolerances and UAV subsets; their broad phase leaves
out a pair only when its segments stay farther apart than the threshold in
space, which the segment distance below must never overstate.
"""
import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.takeoff import flight_paths, forbidden_shifts
from uavstudy.takeoff._shift_kernel import _segments2, union_by_pair


def same(a, b):
    return all(np.array_equal(getattr(a, k), getattr(b, k))
               for k in ("pair_i", "pair_j", "lo", "hi"))


@pytest.mark.parametrize("n, seed, thr, tol", [(120, 4, 1.0, 0.0), (300, 5, 1.7, 0.0),
                                               (200, 6, 1.0, 0.3)])
def test_compiled_shifts_are_the_array_references_bits(n, seed, thr, tol):
    sw = generate_swarm(n, seed)
    _, pos, clock, flight = flight_paths(sw)
    flight = flight * np.linspace(0.6, 1.0, n)  # landings cut inside segments
    got = forbidden_shifts(pos, clock, flight, thr, launch_tolerance=tol)
    want = forbidden_shifts(pos, clock, flight, thr, launch_tolerance=tol, method="array")
    assert got.n_intervals > 100 and same(got, want)
    sub = np.arange(0, n, 3)
    assert same(forbidden_shifts(pos, clock, flight, thr, uavs=sub),
                forbidden_shifts(pos, clock, flight, thr, uavs=sub, method="array"))


def test_an_unknown_method_is_refused():
    p = np.zeros((2, 3, 3))
    with pytest.raises(Exception, match="method"):
        forbidden_shifts(p, np.arange(3.0), np.full(2, 2.0), 1.0, method="fast")


def test_segment_distance_never_overstates_the_closest_points():
    rng = np.random.default_rng(11)
    s = np.linspace(0.0, 1.0, 301)
    for trial in range(300):
        p = rng.normal(size=(2, 3)) * rng.uniform(0.1, 5)
        q = rng.normal(size=(2, 3)) * rng.uniform(0.1, 5)
        kind = trial % 4
        if kind == 1:  # parallel
            q[1] = q[0] + (p[1] - p[0]) * rng.uniform(-2, 2)
        elif kind == 2:  # a point
            q[1] = q[0]
        elif kind == 3:  # nearly parallel
            q[1] = q[0] + (p[1] - p[0]) + rng.normal(size=3) * 1e-9
        a = p[0] + s[:, None] * (p[1] - p[0])
        b = q[0] + s[:, None] * (q[1] - q[0])
        sampled = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1).min()
        got = _segments2(p, q)
        assert got <= sampled + 1e-9, trial
        # and it is a distance of two points of the segments: never below the truth
        assert got >= sampled - (np.abs(p).max() + np.abs(q).max()) ** 2 * 1e-4, trial


def test_the_union_by_pair_is_each_pairs_union_of_open_intervals():
    rng = np.random.default_rng(3)
    key = rng.integers(0, 6, 400)
    lo = np.round(rng.uniform(0, 20, 400), 1)
    hi = lo + np.round(rng.uniform(0.1, 3, 400), 1)
    k, a, b = union_by_pair(key, lo, hi)
    grid = np.round(np.arange(-1, 25, 0.05), 2)
    for pair in range(6):
        mine = key == pair
        inside = ((grid[:, None] > lo[mine]) & (grid[:, None] < hi[mine])).any(axis=1)
        got = ((grid[:, None] > a[k == pair]) & (grid[:, None] < b[k == pair])).any(axis=1)
        assert np.array_equal(inside, got), pair
        assert np.all(a[k == pair][1:] >= b[k == pair][:-1])  # disjoint, by start
    assert np.all(np.diff(k) >= 0)
