"""
Every HDM05 take loads, and each class shows a fact of its motion on the OP3's joints.

Signs (OP3 URDF): left knee flexes +, right -; l_hip_pitch - and r_hip_pitch + swing the thigh
forward; l_sho_pitch - and r_sho_pitch + swing the arm forward; l_el - and r_el + bend the
elbow. The helpers below turn these into anatomical flexion, positive for both sides.
Facts were chosen by looking at the data and hold for every take of the class. They hold on
the default (IK) retargeting, except three that state what the human does with a joint the OP3
cannot copy within its limits; those are checked on the map retargeting (`map_dataset`), which
copies the human's channels: the elbow flexion (IK trades it against the shoulder, the OP3
elbow bending in another plane) and the full shoulder circle (beyond the +-179 deg pitch range).
"""
import time

from fhmm_ros.mocap import load_dataset
from fhmm_ros.mocap.amc import read_amc
from fhmm_ros.mocap.asf import read_asf
from fhmm_ros.mocap.dataset import find_skeleton
from fhmm_ros.mocap.retarget import load_map, retarget
import numpy as np
import pytest
from scipy.signal import find_peaks

CLASSES = {'depositFloorR': 18, 'elbowToKnee1RepsLelbowStart': 18, 'grabHighR': 16,
           'hopBothLegs1hops': 30, 'jogLeftCircle4StepsRstart': 10, 'kickLFront1Reps': 18,
           'lieDownFloor': 14, 'rotateArmsBothBackward1Reps': 10, 'sneak2StepsLStart': 9,
           'squat1Reps': 36, 'throwBasketball': 9}
LOAD = {}

pytestmark = pytest.mark.slow     # the module loads the whole dataset once (a few seconds)


@pytest.fixture(scope='module')
def dataset(hdm05_root):
    start = time.perf_counter()
    data = load_dataset(hdm05_root, rate=30.0)
    LOAD['seconds'] = time.perf_counter() - start
    return data


@pytest.fixture(scope='module')
def map_dataset(hdm05_root):
    return load_dataset(hdm05_root, rate=30.0, retarget='map')


def deg(motion, joint):
    return np.degrees(motion.positions[:, motion.joint_names.index(joint)])


def knee(motion, side):
    """Knee flexion in degrees, positive on both sides."""
    return deg(motion, 'l_knee') if side == 'l' else -deg(motion, 'r_knee')


def hip(motion, side):
    """Hip flexion (thigh forward) in degrees, positive on both sides."""
    return -deg(motion, 'l_hip_pitch') if side == 'l' else deg(motion, 'r_hip_pitch')


def arm(motion, side):
    """Shoulder forward swing in degrees, positive on both sides."""
    return -deg(motion, 'l_sho_pitch') if side == 'l' else deg(motion, 'r_sho_pitch')


def elbow(motion, side):
    """Elbow bend in degrees, positive on both sides."""
    return -deg(motion, 'l_el') if side == 'l' else deg(motion, 'r_el')


def test_every_take_of_every_class_loads(dataset):
    assert {label: len(motions) for label, motions in dataset.items()} == CLASSES
    # how long loading took is reported, not asserted: a shared machine's load decides it
    print(f'\nloaded {sum(CLASSES.values())} takes in {LOAD["seconds"]:.2f} s')


def test_takes_are_finite_regular_and_continuous(dataset):
    for motions in dataset.values():
        for m in motions:
            assert m.rate == 30.0 and m.positions.shape[1] == 20 and len(m) > 10
            assert np.isfinite(m.positions).all(), m.source
            assert np.abs(np.diff(m.positions, axis=0)).max() <= np.pi, m.source


def test_knee_angle_equals_the_tibia_channel(hdm05_root):
    # the euler split of femur->tibia must recover the one tibia DOF (a kinematics oracle)
    take = sorted((hdm05_root / 'squat1Reps').glob('*.amc'))[0]
    amc = read_amc(take, read_asf(find_skeleton(take)))
    angles = retarget(amc, load_map())
    names = load_map().robot.joint_names
    np.testing.assert_allclose(angles[:, names.index('l_knee')], amc.channel('ltibia', 'rx'),
                               atol=1e-9)
    np.testing.assert_allclose(angles[:, names.index('r_knee')], -amc.channel('rtibia', 'rx'),
                               atol=1e-9)


def test_squat_flexes_both_knees_beyond_60_degrees(dataset):
    for m in dataset['squat1Reps']:
        assert knee(m, 'l').max() > 60 and knee(m, 'r').max() > 60, m.source


def test_kick_left_front_moves_the_left_hip_more(dataset):
    for m in dataset['kickLFront1Reps']:
        assert np.ptp(hip(m, 'l')) > np.ptp(hip(m, 'r')), m.source
        assert hip(m, 'l').max() > 60 > hip(m, 'r').max(), m.source


def _peak_order(m):
    """Sides of the knee-flexion peaks in time order, e.g. 'RLRL'."""
    peaks = []
    for side in 'lr':
        found, _ = find_peaks(knee(m, side), height=60, prominence=30)
        peaks += [(i, side.upper()) for i in found]
    return ''.join(s for _, s in sorted(peaks))


def test_jog_alternates_the_knees_and_starts_right(dataset):
    for m in dataset['jogLeftCircle4StepsRstart']:
        order = _peak_order(m)
        assert len(order) >= 3 and 'LL' not in order and 'RR' not in order, (m.source, order)
        assert np.corrcoef(hip(m, 'l'), hip(m, 'r'))[0, 1] < -0.8, m.source
        right, left = (np.argmax(hip(m, s) > 25) for s in 'rl')
        assert right < left, m.source


def test_hop_on_both_legs_bends_the_knees_together(dataset):
    for m in dataset['hopBothLegs1hops']:
        assert knee(m, 'l').max() > 60 and knee(m, 'r').max() > 60, m.source
        assert np.corrcoef(knee(m, 'l'), knee(m, 'r'))[0, 1] > 0.4, m.source


def test_grab_high_right_raises_the_right_arm(dataset):
    for m in dataset['grabHighR']:
        assert np.ptp(arm(m, 'r')) > np.ptp(arm(m, 'l')) + 45, m.source
        assert arm(m, 'r').max() > 75, m.source


def test_deposit_floor_right_bends_down_and_reaches_with_the_right_arm(dataset):
    for m in dataset['depositFloorR']:
        assert hip(m, 'r').max() > 60 and hip(m, 'l').max() > 50, m.source
        assert knee(m, 'l').max() > 50 and knee(m, 'r').max() > 50, m.source
        assert arm(m, 'r').max() > 40, m.source


def test_elbow_to_knee_left_elbow_start_lifts_the_right_knee(dataset, map_dataset):
    for m in dataset['elbowToKnee1RepsLelbowStart']:
        assert hip(m, 'r').max() > 75 and hip(m, 'r').max() > hip(m, 'l').max() + 50, m.source
    for m in map_dataset['elbowToKnee1RepsLelbowStart']:
        assert elbow(m, 'l').max() > 70, m.source


def test_lie_down_folds_both_legs_deeply(dataset):
    for m in dataset['lieDownFloor']:
        assert knee(m, 'l').max() > 120 and knee(m, 'r').max() > 120, m.source
        assert hip(m, 'l').max() > 60 and hip(m, 'r').max() > 60, m.source
        assert m.duration > 3.0, m.source


def test_rotate_arms_backward_turns_both_shoulders_a_full_circle(dataset, map_dataset):
    for m in dataset['rotateArmsBothBackward1Reps']:
        for side in 'lr':
            # within its +-179 deg range IK swings the arm from down, through the front, to
            # straight up (the circle's way down behind the back is beyond the pitch limit)
            assert np.ptp(arm(m, side)) > 120 and arm(m, side).max() > 170, (m.source, side)
    # forward swing growing by a full turn: up in front, over the top, down behind (backward)
    for m in map_dataset['rotateArmsBothBackward1Reps']:
        for side in 'lr':
            swing = arm(m, side)
            assert swing[-1] - swing[0] > 300 and np.ptp(swing) > 300, (m.source, side)


def test_sneak_left_start_keeps_knees_bent_and_steps_left_first(dataset):
    for m in dataset['sneak2StepsLStart']:
        assert knee(m, 'l').min() > 15 and knee(m, 'r').min() > 15, m.source
        left, right = (np.argmax(hip(m, s) > 30) for s in 'lr')
        assert hip(m, 'l').max() > 30 and left < right, m.source


def test_throw_basketball_raises_both_arms_above_shoulder_height(dataset, map_dataset):
    for m in dataset['throwBasketball']:
        assert arm(m, 'l').max() > 75 and arm(m, 'r').max() > 75, m.source
    for m in map_dataset['throwBasketball']:
        assert elbow(m, 'l').max() > 80 and elbow(m, 'r').max() > 80, m.source
