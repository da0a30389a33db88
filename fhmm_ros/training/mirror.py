"""
Training takes mirrored left to right: the other side a new performer may lead with.

A class whose task names no side (lie down on the floor, squat, hop on both legs) may be done
leading with either side, while the training performers may all have led with the same one.
Its takes are also seen mirrored in the body's sagittal plane; which column mirrors which,
with what sign, comes from the robot's axes (mocap.sides). Mirroring a class whose task names
a side (depositFloorR) would teach it the other side's motion, so the caller says which
labels are mirrored.
"""
from fhmm_ros.mocap import sides
from fhmm_ros.mocap.motion import Motion
from fhmm_ros.training.data import TrainingError
import numpy as np

MIRROR_SUFFIX = '~mirrored'


def mirror_plan(joint_names, robot):
    """Return (source column, sign) per column (mocap.sides.mirror_plan); TrainingError if bad."""
    try:
        return sides.mirror_plan(joint_names, robot)
    except sides.SideError as exc:
        raise TrainingError(str(exc)) from None


def mirrored(motion, robot):
    """Return the Motion mirrored in the sagittal plane (its source marked MIRROR_SUFFIX)."""
    source, sign = mirror_plan(motion.joint_names, robot)
    positions = np.asarray(motion.positions)[:, source] * sign
    return Motion(motion.joint_names, positions, motion.rate, motion.label,
                  f'{motion.source}{MIRROR_SUFFIX}')


def check_labels(labels):
    """Return labels to mirror as a sorted tuple of distinct non-empty names (or raise)."""
    out = tuple(sorted({str(v).strip() for v in labels}))
    if not out or not all(out):
        raise TrainingError(f'mirror: expected class labels, got {list(labels)!r}')
    return out


def with_mirrors(items, robot):
    """Return items [(take name, Motion)] followed by each one mirrored ('NAME~mirrored')."""
    return list(items) + [(f'{name}{MIRROR_SUFFIX}', mirrored(m, robot)) for name, m in items]
