"""
The arm bound: the best pair of arm direction errors any retargeter can reach on the OP3.

Oracles: a brute-force 3-D grid over shoulder pitch, shoulder roll and elbow on the robot FK (no
closed-form elbow, no branch and bound), a multi-start SLSQP minimax on MuJoCo's own
mj_kinematics, arm poses made by MuJoCo at known angles (the robot copies them exactly), and
on HDM05 the IK retargeter, which must never beat the bound.
"""
import io

from fhmm_ros.mocap import arm_reach, fidelity
from fhmm_ros.mocap.asf import read_asf
from fhmm_ros.mocap.robot import load_robot
from fhmm_ros.mocap.robot_fk import robot_tree
from fhmm_ros.tools import retarget_check
import numpy as np
import pytest
from scipy.optimize import minimize
import tiny_mocap

FIXTURES = tiny_mocap.directory()


@pytest.fixture(scope='module')
def robot():
    return load_robot()


@pytest.fixture(scope='module')
def tree(robot):
    return robot_tree(robot=robot)


@pytest.fixture(scope='module')
def grids(tree, robot):
    return {s: arm_reach.arm_grid(s, tree=tree, robot=robot) for s in arm_reach.SIDES}


@pytest.fixture(scope='module')
def robot_fk():
    return fidelity.RobotFK()


@pytest.fixture(scope='module')
def skeleton():
    return read_asf(FIXTURES / 'tiny.asf')


def _random_directions(rng, n):
    x = rng.normal(size=(n, 3))
    return x / np.linalg.norm(x, axis=1, keepdims=True)


def _mujoco_arm(robot_fk, skeleton, side, q_arm):
    """Return MuJoCo's (upper arm, forearm) directions (T, 3) at arm angles q_arm (T, 3)."""
    q = np.zeros((len(q_arm), len(robot_fk.robot.joint_names)))
    q[:, arm_reach.arm_joints(robot_fk.robot.joint_names, side)] = q_arm
    directions, _ = robot_fk.segments(q, skeleton)
    return directions[side + '_upper_arm'], directions[side + '_forearm']


def _angle(a, b):
    return fidelity.angle_deg(np.atleast_2d(a), np.atleast_2d(b))


def _brute_force_3d(tree, robot, side, upper, forearm, step_deg):
    """Return min over a 3-D grid (step_deg) of max(upper error, forearm error), per target."""
    joints = arm_reach.arm_joints(tree.joint_names, side)
    roll_j, elbow_j = joints[1], joints[2]
    axes = [np.linspace(robot.lower[j], robot.upper[j],
                        int(np.ceil(np.degrees(robot.upper[j] - robot.lower[j]) / step_deg)) + 1)
            for j in joints]
    grid = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1).reshape(-1, 3)
    offset = tree.offsets[elbow_j] / np.linalg.norm(tree.offsets[elbow_j])
    best = np.full(len(upper), np.inf)
    for start in range(0, len(grid), 20000):
        q = np.zeros((len(grid[start:start + 20000]), len(tree.joint_names)))
        q[:, joints] = grid[start:start + 20000]
        rot = tree.rotations(q)
        cos_u = (rot[:, roll_j] @ offset) @ upper.T
        cos_f = (rot[:, elbow_j] @ offset) @ forearm.T
        worst = np.degrees(np.arccos(np.clip(np.minimum(cos_u, cos_f), -1, 1)))
        best = np.minimum(best, worst.min(axis=0))
    return best


def test_bound_agrees_with_a_brute_force_3d_grid_within_the_resolutions(tree, robot, grids):
    rng = np.random.default_rng(11)
    upper, forearm = _random_directions(rng, 6), _random_directions(rng, 6)
    # mix in human-like arms: upper arm down-ish, forearm forward (the plane the OP3 lacks)
    upper[:2] = [[0.1, 0.2, -1.0], [0.0, -0.1, -1.0]]
    forearm[:2] = [[1.0, 0.1, 0.0], [1.0, -0.2, 0.3]]
    upper, forearm = (x / np.linalg.norm(x, axis=1, keepdims=True) for x in (upper, forearm))
    step = 3.0
    for side in arm_reach.SIDES:
        bound = arm_reach.arm_bound(grids[side], upper, forearm)
        oracle = _brute_force_3d(tree, robot, side, upper, forearm, step)
        res = bound.resolution_deg
        # true <= bound <= true + res and true <= oracle <= true + 1.5 step
        assert np.all(oracle >= bound.minmax_deg - res - 1e-9), (side, oracle, bound.minmax_deg)
        assert np.all(oracle <= bound.minmax_deg + 1.5 * step + 1e-9), side
        assert np.ptp(bound.minmax_deg) > 10.0      # the targets are not all alike


def test_no_multistart_minimiser_on_mujoco_beats_the_bound(grids, robot_fk, skeleton, robot):
    rng = np.random.default_rng(5)
    side = 'l'
    upper, forearm = _random_directions(rng, 3), _random_directions(rng, 3)
    bound = arm_reach.arm_bound(grids[side], upper, forearm)
    joints = arm_reach.arm_joints(robot.joint_names, side)
    lo, hi = robot.lower[joints], robot.upper[joints]
    for t in range(len(upper)):
        def errors(q):
            u, f = _mujoco_arm(robot_fk, skeleton, side, q[None, :3])
            return np.array([_angle(u, upper[t])[0], _angle(f, forearm[t])[0]])
        # minimax as a smooth problem: min s subject to both errors <= s
        best = np.inf
        for start in rng.uniform(lo, hi, size=(12, 3)):
            x0 = np.append(start, errors(start).max())
            result = minimize(lambda x: x[3], x0, method='SLSQP',
                              bounds=list(zip(lo, hi)) + [(0, 180)],
                              constraints={'type': 'ineq', 'fun': lambda x: x[3] - errors(x)})
            best = min(best, errors(np.clip(result.x[:3], lo, hi)).max())
        assert best >= bound.minmax_deg[t] - bound.resolution_deg - 1e-6, t
        assert best <= bound.minmax_deg[t] + 2.0, t     # the minimiser finds the same optimum


def test_reported_angles_give_the_reported_errors_in_mujoco(grids, robot_fk, skeleton, robot):
    rng = np.random.default_rng(8)
    for side in arm_reach.SIDES:
        upper, forearm = _random_directions(rng, 20), _random_directions(rng, 20)
        bound = arm_reach.arm_bound(grids[side], upper, forearm)
        joints = arm_reach.arm_joints(robot.joint_names, side)
        assert np.all(bound.q >= robot.lower[joints]) and np.all(bound.q <= robot.upper[joints])
        u, f = _mujoco_arm(robot_fk, skeleton, side, bound.q)
        np.testing.assert_allclose(_angle(u, upper), bound.upper_deg, atol=1e-6)
        np.testing.assert_allclose(_angle(f, forearm), bound.forearm_deg, atol=1e-6)
        np.testing.assert_allclose(bound.minmax_deg, np.maximum(bound.upper_deg,
                                                                bound.forearm_deg))


def test_an_arm_pose_the_robot_takes_gets_a_bound_within_the_resolution(grids, robot_fk,
                                                                        skeleton, robot):
    rng = np.random.default_rng(2)
    for side in arm_reach.SIDES:
        joints = arm_reach.arm_joints(robot.joint_names, side)
        q = rng.uniform(robot.lower[joints], robot.upper[joints], size=(30, 3))
        upper, forearm = _mujoco_arm(robot_fk, skeleton, side, q)
        bound = arm_reach.arm_bound(grids[side], upper, forearm)
        assert np.all(bound.minmax_deg <= bound.resolution_deg + 1e-9), side
        assert not bound.blocked().any()


def test_free_joints_reach_what_the_limits_forbid(tree, robot, grids, robot_fk, skeleton):
    free = {s: arm_reach.arm_grid(s, tree=tree, robot=robot, unlimited=True)
            for s in arm_reach.SIDES}
    rng = np.random.default_rng(9)
    for side in arm_reach.SIDES:
        # an elbow bent beyond its 135 deg limit: only the free arm copies it
        q = np.array([[0.3, 0.2, 2.8], [-1.0, 0.5, -2.9]])
        upper, forearm = _mujoco_arm(robot_fk, skeleton, side, q)
        assert np.all(arm_reach.arm_bound(free[side], upper, forearm).minmax_deg <= 0.5)
        assert np.all(arm_reach.arm_bound(grids[side], upper, forearm).minmax_deg > 10.0)
        # more configurations never do worse, up to the two grids' resolutions
        upper, forearm = _random_directions(rng, 10), _random_directions(rng, 10)
        limited = arm_reach.arm_bound(grids[side], upper, forearm)
        unlimited = arm_reach.arm_bound(free[side], upper, forearm)
        assert np.all(unlimited.minmax_deg <= limited.minmax_deg + unlimited.resolution_deg)


def test_branch_and_bound_equals_the_dense_fine_grid(grids):
    rng = np.random.default_rng(4)
    upper, forearm = _random_directions(rng, 8), _random_directions(rng, 8)
    for side in arm_reach.SIDES:
        dense = arm_reach.grid_values(grids[side], upper, forearm).min(axis=0)
        bound = arm_reach.arm_bound(grids[side], upper, forearm, chunk=3)
        np.testing.assert_allclose(bound.minmax_deg, dense, atol=1e-9)


def test_resolution_follows_the_grid_step(tree, robot):
    coarse = arm_reach.arm_grid('r', step_deg=2.0, coarse=4, tree=tree, robot=robot)
    assert 1.9 <= coarse.resolution_deg <= 2.0
    assert coarse.coarse_resolution_deg == pytest.approx(4 * coarse.resolution_deg)
    pitch, roll = coarse.angles[:, 0], coarse.angles[:, 1]
    joints = arm_reach.arm_joints(robot.joint_names, 'r')
    assert pitch.min() == robot.lower[joints[0]] and pitch.max() == robot.upper[joints[0]]
    assert roll.min() == robot.lower[joints[1]] and roll.max() == robot.upper[joints[1]]


def test_bad_directions_are_rejected_with_the_argument_named(grids):
    with pytest.raises(ValueError, match='upper'):
        arm_reach.arm_bound(grids['l'], np.zeros((2, 3)), np.ones((2, 3)))
    with pytest.raises(ValueError, match='forearm'):
        arm_reach.arm_bound(grids['l'], np.ones((2, 3)), np.full((2, 3), np.nan))
    with pytest.raises(ValueError, match='shape'):
        arm_reach.arm_bound(grids['l'], np.ones((2, 2)), np.ones((2, 2)))
    with pytest.raises(ValueError, match='side'):
        arm_reach.arm_grid('x')


def test_p95_floor_is_what_two_segments_cannot_both_get_under():
    lower = np.arange(200, dtype=float)
    floor = arm_reach.infeasible_floor(lower)
    # the best two segments can do: each takes the blame alone on its own share of the largest
    # lower bounds and equals the bound everywhere else
    order = np.argsort(lower)[::-1]
    for split in range(0, 25):
        upper, forearm = lower.copy(), lower.copy()
        upper[order[:split]], forearm[order[split:2 * split]] = 0.0, 0.0
        best = max(np.percentile(upper, 95), np.percentile(forearm, 95))
        assert best >= floor
    upper, forearm = lower.copy(), lower.copy()
    n_top = 2 * (len(lower) - 1 - int(np.floor(0.95 * (len(lower) - 1))))
    upper[order[:n_top // 2]], forearm[order[n_top // 2:n_top]] = 0.0, 0.0
    assert max(np.percentile(upper, 95), np.percentile(forearm, 95)) <= floor + 1.0


@pytest.fixture(scope='module')
def bd_summary(hdm05_root):
    chosen = retarget_check.select_takes(hdm05_root, subset=True, performers=['bd'])
    assert len(chosen) == 11
    return retarget_check.check_arm_bound(chosen, 30.0, out=io.StringIO())


def test_ik_never_beats_the_bound_on_hdm05(bd_summary):
    for side, arm in bd_summary['arms'].items():
        assert arm['below_bound'] == 0, side
        assert arm['gap_p50'] >= 0.0 and arm['ik_p95'] >= arm['bound_p95'] - 0.5, side


def test_the_arm_p95_target_is_out_of_reach_on_hdm05(bd_summary):
    # measured on all 188 takes: 29-31 % of arm-frames have no configuration within 25 deg
    for side, arm in bd_summary['arms'].items():
        assert arm['surely_blocked'] > 0.15 and arm['provably_infeasible'], (side, arm)
        assert arm['p95_floor'] > 25.0, side
        # the per-frame minimiser is a retargeter too: it cannot get under the floor either
        assert max(arm['at_bound_upper_p95'], arm['at_bound_forearm_p95']) >= arm['p95_floor']
    # arms that hang or swing in the OP3's planes are copied: squats and arm circles
    for name in ('squat1Reps', 'rotateArmsBothBackward1Reps'):
        assert max(bd_summary['classes'][name].values()) < 0.05, name


def test_tool_prints_the_arm_bound(tmp_path, capsys):
    import shutil
    (tmp_path / 'asf').mkdir()
    (tmp_path / 'bend').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', tmp_path / 'asf')
    shutil.copy(FIXTURES / 'tiny_still.amc', tmp_path / 'bend')
    assert retarget_check.main([str(tmp_path), '--arm-bound']) == 0
    out = capsys.readouterr().out
    assert 'no q with both <= 25' in out and 'bend' in out
