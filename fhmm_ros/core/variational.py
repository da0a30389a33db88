"""
Structured variational E-step for factorial HMMs (Ghahramani & Jordan 1997, sec. 3.5).

Q(S) = prod_m Q_m(S^(m)), each Q_m an HMM over chain m alone whose "observation probability"
h_t^(m) absorbs the other chains' expected outputs (eqs. 12a/b). Chains are updated one at a
time (coordinate ascent), so the free energy F = E_Q[log P(S, Y)] + H(Q) never decreases
during the inner loop, and F <= log P(Y) always. log h is shifted by its per-frame maximum
before exponentiating; the shift is added back into log Z_m.
"""
from fhmm_ros.core import chains
from fhmm_ros.core.emissions import LOG_2PI
import numpy as np


def log_h(X, chain_means, covars, marginals, m):
    """
    Return log h_t^(m) = W_m C^-1 y~_t - 1/2 diag(W_m C^-1 W_m') (eqs. 12a/b), (T, N_m).

    y~_t = y_t - sum_{l != m} W_l' <S_t^(l)> is the residual the other chains leave.
    """
    residual = X.copy()
    for other, (W, g) in enumerate(zip(chain_means, marginals)):
        if other != m:
            residual -= g @ W
    W = chain_means[m]
    precision = 1.0 / covars
    return residual @ (W * precision).T - 0.5 * np.sum(W * W * precision, axis=1)


def expected_log_emission(X, chain_means, covars, marginals):
    """sum_t E_Q[log N(y_t; sum_m W_m' S_t^(m), C)] under factorised chain marginals."""
    precision = 1.0 / covars
    mean = sum(g @ W for W, g in zip(chain_means, marginals))  # E[mu_t], (T, D)
    quad = np.sum((X - mean) ** 2 * precision)
    # E[mu mu'] - E[mu] E[mu]' on the diagonal: within-chain variance of each chain's output.
    for W, g in zip(chain_means, marginals):
        quad += np.sum(g @ (W * W * precision)) - np.sum((g @ W) ** 2 * precision)
    T, D = X.shape
    return -0.5 * (quad + T * (D * LOG_2PI + np.sum(np.log(covars))))


class StructuredPosteriors:
    """Variational posteriors of one sequence under Q and its free energy (bound on log P(Y))."""

    def __init__(self, marginals, chain_posteriors, bound, bound_history, log_hs=None):
        self.marginals = marginals
        self.chain_posteriors = chain_posteriors
        self.log_hs = log_hs   # (T, N_m) log h^(m) that define each Q_m (eqs. 12a/b)
        self.bound = float(bound)
        self.bound_history = bound_history

    def chain_marginals(self, m):
        """<S_t^(m)> under Q: (T, N_m)."""
        return self.marginals[m]

    def cross_moment(self, m, n):
        """sum_t <S_t^(m) S_t^(n)'> under Q: diagonal within a chain, outer product across."""
        if m == n:
            return np.diag(self.marginals[m].sum(axis=0))
        return self.marginals[m].T @ self.marginals[n]

    def two_slice_counts(self, m):
        """sum_t Q(s^(m)_{t-1} = i, s^(m)_t = j): from chain m's own forward-backward."""
        return self.chain_posteriors[m].two_slice_counts(0)


def free_energy(X, chain_means, covars, marginals, log_hs, log_Z):
    """
    F = sum_t E_Q[log p(y_t | S_t)] - sum_{t,m} <S_t^(m)> . log h_t^(m) + sum_m log Z_m.

    The transition and start terms of E_Q[log P(S)] cancel against those of E_Q[log Q], so
    F = E_Q[log P(S, Y)] + H(Q) exactly, for whatever h defines Q.
    """
    F = expected_log_emission(X, chain_means, covars, marginals)
    for g, lh, lz in zip(marginals, log_hs, log_Z):
        F += lz - np.sum(g * lh)
    return float(F)


def structured_posteriors(sequences, startprobs, transmats, chain_means, covars, n_iter=10,
                          tol=1e-4, init=None):
    """
    Coordinate-ascent structured variational E-step for a list of sequences.

    Each sweep updates chain 1..M in turn (h from eqs. 12a/b, then that chain's exact
    forward-backward, batched over sequences). Stops after n_iter sweeps or when the total
    bound gains less than tol nats per frame. init: previous marginals per sequence (warm start).
    """
    M = len(startprobs)
    marginals = [list(g) if g is not None else [np.full((len(X), len(p)), 1.0 / len(p))
                                                for p in startprobs]
                 for X, g in zip(sequences, init or [None] * len(sequences))]
    chain_posts = [[None] * M for _ in sequences]
    log_hs = [[None] * M for _ in sequences]
    log_Z = np.zeros((len(sequences), M))
    histories = [[] for _ in sequences]
    n_frames = sum(len(X) for X in sequences)
    previous = -np.inf
    for _ in range(max(1, int(n_iter))):
        for m in range(M):
            hs = [log_h(X, chain_means, covars, g, m) for X, g in zip(sequences, marginals)]
            posts = chains.batched_posteriors(hs, [startprobs[m]], [transmats[m]])
            for i, (lh, post) in enumerate(zip(hs, posts)):
                log_hs[i][m], chain_posts[i][m] = lh, post
                marginals[i][m] = post.gamma
                log_Z[i, m] = post.log_likelihood
        bounds = [free_energy(X, chain_means, covars, marginals[i], log_hs[i], log_Z[i])
                  for i, X in enumerate(sequences)]
        for hist, value in zip(histories, bounds):
            hist.append(value)
        total = sum(bounds)
        if total - previous < tol * n_frames:
            break
        previous = total
    return [StructuredPosteriors(marginals[i], chain_posts[i], histories[i][-1], histories[i],
                                 log_hs[i]) for i in range(len(sequences))]
