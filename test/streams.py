"""Synthetic joint streams shared by the engine, scoring and feature tests (3 joints, 30 Hz)."""
import numpy as np

RATE = 30.0
JOINTS = ('a', 'b', 'c')


def wave(freq, frames, rng, phase=0.0):
    """Return (frames, 3): a sine of freq Hz per joint (phases 0, 1, 2 rad) plus N(0, 0.05)."""
    t = np.arange(frames)[:, None] / RATE
    return np.sin(2 * np.pi * freq * t + phase + np.arange(3)) + rng.normal(0, 0.05, (frames, 3))


def feed(engine, X, rate=RATE, start=1.0):
    """Push the rows of X stamped start + k / rate; return the segments push() closed."""
    closed = []
    for k, y in enumerate(X):
        result = engine.push(start + k / rate, y)
        if result is not None:
            closed.append(result)
    return closed
