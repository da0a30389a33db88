"""
Training takes mirrored left to right: the other side a new performer may lead with.

A class whose task names no side (lie down on the floor, squat, hop on both legs) may be done
leading with either side, while the training performers may all have led with the same one.
Its takes are also seen mirrored in the body's sagittal plane (y -> -y in the body frame: x
forward, y left, z up). A hinge about axis a turned by q, reflected, is a hinge about R a
turned by -q (R = diag(1, -1, 1)); so the partner joint (l_ <-> r_), whose axis is +-R a,
gets -q or +q. The robot's own axes give each sign (robot.axes), never a typed table. The
body tilt's forward channel is kept and its left channel negated (core.tilt). Mirroring a
class whose task names a side (depositFloorR) would teach it the other side's motion, so the
caller says which labels are mirrored.
"""
from fhmm_ros.core.tilt import TILT_CHANNELS
from fhmm_ros.mocap.motion import Motion
from fhmm_ros.training.data import TrainingError
import numpy as np

REFLECT = np.diag([1.0, -1.0, 1.0])      # the sagittal plane's reflection, body frame
SIDES = ('l_', 'r_')
MIRROR_SUFFIX = '~mirrored'
TILT_SIGNS = {TILT_CHANNELS[0]: 1.0, TILT_CHANNELS[1]: -1.0}   # forward kept, left negated


def partner_of(name):
    """Return the joint on the other side (l_x <-> r_x), or the name itself if it has none."""
    for side, other in (SIDES, SIDES[::-1]):
        if name.startswith(side):
            return other + name[len(side):]
    return name


def mirror_plan(joint_names, robot):
    """
    Return (source column, sign) per column: mirrored[:, j] = sign[j] x positions[:, source[j]].

    joint_names: a Motion's columns, robot joints and tilt channels. TrainingError if a joint
    is not the robot's, has no partner among the columns, or the partner's axis is neither
    R a nor -R a (a robot that is not mirror-symmetric cannot be mirrored this way).
    """
    names = list(joint_names)
    source, sign = np.empty(len(names), dtype=int), np.empty(len(names))
    for j, name in enumerate(names):
        if name in TILT_SIGNS:
            source[j], sign[j] = j, TILT_SIGNS[name]
            continue
        partner = partner_of(name)
        if partner not in names:
            raise TrainingError(f'mirroring: joint {name!r} has no partner {partner!r} among '
                                'the columns')
        try:
            other, axis = robot.axes[robot.index(name)], robot.axes[robot.index(partner)]
        except KeyError as exc:
            raise TrainingError(f'mirroring: {exc.args[0]}') from None
        reflected = REFLECT @ axis     # the partner's motion, reflected, turns about this
        if np.allclose(other, reflected, atol=1e-9):
            s = -1.0
        elif np.allclose(other, -reflected, atol=1e-9):
            s = 1.0
        else:
            raise TrainingError(f'mirroring: {name!r} turns about {other.tolist()}, not '
                                f'about +-{reflected.tolist()} (its partner {partner!r} '
                                'reflected); the robot is not mirror-symmetric there')
        source[j], sign[j] = names.index(partner), s
    return source, sign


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
