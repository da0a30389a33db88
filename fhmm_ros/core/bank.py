"""
A bank of models scored together on a live stream, one frame at a time.

Recognition scores every model of a library on every frame. Models whose chains have the same
sizes are stacked so that each frame costs a few numpy calls per group instead of per model:
one matrix-vector product for all emission densities, one batched product per chain for all
forward filters. Numerics and the staggered sliding window are those of online.py: each value
comes with a gap (``gaps``) such that the exact log-likelihood lies in [value, value + gap];
gap <= eps means exact to rounding. exact=True filters in log space (gap 0, slower).
"""
from fhmm_ros.core import chains, logspace
from fhmm_ros.core.emissions import LOG_2PI
import numpy as np
from scipy.special import logsumexp


def _emission_terms(model):
    """(K, D) precisions, (K, D) precision * mean and (K,) constants of one model's states."""
    means, covars = model.state_means(), model.state_covars()
    precision = 1.0 / covars
    const = np.sum(means * means * precision, axis=1) + np.sum(np.log(covars), axis=1)
    const += means.shape[1] * LOG_2PI
    return precision, means * precision, const


class GroupLogTransitions(logspace.LogTransitions):
    """One chain's transitions in G models: the union of their non-zeros, log weights per model."""

    def __init__(self, As):
        super().__init__(np.any(np.asarray(As) > 0, axis=0).astype(float))
        with np.errstate(divide='ignore'):
            self.log_w = np.log(np.asarray(As)[:, self.src, self.dst])    # (G, nnz)

    def contract_group(self, x):
        """Return log sum_i A_g[i, j] exp(x[g, b, i, r]) for x (G, B, N, R)."""
        G, B, n, R = x.shape
        w = self.log_w
        terms = x[:, :, self.src, :] + w[:, None, :, None]
        shift = np.maximum(np.maximum.reduceat(terms, self.starts, axis=2), -1e300)
        terms -= shift[:, :, self.segment]
        np.exp(terms, out=terms)
        with np.errstate(divide='ignore'):
            out = np.log(np.add.reduceat(terms, self.starts, axis=2)) + shift
        if self.all_cols:
            return out
        full = np.full(x.shape, -np.inf)
        full[:, :, self.cols] = out
        return full


def group_log_step(sizes, log_trans, la):
    """Return log (A' x) for (G, S, K) log vectors, chain by chain (GroupLogTransitions)."""
    G, S = la.shape[:2]
    x = la
    for n, t in zip(sizes, log_trans):
        x = t.contract_group(x.reshape(G, S, n, -1)).transpose(0, 1, 3, 2)
    return x.reshape(G, S, -1)


class _Group:
    """Models with identical chain sizes: stacked parameters and (G, S, K) forward filters."""

    def __init__(self, models, entry, exact=False, emission=None):
        self.sizes = [len(p) for p in models[0].chain_parameters()[0]]
        self.emission = None if emission is None or emission.gaussian else emission
        if self.emission is not None:     # per-joint terms of all G*K states, stacked
            self.terms = self.emission.terms(np.concatenate([m.state_means() for m in models]),
                                             np.concatenate([m.state_covars() for m in models]))
        else:
            terms = [_emission_terms(m) for m in models]
            # [precision | -2 precision * mean] (G*K, 2D): one product gives the quadratic form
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
        self.exact = bool(exact)
        self.lowest = chains.floor(self.sizes)
        self.lost = len(self.sizes) * self.K * chains.TINY
        self.start_row, self.period, self.masks = chains.reachable_table(
            [(s, p[1]) for s, p in zip(starts, params)])                # (G, rows, K)
        self.full = self.masks.all(axis=(0, 2))                            # (rows,)
        self.penalty = np.where(self.masks[:, self.start_row], 0.0, -np.inf)[:, None, :]
        if self.exact:
            self.log_trans = [GroupLogTransitions(A) for A in self.transmats]
            with np.errstate(divide='ignore'):
                self.log_entry = np.log(self.entry)
        self.clear()

    def clear(self):
        """Forget every filter."""
        self.alpha = np.empty((self.G, 0, self.K))   # scaled, or log-space when exact
        self.log_p = np.empty((self.G, 0))
        self.log_E = np.empty((self.G, 0))

    def open_filter(self, count=1):
        """Append `count` filters that have seen no frame yet."""
        self.alpha = np.concatenate([self.alpha, np.zeros((self.G, count, self.K))], axis=1)
        self.log_p = np.concatenate([self.log_p, np.zeros((self.G, count))], axis=1)
        self.log_E = np.concatenate([self.log_E, np.full((self.G, count), -np.inf)], axis=1)

    def keep(self, which):
        """Keep only the filters selected by the (S,) bool `which`."""
        self.alpha, self.log_p, self.log_E = (self.alpha[:, which], self.log_p[:, which],
                                              self.log_E[:, which])

    def log_densities(self, y):
        """(G, K) log-density of one frame y (D,) per state: Gaussian, or the bank's emission."""
        if self.emission is not None:
            return self.emission.frame_log_densities(y, self.terms).reshape(self.G, self.K)
        quad = self.coef @ np.concatenate([y * y, y]) + self.const
        return (-0.5 * quad).reshape(self.G, self.K)

    def step(self, alpha):
        """Advance (G, S, K) filters through each model's own transitions."""
        G, S = alpha.shape[:2]
        x = alpha
        for n, A in zip(self.sizes, self.transmats):
            x = x.reshape(G, S, n, -1).transpose(0, 1, 3, 2) @ A[:, None]
        return x.reshape(G, S, -1)

    def log_step(self, la):
        """Advance (G, S, K) log-space filters through each model's own transitions."""
        return group_log_step(self.sizes, self.log_trans, la)

    def update(self, y, opened, frames, log_b=None):
        """
        One frame for every filter; `opened`: how many filters, the last ones, were just opened.

        frames: (S,) frames each filter has seen before this one (selects reachable states).
        log_b: the frame's (G, K) log-densities if already computed (log_densities(y)).
        """
        if log_b is None:
            log_b = self.log_densities(y)
        stepper, entry = ((self.log_step, self.log_entry) if self.exact
                          else (self.step, self.entry))
        opened = int(opened)
        if opened:
            pred = np.empty_like(self.alpha)
            if pred.shape[1] > opened:
                pred[:, :-opened] = stepper(self.alpha[:, :-opened])
            pred[:, -opened:] = entry[:, None]
        else:
            pred = stepper(self.alpha)
        if self.exact:
            la = pred + log_b[:, None, :]
            norm = logsumexp(la, axis=2)
            self.alpha = la - norm[..., None]
            self.log_p = self.log_p + norm
            return
        settled = self.period == 1 and frames.min() >= self.start_row
        rows = (self.start_row if settled
                else chains.table_rows(frames, self.start_row, self.period))
        if np.all(self.full[rows]):   # every state reachable (e.g. any window after its start)
            masks, lb = None, log_b[:, None, :]
        elif settled:                 # unreachable states at -inf: exp gives them exactly 0
            masks, lb = self.masks[:, rows][:, None, :], log_b[:, None, :] + self.penalty
        else:
            masks, lb = self.masks[:, rows], log_b[:, None, :]
        peak = (lb.max(axis=-1) if masks is None or settled
                else chains.reachable_peak(lb, masks))                      # (G, S or 1)
        self.alpha, log_c, shift, log_r, log_delta = chains.scaled_update(
            pred, lb, peak, masks, self.lowest, self.lost, precise=False, flush=False)
        self.log_E = chains.grow_bound(self.log_E, log_r, log_delta)
        self.log_p = self.log_p + log_c + shift


class BankScorer:
    """
    Log-likelihood of the recent stream under every model of a bank.

    window=None: segment mode, everything since reset() from each model's start distribution.
    window=L frames: sliding window of length in [L - L / n_filters, L], chains entered in any
    state (uniform per chain), cost per frame independent of L. window may also be a list of
    lengths: all their staggered filters share one stack, so a frame costs one update per
    group of models whatever the number of windows (update_windows gives every window).
    emission: a scoring.Emission for the frames' densities (None: the models' Gaussians).
    """

    def __init__(self, models, window=None, n_filters=4, exact=False, emission=None):
        self.models = list(models)
        if not self.models:
            raise ValueError('models is empty: a bank needs at least one model')
        if window is None:
            self.windows = None
        else:
            self.windows = np.atleast_1d(np.asarray(window)).astype(int)
            if self.windows.ndim != 1 or not len(self.windows):
                raise ValueError(f'window must be a length or a list of lengths, got {window}')
            if self.windows.min() < 1:
                raise ValueError(f'window must be >= 1 frame, got {window}')
        if self.windows is None:
            self.window, self.n_filters, self.stride, self._strides = None, 1, None, None
        else:
            counts = np.clip(int(n_filters), 1, self.windows)        # filters per window
            self._strides = np.maximum(1, self.windows // counts)
            self.window, self.n_filters = int(self.windows[0]), int(counts[0])
            self.stride = int(self._strides[0])
        self.exact = bool(exact)
        keys = {}
        for i, m in enumerate(self.models):
            key = (type(m).__name__, tuple(len(p) for p in m.chain_parameters()[0]))
            keys.setdefault(key, []).append(i)
        entry = 'start' if self.windows is None else 'uniform'
        self._groups = [(idx, _Group([self.models[i] for i in idx], entry, self.exact,
                                     emission))
                        for idx in keys.values()]
        self.reset()

    def reset(self):
        """Forget the stream: the next frame opens a new segment / window."""
        for _, g in self._groups:
            g.clear()
        self._frames = np.empty(0, dtype=int)    # frames each filter has seen
        self._owner = np.empty(0, dtype=int)     # the window each filter belongs to
        self._oldest = None                      # each window's oldest filter (stack index)
        self._seen = 0

    def _advance(self, y, densities):
        """Add one frame to every filter (opening and dropping filters as the windows say)."""
        y = np.asarray(y, dtype=float)
        if densities is None:
            densities = [None] * len(self._groups)
        if self.windows is None:
            opening = np.array([0]) if self._seen == 0 else np.empty(0, dtype=int)
        else:
            opening = np.flatnonzero(self._seen % self._strides == 0)
        if len(opening):
            self._frames = np.append(self._frames, np.zeros(len(opening), dtype=int))
            self._owner = np.append(self._owner, opening)
            self._oldest = None
            for _, g in self._groups:
                g.open_filter(len(opening))
        # Filters are opened at the end of the stack, so the fresh ones are the last.
        for (_, g), log_b in zip(self._groups, densities):
            g.update(y, len(opening), self._frames, log_b)
        self._frames += 1
        self._seen += 1
        if self.windows is not None:
            keep = self._frames <= self.windows[self._owner]
            if not keep.all():
                self._frames, self._owner = self._frames[keep], self._owner[keep]
                self._oldest = None
                for _, g in self._groups:
                    g.keep(keep)
        if self._oldest is None:    # filters are stacked oldest first within each window
            count = 1 if self.windows is None else len(self.windows)
            self._oldest = np.array([np.argmax(self._owner == w) for w in range(count)])

    def update(self, y, densities=None):
        """
        Add one frame y (D,); return (log P per model (n_models,), frames scored).

        With several windows, the first window's. densities: the frame's group_densities(y)
        from a bank of the same models, to score it once for several banks. Afterwards
        ``gaps`` (n_models,) tells how far below the exact value each may be.
        """
        self._advance(y, densities)
        first = self._oldest[0]
        out = np.empty(len(self.models))
        for idx, g in self._groups:
            out[idx] = g.log_p[:, first]
        return out, int(self._frames[first])

    def update_windows(self, y, densities=None):
        """Add one frame y (D,); return (log P (n_windows, n_models), frames (n_windows,))."""
        self._advance(y, densities)
        out = np.empty((len(self._oldest), len(self.models)))
        for idx, g in self._groups:
            out[:, idx] = g.log_p[:, self._oldest].T
        return out, self._frames[self._oldest]

    def group_densities(self, y):
        """Return one frame's (G, K) log-densities of each group of models (update's input)."""
        y = np.asarray(y, dtype=float)
        return [g.log_densities(y) for _, g in self._groups]

    def log_densities(self, y, densities=None):
        """
        Return one frame's log-densities per model: a list of (K_m,) arrays, bank order.

        When every model has one kind and chain shape (one group): one (n_models, K) array.
        densities: the frame's group_densities(y) if already computed (then y is not read).
        """
        if densities is None:
            densities = self.group_densities(y)
        if len(self._groups) == 1 and self._groups[0][0] == list(range(len(self.models))):
            return densities[0]
        out = [None] * len(self.models)
        for (idx, _), group in zip(self._groups, densities):
            for i, row in zip(idx, group):
                out[i] = row
        return out

    @property
    def gaps(self):
        """(n_models,): how far below the exact log P each last value may be (0: exact)."""
        out = np.zeros(len(self.models))
        if self._oldest is None:
            return out
        for idx, g in self._groups:
            if g.log_E.shape[1] and not self.exact:
                out[idx] = np.logaddexp(0.0, g.log_E[:, self._oldest[0]])
        return out

    @property
    def certified(self):
        """(n_models,) bool: the last values are exact to rounding (gap <= eps)."""
        return self.gaps <= chains.EPS


class MultiWindowScorer:
    """
    Per-frame log-likelihood of every model over sliding windows of several lengths, averaged.

    windows: window lengths in frames (each with n_filters staggered filters, all in one
    BankScorer stack). A frame is scored once and advances every window's filters together.
    update(y) returns (mean over the windows of log P / frames (n_models,) times the longest
    window's frames, those frames): the mean of per-frame scores weighs the recent past most,
    where the shortest window sees only the current motion and the longer ones its context.
    One window: exactly that window's BankScorer.update.
    """

    def __init__(self, models, windows, n_filters=4, exact=False, emission=None):
        windows = [int(w) for w in windows]
        if not windows:
            raise ValueError('windows is empty: give at least one window length')
        self.bank = BankScorer(models, window=windows, n_filters=n_filters, exact=exact,
                               emission=emission)

    def reset(self):
        """Forget the stream in every window."""
        self.bank.reset()

    def update(self, y, densities=None):
        """
        Add one frame y (D,); return (mean per-frame log P x frames, frames).

        densities: the frame's group_densities(y) from a bank of the same models, if known.
        """
        if len(self.bank.windows) == 1:
            return self.bank.update(y, densities)
        log_p, frames = self.bank.update_windows(y, densities)
        longest = int(frames.max())
        return (log_p / frames[:, None]).mean(axis=0) * longest, longest

    def log_densities(self, y):
        """Return one frame's log-densities per model (BankScorer.log_densities)."""
        return self.bank.log_densities(y)
