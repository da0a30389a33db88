"""
Shared EM machinery: the fit loop, convergence monitoring and the public API shape.

Subclasses provide _init_params, _do_estep (accumulate sufficient statistics and the
log-likelihood) and _do_mstep (turn statistics into parameters), as in hmmlearn: fit() runs
n_iter iterations of E-step then M-step, records the objective of the parameters each E-step
saw, and stops early when the gain falls below tol.
"""
import sys
import warnings

from fhmm_ros.core import _checks, chains
from fhmm_ros.core.topology import check_topology
import numpy as np

SCORE_CHUNK = 4096  # frames whose emission densities are held in memory at once by score()


def check_random_state(random_state):
    """Return a numpy Generator from None, an int seed, a Generator or a RandomState."""
    if isinstance(random_state, np.random.Generator):
        return random_state
    if isinstance(random_state, np.random.RandomState):
        return np.random.default_rng(random_state.randint(2 ** 31))
    return np.random.default_rng(random_state)


class ConvergenceWarning(UserWarning):
    """EM's objective decreased between iterations by more than rounding explains."""


# A decrease larger than this fraction of the objective's magnitude (at least 1 nat's worth)
# is more than the rounding of a sum over many frames: sqrt(eps), as hmmlearn allows.
DECREASE_TOL = float(np.sqrt(np.finfo(float).eps))


class ConvergenceMonitor:
    """Record the log-likelihood (or bound) per EM iteration and decide when to stop."""

    def __init__(self, tol, n_iter, verbose=False):
        self.tol = tol
        self.n_iter = n_iter
        self.verbose = verbose
        self.history = []

    @property
    def iter(self):  # noqa: A003 (hmmlearn's name)
        """Count the E-steps reported so far."""
        return len(self.history)

    def report(self, value):
        """Add one iteration's value; print it with the gain when verbose; warn if it fell."""
        gain = value - self.history[-1] if self.history else float('nan')
        if self.history and gain < -DECREASE_TOL * max(1.0, abs(self.history[-1])):
            warnings.warn(f'EM objective decreased at iteration {self.iter + 1}: '
                          f'{self.history[-1]:.6f} -> {value:.6f} ({gain:+.3g})',
                          ConvergenceWarning, stacklevel=3)
        self.history.append(float(value))
        if self.verbose:
            print(f'{self.iter:>6d} {value:>18.6f} {gain:>+14.6f}', file=sys.stderr)

    @property
    def converged(self):
        """Tell whether n_iter iterations are done or the gain fell below tol."""
        if self.iter >= self.n_iter:
            return True
        return self.iter >= 2 and self.history[-1] - self.history[-2] < self.tol


class BaseChainModel:
    """EM-trained Markov-chain model with Gaussian outputs: fit, score, predict, sample."""

    def __init__(self, topology, min_covar, n_iter, tol, random_state, verbose, init_params,
                 params):
        self.topology = topology
        self.min_covar = min_covar
        self.n_iter = n_iter
        self.tol = tol
        self.random_state = random_state
        self.verbose = verbose
        self.init_params = init_params
        self.params = params

    # -- what subclasses provide -------------------------------------------------------------
    def _chain_sizes(self):
        raise NotImplementedError

    def _init_params(self, sequences, rng):
        raise NotImplementedError

    def _validated(self):
        """Return (startprobs, transmats) lists after checking every parameter."""
        raise NotImplementedError

    def _chain_means(self):
        """Per-chain (N_m, D) means of the last validated parameters."""
        raise NotImplementedError

    def _state_covars(self):
        """(K, D) variances of the last validated parameters."""
        raise NotImplementedError

    def _log_emissions(self, X):
        """(T, K) log-densities of each frame under each joint state (C order)."""
        raise NotImplementedError

    def _do_estep(self, sequences):
        raise NotImplementedError

    def _reset_fit_state(self):
        """Forget whatever a previous fit() left for the E-step (e.g. warm starts)."""

    def _do_mstep(self, stats):
        raise NotImplementedError

    def _emit(self, states, rng):
        raise NotImplementedError

    # -- public API --------------------------------------------------------------------------
    def validate(self):
        """Check every parameter (shapes, stochastic rows, positive variances, finite values)."""
        self._validated()
        return self

    def chain_parameters(self):
        """Return checked per-chain (startprobs, transmats): (N_m,) and (N_m, N_m) arrays."""
        startprobs, transmats = self._validated()
        return list(startprobs), list(transmats)

    def chain_means(self):
        """Return the per-chain output contributions, checked: (N_m, D) arrays, summed."""
        self._validated()
        return self._chain_means()

    def state_means(self):
        """(K, D) output mean of each joint state, K = prod N_m, in C order."""
        from fhmm_ros.core.emissions import joint_means
        return joint_means(self.chain_means())

    def state_covars(self):
        """(K, D) diagonal output variance of each joint state (same order as state_means)."""
        self._validated()
        return self._state_covars()

    def log_emissions(self, X):
        """(T, K) log-densities of each frame of one (T, D) sequence under each joint state."""
        self._validated()
        return self._log_emissions(self._check_X(X))

    @property
    def n_features(self):
        """Dimension D of the observations (known once fitted or means_ is set)."""
        means = getattr(self, 'means_', None)
        if means is None:
            return None
        return int(np.shape(means[0] if isinstance(means, (list, tuple)) else means)[-1])

    def _min_frames(self):
        from fhmm_ros.core.topology import min_frames
        return max(min_frames(n, self.topology) for n in self._chain_sizes())

    def fit(self, sequences, callback=None):
        """
        Estimate parameters by EM from a list of (T_i, D) arrays (lengths may differ).

        As hmmlearn: up to n_iter iterations, each an E-step, an M-step and a report of the
        objective the E-step computed (for the parameters before that M-step), stopping when
        the gain falls below tol; n_iter = 1 updates the parameters once. Nothing carries over
        from a previous fit(): the same data and random_state give the same history.
        callback(monitor), if given, is called after each iteration with the
        ConvergenceMonitor (its history so far), e.g. to report progress.
        """
        check_topology(self.topology)
        floor = np.asarray(self.min_covar, dtype=float)
        if floor.ndim > 1 or floor.size == 0 or not np.all(floor > 0):
            raise ValueError(f'min_covar must be positive: a number, or one per feature, '
                             f'got {self.min_covar}')
        if int(self.n_iter) < 0:
            raise ValueError(f'n_iter must be >= 0, got {self.n_iter}')
        sequences = _checks.as_sequences(sequences, min_frames=self._min_frames())
        n_features = {X.shape[1] for X in sequences}
        if floor.ndim == 1 and n_features != {floor.size}:
            raise ValueError(f'min_covar has {floor.size} floors, the data {sorted(n_features)} '
                             'features')
        rng = check_random_state(self.random_state)
        self._reset_fit_state()
        self._init_params(sequences, rng)
        self._validated()
        self.monitor_ = ConvergenceMonitor(self.tol, int(self.n_iter), self.verbose)
        while self.monitor_.iter < self.monitor_.n_iter:
            stats, log_prob = self._do_estep(sequences)
            self._do_mstep(stats)
            self.monitor_.report(log_prob)
            if callback is not None:
                callback(self.monitor_)
            if self.monitor_.converged:
                break
        assert len(n_features) == 1
        return self

    def _check_X(self, X):
        return _checks.as_sequence(X, self.n_features)

    def score(self, X):
        """Total log-likelihood log P(X | model) of one (T, D) sequence (exact, any length)."""
        startprobs, transmats = self._validated()
        X = self._check_X(X)

        def chunks():
            return (self._log_emissions(X[i:i + SCORE_CHUNK])
                    for i in range(0, X.shape[0], SCORE_CHUNK))
        return chains.log_likelihood(chunks(), startprobs, transmats, exact_chunks=chunks)

    def _viterbi(self, X):
        startprobs, transmats = self._validated()
        X = self._check_X(X)
        return chains.viterbi(self._log_emissions(X), startprobs, transmats)

    def sample(self, n_samples=1, random_state=None):
        """Draw (X, states) of n_samples frames from the model."""
        startprobs, transmats = self._validated()
        rng = check_random_state(self.random_state if random_state is None else random_state)
        n_samples = int(n_samples)
        if n_samples < 1:
            raise ValueError(f'n_samples must be >= 1, got {n_samples}')
        states = np.empty((n_samples, len(startprobs)), dtype=int)
        for m, (pi, A) in enumerate(zip(startprobs, transmats)):
            cum = np.cumsum(A, axis=1)
            s = int(np.searchsorted(np.cumsum(pi), rng.uniform() * pi.sum(), side='right'))
            u = rng.uniform(size=n_samples)
            for t in range(n_samples):
                if t:
                    s = int(np.searchsorted(cum[s], u[t] * cum[s, -1], side='right'))
                states[t, m] = min(s, len(pi) - 1)
        return self._emit(states, rng), states
