"""
Exactness where scaled filtering underflows: the core against brute log-space oracles.

Each case is one the scaled recursions alone get wrong (an advantage built over many frames,
a periodic chain, a tiny predicted probability, tight variances); the oracle is a plain
log-space forward-backward on the flattened joint state (oracles.py) or hmmlearn's log
implementation.
"""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from hmmlearn.hmm import GaussianHMM as HmmlearnHMM
import numpy as np
from oracles import (brute_forward_backward, chain_counts, diag_log_densities,
                     joint_state_means, kron_chain, random_fhmm_params)
import pytest

REL = 1e-9   # relative tolerance on log P(Y) (the target is 1e-6)
ATOL = 1e-8  # absolute tolerance on posteriors and expected counts


def hmm(pi, A, means, covars):
    model = GaussianHMM(n_states=len(pi), topology='ergodic')
    model.startprob_, model.transmat_ = np.asarray(pi, float), np.asarray(A, float)
    model.means_, model.covars_ = np.asarray(means, float), np.asarray(covars, float)
    return model


def hmmlearn_log(model):
    ref = HmmlearnHMM(n_components=model.n_states, covariance_type='diag', init_params='',
                      params='', implementation='log')
    ref.startprob_, ref.transmat_ = model.startprob_, model.transmat_
    ref.means_, ref.covars_ = model.means_, model.covars_
    return ref


def oracle_hmm(model, X):
    log_b = diag_log_densities(X, model.means_, model.covars_)
    return brute_forward_backward(log_b, model.startprob_, model.transmat_)


def assert_hmm_exact(model, X):
    log_p, gamma, xi = oracle_hmm(model, X)
    assert model.score(X) == pytest.approx(log_p, rel=REL)
    post = model.posteriors(X)
    assert post.log_likelihood == pytest.approx(log_p, rel=REL)
    np.testing.assert_allclose(post.gamma, gamma, atol=ATOL)
    np.testing.assert_allclose(post.two_slice_counts(0), xi, atol=ATOL)
    ref = hmmlearn_log(model)
    assert log_p == pytest.approx(ref.score(X), rel=REL)
    np.testing.assert_allclose(gamma, ref.predict_proba(X), atol=ATOL)


def accumulated_advantage():
    """3-state left-to-right HMM, var 1e-3: 2 frames favour state 1 by 500 nats, 200 favour 0."""
    A = np.array([[0.9, 0.09, 0.01], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]])
    model = hmm([1.0, 0.0, 0.0], A, [[0.0], [1.0], [5.0]], np.full((3, 1), 1e-3))
    # (y - 1)^2 - y^2 = 0.018 at y = 0.491: state 0 better by 0.018 / (2 * 1e-3) = 9 nats.
    X = np.concatenate([[[0.0]], np.ones((2, 1)), np.full((200, 1), 0.491)])
    return model, X


def test_an_advantage_built_over_many_frames_is_kept():
    model, X = accumulated_advantage()
    log_p, gamma, _ = oracle_hmm(model, X)
    # The path that stays in state 0 wins by ~800 nats although it is e^-1000 behind at t=2.
    assert gamma[-1, 0] > 0.999
    assert_hmm_exact(model, X)


def test_an_accumulated_advantage_in_one_chain_of_a_factorial_model_is_kept():
    model, X = accumulated_advantage()
    fhmm = FactorialHMM(n_chains=2, n_states=3)
    fhmm.startprob_ = np.array([model.startprob_, model.startprob_])
    fhmm.transmat_ = np.array([model.transmat_, model.transmat_])
    fhmm.means_ = np.array([model.means_, np.zeros((3, 1))])
    fhmm.covars_ = np.array([1e-3])
    assert_fhmm_exact(fhmm, X)


def test_a_periodic_chain_whose_first_frame_favours_the_unreachable_state_scores():
    model = hmm([1.0, 0.0], [[0.0, 1.0], [1.0, 0.0]], [[0.0], [3.0]], np.full((2, 1), 1e-3))
    X = np.array([[3.0], [3.0], [0.0], [3.0]] * 30)
    assert_hmm_exact(model, X)


def test_periodic_chains_of_a_factorial_model_score_exactly():
    fhmm = FactorialHMM(n_chains=2, n_states=[2, 3], topology='ergodic')
    fhmm.startprob_ = [np.array([1.0, 0.0]), np.array([1.0, 0.0, 0.0])]
    fhmm.transmat_ = [np.array([[0.0, 1.0], [1.0, 0.0]]), np.roll(np.eye(3), 1, axis=1)]
    fhmm.means_ = [np.array([[0.0], [3.0]]), np.array([[0.0], [10.0], [20.0]])]
    fhmm.covars_ = np.array([1e-3])
    X = np.array([[23.0], [13.0], [0.0], [3.0]] * 10)
    assert_fhmm_exact(fhmm, X)


def test_posteriors_are_exact_when_a_state_is_predicted_with_a_tiny_probability():
    # State 2 is entered only through transitions of 1e-305 (from 0) and 3e-305 (from 1).
    # Frame 1 favours it by 640 nats (its filtered share stays ~1e-27, every normaliser is
    # healthy), frame 2 by 62 more: smoothing gives it ~0.6 at frame 1, and must then weigh
    # states 0 and 1 at frame 0 by their transitions into it (exact: 0.35 / 0.65).
    A = np.array([[0.5, 0.5 - 1e-305, 1e-305], [0.5, 0.5 - 3e-305, 3e-305], [0.0, 0.0, 1.0]])
    var = 1e-3
    model = hmm([0.5, 0.5, 0.0], A, [[0.0], [0.0], [1.0]], np.full((3, 1), var))
    # Frame y favours state 2 over states 0 and 1 by (2y - 1) / (2 var) nats.
    X = np.array([[0.0], [640 * var + 0.5], [62 * var + 0.5]])
    _, gamma, _ = oracle_hmm(model, X)
    assert 0.5 < gamma[1, 2] < 0.7 and 0.6 < gamma[0, 1] < 0.7
    assert_hmm_exact(model, X)


def assert_fhmm_exact(model, X):
    pi, A = kron_chain(list(model.startprob_), list(model.transmat_))
    means = joint_state_means([np.asarray(W) for W in model.means_])
    log_b = diag_log_densities(X, means, np.tile(model.covars_, (len(means), 1)))
    log_p, gamma, xi = brute_forward_backward(log_b, pi, A)
    assert model.score(X) == pytest.approx(log_p, rel=REL)
    post = model.posteriors(X)
    assert post.log_likelihood == pytest.approx(log_p, rel=REL)
    np.testing.assert_allclose(post.gamma.reshape(len(X), -1), gamma, atol=ATOL)
    sizes = [len(p) for p in model.startprob_]
    for m in range(len(sizes)):
        np.testing.assert_allclose(post.two_slice_counts(m), chain_counts(xi, sizes, m),
                                   atol=ATOL)


@pytest.mark.parametrize('seed', range(8))
@pytest.mark.parametrize('topology', ['left-to-right', 'ergodic'])
def test_random_tight_factorial_models_equal_the_flattened_log_space_oracle(seed, topology):
    rng = np.random.default_rng(100 + seed)
    M, N = (2, 3) if seed % 2 else (3, 2)
    pi, A, W, _ = random_fhmm_params(rng, M, N, 2, topology)
    model = FactorialHMM(n_chains=M, n_states=N, topology=topology)
    model.startprob_, model.transmat_, model.means_ = pi, A, W * 3.0
    model.covars_ = np.full(2, 10.0 ** rng.uniform(-4, -2))
    X, _ = model.sample(60, random_state=seed)
    # Jumps: a stretch of frames the model explains only from far-away states.
    X[20:30] = X[20:30][::-1] + rng.normal(0.0, 0.5, (10, 2))
    assert_fhmm_exact(model, X)


def test_a_long_tight_sequence_scores_exactly_in_chunks():
    from fhmm_ros.core import base
    model, X = accumulated_advantage()
    X = np.concatenate([X] * 3)
    old = base.SCORE_CHUNK
    base.SCORE_CHUNK = 50
    try:
        value = model.score(X)
    finally:
        base.SCORE_CHUNK = old
    assert value == pytest.approx(oracle_hmm(model, X)[0], rel=REL)


@pytest.mark.parametrize('seed', range(20))
def test_reachable_sets_equal_direct_iteration_on_random_sparse_chains(seed):
    from fhmm_ros.core.chains import Reachability
    rng = np.random.default_rng(seed)
    sizes = [int(n) for n in rng.integers(1, 6, size=2)]
    startprobs = [(rng.random(n) < 0.4) | (np.arange(n) == rng.integers(n)) for n in sizes]
    transmats = []
    for n in sizes:   # sparse rows, one entry always on (rows must be non-empty): cycles abound
        A = (rng.random((n, n)) < 0.3)
        A[np.arange(n), rng.integers(0, n, n)] = True
        transmats.append(A / A.sum(axis=1, keepdims=True))
    startprobs = [p / p.sum() for p in startprobs]
    masks = Reachability(startprobs, transmats).masks(0, 60)
    sets = [p > 0 for p in startprobs]
    for t in range(60):
        joint = np.logical_and.outer(sets[0], sets[1]).reshape(-1)
        np.testing.assert_array_equal(masks[t], joint)
        sets = [(s.astype(float) @ (A > 0)) > 0 for s, A in zip(sets, transmats)]
