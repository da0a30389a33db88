"""The trajectory sampler (joint_trajectory_controller contract) against hand computations."""
from fhmm_ros.sim.trajectory import REASONS, Refused, TrajectorySampler, validate
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

JOINTS = ('a', 'b')
LOWER, UPPER = np.array([-2.0, -2.0]), np.array([2.0, 2.0])


def plan(times, positions, velocities=None, accelerations=None, start=0.0, names=JOINTS):
    """Validate a trajectory given as arrays (N, J) in the order of names."""
    rows = [list(p) for p in positions]
    vel = None if velocities is None else [list(v) for v in velocities]
    acc = None if accelerations is None else [list(a) for a in accelerations]
    return validate(names, times, rows, JOINTS, LOWER, UPPER, velocities=vel,
                    accelerations=acc, start=start)


def test_linear_between_points_without_velocities():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([1.0, 2.0], [[1.0, -1.0], [0.0, 1.0]]), now=0.0)
    q, v = s.sample(0.5)               # from the hold pose (0, 0) to the first point
    np.testing.assert_allclose(q, [0.5, -0.5])
    np.testing.assert_allclose(v, [1.0, -1.0])
    q, v = s.sample(1.25)
    np.testing.assert_allclose(q, [0.75, -0.5])
    np.testing.assert_allclose(v, [-1.0, 2.0])


def test_hold_last_point_at_rest():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([0.5, 1.0], [[0.2, 0.3], [0.4, 0.5]]), now=0.0)
    s.sample(0.7)
    q, v = s.sample(5.0)
    np.testing.assert_allclose(q, [0.4, 0.5])
    np.testing.assert_allclose(v, [0.0, 0.0])
    assert not s.active


def test_cubic_reproduces_a_cubic_polynomial():
    # A Hermite spline through exact positions and slopes of a cubic is that cubic.
    def p(t):
        return 0.1 * t**3 - 0.4 * t**2 + 0.3 * t + 0.2

    def dp(t):
        return 0.3 * t**2 - 0.8 * t + 0.3
    times = np.array([0.0, 0.7, 1.5, 3.0])
    s = TrajectorySampler([p(0.0), -p(0.0)])
    s.submit(plan(times, np.c_[p(times), -p(times)], np.c_[dp(times), -dp(times)]), now=0.0)
    for t in np.linspace(0.0, 3.0, 31):
        q, v = s.sample(t)
        np.testing.assert_allclose(q, [p(t), -p(t)], atol=1e-12)
        np.testing.assert_allclose(v, [dp(t), -dp(t)], atol=1e-12)


def test_quintic_reproduces_a_quintic_polynomial():
    c = np.array([0.1, -0.2, 0.3, 0.05, -0.04, 0.01])

    def d(t, k):
        poly = np.polynomial.Polynomial(c).deriv(k) if k else np.polynomial.Polynomial(c)
        return poly(t)
    times = np.array([0.0, 1.0, 2.5])
    s = TrajectorySampler([d(0.0, 0), d(0.0, 0)])
    s.submit(plan(times, np.c_[d(times, 0), d(times, 0)], np.c_[d(times, 1), d(times, 1)],
                  np.c_[d(times, 2), d(times, 2)]), now=0.0)
    for t in np.linspace(0.0, 2.5, 26):
        q, v = s.sample(t)
        np.testing.assert_allclose(q, [d(t, 0)] * 2, atol=1e-12)
        np.testing.assert_allclose(v, [d(t, 1)] * 2, atol=1e-12)


def test_joint_order_of_the_message_is_mapped_to_the_robot():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([1.0], [[0.3, 0.7]], names=('b', 'a')), now=0.0)
    q, _ = s.sample(2.0)
    np.testing.assert_allclose(q, [0.7, 0.3])


def test_a_new_trajectory_replaces_the_old_from_its_start_time():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([2.0], [[1.0, 1.0]]), now=0.0)             # linear 0 -> 1 over [0, 2]
    s.sample(0.5)
    s.submit(plan([1.0], [[-1.0, -1.0]], start=1.0), now=0.5)  # takes over at t = 1
    q, _ = s.sample(0.9)
    np.testing.assert_allclose(q, [0.45, 0.45])              # still the first one
    q, v = s.sample(1.5)                  # from the old setpoint at t=1 (0.5) to -1 at t=2
    np.testing.assert_allclose(q, [-0.25, -0.25])
    np.testing.assert_allclose(v, [-1.5, -1.5])
    q, _ = s.sample(3.0)
    np.testing.assert_allclose(q, [-1.0, -1.0])


def test_a_later_submission_cancels_pending_ones_starting_after_it():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([1.0], [[1.0, 1.0]], start=5.0), now=0.0)
    s.submit(plan([1.0], [[0.5, 0.5]], start=2.0), now=0.0)
    q, _ = s.sample(10.0)
    np.testing.assert_allclose(q, [0.5, 0.5])


def test_first_point_at_zero_jumps_to_it():
    s = TrajectorySampler([0.0, 0.0])
    s.submit(plan([0.0, 1.0], [[0.4, 0.4], [0.6, 0.6]]), now=0.0)
    q, _ = s.sample(0.0)
    np.testing.assert_allclose(q, [0.4, 0.4])


def test_a_trajectory_that_ended_before_now_is_refused():
    s = TrajectorySampler([0.0, 0.0])
    with pytest.raises(Refused) as err:
        s.submit(plan([1.0], [[0.1, 0.1]], start=0.0), now=3.0)
    assert err.value.reason == 'ends_in_past'
    np.testing.assert_allclose(s.sample(3.0)[0], [0.0, 0.0])


@pytest.mark.parametrize('names, times, positions, velocities, reason', [
    ((), [1.0], [[]], None, 'empty'),
    (JOINTS, [], [], None, 'empty'),
    (('a', 'a'), [1.0], [[0, 0]], None, 'duplicate_joints'),
    (('a', 'b', 'c'), [1.0], [[0, 0, 0]], None, 'unknown_joints'),
    (('a',), [1.0], [[0]], None, 'missing_joints'),
    (JOINTS, [1.0], [[0]], None, 'size_mismatch'),
    (JOINTS, [1.0, 2.0], [[0, 0]], None, 'size_mismatch'),
    (JOINTS, [1.0], [[0, 0]], [[0]], 'size_mismatch'),
    (JOINTS, [1.0], [[0, float('nan')]], None, 'non_finite'),
    (JOINTS, [1.0], [[0, 0]], [[float('inf'), 0]], 'non_finite'),
    (JOINTS, [float('nan')], [[0, 0]], None, 'non_finite'),
    (JOINTS, [1.0, 1.0], [[0, 0], [0, 0]], None, 'bad_times'),
    (JOINTS, [2.0, 1.0], [[0, 0], [0, 0]], None, 'bad_times'),
    (JOINTS, [-1.0], [[0, 0]], None, 'bad_times'),
    (JOINTS, [1.0], [[0, 2.5]], None, 'beyond_limits'),
    (JOINTS, [1e6], [[0, 0]], None, 'too_large'),
    (JOINTS, [1.0], [[0, 0]], [[1e3, 0]], 'beyond_limits'),
])
def test_bad_trajectories_are_refused_with_their_reason(names, times, positions, velocities,
                                                        reason):
    with pytest.raises(Refused) as err:
        validate(names, times, positions, JOINTS, LOWER, UPPER, velocities=velocities)
    assert err.value.reason == reason


def test_too_many_points_are_refused():
    with pytest.raises(Refused) as err:
        validate(JOINTS, np.arange(1, 12), [[0, 0]] * 11, JOINTS, LOWER, UPPER, max_points=10)
    assert err.value.reason == 'too_large'


finite = st.floats(-3.0, 3.0)
anything = st.one_of(finite, st.just(float('nan')), st.just(float('inf')),
                     st.floats(-1e308, 1e308))


@settings(max_examples=300, deadline=None)
@given(names=st.one_of(st.just(['a', 'b']), st.just(['b', 'a']),
                       st.lists(st.sampled_from(['a', 'b', 'c', '']), max_size=4)),
       times=st.lists(anything, max_size=5),
       rows=st.lists(st.lists(anything, max_size=4), max_size=5),
       vel=st.one_of(st.none(), st.lists(st.lists(anything, max_size=4), max_size=5)))
def test_any_input_is_a_plan_or_a_refusal(names, times, rows, vel):
    try:
        p = validate(names, times, rows, JOINTS, LOWER, UPPER, velocities=vel)
    except Refused as exc:
        assert exc.reason in REASONS
        return
    s = TrajectorySampler([0.0, 0.0])
    s.submit(p, now=0.0)
    for t in (0.0, float(p.times[-1]) / 2, float(p.times[-1]) + 1.0):
        q, v = s.sample(t)
        assert np.isfinite(q).all() and np.isfinite(v).all()
        assert (q >= LOWER - 1e-6).all() and (q <= UPPER + 1e-6).all() or vel is not None
