"""
The FHMM mean update against an independent least-squares oracle, and EM that never falls.

The W update must reach the maximum of the expected complete-data log-likelihood even when
a state is nearly unvisited (a few 1e-11 expected frames): then the mean-sharing direction
between two chains is no longer exactly flat but has a curvature of the order of that state's
occupancy, and an explicitly formed pseudo-inverse turns rounding into an O(1) error in W.
"""
import itertools
import warnings

from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.base import ConvergenceWarning
from fhmm_ros.core.mstep import update_chain_means
import numpy as np
from oracles import brute_forward_backward, diag_log_densities, joint_state_means, kron_chain
import pytest
import scipy.linalg

N, D = 3, 2
JOINT = np.array(list(itertools.product(range(N), repeat=2)))   # (9, 2) joint states


def posterior_fixture(rare_frames, seed, T=200, offset=40.0):
    """Joint posteriors (T, 9) of two 3-state chains; chain 2's state 2 holds rare_frames."""
    rng = np.random.default_rng(seed)
    gamma = rng.dirichlet(np.ones(len(JOINT)), size=T)
    rare = JOINT[:, 1] == 2
    gamma[:, rare] *= rare_frames / gamma[:, rare].sum()
    others = gamma[:, ~rare]
    others *= ((1.0 - gamma[:, rare].sum(axis=1)) / others.sum(axis=1))[:, None]
    gamma[:, ~rare] = others
    Y = offset + rng.normal(size=(T, D))
    return gamma, Y


def expected_residual(W, gamma, Y):
    """sum_t E ||y_t - W'S_t||^2 under the joint posteriors, summed term by term."""
    mu = W[JOINT[:, 0]] + W[N + JOINT[:, 1]]
    return float(np.einsum('ts,tsd->', gamma, (Y[:, None, :] - mu[None]) ** 2))


def oracle_means(gamma, Y):
    """Minimiser of expected_residual by weighted least squares on (frame, joint state) rows."""
    # Chain 2's state 0 is pinned at 0 (the joint means do not change when a constant moves
    # from one chain to the other), so the design has full column rank.
    Z = np.zeros((len(JOINT), 2 * N - 1))
    Z[np.arange(len(JOINT)), JOINT[:, 0]] = 1.0
    for k, s in enumerate(JOINT[:, 1]):
        if s:
            Z[k, N - 1 + s] = 1.0
    w = np.sqrt(gamma).reshape(-1, 1)
    x = scipy.linalg.lstsq(np.tile(Z, (len(Y), 1)) * w, np.repeat(Y, len(JOINT), axis=0) * w)[0]
    return np.vstack([x[:N], np.zeros((1, D)), x[N:]])


def sufficient_statistics(gamma, Y):
    """sum_t <S_t S_t'> and sum_t <S_t> y_t' with S_t the two chains' one-hot vectors."""
    S = np.zeros((len(JOINT), 2 * N))
    S[np.arange(len(JOINT)), JOINT[:, 0]] = 1.0
    S[np.arange(len(JOINT)), N + JOINT[:, 1]] = 1.0
    return (np.einsum('ts,si,sj->ij', gamma, S, S), np.einsum('ts,si,td->id', gamma, S, Y))


@pytest.mark.parametrize('rare_frames', [1e-11, 5e-11])
@pytest.mark.parametrize('seed', [0, 1, 2])
def test_mean_update_reaches_the_optimum_when_a_state_is_nearly_unvisited(rare_frames, seed):
    gamma, Y = posterior_fixture(rare_frames, seed)
    SS, SY = sufficient_statistics(gamma, Y)
    best = oracle_means(gamma, Y)
    # Starting from the optimum, an M-step may not do worse than staying there.
    W = np.concatenate(update_chain_means(SS, SY, [best[:N], best[N:]], [(0, N), (N, 2 * N)]))
    assert expected_residual(W, gamma, Y) <= expected_residual(best, gamma, Y) + 1e-8


def rare_state_model(offset=100.0, rare=1e-13):
    """Two ergodic 3-state chains; chain 2 enters its state 2 with probability ~rare."""
    model = FactorialHMM(n_chains=2, n_states=3, topology='ergodic', init_params='', n_iter=1,
                         tol=-np.inf, min_covar=1e-3)
    A = np.full((3, 3), 0.1) + 0.7 * np.eye(3)
    A2 = A.copy()
    A2[:, 2] = rare
    A2[2] = [0.45, 0.45, 0.1]
    model.startprob_ = np.array([[1 / 3, 1 / 3, 1 / 3], [0.5, 0.5, 0.0]])
    model.transmat_ = np.stack([A / A.sum(axis=1, keepdims=True),
                                A2 / A2.sum(axis=1, keepdims=True)])
    model.means_ = np.array([[[offset, 0.0], [offset + 2.0, 1.0], [offset - 1.0, 2.0]],
                             [[0.0, 0.0], [1.0, -2.0], [-1.5, 1.0]]])
    model.covars_ = np.array([0.5, 0.5])
    return model


def brute_log_likelihood(model, X):
    """Return log P(X) on the flattened 9-state chain (scipy densities, no fhmm_ros inference)."""
    pi, A = kron_chain(model.startprob_, model.transmat_)
    log_b = diag_log_densities(X, joint_state_means(list(model.means_)), model.covars_)
    return brute_forward_backward(log_b, pi, A)[0]


def test_an_em_step_with_a_nearly_unvisited_state_never_lowers_the_exact_likelihood():
    model = rare_state_model()
    X = model.sample(150, random_state=2)[0]
    before = brute_log_likelihood(model, X)
    post = model.posteriors(X)
    assert 1e-12 < post.chain_marginals(1)[:, 2].sum() < 1e-10   # the case the fixture makes
    with warnings.catch_warnings():
        warnings.simplefilter('error', ConvergenceWarning)
        model.fit([X])
    assert model.monitor_.history == [pytest.approx(before, abs=1e-9)]
    assert brute_log_likelihood(model, X) >= before


@pytest.mark.slow
def test_fhmm_3x10_em_never_decreases_on_real_kicks_of_one_performer(hdm05_root):
    # The fit that warned in the leave-one-performer-out run (performer bk's kicks, IK
    # features, FHMM 3x10, floor 0.03, seed 0): its objective fell at iterations 55-74.
    from fhmm_ros.mocap.dataset import load_takes, takes
    from fhmm_ros.training.fit import make_model
    paths = [p for p in takes(hdm05_root / 'kickLFront1Reps') if '_bk_' in p.name]
    sequences = [np.asarray(m.positions) for m in load_takes(paths)]
    model = make_model({'family': 'fhmm', 'n_chains': 3, 'n_states': 10,
                        'topology': 'left-to-right', 'min_covar': 0.03}, iterations=75, seed=0)
    with warnings.catch_warnings(), np.errstate(all='ignore'):
        warnings.simplefilter('error', ConvergenceWarning)
        model.fit(sequences)
    gains = np.diff(model.monitor_.history)
    assert gains.min() >= -1e-9 * abs(model.monitor_.history[-1])
