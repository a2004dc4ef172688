"""The speed work of issue 18 changes no result at 500 UAVs and below, on any processor.

``tests/data/scale_reference.npz`` holds arrays made with the code before that work
(commit afb3616): the detections of three 500-UAV swarms at the samples and in
continuous time (events, distances, times) and the exact forbidden shifts of three
200-UAV swarms. It also holds, from the code that rounds the planners' intervals to
their grid, the launch-offsets schedule of each 200-UAV swarm (budget 10) and its
check.

The comparison is to a relative 1e-9, not to the bit: another processor or BLAS kernel
rounds the generated positions differently in the last digits (by about 1e-11 m), and
every distance and interval end moves with them. An event, a discrete decision, may
differ only where its distance lies within that tolerance of the threshold. The
schedule is compared to 1e-6 s, the planners' grid (``PLAN_GRID_S``): on the grid the
search makes the same decisions, so the launch times agree to the grid or not at all.
"""
from pathlib import Path

import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.icdab import detect_collisions
from uavstudy.takeoff import flight_paths, forbidden_shifts, plan_launch_offsets, verify_takeoff
from uavstudy.takeoff.shifts import GRID_GUARD_S, PLAN_GRID_S

REFERENCE = np.load(Path(__file__).parent / "data" / "scale_reference.npz")
#: Relative tolerance of every distance, time and interval end (module notes).
RTOL = 1e-9
THRESHOLD = 1.0


def _events_agree(events, distances, ref_events, ref_distances):
    """The same events, except ones within the tolerance of the threshold in either run."""
    def keyed(ev, d):
        return {tuple(e): float(x) for e, x in zip(ev.tolist(), d)}

    mine, ref = keyed(events, distances), keyed(ref_events, ref_distances)
    for key in set(mine) ^ set(ref):
        d = mine.get(key, ref.get(key))
        assert abs(d - THRESHOLD) <= RTOL * THRESHOLD, (key, d)
    both = sorted(set(mine) & set(ref))
    np.testing.assert_allclose([mine[k] for k in both], [ref[k] for k in both], rtol=RTOL)
    assert len(both) >= 0.999 * len(ref)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_detections_as_before(seed):
    pos = generate_swarm(500, seed).positions
    for tm in ("samples", "linear"):
        r = detect_collisions(pos, time_model=tm)
        name = f"detection_{seed}_{tm}"
        _events_agree(r.events, r.event_distances, REFERENCE[f"{name}_events"],
                      REFERENCE[f"{name}_distances"])
        if r.events.shape == REFERENCE[f"{name}_events"].shape:
            np.testing.assert_allclose(r.event_times, REFERENCE[f"{name}_times"], rtol=RTOL,
                                       atol=RTOL * 200)
        # and the same events as the brute-force reference, on this machine to the bit
        b = detect_collisions(pos, time_model=tm, method="brute")
        assert np.array_equal(r.events, b.events)
        assert np.array_equal(r.event_distances, b.event_distances)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_shifts_schedule_and_check_as_before(seed):
    sw = generate_swarm(200, seed)
    _, pos, clock, flight = flight_paths(sw)
    sh = forbidden_shifts(pos, clock, flight, THRESHOLD)
    assert np.array_equal(sh.pair_i, REFERENCE[f"shifts_{seed}_pair_i"])
    assert np.array_equal(sh.pair_j, REFERENCE[f"shifts_{seed}_pair_j"])
    span = np.abs(clock[-1]) * RTOL
    np.testing.assert_allclose(sh.lo, REFERENCE[f"shifts_{seed}_lo"], rtol=RTOL, atol=span)
    np.testing.assert_allclose(sh.hi, REFERENCE[f"shifts_{seed}_hi"], rtol=RTOL, atol=span)
    # the planners' grid holds every exact interval, and is at most a grid step wider
    grid = sh.on_grid()
    if grid.n_intervals == sh.n_intervals:
        assert (grid.lo <= sh.lo - GRID_GUARD_S).all() and (grid.hi >= sh.hi + GRID_GUARD_S).all()
        assert (sh.lo - grid.lo <= PLAN_GRID_S + GRID_GUARD_S).all()
        assert (grid.hi - sh.hi <= PLAN_GRID_S + GRID_GUARD_S).all()
    plan = plan_launch_offsets(sw, shifts=sh, budget=10)
    np.testing.assert_allclose(plan.launch_s, REFERENCE[f"schedule_{seed}_launch_s"], rtol=0,
                               atol=1e-6)
    c = verify_takeoff(plan)
    closest, i, j, when = REFERENCE[f"verify_{seed}"]
    assert c.closest_m == pytest.approx(closest, rel=RTOL)
    assert c.closest_m >= THRESHOLD
    assert list(c.closest_pair) == [int(i), int(j)]
    assert c.closest_time_s == pytest.approx(when, abs=1e-6)
