"""Dataset discovery: skeleton by longest word-boundary prefix, classes by folder, sorted."""
import pathlib
import shutil

from fhmm_ros.mocap import find_skeleton, load_dataset, load_motion, MocapError, Motion
import numpy as np
import pytest
import tiny_mocap

FIXTURES = tiny_mocap.directory()


def _take(folder, name):
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(FIXTURES / 'tiny_still.amc', folder / name)
    return folder / name


def _skeleton(folder, name):
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(FIXTURES / 'tiny.asf', folder / name)
    return folder / name


def test_skeleton_is_the_longest_prefix_of_the_take(tmp_path):
    _skeleton(tmp_path / 'asf', 'HDM.asf')
    best = _skeleton(tmp_path / 'asf', 'HDM_bd.asf')
    _skeleton(tmp_path / 'asf', 'HDM_bk.asf')
    take = _take(tmp_path / 'squat', 'HDM_bd_squat1Reps_001_120.amc')
    assert find_skeleton(take) == best


def test_skeleton_prefix_must_end_at_a_word_boundary(tmp_path):
    subject_01 = _skeleton(tmp_path / 'asf', '01.asf')
    _skeleton(tmp_path / 'asf', '010.asf')
    assert find_skeleton(_take(tmp_path / 'walk', '01_02.amc')) == subject_01
    _take(tmp_path / 'walk', '011_02.amc')
    with pytest.raises(MocapError, match="no .asf whose stem prefixes '011_02'"):
        find_skeleton(tmp_path / 'walk' / '011_02.amc')


def test_skeleton_beside_the_takes_is_found(tmp_path):
    beside = _skeleton(tmp_path / 'jump', '07.asf')
    assert find_skeleton(_take(tmp_path / 'jump', '07_01.amc')) == beside


@pytest.mark.parametrize('method', ['map', 'ik'])
def test_load_motion_gives_the_humanoid_at_the_requested_rate(tmp_path, method):
    _skeleton(tmp_path / 'asf', 'tiny.asf')
    take = _take(tmp_path / 'bend', 'tiny_still.amc')
    motion = load_motion(take, rate=240.0, retarget=method)
    assert isinstance(motion, Motion)
    assert motion.joint_names[0] == 'head_pan' and len(motion.joint_names) == 20
    assert motion.positions.shape == (5, 20)        # 3 frames at 120 Hz, upsampled
    assert motion.rate == 240.0 and motion.label == 'bend' and motion.source == str(take)
    knee = motion.positions[:, motion.joint_names.index('l_knee')]
    bend = np.radians([0, 5, 10, 15, 20])
    if method == 'map':             # copies the channel
        np.testing.assert_allclose(knee, bend, atol=1e-12)
    else:                           # reaches the bend at most at the speed bound, 15 rad/s
        np.testing.assert_allclose(knee, np.minimum(bend, 15.0 / 240.0 * np.arange(5)),
                                   atol=2e-4)


def test_load_motion_rejects_an_unknown_retargeting_method(tmp_path):
    _skeleton(tmp_path / 'asf', 'tiny.asf')
    with pytest.raises(ValueError, match='retarget'):
        load_motion(_take(tmp_path / 'bend', 'tiny_still.amc'), retarget='magic')


def test_motion_is_immutable_and_validated():
    motion = Motion(joint_names=('a', 'b'), positions=[[0.0, 1.0]], rate=30)
    with pytest.raises(ValueError):
        motion.positions[0, 0] = 2.0
    with pytest.raises(AttributeError):
        motion.rate = 10.0
    with pytest.raises(ValueError, match='shape'):
        Motion(joint_names=('a',), positions=[[0.0, 1.0]], rate=30)
    with pytest.raises(ValueError, match='finite'):
        Motion(joint_names=('a',), positions=[[np.nan]], rate=30)
    with pytest.raises(ValueError, match='rate'):
        Motion(joint_names=('a',), positions=[[0.0]], rate=0)


def test_dataset_maps_sorted_labels_to_sorted_takes(tmp_path):
    _skeleton(tmp_path / 'asf', 'S1.asf')
    _skeleton(tmp_path / 'asf', 'S2.asf')
    for label in ('wave', 'bow'):
        for name in ('S2_b.amc', 'S1_a.amc', 'S1_c.amc'):
            _take(tmp_path / label, name)
    (tmp_path / 'notes').mkdir()       # a folder without takes is not a class
    dataset = load_dataset(tmp_path, rate=30.0)
    assert list(dataset) == ['bow', 'wave']
    assert [pathlib.Path(m.source).name for m in dataset['bow']] == \
        ['S1_a.amc', 'S1_c.amc', 'S2_b.amc']
    assert all(m.label == 'bow' for m in dataset['bow'])


def test_dataset_root_without_classes_is_an_error(tmp_path):
    with pytest.raises(MocapError, match='no class folders'):
        load_dataset(tmp_path)


def test_the_body_tilt_is_world_up_seen_from_the_root_in_robot_axes(tmp_path):
    """Root turned about the actor's lateral (x) and forward (z) axes; oracle by hand."""
    _skeleton(tmp_path / 'asf', 'tiny.asf')
    text = (FIXTURES / 'tiny_still.amc').read_bytes().decode().replace('\r\n', '\n')
    frames = text.split('root 0 9 0 0 0 0\n')
    turned = frames[0] + 'root 0 9 0 0 0 0\n' + frames[1] + 'root 0 9 0 30 0 0\n' + \
        frames[2] + 'root 0 9 0 0 0 -45\n' + frames[3]
    take = tmp_path / 'turn' / 'tiny_turn.amc'
    take.parent.mkdir()
    take.write_text(turned)
    plain = load_motion(take, rate=120.0, cache=False)
    tilted = load_motion(take, rate=120.0, cache=False, tilt=True)
    assert tilted.joint_names == plain.joint_names + ('body_tilt_x', 'body_tilt_y')
    np.testing.assert_array_equal(tilted.positions[:, :20], plain.positions)
    # about the lateral axis by a: up = (0, cos a, -sin a) in the actor's (x, y, z), and the
    # robot's x (forward) is the actor's z, its y (left) the actor's x
    a, b = np.radians(30), np.radians(-45)
    np.testing.assert_allclose(tilted.positions[:, 20:],
                               [[0, 0], [-np.sin(a), 0], [0, np.sin(b)]], atol=1e-12)
