"""
IK retargeting: FK and Jacobians against oracles, the solver against the robot's own poses.

Also the limits and the speed bound, and bad input.

Oracles: MuJoCo's mj_kinematics (robot FK), central differences (Jacobians), and targets made
by the robot's own FK from known joint angles (a reachable trajectory must be matched).
"""
import math

from fhmm_ros.mocap import AmcError, load_motion, MapError
from fhmm_ros.mocap.amc import read_amc
from fhmm_ros.mocap.asf import read_asf
from fhmm_ros.mocap.ik import human_directions, IKRetargeter, retarget_ik
from fhmm_ros.mocap.robot_fk import load_model, robot_tree
from fhmm_ros.mocap.segments import human_lengths, SEGMENTS
import mujoco
import numpy as np
import pytest
import tiny_mocap

FIXTURES = tiny_mocap.directory()


@pytest.fixture(scope='module')
def model():
    return load_model()


@pytest.fixture(scope='module')
def tree(model):
    return robot_tree(model)


@pytest.fixture(scope='module')
def skeleton():
    return read_asf(FIXTURES / 'tiny.asf')


@pytest.fixture(scope='module')
def solver(model):
    return IKRetargeter(model=model)


def test_own_fk_matches_mujoco_on_random_poses(model, tree):
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in tree.joint_names]
    qadr = model.jnt_qposadr[ids]
    poses = rng.uniform(-math.pi, math.pi, size=(50, 20))
    rot, pos = tree.forward(poses)
    for q, r, p in zip(poses, rot, pos):
        # the torso anywhere, turned anyhow: compare in its frame
        data.qpos[:] = model.qpos0
        data.qpos[:3] = rng.normal(size=3)
        quat = rng.normal(size=4)
        data.qpos[3:7] = quat / np.linalg.norm(quat)
        data.qpos[qadr] = q
        mujoco.mj_kinematics(model, data)
        torso = model.body('body_link').id
        r0 = data.xmat[torso].reshape(3, 3)
        bodies = list(tree.body_ids)
        mj_rot = r0.T @ data.xmat[bodies].reshape(-1, 3, 3)
        mj_pos = (data.xpos[bodies] - data.xpos[torso]) @ r0
        np.testing.assert_allclose(r, mj_rot, atol=1e-9)
        np.testing.assert_allclose(p, mj_pos, atol=1e-9)
    np.testing.assert_allclose(tree.rotations(poses), rot, atol=1e-12)


def test_fk_axes_agree_with_op3_yaml(tree):
    from fhmm_ros.mocap import load_robot
    rot, _ = tree.forward(np.zeros(20))
    np.testing.assert_allclose(tree.world_axes(rot), load_robot().axes, atol=1e-12)


def _problem(solver, skeleton):
    segs = solver.segments(skeleton)
    mix, human_mix, moved, _, _ = solver._setup(segs, human_lengths(skeleton))
    return segs, mix, human_mix, moved


def test_analytic_jacobian_matches_central_differences(solver, skeleton):
    segs, mix, _, moved = _problem(solver, skeleton)
    rng = np.random.default_rng(1)
    q = rng.uniform(-1.5, 1.5, size=(3, 20))
    target = rng.normal(size=(3, len(SEGMENTS), 3))
    target_pos = rng.normal(size=(3, 4, 3))
    _, jac, *_ = solver._residuals(q, target, target_pos, segs, mix, moved, q * 0, 0.3)
    h = 1e-6
    for j in range(20):
        dq = np.zeros(20)
        dq[j] = h
        up, *_ = solver._residuals(q + dq, target, target_pos, segs, mix, moved, q * 0, 0.3)
        down, *_ = solver._residuals(q - dq, target, target_pos, segs, mix, moved, q * 0, 0.3)
        np.testing.assert_allclose(jac[:, :, j], (up - down) / (2 * h), atol=1e-7)


def _robot_directions(solver, skeleton, poses):
    """Return {segment: (T, 3)}: the directions the robot itself has at `poses`."""
    segs = solver.segments(skeleton)
    rot = solver.tree.rotations(poses)
    v = np.einsum('tsab,sb->tsa', rot[:, segs.joints], segs.vectors)
    return {s.name: v[:, i] for i, s in enumerate(SEGMENTS)}


def _reachable_trajectory(robot, n=60, seed=2):
    """
    Smooth joint trajectories inside the limits (a few rad/s at 30 Hz), from mid-range.

    They start at the middle of every joint's range, where the arm has one solution within
    the limits: a pose reached by a pi turn of both shoulder joints is as good at one frame
    and only the future tells them apart, which no frame-by-frame solver can know.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 30.0
    middle = (robot.lower + robot.upper) / 2
    half = (robot.upper - robot.lower) / 2 * 0.6
    speed = rng.uniform(0.5, 2.0, 20) * rng.choice([-1, 1], 20)
    return middle + half * np.sin(speed * t[:, None])


def test_ik_matches_a_trajectory_the_robot_can_perform(model, skeleton):
    solver = IKRetargeter(model=model, hand_weight=0.0, ankle_weight=0.0)
    poses = _reachable_trajectory(solver.robot)
    targets = _robot_directions(solver, skeleton, poses)
    q = solver.solve(targets, skeleton, 30.0)
    reached = _robot_directions(solver, skeleton, q)
    for name in targets:
        cos = np.clip(np.einsum('ij,ij->i', reached[name], targets[name]), -1, 1)
        assert np.degrees(np.arccos(cos)).max() < 0.5, name
    assert solver.robot.within_limits(q).all()


def test_limits_and_speed_bound_hold_when_the_target_jumps(solver, skeleton):
    poses = _reachable_trajectory(solver.robot, n=20)
    poses[10:] = solver.robot.lower + 0.05       # every joint jumps far in one frame
    q = solver.solve(_robot_directions(solver, skeleton, poses), skeleton, 30.0)
    assert solver.robot.within_limits(q).all()
    assert np.abs(np.diff(q, axis=0)).max() <= 15.0 / 30.0 + 1e-12
    assert np.isfinite(q).all()


def test_chunked_solution_is_close_to_frame_by_frame(model, skeleton):
    one = IKRetargeter(model=model, chunk=1)
    poses = _reachable_trajectory(one.robot, n=40)
    four = IKRetargeter(model=model, chunk=4)
    targets = _robot_directions(one, skeleton, poses)
    a, b = one.solve(targets, skeleton, 30.0), four.solve(targets, skeleton, 30.0)
    assert np.abs(a - b).max() < 0.05


def test_knee_bend_of_the_tiny_take_is_found(skeleton, model):
    amc = read_amc(FIXTURES / 'tiny_still.amc', skeleton)
    solver = IKRetargeter(model=model, max_speed=100.0)     # the take bends at 20 rad/s
    q = retarget_ik(amc, 120.0, 120.0, solver)
    names = solver.robot.joint_names
    np.testing.assert_allclose(q[:, names.index('l_knee')], np.radians([0, 10, 20]), atol=1e-3)
    np.testing.assert_allclose(q[:, names.index('r_knee')], -np.radians([0, 10, 20]),
                               atol=1e-3)


def test_non_finite_target_is_rejected_naming_file_and_frame(solver, skeleton):
    targets = _robot_directions(solver, skeleton, np.zeros((5, 20)))
    targets['l_forearm'] = targets['l_forearm'].copy()
    targets['l_forearm'][3] = np.nan
    with pytest.raises(AmcError, match=r'take\.amc: frame 13: a segment direction is not'):
        solver.solve(targets, skeleton, 30.0, source='take.amc',
                     frame_numbers=np.arange(10, 15))


def test_skeleton_without_a_compared_bone_is_rejected(tmp_path):
    text = (FIXTURES / 'tiny.asf').read_text()
    text = text.replace('    upperneck head\n', '')
    start = text.index('     name head')
    begin, end = text.rindex('  begin', 0, start), text.index('  end', start) + len('  end\n')
    asf = tmp_path / 'nohead.asf'
    asf.write_text(text[:begin] + text[end:])
    amc = (FIXTURES / 'tiny_still.amc').read_text().replace('head 0 0 0\r\n', '')
    take = tmp_path / 'nohead_01.amc'
    take.write_text(amc.replace('upperneck 0 0 0\nhead 0 0 0\n', 'upperneck 0 0 0\n'))
    with pytest.raises(MapError, match=r"nohead\.asf: the skeleton lacks bones \['head'\]"):
        load_motion(take, skeleton=asf)


def test_zero_length_bone_is_rejected_naming_its_line(tmp_path):
    text = (FIXTURES / 'tiny.asf').read_text()
    start = text.index('     name lradius')
    line = text.index('length 2.5', start)
    asf = tmp_path / 'short.asf'
    asf.write_text(text[:line] + 'length 0' + text[line + len('length 2.5'):])
    take = tmp_path / 'short_01.amc'
    take.write_bytes((FIXTURES / 'tiny_still.amc').read_bytes())
    with pytest.raises(MapError, match=r"short\.asf:\d+: bone 'lradius' has no length"):
        load_motion(take, skeleton=asf)


def test_human_directions_agree_with_the_independent_human_fk(hdm05_root):
    from fhmm_ros.mocap.fidelity import human_segments
    from fhmm_ros.mocap.human_fk import HumanPose
    skeleton = read_asf(hdm05_root / 'asf' / 'HDM_dg.asf')
    amc = read_amc(next((hdm05_root / 'throwBasketball').glob('HDM_dg_*.amc')), skeleton)
    mine = human_directions(amc)
    theirs, _ = human_segments(HumanPose(amc))
    for name in mine:
        np.testing.assert_allclose(mine[name], theirs[name], atol=1e-9, err_msg=name)


def _resized_skeleton(text, factor_of):
    """Return ASF text with every bone's length times factor_of(bone name)."""
    out, bone = [], None
    for line in text.splitlines():
        words = line.split()
        if words[:1] == ['name']:
            bone = words[1]
        elif words[:1] == ['length'] and bone is not None:
            line = f'     length {float(words[1]) * factor_of(bone):.6f}'
        out.append(line)
    return '\n'.join(out) + '\n'


LEG_BONES = ('hipjoint', 'femur', 'tibia', 'foot', 'toes')


@pytest.mark.parametrize('factor_of', [
    lambda bone: 1.25,                                        # a taller performer
    lambda bone: 0.8,                                         # a shorter one
    lambda bone: 1.2 if bone.endswith(LEG_BONES) else 0.9,    # longer legs, shorter arms
], ids=['taller', 'shorter', 'long-legged'])
def test_the_angles_do_not_depend_on_the_performers_size(hdm05_root, tmp_path, factor_of):
    take = sorted((hdm05_root / 'squat1Reps').glob('HDM_bk_*.amc'))[0]
    original = hdm05_root / 'asf' / 'HDM_bk.asf'
    resized = tmp_path / 'HDM_bk.asf'
    resized.write_text(_resized_skeleton(original.read_text(), factor_of))
    other = read_asf(resized)
    base = read_asf(original)
    assert any(abs(other.bones[b].length - base.bones[b].length) > 0.1 for b in base.bones)
    want = load_motion(take, skeleton=base, cache=False, tilt=True)
    got = load_motion(take, skeleton=other, cache=False, tilt=True)
    np.testing.assert_allclose(got.positions, want.positions, atol=1e-9)
