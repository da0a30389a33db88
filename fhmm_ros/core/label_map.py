"""
A learned map from the models' window scores to labels (multinomial logistic regression).

Each model scores a window by its log-likelihood per frame; the generative decision is the
argmax. On performers the models never saw, the scores are biased in ways that repeat (a broad
model wins the poor fits of several classes, two classes trade the same phases), and those
biases can be learned from held-out streams: the window scores relative to the best one,
r = s - max(s), go through one linear softmax layer, logits = W r + b, and the label is the
argmax of the logits. W and b are fitted by penalised maximum likelihood (mean cross-entropy
plus penalty x |W|^2; b is not penalised), with scipy's L-BFGS, so a fit is deterministic.

The map only applies to a library with exactly its labels (a model added later, or one left
out, changes what r means): LabelMap.for_labels returns None otherwise.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from scipy.special import logsumexp


@dataclass(frozen=True)
class LabelMap:
    """logits = weights @ (scores - max scores) + bias, over `labels` in this order."""

    labels: tuple
    weights: np.ndarray     # (K, K)
    bias: np.ndarray        # (K,)

    def __post_init__(self):
        k = len(self.labels)
        w = np.asarray(self.weights, dtype=float)
        b = np.asarray(self.bias, dtype=float)
        if k == 0 or w.shape != (k, k) or b.shape != (k,):
            raise ValueError(f'a label map over {k} labels needs ({k}, {k}) weights and {k} '
                             f'biases, got {w.shape} and {b.shape}')
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(b))):
            raise ValueError('label map weights and biases must be finite')
        object.__setattr__(self, 'labels', tuple(str(x) for x in self.labels))
        object.__setattr__(self, 'weights', w)
        object.__setattr__(self, 'bias', b)

    def logits(self, scores):
        """Return the logits, (K,) or (N, K), of model scores shaped the same."""
        s = np.asarray(scores, dtype=float)
        r = s - np.max(s, axis=-1, keepdims=True)
        return r @ self.weights.T + self.bias

    def probabilities(self, scores):
        """Return P(label | scores): the softmax of the logits."""
        z = self.logits(scores)
        return np.exp(z - logsumexp(z, axis=-1, keepdims=True))

    def winner(self, scores):
        """Return the index of the winning label (of each row)."""
        return np.argmax(self.logits(scores), axis=-1)

    def record(self):
        """Return the map as plain data for a library index."""
        return {'labels': list(self.labels), 'weights': self.weights.tolist(),
                'bias': self.bias.tolist()}

    @classmethod
    def from_record(cls, record):
        """Return the map a record() describes."""
        return cls(tuple(record['labels']), np.array(record['weights'], dtype=float),
                   np.array(record['bias'], dtype=float))

    def for_labels(self, labels):
        """Return the map reordered to `labels`, or None if they are not its labels."""
        labels = tuple(labels)
        if sorted(labels) != sorted(self.labels) or len(set(labels)) != len(labels):
            return None
        order = [self.labels.index(x) for x in labels]
        return LabelMap(labels, self.weights[np.ix_(order, order)], self.bias[order])


def fit_label_map(labels, scores, truth, penalty, max_iter=3000):
    """
    Fit a LabelMap to window scores (N, K) and true label indices (N,) into labels.

    Minimises the mean cross-entropy plus penalty x |weights|^2 from zero weights and biases.
    """
    s = np.asarray(scores, dtype=float)
    y = np.asarray(truth, dtype=int)
    n, k = s.shape if s.ndim == 2 else (0, 0)
    if n == 0 or k != len(labels) or y.shape != (n,):
        raise ValueError(f'need (N, {len(labels)}) scores and N truths, got {s.shape} and '
                         f'{y.shape}')
    if not np.all(np.isfinite(s)) or not penalty > 0:
        raise ValueError('scores must be finite and the penalty positive')
    r = s - s.max(axis=1, keepdims=True)
    onehot = np.zeros((n, k))
    onehot[np.arange(n), y] = 1.0

    def loss(x):
        w, b = x[:k * k].reshape(k, k), x[k * k:]
        z = r @ w.T + b
        log_p = z - logsumexp(z, axis=1, keepdims=True)
        g = (np.exp(log_p) - onehot) / n
        value = -np.sum(onehot * log_p) / n + penalty * np.sum(w * w)
        return value, np.concatenate([(g.T @ r + 2 * penalty * w).ravel(), g.sum(axis=0)])

    res = minimize(loss, np.zeros(k * k + k), jac=True, method='L-BFGS-B',
                   options={'maxiter': int(max_iter)})
    return LabelMap(tuple(labels), res.x[:k * k].reshape(k, k), res.x[k * k:])
