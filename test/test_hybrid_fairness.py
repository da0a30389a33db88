"""
Recognition across mixed model types is fair: HMMs and FHMMs are scored on one scale.

Every model reports the exact log density of the frames divided by their number (no
variational bound, no penalty). The oracle: an FHMM and the HMM on its joint state space
(Kronecker transitions, summed means, shared covariance) are the same distribution, so a mixed
library must give them the same score in classify, Library.classify and the recognizer engine.
"""
import json

from fhmm_ros import library
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.emissions import joint_means
from fhmm_ros.core.engine import StreamRecognizer
from fhmm_ros.tools import classify
import numpy as np
import pytest

D = 4
NAMES = tuple(f'j{i}' for i in range(D))


def random_fhmm(seed):
    rng = np.random.default_rng(seed)
    f = FactorialHMM(n_chains=2, n_states=3, topology='ergodic')
    f.startprob_ = rng.dirichlet(np.ones(3), size=2)
    f.transmat_ = rng.dirichlet(np.ones(3), size=(2, 3))
    f.means_ = rng.normal(0.0, 1.0, (2, 3, D))
    f.covars_ = rng.uniform(0.2, 0.5, D)
    return f


def joint_state_hmm(f):
    """Return the GaussianHMM over the FHMM's 9 joint states: the same distribution."""
    h = GaussianHMM(n_states=9, topology='ergodic')
    h.startprob_ = np.kron(f.startprob_[0], f.startprob_[1])
    h.transmat_ = np.kron(f.transmat_[0], f.transmat_[1])
    h.means_ = joint_means(list(f.means_))
    h.covars_ = np.tile(f.covars_, (9, 1))
    return h


def motion_model(label, model):
    return library.MotionModel(label=label, model=model, joint_names=NAMES, rate_hz=30.0)


@pytest.fixture(scope='module')
def twins():
    f = random_fhmm(0)
    X = f.sample(80, random_state=1)[0]
    return f, joint_state_hmm(f), X


def test_an_fhmm_and_its_joint_state_hmm_score_the_same(twins):
    f, h, X = twins
    assert f.score(X) == pytest.approx(h.score(X), rel=1e-10)
    assert f.n_params < h.n_params     # same density, fewer free parameters


def test_mixed_library_gives_twins_the_same_score_per_frame(twins):
    f, h, X = twins
    lib = library.Library([motion_model('as_fhmm', f), motion_model('as_hmm', h)])
    scores = lib.log_likelihoods(X)
    assert scores['as_fhmm'] == pytest.approx(scores['as_hmm'], rel=1e-10)
    assert scores['as_fhmm'] == pytest.approx(f.score(X) / len(X), rel=1e-12)


def test_recognizer_engine_gives_twins_the_same_score_in_both_modes(twins):
    f, h, X = twins
    lib = library.Library([motion_model('as_fhmm', f), motion_model('as_hmm', h)])
    for mode in ('segment', 'window'):
        engine = StreamRecognizer(lib, mode=mode, window_s=1.0, min_duration_s=0.0)
        for k, y in enumerate(X):
            engine.push(k / 30.0, y)
        result = engine.current()
        assert result.log_likelihoods[0] == pytest.approx(result.log_likelihoods[1], rel=1e-9)
        if mode == 'segment':
            assert result.log_likelihoods[0] == pytest.approx(f.score(X) / len(X), rel=1e-9)


def test_classify_tool_reports_twins_equal_in_a_saved_mixed_library(twins, tmp_path, capsys,
                                                                    monkeypatch):
    f, h, X = twins
    saved = library.save_library(tmp_path / 'lib', [motion_model('as_fhmm', f),
                                                    motion_model('as_hmm', h)])
    assert {m.label: m.kind for m in saved} == {'as_fhmm': 'fhmm', 'as_hmm': 'hmm'}

    class Take:
        joint_names, positions = NAMES, X
    monkeypatch.setattr(classify, 'motions_of', lambda path, rate, tilt=False: [(None, Take)])
    assert classify.main(['--models', str(tmp_path / 'lib'), 'take.amc']) == 0
    out = json.loads(capsys.readouterr().out)
    ll = out['log_likelihoods']
    assert ll['as_fhmm'] == pytest.approx(ll['as_hmm'], rel=1e-10)


def two_classes():
    """Class p: one broad cluster; class q: four tight clusters made by two additive causes."""
    rng = np.random.default_rng(3)
    q = random_fhmm(4)
    q.covars_ = np.full(D, 0.05)
    p = GaussianHMM(n_states=1, topology='ergodic')
    p.startprob_, p.transmat_ = np.ones(1), np.ones((1, 1))
    p.means_ = q.means_.sum(axis=0).mean(axis=0, keepdims=True) + 0.5
    p.covars_ = np.full((1, D), 1.0)
    takes = {'p': [p.sample(60, random_state=rng)[0] for _ in range(6)],
             'q': [q.sample(60, random_state=rng)[0] for _ in range(6)]}
    return takes


@pytest.mark.parametrize('p_kind, q_kind', [('hmm', 'fhmm'), ('fhmm', 'hmm')])
def test_held_out_takes_win_whether_their_class_is_an_hmm_or_an_fhmm(p_kind, q_kind):
    takes = two_classes()
    kinds = {'p': p_kind, 'q': q_kind}
    models = []
    for label, seqs in takes.items():
        if kinds[label] == 'hmm':
            model = GaussianHMM(n_states=4, topology='ergodic', n_iter=20, random_state=0)
        else:
            model = FactorialHMM(n_chains=2, n_states=2, topology='ergodic', n_iter=20,
                                 random_state=0)
        models.append(motion_model(label, model.fit(seqs[:4])))
    lib = library.Library(models)
    for label, seqs in takes.items():
        for X in seqs[4:]:
            assert lib.classify(X)[0] == label
            engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0)
            for k, y in enumerate(X):
                engine.push(k / 30.0, y)
            assert engine.current().label == label
