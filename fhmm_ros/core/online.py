"""
Incremental (online) forward filtering for live recognition, one frame at a time.

Numerics as in chains.py: scaled forward variables with the bound E on the mass dropped
below FLOOR (chains.scaled_update). A live filter cannot go back and redo a stream in log
space, so each scorer reports, with its value v, the gap log(1 + E) >= 0: the exact
log-likelihood lies in [v, v + gap]. gap <= eps (``certified``) means v is exact to rounding;
otherwise v is a lower bound, at most gap below the exact value. exact=True runs the filters
in log space instead (logspace.py): exact always, gap 0, at several times the cost per frame.
Two scorers:
- SegmentScorer: log P(y_1..y_t) from the model's start distribution (whole-motion scoring).
- WindowScorer: log P(y_{t-L+1}..y_t) over a sliding window, with the chains allowed to be in
  any state when the window opens (entry distribution uniform per chain unless given). It
  keeps n_filters forward filters started at staggered times and reports the oldest one, so
  the window length L stays within [window - window / n_filters, window] and the cost per
  frame is O(n_filters * K), independent of the window length.
"""
from fhmm_ros.core import chains, logspace
import numpy as np
from scipy.special import logsumexp


def uniform_entry(model):
    """Per-chain uniform start distributions: a motion may be joined in any state."""
    startprobs, _ = model.chain_parameters()
    return [np.full(len(p), 1.0 / len(p)) for p in startprobs]


class _Filters:
    """S forward filters over one model, stepped together: flat (S, K) alpha and log P."""

    def __init__(self, model, entry, exact=False):
        self.model = model
        startprobs, self.transmats = model.chain_parameters()
        self.sizes = [len(p) for p in startprobs]
        entry = entry if entry is not None else startprobs
        self.entry = chains.joint_startprob(entry)
        self.exact = bool(exact)
        self.lowest = chains.floor(self.sizes)
        self.lost = len(self.sizes) * self.entry.size * chains.TINY
        self.start_row, self.period, masks = chains.reachable_table([(entry, self.transmats)])
        self.masks = masks[0]
        self.full = self.masks.all(axis=1)
        if self.exact:
            self.log_trans, _ = logspace.log_transitions(self.transmats)
            self.log_entry = logspace.log_start(entry)
        self.clear()

    def clear(self):
        """Forget every filter."""
        self.alpha = np.empty((0, self.entry.size))   # scaled, or log-space when exact
        self.log_p = np.empty(0)
        self.log_E = np.empty(0)
        self.frames = np.empty(0, dtype=int)

    def start(self):
        """Open a new filter that has seen no frame yet (its first update uses the entry)."""
        self.alpha = np.vstack([self.alpha, np.full(self.entry.size, np.nan)])
        self.log_p = np.append(self.log_p, 0.0)
        self.log_E = np.append(self.log_E, -np.inf)
        self.frames = np.append(self.frames, 0)

    def drop_oldest(self):
        """Forget the filter that has seen the most frames."""
        self.alpha, self.log_p = self.alpha[1:], self.log_p[1:]
        self.log_E, self.frames = self.log_E[1:], self.frames[1:]

    def update(self, log_b):
        """Advance every filter by one frame with log-densities log_b (K,)."""
        if not len(self.log_p):
            return
        fresh = self.frames == 0
        if self.exact:
            self._update_log(log_b, fresh)
        else:
            self._update_scaled(log_b, fresh)
        self.frames += 1

    def _update_scaled(self, log_b, fresh):
        pred = np.empty_like(self.alpha)
        if np.any(~fresh):
            pred[~fresh] = chains.step(self.alpha[~fresh], self.transmats, self.sizes)
        pred[fresh] = self.entry
        settled = self.period == 1 and self.frames.min() >= self.start_row
        rows = (self.start_row if settled
                else chains.table_rows(self.frames, self.start_row, self.period))
        if np.all(self.full[rows]):   # every state reachable (e.g. any window after its start)
            masks = None
            peak = np.array([log_b.max()])
        else:
            masks = self.masks[rows] if not settled else self.masks[rows][None, :]
            peak = chains.reachable_peak(log_b[None, :], masks)
        self.alpha, log_c, shift, log_r, log_delta = chains.scaled_update(
            pred, log_b[None, :], peak, masks, self.lowest, self.lost, precise=False,
            flush=False)
        self.log_E = chains.grow_bound(self.log_E, log_r, log_delta)
        self.log_p = self.log_p + log_c + shift

    def _update_log(self, log_b, fresh):
        la = np.empty_like(self.alpha)
        if np.any(~fresh):
            la[~fresh] = logspace.log_step(self.alpha[~fresh], self.log_trans, self.sizes)
        la[fresh] = self.log_entry
        la += log_b[None, :]
        norm = logsumexp(la, axis=1)
        self.alpha = la - norm[:, None]     # kept normalised: log P accumulates the norms
        self.log_p = self.log_p + norm

    @property
    def gaps(self):
        """log(1 + E) per filter: the exact log-likelihood is at most this much higher."""
        return np.logaddexp(0.0, self.log_E)


class _Certified:
    """The error bound of a scorer's oldest filter: exact log P lies in [value, value + gap]."""

    @property
    def gap(self):
        """Return how far below the exact log P the last value may be (0 up to rounding)."""
        return float(self._filters.gaps[0])

    @property
    def certified(self):
        """Tell whether the last value is exact to rounding (gap <= eps)."""
        return bool(self._filters.log_E[0] <= chains.LOG_EPS)


class SegmentScorer(_Certified):
    """Running log-likelihood of everything since the last reset, from the start distribution."""

    def __init__(self, model, entry=None, exact=False):
        self._filters = _Filters(model, entry, exact)
        self.reset()

    def reset(self):
        """Start a new segment."""
        self._filters.clear()
        self._filters.start()

    def update(self, log_b):
        """Add one frame given its (K,) log-densities; return the segment's log P so far."""
        self._filters.update(np.asarray(log_b, dtype=float))
        return float(self._filters.log_p[0])

    @property
    def n_frames(self):
        """Frames in the current segment."""
        return int(self._filters.frames[0])

    @property
    def log_likelihood(self):
        """Return log P of the current segment (0.0 before its first frame)."""
        return float(self._filters.log_p[0])


class WindowScorer(_Certified):
    """Sliding-window log-likelihood with staggered restarts (cost independent of window)."""

    def __init__(self, model, window, n_filters=4, entry='uniform', exact=False):
        if int(window) < 1 or int(n_filters) < 1:
            raise ValueError(f'window and n_filters must be >= 1, got {window}, {n_filters}')
        self.window = int(window)
        self.n_filters = int(min(n_filters, window))
        self.stride = max(1, self.window // self.n_filters)
        self._entry = uniform_entry(model) if entry == 'uniform' else entry
        self._filters = _Filters(model, self._entry, exact)
        self.reset()

    def reset(self):
        """Forget the stream (e.g. after a gap)."""
        self._filters.clear()
        self._seen = 0

    def update(self, log_b):
        """Add one frame; return (log P of the current window, its length in frames)."""
        if self._seen % self.stride == 0:
            self._filters.start()
        self._filters.update(np.asarray(log_b, dtype=float))
        self._seen += 1
        while self._filters.frames[0] > self.window:
            self._filters.drop_oldest()
        return float(self._filters.log_p[0]), int(self._filters.frames[0])


def frame_log_densities(model, y):
    """Return the (K,) log-densities of one frame y (D,) under every joint state of model."""
    return model.log_emissions(np.asarray(y, dtype=float)[None, :])[0]
