"""
What a model observes: joint positions, optionally followed by their velocities.

A FeatureMap turns (T, J) joint positions into the (T, F) observations a library's models
were trained on; every model of a library shares one. The velocity is a causal difference
over `velocity_span` frames, v_t = (x_t - x_{t-span}) * rate / span (rad/s), with the first
frame repeated before a sequence starts (so a take and a live stream see the same values),
scaled by `velocity_weight` seconds into radians: a weight of 0.1 s puts 1 rad/s on the
scale of 0.1 rad of pose. The identity map (span 0) observes positions only, as every library
before this module did. The first J observation columns are always the positions: model
means sliced to them are poses (generation). Among the positions there may be the body tilt
channels (core.tilt; unitless cosines, not radians): `tilt_weight` multiplies them first, so
the models see weight x tilt and its velocity; callers say which columns they are
(`tilt_columns`, from the channel names).
"""
import collections
from dataclasses import dataclass

import numpy as np

RECORD = 'features'      # the key of a model entry's feature map in a library index


@dataclass(frozen=True)
class FeatureMap:
    """Positions, or positions and causal velocities (span frames, weight seconds)."""

    velocity_span: int = 0          # frames of the difference; 0: positions only
    velocity_weight: float = 0.1    # seconds: v (rad/s) * weight is what the model sees
    tilt_weight: float = 1.0        # the tilt channels' multiplier (core.tilt)

    def __post_init__(self):
        span = self.velocity_span
        if isinstance(span, bool) or int(span) != span or span < 0:
            raise ValueError(f'velocity_span must be a whole number of frames >= 0, got {span!r}')
        if not (np.isfinite(self.velocity_weight) and self.velocity_weight > 0):
            raise ValueError(f'velocity_weight must be positive seconds, got '
                             f'{self.velocity_weight!r}')
        if not (np.isfinite(self.tilt_weight) and self.tilt_weight > 0):
            raise ValueError(f'tilt_weight must be positive, got {self.tilt_weight!r}')
        object.__setattr__(self, 'velocity_span', int(span))
        object.__setattr__(self, 'velocity_weight', float(self.velocity_weight))
        object.__setattr__(self, 'tilt_weight', float(self.tilt_weight))

    @property
    def identity(self):
        """Tell whether the models observe the positions alone."""
        return self.velocity_span == 0

    def n_features(self, n_joints):
        """Return the observation width for n_joints joints."""
        return int(n_joints) * (1 if self.identity else 2)

    def weighted(self, X, tilt_columns=()):
        """Return positions X (T, J) with the tilt columns multiplied by tilt_weight."""
        X = np.asarray(X, dtype=float)
        if len(tilt_columns) and self.tilt_weight != 1.0:
            X = X.copy()
            X[..., list(tilt_columns)] *= self.tilt_weight
        return X

    def transform(self, X, rate_hz, tilt_columns=()):
        """Return the (T, F) observations of (T, J) positions sampled at rate_hz."""
        X = self.weighted(X, tilt_columns)
        if self.identity:
            return X
        k = self.velocity_span
        before = np.concatenate([np.repeat(X[:1], k, axis=0), X])[:len(X)]
        gain = self.velocity_weight * float(rate_hz) / k
        return np.hstack([X, gain * (X - before)])

    def online(self, rate_hz, tilt_columns=()):
        """Return a per-frame transform for a live stream (reset() at a new stream)."""
        return OnlineFeatures(self, rate_hz, tilt_columns)

    def to_record(self):
        """Return the index record (None for positions only: old indexes stay unchanged)."""
        out = {} if self.identity else {'velocity_span': self.velocity_span,
                                        'velocity_weight': self.velocity_weight}
        if self.tilt_weight != 1.0:
            out['tilt_weight'] = self.tilt_weight
        return out or None

    @classmethod
    def from_record(cls, record):
        """Return the map an index record describes (None or absent: positions only)."""
        if record is None:
            return cls()
        keys = {'velocity_span', 'velocity_weight', 'tilt_weight'}
        if not isinstance(record, dict) or set(record) - keys:
            raise ValueError(f'expected a mapping with velocity_span, velocity_weight and '
                             f'tilt_weight, got {record!r}')
        return cls(record.get('velocity_span', 0), record.get('velocity_weight', 0.1),
                   record.get('tilt_weight', 1.0))

    def describe(self):
        """Return a short human-readable name, e.g. 'positions + velocity over 4 frames'."""
        text = 'positions'
        if not self.identity:
            text += (f' + velocity over {self.velocity_span} frames '
                     f'x {self.velocity_weight:g} s')
        if self.tilt_weight != 1.0:
            text += f', tilt x {self.tilt_weight:g}'
        return text


class OnlineFeatures:
    """The FeatureMap applied one frame at a time; equals transform() on the same frames."""

    def __init__(self, features, rate_hz, tilt_columns=()):
        self.features = features
        self.tilt_columns = tuple(int(c) for c in tilt_columns)
        self.gain = (features.velocity_weight * float(rate_hz) /
                     max(features.velocity_span, 1))
        self.history = collections.deque(maxlen=max(features.velocity_span, 1))

    def reset(self):
        """Forget the past frames: the next frame starts a new sequence."""
        self.history.clear()

    def push(self, y):
        """Return the observation of frame y (J,)."""
        y = self.features.weighted(y, self.tilt_columns)
        if self.features.identity:
            return y
        if not self.history:
            self.history.extend([y] * self.history.maxlen)
        before = self.history[0]
        self.history.append(y)
        return np.concatenate([y, self.gain * (y - before)])
