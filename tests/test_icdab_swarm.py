"""The swarm object: its conflicts are a full detection's, bit for bit, found once; the
airborne view is a filter of them; altitude-only changes keep the horizontal candidates; the
close points equal a 3-D tree's; the safety parameters are held once and checked."""
import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import AssumptionWarning, generate_swarm
from uavstudy.icdab import (SafetyParams, Swarm, avoid_collisions, detect_collisions,
                            run_icdab)
from uavstudy.icdab.swarm import close_points


def _same(a, b):
    """Two reports hold the same events, distances, times and counts, bit for bit."""
    for name in ("pairs", "events", "partner_samples", "event_distances", "event_times"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert (a.threshold, a.time_model, a.time_unit, a.n_total) == (
        b.threshold, b.time_model, b.time_unit, b.n_total)


@pytest.fixture(scope="module")
def dense():
    # a small, crowded swarm: many close pairs in both time models
    return generate_swarm(120, seed=5, start_range=(10, 22), destination_range=(60, 72))


@pytest.mark.parametrize("model", ["samples", "linear"])
@pytest.mark.parametrize("air", [False, True])
@pytest.mark.parametrize("threshold", [None, 0.5, 2.5])
def test_conflicts_equal_a_brute_force_detection(dense, model, air, threshold):
    swarm = Swarm(dense, SafetyParams(threshold=threshold))
    got = swarm.conflicts(model, airborne_only=air)
    ref = detect_collisions(dense, threshold=swarm.threshold, method="brute", time_model=model,
                            airborne_only=air)
    _same(got, ref)
    assert got.n_pairs > 0
    assert swarm.conflicts(model, airborne_only=air) is got  # found once


def test_the_airborne_view_is_a_filter_not_a_second_detection(dense, monkeypatch):
    swarm = Swarm(dense)
    full = swarm.conflicts("linear")
    import uavstudy.icdab.swarm as module

    def refuse(*args, **kwargs):
        raise AssertionError("a second detection")

    monkeypatch.setattr(module, "_detect", refuse)
    monkeypatch.setattr(module._Horizontal, "intervals", refuse)
    air = swarm.conflicts("linear", airborne_only=True)
    k = full.events[:, 2]
    keep = (k >= 1) & (k <= dense.n_samples - 3)
    np.testing.assert_array_equal(air.events, full.events[keep])
    assert air.n_events < full.n_events  # the pads' first and last intervals are gone


def test_a_bare_array_without_a_clock_reports_samples_and_warns_only_when_seconds_are_needed():
    p = np.zeros((2, 4, 3))
    p[1, :, 0] = 0.6
    swarm = Swarm(p)
    assert swarm.times is None and swarm.conflicts().time_unit == "samples"
    with pytest.warns(AssumptionWarning, match="1 s apart"):
        assert swarm.trajectories.times.tolist() == [0.0, 1.0, 2.0, 3.0]
    timed = Swarm(p, times=[0.0, 2.0, 4.0, 6.0])
    assert timed.conflicts().time_unit == "s" and timed.conflicts().closest_times[0] == 0.0


@pytest.mark.parametrize("model", ["samples", "linear"])
def test_altitude_changes_keep_the_horizontal_candidates_and_the_answer(dense, model):
    swarm = Swarm(dense)
    swarm.conflicts(model)
    rng = np.random.default_rng(0)
    lifted = dense.positions.copy()
    movers = rng.choice(dense.n_uavs, 40, replace=False)
    lifted[movers, 1:-1, 2] += rng.uniform(0.0, 3.0, (40, dense.n_samples - 2))
    after = swarm.with_positions(lifted)
    assert after._horizontal is swarm._horizontal  # the (x, y) candidates are shared
    _same(after.conflicts(model), detect_collisions(lifted, method="brute", time_model=model,
                                                    times=dense.times))
    moved = lifted.copy()
    moved[0, 5, 0] += 1e-9  # one horizontal change: a fresh start
    other = swarm.with_positions(moved)
    assert other._horizontal is not swarm._horizontal
    _same(other.conflicts(model), detect_collisions(moved, time_model=model, times=dense.times))


def test_avoidance_finds_the_swarm_after_it(dense):
    swarm = Swarm(dense)
    av = avoid_collisions(swarm)
    assert av.swarm._horizontal is swarm._horizontal  # the lift is vertical
    _same(av.remaining, detect_collisions(av.positions, time_model="samples",
                                          times=dense.times))
    np.testing.assert_array_equal(av.swarm.positions, av.positions)
    away = avoid_collisions(swarm, direction="away")
    assert away.swarm._horizontal is not swarm._horizontal  # a 3-D move starts afresh
    _same(away.remaining, detect_collisions(away.positions, time_model="samples",
                                            times=dense.times))


def test_the_close_points_equal_a_three_dimensional_tree(dense):
    swarm = Swarm(dense)
    lifted = dense.positions.copy()
    lifted[::3, 1:-1, 2] += 1.7
    for s, pos in ((swarm, dense.positions), (swarm.with_positions(lifted), lifted)):
        got = s.close_points()
        ref = close_points(pos, s.threshold)
        pairs = {(min(a, b), max(a, b)) for a, b in zip(
            (got[0] * 1000 + got[1]).tolist(), (got[2] * 1000 + got[3]).tolist())}
        ref_pairs = {(min(a, b), max(a, b)) for a, b in zip(
            (ref[0] * 1000 + ref[1]).tolist(), (ref[2] * 1000 + ref[3]).tolist())}
        assert pairs == ref_pairs and len(got[0]) == len(ref[0])
        assert s.close_points() is got


def test_a_new_safe_distance_keeps_what_the_threshold_fixes(dense):
    swarm = Swarm(dense)
    before = swarm.conflicts("samples")
    wider = swarm.with_safety(safe_distance=2.3)
    assert wider.safety.safe_distance == 2.3 and wider.safety.lift_height == 3.3
    assert wider.conflicts("samples") is before
    closer = swarm.with_safety(threshold=0.5)
    assert closer.conflicts("samples").n_pairs < before.n_pairs
    _same(closer.conflicts("samples"), detect_collisions(dense, threshold=0.5,
                                                         time_model="samples"))


def test_the_margin_is_added_to_the_threshold(dense):
    p = SafetyParams(margin=0.25)
    assert p.distance == 1.25 and SafetyParams(threshold=0.5, margin=0.5).distance == 1.0
    swarm = Swarm(dense, p)
    _same(swarm.conflicts(), detect_collisions(dense, threshold=1.25))
    r = run_icdab(swarm, verify=False)
    assert r.parameters["threshold"] == 1.25


@pytest.mark.parametrize("kwargs, match", [
    (dict(collision_radius=0), "collision_radius"),
    (dict(collision_radius=-1.0), "collision_radius"),
    (dict(safe_distance=0.0), "safe_distance"),
    (dict(safe_distance=float("nan")), "safe_distance"),
    (dict(threshold=0.0), "threshold"),
    (dict(margin=-0.1), "margin"),
])
def test_bad_safety_parameters_are_one_line(kwargs, match):
    with pytest.raises(InputError, match=match) as exc:
        SafetyParams(**kwargs)
    assert "\n" not in str(exc.value)


def test_bad_swarm_input_is_one_line():
    with pytest.raises(InputError, match="safety must be"):
        Swarm(np.zeros((2, 3, 3)), {"collision_radius": 0.5})
    with pytest.raises(InputError, match="data"):
        Swarm(np.zeros((2, 3)))
    with pytest.raises(InputError, match="positions must be an array of shape"):
        Swarm(np.zeros((2, 3, 3))).with_positions(np.zeros((2, 4, 3)))
    with pytest.raises(TypeError):  # the safety parameters are the Swarm's, not arguments
        run_icdab(Swarm(np.zeros((2, 3, 3))), 0.5, 0.5)


def test_the_paper_constants_are_written_once():
    import inspect
    import re
    from pathlib import Path

    import uavstudy

    root = Path(uavstudy.__file__).parent
    pattern = re.compile(r"(collision_radius|safe_distance)\s*:\s*float\s*=\s*0\.5")
    found = [f"{p.relative_to(root)}" for p in root.rglob("*.py")
             if pattern.search(p.read_text(encoding="utf-8"))]
    assert not found, found
    assert inspect.signature(SafetyParams).parameters["collision_radius"].default == 0.5
