"""
A model and its mirror image as one HMM: a motion recognised whichever side leads it.

For a fitted GaussianHMM lambda and a reflection of the observations y -> S y (each feature
taken from a source feature, times a sign: S a signed permutation), the mixture

    P(Y) = 1/2 P(Y | lambda) + 1/2 P(S Y | lambda)

is itself an HMM of 2N states: block-diagonal transitions (a path never changes branch), each
branch half the start, the second branch's means S^-1 mu (S is its own inverse for a
reflection: partners swap, signs square to one) and its variances permuted alike. Scoring
with it is exact (no retraining); its states per frame double.
"""
import copy

from fhmm_ros.core.hmm import GaussianHMM
import numpy as np


def check_reflection(source, sign, n_features):
    """Return (source, sign) as arrays if they are an involutive signed permutation; else raise."""
    source = np.asarray(source)
    sign = np.asarray(sign, dtype=float)
    if (source.shape != (n_features,) or sign.shape != (n_features,)
            or not np.issubdtype(source.dtype, np.integer)):
        raise ValueError(f'a reflection needs {n_features} integer sources and signs, got '
                         f'shapes {source.shape} and {sign.shape}')
    if sorted(source.tolist()) != list(range(n_features)):
        raise ValueError('a reflection must take each feature from exactly one feature')
    if not np.all(np.abs(sign) == 1.0):
        raise ValueError("a reflection's signs must be +1 or -1")
    if not (np.array_equal(source[source], np.arange(n_features))
            and np.all(sign * sign[source] == 1.0)):
        raise ValueError('a reflection must be its own inverse (reflected twice: the pose)')
    return source.astype(int), sign


def either_side(model, source, sign):
    """
    Return the 2N-state HMM of the model and its mirror image, half each (module docstring).

    model: a fitted GaussianHMM observing F features; source, sign (F,): the reflection,
    reflected[:, f] = sign[f] * Y[:, source[f]]. TypeError for a factorial model (the mixture
    of two FHMMs is not factorial), ValueError for a bad reflection.
    """
    if not isinstance(model, GaussianHMM):
        raise TypeError(f'either_side needs a GaussianHMM, got {type(model).__name__} (a '
                        'mixture of two factorial models is not factorial)')
    means = np.asarray(model.means_, dtype=float)
    N, F = means.shape
    source, sign = check_reflection(source, sign, F)
    covars = np.asarray(model.covars_, dtype=float)
    out = copy.deepcopy(model)
    out.n_states = 2 * N
    out.startprob_ = np.concatenate([model.startprob_, model.startprob_]) / 2.0
    A = np.zeros((2 * N, 2 * N))
    A[:N, :N] = A[N:, N:] = model.transmat_
    out.transmat_ = A
    out.means_ = np.vstack([means, means[:, source] * sign])     # S^-1 mu = S mu
    out.covars_ = np.vstack([covars, covars[:, source]])
    return out


def either_side_end_states(end_weights, n_states):
    """Return the [[state, weight], ...] rows of both branches: each end state, halved, twice."""
    e = np.asarray(end_weights, dtype=float).reshape(-1)
    if e.shape != (n_states,):
        raise ValueError(f'end weights need {n_states} entries, got {e.shape}')
    e = e / e.sum()
    return [[int(k) + b * n_states, round(float(e[k]) / 2.0, 9)]
            for b in (0, 1) for k in np.flatnonzero(e)]
