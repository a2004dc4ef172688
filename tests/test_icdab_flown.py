"""The avoided paths as flown by the closed-loop model: tracking error and separation."""
import numpy as np
import pytest

from uavstudy.data import generate_swarm
from uavstudy.data.flight import track_path
from uavstudy.icdab import detect_collisions, run_icdab, verify_schedule
from uavstudy.icdab.flown import fly_schedule
from uavstudy.icdab import Swarm


@pytest.fixture(scope="module")
def runs():
    swarm = generate_swarm(60, seed=7, start_range=(10, 18), destination_range=(40, 48))
    return swarm, {pad: run_icdab(swarm, padding=pad) for pad in ("triangle", "smooth")}


def test_tracking_error_and_separation_are_what_they_say(runs):
    swarm, r = runs
    res = r["smooth"]
    f = fly_schedule(Swarm(res.avoidance.positions, times=swarm.times), res.batches,
                     res.schedule.delta, wind_gust=0, sensor_noise=0)
    flown = track_path(res.avoidance.positions, swarm.times, 0, wind_gust=0, sensor_noise=0)
    np.testing.assert_array_equal(f["flown"], flown)
    err = np.linalg.norm(flown - res.avoidance.positions, axis=-1)
    assert f["error_max_m"] == err.max() and f["error_rms_m"] == pytest.approx(
        np.sqrt(np.mean(err ** 2)))
    within = sum(detect_collisions(flown[b], method="brute", time_model="linear").n_pairs
                 for b in res.batches.batches)
    assert f["within_batch_pairs"] == within
    whole = verify_schedule(flown, res.batches, int(res.schedule.delta), time_model="linear",
                            method="brute")
    assert f["schedule_pairs"] == whole.n_pairs
    assert "continuous time" in f["checked"]


def test_the_smooth_padding_is_followed_and_the_triangle_is_not(runs):
    swarm, r = runs
    quiet = {"wind_gust": 0, "sensor_noise": 0}
    tri = fly_schedule(Swarm(r["triangle"].avoidance.positions, times=swarm.times),
                       r["triangle"].batches, None, **quiet)
    smooth = fly_schedule(Swarm(r["smooth"].avoidance.positions, times=swarm.times),
                          r["smooth"].batches, None, **quiet)
    assert smooth["error_max_m"] < 0.2 < 1.0 < tri["error_max_m"]
    assert tri["schedule_pairs"] is None
