"""
A bank of models scored together on a live stream, one frame at a time.

Recognition scores every model of a library on every frame. Models whose chains have the same
sizes are stacked so that each frame costs a few numpy calls per group instead of per model:
one matrix-vector product for all emission densities, one batched product per chain for all
forward filters. Numerics (including the lower-bound caveat after frames only dropped states
explain) and the staggered sliding window are those of online.py.
"""
from fhmm_ros.core import chains
from fhmm_ros.core.emissions import LOG_2PI
import numpy as np


def _emission_terms(model):
    """(K, D) precisions, (K, D) precision * mean and (K,) constants of one model's states."""
    means, covars = model.state_means(), model.state_covars()
    precision = 1.0 / covars
    const = np.sum(means * means * precision, axis=1) + np.sum(np.log(covars), axis=1)
    const += means.shape[1] * LOG_2PI
    return precision, means * precision, const


class _Group:
    """Models with identical chain sizes: stacked parameters and (G, S, K) forward filters."""

    def __init__(self, models, entry):
        self.sizes = [len(p) for p in models[0].chain_parameters()[0]]
        terms = [_emission_terms(m) for m in models]
        # [precision | -2 precision * mean] (G*K, 2D): one product gives the quadratic form.
        self.coef = np.concatenate([np.hstack([t[0], -2.0 * t[1]]) for t in terms])
        self.const = np.concatenate([t[2] for t in terms])    # (G*K,)
        params = [m.chain_parameters() for m in models]
        self.transmats = [np.stack([p[1][c] for p in params]) for c in range(len(self.sizes))]
        if entry == 'uniform':
            starts = [[np.full(n, 1.0 / n) for n in self.sizes] for _ in models]
        else:
            starts = [p[0] for p in params]
        self.entry = np.stack([chains.joint_startprob(s) for s in starts])  # (G, K)
        self.G, self.K = len(models), self.entry.shape[1]
        self.alpha = np.empty((self.G, 0, self.K))
        self.log_p = np.empty((self.G, 0))

    def log_densities(self, y):
        """(G, K) log N(y; state mean, state covariance) for one frame y (D,)."""
        quad = self.coef @ np.concatenate([y * y, y]) + self.const
        return (-0.5 * quad).reshape(self.G, self.K)

    def step(self, alpha):
        """Advance (G, S, K) filters through each model's own transitions."""
        G, S = alpha.shape[:2]
        x = alpha
        for n, A in zip(self.sizes, self.transmats):
            x = x.reshape(G, S, n, -1).transpose(0, 1, 3, 2) @ A[:, None]
        return x.reshape(G, S, -1)

    def update(self, y, opened):
        """One frame for every filter; `opened`: the last filter was just opened (no frame yet)."""
        log_b = self.log_densities(y)
        if opened:
            pred = np.empty_like(self.alpha)
            if pred.shape[1] > 1:
                pred[:, :-1] = self.step(self.alpha[:, :-1])
            pred[:, -1] = self.entry
        else:
            pred = self.step(self.alpha)
        peak = log_b.max(axis=1)
        a = pred * np.exp(log_b - peak[:, None])[:, None, :]
        c = a.sum(axis=2)
        shift = peak[:, None]
        if not c.min() > chains.TINY:
            shift = np.repeat(shift, c.shape[1], axis=1)
            for g, s in zip(*np.nonzero(~(c > chains.TINY))):
                bi, shift[g, s] = chains._rescaled(pred[g, s], log_b[g])
                a[g, s] = pred[g, s] * bi
                c[g, s] = a[g, s].sum()
        self.alpha = a / c[..., None]
        self.log_p = self.log_p + np.log(c) + shift


class BankScorer:
    """
    Log-likelihood of the recent stream under every model of a bank.

    window=None: segment mode, everything since reset() from each model's start distribution.
    window=L frames: sliding window of length in [L - L / n_filters, L], chains entered in any
    state (uniform per chain), cost per frame independent of L.
    """

    def __init__(self, models, window=None, n_filters=4):
        self.models = list(models)
        if not self.models:
            raise ValueError('models is empty: a bank needs at least one model')
        self.window = None if window is None else int(window)
        if self.window is not None and self.window < 1:
            raise ValueError(f'window must be >= 1 frame, got {window}')
        self.n_filters = 1 if self.window is None else int(max(1, min(n_filters, self.window)))
        self.stride = None if self.window is None else max(1, self.window // self.n_filters)
        keys = {}
        for i, m in enumerate(self.models):
            key = (type(m).__name__, tuple(len(p) for p in m.chain_parameters()[0]))
            keys.setdefault(key, []).append(i)
        entry = 'start' if self.window is None else 'uniform'
        self._groups = [(idx, _Group([self.models[i] for i in idx], entry))
                        for idx in keys.values()]
        self.reset()

    def reset(self):
        """Forget the stream: the next frame opens a new segment / window."""
        for _, g in self._groups:
            g.alpha = np.empty((g.G, 0, g.K))
            g.log_p = np.empty((g.G, 0))
        self._frames = np.empty(0, dtype=int)
        self._seen = 0

    def update(self, y):
        """Add one frame y (D,); return (log P per model (n_models,), frames scored)."""
        y = np.asarray(y, dtype=float)
        opening = (self._seen == 0 if self.window is None else self._seen % self.stride == 0)
        if opening:
            self._frames = np.append(self._frames, 0)
            for _, g in self._groups:
                g.alpha = np.concatenate([g.alpha, np.zeros((g.G, 1, g.K))], axis=1)
                g.log_p = np.concatenate([g.log_p, np.zeros((g.G, 1))], axis=1)
        # A filter is opened at the end of the stack, so only the last one can be fresh.
        out = np.empty(len(self.models))
        for idx, g in self._groups:
            g.update(y, opening)
        self._frames += 1
        self._seen += 1
        if self.window is not None:
            keep = self._frames <= self.window
            if not keep.all():
                self._frames = self._frames[keep]
                for _, g in self._groups:
                    g.alpha, g.log_p = g.alpha[:, keep], g.log_p[:, keep]
        for idx, g in self._groups:
            out[idx] = g.log_p[:, 0]
        return out, int(self._frames[0])
