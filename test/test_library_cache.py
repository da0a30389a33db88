"""The generator's trajectory cache: exact reuse, keys that follow their inputs, bad entries."""
import dataclasses
import os
import pathlib

from fhmm_ros.core.trajectory import generate, LIMITS, limits_for
from fhmm_ros.library import build_model, Library, load_library, model_arrays, save_library
from fhmm_ros.library import cache as cache_module
from fhmm_ros.library.cache import (default_cache_dir, library_trajectories, settings,
                                    trajectory_key, TrajectoryCache)
from fhmm_ros.mocap import load_robot
import numpy as np
import pytest

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
LOWER, UPPER = limits_for(load_robot(), LIB.joint_names)
FIELDS = ('positions', 'velocities', 'accelerations', 'times')


def small_library(*labels):
    return Library([LIB[label] for label in labels])


def assert_same(a, b):
    assert a.joint_names == b.joint_names
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def fresh(motion, method, **kwargs):
    """Return the oracle: the core's generate(), called as the node called it before."""
    return generate(motion.model, LIB.rate_hz, LIB.joint_names, LOWER, UPPER, method=method,
                    provenance=motion.provenance, **kwargs)


def with_means(motion, delta):
    """Return a copy of a MotionModel whose means are shifted by delta."""
    arrays = dict(model_arrays(motion.model))
    arrays['means'] = arrays['means'] + delta
    model = build_model(motion.kind, motion.chains, motion.states, motion.topology, arrays)
    return dataclasses.replace(motion, model=model)


def key(motion=None, library=LIB, method='median', lower=LOWER, upper=UPPER, cutoff_hz=0.0,
        order=4, limits=None):
    return trajectory_key(motion or LIB['squat1Reps'],
                          settings(library, lower, upper, method, cutoff_hz, order, limits))


def entries(folder):
    return sorted(p.name for p in pathlib.Path(folder).iterdir())


def test_cached_barycenter_trajectories_equal_freshly_generated_ones_exactly(tmp_path):
    lib = small_library('squat1Reps', 'kickLFront1Reps')
    cache = TrajectoryCache(tmp_path)
    cold, cold_report = library_trajectories(lib, LOWER, UPPER, 'barycenter', cache=cache)
    warm, warm_report = library_trajectories(lib, LOWER, UPPER, 'barycenter', cache=cache)
    assert (cold_report.generated, cold_report.reused) == (2, 0)
    assert (warm_report.generated, warm_report.reused) == (0, 2)
    for m in lib:
        expected = fresh(m, 'barycenter')
        assert_same(cold[m.label], expected)
        assert_same(warm[m.label], expected)


def test_a_warm_cache_generates_nothing(tmp_path, monkeypatch):
    lib = small_library('squat1Reps', 'grabHighR')
    library_trajectories(lib, LOWER, UPPER, 'median', cache=TrajectoryCache(tmp_path))

    def refuse(*args, **kwargs):
        raise AssertionError('generate() called although every entry is cached')
    monkeypatch.setattr(cache_module, 'generate', refuse)
    got, report = library_trajectories(lib, LOWER, UPPER, 'median',
                                       cache=TrajectoryCache(tmp_path))
    assert report.reused == 2 and sorted(got) == sorted(lib.labels)


def test_without_a_cache_nothing_is_written_and_the_result_is_the_same(tmp_path):
    lib = small_library('squat1Reps')
    got, report = library_trajectories(lib, LOWER, UPPER, 'median', cache=None)
    assert report.generated == 1 and report.reused == 0
    assert_same(got['squat1Reps'], fresh(LIB['squat1Reps'], 'median'))
    assert entries(tmp_path) == []


def test_generation_parameters_reach_the_trajectory_and_its_key(tmp_path):
    lib = small_library('squat1Reps')
    limits = {'max_velocity': 3.0, 'max_acceleration': 20.0, 'max_jerk': 400.0}
    cache = TrajectoryCache(tmp_path)
    for _ in range(2):      # cold, then warm
        got, _ = library_trajectories(lib, LOWER, UPPER, 'median', cutoff_hz=5.0, order=2,
                                      limits=limits, cache=cache)
        assert_same(got['squat1Reps'], fresh(LIB['squat1Reps'], 'median', cutoff_hz=5.0,
                                             order=2, **limits))
    default, _ = library_trajectories(lib, LOWER, UPPER, 'median', cache=cache)
    assert not np.array_equal(default['squat1Reps'].positions, got['squat1Reps'].positions)
    assert len(entries(tmp_path)) == 2


def test_the_key_is_stable_for_equal_inputs():
    assert key() == key()
    assert key(limits=None) == key(limits=dict(LIMITS))      # None means LIMITS, as generate()
    assert key(cutoff_hz=None) == key(cutoff_hz=0.0)          # both mean no low-pass
    path = TrajectoryCache('/nowhere').path
    assert path(key()) == path(key())


@pytest.mark.parametrize('change', [
    {'method': 'barycenter'},
    {'cutoff_hz': 4.0},
    {'order': 2},
    {'limits': {'max_velocity': 5.0}},
    {'limits': {'max_acceleration': 29.0}},
    {'limits': {'max_jerk': 500.0}},
    {'lower': LOWER + 1e-3},
    {'upper': np.where(np.arange(len(UPPER)) == 3, UPPER - 1e-9, UPPER)},
    {'motion': LIB['kickLFront1Reps']},
    {'motion': with_means(LIB['squat1Reps'], 1e-12)},
    {'motion': dataclasses.replace(LIB['squat1Reps'],
                                   provenance={**LIB['squat1Reps'].provenance, 'frames': 1})},
], ids=lambda c: next(iter(c)))
def test_the_key_changes_with_every_input_of_the_trajectory(change):
    path = TrajectoryCache('/nowhere').path
    assert key(**change) != key()
    assert path(key(**change)) != path(key())


def test_the_key_changes_when_a_model_file_changes(tmp_path):
    motion = LIB['squat1Reps']
    save_library(tmp_path / 'a', [motion])
    save_library(tmp_path / 'b', [motion])
    save_library(tmp_path / 'c', [with_means(motion, 1e-9)])
    a, b, c = (load_library(tmp_path / x) for x in 'abc')
    assert key(a['squat1Reps'], a) == key(b['squat1Reps'], b)     # same content, other folder
    assert key(c['squat1Reps'], c) != key(a['squat1Reps'], a)


def test_the_key_holds_the_code_fingerprint_and_the_format():
    k = key()
    assert k['code'] == cache_module.code_fingerprint() and len(k['code']) == 64
    assert k['format'] == cache_module.CACHE_FORMAT


def test_a_change_of_core_source_changes_the_fingerprint(tmp_path, monkeypatch):
    core = pathlib.Path(cache_module.fhmm_ros.core.__file__).parent
    copy = tmp_path / 'core'
    copy.mkdir()
    for source in core.glob('*.py'):
        (copy / source.name).write_bytes(source.read_bytes())

    def fingerprint():
        cache_module.code_fingerprint.cache_clear()
        return cache_module.code_fingerprint()
    monkeypatch.setattr(cache_module.fhmm_ros.core, '__file__', str(copy / '__init__.py'))
    try:
        before = fingerprint()
        with open(copy / 'shaping.py', 'a') as f:
            f.write('\n# a change\n')
        assert fingerprint() != before
    finally:
        monkeypatch.undo()
        cache_module.code_fingerprint.cache_clear()
    assert fingerprint() == before      # the real sources again


def test_unknown_limits_are_refused():
    with pytest.raises(ValueError, match='max_speed'):
        settings(LIB, LOWER, UPPER, 'median', limits={'max_speed': 1.0})


def _garbage(path, _):
    path.write_bytes(b'not an npz at all')


def _truncated(path, _):
    path.write_bytes(path.read_bytes()[:200])


def _empty(path, _):
    path.write_bytes(b'')


def _other_key(path, key_):
    other = dict(key_, method='viterbi')
    TrajectoryCache(path.parent).store(other, _saved(path))
    os.replace(TrajectoryCache(path.parent).path(other), path)


def _nan(path, _):
    _rewrite(path, positions=lambda q: np.where(q == q.max(), np.nan, q))


def _short_times(path, _):
    _rewrite(path, times=lambda t: t[:-1])


def _wrong_joints(path, _):
    _rewrite(path, positions=lambda q: q[:, :-1])


def _missing_member(path, _):
    with np.load(path) as entry:
        arrays = {k: entry[k] for k in entry.files if k != 'accelerations'}
    with open(path, 'wb') as f:
        np.savez(f, **arrays)


def _saved(path):
    with np.load(path) as entry:
        from fhmm_ros.core.trajectory import Trajectory
        return Trajectory(tuple(LIB.joint_names), entry['positions'], entry['velocities'],
                          entry['times'], entry['accelerations'])


def _rewrite(path, **changes):
    with np.load(path) as entry:
        arrays = {k: entry[k] for k in entry.files}
    for name, change in changes.items():
        arrays[name] = change(arrays[name])
    with open(path, 'wb') as f:
        np.savez(f, **arrays)


@pytest.mark.parametrize('corrupt', [_garbage, _truncated, _empty, _other_key, _nan,
                                     _short_times, _wrong_joints, _missing_member],
                         ids=lambda f: f.__name__.strip('_'))
def test_a_bad_entry_is_ignored_regenerated_and_rewritten(tmp_path, corrupt):
    lib = small_library('squat1Reps')
    cache = TrajectoryCache(tmp_path)
    library_trajectories(lib, LOWER, UPPER, 'median', cache=cache)
    k = key(LIB['squat1Reps'], lib)
    corrupt(cache.path(k), k)
    assert cache.load(k) is None
    got, report = library_trajectories(lib, LOWER, UPPER, 'median', cache=cache)
    assert (report.generated, report.reused, report.unwritable) == (1, 0, [])
    expected = fresh(LIB['squat1Reps'], 'median')
    assert_same(got['squat1Reps'], expected)
    assert_same(cache.load(k), expected)            # the entry was rewritten, valid
    assert entries(tmp_path) == [cache.path(k).name]


def test_an_oversized_entry_is_not_read(tmp_path, monkeypatch):
    lib = small_library('squat1Reps')
    cache = TrajectoryCache(tmp_path)
    library_trajectories(lib, LOWER, UPPER, 'median', cache=cache)
    k = key(LIB['squat1Reps'], lib)
    assert cache.load(k) is not None
    monkeypatch.setattr(cache_module, 'MAX_ENTRY_BYTES', cache.path(k).stat().st_size - 1)
    assert cache.load(k) is None


def test_an_unwritable_folder_is_reported_and_the_trajectories_still_returned(tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('a file where the cache folder would be')
    lib = small_library('squat1Reps')
    got, report = library_trajectories(lib, LOWER, UPPER, 'median',
                                       cache=TrajectoryCache(blocker / 'cache'))
    assert report.generated == 1 and len(report.unwritable) == 1
    assert str(blocker) in report.unwritable[0]
    assert_same(got['squat1Reps'], fresh(LIB['squat1Reps'], 'median'))


def test_a_failed_write_leaves_no_temporary_file_and_the_old_entry(tmp_path, monkeypatch):
    lib = small_library('squat1Reps')
    cache = TrajectoryCache(tmp_path)
    library_trajectories(lib, LOWER, UPPER, 'median', cache=cache)
    k = key(LIB['squat1Reps'], lib)
    before = cache.path(k).read_bytes()

    def disk_full(*args, **kwargs):
        raise OSError(28, 'No space left on device')
    monkeypatch.setattr(cache_module.np, 'savez', disk_full)
    with pytest.raises(OSError, match='No space'):
        cache.store(k, fresh(LIB['squat1Reps'], 'median'))
    assert entries(tmp_path) == [cache.path(k).name]
    assert cache.path(k).read_bytes() == before


def test_the_folder_follows_fhmm_ros_cache_dir_then_ros_home_then_home(tmp_path):
    assert default_cache_dir({'FHMM_ROS_CACHE_DIR': str(tmp_path / 'x'),
                              'ROS_HOME': str(tmp_path)}) == tmp_path / 'x'
    assert default_cache_dir({'ROS_HOME': str(tmp_path)}) == tmp_path / 'fhmm_ros' / 'cache'
    assert default_cache_dir({}) == pathlib.Path.home() / '.ros' / 'fhmm_ros' / 'cache'
    assert default_cache_dir({'FHMM_ROS_CACHE_DIR': ''}) == default_cache_dir({})


def test_the_tests_never_use_the_users_cache():
    assert default_cache_dir() != pathlib.Path.home() / '.ros' / 'fhmm_ros' / 'cache'
    assert TrajectoryCache().folder == default_cache_dir()


def _entry_at(cache, i, mtime):
    """Store a dummy-keyed copy of a trajectory as entry i, last used at mtime."""
    k = dict(key(), method=f'dummy{i}')
    cache.store(k, fresh(LIB['squat1Reps'], 'median'))
    os.utime(cache.path(k), (mtime, mtime))
    return k


def test_beyond_max_entries_the_least_recently_used_are_deleted(tmp_path):
    cache = TrajectoryCache(tmp_path, max_entries=3)
    keys = [_entry_at(cache, i, 1000.0 + i) for i in range(3)]
    assert cache.load(keys[0]) is not None         # used now: the most recent
    newest = _entry_at(cache, 3, 2e9)
    assert entries(tmp_path) == sorted(cache.path(k).name for k in (keys[0], keys[2], newest))


def test_pruning_deletes_stale_temporaries_only(tmp_path):
    cache = TrajectoryCache(tmp_path)
    stale, fresh_tmp = tmp_path / '.entry-old.tmp', tmp_path / '.entry-new.tmp'
    for path in (stale, fresh_tmp):
        path.write_bytes(b'half an entry')
    os.utime(stale, (1000.0, 1000.0))
    other = tmp_path / 'notes.txt'
    other.write_text('not ours')
    cache.prune()
    assert entries(tmp_path) == sorted([fresh_tmp.name, other.name])


def test_a_cache_dir_with_a_tilde_is_under_the_home_folder():
    assert TrajectoryCache('~/somewhere').folder == pathlib.Path.home() / 'somewhere'


def test_the_model_digest_follows_values_and_dtype_not_identity():
    motion = LIB['squat1Reps']
    copy = with_means(motion, 0.0)
    assert cache_module.model_digest(copy.model) == cache_module.model_digest(motion.model)
    arrays = dict(model_arrays(motion.model))
    arrays['means'] = arrays['means'].astype(np.float32)
    single = build_model(motion.kind, motion.chains, motion.states, motion.topology, arrays)
    assert cache_module.model_digest(single) != cache_module.model_digest(motion.model)
