"""The tracking autopilot and its flights through the air, against independent references."""
import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from uavstudy import InputError
from uavstudy.data import minimum_jerk_trajectory, sample_waypoints
from uavstudy.data.flight import track_path
from uavstudy.takeoff.air import NORMALS_PER_FIX, air_streams, gauss_markov
from uavstudy.takeoff.autopilot import (AUTOPILOT_DEFAULTS, autopilot_parameters,
                                        polyline_reference, smooth_reference)
from uavstudy.takeoff.envelopes import envelope
from uavstudy.takeoff.tracked import fly_tracked

H = 0.02
TP = [0.0, 20.0, 40.0]


def routes(n, seed):
    """Short minimum-jerk routes (40 s, 1 s samples) with the default dataset's speeds."""
    wp = sample_waypoints(n, np.random.default_rng(seed), start_range=(0, 10),
                          destination_range=(40, 60), altitude_range=(6, 8))
    pos, _ = minimum_jerk_trajectory(wp, TP, 41)
    return wp, pos, np.arange(41.0)


def hovers(n, altitude=20.0, seconds=200, spacing=10.0):
    p = np.zeros((n, seconds + 1, 3))
    p[:, :, 0] = spacing * np.arange(n)[:, None]
    p[:, :, 2] = altitude
    return p, np.arange(seconds + 1.0)


def test_with_the_polyline_and_no_integral_it_flies_chapter_1s_loop():
    # the same vehicle, the same outer loop: chapter 1's track_path at every 50 Hz step
    _, pos, t = routes(6, 3)
    flight = np.full(6, 40.0)
    ours = fly_tracked((np.zeros(6), pos, t, flight), "calm", 0,
                       reference=polyline_reference(pos, t, flight), velocity_integral_gain=0.0)
    steps = np.arange(2001) * H
    theirs = track_path(pos, t, 0, sample_times=steps, wind_gust=0, sensor_noise=0)
    np.testing.assert_allclose(ours.dense(), theirs, rtol=0, atol=1e-9)


def test_feed_forward_removes_the_lag_of_chapter_1s_autopilot():
    wp, pos, t = routes(6, 4)
    flight = np.full(6, 40.0)
    steps = np.arange(2001) * H
    truth, _ = minimum_jerk_trajectory(wp, TP, 2001)  # the paths' own polynomial
    ours = fly_tracked((np.zeros(6), pos, t, flight), "calm", 0).dense()
    chapter1 = track_path(pos, t, 0, sample_times=steps, wind_gust=0, sensor_noise=0)
    ours_err = np.linalg.norm(ours - truth, axis=-1).max()
    ch1_err = np.linalg.norm(chapter1 - truth, axis=-1).max()
    assert ours_err < ch1_err / 5, (ours_err, ch1_err)
    assert ours_err < 0.02  # metres, on routes accelerating at up to about 0.5 m/s^2


def test_the_spline_reference_is_the_minimum_jerk_polynomial():
    wp, pos, t = routes(4, 5)
    ref = smooth_reference(pos, t, np.full(4, 40.0))
    fine = np.linspace(0.0, 40.0, 801)
    truth = [minimum_jerk_trajectory(wp, TP, 801, derivative=d)[0] for d in range(3)]
    for i in range(4):
        got = ref.at(i, fine)
        # a clamped cubic through samples of a degree-7 polynomial, 1 s apart
        np.testing.assert_allclose(got[0], truth[0][i], atol=1e-4)
        np.testing.assert_allclose(got[1], truth[1][i], atol=1e-3)
        np.testing.assert_allclose(got[2], truth[2][i], atol=5e-3)
        np.testing.assert_array_equal(got[1][[0, -1]], 0.0)  # at rest at both ends


def test_a_flight_ending_between_samples_ends_on_its_interpolated_point():
    p, t = hovers(1, seconds=10)
    p[0, :, 0] = np.arange(11.0)  # 1 m/s east
    ref = smooth_reference(p, t, [4.5])
    pos, vel, acc = ref.at(0, [4.5, 9.0])
    np.testing.assert_allclose(pos, [[4.5, 0.0, 20.0]] * 2, atol=1e-12)
    assert np.all(vel == 0) and np.all(acc == 0)


def test_a_calm_hover_is_held_exactly():
    p, t = hovers(3, seconds=30)
    f = fly_tracked((np.zeros(3), p, t, np.full(3, 30.0)), "calm", 0)
    assert f.error_max_m.max() < 1e-9


def test_gusty_hover_error_matches_the_linearised_closed_loop_with_integral():
    # e'' = -K (e' + k_p e) + k_i I - (c/m) w, I' = -(k_p e + e'), K = k_v + c/m, w an OU gust
    a = autopilot_parameters()
    drag = a["drag_coefficient"] / a["mass"]
    K, kp, ki = a["velocity_gain"] + drag, a["position_gain"], a["velocity_integral_gain"]
    sig, tau = 0.5, 3.0
    A = np.array([[0.0, 1.0, 0.0, 0.0], [-K * kp, -K, ki, -drag], [-kp, -1.0, 0.0, 0.0],
                  [0.0, 0.0, 0.0, -1.0 / tau]])
    P = solve_continuous_lyapunov(A, -np.diag([0.0, 0.0, 0.0, 2 * sig ** 2 / tau]))
    predicted = math.sqrt(P[0, 0])
    p, t = hovers(150, seconds=400)
    env = envelope("default", nav_noise_m=0.0, gust_correlation=0.0)
    f = fly_tracked((np.zeros(150), p, t, np.full(150, 400.0)), env, 1)
    err = (f.dense() - np.repeat(p[:, :1], f.n_ticks, axis=1))[:, 1500:]
    measured = err.reshape(-1, 3).std(axis=0)
    # the inner loops' lag adds a few per cent; the 10 Hz gust grid takes away under 1 %
    np.testing.assert_allclose(measured, predicted, rtol=0.15)


def test_the_shared_gust_correlates_neighbours_as_stated():
    p, t = hovers(200, seconds=300, spacing=2.0)
    env = envelope("default", nav_noise_m=0.0)  # rho = 0.5
    f = fly_tracked((np.zeros(200), p, t, np.full(200, 300.0)), env, 2)
    err = (f.dense() - np.repeat(p[:, :1], f.n_ticks, axis=1))[:, 1000::25, 0]
    err -= err.mean(axis=1, keepdims=True)
    c = np.corrcoef(err)
    off = c[~np.eye(200, dtype=bool)]
    assert off.mean() == pytest.approx(0.5, abs=0.12)
    same = fly_tracked((np.zeros(3), p[:3], t, np.full(3, 300.0)),
                       envelope(env, gust_correlation=1.0), 2).dense()
    moved = same - np.repeat(p[:3, :1], same.shape[1], axis=1)
    np.testing.assert_allclose(moved[1], moved[0], atol=1e-12)  # one gust for all: one flight


def test_the_autopilot_flies_on_its_measured_position():
    # a bias that hardly drifts: the true position settles where the measured one is on the path
    seconds, n = 60, 4
    p, t = hovers(n, seconds=seconds)
    env = envelope("calm", nav_bias_m=0.3, nav_bias_time_constant_s=1e5)
    f = fly_tracked((np.zeros(n), p, t, np.full(n, float(seconds))), env, 5)
    streams, _ = air_streams(5, n)
    a_b = math.exp(-0.1 / 1e5)
    for i, g in enumerate(streams):
        g.standard_normal()  # the launch error's normal comes first
        rows = seconds * 10 + 2
        xi = g.standard_normal((rows, NORMALS_PER_FIX))
        bias = gauss_markov(xi[:, 6:9], 0.3, a_b)[seconds * 10]
        np.testing.assert_allclose(f.track(i)[-1], p[i, -1] - bias, atol=2e-3)
    assert f.error_max_m.min() > 0.1  # the true state is what is kept, bias and all


def test_launch_errors_are_drawn_from_each_uavs_stream():
    p, t = hovers(5, seconds=10)
    f = fly_tracked((np.arange(5.0), p, t, np.full(5, 10.0)), envelope("calm",
                                                                       launch_jitter_s=0.3), 8)
    streams, _ = air_streams(8, 5)
    commanded = np.arange(5.0) + 0.3 * np.array([g.standard_normal() for g in streams])
    np.testing.assert_allclose(f.commanded_launch_s, commanded, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(f.launch_s, np.ceil(commanded / H - 1e-9) * H)


def test_a_jittered_launch_keeps_the_reference_on_its_own_clock():
    # a launch between steps: the reference runs on the commanded clock, not a rounded one
    _, pos, t = routes(2, 6)
    flight = np.full(2, 40.0)
    a = fly_tracked((np.array([0.0, 0.0]), pos, t, flight), "calm", 0)
    b = fly_tracked((np.array([0.0, 0.013]), pos, t, flight), "calm", 0)
    np.testing.assert_array_equal(b.track(0), a.track(0))  # UAV 0 flies alone, as before
    assert b.launch_s[1] == pytest.approx(0.02)
    # b's UAV 1 is 0.007 s into its path at each of its steps: a's UAV 1 0.35 steps later
    steps = np.arange(len(b.track(1))) + 0.35
    later = np.stack([np.interp(steps, np.arange(len(a.track(1))), a.track(1)[:, c])
                      for c in range(3)], axis=-1)
    np.testing.assert_allclose(b.track(1)[:-1], later[:-1], atol=2e-4)
    # a clock rounded to the step would put it 0.007 s behind: centimetres at these speeds
    assert np.abs(b.track(1) - a.track(1)[:len(b.track(1))]).max() > 5e-3


def test_bad_parameters_get_one_line():
    with pytest.raises(InputError, match="belong to the envelope"):
        autopilot_parameters(wind_gust=0.5)
    with pytest.raises(InputError, match="velocity_integral_gain"):
        autopilot_parameters(velocity_integral_gain=-1)
    assert autopilot_parameters()["integral_limit"] == AUTOPILOT_DEFAULTS["integral_limit"]
    p, t = hovers(2, seconds=5)
    with pytest.raises(InputError, match="reference must be"):
        fly_tracked((np.zeros(2), p, t, np.full(2, 5.0)), "calm", 0,
                    reference=smooth_reference(p[:1], t, [5.0]))
