"""
Performers moved onto one neutral pose before training.

People hold their joints differently even where they do the same thing: one performer's
elbows are always a little more bent, another's trunk a little more forward. Trained on
their takes as they are, a model spends part of its variance on who performed. Recentring
shifts each performer's takes by a constant pose so that the performers start their takes
alike: a group's neutral pose is the median over its takes of each take's mean of the first
START_FRAMES frames, the reference is the mean of the groups' neutral poses, and every take
of a group is shifted by (reference - its neutral). Positions only, so velocities do not
change; model means stay poses near the training performers' own (generation still works).

A person the library never saw is scored as they are: nothing is needed at recognition time.
Groups come from the take names (a regex with one capture group, e.g. 'HDM_([a-z]+)_'); a
single group is left unchanged.
"""
import dataclasses

from fhmm_ros.training.data import group_function, TrainingError
import numpy as np

START_FRAMES = 10       # frames averaged at the start of a take (1/3 s at 30 Hz)
RECORD = 'recentred'    # the index entry describing it


def take_start(positions, frames=START_FRAMES):
    """Return the mean of a take's first `frames` frames (all of a shorter take)."""
    X = np.asarray(positions, dtype=float)
    if X.ndim != 2 or not len(X):
        raise ValueError(f'expected (T, J) positions with T >= 1, got shape {X.shape}')
    return X[:frames].mean(axis=0)


def neutral_poses(data, group, frames=START_FRAMES):
    """
    Return {group: neutral pose (J,)} of data {label: [(take name, Motion)]}.

    group: take name -> its group (TrainingError names the takes it returns None for).
    """
    starts, unmatched = {}, []
    for items in data.values():
        for name, motion in items:
            key = group(name)
            if key is None:
                unmatched.append(str(name))
                continue
            starts.setdefault(key, []).append(take_start(motion.positions, frames))
    if unmatched:
        shown = ', '.join(sorted(unmatched)[:5]) + (' ...' if len(unmatched) > 5 else '')
        raise TrainingError(f'recentring: {len(unmatched)} take name(s) match no group: '
                            f'{shown}')
    return {key: np.median(np.array(s), axis=0) for key, s in sorted(starts.items())}


def recentred(data, pattern, frames=START_FRAMES):
    """
    Return (data with every group's takes shifted onto the reference, the index record).

    pattern: the regex of the groups (one capture group). The record names the pattern, the
    frames, the reference and each group's neutral pose and number of takes.
    """
    group = group_function(pattern)
    if group is None:
        raise TrainingError('recentring needs a group pattern, e.g. HDM_([a-z]+)_')
    neutral = neutral_poses(data, group, frames)
    if not neutral:
        raise TrainingError('recentring: no takes')
    reference = np.mean(np.array(list(neutral.values())), axis=0)
    shift = {key: reference - pose for key, pose in neutral.items()}
    out, takes = {}, dict.fromkeys(neutral, 0)
    for label, items in data.items():
        out[label] = []
        for name, motion in items:
            key = group(name)
            takes[key] += 1
            out[label].append((name, dataclasses.replace(
                motion, positions=np.asarray(motion.positions) + shift[key])))
    record = {'group_by': pattern, 'start_frames': int(frames),
              'reference': [float(v) for v in reference],
              'groups': {str(key): {'takes': takes[key],
                                    'neutral': [float(v) for v in pose]}
                         for key, pose in neutral.items()}}
    return out, record
