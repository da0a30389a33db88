"""Starting an HMM's EM from equal runs of each take (GaussianHMM init='segments')."""
from fhmm_ros.core import topology as topo
from fhmm_ros.core.hmm import GaussianHMM, segment_transmat, SKIP_SHARE
from fhmm_ros.mocap import Motion
from fhmm_ros.training import build, fit
from fhmm_ros.training.data import TrainingError
import numpy as np
import pytest


def started(model, sequences):
    """Return the model initialised from sequences, before any EM iteration."""
    model._init_params([np.asarray(X, dtype=float) for X in sequences],
                       np.random.default_rng(0))
    return model


def test_each_state_starts_at_the_mean_and_variance_of_its_runs():
    a = np.arange(6, dtype=float)[:, None] * [1.0, -1.0]           # runs [0 1] [2 3] [4 5]
    b = 10 + np.arange(9, dtype=float)[:, None] * [1.0, -1.0]      # runs of 3 frames
    m = started(GaussianHMM(3, min_covar=1e-6, init='segments'), [a, b])
    runs = [np.vstack([a[0:2], b[0:3]]), np.vstack([a[2:4], b[3:6]]), np.vstack([a[4:6], b[6:9]])]
    np.testing.assert_allclose(m.means_, [r.mean(axis=0) for r in runs])
    np.testing.assert_allclose(m.covars_, [r.var(axis=0) for r in runs])
    np.testing.assert_allclose(m.startprob_, [1.0, 0.0, 0.0])
    # 5 frames per state over two takes: stay 1 - 2/5, leave the rest (the last absorbing)
    np.testing.assert_allclose(np.diag(m.transmat_), [0.6, 0.6, 1.0])
    np.testing.assert_allclose(m.transmat_[0], [0.6, 0.4 * (1 - SKIP_SHARE), 0.4 * SKIP_SHARE])
    floored = started(GaussianHMM(3, min_covar=100.0, init='segments'), [a, b])
    assert (floored.covars_ == 100.0).all()


def test_the_transitions_are_a_bakis_chain_that_em_can_still_skip_in():
    frames = np.array([12, 3, 2, 40, 9, 7])
    A = segment_transmat(frames, takes=3)
    np.testing.assert_allclose(A.sum(axis=1), 1.0)
    allowed = topo.transition_mask(6, 'left-to-right')
    assert (A[~allowed] == 0).all() and (A[allowed & (np.eye(6) == 0)] > 0).all()
    assert A[-1, -1] == 1.0 and A[2, 2] == 0.5          # 3 takes leaving 2 frames: at least 0.5
    np.testing.assert_allclose(A[0, 0], 1 - 3 / 12)


def test_it_is_deterministic_and_em_only_climbs_from_it():
    rng = np.random.default_rng(5)
    takes = [np.cumsum(rng.normal(0, 0.3, (int(n), 2)), axis=0) for n in rng.integers(30, 50, 4)]
    fits = [GaussianHMM(5, init='segments', n_iter=8, tol=-np.inf, random_state=seed).fit(takes)
            for seed in (0, 1)]
    for name in ('startprob_', 'transmat_', 'means_', 'covars_'):
        np.testing.assert_array_equal(getattr(fits[0], name), getattr(fits[1], name))
    history = np.array(fits[0].monitor_.history)
    assert (np.diff(history) >= -1e-8 * abs(history[:-1])).all()
    zero = GaussianHMM(5, init='segments', n_iter=0).fit(takes)    # the start itself
    assert sum(map(zero.score, takes)) < sum(map(fits[0].score, takes))
    ergodic = GaussianHMM(4, topology='ergodic', init='segments', n_iter=2).fit(takes)
    np.testing.assert_allclose(ergodic.transmat_.sum(axis=1), 1.0)
    with pytest.raises(ValueError, match='init must be one of'):
        GaussianHMM(3, init='kmeans').fit(takes)


def wave_takes(seed):
    """Return {'wave': three 40-frame random-walk takes on two joints}, as training takes."""
    rng = np.random.default_rng(seed)
    return {'wave': [(f'w{k}', Motion(joint_names=('a', 'b'), rate=30.0, label='wave',
                                      positions=np.cumsum(rng.normal(0, .1, (40, 2)), axis=0)))
                     for k in range(3)]}


def test_training_records_it_and_refuses_it_for_an_fhmm(tmp_path):
    data = wave_takes(6)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=4, iterations=2,
                              progress=False, init='segments')
    assert lib['wave'].provenance['init'] == 'segments'
    again = build.train_library(data, tmp_path / 'again', kind='hmm', states=4, iterations=2,
                                progress=False, init='segments', seed=9)
    np.testing.assert_array_equal(lib['wave'].model.state_means(),
                                  again['wave'].model.state_means())
    with pytest.raises(TrainingError, match='starts an HMM'):
        build.train_library(data, tmp_path / 'f', kind='fhmm', states=3, iterations=1,
                            progress=False, init='segments')
    with pytest.raises(TrainingError, match='init must be'):
        build.train_library(data, tmp_path / 'g', kind='hmm', states=3, iterations=1,
                            progress=False, init='flat')


def test_a_failed_segments_start_is_retried_at_random_and_recorded(tmp_path, monkeypatch):
    def broken(self, sequences, rng):
        raise FloatingPointError('a degenerate run')
    monkeypatch.setattr(GaussianHMM, '_init_from_segments', broken)
    data = wave_takes(7)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=4, iterations=2,
                              progress=False, init='segments')
    provenance = lib['wave'].provenance
    assert provenance['init'] == 'random'
    assert provenance['fit_errors'] == ['FloatingPointError: a degenerate run']
    model, errors = fit.fit_model({'family': 'hmm', 'n_states': 4, 'init': 'segments'},
                                  [m.positions for _, m in data['wave']], iterations=2)
    assert model.init == 'random' and len(errors) == 1
