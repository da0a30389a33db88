"""Frames that scaled filtering cannot represent are handled exactly (log-space fallback)."""
import itertools

from fhmm_ros.core import chains, logspace
from fhmm_ros.core import FactorialHMM, GaussianHMM
from hmmlearn.hmm import GaussianHMM as HmmlearnHMM
import numpy as np
from oracles import enumerate_paths, enumerated_statistics, random_fhmm_params
import pytest
from scipy.special import logsumexp
from scipy.stats import norm


def jumping_hmm(n_states=12):
    """Left-to-right chain pinned to state 0, then data only the far states explain."""
    model = GaussianHMM(n_states=n_states, topology='left-to-right')
    model.startprob_ = np.eye(n_states)[0]
    A = 0.8 * np.eye(n_states) + 0.2 * np.eye(n_states, k=1)
    A[-1, -1] = 1.0
    model.transmat_ = A
    model.means_ = 3.0 * np.arange(n_states, dtype=float)[:, None]
    model.covars_ = np.full((n_states, 1), 1e-3)
    X = np.concatenate([np.zeros((5, 1)), np.full((40, 1), 3.0 * (n_states - 1))])
    return model, X


def log_forward_oracle(model, X):
    """Return log P(X) by a plain log-space forward pass over scipy densities."""
    sd = np.sqrt(model.covars_[:, 0])
    lb = np.array([norm.logpdf(x[0], model.means_[:, 0], sd) for x in X])
    with np.errstate(divide='ignore'):
        la, lA = np.log(model.startprob_) + lb[0], np.log(model.transmat_)
    for t in range(1, len(X)):
        la = logsumexp(la[:, None] + lA, axis=0) + lb[t]
    return logsumexp(la)


def test_score_is_exact_when_the_filter_dropped_the_winning_states():
    model, X = jumping_hmm()
    assert model.score(X) == pytest.approx(log_forward_oracle(model, X), rel=1e-12)


def test_posteriors_have_no_nan_and_equal_hmmlearn_log_space():
    model, X = jumping_hmm()
    ref = HmmlearnHMM(n_components=12, covariance_type='diag', init_params='', params='',
                      implementation='log')
    ref.startprob_, ref.transmat_ = model.startprob_, model.transmat_
    ref.means_, ref.covars_ = model.means_, model.covars_
    post = model.posteriors(X)
    assert np.all(np.isfinite(post.gamma))
    np.testing.assert_allclose(post.gamma, ref.predict_proba(X), atol=1e-8)
    assert post.log_likelihood == pytest.approx(ref.score(X), rel=1e-12)


def test_em_on_a_jumping_sequence_keeps_finite_parameters():
    model, X = jumping_hmm()
    fitted = GaussianHMM(n_states=12, n_iter=5, random_state=0).fit([X, X[::-1].copy()])
    params = (fitted.transmat_, fitted.means_, fitted.covars_)
    assert all(np.all(np.isfinite(p)) for p in params)


def test_factorial_score_is_exact_after_a_jump():
    rng = np.random.default_rng(1)
    pi, A, W, C = random_fhmm_params(rng, 2, 5, 2, 'left-to-right')
    model = FactorialHMM(n_chains=2, n_states=5)
    model.startprob_, model.transmat_, model.covars_ = pi, A, np.full(2, 1e-3)
    model.means_ = W * 4.0
    far = model.means_[0, -1] + model.means_[1, -1]
    X = np.concatenate([np.tile(model.means_[0, 0] + model.means_[1, 0], (4, 1)),
                        np.tile(far, (20, 1))])
    kron_pi = np.kron(pi[0], pi[1])
    kron_A = np.kron(A[0], A[1])
    means = (model.means_[0][:, None, :] + model.means_[1][None, :, :]).reshape(-1, 2)
    ref = HmmlearnHMM(n_components=25, covariance_type='diag', init_params='', params='',
                      implementation='log')
    ref.startprob_, ref.transmat_, ref.means_ = kron_pi, kron_A, means
    ref.covars_ = np.tile(model.covars_, (25, 1))
    assert model.score(X) == pytest.approx(ref.score(X), rel=1e-12)
    post = model.posteriors(X)
    np.testing.assert_allclose(post.gamma.reshape(len(X), -1), ref.predict_proba(X), atol=1e-8)


@pytest.mark.parametrize('topology', ['ergodic', 'left-to-right'])
def test_log_space_posteriors_equal_enumeration(topology):
    rng = np.random.default_rng(7)
    pi, A, W, C = random_fhmm_params(rng, 2, 3, 2, topology)
    model = FactorialHMM(n_chains=2, n_states=3, topology=topology)
    model.startprob_, model.transmat_, model.means_, model.covars_ = pi, A, W, C
    X = rng.normal(0.0, 2.0, (4, 2))
    log_p, marg, trans, _ = enumerated_statistics(*enumerate_paths(X, pi, A, W, C), 3)
    arrays = logspace.posterior_arrays(model.log_emissions(X), list(pi), list(A))
    post = chains.Posteriors.from_log_space(arrays, list(A), [3, 3])
    assert post.log_likelihood == pytest.approx(log_p, rel=1e-12)
    for m in range(2):
        np.testing.assert_allclose(post.chain_marginals(m), marg[m], atol=1e-12)
        np.testing.assert_allclose(post.two_slice_counts(m), trans[m], atol=1e-12)
    chunks = [model._log_emissions(X[:2]), model._log_emissions(X[2:])]
    assert logspace.log_likelihood(chunks, list(pi), list(A)) == pytest.approx(log_p, rel=1e-12)


def test_a_dropped_reachable_state_that_wins_later_sends_the_sequence_to_log_space():
    # Five left-to-right states pinned to state 0. Frame 1 underflows states 1-4 to exactly 0
    # (1000 nats worse) while state 0 keeps the normaliser healthy; frames 2-4 are explained
    # by states 3-4 (reachable through state 1 or 2) 600 nats better than by state 0, yet the
    # filter gives them probability 0. No normaliser underflows, so only the dropped-state
    # check can catch it; over three frames the far states win the posterior.
    A = np.zeros((5, 5))
    for i in range(5):
        for j, p in ((i, 0.6), (i + 1, 0.3), (i + 2, 0.1)):
            if j < 5:
                A[i, j] += p
    A /= A.sum(axis=1, keepdims=True)
    pi = np.eye(5)[0]
    far = [0.0, -1000, -1000, 600.0, 600.0]
    log_b = np.array([[0.0, -1000, -1000, -1000, -1000]] * 2 + [far] * 3)
    near_only = log_b[:2]
    post, short = chains.forward_backward([log_b, near_only], [pi], [A])
    with np.errstate(divide='ignore'):
        lpi, lA = np.log(pi), np.log(A)
    paths = list(itertools.product(range(5), repeat=len(log_b)))
    log_w = np.array([lpi[s[0]] + sum(lA[a, b] for a, b in zip(s, s[1:]))
                      + sum(log_b[t, k] for t, k in enumerate(s)) for s in paths])
    oracle = logsumexp(log_w)
    gamma_last = np.zeros(5)
    for s, w in zip(paths, log_w):
        gamma_last[s[-1]] += np.exp(w - oracle)
    assert post.log_likelihood == pytest.approx(oracle, rel=1e-12)
    np.testing.assert_allclose(post.gamma[-1], gamma_last, atol=1e-12)
    assert post.gamma[-1, 3:].sum() > 0.99            # the scaled filter alone says 0
    assert short.log_likelihood == pytest.approx(
        logspace.log_likelihood([near_only], [pi], [A]), rel=1e-12)
