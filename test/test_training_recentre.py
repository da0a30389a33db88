"""Recentring performers onto one neutral pose before training (fhmm_ros.training.recentre)."""
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.mocap import Motion
from fhmm_ros.tools import train
from fhmm_ros.training import build, recentre
from fhmm_ros.training.data import TrainingError
import numpy as np
import pytest

JOINTS = ('a', 'b', 'c')
PATTERN = r'who_([a-z]+)_'


def take(name, rng, offset, frames=40, label='wave'):
    """Return a noisy sine take on three joints, shifted by a constant pose offset (3,)."""
    t = np.arange(frames)[:, None] / 30.0
    X = np.sin(2 * np.pi * t + np.arange(3)) + rng.normal(0, 0.02, (frames, 3)) + offset
    return name, Motion(joint_names=JOINTS, positions=X, rate=30.0, label=label, source=name)


def dataset(rng):
    """Two performers of two labels; 'x' holds every joint 0.4 rad higher than 'y'."""
    out = {}
    for label in ('wave', 'nod'):
        out[label] = [take(f'who_{p}_{label}_{k}', rng, off, label=label)
                      for p, off in (('x', np.array([0.4, 0.4, 0.4])), ('y', np.zeros(3)))
                      for k in range(3)]
    return out


def test_each_performer_is_shifted_onto_the_mean_neutral_pose():
    rng = np.random.default_rng(0)
    data = dataset(rng)
    moved, record = recentre.recentred(data, PATTERN)
    group = lambda name: name.split('_')[1]      # noqa: E731
    before = recentre.neutral_poses(data, group)
    after = recentre.neutral_poses(moved, group)
    reference = (before['x'] + before['y']) / 2
    np.testing.assert_allclose(record['reference'], reference)
    for pose in after.values():                  # both performers now start alike
        np.testing.assert_allclose(pose, reference, atol=1e-12)
    for label in data:                           # a constant shift per performer
        for (name, m), (name2, m2) in zip(data[label], moved[label]):
            assert name == name2 and m2.label == m.label and m2.joint_names == m.joint_names
            shift = reference - before[group(name)]
            np.testing.assert_allclose(m2.positions, m.positions + shift, atol=1e-12)
            velocity = FeatureMap(4, 0.2)        # velocities do not move
            np.testing.assert_allclose(velocity.transform(m2.positions, 30.0)[:, 3:],
                                       velocity.transform(m.positions, 30.0)[:, 3:],
                                       atol=1e-9)
    assert record['group_by'] == PATTERN and record['start_frames'] == recentre.START_FRAMES
    assert {k: v['takes'] for k, v in record['groups'].items()} == {'x': 6, 'y': 6}
    np.testing.assert_allclose(record['groups']['x']['neutral'], before['x'])


def test_the_neutral_pose_is_a_median_of_take_starts():
    rng = np.random.default_rng(1)
    items = [take(f'who_x_{k}', rng, np.full(3, v)) for k, v in enumerate([0.0, 0.1, 5.0])]
    pose = recentre.neutral_poses({'wave': items}, lambda name: 'x')['x']
    starts = np.array([recentre.take_start(m.positions) for _, m in items])
    np.testing.assert_allclose(pose, np.median(starts, axis=0))
    np.testing.assert_allclose(recentre.take_start(items[0][1].positions),
                               items[0][1].positions[:recentre.START_FRAMES].mean(axis=0))
    assert abs(pose - starts[1]).max() < 1e-12   # one odd take does not move it


def test_one_performer_is_left_unchanged():
    rng = np.random.default_rng(2)
    data = {'wave': [take(f'who_x_{k}', rng, np.zeros(3)) for k in range(3)]}
    moved, _ = recentre.recentred(data, PATTERN)
    for (_, m), (_, m2) in zip(data['wave'], moved['wave']):
        np.testing.assert_allclose(m2.positions, m.positions, atol=1e-12)


def test_names_outside_the_pattern_are_refused():
    rng = np.random.default_rng(3)
    data = {'wave': [take('who_x_0', rng, np.zeros(3)), take('someone_else', rng, np.zeros(3))]}
    with pytest.raises(TrainingError, match='1 take name.*someone_else'):
        recentre.recentred(data, PATTERN)
    with pytest.raises(TrainingError, match='capture group'):
        recentre.recentred(data, 'who_')


def test_a_recentred_library_records_how(tmp_path):
    rng = np.random.default_rng(4)
    data = dataset(rng)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=3, iterations=2,
                              progress=False, recentre_by=PATTERN)
    record = load_library(tmp_path / 'lib').records[recentre.RECORD]
    assert record == recentre.recentred(data, PATTERN)[1]
    assert lib['wave'].provenance['recentred_by'] == PATTERN
    plain = build.train_library(data, tmp_path / 'plain', kind='hmm', states=3, iterations=2,
                                progress=False)
    assert recentre.RECORD not in plain.records and 'recentred_by' not in plain['wave'].provenance
    # the models were trained on the moved takes: their means sit 0.2 rad lower for 'x'
    # and higher for 'y' than without, so they differ
    assert not np.allclose(lib['wave'].model.state_means(), plain['wave'].model.state_means())


def test_lopo_setting_and_train_tool(tmp_path, capsys):
    s = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+r'))
    assert s.recentre and s.name.endswith(', recentred, Student-t 10')
    assert s.record()['recentre'] is True and 'recentre' not in lopo.Settings().record()
    args = s.train_arguments()
    assert args[args.index('--recentre-by') + 1] == lopo.PERFORMER.pattern
    assert lopo.performer_of('HDM_bd_squat1Reps_001_120.amc') == 'bd'
    with pytest.raises(SystemExit):
        train.main(['x', '--out', str(tmp_path / 'b'), '--select', 'bic',
                    '--recentre-by', PATTERN])
    assert '--recentre-by trains a plain library' in capsys.readouterr().err
