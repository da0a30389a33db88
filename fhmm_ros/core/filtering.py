"""
Low-pass post-processing of generated joint trajectories (Butterworth, second-order sections).

Generated motions are piecewise constant (one mean per state), so they step at every state
change; a robot needs smooth commands. lowpass() filters a whole trajectory forwards and
backwards (zero phase, no lag); CausalLowpass filters a stream chunk by chunk, carrying the
filter state, for live commands (it lags, like any causal filter).
"""
import numpy as np


def _signal():
    """Return scipy.signal, imported at first use: importing it takes about 0.5 s."""
    from scipy import signal
    return signal


def butter_sos(rate_hz, cutoff_hz, order=4):
    """Second-order sections of a digital Butterworth low-pass; check the cutoff first."""
    rate_hz, cutoff_hz, order = float(rate_hz), float(cutoff_hz), int(order)
    if not rate_hz > 0:
        raise ValueError(f'rate_hz must be positive, got {rate_hz}')
    if not 0 < cutoff_hz < rate_hz / 2:
        raise ValueError(f'cutoff_hz must be in (0, rate_hz / 2 = {rate_hz / 2:g}), '
                         f'got {cutoff_hz:g}')
    if order < 1:
        raise ValueError(f'order must be >= 1, got {order}')
    return _signal().butter(order, cutoff_hz, btype='low', fs=rate_hz, output='sos')


def default_padlen(sos):
    """Edge padding sosfiltfilt uses by default (scipy's formula, stated for short inputs)."""
    n_sections = sos.shape[0]
    zeros = min(int(np.sum(sos[:, 2] == 0)), int(np.sum(sos[:, 5] == 0)))
    return 3 * (2 * n_sections + 1 - zeros)


def lowpass(X, rate_hz, cutoff_hz, order=4):
    """
    Zero-phase Butterworth low-pass of X along axis 0 (frames); same shape as X.

    The effective order is doubled (forward and backward passes). Sequences shorter than
    scipy's default edge padding are padded by as much as they allow (T - 1 frames); a
    single frame is returned unchanged.
    """
    sos = butter_sos(rate_hz, cutoff_hz, order)
    X = np.asarray(X, dtype=float)
    if X.ndim == 0:
        raise ValueError('X must have at least one axis (frames)')
    if X.shape[0] < 2:
        return X.copy()
    padlen = min(default_padlen(sos), X.shape[0] - 1)
    return _signal().sosfiltfilt(sos, X, axis=0, padlen=padlen)


class CausalLowpass:
    """
    Streaming Butterworth low-pass: feed (T, D) chunks or single (D,) frames in order.

    initial='steady' starts the filter at rest on the first frame it sees (no start-up
    transient from zero, what a robot command needs); initial='zero' starts from a zero
    state, so chunked output equals scipy.signal.sosfilt on the whole signal.
    """

    def __init__(self, rate_hz, cutoff_hz, order=4, initial='steady'):
        if initial not in ('steady', 'zero'):
            raise ValueError(f"initial must be 'steady' or 'zero', got {initial!r}")
        self.rate_hz = float(rate_hz)
        self.cutoff_hz = float(cutoff_hz)
        self.order = int(order)
        self.initial = initial
        self.sos = butter_sos(rate_hz, cutoff_hz, order)
        self.reset()

    def reset(self, x0=None):
        """Forget the past; with x0 (D,) start at rest on x0 instead of at the first frame."""
        self._zi = None
        if x0 is not None:
            x0 = np.atleast_1d(np.asarray(x0, dtype=float))
            self._zi = _signal().sosfilt_zi(self.sos)[:, :, None] * x0[None, None, :]

    def _start(self, first):
        if self.initial == 'steady':
            self._zi = _signal().sosfilt_zi(self.sos)[:, :, None] * first[None, None, :]
        else:
            self._zi = np.zeros((self.sos.shape[0], 2, first.shape[0]))

    def filter(self, X):  # noqa: A003 (a filter's natural verb)
        """Filter the next chunk (T, D) or frame (D,), continuing from the previous call."""
        X = np.asarray(X, dtype=float)
        single = X.ndim == 1
        X2 = X[None, :] if single else X
        if X2.ndim != 2:
            raise ValueError(f'X must be (T, D) or (D,), got shape {X.shape}')
        if X2.shape[0] == 0:
            return X.copy()
        if self._zi is None:
            self._start(X2[0])
        if self._zi.shape[2] != X2.shape[1]:
            raise ValueError(f'X has {X2.shape[1]} features, the filter state has '
                             f'{self._zi.shape[2]} (call reset() to change)')
        Y, self._zi = _signal().sosfilt(self.sos, X2, axis=0, zi=self._zi)
        return Y[0] if single else Y

    __call__ = filter
