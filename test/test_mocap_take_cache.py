"""The retarget cache: a take's IK solution kept on disk, reused only for the same inputs."""
import shutil

from fhmm_ros.mocap import ik, load_motion
from fhmm_ros.mocap import take_cache
from fhmm_ros.mocap.ik import IKRetargeter
import numpy as np
import pytest
import tiny_mocap

FIXTURES = tiny_mocap.directory()


@pytest.fixture
def files(tmp_path):
    """Copy the tiny take and skeleton to a folder of the test's own."""
    folder = tmp_path / 'takes'
    folder.mkdir()
    for name in ('tiny_still.amc', 'tiny.asf'):
        shutil.copy(FIXTURES / name, folder / name)
    return folder / 'tiny_still.amc', folder / 'tiny.asf'


@pytest.fixture
def solves(monkeypatch):
    """Count the IK solves made by the test (calls of mocap.ik.retarget_ik)."""
    calls = []
    real = ik.retarget_ik

    def counted(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)
    monkeypatch.setattr(ik, 'retarget_ik', counted)
    return calls


def test_a_cached_take_equals_a_fresh_solve_bit_for_bit(files, tmp_path):
    amc, asf = files
    fresh = load_motion(amc, skeleton=asf, cache=False)
    first = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    again = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    for m in (first, again):
        assert np.array_equal(m.positions, fresh.positions)
        assert m.positions.dtype == fresh.positions.dtype
        assert (m.joint_names, m.rate, m.label, m.source) == (
            fresh.joint_names, fresh.rate, fresh.label, fresh.source)
    assert any((tmp_path / 'c').rglob('output.pkl'))


def test_the_second_load_of_a_take_does_not_solve_it_again(files, tmp_path, solves):
    amc, asf = files
    load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    assert len(solves) == 1
    load_motion(amc, skeleton=asf, rate=20.0, cache=tmp_path / 'c')    # another rate
    assert len(solves) == 2


def test_a_changed_take_or_skeleton_is_solved_again(files, tmp_path, solves):
    amc, asf = files
    before = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    text = amc.read_bytes()
    assert text.count(b'ltibia 0') == 1
    amc.write_bytes(text.replace(b'ltibia 0', b'ltibia 9'))       # first frame's knee
    after = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    assert len(solves) == 2
    assert np.array_equal(after.positions, load_motion(amc, skeleton=asf, cache=False).positions)
    assert not np.array_equal(after.positions, before.positions)
    asf.write_text(asf.read_text() + '\n')
    load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    assert len(solves) == 4                                         # and the fresh one above


def test_a_corrupt_entry_is_solved_again(files, tmp_path):
    amc, asf = files
    fresh = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    for entry in (tmp_path / 'c').rglob('output.pkl'):
        entry.write_bytes(b'not a pickle')
    again = load_motion(amc, skeleton=asf, cache=tmp_path / 'c')
    assert np.array_equal(again.positions, fresh.positions)


def test_a_folder_that_cannot_be_made_warns_and_still_loads(files, tmp_path):
    amc, asf = files
    blocker = tmp_path / 'a_file'
    blocker.write_text('not a folder')
    with pytest.warns(RuntimeWarning, match='retarget cache'):
        motion = load_motion(amc, skeleton=asf, cache=blocker / 'c')
    assert np.array_equal(motion.positions, load_motion(amc, skeleton=asf, cache=False).positions)


def test_a_custom_retargeter_and_cache_false_are_never_cached(files, tmp_path, solves,
                                                              monkeypatch):
    amc, asf = files
    monkeypatch.setenv('FHMM_ROS_CACHE_DIR', str(tmp_path / 'default'))
    load_motion(amc, skeleton=asf, retargeter=IKRetargeter(smooth=0.5))
    load_motion(amc, skeleton=asf, cache=False)
    assert not (tmp_path / 'default').exists()
    load_motion(amc, skeleton=asf)                          # the default: that folder
    assert (tmp_path / 'default' / take_cache.SUBFOLDER).is_dir()
