"""
Retargeting to the OP3: signs follow the URDF axes, the map is validated, time is regular.

The expected joint signs come from the OP3 URDF (see fhmm_ros/data/op3.yaml), not from the
code: e.g. the left knee flexes positive, the right negative; a left arm raised forward has
l_sho_pitch -90 deg and l_sho_roll +90 deg.
"""
import math

from fhmm_ros.mocap import load_map, load_motion, load_robot, MapError
from fhmm_ros.mocap.amc import read_amc
from fhmm_ros.mocap.asf import read_asf
from fhmm_ros.mocap.kinematics import axis_frame, axis_rotation, local_rotations
from fhmm_ros.mocap.retarget import retarget
from fhmm_ros.mocap.robot import data_path
from fhmm_ros.mocap.timebase import resample_regular, resample_times, unwrap
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
import tiny_mocap
import yaml

FIXTURES = tiny_mocap.directory()
OP3 = ('head_pan', 'head_tilt', 'l_sho_pitch', 'l_sho_roll', 'l_el', 'r_sho_pitch', 'r_sho_roll',
       'r_el', 'l_hip_yaw', 'l_hip_roll', 'l_hip_pitch', 'l_knee', 'l_ank_pitch', 'l_ank_roll',
       'r_hip_yaw', 'r_hip_roll', 'r_hip_pitch', 'r_knee', 'r_ank_pitch', 'r_ank_roll')


@pytest.fixture(scope='module')
def skeleton():
    return read_asf(FIXTURES / 'tiny.asf')


@pytest.fixture(scope='module')
def mapping():
    return load_map()


def write_take(path, skeleton, frames):
    """Write an .amc with one frame per dict {bone: values in degrees}; other DOFs zero."""
    lines = [':FULLY-SPECIFIED', ':DEGREES']
    for number, values in enumerate(frames, start=1):
        lines.append(str(number))
        for name, bone in skeleton.bones.items():
            if bone.dofs:
                row = values.get(name, [0.0] * len(bone.dofs))
                lines.append(name + ' ' + ' '.join(f'{v:.10g}' for v in row))
    path.write_text('\n'.join(lines) + '\n')
    return path


def pose(tmp_path, skeleton, mapping, **bones):
    """Return the OP3 angles in degrees, {joint: value}, of one pose of the tiny skeleton."""
    amc = read_amc(write_take(tmp_path / 'pose.amc', skeleton, [bones]), skeleton)
    angles = np.degrees(retarget(amc, mapping)[0])
    return dict(zip(mapping.robot.joint_names, angles))


def test_robot_has_the_op3_joints_in_order_with_limits_in_radians():
    robot = load_robot()
    assert robot.joint_names == OP3
    assert robot.lower.shape == robot.upper.shape == (20,)
    assert (robot.lower < 0).all() and (robot.upper > 0).all()
    assert robot.upper[robot.index('l_knee')] == pytest.approx(math.radians(148))
    assert np.all(np.abs(robot.upper) <= math.radians(179))


def test_clamp_keeps_positions_inside_the_limits():
    robot = load_robot()
    wild = np.full((3, 20), 10.0)
    wild[1] = -10.0
    clamped = robot.clamp(wild)
    assert robot.within_limits(clamped).all()
    np.testing.assert_array_equal(clamped[0], robot.upper)
    with pytest.raises(ValueError, match='20'):
        robot.clamp(np.zeros(19))


def test_rest_pose_of_a_straight_skeleton_is_the_robot_zero_pose(tmp_path, skeleton, mapping):
    angles = pose(tmp_path, skeleton, mapping)
    assert all(abs(v) < 1e-9 for v in angles.values())


@pytest.mark.parametrize('bones, expected', [
    ({'ltibia': [30]}, {'l_knee': 30}),
    ({'rtibia': [30]}, {'r_knee': -30}),
    ({'lfemur': [-40, 0, 0]}, {'l_hip_pitch': -40}),              # thigh forward
    ({'rfemur': [-40, 0, 0]}, {'r_hip_pitch': 40}),
    ({'lfemur': [0, 0, 10]}, {'l_hip_roll': -10, 'l_ank_roll': -10}),   # leg out, sole level
    ({'rfemur': [0, 0, -10]}, {'r_hip_roll': 10, 'r_ank_roll': 10}),
    ({'lfemur': [0, 15, 0]}, {'l_hip_yaw': -15}),                 # toes turned out
    ({'lfoot': [20, 0]}, {'l_ank_pitch': -20}),                   # toes down
    ({'rfoot': [20, 0]}, {'r_ank_pitch': 20}),
    ({'lradius': [45]}, {'l_el': -45}),                           # elbow bent
    ({'rradius': [45]}, {'r_el': 45}),
    ({'lhumerus': [0, 0, -90]}, {'l_sho_roll': 90}),              # left arm down
    ({'rhumerus': [0, 0, 90]}, {'r_sho_roll': -90}),              # right arm down
    ({'lhumerus': [0, -90, 0]}, {'l_sho_pitch': -90, 'l_sho_roll': 90}),   # arm forward
    ({'rhumerus': [0, 90, 0]}, {'r_sho_pitch': 90, 'r_sho_roll': -90}),
    ({'head': [0, 30, 0]}, {'head_pan': 30}),                     # looks left
    ({'head': [20, 0, 0]}, {'head_tilt': -20}),                   # looks down
])
def test_single_bone_rotation_moves_the_urdf_joint_with_the_urdf_sign(
        tmp_path, skeleton, mapping, bones, expected):
    angles = pose(tmp_path, skeleton, mapping, **bones)
    for joint, value in angles.items():
        assert value == pytest.approx(expected.get(joint, 0.0), abs=1e-7), joint


def test_shoulder_circle_is_unwrapped_into_one_continuous_turn(tmp_path, skeleton, mapping):
    # left arm circling in the sagittal plane: down, back, up, forward, down
    frames = [{'lhumerus': [0, a, -90]} for a in np.linspace(0, 360, 73)]
    amc = read_amc(write_take(tmp_path / 'circle.amc', skeleton, frames), skeleton)
    pitch = np.degrees(retarget(amc, mapping)[:, OP3.index('l_sho_pitch')])
    assert np.abs(np.diff(pitch)).max() < 10
    assert pitch[-1] - pitch[0] == pytest.approx(360, abs=1e-6)   # + swings the left arm back


def test_bone_axis_frame_turns_the_dof_axis():
    class Bone:
        dofs = ('rx',)
        axis = (0.0, 0.0, math.pi / 2)
        axis_order = 'XYZ'
    angles = np.radians([10.0, 50.0])
    expected = axis_rotation('y', angles)       # x turned 90 deg about z is y
    np.testing.assert_allclose(local_rotations(Bone, angles[:, None], 2), expected, atol=1e-12)
    np.testing.assert_allclose(axis_frame(Bone) @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def _map_file(tmp_path, edit):
    spec = yaml.safe_load(data_path('hdm05_to_op3.yaml').read_text())
    edit(spec)
    path = tmp_path / 'map.yaml'
    path.write_text(yaml.safe_dump(spec))
    return path


def test_map_must_fill_every_joint_exactly_once(tmp_path):
    path = _map_file(tmp_path, lambda spec: spec['groups'].pop())
    with pytest.raises(MapError, match="missing \\['r_ank_roll'\\]") as info:
        load_map(path)
    assert str(path) in str(info.value)


def test_map_rejects_unknown_methods_and_joints(tmp_path):
    def method(spec):
        spec['groups'][0]['method'] = 'magic'

    def joint(spec):
        spec['groups'][0]['joints'] = ['neck_twist', 'head_tilt']
    with pytest.raises(MapError, match='method must be one of'):
        load_map(_map_file(tmp_path, method))
    with pytest.raises(MapError, match="'neck_twist' is not a joint"):
        load_map(_map_file(tmp_path, joint))


def test_map_term_must_name_a_channel_or_an_earlier_joint(tmp_path):
    def edit(spec):
        spec['groups'][2]['terms'] = [['r_knee', 1]]     # r_knee is filled later
    with pytest.raises(MapError, match='neither a skeleton channel'):
        load_map(_map_file(tmp_path, edit))


def test_skeleton_without_a_mapped_bone_is_rejected(tmp_path, mapping):
    text = (FIXTURES / 'tiny.asf').read_text().replace('    lhumerus lradius\n', '')
    start = text.index('     name lradius')
    begin = text.rindex('  begin', 0, start)
    end = text.index('  end', start) + len('  end\n')
    asf = tmp_path / 'noradius.asf'
    asf.write_text(text[:begin] + text[end:])
    take = tmp_path / 'noradius_01.amc'
    write_take(take, read_asf(asf), [{}])
    with pytest.raises(MapError, match="needs bone 'lradius'"):
        load_motion(take, skeleton=asf, retarget='map')
    with pytest.raises(MapError, match="noradius.asf: the skeleton lacks bones .'lradius'."):
        load_motion(take, skeleton=asf)


def test_resampling_120_to_30_hz_picks_every_fourth_frame():
    frames = np.random.default_rng(0).normal(size=(121, 3))
    out = resample_regular(frames, 120.0, 30.0)
    np.testing.assert_array_equal(out, frames[::4])


def test_resampling_interpolates_linear_motion_exactly():
    t = np.arange(50) / 120.0
    frames = np.stack([2 * t, -t + 1], axis=1)
    out = resample_regular(frames, 120.0, 50.0)
    grid = np.arange(len(out)) / 50.0
    np.testing.assert_allclose(out, np.stack([2 * grid, -grid + 1], axis=1), atol=1e-12)
    assert grid[-1] <= t[-1] < grid[-1] + 1 / 50.0


def test_irregular_stamps_resample_linear_motion_exactly():
    rng = np.random.default_rng(1)
    times = np.cumsum(rng.uniform(0.01, 0.06, size=80))
    out = resample_times(times, 3 * times[:, None] - 1, 30.0)
    grid = times[0] + np.arange(len(out)) / 30.0
    np.testing.assert_allclose(out[:, 0], 3 * grid - 1, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=60))
def test_unwrap_leaves_no_jump_above_pi_and_keeps_angles(steps):
    truth = np.cumsum(steps)[:, None]
    wrapped = np.angle(np.exp(1j * truth))
    out = unwrap(wrapped)
    assert np.all(np.abs(np.diff(out, axis=0)) <= np.pi + 1e-9)
    np.testing.assert_allclose(np.exp(1j * out), np.exp(1j * truth), atol=1e-9)
    assert -np.pi <= out[0, 0] < np.pi
