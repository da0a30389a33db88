"""train --select: each label's model shape chosen by BIC or held-out likelihood, and recorded."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot, Motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import train
from fhmm_ros.training import build, fit
import numpy as np
import pytest

JOINTS = load_robot().joint_names
D = len(JOINTS)


def three_state_truth():
    """Return a 3-state ergodic HMM on the robot's 20 joints, states far apart."""
    rng = np.random.default_rng(0)
    truth = GaussianHMM(n_states=3, topology='ergodic')
    truth.startprob_ = np.array([1.0, 0.0, 0.0])
    truth.transmat_ = np.array([[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.1, 0.0, 0.9]])
    truth.means_ = rng.normal(0.0, 1.0, (3, D))
    truth.covars_ = np.full((3, D), 0.1)
    return truth


def two_chain_truth():
    """Return a 2 x 2 ergodic FHMM on 20 joints: two independent causes adding up."""
    rng = np.random.default_rng(1)
    truth = FactorialHMM(n_chains=2, n_states=2, topology='ergodic')
    truth.startprob_ = np.full((2, 2), 0.5)
    truth.transmat_ = np.array([[[0.9, 0.1], [0.1, 0.9]], [[0.8, 0.2], [0.2, 0.8]]])
    truth.means_ = rng.normal(0.0, 1.0, (2, 2, D))
    truth.covars_ = np.full(D, 0.1)
    return truth


def takes(truth, label, n=5, frames=60, seed=0):
    return [Motion(joint_names=JOINTS, rate=30.0, label=label, source=f'{label}_{k}',
                   positions=truth.sample(frames, random_state=seed * 100 + k)[0])
            for k in range(n)]


@pytest.fixture(scope='module')
def three_state_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp('select') / 'three_bag'
    write_bag(takes(three_state_truth(), 'three'), bag)
    return bag


@pytest.mark.parametrize('criterion', ['bic', 'heldout'])
def test_train_select_recovers_the_generating_number_of_states(three_state_bag, tmp_path,
                                                               criterion):
    out = tmp_path / 'lib'
    rc = train.main(['--bag', str(three_state_bag), '--label', 'three', '--out', str(out),
                     '--select', criterion, '--candidates', 'hmm:1,3,6',
                     '--topology', 'ergodic', '--iterations', '20', '--restarts', '2',
                     '--quiet'])
    assert rc == 0
    m = load_library(out)['three']
    assert (m.kind, m.states) == ('hmm', 3)
    record = m.provenance['selection']
    assert record['criterion'] == criterion and record['chosen'] == 'hmm:3'
    assert [r['candidate'] for r in record['table']] == ['hmm:1', 'hmm:3', 'hmm:6']
    assert all(np.isfinite(r['bic']) for r in record['table'])
    if criterion == 'heldout':
        best = max(record['table'], key=lambda r: r['heldout_ll_per_frame'])
        assert best['candidate'] == 'hmm:3'
    else:
        assert 'heldout_ll_per_frame' not in record['table'][0]


def test_bic_selection_finds_two_chains_in_two_independent_causes(tmp_path):
    data = {'two': [(m.source, m) for m in takes(two_chain_truth(), 'two')]}
    candidates = fit.parse_specs('fhmm:1x2,2x2,1x4,3x2', 'ergodic')
    lib = build.select_library(data, tmp_path / 'lib', candidates, 'bic', iterations=20,
                               restarts=2, progress=False)
    m = lib['two']
    assert (m.kind, m.chains, m.states) == ('fhmm', 2, 2)
    assert m.provenance['selection']['chosen_by_bic'] == 'fhmm:2x2'


def test_selected_model_provenance_is_that_of_the_saved_parameters(tmp_path):
    data = {'three': [(m.source, m) for m in takes(three_state_truth(), 'three', n=3)]}
    candidates = fit.parse_specs('hmm:2,3', 'ergodic')
    m = build.select_library(data, tmp_path / 'lib', candidates, 'bic', iterations=5,
                             progress=False)['three']
    total = sum(m.model.score(motion.positions) for _, motion in data['three'])
    assert total == pytest.approx(m.provenance['final_log_likelihood'], rel=1e-9)
    row = next(r for r in m.provenance['selection']['table'] if r['candidate'] == 'hmm:3')
    assert row['n_params'] == m.model.n_params


def test_candidate_specs_parse_and_bad_ones_are_refused():
    parsed = fit.parse_specs('fhmm:2x5, 10, 3x4; hmm:15')
    assert [fit.spec_name(c) for c in parsed] == ['fhmm:2x5', 'fhmm:2x10', 'fhmm:3x4',
                                                  'hmm:15']
    assert parsed[0] == {'family': 'fhmm', 'n_chains': 2, 'n_states': 5,
                         'topology': 'left-to-right'}
    for bad in ('lstm:4', 'hmm:2x3', 'fhmm:', 'fhmm:a', 'hmm:0', ''):
        with pytest.raises(ValueError, match='candidates'):
            fit.parse_specs(bad)


def test_bad_candidates_on_the_command_line_exit_with_an_error(three_state_bag, tmp_path,
                                                               capsys):
    rc = train.main(['--bag', str(three_state_bag), '--label', 'three', '--out',
                     str(tmp_path / 'lib'), '--select', 'bic', '--candidates', 'hmm:2x2',
                     '--quiet'])
    assert rc == 1 and 'candidates' in capsys.readouterr().err


def test_heldout_selection_needs_two_takes_per_label(tmp_path):
    data = {'one': [(m.source, m) for m in takes(three_state_truth(), 'one', n=1)]}
    with pytest.raises(ValueError, match='at least 2 takes'):
        build.select_library(data, tmp_path / 'lib', fit.parse_specs('hmm:2'),
                             'heldout', iterations=2, progress=False)
