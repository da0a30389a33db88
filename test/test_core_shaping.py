"""Shaping: limits by finite differences, rest at both ends, the QP against scipy, lead-ins."""
from fhmm_ros.core.shaping import (closest_within_limits, derivatives, finite_differences,
                                   lead_in, shape)
import numpy as np
import pytest

RATE = 30.0
LOWER, UPPER = np.array([-1.0, -2.0, -0.5]), np.array([1.0, 2.0, 2.5])
LIMITS = {'max_velocity': 6.0, 'max_acceleration': 30.0, 'max_jerk': 600.0}


def rough_path(n=60, seed=0):
    """Return steps, noise and excursions beyond the limits, as greedy generation can give."""
    rng = np.random.default_rng(seed)
    X = np.repeat(rng.uniform(-1.5, 2.5, (6, 3)), n // 6, axis=0)
    return X + rng.normal(0, 0.2, X.shape)


def assert_controller_accepts(s, limits=LIMITS):
    Q = s.positions
    V, A, J = finite_differences(Q, RATE)
    assert np.abs(V).max() <= 0.9 * limits['max_velocity'] + 1e-9
    assert np.abs(A).max() <= limits['max_acceleration'] + 1e-9
    assert np.abs(J).max() <= limits['max_jerk'] + 1e-9
    assert np.all(Q >= LOWER - 1e-12) and np.all(Q <= UPPER + 1e-12)
    np.testing.assert_array_equal(Q[0], Q[1])      # at rest over the first step
    np.testing.assert_array_equal(Q[-1], Q[-2])    # and over the last
    np.testing.assert_allclose(np.diff(s.times), 1 / RATE)


def test_a_rough_path_is_shaped_within_every_limit_in_its_own_duration():
    X = rough_path()
    s = shape(X, RATE, LOWER, UPPER, **LIMITS)
    assert_controller_accepts(s)
    assert len(s.positions) == len(X) and s.time_scale == 1.0


def test_velocities_and_accelerations_are_the_central_differences_zero_at_the_ends():
    s = shape(rough_path(seed=1), RATE, LOWER, UPPER, **LIMITS)
    Q, dt = s.positions, 1 / RATE
    np.testing.assert_allclose(s.velocities[1:-1], np.gradient(Q, dt, axis=0)[1:-1])
    np.testing.assert_allclose(s.accelerations[1:-1], (Q[2:] - 2 * Q[1:-1] + Q[:-2]) / dt ** 2)
    for arr in (s.velocities, s.accelerations):
        assert not arr[0].any() and not arr[-1].any()
    V, A = derivatives(Q, RATE)
    np.testing.assert_array_equal(V, s.velocities)


def test_a_slow_path_within_the_limits_is_kept():
    t = np.linspace(0, 1, 61)[:, None]
    X = 0.3 * (1 - np.cos(2 * np.pi * t)) * np.array([1.0, -1.0, 0.5])
    s = shape(X, RATE, LOWER, UPPER, **LIMITS)
    np.testing.assert_allclose(s.positions, X, atol=5e-3)   # bent only to rest at the ends
    np.testing.assert_allclose(s.positions[5:-5], X[5:-5], atol=1e-3)


def test_a_move_too_large_for_its_duration_is_made_smaller_not_slower():
    X = np.array([[0.0, 0.0, 0.0]] * 4 + [[0.9, 1.9, 2.4]] * 4)
    s = shape(X, RATE, LOWER, UPPER, **LIMITS)
    assert_controller_accepts(s)
    assert s.time_scale == 1.0 and len(s.positions) == len(X)
    move = s.positions[-1] - s.positions[0]
    assert np.all(move > 0) and np.all(move < [0.9, 1.9, 2.4])


def test_the_admm_solution_matches_a_general_constrained_solver():
    from scipy.optimize import minimize
    rng = np.random.default_rng(3)
    X = np.cumsum(rng.normal(0, 0.3, (10, 1)), axis=0)
    limits = np.array([5.0, 40.0, 900.0])
    lo, hi = np.array([-0.4]), np.array([0.6])
    Q, excess = closest_within_limits(X, RATE, lo, hi, limits, rho=1.0, n_iter=20000,
                                      tol=1e-9, dual_tol=1e-9)
    dt = 1 / RATE

    def diffs(q, k):
        return np.diff(q, k) / (limits[k - 1] * dt ** k)
    cons = [{'type': 'ineq', 'fun': lambda q, k=k: 1 - np.abs(diffs(q, k))} for k in (1, 2, 3)]
    cons.append({'type': 'eq', 'fun': lambda q: np.array([q[1] - q[0], q[-1] - q[-2]])})
    ref = minimize(lambda q: 0.5 * np.sum((q - X[:, 0]) ** 2), np.clip(X[:, 0], -0.4, 0.6),
                   jac=lambda q: q - X[:, 0], bounds=[(-0.4, 0.6)] * 10, constraints=cons,
                   method='SLSQP', options={'ftol': 1e-12, 'maxiter': 1000})
    assert ref.success
    assert excess < 1e-6
    np.testing.assert_allclose(Q[:, 0], ref.x, atol=1e-4)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match='finite'):
        shape(np.full((5, 3), np.nan), RATE, LOWER, UPPER)
    with pytest.raises(ValueError, match='positive'):
        shape(rough_path(), RATE, LOWER, UPPER, max_acceleration=0.0)


def test_a_single_pose_becomes_a_trajectory_at_rest():
    s = shape(np.array([[0.2, 0.3, 0.4]]), RATE, LOWER, UPPER)
    assert len(s.positions) >= 2 and not s.velocities.any()
    np.testing.assert_allclose(s.positions, [[0.2, 0.3, 0.4]] * len(s.positions))


def test_lead_in_is_a_minimum_jerk_move_within_the_limits():
    q0, q1 = np.array([0.0, 1.0, -0.3]), np.array([1.5, -1.0, 2.0])
    s = lead_in(q0, q1, RATE, min_duration=0.5, **LIMITS)
    np.testing.assert_array_equal(s.positions[0], q0)
    np.testing.assert_array_equal(s.positions[-1], q1)
    V, A, J = finite_differences(s.positions, RATE)
    assert np.abs(V).max() <= 0.9 * 6.0 and np.abs(A).max() <= 30.0 + 1e-9
    assert np.abs(J).max() <= 600.0 + 1e-9
    assert s.duration >= 0.5
    if len(s.times) % 2:     # the quintic passes the midpoint of the move halfway
        np.testing.assert_allclose(s.positions[len(s.times) // 2], (q0 + q1) / 2)
    assert not s.velocities[0].any() and not s.velocities[-1].any()


def test_lead_in_lasts_at_least_its_minimum_even_for_no_move():
    q = np.array([0.1, 0.2, 0.3])
    s = lead_in(q, q, RATE, min_duration=1.0)
    assert s.duration == pytest.approx(1.0)
    np.testing.assert_allclose(s.positions, np.tile(q, (len(s.times), 1)))
