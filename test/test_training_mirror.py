"""Training takes mirrored left to right (training.mirror, train --mirror, LOPO +m)."""
import dataclasses

from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.tilt import TILT_CHANNELS
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.mocap import Motion, sides
from fhmm_ros.mocap.robot import load_robot
from fhmm_ros.tools import train
from fhmm_ros.training import build, mirror
from fhmm_ros.training.data import TrainingError
import numpy as np
import pytest

LEGS = ('l_knee', 'r_knee', 'l_hip_roll', 'r_hip_roll')


def take(name, frames, label='squat', phase=0.0):
    """Return a smooth, lopsided four-joint take at 30 Hz (the left leg bends more)."""
    t = np.arange(frames)[:, None] / 30.0
    bend = np.sin(2 * np.pi * t + phase)
    X = np.hstack([0.9 * bend, -0.4 * bend, 0.2 * t, -0.05 * t])
    return name, Motion(joint_names=LEGS, positions=X, rate=30.0, label=label, source=name)


def test_a_mirrored_pose_puts_every_body_where_its_partner_was_reflected():
    # oracle: the robot's forward kinematics read from its MuJoCo model, not the yaml signs
    from fhmm_ros.mocap.robot_fk import robot_tree
    tree = robot_tree()
    robot = load_robot()
    source, sign = mirror.mirror_plan(robot.joint_names, robot)
    rng = np.random.default_rng(3)
    q = rng.uniform(np.maximum(robot.lower, -1.2), np.minimum(robot.upper, 1.2), (16, 20))
    rot, pos = tree.forward(q)
    mrot, mpos = tree.forward(q[:, source] * sign)
    R = sides.REFLECT
    lopsided = []
    for j, name in enumerate(robot.joint_names):
        p = robot.joint_names.index(sides.partner_of(name))
        np.testing.assert_allclose(mrot[:, j], R @ rot[:, p] @ R, atol=1e-12)
        if np.allclose(tree.offsets[j], R @ tree.offsets[p]):
            np.testing.assert_allclose(mpos[:, j], pos[:, p] @ R, atol=1e-12)
        else:
            lopsided.append(name)
    assert lopsided == ['head_tilt']       # the OP3's tilt servo sits 19 mm left of centre
    assert not np.allclose(mpos, pos)                 # the random poses are not symmetric


def test_mirroring_swaps_partners_negates_the_tilts_left_and_twice_is_the_take():
    robot = load_robot()
    names = ('head_pan', 'l_knee', 'r_knee') + TILT_CHANNELS
    X = np.array([[0.3, 1.0, -0.2, 0.1, 0.4], [0.5, 1.2, -0.1, 0.9, -0.3]])
    m = Motion(names, X, 30.0, label='lieDownFloor', source='a.amc')
    out = mirror.mirrored(m, robot)
    np.testing.assert_array_equal(out.positions, [[-0.3, 0.2, -1.0, 0.1, -0.4],
                                                  [-0.5, 0.1, -1.2, 0.9, 0.3]])
    assert out.source == 'a.amc~mirrored' and out.label == 'lieDownFloor'
    np.testing.assert_array_equal(mirror.mirrored(out, robot).positions, X)
    items = mirror.with_mirrors([('a', m)], robot)
    assert [n for n, _ in items] == ['a', 'a~mirrored'] and items[0][1] is m


def test_mirroring_refuses_a_missing_partner_a_foreign_joint_and_a_lopsided_robot():
    robot = load_robot()
    with pytest.raises(TrainingError, match="'l_knee' has no partner 'r_knee'"):
        mirror.mirror_plan(('l_knee', 'head_pan'), robot)
    with pytest.raises(TrainingError, match="'l_tail' is not a joint"):
        mirror.mirror_plan(('l_tail', 'r_tail'), robot)
    axes = robot.axes.copy()
    axes[robot.index('r_knee')] = [0.0, 0.0, 1.0]
    lopsided = dataclasses.replace(robot, axes=axes)
    with pytest.raises(TrainingError, match='not mirror-symmetric'):
        mirror.mirror_plan(('l_knee', 'r_knee'), lopsided)
    for bad in ([], [''], ['  ']):
        with pytest.raises(TrainingError, match='expected class labels'):
            mirror.check_labels(bad)
    assert mirror.check_labels(['b', 'a', 'b']) == ('a', 'b')


def test_a_library_trained_with_mirrors_is_one_trained_on_the_mirrored_takes(tmp_path):
    data = {'squat': [take(f's{k}', 40 + 5 * k, phase=k) for k in range(3)],
            'kickL': [take(f'k{k}', 30 + 4 * k, 'kickL', phase=-k) for k in range(3)]}
    kwargs = {'kind': 'hmm', 'states': 5, 'iterations': 4, 'progress': False,
              'min_covar': 1e-3, 'init': 'segments', 'speeds': [1.25]}
    lib = build.train_library(data, tmp_path / 'mirror', mirror=['squat'], **kwargs)
    robot = load_robot()
    spelled = {'squat': mirror.with_mirrors(data['squat'], robot), 'kickL': data['kickL']}
    twin = build.train_library(spelled, tmp_path / 'spelled', **kwargs)
    for m in load_library(tmp_path / 'mirror'):
        assert m.provenance.get('mirrored', False) == (m.label == 'squat')
        assert m.provenance['takes'] == [n for n, _ in data[m.label]]   # the takes only
        np.testing.assert_allclose(m.model.means_, twin[m.label].model.means_, rtol=1e-12)
    plain = build.train_library(data, tmp_path / 'plain', **kwargs)
    np.testing.assert_allclose(plain['kickL'].model.means_, lib['kickL'].model.means_)
    assert not np.allclose(plain['squat'].model.means_, lib['squat'].model.means_)
    # the mirrored squat bends both legs alike on average: its means are nearly symmetric
    knees = lib['squat'].model.means_[:, :2]
    assert np.abs(knees.mean(0)[0] + knees.mean(0)[1]) < \
        np.abs(plain['squat'].model.means_[:, :2].mean(0).sum())
    with pytest.raises(TrainingError, match=r"no takes of \['wave'\]"):
        build.train_library(data, tmp_path / 'bad', mirror=['wave'], **kwargs)


def test_lopo_setting_train_tool_and_calibration_check(tmp_path, capsys):
    s = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+b4+msquat,hop+uhead_pan'))
    assert s.mirror == ('hop', 'squat') and s.tilt == 4 and s.unscored == ('head_pan',)
    assert 'mirrored hop,squat' in s.name
    assert s.record()['mirror'] == ['hop', 'squat'] and lopo.Settings(**s.record()) == s
    assert 'mirror' not in lopo.Settings().record()
    assert s.train_arguments()[-2:] == ['hop', 'squat']
    for bad in (['x', '--out', str(tmp_path / 'b'), '--hybrid'],
                ['--add', '--models', 'm', '--bag', 'b', '--label', 'x']):
        with pytest.raises(SystemExit):
            train.main([*bad, '--mirror', 'squat'])
        assert '--mirror trains' in capsys.readouterr().err
    takes = [('squat', n, 'bd', np.asarray(m.positions), m) for n, m in
             [take(f'HDM_bd_s{k}', 40, phase=k) for k in range(2)]]
    small = lopo.Settings(kind='hmm', chains=1, states=5, iterations=2, min_covar=0.01,
                          mirror=('squat',))
    lib = lopo.train_models(takes, small, tmp_path / 'fold')
    lopo.check_trained_as(lib, small)
    with pytest.raises(ValueError, match='was trained on mirrored takes'):
        lopo.check_trained_as(lib, dataclasses.replace(small, mirror=None))
    assert lopo.fingerprint(small, takes) != lopo.fingerprint(
        dataclasses.replace(small, mirror=None), takes)


def test_a_model_trained_on_mirrored_takes_is_the_mirror_image_of_the_takes_model(tmp_path):
    # EM from equal runs, one floor for every column: training commutes with the mirror, so
    # its mirror image (columns swapped, signs flipped; velocities alike) needs no training
    data = {'squat': [take(f's{k}', 40 + 5 * k, phase=k) for k in range(3)]}
    robot = load_robot()
    kwargs = {'kind': 'hmm', 'states': 5, 'iterations': 6, 'progress': False,
              'min_covar': 1e-3, 'init': 'segments', 'features': FeatureMap(4, 0.2)}
    lib = build.train_library(data, tmp_path / 'takes', **kwargs)
    flipped = {'squat': [(n, mirror.mirrored(m, robot)) for n, m in data['squat']]}
    twin = build.train_library(flipped, tmp_path / 'mirrored', **kwargs)
    source, sign = mirror.mirror_plan(LEGS, robot)
    cols, signs = np.concatenate([source, source + len(LEGS)]), np.tile(sign, 2)
    a, b = lib['squat'].model, twin['squat'].model
    np.testing.assert_allclose(b.means_, a.means_[:, cols] * signs, atol=1e-9)
    np.testing.assert_allclose(b.covars_, a.covars_[:, cols], rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(b.transmat_, a.transmat_, atol=1e-9)
