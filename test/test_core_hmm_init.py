"""Starting EM from equal runs of each take (GaussianHMM and FactorialHMM init='segments')."""
from fhmm_ros.core import topology as topo
from fhmm_ros.core.fhmm import FactorialHMM, staggered_runs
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


def test_training_records_it_for_an_hmm_and_an_fhmm(tmp_path):
    data = wave_takes(6)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=4, iterations=2,
                              progress=False, init='segments')
    assert lib['wave'].provenance['init'] == 'segments'
    again = build.train_library(data, tmp_path / 'again', kind='hmm', states=4, iterations=2,
                                progress=False, init='segments', seed=9)
    np.testing.assert_array_equal(lib['wave'].model.state_means(),
                                  again['wave'].model.state_means())
    fhmms = [build.train_library(data, tmp_path / f'f{seed}', kind='fhmm', states=3,
                                 iterations=2, progress=False, init='segments', seed=seed)
             for seed in (0, 9)]
    assert fhmms[0]['wave'].provenance['init'] == 'segments'
    np.testing.assert_array_equal(fhmms[0]['wave'].model.chain_means()[1],
                                  fhmms[1]['wave'].model.chain_means()[1])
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


# -- FactorialHMM -----------------------------------------------------------------------------
def test_staggered_runs_cut_each_chain_into_equal_runs_shifted_by_its_share():
    np.testing.assert_array_equal(staggered_runs(6, 3, 0.0), [0, 0, 1, 1, 2, 2])
    np.testing.assert_array_equal(staggered_runs(6, 3, 0.5), [0, 1, 1, 2, 2, 2])
    np.testing.assert_array_equal(staggered_runs(5, 1, 0.5), [0] * 5)


def test_one_chain_starts_where_the_hmm_starts():
    rng = np.random.default_rng(3)
    takes = [np.cumsum(rng.normal(0, 0.3, (int(n), 3)), axis=0) for n in (31, 44, 52)]
    hmm = started(GaussianHMM(6, init='segments'), takes)
    fhmm = started(FactorialHMM(1, 6, init='segments'), takes)
    np.testing.assert_allclose(fhmm.means_[0], hmm.means_, atol=1e-12)
    np.testing.assert_allclose(fhmm.transmat_[0], hmm.transmat_)
    np.testing.assert_allclose(fhmm.startprob_[0], hmm.startprob_)
    Y = np.concatenate(takes)
    state = np.concatenate([staggered_runs(len(X), 6, 0.0) for X in takes])
    np.testing.assert_allclose(fhmm.covars_, np.maximum(
        ((Y - hmm.means_[state]) ** 2).mean(axis=0), fhmm.min_covar))   # pooled, not per state


def test_two_staggered_chains_start_as_one_finer_staircase():
    # 8-frame takes: chain 0 (2 states) cuts after frame 4, chain 1 (shifted by half a run)
    # after frame 2; their sums fit the 3 levels exactly, which one 2-state chain cannot
    steps = np.array([0.0, 0, 1, 1, 3, 3, 3, 3])[:, None] * [1.0, -2.0]
    takes = [steps, steps.copy()]
    model = started(FactorialHMM(2, 2, min_covar=1e-9, init='segments'), takes)
    means = model.chain_means()
    runs = staggered_runs(8, 2, 0.0), staggered_runs(8, 2, 0.5)
    fitted = means[0][runs[0]] + means[1][runs[1]]
    np.testing.assert_allclose(fitted, steps, atol=1e-9)
    np.testing.assert_allclose(model.covars_, 1e-9)              # no residual: the floor
    assert not np.allclose(means[0], means[1])                     # the chains differ
    one = started(GaussianHMM(2, min_covar=1e-9, init='segments'), takes)
    assert ((steps - one.means_[runs[0]]) ** 2).mean() > 0.1


def test_an_fhmm_from_segments_is_deterministic_and_em_only_climbs():
    rng = np.random.default_rng(8)
    takes = [np.cumsum(rng.normal(0, 0.3, (int(n), 2)), axis=0) for n in rng.integers(30, 50, 4)]
    fits = [FactorialHMM(2, 4, init='segments', n_iter=6, tol=-np.inf, random_state=seed)
            .fit(takes) for seed in (0, 1)]
    for a, b in zip(fits[0].chain_means(), fits[1].chain_means()):
        np.testing.assert_array_equal(a, b)
    history = np.array(fits[0].monitor_.history)
    assert (np.diff(history) >= -1e-8 * abs(history[:-1])).all()
    zero = FactorialHMM(2, 4, init='segments', n_iter=0).fit(takes)
    assert sum(map(zero.score, takes)) < sum(map(fits[0].score, takes))
    ergodic = FactorialHMM(2, 3, topology='ergodic', init='segments', n_iter=2).fit(takes)
    for A in ergodic.transmat_:
        np.testing.assert_allclose(A.sum(axis=1), 1.0)
    with pytest.raises(ValueError, match='init must be one of'):
        FactorialHMM(2, 3, init='kmeans').fit(takes)
