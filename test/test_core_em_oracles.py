"""
EM against independent oracles.

One M-step from enumerated statistics, the structured free energy by brute force, hmmlearn's
iteration count, reproducible refits, a warning when the objective falls, honest n_params.
"""
import itertools
import warnings

from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.base import ConvergenceMonitor, ConvergenceWarning
from fhmm_ros.core.variational import structured_posteriors
import numpy as np
from oracles import enumerate_paths, enumerated_statistics, random_fhmm_params
import pytest
from scipy.special import logsumexp
from scipy.stats import norm


def hand_set(rng, M=2, N=3, D=2, topology='ergodic'):
    pi, A, W, C = random_fhmm_params(rng, M, N, D, topology)
    model = FactorialHMM(n_chains=M, n_states=N, topology=topology, init_params='',
                         min_covar=1e-12)
    model.startprob_, model.transmat_, model.means_, model.covars_ = pi, A, W, C
    return model


def joint_means_of(W):
    """(K, D) joint means by itertools (C order), from (M, N, D) chain means."""
    M, N, _ = np.shape(W)
    return np.array([sum(W[m][s[m]] for m in range(M))
                     for s in itertools.product(range(N), repeat=M)])


@pytest.mark.parametrize('topology', ['ergodic', 'left-to-right'])
def test_one_em_step_equals_the_m_step_of_enumerated_statistics(topology):
    rng = np.random.default_rng(21 if topology == 'ergodic' else 22)
    model = hand_set(rng, topology=topology)
    X = rng.normal(0.0, 2.0, (4, 2))
    pi, A, W, C = (np.array(model.startprob_), np.array(model.transmat_),
                   np.array(model.means_), np.array(model.covars_))
    paths, log_w = enumerate_paths(X, pi, A, W, C)
    log_p, marg, trans, cross = enumerated_statistics(paths, log_w, 3)
    M, N, T = 2, 3, len(X)
    # Expected sufficient statistics of S_t = [one-hot chain 1 | one-hot chain 2].
    SS = np.block([[cross[m, n] for n in range(M)]
                   for m in range(M)])
    SY = np.concatenate([marg[m].T @ X for m in range(M)])
    W_new = np.linalg.lstsq(SS, SY, rcond=None)[0].reshape(M, N, 2)
    mu_new = joint_means_of(W_new)
    # C: expected squared residual under the enumerated posterior with the new means.
    w = np.exp(log_w - log_p)
    joint_index = paths @ (N ** np.arange(M)[::-1])             # (P, T) joint state ids
    resid = (X[None, :, :] - mu_new[joint_index]) ** 2           # (P, T, D)
    C_new = np.einsum('p,ptd->d', w, resid) / T
    A_new = trans / trans.sum(axis=2, keepdims=True)
    pi_new = marg[:, 0]
    model.n_iter = 1
    model.fit([X])
    assert model.monitor_.history == [pytest.approx(log_p, rel=1e-12)]
    np.testing.assert_allclose(joint_means_of(model.means_), mu_new, atol=1e-8)
    np.testing.assert_allclose(model.covars_, C_new, rtol=1e-8)
    np.testing.assert_allclose(model.transmat_, np.where(trans > 0, A_new, A), atol=1e-10)
    np.testing.assert_allclose(model.startprob_, pi_new, atol=1e-10)


def brute_free_energy(X, startprobs, transmats, W, C, log_hs):
    """F = sum_S Q(S) [log P(S, Y) - log Q(S)], Q = prod_m Q_m, Q_m an HMM with output h^(m)."""
    M, N = len(startprobs), len(startprobs[0])
    T = len(X)
    with np.errstate(divide='ignore'):
        lpi, lA = np.log(startprobs), np.log(transmats)
    chain_paths = np.array(list(itertools.product(range(N), repeat=T)))     # (P, T)
    log_q = []
    for m in range(M):
        lq = lpi[m][chain_paths[:, 0]] + log_hs[m][0][chain_paths[:, 0]]
        for t in range(1, T):
            lq = lq + lA[m][chain_paths[:, t - 1], chain_paths[:, t]]
            lq = lq + log_hs[m][t][chain_paths[:, t]]
        log_q.append(lq - logsumexp(lq))
    F = 0.0
    for combo in itertools.product(range(len(chain_paths)), repeat=M):
        lq = sum(log_q[m][c] for m, c in enumerate(combo))
        q = np.exp(lq)
        if q == 0.0:
            continue
        states = [chain_paths[c] for c in combo]
        lp = sum(lpi[m][states[m][0]] for m in range(M))
        lp += sum(lA[m][states[m][t - 1], states[m][t]] for m in range(M) for t in range(1, T))
        mean = sum(W[m][states[m]] for m in range(M))                          # (T, D)
        lp += norm.logpdf(X, mean, np.sqrt(C)).sum()
        F += q * (lp - lq)
    return F


def test_structured_free_energy_equals_brute_force_and_bounds_log_p():
    rng = np.random.default_rng(5)
    pi, A, W, C = random_fhmm_params(rng, 2, 3, 2, 'ergodic')
    X = rng.normal(0.0, 2.0, (4, 2))
    post = structured_posteriors([X], list(pi), list(A), list(W), C, n_iter=3, tol=-np.inf)[0]
    F = brute_free_energy(X, pi, A, W, C, post.log_hs)
    log_p = enumerated_statistics(*enumerate_paths(X, pi, A, W, C), 3)[0]
    assert post.bound == pytest.approx(F, rel=1e-10)
    assert F <= log_p + 1e-12


def test_em_does_n_iter_m_steps_as_hmmlearn():
    from hmmlearn.hmm import GaussianHMM as HmmlearnHMM
    rng = np.random.default_rng(3)
    N, D = 3, 2
    pi, A = rng.dirichlet(np.ones(N)), rng.dirichlet(np.ones(N), size=N)
    means, covars = rng.normal(0.0, 2.0, (N, D)), rng.uniform(0.5, 2.0, (N, D))
    X = [rng.normal(0.0, 2.0, (30, D)), rng.normal(1.0, 1.0, (25, D))]
    for n_iter in (1, 3):
        ours = GaussianHMM(n_states=N, topology='ergodic', n_iter=n_iter, tol=-np.inf,
                           init_params='', min_covar=1e-12)
        ref = HmmlearnHMM(n_components=N, covariance_type='diag', n_iter=n_iter, tol=-1e300,
                          init_params='', min_covar=1e-12, covars_prior=0.0,
                          implementation='log')
        for m in (ours, ref):
            m.startprob_, m.transmat_ = pi.copy(), A.copy()
            m.means_, m.covars_ = means.copy(), covars.copy()
        ours.fit(X)
        ref.fit(np.concatenate(X), [len(x) for x in X])
        np.testing.assert_allclose(ours.monitor_.history, list(ref.monitor_.history),
                                   rtol=1e-10)
        np.testing.assert_allclose(ours.transmat_, ref.transmat_, atol=1e-9)
        np.testing.assert_allclose(ours.means_, ref.means_, atol=1e-9)
        np.testing.assert_allclose(ours.covars_, np.diagonal(ref.covars_, axis1=1, axis2=2),
                                   rtol=1e-7)
        assert not np.allclose(ours.means_, means)        # n_iter = 1 changed the parameters


@pytest.mark.parametrize('inference', ['exact', 'structured'])
def test_refitting_the_same_object_repeats_the_history(inference):
    rng = np.random.default_rng(0)
    X = [np.cumsum(rng.normal(size=(40, 3)), axis=0) * 0.2 for _ in range(2)]
    model = FactorialHMM(n_chains=3, n_states=3, topology='ergodic', inference=inference,
                         n_iter=4, tol=-np.inf, random_state=7, variational_iter=3)
    first = list(model.fit(X).monitor_.history)
    means = np.array(model.means_)
    second = list(model.fit(X).monitor_.history)
    assert first == second
    np.testing.assert_array_equal(np.array(model.means_), means)


def test_a_falling_objective_warns():
    monitor = ConvergenceMonitor(tol=0.0, n_iter=10)
    monitor.report(-100.0)
    with pytest.warns(ConvergenceWarning, match='decreased'):
        monitor.report(-101.0)


def test_exact_em_on_random_data_does_not_warn():
    rng = np.random.default_rng(1)
    X = [rng.normal(size=(50, 2)) for _ in range(2)]
    with warnings.catch_warnings():
        warnings.simplefilter('error', ConvergenceWarning)
        FactorialHMM(n_chains=2, n_states=3, topology='ergodic', n_iter=15, tol=-np.inf,
                     random_state=0).fit(X)


def test_left_to_right_parameter_counts_follow_the_structural_zeros():
    hmm = GaussianHMM(n_states=15, topology='left-to-right')
    hmm.means_ = np.zeros((15, 20))
    # 13 rows with stay/+1/+2 (2 free each), one with stay/+1 (1), absorbing last (0); start
    # fixed in state 0; then means and variances.
    assert hmm.n_params == 13 * 2 + 1 + 2 * 15 * 20
    ergodic = GaussianHMM(n_states=15, topology='ergodic')
    ergodic.means_ = np.zeros((15, 20))
    assert ergodic.n_params == 15 * 14 + 14 + 2 * 15 * 20


@pytest.mark.parametrize('sizes', [[15, 15], [3, 4, 2]])
def test_factorial_mean_parameters_equal_the_rank_of_the_joint_mean_map(sizes):
    D = 5
    model = FactorialHMM(n_chains=len(sizes), n_states=sizes, topology='ergodic')
    model.means_ = [np.zeros((n, D)) for n in sizes]
    # Joint means are S W with S the (K, sum N_m) matrix of concatenated one-hot states: the
    # identifiable mean parameters are rank(S) * D.
    S = np.array([np.concatenate([np.eye(n)[s] for n, s in zip(sizes, states)])
                  for states in itertools.product(*[range(n) for n in sizes])])
    chains_free = sum(n * (n - 1) + (n - 1) for n in sizes)
    assert model.n_params == chains_free + np.linalg.matrix_rank(S) * D + D
