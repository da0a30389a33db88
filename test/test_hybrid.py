"""train --hybrid: FHMMs only for classes with a close neighbour, and the index says why."""
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot, Motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import train
from fhmm_ros.training import data as tdata, hybrid
import numpy as np
import pytest

JOINTS = load_robot().joint_names
D = len(JOINTS)
# Two classes whose per-joint means and variances are identical (a 1-state HMM cannot tell
# them apart: every joint is +-1 around 0) but whose joints move together or in opposition
# (a 2 x 2 FHMM sees it), and two classes far from everything.
PATTERNS = {'same': np.ones(D), 'split': np.r_[np.ones(D // 2), -np.ones(D - D // 2)]}
CLASSES = {'near_a': ('same', 0.0), 'near_b': ('split', 0.0), 'far_c': ('same', 4.0),
           'far_d': ('split', -4.0)}
SHAPE = ['--chains', '2', '--states', '2', '--hmm-states', '1', '--topology', 'ergodic',
         '--iterations', '15', '--quiet']


def take(pattern, offset, rng, frames=60, noise=0.3):
    """Make runs of a +-1 cause driving every joint with the class's sign pattern."""
    s, z = 1.0, []
    while len(z) < frames:
        z += [s] * int(rng.integers(3, 8))
        s = -s
    z = np.array(z[:frames])[:, None]
    return offset + z * PATTERNS[pattern][None, :] + rng.normal(0, noise, (frames, D))


def motions(label, n, rng, pattern=None, offset=None):
    p, o = CLASSES.get(label, (pattern, offset))
    return [Motion(joint_names=JOINTS, rate=30.0, label=label, source=f'{label}_{k}',
                   positions=take(p, o, rng)) for k in range(n)]


@pytest.fixture(scope='module')
def hybrid_lib(tmp_path_factory):
    """Train a hybrid library with the train tool from a folder of bags per label."""
    root = tmp_path_factory.mktemp('hybrid')
    rng = np.random.default_rng(0)
    for label in CLASSES:
        for k, motion in enumerate(motions(label, 6, rng)):
            write_bag([motion], root / 'bags' / label / f'{label}{k}')
    rc = train.main([str(root / 'bags'), '--out', str(root / 'lib'), '--hybrid', *SHAPE])
    assert rc == 0
    return root / 'lib'


def test_only_the_two_close_classes_get_fhmms(hybrid_lib):
    lib = load_library(hybrid_lib)
    kinds = {m.label: m.kind for m in lib}
    assert kinds == {'near_a': 'fhmm', 'near_b': 'fhmm', 'far_c': 'hmm', 'far_d': 'hmm'}
    assert lib['near_a'].chains == 2 and lib['far_c'].states == 1
    assert sorted(lib.records['hybrid']['fhmm_classes']) == ['near_a', 'near_b']


def test_each_model_records_its_neighbour_distance_and_the_threshold(hybrid_lib):
    lib = load_library(hybrid_lib)
    threshold = lib.records['hybrid']['threshold']
    assert 0 < threshold < np.inf
    for m in lib:
        why = m.provenance['hybrid']
        assert why['choice'] == m.kind and why['threshold'] == threshold
        assert (why['distance'] < threshold) == (m.kind == 'fhmm')
        assert why['nearest'] in lib and why['nearest'] != m.label
        assert why['nearest'] in why['reason'] and m.kind.upper() in why['reason']
    assert lib['near_a'].provenance['hybrid']['nearest'] == 'near_b'
    assert lib['near_b'].provenance['hybrid']['nearest'] == 'near_a'


def test_index_records_the_distance_space_and_the_heldout_sweep(hybrid_lib):
    record = load_library(hybrid_lib).records['hybrid']
    labels = record['distance']['labels']
    d = np.array(record['distance']['matrix'])
    assert labels == sorted(CLASSES) and d.shape == (4, 4)
    np.testing.assert_allclose(d, d.T)
    i, j = labels.index('near_a'), labels.index('near_b')
    assert d[i, j] < 0.1 * min(d[i, k] for k in range(4) if k not in (i, j))
    sweep = record['heldout']['sweep']
    chosen = next(r for r in sweep if r['n_fhmm'] == record['heldout']['chosen'])
    assert chosen['fhmm_classes'] == ['near_a', 'near_b']
    assert chosen['accuracy'] == max(r['accuracy'] for r in sweep)
    assert all(r['accuracy'] < chosen['accuracy'] for r in sweep if r['n_fhmm'] < 2)
    assert record['hmm'] == 'hmm:1' and record['fhmm'] == 'fhmm:2x2'


def test_the_hmm_space_of_every_class_is_saved_beside_the_library(hybrid_lib):
    space = load_library(hybrid_lib / hybrid.SPACE)
    assert space.labels == sorted(CLASSES)
    assert all(m.kind == 'hmm' and m.states == 1 for m in space)
    lib = load_library(hybrid_lib)
    for label in ('far_c', 'far_d'):      # an HMM-only class keeps its space model
        np.testing.assert_array_equal(space[label].model.means_, lib[label].model.means_)


def test_threshold_sits_between_the_kth_and_next_distances():
    assert hybrid.threshold_between([0.5, 2.0, 8.0], 0) == 0.0
    assert hybrid.threshold_between([0.5, 2.0, 8.0], 3) == np.inf
    assert hybrid.threshold_between([8.0, 0.5, 2.0], 1) == pytest.approx(1.0)
    assert hybrid.threshold_between([0.5, 2.0, 8.0], 2) == pytest.approx(4.0)


def test_sweep_prefers_fewer_fhmms_on_ties_and_never_splits_mutual_neighbours():
    labels = ['a', 'b', 'c']
    nearest = {'a': ('b', 1.0), 'b': ('a', 1.0), 'c': ('a', 9.0)}
    truth = [0, 1, 2]
    S_h = np.array([[0.0, 0.1, -9], [0.0, 0.1, -9], [-9, -9, 0.0]])    # a taken for b
    S_f = np.array([[1.0, -5, -9], [-5, 1.0, -9], [-9, -9, 0.0]])      # FHMMs tell them apart
    params = {x: (10, 100) for x in labels}
    rows, best = hybrid.sweep(labels, nearest, S_h, S_f, truth, params)
    assert [r['n_fhmm'] for r in rows] == [0, 2, 3]       # k = 1 would split a from b
    assert rows[best]['n_fhmm'] == 2 and rows[best]['accuracy'] == 1.0
    assert rows[best]['n_params'] == 210 and rows[0]['accuracy'] < 1.0


def test_leave_one_group_out_folds_never_empty_a_class():
    items = {'x': [('HDM_bd_x_1', None), ('HDM_bk_x_2', None), ('HDM_bk_x_3', None)],
             'y': [('HDM_bd_y_1', None), ('HDM_bd_y_2', None)]}
    parts, found = hybrid.inner_folds(items, 3, 0, tdata.group_function(r'HDM_([a-z]+)_'))
    assert found == ['bd', 'bk']
    assert parts[0] == {'x': [0], 'y': []} and parts[1] == {'x': [1, 2], 'y': []}
    parts, found = hybrid.inner_folds(items, 3, 0, None)
    assert found is None
    for label, takes in items.items():
        tested = sorted(i for p in parts for i in p.get(label, []))
        assert tested == list(range(len(takes)))


def test_group_by_needs_a_capture_group():
    with pytest.raises(tdata.TrainingError, match='capture group'):
        tdata.group_function('HDM_')
    assert tdata.group_function(r'HDM_([a-z]+)_')('HDM_dg_squat_001.amc') == 'dg'
    assert tdata.group_function(r'HDM_([a-z]+)_')('other.amc') is None
