"""Model libraries: save/load round trip, the shipped default, and refusal of unsafe files."""
import hashlib
import io
import os
import zipfile

from fhmm_ros import library
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.library import LibraryError, load_library, MotionModel, save_library
import numpy as np
import pytest
import yaml

JOINTS = ('a', 'b', 'c')


@pytest.fixture(scope='module')
def models():
    rng = np.random.default_rng(0)
    X = [rng.normal(size=(30, 3)) for _ in range(3)]
    fhmm = FactorialHMM(n_chains=2, n_states=4, n_iter=5, random_state=0).fit(X)
    hmm = GaussianHMM(n_states=4, n_iter=5, random_state=0).fit(X)
    return X, [MotionModel('wave', fhmm, JOINTS, 30.0, {'seed': 0, 'takes': ['t1']}, 'CC0'),
               MotionModel('bow down', hmm, JOINTS, 30.0, {}, 'CC0')]


@pytest.fixture
def lib_dir(tmp_path, models):
    save_library(tmp_path / 'lib', models[1], attribution='made up\n')
    return tmp_path / 'lib'


def index_of(folder):
    return yaml.safe_load((folder / 'index.yaml').read_text())


def write_index(folder, index):
    (folder / 'index.yaml').write_text(yaml.safe_dump(index, sort_keys=False))


def replace_arrays(folder, position, **arrays):
    """Rewrite one model file with some arrays replaced and fix its checksum in the index."""
    index = index_of(folder)
    path = folder / index['models'][position]['file']
    with np.load(path) as npz:
        content = {k: npz[k] for k in npz.files}
    content.update(arrays)
    buffer = io.BytesIO()
    np.savez(buffer, **content)
    path.write_bytes(buffer.getvalue())
    index['models'][position]['sha256'] = hashlib.sha256(buffer.getvalue()).hexdigest()
    write_index(folder, index)
    return path


def test_round_trip_keeps_scores_labels_and_provenance(lib_dir, models):
    X, originals = models
    lib = load_library(lib_dir)
    assert lib.labels == ['wave', 'bow down']
    assert lib.joint_names == JOINTS and lib.rate_hz == 30.0
    assert lib.attribution == 'made up\n'
    for original, loaded in zip(originals, lib):
        assert loaded.model.score(X[0]) == original.model.score(X[0])
        assert loaded.kind == original.kind and loaded.states == 4
    assert lib['wave'].provenance == {'seed': 0, 'takes': ['t1']}
    assert lib['wave'].chains == 2 and lib['bow down'].chains == 1


def test_saving_twice_writes_identical_bytes(tmp_path, models):
    one = save_library(tmp_path / 'one', models[1])
    two = save_library(tmp_path / 'two', models[1])
    for a, b in zip(one, two):
        assert open(a.file, 'rb').read() == open(b.file, 'rb').read()
    assert (tmp_path / 'one' / 'index.yaml').read_text() == \
        (tmp_path / 'two' / 'index.yaml').read_text()


def test_model_files_are_plain_npz_of_float64(lib_dir):
    for entry in index_of(lib_dir)['models']:
        with np.load(lib_dir / entry['file'], allow_pickle=False) as npz:
            assert sorted(npz.files) == sorted(library.ARRAYS)
            assert all(npz[k].dtype == np.float64 for k in npz.files)


def test_classify_picks_the_best_scoring_model(lib_dir, models):
    X, originals = models
    lib = load_library(lib_dir)
    label, scores = lib.classify(X[1])
    assert label == max(scores, key=scores.get)
    assert scores['wave'] == pytest.approx(originals[0].model.score(X[1]) / len(X[1]))


def test_columns_reorder_by_name_and_name_missing_joints(lib_dir):
    lib = load_library(lib_dir)
    assert list(lib.columns(['x', 'c', 'a', 'b'])) == [2, 3, 1]
    with pytest.raises(KeyError, match="'b'"):
        lib.columns(['a', 'c'])


@pytest.mark.parametrize('name', ['../evil.npz', '/etc/passwd.npz', 'sub/wave.npz', '.hidden.npz',
                                  'wave.npy', 'wave.npz/..', '..npz'])
def test_index_naming_files_outside_the_folder_is_refused(lib_dir, name):
    index = index_of(lib_dir)
    index['models'][0]['file'] = name
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match=r'models\[0\] \(wave\)\.file'):
        load_library(lib_dir)


def test_symlink_leaving_the_folder_is_refused(lib_dir, tmp_path):
    outside = tmp_path / 'outside.npz'
    entry = index_of(lib_dir)['models'][0]
    outside.write_bytes((lib_dir / entry['file']).read_bytes())
    (lib_dir / entry['file']).unlink()
    os.symlink(outside, lib_dir / entry['file'])
    with pytest.raises(LibraryError, match='outside the library folder'):
        load_library(lib_dir)


def test_pickled_object_array_is_refused_without_unpickling(lib_dir, tmp_path):
    marker = tmp_path / 'executed'

    class Boom:
        def __reduce__(self):
            return (open, (str(marker), 'w'))

    array = np.empty(1, dtype=object)
    array[0] = Boom()
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=True)
    index = index_of(lib_dir)
    path = lib_dir / index['models'][0]['file']
    with zipfile.ZipFile(path) as archive:
        members = {n: archive.read(n) for n in archive.namelist()}
    members['covars.npy'] = buffer.getvalue()
    with zipfile.ZipFile(path, 'w') as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    index['models'][0]['sha256'] = library.sha256_of(path)
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match=r'covars'):
        load_library(lib_dir)
    assert not marker.exists()


def test_yaml_tags_that_would_build_objects_are_refused(lib_dir):
    text = (lib_dir / 'index.yaml').read_text()
    payload = 'x: !!python/object/apply:os.system [touch /tmp/x]\n'
    (lib_dir / 'index.yaml').write_text(text + payload)
    with pytest.raises(LibraryError, match='invalid YAML'):
        load_library(lib_dir)


def test_wrong_schema_version_is_refused(lib_dir):
    index = index_of(lib_dir)
    index['schema_version'] = 2
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match='schema_version'):
        load_library(lib_dir)


def test_bit_flip_is_caught_by_the_checksum(lib_dir):
    path = lib_dir / index_of(lib_dir)['models'][1]['file']
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x10
    path.write_bytes(bytes(data))
    with pytest.raises(LibraryError, match=r'bow_down\.npz \[sha256\]'):
        load_library(lib_dir)


def test_truncated_file_names_the_file(lib_dir):
    index = index_of(lib_dir)
    path = lib_dir / index['models'][0]['file']
    path.write_bytes(path.read_bytes()[:200])
    index['models'][0]['sha256'] = library.sha256_of(path)
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match=r'wave\.npz.*not a valid \.npz'):
        load_library(lib_dir)


@pytest.mark.parametrize('key, value, match', [
    ('transmat', np.full((2, 4, 4), 0.3), 'transmat'),
    ('covars', -np.ones(3), 'covars'),
    ('means', np.zeros((2, 4, 5)), r'means\].*shape'),
    ('means', np.zeros((2, 4, 3), dtype=np.float32), 'float64'),
    ('startprob', np.array([[np.nan, 1, 0, 0], [1, 0, 0, 0]]), 'startprob'),
])
def test_invalid_parameters_are_refused_naming_file_and_field(lib_dir, key, value, match):
    path = replace_arrays(lib_dir, 0, **{key: value})
    with pytest.raises(LibraryError, match=match) as info:
        load_library(lib_dir)
    assert str(path) in str(info.value)


def test_extra_archive_members_are_refused(lib_dir):
    replace_arrays(lib_dir, 0, extra=np.zeros(2))
    with pytest.raises(LibraryError, match='members'):
        load_library(lib_dir)


def test_oversized_member_is_refused_before_reading_it(lib_dir):
    replace_arrays(lib_dir, 1, covars=np.ones((4, 3, 1000)))
    with pytest.raises(LibraryError, match='more than an array of shape'):
        load_library(lib_dir)


@pytest.mark.parametrize('field, value, match', [
    ('label', 'unknown', 'reserved'),
    ('label', '', 'printable'),
    ('type', 'lstm', 'type'),
    ('states', '15', 'states'),
    ('joint_names', ['a', 'a', 'b'], 'joint_names'),
    ('rate_hz', -1, 'rate_hz'),
])
def test_invalid_index_fields_are_refused(lib_dir, field, value, match):
    index = index_of(lib_dir)
    index['models'][0][field] = value
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match=match):
        load_library(lib_dir)


def test_models_must_agree_on_joint_names(lib_dir):
    index = index_of(lib_dir)
    index['models'][1]['joint_names'] = ['a', 'c', 'b']
    write_index(lib_dir, index)
    with pytest.raises(LibraryError, match='joint order'):
        load_library(lib_dir)


def test_missing_folder_or_index_is_a_clear_error(tmp_path):
    with pytest.raises(LibraryError, match='not a folder'):
        load_library(tmp_path / 'nothing')
    with pytest.raises(LibraryError, match='no library index'):
        load_library(tmp_path)


def test_default_library_has_every_hdm05_class_with_attribution():
    lib = load_library()
    assert len(lib) == 11 and 'squat1Reps' in lib
    assert len(lib.joints) == 20 and lib.rate_hz == 30.0
    assert 'CC BY-SA 3.0' in lib.attribution and 'Müller' in lib.attribution
    for m in lib:
        assert m.topology == 'left-to-right'   # kind and size: test_default_library.py
        assert m.licence == 'CC-BY-SA-3.0'
        assert m.provenance['iterations'] == 100 and m.provenance['seed'] == 0
        assert np.isfinite(m.provenance['final_log_likelihood'])
    assert sum(os.path.getsize(m.file) for m in lib) < 250_000   # 44 features: about 200 kB
