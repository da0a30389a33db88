"""Single-chain Gaussian HMM with a diagonal covariance per state: the paper's HMM baseline."""
from fhmm_ros.core import _checks, chains, topology as topo
from fhmm_ros.core.base import BaseChainModel
from fhmm_ros.core.emissions import log_gaussian_diag
from fhmm_ros.core.mstep import (update_startprob, update_state_covars, update_state_means,
                                 update_transmat)
import numpy as np


class GaussianHMM(BaseChainModel):
    """
    Gaussian HMM: ``startprob_`` (N,), ``transmat_`` (N, N), ``means_`` (N, D), ``covars_`` (N, D).

    transmat_[i, j] = P(s_t = j | s_{t-1} = i); covars_ are per-state diagonal variances.
    init: 'random' (the paper's: random transitions, means drawn around the data mean) or
    'segments' (each take cut into n_states equal runs of frames, in order: every state
    starts at the mean and variance of its runs, a left-to-right chain's transitions at
    their durations; deterministic, the usual start for a left-to-right HMM).
    """

    INITS = ('random', 'segments')

    def __init__(self, n_states=15, topology='left-to-right', min_covar=1e-3, n_iter=100,
                 tol=1e-2, random_state=None, verbose=False, init_params='stmc', params='stmc',
                 init='random'):
        super().__init__(topology, min_covar, n_iter, tol, random_state, verbose, init_params,
                         params)
        self.n_states = n_states
        self.init = init

    def _chain_sizes(self):
        if int(self.n_states) < 1:
            raise ValueError(f'n_states must be >= 1, got {self.n_states}')
        return [int(self.n_states)]

    def _init_params(self, sequences, rng):
        """
        Initialise as the paper: random transitions, means ~ N(data mean, data covariance).

        Every state's variance starts at the data variance.
        """
        if self.init not in self.INITS:
            raise ValueError(f'init must be one of {self.INITS}, got {self.init!r}')
        if self.init == 'segments':
            return self._init_from_segments(sequences, rng)
        N = self._chain_sizes()[0]
        Y = np.concatenate(sequences)
        if 's' in self.init_params:
            self.startprob_ = topo.random_startprob(N, self.topology, rng)
        if 't' in self.init_params:
            self.transmat_ = topo.random_transmat(N, self.topology, rng)
        if 'm' in self.init_params:
            cov = np.atleast_2d(np.cov(Y, rowvar=False)) if len(Y) > 1 else np.eye(Y.shape[1])
            self.means_ = rng.multivariate_normal(Y.mean(axis=0), cov, size=N, method='eigh')
        if 'c' in self.init_params:
            self.covars_ = np.tile(np.maximum(Y.var(axis=0), self.min_covar), (N, 1))

    def _init_from_segments(self, sequences, rng):
        """Initialise every state from its equal runs of each take (init='segments')."""
        N = self._chain_sizes()[0]
        Y = np.concatenate(sequences)
        state = np.concatenate([np.minimum(np.arange(len(X)) * N // len(X), N - 1)
                                for X in sequences])
        frames = np.bincount(state, minlength=N)
        seen = frames > 0
        sums = np.zeros((N, Y.shape[1]))
        np.add.at(sums, state, Y)
        means = np.where(seen[:, None], sums / np.maximum(frames, 1)[:, None], Y.mean(axis=0))
        if 's' in self.init_params:      # every take starts in state 0 (ergodic: mostly)
            first = np.where(np.arange(N) == 0, 1.0, 1e-3) * topo.start_mask(N, self.topology)
            self.startprob_ = first / first.sum()
        if 't' in self.init_params:
            if self.topology == 'left-to-right':
                self.transmat_ = segment_transmat(frames, len(sequences))
            else:
                self.transmat_ = topo.random_transmat(N, self.topology, rng)
        if 'm' in self.init_params:
            self.means_ = means
        if 'c' in self.init_params:
            sq = np.zeros((N, Y.shape[1]))
            np.add.at(sq, state, (Y - means[state]) ** 2)
            var = np.where(seen[:, None], sq / np.maximum(frames, 1)[:, None], Y.var(axis=0))
            self.covars_ = np.maximum(var, self.min_covar)

    def _validated(self):
        N = self._chain_sizes()[0]
        if getattr(self, 'startprob_', None) is None:
            raise ValueError('startprob_ is not set: fit the model or assign it by hand')
        pi = _checks.check_startprob(self.startprob_)
        if pi.shape != (N,):
            raise ValueError(f'startprob_ must have shape ({N},), got {pi.shape}')
        A = _checks.check_transmat(getattr(self, 'transmat_', None), N)
        if getattr(self, 'means_', None) is None:
            raise ValueError('means_ is not set: fit the model or assign it by hand')
        means = _checks.check_means(self.means_, N)
        self._covars = _checks.check_covars(getattr(self, 'covars_', None), means.shape)
        self._means = means
        return [pi], [A]

    @property
    def n_params(self):
        """Free parameters: start and transition entries the topology lets vary, means, C."""
        N = self._chain_sizes()[0]
        D = self.n_features or 0
        return int(topo.free_chain_parameters(N, self.topology) + 2 * N * D)

    def _chain_means(self):
        return [np.array(self._means, dtype=float)]

    def _state_covars(self):
        return np.array(self._covars, dtype=float)

    def _log_emissions(self, X):
        return log_gaussian_diag(X, self._means, self._covars)

    def posteriors(self, X):
        """Exact posteriors of one sequence (gamma (T, N), two-slice counts)."""
        startprobs, transmats = self._validated()
        return chains.posteriors(self._log_emissions(self._check_X(X)), startprobs, transmats)

    def predict(self, X):
        """Most likely state path (Viterbi), shape (T,)."""
        return self._viterbi(X)[1][:, 0]

    def decode(self, X):
        """Return (log P of the Viterbi path, (T,) path)."""
        log_p, path = self._viterbi(X)
        return log_p, path[:, 0]

    def sample(self, n_samples=1, random_state=None):
        """Draw (X, states) of n_samples frames; states has shape (n_samples,)."""
        X, states = super().sample(n_samples, random_state)
        return X, states[:, 0]

    def _emit(self, states, rng):
        s = states[:, 0]
        return self._means[s] + np.sqrt(self._covars[s]) * rng.standard_normal(
            (len(s), self._means.shape[1]))

    def _do_estep(self, sequences):
        """Accumulate sum gamma, sum gamma y, sum gamma y^2, two-slice and first-frame counts."""
        startprobs, transmats = self._validated()
        N, D = self._means.shape
        stats = {'g': np.zeros(N), 'gy': np.zeros((N, D)), 'gyy': np.zeros((N, D)),
                 'start': np.zeros(N), 'trans': np.zeros((N, N))}
        posts = chains.batched_posteriors([self._log_emissions(X) for X in sequences],
                                          startprobs, transmats)
        total = sum(p.log_likelihood for p in posts)
        for X, post in zip(sequences, posts):
            g = post.gamma
            stats['g'] += g.sum(axis=0)
            stats['gy'] += g.T @ X
            stats['gyy'] += g.T @ (X * X)
            stats['start'] += g[0]
            stats['trans'] += post.two_slice_counts(0)
        return stats, total

    def _do_mstep(self, stats):
        if 't' in self.params:
            self.transmat_ = update_transmat(stats['trans'], np.asarray(self.transmat_, float))
        if 's' in self.params:
            self.startprob_ = update_startprob(stats['start'])
        means = self._means
        if 'm' in self.params:
            means = update_state_means(stats['g'], stats['gy'], self._means)
            self.means_ = means
        if 'c' in self.params:
            self.covars_ = update_state_covars(stats['g'], stats['gy'], stats['gyy'], means,
                                               self._covars, self.min_covar)
        self._validated()


SKIP_SHARE = 0.1     # of a state's leaving mass, what segment_transmat gives the skip to i + 2


def segment_transmat(frames, takes):
    """
    Return a left-to-right (Bakis) transition matrix from equal-run segmentation counts.

    frames (N,): frames per state over all takes; takes: how many takes (each leaves every
    state but the last once). A state stays with 1 - takes / frames (at least 0.5), leaves to
    the next state with the rest but SKIP_SHARE of it, which goes two ahead: EM keeps a zero
    transition at zero, so the skip must start above it. The last state is absorbing.
    """
    frames = np.asarray(frames, dtype=float)
    N = len(frames)
    stay = np.ones(N)
    stay[:-1] = np.clip(1.0 - takes / np.maximum(frames[:-1], 1.0), 0.5, 1.0 - 1e-6)
    A = np.diag(stay)
    for i in range(N - 1):
        move = 1.0 - stay[i]
        if i + 2 < N:
            A[i, i + 1], A[i, i + 2] = move * (1 - SKIP_SHARE), move * SKIP_SHARE
        else:
            A[i, i + 1] = move
    return A
