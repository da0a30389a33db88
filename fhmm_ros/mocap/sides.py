"""
Left and right: which column of a pose mirrors which, from the robot's own axes.

The body's sagittal plane reflects y -> -y in the body frame (x forward, y left, z up). A
hinge about axis a turned by q, reflected, is a hinge about R a turned by -q (R = diag(1, -1,
1)); so the partner joint (l_ <-> r_), whose axis is +-R a, gets -q or +q. The robot's axes give
each sign (robot.axes), never a typed table. The body tilt's forward channel is kept and its
left channel negated (core.tilt). Used to train on mirrored takes (training.mirror) and to
recognise a motion led with either side (Library.with_either_side).
"""
from fhmm_ros.core.tilt import TILT_CHANNELS
import numpy as np

REFLECT = np.diag([1.0, -1.0, 1.0])      # the sagittal plane's reflection, body frame
SIDES = ('l_', 'r_')
TILT_SIGNS = {TILT_CHANNELS[0]: 1.0, TILT_CHANNELS[1]: -1.0}   # forward kept, left negated


class SideError(ValueError):
    """Columns that cannot be mirrored: a joint with no partner, or not mirror-symmetric."""


def partner_of(name):
    """Return the joint on the other side (l_x <-> r_x), or the name itself if it has none."""
    for side, other in (SIDES, SIDES[::-1]):
        if name.startswith(side):
            return other + name[len(side):]
    return name


def mirror_plan(joint_names, robot):
    """
    Return (source column, sign) per column: mirrored[:, j] = sign[j] x positions[:, source[j]].

    joint_names: a pose's columns, robot joints and tilt channels. SideError if a joint is
    not the robot's, has no partner among the columns, or the partner's axis is neither R a
    nor -R a (a robot that is not mirror-symmetric cannot be mirrored this way).
    """
    names = list(joint_names)
    source, sign = np.empty(len(names), dtype=int), np.empty(len(names))
    for j, name in enumerate(names):
        if name in TILT_SIGNS:
            source[j], sign[j] = j, TILT_SIGNS[name]
            continue
        partner = partner_of(name)
        if partner not in names:
            raise SideError(f'mirroring: joint {name!r} has no partner {partner!r} among '
                            'the columns')
        try:
            other, axis = robot.axes[robot.index(name)], robot.axes[robot.index(partner)]
        except KeyError as exc:
            raise SideError(f'mirroring: {exc.args[0]}') from None
        reflected = REFLECT @ axis     # the partner's motion, reflected, turns about this
        if np.allclose(other, reflected, atol=1e-9):
            s = -1.0
        elif np.allclose(other, -reflected, atol=1e-9):
            s = 1.0
        else:
            raise SideError(f'mirroring: {name!r} turns about {other.tolist()}, not '
                            f'about +-{reflected.tolist()} (its partner {partner!r} '
                            'reflected); the robot is not mirror-symmetric there')
        source[j], sign[j] = names.index(partner), s
    return source, sign
