"""Adding a class to a library: nothing else retrained or rewritten, neighbours re-evaluated."""
import hashlib
import pathlib
import shutil

from fhmm_ros import library
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot, Motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import adapt, train
from fhmm_ros.training import build, data as tdata, extend, hybrid
import numpy as np
import pytest
import yaml

JOINTS = load_robot().joint_names
D = len(JOINTS)
PATTERNS = {'same': np.ones(D), 'split': np.r_[np.ones(D // 2), -np.ones(D - D // 2)]}
CLASSES = {'near_a': ('same', 0.0), 'near_b': ('split', 0.0), 'far_c': ('same', 4.0),
           'far_d': ('split', -4.0)}


def motions(label, pattern, offset, n, rng, frames=60):
    """Make takes: runs of a +-1 cause driving every joint with a sign pattern, offset."""
    out = []
    for k in range(n):
        s, z = 1.0, []
        while len(z) < frames:
            z += [s] * int(rng.integers(3, 8))
            s = -s
        z = np.array(z[:frames])[:, None]
        X = offset + z * PATTERNS[pattern][None, :] + rng.normal(0, 0.3, (frames, D))
        out.append(Motion(joint_names=JOINTS, rate=30.0, label=label, source=f'{label}_{k}',
                          positions=X))
    return out


def digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(pathlib.Path(folder).glob('*.npz'))}


@pytest.fixture(scope='module')
def built(tmp_path_factory):
    """Build a hybrid library (FHMMs for near_a, near_b; HMMs for far_*) and a plain one."""
    root = tmp_path_factory.mktemp('adapt')
    rng = np.random.default_rng(0)
    data = {x: [(m.source, m) for m in motions(x, p, o, 6, rng)] for x, (p, o) in CLASSES.items()}
    lib = build.hybrid_library(data, root / 'hybrid', chains=2, states=2, hmm_states=1,
                               topology='ergodic', iterations=15, progress=False,
                               min_covar=0.02)
    assert sorted(lib.records['hybrid']['fhmm_classes']) == ['near_a', 'near_b']
    assert lib.records['hybrid']['min_covar'] == 0.02
    build.train_library(data, root / 'plain', chains=2, states=2, topology='ergodic',
                        iterations=5, progress=False)
    bags = {}
    for name, (p, o) in {'near_c': ('split', 4.0), 'far_e': ('same', -12.0)}.items():
        bags[name] = root / f'{name}_bag'
        write_bag(motions('demo', p, o, 4, rng), bags[name])
    return root, bags


@pytest.fixture
def lib_copy(built, tmp_path):
    root, bags = built
    shutil.copytree(root / 'hybrid', tmp_path / 'hybrid')
    shutil.copytree(root / 'plain', tmp_path / 'plain')
    return tmp_path, bags


def test_adding_a_class_leaves_every_other_model_file_byte_identical(lib_copy):
    root, bags = lib_copy
    before, space_before = digests(root / 'hybrid'), digests(root / 'hybrid' / hybrid.SPACE)
    old = yaml.safe_load((root / 'hybrid' / 'index.yaml').read_text())
    rc = train.main(['--add', '--models', str(root / 'hybrid'), '--bag', str(bags['near_c']),
                     '--label', 'near_c', '--iterations', '15', '--quiet'])
    assert rc == 0
    after, space_after = digests(root / 'hybrid'), digests(root / 'hybrid' / hybrid.SPACE)
    assert {k: after[k] for k in before} == before and set(after) - set(before) == {'near_c.npz'}
    assert {k: space_after[k] for k in space_before} == space_before
    new = yaml.safe_load((root / 'hybrid' / 'index.yaml').read_text())
    for a, b in zip(old['models'], new['models']):
        assert {k: v for k, v in a.items() if k != 'provenance'} == \
            {k: v for k, v in b.items() if k != 'provenance'}
    lib = load_library(root / 'hybrid')
    assert lib.labels[-1] == 'near_c' and len(lib) == 5
    assert load_library(root / 'hybrid' / hybrid.SPACE).labels[-1] == 'near_c'


def test_a_class_close_to_an_hmm_class_gets_an_fhmm_and_marks_it_stale(lib_copy):
    root, bags = lib_copy
    assert adapt.main(['--models', str(root / 'hybrid'), '--bag', str(bags['near_c']),
                       '--label', 'near_c', '--iterations', '15', '--quiet']) == 0
    lib = load_library(root / 'hybrid')
    record = lib.records['adaptations'][-1]
    assert record['added'] == 'near_c' and record['nearest'] == 'far_c'
    assert lib['near_c'].kind == 'fhmm' and record['choice'] == 'fhmm'
    assert record['distance'] < record['threshold']
    assert record['stale'] == ['far_c']
    checked = {e['label']: e for e in record['neighbours_reevaluated']}
    assert checked['far_c']['rule_now'] == 'fhmm' and checked['far_c']['kept'] == 'hmm'
    assert lib['far_c'].kind == 'hmm'                      # kept, not retrained
    again = lib['far_c'].provenance['hybrid']['reevaluated']
    assert again['now_nearest'] == 'near_c' and again['stale'] is True
    assert 'retrain' in again['reason']
    d = lib.records['hybrid']['distance']
    assert d['labels'][-1] == 'near_c' and np.array(d['matrix']).shape == (5, 5)
    assert 'near_c' in lib.records['hybrid']['fhmm_classes']
    assert lib['near_c'].provenance['min_covar'] == 0.02     # the library's variance floor
    assert lib['near_c'].model.covars_.min() >= 0.02 - 1e-12


def test_a_far_class_gets_an_hmm_and_changes_no_neighbour(lib_copy):
    root, bags = lib_copy
    items = tdata.bag_motions([bags['far_e']], 'far_e', 30.0)['far_e']
    lib, add = extend.add_to_library(root / 'hybrid', items, 'far_e', iterations=15)
    assert lib['far_e'].kind == 'hmm' and add.record['choice'] == 'hmm'
    assert add.record['distance'] >= add.record['threshold']
    assert add.record['neighbours_reevaluated'] == [] and add.record['stale'] == []
    assert all('reevaluated' not in m.provenance['hybrid'] for m in lib)
    assert lib['far_e'].provenance['trainer'] == 'fhmm_ros.tools.adapt'
    assert lib['far_e'].provenance['hybrid']['nearest'] == add.record['nearest']


def test_a_plain_library_gets_a_model_of_its_shared_shape(lib_copy):
    root, bags = lib_copy
    before = digests(root / 'plain')
    assert adapt.main(['--models', str(root / 'plain'), '--bag', str(bags['near_c']),
                       '--label', 'near_c', '--iterations', '5', '--quiet']) == 0
    lib = load_library(root / 'plain')
    assert (lib['near_c'].kind, lib['near_c'].chains, lib['near_c'].states) == ('fhmm', 2, 2)
    assert {k: v for k, v in digests(root / 'plain').items() if k in before} == before
    assert lib.records['adaptations'][-1]['nearest'] == 'far_c'


def test_an_existing_label_or_missing_option_is_refused(lib_copy, capsys):
    root, bags = lib_copy
    assert adapt.main(['--models', str(root / 'hybrid'), '--bag', str(bags['near_c']),
                       '--label', 'far_c', '--quiet']) == 1
    assert 'already in the library' in capsys.readouterr().err
    with pytest.raises(SystemExit):
        train.main(['--add', '--models', str(root / 'hybrid'), '--label', 'x'])


def test_records_survive_a_round_trip_and_reserved_keys_are_refused(tmp_path):
    model = library.build_model('hmm', 1, 1, 'ergodic', {
        'startprob': np.ones(1), 'transmat': np.ones((1, 1)), 'means': np.zeros((1, 2)),
        'covars': np.ones((1, 2))})
    m = library.MotionModel(label='x', model=model, joint_names=('a', 'b'), rate_hz=30.0)
    lib = library.save_library(tmp_path / 'lib', [m], records={'note': {'k': [1, 2]}})
    assert lib.records == {'note': {'k': [1, 2]}}
    assert yaml.safe_load((tmp_path / 'lib' / 'index.yaml').read_text())['schema_version'] == 1
    with pytest.raises(library.LibraryError, match='reserved'):
        library.save_library(tmp_path / 'other', [m], records={'models': []})


def test_a_class_added_to_a_replayed_library_is_trained_by_its_recipe(tmp_path):
    """Speeds and the segments start come from the library; the model is train_library's."""
    rng = np.random.default_rng(4)
    data = {x: [(m.source, m) for m in motions(x, p, o, 4, rng)]
            for x, (p, o) in CLASSES.items() if x.startswith('far')}
    recipe = {'kind': 'hmm', 'states': 3, 'topology': 'left-to-right', 'iterations': 4,
              'progress': False, 'min_covar': 0.02, 'init': 'segments', 'speeds': (0.8, 1.25)}
    build.train_library(data, tmp_path / 'lib', **recipe)
    new = [(m.source, m) for m in motions('near_a', 'same', 0.0, 4, rng)]
    lib, add = extend.add_to_library(tmp_path / 'lib', new, 'near_a', iterations=4)
    p = lib['near_a'].provenance
    assert (p['speeds'], p['init'], p['min_covar']) == ([0.8, 1.25], 'segments', 0.02)
    assert p['takes'] == [name for name, _ in new]            # the takes, not the replays
    alone = build.train_library({'near_a': new}, tmp_path / 'alone', **recipe)['near_a']
    assert alone.provenance['speeds'] == p['speeds']
    for a, b in zip(alone.model.chain_parameters(), lib['near_a'].model.chain_parameters()):
        for x, y in zip(a, b):
            np.testing.assert_allclose(x, y, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(alone.model.state_means(), lib['near_a'].model.state_means(),
                               rtol=1e-9, atol=1e-12)
    assert p['final_log_likelihood_per_frame'] == pytest.approx(
        alone.provenance['final_log_likelihood_per_frame'], rel=1e-9)


def test_a_library_of_mixed_speeds_is_refused(tmp_path):
    rng = np.random.default_rng(5)
    data = {x: [(m.source, m) for m in motions(x, p, o, 3, rng)] for x, (p, o) in CLASSES.items()}
    build.train_library({x: data[x] for x in ('near_a', 'far_c')}, tmp_path / 'lib',
                        kind='hmm', states=2, iterations=2, progress=False, speeds=(1.25,))
    extend.add_to_library(tmp_path / 'lib', data['far_d'], 'far_d', iterations=2)
    assert load_library(tmp_path / 'lib')['far_d'].provenance['speeds'] == [1.25]
    other = build.train_library({'near_b': data['near_b']}, tmp_path / 'other', kind='hmm',
                                states=2, iterations=2, progress=False, speeds=(0.8,))
    mixed = load_library(tmp_path / 'lib').models + other.models
    with pytest.raises(ValueError, match='different speeds'):
        extend.shared_speeds(mixed)
    assert extend.shared_speeds(other) == (0.8,)
    assert extend.shared_init(other) is None
