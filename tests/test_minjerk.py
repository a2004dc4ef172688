"""The minjerkpolytraj equivalent, proven against the authors' dataset and first principles."""
import numpy as np
import pytest
from scipy.integrate import quad

from uavstudy import InputError
from uavstudy.data.minjerk import (minimum_jerk_basis, minimum_jerk_pp_coefs,
                                   minimum_jerk_trajectory)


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
