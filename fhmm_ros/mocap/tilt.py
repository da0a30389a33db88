"""
The body tilt channels of an Acclaim take (fhmm_ros.core.tilt), from its root's orientation.

The root (the pelvis) carries the take's global rotation; the world's up direction seen from
it, in the robot's axes (fhmm_ros.mocap.segments.BASIS), gives the two channels. They are
resampled like the retargeter's directions (mocap.ik: exact picks for integer ratios), so a
take's tilt has one row per frame of its joint angles.
"""
from fhmm_ros.core.tilt import tilt_of_up
import numpy as np

from .ik import resample_directions, SKELETON_UP
from .kinematics import Pose
from .segments import BASIS


def root_up(amc):
    """Return the world's up direction (T, 3) in the root's frame, robot axes, at 120 Hz."""
    if 'root' not in amc.skeleton.bones:
        raise ValueError(f'{amc.path}: the skeleton has no root bone')
    rotation = Pose(amc).local('root')                         # root -> world, skeleton axes
    return np.einsum('tji,j->ti', rotation, SKELETON_UP) @ BASIS.T


def take_tilt(amc, rate, source_rate):
    """Return the tilt channels (T_out, 2) of a take at `rate` Hz."""
    up = resample_directions({'up': root_up(amc)}, source_rate, rate)['up']
    return tilt_of_up(up)
