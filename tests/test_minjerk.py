"""The minjerkpolytraj equivalent, proven against the authors' dataset and first principles."""
import numpy as np
import pytest
from scipy.integrate import quad

from uavstudy import InputError
from uavstudy.data.minjerk import (jerk_cost, minimum_jerk_basis, minimum_jerk_pp_coefs,
                                   minimum_jerk_trajectory, rest_to_rest_quintic)


def _authors_waypoints(m):
    return np.stack([m["X_input"], m["Y_input"], m["Z_input"]], axis=-1)


def test_reproduces_authors_positions_to_1e8(authors_mat):
    m = authors_mat
    q, t = minimum_jerk_trajectory(_authors_waypoints(m), m["tpts"].ravel(), m["tsamples"].size)
    ref = np.stack([m["X"].T, m["Y"].T, m["Z"].T], axis=-1)
    assert q.shape == ref.shape == (500, 201, 3)
    np.testing.assert_array_equal(t, m["tsamples"].ravel().astype(float))
    assert np.abs(q - ref).max() < 1e-8


def test_reproduces_authors_pp_struct_and_derivatives(authors_mat):
    m = authors_mat
    wp = _authors_waypoints(m)[-1]  # the file keeps the last UAV's pp, q, qd, qdd, qddd
    coefs = minimum_jerk_pp_coefs(wp, m["tpts"].ravel())
    np.testing.assert_allclose(coefs, m["pp"]["coefs"][0, 0], rtol=0, atol=1e-9)
    for d, name in enumerate(("q", "qd", "qdd", "qddd")):
        got, _ = minimum_jerk_trajectory(wp, m["tpts"].ravel(), 201, derivative=d)
        np.testing.assert_allclose(got.T, m[name], rtol=0, atol=1e-9)


def _piece_jerk_cost(coefs_desc, T):
    """Integral of squared jerk of one piece, by quadrature."""
    p = np.poly1d(coefs_desc).deriv(3)
    return quad(lambda t: p(t) ** 2, 0, T, limit=200)[0]


def test_interior_states_minimise_integrated_squared_jerk(rng):
    # Perturbing the free interior velocity / acceleration / jerk can only raise the cost.
    tp = np.array([0.0, 3.0, 7.0, 10.0])
    wp = rng.uniform(-5, 5, size=(4, 1))
    B = {d: minimum_jerk_basis(tp, tp, d) @ wp for d in range(4)}
    coefs = minimum_jerk_pp_coefs(wp, tp)

    def cost(c):
        return sum(_piece_jerk_cost(c[s], tp[s + 1] - tp[s]) for s in range(3))

    best = cost(coefs)
    # Build the Hermite pieces of a perturbed interior state with numpy's polynomial fit.
    for trial in range(5):
        states = np.array([[B[d][w, 0] for d in range(4)] for w in range(4)])
        states[1:3, 1:] += rng.normal(scale=0.05, size=(2, 3))
        pert = []
        for s in range(3):
            T = tp[s + 1] - tp[s]
            A = np.zeros((8, 8))
            for d in range(4):
                for k in range(d, 8):
                    fall = np.prod(np.arange(k - d + 1, k + 1)) if d else 1.0
                    A[d, k] = fall * (0.0 ** (k - d))
                    A[4 + d, k] = fall * T ** (k - d)
            c = np.linalg.solve(A, np.concatenate([states[s], states[s + 1]]))
            pert.append(c[::-1])
        assert cost(np.array(pert)) > best


def test_boundary_conditions_and_continuity(rng):
    tp = [0.0, 100.0, 200.0]
    wp = rng.uniform(0, 300, size=(3, 3))
    for d in (1, 2, 3):
        q, _ = minimum_jerk_trajectory(wp, tp, 201, derivative=d)
        np.testing.assert_allclose(q[[0, -1]], 0.0, atol=1e-12)
    # Derivatives up to jerk are continuous at the interior waypoint.
    eps = 1e-6
    for d in range(4):
        left = minimum_jerk_basis(tp, [100 - eps], d) @ wp
        right = minimum_jerk_basis(tp, [100 + eps], d) @ wp
        np.testing.assert_allclose(left, right, atol=1e-6 * max(1.0, np.abs(left).max()))


def test_derivative_basis_matches_finite_differences(rng):
    tp = [0.0, 100.0, 200.0]
    wp = rng.uniform(0, 300, size=(3, 2))
    t = np.linspace(1, 199, 37)
    h = 1e-3
    for d in (1, 2, 3):
        f = lambda s: minimum_jerk_basis(tp, s, d - 1) @ wp  # noqa: E731
        fd = (f(t + h) - f(t - h)) / (2 * h)
        exact = minimum_jerk_basis(tp, t, d) @ wp
        np.testing.assert_allclose(exact, fd, rtol=0, atol=1e-5 * np.abs(exact).max())


def test_two_waypoints_is_the_single_degree7_rest_to_rest_polynomial():
    q, t = minimum_jerk_trajectory([[0.0], [1.0]], [0.0, 1.0], 11)
    s = t
    expected = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7  # rest-to-rest septic
    np.testing.assert_allclose(q[:, 0], expected, atol=1e-13)


@pytest.mark.parametrize("kwargs, message", [
    (dict(waypoints=[[0, 0], [1, 1]], time_points=[0, 1, 2], n_samples=5), "waypoints must have shape"),
    (dict(waypoints=[[0], [np.nan], [1]], time_points=[0, 1, 2], n_samples=5), "finite"),
    (dict(waypoints=[[0], [1], [2]], time_points=[0, 2, 1], n_samples=5), "strictly increasing"),
    (dict(waypoints=[[0], [1], [2]], time_points=[0, 1, 2], n_samples=1), "n_samples"),
])
def test_bad_input_is_one_clear_line(kwargs, message):
    with pytest.raises(InputError, match=message) as info:
        minimum_jerk_trajectory(**kwargs)
    assert "\n" not in str(info.value)


# --- the classic quintic and the jerk cost -------------------------------------------------

def _quintic_by_conditions(x0, x1, T):
    """The quintic with x(0) = x0, x(T) = x1 and zero velocity and acceleration at both ends,
    solved from its six boundary conditions (descending powers of local time)."""
    rows = []
    for t in (0.0, T):
        rows.append([t**k for k in range(5, -1, -1)])
        rows.append([k * t ** (k - 1) if k else 0.0 for k in range(5, -1, -1)])
        rows.append([k * (k - 1) * t ** (k - 2) if k > 1 else 0.0 for k in range(5, -1, -1)])
    return np.linalg.solve(np.array(rows), [x0, 0, 0, x1, 0, 0])


def test_quintic_solves_its_boundary_conditions_on_every_segment(rng):
    tp = np.array([0.0, 30.0, 100.0, 160.0])
    wp = rng.uniform(-50, 50, size=(4, 2))
    n = 161
    for d in range(4):
        got, t = rest_to_rest_quintic(wp, tp, n, derivative=d)
        for s in range(3):
            inside = (t >= tp[s]) & (t < tp[s + 1]) if s < 2 else (t >= tp[s])
            for axis in range(2):
                c = np.poly1d(_quintic_by_conditions(wp[s, axis], wp[s + 1, axis],
                                                     tp[s + 1] - tp[s])).deriv(d)
                np.testing.assert_allclose(got[inside, axis], c(t[inside] - tp[s]),
                                           rtol=1e-9, atol=1e-9)
    v, t = rest_to_rest_quintic(wp, tp, n, derivative=1)
    a, _ = rest_to_rest_quintic(wp, tp, n, derivative=2)
    at_waypoints = np.isin(t, tp)
    assert at_waypoints.sum() == 4
    np.testing.assert_allclose(v[at_waypoints], 0.0, atol=1e-12)
    np.testing.assert_allclose(a[at_waypoints], 0.0, atol=1e-12)


def test_quintic_jerk_is_not_zero_at_the_ends():
    j, _ = rest_to_rest_quintic([[0.0], [2.0]], [0.0, 10.0], 3, derivative=3)
    assert j[0, 0] == pytest.approx(60 * 2.0 / 10.0**3)  # 60 (Delta x) / T^3


def test_quintic_accepts_a_swarm_and_matches_one_uav_at_a_time(rng):
    wp = rng.uniform(0, 300, size=(5, 3, 3))
    many, _ = rest_to_rest_quintic(wp, [0, 100, 200], 201)
    one, _ = rest_to_rest_quintic(wp[3], [0, 100, 200], 201)
    assert many.shape == (5, 201, 3)
    np.testing.assert_array_equal(many[3], one)


def test_jerk_cost_matches_quadrature_for_both_curves(rng):
    tp = np.array([0.0, 3.0, 7.0, 10.0])
    wp = rng.uniform(-5, 5, size=(4, 2))
    coefs = minimum_jerk_pp_coefs(wp, tp)  # rows: segment * dim + axis
    for axis in range(2):
        by_quad = sum(_piece_jerk_cost(coefs[s * 2 + axis], tp[s + 1] - tp[s])
                      for s in range(3))
        assert jerk_cost(wp, tp)[axis] == pytest.approx(by_quad, rel=1e-9)
        quintic = sum(quad(lambda t, s=s: np.poly1d(_quintic_by_conditions(
            wp[s, axis], wp[s + 1, axis], tp[s + 1] - tp[s])).deriv(3)(t) ** 2,
            0, tp[s + 1] - tp[s])[0] for s in range(3))
        assert jerk_cost(wp, tp, curve="quintic")[axis] == pytest.approx(quintic, rel=1e-9)


def test_jerk_cost_of_a_swarm_is_per_uav(rng):
    wp = rng.uniform(0, 300, size=(4, 3, 3))
    both = jerk_cost(wp, [0, 100, 200])
    assert both.shape == (4, 3)
    np.testing.assert_allclose(both[2], jerk_cost(wp[2], [0, 100, 200]), rtol=1e-12)


def test_on_one_segment_the_quintic_has_less_jerk_than_the_septic():
    # Flash and Hogan's quintic is the minimum over all rest-to-rest curves; MATLAB's
    # degree-7 piece also fixes the end jerk at 0, which costs 1120 / 720 times as much.
    ratio = jerk_cost([[0.0], [3.0]], [0, 2]) / jerk_cost([[0.0], [3.0]], [0, 2], "quintic")
    assert ratio[0] == pytest.approx(1120 / 720, rel=1e-9)


def test_jerk_cost_bad_input_is_one_line():
    with pytest.raises(InputError, match="unknown curve 'snap'; valid: minjerk, quintic"):
        jerk_cost([[0.0], [1.0]], [0, 1], curve="snap")
    with pytest.raises(InputError, match="waypoints must have shape"):
        rest_to_rest_quintic([[0.0], [1.0]], [0, 1, 2], 5)
