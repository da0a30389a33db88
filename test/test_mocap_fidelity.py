"""
The fidelity check and the IK targets on HDM05 (one take per class and performer).

The check is independent of both retargeters (the actor's FK of fhmm_ros.mocap.human_fk, the
robot's of MuJoCo); its oracle is the map, which solves thigh and shank exactly, so the check
must find no error there. Targets of issue 11 held here: legs, feet, soles and head p95 <= 25
deg, no frame outside the joint limits, no joint step above 0.5 rad at 30 Hz. The arms miss
25 deg: the OP3 shoulder roll and elbow axes are parallel (tested below), so upper arm and
forearm always lie in a plane through the shoulder's lateral axis, which a human elbow bent
forward does not; the bound held is the one measured, with margin, and the hand is checked.
"""
import io
import shutil

from fhmm_ros.mocap.robot_fk import robot_tree
from fhmm_ros.tools import retarget_check
import numpy as np
import pytest
import tiny_mocap

FIXTURES = tiny_mocap.directory()
LEGS = ('l_thigh', 'l_shank', 'l_foot', 'l_sole', 'r_thigh', 'r_shank', 'r_foot', 'r_sole')
ARMS = ('l_upper_arm', 'l_forearm', 'r_upper_arm', 'r_forearm')


@pytest.fixture(scope='module')
def summaries(hdm05_root):
    chosen = retarget_check.select_takes(hdm05_root, subset=True)
    assert len(chosen) == 33                   # 11 classes x 3 performers
    return retarget_check.check(chosen, ['map', 'ik'], 30.0, out=io.StringIO())


def test_the_check_finds_the_map_exact_where_the_map_is_exact(summaries):
    for name in ('l_thigh', 'l_shank', 'r_thigh', 'r_shank', 'l_upper_arm', 'r_upper_arm'):
        assert summaries['map'][name][1] < 0.1, name
    # and it sees what the issue reported of the map: frames outside limits, wild forearms
    assert summaries['map']['outside_pct'] > 5 and summaries['map']['l_forearm'][1] > 60


def test_ik_keeps_legs_feet_and_head_within_25_degrees(summaries):
    ik = summaries['ik']
    for name in LEGS + ('head',):
        p50, p95 = ik[name]
        assert p95 <= 25.0 and p50 <= 5.0, (name, p50, p95)


def test_ik_stays_within_limits_and_moves_at_most_half_a_radian_a_frame(summaries):
    assert summaries['ik']['outside_pct'] == 0.0
    assert summaries['ik']['max_step'] <= 0.5 + 1e-9


def test_ik_arms_trade_direction_for_the_hand(summaries):
    ik, mapped = summaries['ik'], summaries['map']
    for name in ARMS:
        assert ik[name][0] <= 25.0 and ik[name][1] <= 65.0, (name, ik[name])
    for hand in ('l_hand', 'r_hand'):
        assert ik[hand][1] <= 0.45 and ik[hand][1] < 0.6 * mapped[hand][1], hand
    for name in ('l_forearm', 'r_forearm'):
        assert ik[name][1] < mapped[name][1] - 15.0, name


def test_op3_shoulder_roll_and_elbow_axes_are_always_parallel():
    tree = robot_tree()
    rng = np.random.default_rng(3)
    rot, _ = tree.forward(rng.uniform(-3, 3, size=(100, 20)))
    axes = tree.world_axes(rot)
    names = tree.joint_names
    for side in 'lr':
        roll, elbow = axes[:, names.index(side + '_sho_roll')], axes[:, names.index(side + '_el')]
        np.testing.assert_allclose(np.abs(np.einsum('ij,ij->i', roll, elbow)), 1.0, atol=1e-12)


def test_tool_prints_the_table_and_rejects_a_bad_root(tmp_path, capsys):
    (tmp_path / 'asf').mkdir()
    (tmp_path / 'bend').mkdir()
    shutil.copy(FIXTURES / 'tiny.asf', tmp_path / 'asf')
    shutil.copy(FIXTURES / 'tiny_still.amc', tmp_path / 'bend')
    assert retarget_check.main([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert 'l_thigh (deg)' in out and 'outside limits (%)' in out and 'takes 1, frames 1' in out
    assert retarget_check.main([str(tmp_path / 'nothing')]) == 2
    assert 'nothing' in capsys.readouterr().err
