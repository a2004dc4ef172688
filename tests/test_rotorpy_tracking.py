"""The tracking autopilot against RotorPy's SE(3) controller, and the cache of the record."""
import json

import numpy as np
import pytest

pytest.importorskip("rotorpy")

from uavstudy.takeoff.autopilot import smooth_reference  # noqa: E402
from uavstudy.takeoff.envelopes import envelope  # noqa: E402
from uavstudy.takeoff.rotorpy import (_Smooth, compare_tracking_with_rotorpy,  # noqa: E402
                                      fly_rotorpy_smooth)
from uavstudy.takeoff.tracked import fly_tracked  # noqa: E402


def _climb_and_cross(seconds=8):
    """Two UAVs climbing from the ground and crossing half a second apart, 1 s samples."""
    t = np.arange(seconds + 1.0)
    p = np.zeros((2, t.size, 3))
    p[:, :, 2] = np.interp(t, [0, 3, seconds], [0.0, 3.0, 3.0])
    p[0, :, 0] = np.interp(t, [0, 3, seconds], [0.0, 0.0, 4.0])
    p[1, :, 1] = np.interp(t, [0, 3, seconds], [-2.0, -2.0, 2.0])
    p[1, :, 0] = 2.0
    return np.array([0.0, 0.5]), p, t, np.full(2, float(seconds))


def test_the_flat_outputs_are_the_spline_and_its_jerk():
    _, p, t, flight = _climb_and_cross()
    ref = smooth_reference(p, t, flight)
    smooth = _Smooth(ref, 1)
    for tau in (0.3, 2.7, 5.55):
        out = smooth.update(tau)
        pos, vel, acc = (a[0] for a in ref.at(1, [tau]))
        np.testing.assert_array_equal(out["x"], pos)
        np.testing.assert_array_equal(out["x_ddot"], acc)
        h = 1e-6  # the jerk is the derivative of the acceleration (inside a piece)
        fd = (ref.at(1, [tau + h])[2][0] - ref.at(1, [tau - h])[2][0]) / (2 * h)
        np.testing.assert_allclose(out["x_dddot"], fd, atol=1e-5)
    assert not np.any(smooth.update(99.0)["x_dot"])


def test_rotorpy_holds_a_hover():
    p = np.zeros((1, 4, 3))
    p[0, :, 2] = 2.0
    ref = smooth_reference(p, np.arange(4.0), [3.0])
    track, _ = fly_rotorpy_smooth(ref, 0, 150)
    np.testing.assert_allclose(track, np.repeat(p[0, :1], 151, axis=0), atol=2e-3)


def test_both_fly_the_same_reference_through_the_same_wind():
    schedule = _climb_and_cross()
    # a steady wind from the north pushes RotorPy's controller (no integral) south, off its path
    air = envelope("calm", wind_speed_m_s=4.0, wind_from_deg=0.0)
    c = compare_tracking_with_rotorpy(schedule, [0, 1], air)
    assert c.envelope.startswith("custom without navigation error")
    ours = fly_tracked((np.round(schedule[0] / 0.02) * 0.02, *schedule[1:]), air, 0)
    np.testing.assert_allclose(c.tracking, ours.dense(), rtol=0, atol=1e-12)
    for k in range(2):  # each UAV's last second of flight, north
        flying = np.flatnonzero(np.isfinite(c.rotorpy[k, :, 1]))[-50:]
        moved = c.rotorpy[k, flying, 1] - c.tracking[k, flying, 1]
        assert np.all(moved < -0.02), moved.max()
    assert c.pairs_below_2r["tracking"] == c.pairs_below_2r["rotorpy"] == 1  # about 0.5 m
    assert abs(c.closest_m["tracking"] - c.closest_m["rotorpy"]) < 0.3
    assert set(json.loads(json.dumps(c.summary()))) >= {"tracking_error_max_m",
                                                        "rotorpy_error_max_m", "n_uavs"}


def test_the_cache_keeps_every_array(tmp_path):
    from uavstudy.studies.rotorpy_tracking import save_tracking_crosscheck

    schedule = _climb_and_cross(seconds=5)
    c = compare_tracking_with_rotorpy(schedule, [1], "calm")
    path = tmp_path / "cache.npz"
    save_tracking_crosscheck(path, {"launch-offsets": {"comparison": c,
                                                       "planned_launch_s": schedule[0][[1]],
                                                       "flight_s": schedule[3][[1]]}}, seed=4)
    with np.load(path) as z:
        assert int(z["seed"]) == 4 and z["cases"].tolist() == ["launch-offsets"]
        np.testing.assert_array_equal(z["launch-offsets/rotorpy"], c.rotorpy)
        assert json.loads(str(z["launch-offsets/summary"]))["n_uavs"] == 1
