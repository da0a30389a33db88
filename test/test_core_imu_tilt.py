"""The body tilt from IMU samples: mounting (scipy's rotations as oracle), timing, refusals."""
from fhmm_ros.core.engine import Rejected
from fhmm_ros.core.imu_tilt import ImuTilt, NO_IMU, rotation_of_rpy
from fhmm_ros.core.tilt import up_of_quaternion
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

UPRIGHT = (0.0, 0.0, 0.0, 1.0)


def test_rpy_is_the_urdf_fixed_axis_order():
    rng = np.random.default_rng(1)
    for rpy in rng.uniform(-3, 3, size=(10, 3)):
        np.testing.assert_allclose(rotation_of_rpy(*rpy),
                                   Rotation.from_euler('xyz', rpy).as_matrix(), atol=1e-12)


def test_up_of_a_quaternion_is_world_up_in_that_frame():
    rng = np.random.default_rng(2)
    for q in rng.normal(size=(10, 4)):
        R = Rotation.from_quat(q).as_matrix()
        np.testing.assert_allclose(up_of_quaternion(*q), R.T @ [0, 0, 1], atol=1e-12)


def test_a_mounted_imu_gives_the_base_tilt():
    """The base's orientation B, the IMU mounted at M in the base: the IMU reports B M."""
    rng = np.random.default_rng(3)
    for _ in range(10):
        rpy = rng.uniform(-np.pi, np.pi, 3)
        M = Rotation.from_euler('xyz', rpy)
        B = Rotation.from_quat(rng.normal(size=4))
        source = ImuTilt(mount_rpy=rpy)
        tilt = source.push(1.0, (B * M).as_quat())
        np.testing.assert_allclose(tilt, (B.as_matrix().T @ [0, 0, 1])[:2], atol=1e-12)
    lying = Rotation.from_euler('y', -90, degrees=True)           # on its back: x points up
    assert ImuTilt().push(0.0, lying.as_quat()) == pytest.approx([1.0, 0.0])


def test_a_joint_sample_gets_the_tilt_interpolated_at_its_stamp():
    source = ImuTilt(max_age_s=0.05)
    a = source.push(1.00, Rotation.from_euler('y', -30, degrees=True).as_quat())
    b = source.push(1.04, Rotation.from_euler('y', -60, degrees=True).as_quat())
    np.testing.assert_allclose(source.at(1.01), 0.75 * a + 0.25 * b, atol=1e-12)
    np.testing.assert_allclose(source.at(1.00), a, atol=1e-12)
    np.testing.assert_allclose(source.at(1.04), b, atol=1e-12)
    np.testing.assert_allclose(source.at(1.08), b, atol=1e-12)    # the newest, 40 ms old
    np.testing.assert_allclose(source.at(0.96), a, atol=1e-12)    # the oldest, 40 ms ahead
    for stamp in (1.10, 0.9):
        with pytest.raises(Rejected, match='no Imu sample within 0.05 s') as err:
            source.at(stamp)
        assert err.value.reason == NO_IMU
    with pytest.raises(Rejected, match='none received yet'):
        ImuTilt().at(1.0)


def test_bad_imu_messages_are_refused_by_reason_and_a_restart_is_accepted():
    source = ImuTilt(restart_s=1.0)
    cases = [((UPRIGHT, -1.0), 'imu_no_orientation'), (((0, 0, 0, 0), 0.0), 'imu_invalid'),
             (((np.nan, 0, 0, 1), 0.0), 'imu_invalid')]
    for (q, cov), reason in cases:
        with pytest.raises(Rejected) as err:
            source.push(5.0, q, cov)
        assert err.value.reason == reason
    with pytest.raises(Rejected) as err:
        source.push(float('nan'), UPRIGHT)
    assert err.value.reason == 'imu_invalid'
    assert not source.samples                      # nothing refused was kept
    source.push(5.0, UPRIGHT)
    for stamp in (5.0, 4.5):                      # not after the last, and not a restart
        with pytest.raises(Rejected) as err:
            source.push(stamp, UPRIGHT)
        assert err.value.reason == 'imu_stamp_not_increasing'
    source.push(1.0, UPRIGHT)                      # 4 s back: the source started over
    assert source.restarts == 1 and [s for s, _ in source.samples] == [1.0]
    with pytest.raises(Rejected):
        source.at(5.0)                             # the old samples are gone


@pytest.mark.parametrize('kwargs', [{'max_age_s': 0.0}, {'max_age_s': float('nan')},
                                    {'mount_rpy': (0.0, 1.0)}, {'mount_rpy': (0, 0, np.inf)}])
def test_bad_settings_are_refused(kwargs):
    with pytest.raises(ValueError):
        ImuTilt(**kwargs)


ANY = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=200, deadline=None, derandomize=True, database=None)
@given(st.lists(st.tuples(ANY, st.tuples(ANY, ANY, ANY, ANY), st.sampled_from([0.0, -1.0, 1e9])),
                max_size=30), st.lists(ANY, max_size=10))
def test_any_imu_input_gives_a_finite_tilt_or_a_refusal(messages, lookups):
    """Garbage in: every push and lookup returns finite unit-bounded tilt or raises Rejected."""
    source = ImuTilt(max_age_s=0.5)
    for stamp, q, cov in messages:
        try:
            tilt = source.push(stamp, q, cov)
        except Rejected:
            continue
        assert np.isfinite(tilt).all() and np.all(np.abs(tilt) <= 1 + 1e-9)
    assert all(np.isfinite(s) for s, _ in source.samples)
    for stamp in lookups:
        try:
            tilt = source.at(stamp)
        except Rejected as err:
            assert err.reason == NO_IMU
            continue
        assert np.isfinite(tilt).all() and np.all(np.abs(tilt) <= 1 + 1e-9)
