"""
Factorial HMM: M independent chains whose state-dependent means add up (G&J 1997).

y_t ~ N(sum_m means_[m, s_t^(m)], diag(covars_)), chain m: startprob_[m], transmat_[m].
Inference is exact (forward-backward on the factored joint state, O(T M N^(M+1))) or
structured variational (one HMM per chain, eqs. 12a/b) for many chains.
"""
from fhmm_ros.core import _checks, chains, topology as topo
from fhmm_ros.core.base import BaseChainModel
from fhmm_ros.core.emissions import joint_means, log_gaussian_shared
from fhmm_ros.core.mstep import (update_chain_means, update_shared_covars, update_startprob,
                                 update_transmat)
from fhmm_ros.core.variational import structured_posteriors
import numpy as np

INFERENCE = ('exact', 'structured')


def _stack(arrays):
    """Stack equal-shaped per-chain arrays; keep a list when chains differ in size."""
    shapes = {a.shape for a in arrays}
    return np.stack(arrays) if len(shapes) == 1 else [a.copy() for a in arrays]


def staggered_runs(T, n_states, shift):
    """Return each of T frames' run (T,) when cut into n_states equal runs shifted by shift."""
    return np.clip(np.floor(np.arange(T) * n_states / T + shift).astype(int), 0, n_states - 1)


class FactorialHMM(BaseChainModel):
    """
    Factorial HMM with Gaussian output and a shared diagonal covariance.

    Parameters (public, settable by hand before score/predict/sample): ``startprob_`` (M, N),
    ``transmat_`` (M, N, N) with transmat_[m, i, j] = P(s_t = j | s_{t-1} = i), ``means_``
    (M, N, D) chain output contributions (summed), ``covars_`` (D,). When chains differ in
    size (n_states a list) the first three are lists of per-chain arrays instead.
    init: 'random' (the paper's) or 'segments': each take cut into equal runs per chain,
    chain m's runs shifted by m/M of a run, the chains' means the least-squares fit of the
    takes by their summed runs (M staggered chains of N start as one staircase of
    M(N - 1) + 1 steps); deterministic, as GaussianHMM's.
    """

    INITS = ('random', 'segments')

    def __init__(self, n_chains=2, n_states=15, topology='left-to-right', inference='exact',
                 min_covar=1e-3, n_iter=100, tol=1e-2, random_state=None, verbose=False,
                 variational_iter=10, init_params='stmc', params='stmc', init='random'):
        super().__init__(topology, min_covar, n_iter, tol, random_state, verbose, init_params,
                         params)
        self.n_chains = n_chains
        self.n_states = n_states
        self.inference = inference
        self.variational_iter = variational_iter
        self.init = init

    def _chain_sizes(self):
        if np.ndim(self.n_states) == 0:
            if int(self.n_chains) < 1:
                raise ValueError(f'n_chains must be >= 1, got {self.n_chains}')
            sizes = [int(self.n_states)] * int(self.n_chains)
        else:
            sizes = [int(n) for n in self.n_states]
            if len(sizes) != int(self.n_chains):
                raise ValueError(f'n_states lists {len(sizes)} chains but n_chains is '
                                 f'{self.n_chains}')
        if min(sizes) < 1:
            raise ValueError(f'n_states must be >= 1 per chain, got {sizes}')
        return sizes

    # -- parameters --------------------------------------------------------------------------
    def _init_params(self, sequences, rng):
        """
        Initialise as the paper: random transitions, Gaussian means, C = data variance.

        Means are drawn from N(data mean / M, data covariance / M) so their sum over the M
        chains has the data's mean and covariance. init='segments': _init_from_segments.
        """
        if self.init not in self.INITS:
            raise ValueError(f'init must be one of {self.INITS}, got {self.init!r}')
        if self.init == 'segments':
            return self._init_from_segments(sequences, rng)
        sizes = self._chain_sizes()
        M = len(sizes)
        Y = np.concatenate(sequences)
        if 's' in self.init_params:
            self.startprob_ = _stack([topo.random_startprob(n, self.topology, rng) for n in sizes])
        if 't' in self.init_params:
            self.transmat_ = _stack([topo.random_transmat(n, self.topology, rng) for n in sizes])
        if 'm' in self.init_params:
            mean = Y.mean(axis=0)
            cov = np.atleast_2d(np.cov(Y, rowvar=False)) if len(Y) > 1 else np.eye(Y.shape[1])
            self.means_ = _stack([rng.multivariate_normal(mean / M, cov / M, size=n,
                                                          method='eigh') for n in sizes])
        if 'c' in self.init_params:
            self.covars_ = np.maximum(Y.var(axis=0), self.min_covar)

    def _init_from_segments(self, sequences, rng):
        """Start every chain from its staggered equal runs of each take (init='segments')."""
        from fhmm_ros.core.hmm import segment_transmat
        sizes = self._chain_sizes()
        M = len(sizes)
        Y = np.concatenate(sequences)
        runs = [np.concatenate([staggered_runs(len(X), n, m / M) for X in sequences])
                for m, n in enumerate(sizes)]
        offsets = np.cumsum([0] + sizes[:-1])
        design = np.zeros((len(Y), sum(sizes)))    # one indicator column per (chain, state)
        for m, r in enumerate(runs):
            design[np.arange(len(Y)), offsets[m] + r] = 1.0
        W = np.linalg.lstsq(design, Y, rcond=None)[0]   # min-norm: chains share the mean
        if 's' in self.init_params:      # every take starts in state 0 of every chain
            first = [np.where(np.arange(n) == 0, 1.0, 1e-3) * topo.start_mask(n, self.topology)
                     for n in sizes]
            self.startprob_ = _stack([p / p.sum() for p in first])
        if 't' in self.init_params:
            ordered = self.topology == 'left-to-right'
            self.transmat_ = _stack([
                segment_transmat(np.bincount(r, minlength=n), len(sequences)) if ordered
                else topo.random_transmat(n, self.topology, rng) for r, n in zip(runs, sizes)])
        if 'm' in self.init_params:
            self.means_ = _stack([W[o:o + n] for o, n in zip(offsets, sizes)])
        if 'c' in self.init_params:
            self.covars_ = np.maximum(((Y - design @ W) ** 2).mean(axis=0), self.min_covar)

    def _validated(self):
        sizes = self._chain_sizes()
        M = len(sizes)
        startprobs = _checks.chain_list(getattr(self, 'startprob_', None), 'startprob_', M)
        transmats = _checks.chain_list(getattr(self, 'transmat_', None), 'transmat_', M)
        means = _checks.chain_list(getattr(self, 'means_', None), 'means_', M)
        D = means[0].shape[-1] if means[0].ndim == 2 else None
        for m, n in enumerate(sizes):
            if startprobs[m].shape != (n,):
                raise ValueError(f'startprob_[{m}] must have shape ({n},), '
                                 f'got {startprobs[m].shape}')
            _checks.check_startprob(startprobs[m], f'startprob_[{m}]')
            _checks.check_transmat(transmats[m], n, f'transmat_[{m}]')
            _checks.check_means(means[m], n, D, f'means_[{m}]')
        _checks.check_covars(getattr(self, 'covars_', None), (D,), 'covars_')
        self._means = means
        return startprobs, transmats

    @property
    def n_params(self):
        """
        Free parameters given the topology's structural zeros and identifiability.

        Per chain: topo.free_chain_parameters (start and transition entries that may vary);
        means: sum_m N_m D minus the (M - 1) D offsets that move between chains without
        changing any joint mean (add c to every state of one chain, subtract it from
        another); the shared diagonal C: D.
        """
        sizes = self._chain_sizes()
        D = self.n_features or 0
        chains_free = sum(topo.free_chain_parameters(n, self.topology) for n in sizes)
        return int(chains_free + (sum(sizes) - (len(sizes) - 1)) * D + D)

    def _chain_means(self):
        return [np.array(W, dtype=float) for W in self._means]

    def _state_covars(self):
        covars = np.asarray(self.covars_, float)
        K = int(np.prod([W.shape[0] for W in self._means]))
        return np.tile(covars, (K, 1))

    # -- inference ---------------------------------------------------------------------------
    def _log_emissions(self, X):
        return log_gaussian_shared(X, joint_means(self._means), np.asarray(self.covars_, float))

    def posteriors(self, X):
        """Exact posteriors of one sequence (joint gamma, chain marginals, two-slice counts)."""
        startprobs, transmats = self._validated()
        X = self._check_X(X)
        return chains.posteriors(self._log_emissions(X), startprobs, transmats)

    def lower_bound(self, X):
        """Structured variational lower bound on log P(X) (tractable for many chains)."""
        startprobs, transmats = self._validated()
        X = self._check_X(X)
        return structured_posteriors([X], startprobs, transmats, self._means,
                                     np.asarray(self.covars_, float),
                                     n_iter=self.variational_iter)[0].bound

    def predict(self, X):
        """Most likely joint state path (Viterbi), shape (T, M): one state per chain."""
        return self._viterbi(X)[1]

    def decode(self, X):
        """Return (log P of the Viterbi path, (T, M) path)."""
        return self._viterbi(X)

    def _emit(self, states, rng):
        mean = sum(W[states[:, m]] for m, W in enumerate(self._means))
        return mean + np.sqrt(np.asarray(self.covars_, float)) * rng.standard_normal(mean.shape)

    # -- EM ----------------------------------------------------------------------------------
    def _reset_fit_state(self):
        self._warm_marginals = None   # structured E-steps warm-start within one fit() only

    def _do_estep(self, sequences):
        """Accumulate sum <S S'>, sum <S> y', sum y^2, two-slice and first-frame counts."""
        if self.inference not in INFERENCE:
            raise ValueError(f'inference must be one of {INFERENCE}, got {self.inference!r}')
        startprobs, transmats = self._validated()
        sizes = [len(p) for p in startprobs]
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        n_total, M = int(offsets[-1]), len(sizes)
        D = sequences[0].shape[1]
        stats = {'SS': np.zeros((n_total, n_total)), 'SY': np.zeros((n_total, D)),
                 'yy': np.zeros(D), 'frames': 0, 'start': [np.zeros(n) for n in sizes],
                 'trans': [np.zeros((n, n)) for n in sizes]}
        covars = np.asarray(self.covars_, float)
        warm = getattr(self, '_warm_marginals', None)
        if warm is not None and [len(g[0]) for g in warm] != [len(X) for X in sequences]:
            warm = None
        if self.inference == 'exact':
            posts = chains.batched_posteriors([self._log_emissions(X) for X in sequences],
                                              startprobs, transmats)
            total = sum(p.log_likelihood for p in posts)
        else:
            posts = structured_posteriors(sequences, startprobs, transmats, self._means, covars,
                                          n_iter=self.variational_iter, init=warm)
            warm = [[g.copy() for g in p.marginals] for p in posts]
            total = sum(p.bound for p in posts)
        for X, post in zip(sequences, posts):
            stats['yy'] += np.sum(X * X, axis=0)
            stats['frames'] += X.shape[0]
            for m in range(M):
                gm = post.chain_marginals(m)
                sl_m = slice(offsets[m], offsets[m + 1])
                stats['SY'][sl_m] += gm.T @ X
                stats['start'][m] += gm[0]
                stats['trans'][m] += post.two_slice_counts(m)
                for n in range(m, M):
                    block = post.cross_moment(m, n)
                    stats['SS'][sl_m, offsets[n]:offsets[n + 1]] += block
                    if n != m:
                        stats['SS'][offsets[n]:offsets[n + 1], sl_m] += block.T
        self._warm_marginals = warm if self.inference == 'structured' else None
        return stats, total

    def _do_mstep(self, stats):
        startprobs, transmats = self._validated()
        sizes = [len(p) for p in startprobs]
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        blocks = list(zip(offsets[:-1], offsets[1:]))
        if 'm' in self.params:
            self.means_ = _stack(update_chain_means(stats['SS'], stats['SY'], self._means,
                                                    blocks))
            self._validated()
        if 'c' in self.params:
            self.covars_ = update_shared_covars(stats['yy'], stats['SY'], stats['SS'],
                                                self._means, stats['frames'], self.min_covar)
        if 't' in self.params:
            self.transmat_ = _stack([update_transmat(c, A)
                                     for c, A in zip(stats['trans'], transmats)])
        if 's' in self.params:
            self.startprob_ = _stack([update_startprob(c) for c in stats['start']])
