"""
Independent oracles for the core tests: brute-force enumeration over joint state paths.

Nothing here shares code with fhmm_ros.core: densities come from scipy, paths from
itertools, the joint transition from products of per-chain entries.
"""
import itertools

import numpy as np
from scipy.special import logsumexp
from scipy.stats import multivariate_normal


def random_fhmm_params(rng, n_chains, n_states, n_features, topology):
    """Random per-chain (startprob, transmat), means (M, N, D) and a diagonal covariance."""
    startprobs, transmats = [], []
    for _ in range(n_chains):
        if topology == 'ergodic':
            pi = rng.uniform(0.1, 1.0, n_states)
            A = rng.uniform(0.1, 1.0, (n_states, n_states))
        else:
            pi = np.eye(n_states)[0]
            i, j = np.indices((n_states, n_states))
            A = rng.uniform(0.1, 1.0, (n_states, n_states)) * ((j >= i) & (j - i <= 2))
        startprobs.append(pi / pi.sum())
        transmats.append(A / A.sum(axis=1, keepdims=True))
    means = rng.normal(0.0, 1.5, (n_chains, n_states, n_features))
    covars = rng.uniform(0.3, 1.5, n_features)
    return np.array(startprobs), np.array(transmats), means, covars


def enumerate_paths(X, startprobs, transmats, means, covars):
    """Log joint weight of every joint state path: returns (paths (P, T, M), log_w (P,))."""
    M, N = startprobs.shape
    T = len(X)
    joint = np.array(list(itertools.product(range(N), repeat=M)))  # (K, M)
    log_emit = np.array([[multivariate_normal.logpdf(x, means[np.arange(M), s].sum(axis=0),
                                                     np.diag(covars)) for s in joint]
                         for x in X])  # (T, K)
    path_idx = np.array(list(itertools.product(range(len(joint)), repeat=T)))  # (P, T)
    paths = joint[path_idx]  # (P, T, M)
    with np.errstate(divide='ignore'):
        log_pi, log_A = np.log(startprobs), np.log(transmats)
    chain = np.arange(M)
    log_w = log_pi[chain, paths[:, 0]].sum(axis=1)
    for t in range(1, T):
        log_w += log_A[chain, paths[:, t - 1], paths[:, t]].sum(axis=1)
    log_w += log_emit[np.arange(T), path_idx].sum(axis=1)
    return paths, log_w


def enumerated_statistics(paths, log_w, n_states):
    """Exact log P(Y), chain marginals, two-slice counts and cross moments from enumeration."""
    log_p = logsumexp(log_w)
    w = np.exp(log_w - log_p)
    P, T, M = paths.shape
    marg = np.zeros((M, T, n_states))
    trans = np.zeros((M, n_states, n_states))
    cross = np.zeros((M, M, n_states, n_states))
    for t in range(T):
        for m in range(M):
            np.add.at(marg[m, t], paths[:, t, m], w)
            if t:
                np.add.at(trans[m], (paths[:, t - 1, m], paths[:, t, m]), w)
            for n in range(M):
                np.add.at(cross[m, n], (paths[:, t, m], paths[:, t, n]), w)
    return log_p, marg, trans, cross


def kron_chain(startprobs, transmats):
    """Flatten M chains into one: pi = kron(pi_m), A = kron(A_m) (joint state in C order)."""
    pi, A = np.asarray(startprobs[0], float), np.asarray(transmats[0], float)
    for p, B in zip(startprobs[1:], transmats[1:]):
        pi, A = np.kron(pi, p), np.kron(A, B)
    return pi, A


def joint_state_means(chain_means):
    """Mean of each joint state (C order): sum of the chains' contributions, by itertools."""
    sizes = [len(W) for W in chain_means]
    return np.array([sum(W[s] for W, s in zip(chain_means, states))
                     for states in itertools.product(*[range(n) for n in sizes])])


def diag_log_densities(X, means, covars):
    """(T, K) log N(x_t; means[k], diag(covars[k])) from scipy.stats.norm, one state at a time."""
    from scipy.stats import norm
    covars = np.broadcast_to(covars, means.shape)
    return np.stack([norm.logpdf(X, mu, np.sqrt(c)).sum(axis=1)
                     for mu, c in zip(means, covars)], axis=1)


def brute_forward_backward(log_b, pi, A):
    """
    Plain log-space forward-backward on one flattened chain (K states, dense K x K).

    Returns log P(Y), gamma (T, K) and the summed two-slice posteriors (K, K).
    """
    T, K = log_b.shape
    with np.errstate(divide='ignore'):
        lpi, lA = np.log(pi), np.log(A)
    la = np.empty((T, K))
    lbeta = np.zeros((T, K))
    la[0] = lpi + log_b[0]
    for t in range(1, T):
        la[t] = logsumexp(la[t - 1][:, None] + lA, axis=0) + log_b[t]
    for t in range(T - 1, 0, -1):
        lbeta[t - 1] = logsumexp(lA + (log_b[t] + lbeta[t])[None, :], axis=1)
    log_p = logsumexp(la[-1])
    gamma = np.exp(la + lbeta - log_p)
    xi = np.zeros((K, K))
    for t in range(1, T):
        xi += np.exp(la[t - 1][:, None] + lA + (log_b[t] + lbeta[t])[None, :] - log_p)
    return float(log_p), gamma, xi


def chain_counts(xi, sizes, m):
    """Per-chain two-slice counts of chain m from joint (K, K) two-slice posteriors."""
    joint = np.array(list(itertools.product(*[range(n) for n in sizes])))
    out = np.zeros((sizes[m], sizes[m]))
    np.add.at(out, (joint[:, m][:, None], joint[:, m][None, :]), xi)
    return out
