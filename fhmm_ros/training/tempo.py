"""
Training takes played faster and slower: tempos a new performer may have and the data lacks.

A performer the library never saw may move at another pace than the training performers.
Each take is also replayed at each speed factor (1.25: a quarter faster, so 4/5 of the
frames) by linear interpolation in time on its own frame rate (mocap.timebase), before the
features are computed, so its velocities scale with the speed as a faster person's would.
"""
from fhmm_ros.mocap.motion import Motion
from fhmm_ros.mocap.timebase import resample_regular
import numpy as np


def check_speeds(speeds):
    """Return speeds as a sorted tuple of distinct positive floats other than 1 (or raise)."""
    out = tuple(sorted({float(s) for s in speeds}))
    if not out or not all(np.isfinite(s) and s > 0 and s != 1.0 for s in out):
        raise ValueError(f'speeds must be positive factors other than 1, got {list(speeds)}')
    return out


def replayed(motion, speed):
    """Return the Motion played `speed` times as fast, at its own frame rate."""
    positions = resample_regular(motion.positions, motion.rate * speed, motion.rate)
    return Motion(motion.joint_names, positions, motion.rate, motion.label, motion.source)


def with_tempos(items, speeds, min_frames=1):
    """
    Return items [(take name, Motion)] followed by each take replayed at each speed.

    A replay is named 'NAME@xSPEED'; one shorter than min_frames (a fast replay of a short
    take, too short for a left-to-right chain) is left out.
    """
    out = list(items)
    for speed in check_speeds(speeds):
        for name, motion in items:
            copy = replayed(motion, speed)
            if len(copy) >= min_frames:
                out.append((f'{name}@x{speed:g}', copy))
    return out
