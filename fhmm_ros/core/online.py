"""
Incremental (online) forward filtering for live recognition, one frame at a time.

Numerics as in chains.py: scaled forward variables, log-densities shifted by their maximum
over the reachable states. Unlike batch scoring, a live filter cannot go back and redo a
stream in log space, so after a frame that only filtered-out states explain (hundreds of nats
better than every kept state) its value is a lower bound on the exact log-likelihood; window
mode forgets such frames within one window. Two scorers:
- SegmentScorer: log P(y_1..y_t) from the model's start distribution (whole-motion scoring).
- WindowScorer: log P(y_{t-L+1}..y_t) over a sliding window, with the chains allowed to be in
  any state when the window opens (entry distribution uniform per chain unless given). It
  keeps n_filters forward filters started at staggered times and reports the oldest one, so
  the window length L stays within [window - window / n_filters, window] and the cost per
  frame is O(n_filters * K), independent of the window length.
"""
from fhmm_ros.core import chains
import numpy as np


def uniform_entry(model):
    """Per-chain uniform start distributions: a motion may be joined in any state."""
    startprobs, _ = model.chain_parameters()
    return [np.full(len(p), 1.0 / len(p)) for p in startprobs]


class _Filters:
    """S forward filters over one model, stepped together: flat (S, K) alpha and log P."""

    def __init__(self, model, entry):
        self.model = model
        startprobs, self.transmats = model.chain_parameters()
        self.sizes = [len(p) for p in startprobs]
        self.entry = chains.joint_startprob(entry if entry is not None else startprobs)
        self.alpha = np.empty((0, self.entry.size))
        self.log_p = np.empty(0)
        self.frames = np.empty(0, dtype=int)

    def start(self):
        """Open a new filter that has seen no frame yet (its first update uses the entry)."""
        self.alpha = np.vstack([self.alpha, np.full(self.entry.size, np.nan)])
        self.log_p = np.append(self.log_p, 0.0)
        self.frames = np.append(self.frames, 0)

    def drop_oldest(self):
        """Forget the filter that has seen the most frames."""
        self.alpha, self.log_p, self.frames = self.alpha[1:], self.log_p[1:], self.frames[1:]

    def update(self, log_b):
        """Advance every filter by one frame with log-densities log_b (K,)."""
        if not len(self.log_p):
            return
        fresh = self.frames == 0
        pred = np.empty_like(self.alpha)
        if np.any(~fresh):
            pred[~fresh] = chains.step(self.alpha[~fresh], self.transmats, self.sizes)
        pred[fresh] = self.entry
        peak = float(log_b.max())
        b = np.exp(log_b - peak)
        a = pred * b
        c = a.sum(axis=1)
        for i in np.flatnonzero(~(c > chains.TINY)):
            bi, shift = chains._rescaled(pred[i], log_b)
            a[i] = pred[i] * bi
            c[i] = a[i].sum()
            self.log_p[i] += shift - peak
        self.alpha = a / c[:, None]
        self.log_p += np.log(c) + peak
        self.frames += 1


class SegmentScorer:
    """Running log-likelihood of everything since the last reset, from the start distribution."""

    def __init__(self, model, entry=None):
        self._filters = _Filters(model, entry)
        self.reset()

    def reset(self):
        """Start a new segment."""
        self._filters.alpha = np.empty((0, self._filters.entry.size))
        self._filters.log_p = np.empty(0)
        self._filters.frames = np.empty(0, dtype=int)
        self._filters.start()

    def update(self, log_b):
        """Add one frame given its (K,) log-densities; return the segment's log P so far."""
        self._filters.update(log_b)
        return float(self._filters.log_p[0])

    @property
    def n_frames(self):
        """Frames in the current segment."""
        return int(self._filters.frames[0])

    @property
    def log_likelihood(self):
        """Return log P of the current segment (0.0 before its first frame)."""
        return float(self._filters.log_p[0])


class WindowScorer:
    """Sliding-window log-likelihood with staggered restarts (cost independent of window)."""

    def __init__(self, model, window, n_filters=4, entry='uniform'):
        if int(window) < 1 or int(n_filters) < 1:
            raise ValueError(f'window and n_filters must be >= 1, got {window}, {n_filters}')
        self.window = int(window)
        self.n_filters = int(min(n_filters, window))
        self.stride = max(1, self.window // self.n_filters)
        self._entry = uniform_entry(model) if entry == 'uniform' else entry
        self._filters = _Filters(model, self._entry)
        self.reset()

    def reset(self):
        """Forget the stream (e.g. after a gap)."""
        self._filters.alpha = np.empty((0, self._filters.entry.size))
        self._filters.log_p = np.empty(0)
        self._filters.frames = np.empty(0, dtype=int)
        self._seen = 0

    def update(self, log_b):
        """Add one frame; return (log P of the current window, its length in frames)."""
        if self._seen % self.stride == 0:
            self._filters.start()
        self._filters.update(log_b)
        self._seen += 1
        while self._filters.frames[0] > self.window:
            self._filters.drop_oldest()
        return float(self._filters.log_p[0]), int(self._filters.frames[0])


def frame_log_densities(model, y):
    """Return the (K,) log-densities of one frame y (D,) under every joint state of model."""
    return model._log_emissions(np.asarray(y, dtype=float)[None, :])[0]
