"""The closed-loop multirotor flight generator, against independent references."""
import json
import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
from scipy.spatial.transform import Rotation

from uavstudy import InputError, generate_swarm
from uavstudy.data import minimum_jerk_trajectory, sample_waypoints
from uavstudy.data.flight import (FLIGHT_DEFAULTS, GRAVITY, attitude_loop, body_z_axis,
                                  flight_parameters, simulate_flight, simulate_flight_history,
                                  thrust_loop, thrust_vector_command)

# Short missions keep the tests fast: 40 s instead of 200 s, routes scaled so that the
# ground speeds are those of the default dataset (peak about 3.8 m/s horizontally).
TP = np.array([0.0, 20.0, 40.0])
ST = np.arange(41.0)
QUIET = {"wind_gust": 0.0, "sensor_noise": 0.0}


def short_routes(n, seed):
    return sample_waypoints(n, np.random.default_rng(seed), start_range=(0, 10),
                            destination_range=(40, 60), altitude_range=(6, 8))


def linear_fit_rms(waypoints, positions):
    """RMS residual of the best affine map from the nine waypoint values to every position."""
    X = np.c_[waypoints.reshape(len(waypoints), -1), np.ones(len(waypoints))]
    Y = positions.reshape(len(positions), -1)
    coef, *_ = np.linalg.lstsq(X, Y, rcond=None)
    return float(np.sqrt(np.mean((Y - X @ coef) ** 2)))


def tilt(attitude):
    """Tilt of the body z axis from the vertical, radians; attitude (..., 2, n) roll, pitch."""
    return np.arccos(np.clip(np.cos(attitude[..., 0, :]) * np.cos(attitude[..., 1, :]), -1, 1))


# --- tracking and the take-off ------------------------------------------------------


def test_tracks_minjerk_reference_and_starts_at_rest_on_its_pad():
    # Default routes, 200 s, no wind or noise. Without acceleration feed-forward the P-P
    # cascade lags the reference by about |a_r| / (k_p k_v) (its quasi-static error); the
    # inner loops add a little, so we allow 1.5 times that, plus 1 mm.
    swarm = generate_swarm(6, seed=3)
    q, hist = simulate_flight_history(swarm.waypoints, swarm.time_points, swarm.times,
                                      np.random.default_rng(0), **QUIET)
    error = np.linalg.norm(q - swarm.positions, axis=-1).max(axis=1)
    acc, _ = minimum_jerk_trajectory(swarm.waypoints, swarm.time_points, 20001, derivative=2)
    p = flight_parameters()
    bound = 1.5 * np.linalg.norm(acc, axis=-1).max(axis=1) / (p["position_gain"] * p["velocity_gain"])
    assert np.all(error <= bound + 1e-3), (error, bound)
    assert error.max() < 0.1  # metres: these are flights of the same routes
    np.testing.assert_array_equal(q[:, 0], swarm.waypoints[:, 0])
    np.testing.assert_array_equal(hist["velocity"][0], 0.0)
    assert hist["grounded"][0].all()
    assert np.all(q[..., 2] >= 0.0)
    # it does fly: airborne in the middle, near the intermediate waypoint at t = 100 s
    assert not hist["grounded"][len(hist["time"]) // 2].any()
    np.testing.assert_allclose(q[:, 100], swarm.waypoints[:, 1], atol=0.1)


# --- the closed loop is not linear in the waypoints ---------------------------------


def test_flight_is_not_linear_in_the_waypoints_while_minjerk_is():
    wp = short_routes(30, 1)
    reference, _ = minimum_jerk_trajectory(wp, TP, ST.size)
    assert linear_fit_rms(wp, reference) < 1e-10  # minjerk: an exact linear map, to rounding
    # Defaults, no wind or noise: only the thrust-vector geometry (atan2, cos) and the
    # ground contact make it nonlinear; small, but 4 orders of magnitude above rounding.
    flown = simulate_flight(wp, TP, ST, np.random.default_rng(0), **QUIET)
    assert linear_fit_rms(wp, flown) > 1e-7
    # A speed limit below what the longer routes need: the saturation bends the map.
    limited = simulate_flight(wp, TP, ST, np.random.default_rng(0), max_horizontal_speed=2.2, **QUIET)
    assert linear_fit_rms(wp, limited) > 1e-2


# --- physics against independent references -----------------------------------------


@pytest.mark.parametrize("mass", [1.5, 4.0])
def test_hover_stays_put_with_thrust_balancing_gravity(mass):
    wp = np.array([[[3.0, -2.0, 12.0]] * 3, [[40.0, 7.0, 25.0]] * 3])  # airborne, told to stay
    q, hist = simulate_flight_history(wp, TP, ST, np.random.default_rng(0), mass=mass, **QUIET)
    np.testing.assert_allclose(q, np.broadcast_to(wp[:, :1], q.shape), rtol=0, atol=1e-9)
    np.testing.assert_allclose(hist["thrust"], mass * 9.81, rtol=1e-12)
    np.testing.assert_allclose(hist["attitude"], 0.0, atol=1e-12)


def test_uav_on_its_pad_stays_on_the_ground_even_in_gusts():
    wp = np.array([[[5.0, 6.0, 0.0]] * 3] * 3)
    q, hist = simulate_flight_history(wp, TP, ST, np.random.default_rng(4), wind_gust=2.0)
    assert hist["grounded"].all()
    np.testing.assert_array_equal(q, np.broadcast_to(wp[:, :1], q.shape))  # no noise on the pad


@pytest.mark.parametrize("damping", [0.6, 1.0, 2.5])
def test_attitude_loop_matches_the_analytic_second_order_step_response(damping):
    w, dt, n = 6.0, 0.02, 300
    Phi, Gamma = attitude_loop(w, damping, dt)
    x, got = np.zeros(2), []
    for _ in range(n):
        x = Phi @ x + Gamma * 1.0
        got.append(x[0])
    t = dt * np.arange(1, n + 1)
    if damping < 1:
        wd = w * math.sqrt(1 - damping**2)
        want = 1 - np.exp(-damping * w * t) * (np.cos(wd * t) + damping * w / wd * np.sin(wd * t))
    elif damping == 1:
        want = 1 - (1 + w * t) * np.exp(-w * t)
    else:
        s1, s2 = -w * (damping - math.sqrt(damping**2 - 1)), -w * (damping + math.sqrt(damping**2 - 1))
        want = 1 + (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s1 - s2)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_thrust_loop_matches_the_analytic_first_order_step_response():
    tau, dt = 0.1, 0.02
    a, b = thrust_loop(tau, dt)
    T, got = 0.0, []
    for _ in range(100):
        T = a * T + b * 1.0
        got.append(T)
    t = dt * np.arange(1, 101)
    np.testing.assert_allclose(got, 1 - np.exp(-t / tau), rtol=0, atol=1e-13)


def test_thrust_vector_geometry_against_scipy_rotations(rng):
    roll, pitch = rng.uniform(-0.5, 0.5, size=(2, 50))
    want = Rotation.from_euler("ZYX", np.c_[np.zeros(50), pitch, roll]).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(body_z_axis(roll, pitch).T, want, rtol=0, atol=1e-15)
    # Unsaturated demands: thrust along b3(roll_c, pitch_c) gives back the demand.
    f = np.vstack([rng.uniform(-2, 2, size=(2, 50)), rng.uniform(8, 12, size=50)])
    r, p, a = thrust_vector_command(f, math.radians(30), 2 * GRAVITY)
    np.testing.assert_allclose(a * body_z_axis(r, p), f, rtol=1e-12)
    # Saturated demands: the tilt is clipped to its limit, the vertical part kept.
    f = np.array([[30.0, 0.0, -5.0], [0.0, -30.0, 5.0], [9.81, 9.81, 9.81]])
    r, p, a = thrust_vector_command(f, math.radians(20), 2 * GRAVITY)
    np.testing.assert_allclose(tilt(np.stack([r, p])), math.radians(20), rtol=1e-12)
    np.testing.assert_allclose((a * body_z_axis(r, p))[2], 9.81, rtol=1e-12)


def test_halving_the_step_converges_at_first_order():
    wp = short_routes(5, 2)
    runs = [simulate_flight(wp, TP, ST, np.random.default_rng(0), time_step=h, **QUIET)
            for h in (0.04, 0.02, 0.01)]
    coarse, fine = np.abs(runs[0] - runs[1]).max(), np.abs(runs[1] - runs[2]).max()
    assert fine < 5e-3  # metres, from the default 0.02 s step to 0.01 s
    assert 1.6 < coarse / fine < 2.4  # the error halves with the step: first order


def test_gusts_have_the_stated_spread_and_correlation_time():
    wp = np.array([[[0.0, 0.0, 50.0]] * 3] * 100)
    _, hist = simulate_flight_history(wp, TP, ST, np.random.default_rng(5), wind_gust=0.8,
                                      gust_time_constant=2.0, sensor_noise=0.0)
    w = hist["wind"]  # (steps, 3, n)
    np.testing.assert_allclose(w.std(), 0.8, rtol=0.05)
    lag = int(round(2.0 / 0.02))
    corr = np.mean(w[lag:] * w[:-lag]) / np.mean(w * w)
    np.testing.assert_allclose(corr, math.exp(-1), atol=0.05)


def test_gust_driven_hover_error_matches_the_linearised_closed_loop():
    # Independent reference: the stationary covariance (Lyapunov equation) of the hover
    # dynamics linearised by hand, x'' = g theta - (c/m)(x' - w), the attitude loop driven
    # by theta_c = ((k_v + c/m) v_c - k_v x') / g with v_c = -k_p x, and the gust OU process.
    p = flight_parameters(wind_gust=1.0, sensor_noise=0.0)
    g, d = GRAVITY, p["drag_coefficient"] / p["mass"]
    kp, kv, w, z = p["position_gain"], p["velocity_gain"], p["attitude_frequency"], p["attitude_damping"]
    tau, sigma = p["gust_time_constant"], p["wind_gust"]
    A = np.zeros((5, 5))  # state: x, x', theta, theta', wind
    A[0, 1] = 1.0
    A[1, 1], A[1, 2], A[1, 4] = -d, g, d
    A[2, 3] = 1.0
    A[3] = [-w * w * (kv + d) * kp / g, -w * w * kv / g, -w * w, -2 * z * w, 0.0]
    A[4, 4] = -1.0 / tau
    Q = np.zeros((5, 5))
    Q[4, 4] = 2 * sigma**2 / tau
    predicted = math.sqrt(solve_continuous_lyapunov(A, -Q)[0, 0])
    wp = np.array([[[0.0, 0.0, 20.0]] * 3] * 200)
    _, hist = simulate_flight_history(wp, [0.0, 50.0, 100.0], np.arange(101.0),
                                      np.random.default_rng(9), **p)
    measured = hist["position"][500:, :2].std()  # horizontal, after a 10 s transient
    np.testing.assert_allclose(measured, predicted, rtol=0.08)


def test_sensor_noise_is_added_where_airborne_only():
    wp = short_routes(40, 6)
    clean = simulate_flight(wp, TP, ST, np.random.default_rng(0), **QUIET)
    noisy = simulate_flight(wp, TP, ST, np.random.default_rng(0), wind_gust=0.0, sensor_noise=0.05)
    np.testing.assert_array_equal(noisy[:, 0], wp[:, 0])  # on the pad at t = 0
    high = clean[..., 2] > 0.5  # well above the floor at altitude 0
    np.testing.assert_allclose((noisy - clean)[high].std(), 0.05, rtol=0.05)
    assert np.all(noisy[..., 2] >= 0.0)


# --- saturations at every step -------------------------------------------------------


def test_tilt_speed_and_thrust_limits_hold_at_every_step():
    limits = {"max_horizontal_speed": 2.0, "max_vertical_speed": 0.5, "max_tilt_deg": 8.0,
              "thrust_to_weight": 1.3, "wind_gust": 2.0, "sensor_noise": 0.05}
    _, hist = simulate_flight_history(short_routes(8, 7), TP, ST, np.random.default_rng(1), **limits)
    vc = hist["velocity_command"]
    h_speed, v_speed = np.hypot(vc[:, 0], vc[:, 1]), np.abs(vc[:, 2])
    commanded, flown = tilt(hist["attitude_command"]), tilt(hist["attitude"])
    max_tilt = math.radians(8.0)
    assert h_speed.max() <= 2.0 * (1 + 1e-12) and v_speed.max() <= 0.5 * (1 + 1e-12)
    assert commanded.max() <= max_tilt * (1 + 1e-12)
    # critically damped attitude loops: the flown tilt stays inside the limit too
    assert flown.max() <= max_tilt * (1 + 1e-9)
    t_max = 1.3 * 1.5 * GRAVITY
    assert hist["thrust_command"].max() <= t_max * (1 + 1e-12)
    assert hist["thrust"].max() <= t_max * (1 + 1e-12)
    # and the limits were reached, so the checks above could fail
    assert h_speed.max() > 2.0 * (1 - 1e-9) and v_speed.max() > 0.5 * (1 - 1e-9)
    assert commanded.max() > max_tilt * (1 - 1e-9)
    assert np.all(hist["position"][:, 2] >= 0.0)


# --- reproducibility and metadata ---------------------------------------------------


def test_same_seed_same_arrays_different_seed_different_gusts():
    wp = short_routes(4, 8)
    a = simulate_flight_history(wp, TP, ST, np.random.default_rng(11))
    b = simulate_flight_history(wp, TP, ST, np.random.default_rng(11))
    c = simulate_flight_history(wp, TP, ST, np.random.default_rng(12))
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1]["wind"], b[1]["wind"])
    assert np.abs(a[1]["wind"] - c[1]["wind"]).max() > 0.1
    assert np.abs(a[0] - c[0]).max() > 1e-3


def test_generate_swarm_records_every_flight_parameter():
    short = {"time_points": TP, "n_samples": ST.size}
    s1 = generate_swarm(3, seed=2, generator="flight", wind_gust=0.3, mass=2.0, **short)
    s2 = generate_swarm(3, seed=2, generator="flight", wind_gust=0.3, mass=2.0, **short)
    np.testing.assert_array_equal(s1.positions, s2.positions)
    recorded = s1.metadata["flight"]
    assert list(recorded) == list(FLIGHT_DEFAULTS)
    assert recorded == flight_parameters(wind_gust=0.3, mass=2.0)
    assert recorded["wind_gust"] == 0.3 and recorded["sensor_noise"] == FLIGHT_DEFAULTS["sensor_noise"]
    assert json.loads(json.dumps(recorded)) == recorded
    assert s1.metadata["generator"] == "flight"
    np.testing.assert_array_equal(s1.waypoints, generate_swarm(3, seed=2, **short).waypoints)


# --- bad input ------------------------------------------------------------------------


def _one_line(excinfo):
    message = str(excinfo.value)
    assert "\n" not in message and message
    return message


def test_unknown_parameter_lists_the_valid_ones():
    with pytest.raises(InputError) as e:
        flight_parameters(wind_gusts=0.1)
    assert "wind_gusts" in _one_line(e) and "wind_gust" in str(e.value).split("valid:")[1]
    with pytest.raises(InputError):
        generate_swarm(2, generator="flight", mass_kg=1.0)


@pytest.mark.parametrize("name, value, text", [
    ("sensor_noise", -0.01, "[0, 10]"),
    ("wind_gust", float("nan"), "[0, 20]"),
    ("time_step", 0.0, "(0, 0.1]"),
    ("max_tilt_deg", 75.0, "(0, 60]"),
    ("attitude_damping", 0.2, "[0.5, 10]"),
])
def test_out_of_range_value_names_the_range(name, value, text):
    with pytest.raises(InputError) as e:
        flight_parameters(**{name: value})
    assert name in _one_line(e) and text in str(e.value)


def test_too_little_thrust_to_climb_at_full_tilt():
    with pytest.raises(InputError) as e:
        flight_parameters(thrust_to_weight=1.2, max_tilt_deg=30)
    assert "thrust_to_weight" in _one_line(e)


def test_step_that_does_not_divide_the_sample_spacing():
    with pytest.raises(InputError) as e:
        simulate_flight(short_routes(2, 0), TP, ST, np.random.default_rng(0), time_step=0.03)
    assert "divide the sample spacing" in _one_line(e)


def test_nan_waypoints_and_bad_shapes():
    wp = short_routes(2, 0)
    wp[1, 1, 2] = np.nan
    with pytest.raises(InputError) as e:
        simulate_flight(wp, TP, ST, np.random.default_rng(0))
    assert "waypoints must be finite" in _one_line(e)
    with pytest.raises(InputError) as e:
        simulate_flight(np.zeros((2, 3, 2)), TP, ST, np.random.default_rng(0))
    assert "shape" in _one_line(e)
    with pytest.raises(InputError) as e:
        simulate_flight(short_routes(2, 0), TP, np.arange(50.0), np.random.default_rng(0))
    assert "sample_times" in _one_line(e)


# --- tracking a given sampled path -------------------------------------------------------
def test_the_polyline_reference_is_the_straight_segments():
    from uavstudy.data.flight import _polyline_reference

    rng = np.random.default_rng(3)
    pos = rng.normal(size=(4, 6, 3))
    t = np.array([0.0, 1.0, 2.5, 3.0, 4.0, 6.0])
    ref = _polyline_reference(pos, t)
    at = np.array([0.0, 0.25, 2.5, 2.75, 6.0])
    P, V = ref(at)
    assert P.shape == V.shape == (5, 3, 4)
    np.testing.assert_allclose(P[0], pos[:, 0].T)
    np.testing.assert_allclose(P[1], (0.75 * pos[:, 0] + 0.25 * pos[:, 1]).T)
    np.testing.assert_allclose(P[2], pos[:, 2].T)  # a sample: exactly on it
    np.testing.assert_allclose(P[3], (0.5 * pos[:, 2] + 0.5 * pos[:, 3]).T)
    np.testing.assert_allclose(P[4], pos[:, 5].T)
    np.testing.assert_allclose(V[1], ((pos[:, 1] - pos[:, 0]) / 1.0).T)
    np.testing.assert_allclose(V[2], ((pos[:, 3] - pos[:, 2]) / 0.5).T)  # the segment it starts
    np.testing.assert_allclose(V[4], ((pos[:, 5] - pos[:, 4]) / 2.0).T)  # the last one at the end


def test_a_sampled_minjerk_path_is_tracked_as_closely_as_its_waypoints():
    from uavstudy.data.flight import track_path

    swarm = generate_swarm(30, seed=2)
    t = swarm.times
    flown = track_path(swarm.positions, t, 0, wind_gust=0, sensor_noise=0)
    err = np.linalg.norm(flown - swarm.positions, axis=-1)
    assert err.max() < 0.05 and flown.shape == swarm.positions.shape
    np.testing.assert_array_equal(flown[:, 0], swarm.positions[:, 0])  # at rest on its pad
    # the same loop through the waypoints' smooth reference lands within centimetres
    wp = swarm.waypoints
    direct = simulate_flight(wp, swarm.time_points, t, 0, wind_gust=0, sensor_noise=0)
    assert np.abs(direct - flown).max() < 0.05


def test_a_step_too_steep_is_flown_within_the_limits_and_lags():
    from uavstudy.data.flight import track_path

    t = np.arange(41.0)
    path = np.zeros((1, 41, 3))
    path[0, :, 0] = 10.0 + t  # 1 m/s east
    path[0, 1:-1, 2] = 10.0
    path[0, 20, 2] = 16.0     # a 6 m spike for one sample
    flown = track_path(path, t, 0, wind_gust=0, sensor_noise=0, time_step=0.02)
    climb = np.diff(flown[0, :, 2]) / 1.0
    # the climb command is clipped at 2 m/s; the flown climb overshoots it by under 1 %
    assert 1.9 < climb.max() <= 2.0 * 1.01
    assert flown[0, 20, 2] < 13.0     # so the spike is not reached
    # gusts make every run different, the same seed the same run
    a = track_path(path, t, 5)
    assert np.array_equal(a, track_path(path, t, 5)) and not np.array_equal(a, flown)


def test_tracking_refuses_bad_input_in_one_line():
    from uavstudy.data.flight import track_path

    t = np.arange(5.0)
    with pytest.raises(InputError, match="positions must have shape"):
        track_path(np.zeros((2, 5)), t)
    with pytest.raises(InputError, match="times must hold 5"):
        track_path(np.zeros((2, 5, 3)), np.arange(4.0))
    with pytest.raises(InputError, match="time_step"):
        track_path(np.zeros((2, 5, 3)), t, sample_times=[0.0, 0.013])
    with pytest.raises(InputError, match="finite"):
        track_path(np.full((2, 5, 3), np.nan), t)
