"""
The limb segments compared between actor and robot, and where each sits on the robot.

A segment is a direction in a body frame: legs in the pelvis (the Acclaim root), arms and head
in the thorax; the OP3 has one torso (`body_link`) for both. On the actor a segment is a bone
(start to end); on the robot it is a fixed unit vector `u` carried by one joint's body, so its
direction at pose q is R_body(q) u. Two more quantities are positions relative to the limb's
length: the hand (wrist) from the shoulder and the ankle from the hip, each the length-weighted
sum of its two segments' directions divided by the limb's length, so actor and robot are
compared at one scale whatever their sizes.

The head is compared by where it faces (the head frame's forward axis: the skeleton's +z, the
robot's +x) and by its up axis (skeleton +y, robot +z); the `head` figure reported is the facing.
The feet are compared by the foot bone (ankle to toes) and by a sole normal (`*_sole`): the
foot direction alone leaves the ankle roll free. The actor has no ankle roll (the foot turns
about the shank's knee axis and about the shank), so the sole normal is taken as foot x knee
axis (the tibia's rx axis), which is up-and-back at rest; on the robot the same vector of its
foot frame. The foot bone's own twist is not used: some HDM05 takes store the foot turned by
pi about its own axis (e.g. rfoot rx, rz near -200 deg), which leaves its direction right but
its frame upside down.
"""
from dataclasses import dataclass

import numpy as np

from .errors import MapError
from .kinematics import align, basis_change

# Acclaim rest poses face +z with +x to the actor's left and +y up; robot: x forward, y left.
SKELETON_AXES = {'x': '+y', 'y': '+z', 'z': '+x'}
BASIS = basis_change(SKELETON_AXES)
DOWN = np.array([0.0, 0.0, -1.0])


@dataclass(frozen=True)
class Segment:
    """A direction compared between actor and robot."""

    name: str
    frame: str          # actor bone whose frame is the body frame: 'root' or 'thorax'
    bone: str           # actor bone (its start-to-end direction), or 'head' for the head axes
    joint: str          # robot joint whose body carries the vector
    kind: str = 'bone'  # 'bone', 'facing' or 'up' (head axes), 'sole' (foot x knee axis)


SEGMENTS = (
    Segment('head', 'thorax', 'head', 'head_tilt', 'facing'),
    Segment('head_up', 'thorax', 'head', 'head_tilt', 'up'),
    Segment('l_upper_arm', 'thorax', 'lhumerus', 'l_sho_roll'),
    Segment('l_forearm', 'thorax', 'lradius', 'l_el'),
    Segment('r_upper_arm', 'thorax', 'rhumerus', 'r_sho_roll'),
    Segment('r_forearm', 'thorax', 'rradius', 'r_el'),
    Segment('l_thigh', 'root', 'lfemur', 'l_hip_pitch'),
    Segment('l_shank', 'root', 'ltibia', 'l_knee'),
    Segment('l_foot', 'root', 'lfoot', 'l_ank_roll'),
    Segment('r_thigh', 'root', 'rfemur', 'r_hip_pitch'),
    Segment('r_shank', 'root', 'rtibia', 'r_knee'),
    Segment('r_foot', 'root', 'rfoot', 'r_ank_roll'),
    Segment('l_sole', 'root', 'lfoot', 'l_ank_roll', 'sole'),
    Segment('r_sole', 'root', 'rfoot', 'r_ank_roll', 'sole'),
)
# end effector: (segment nearer the body, outer segment)
LIMBS = {'l_hand': ('l_upper_arm', 'l_forearm'), 'r_hand': ('r_upper_arm', 'r_forearm'),
         'l_ankle': ('l_thigh', 'l_shank'), 'r_ankle': ('r_thigh', 'r_shank')}
# the robot joint whose body origin each limb starts from, and the segment ending at the next
_ROBOT_LINKS = {'l_upper_arm': 'l_el', 'r_upper_arm': 'r_el', 'l_thigh': 'l_knee',
                'r_thigh': 'r_knee', 'l_shank': 'l_ank_pitch', 'r_shank': 'r_ank_pitch'}
REQUIRED_BONES = ('root', 'thorax', 'head', 'lhumerus', 'lradius', 'rhumerus', 'rradius',
                  'lfemur', 'ltibia', 'lfoot', 'rfemur', 'rtibia', 'rfoot')


def segment_names():
    """Return the names of the compared directions, in a fixed order."""
    return tuple(s.name for s in SEGMENTS)


def check_bones(skeleton):
    """Raise MapError naming the skeleton file unless it has every bone the segments read."""
    missing = [b for b in REQUIRED_BONES if b not in skeleton.bones]
    if missing:
        raise MapError(skeleton.path, None, f'the skeleton lacks bones {missing} that IK and the '
                       'fidelity check compare')
    for bone in REQUIRED_BONES[2:]:
        if skeleton.bones[bone].length <= 0:
            raise MapError(skeleton.path, skeleton.bones[bone].line, f'bone {bone!r} has no '
                           'length, so it has no direction to match')


KNEE_AXIS = np.array([1.0, 0.0, 0.0])     # the tibia's rx axis, in its own axis frame


def sole_normal(foot, knee):
    """Return unit foot x knee axis (T, 3), rows where the two are parallel left at zero."""
    n = np.cross(foot, knee)
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    return np.where(norm > 1e-9, n / np.maximum(norm, 1e-300), 0.0)


def foot_vector(skeleton, side):
    """
    Return the robot's foot vector (ankle-roll body frame) for this actor.

    It is the actor's rest foot bone relative to the rest shank, turned so that the shank
    points straight down as the robot's does at zero: the foot of an actor standing in the rest
    pose then matches the robot's flat foot.
    """
    tibia = BASIS @ np.asarray(skeleton.bones[side + 'tibia'].direction)
    foot = BASIS @ np.asarray(skeleton.bones[side + 'foot'].direction)
    vector = align(tibia, DOWN) @ foot
    return vector / np.linalg.norm(vector)


def _forearm_length(model, body, direction):
    """Return how far the body's visual meshes reach along `direction` from its origin."""
    from .robot_fk import quat_matrix
    reach = 0.0
    for g in np.flatnonzero(model.geom_bodyid == body):
        mesh = model.geom_dataid[g]
        if model.geom_group[g] != 2 or mesh < 0:
            continue
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        vertices = model.mesh_vert[start:start + count] @ quat_matrix(model.geom_quat[g]).T
        reach = max(reach, float(((vertices + model.geom_pos[g]) @ direction).max()))
    return reach


@dataclass(frozen=True)
class RobotSegments:
    """Per segment the robot joint index and unit vector; per limb the two segment lengths."""

    joints: np.ndarray       # (S,) joint index carrying segment s
    vectors: np.ndarray      # (S, 3) the vector in that joint's body frame
    lengths: dict            # limb -> (inner length, outer length), metres


def robot_segments(tree, model, skeleton):
    """Return the segment vectors and limb lengths of the robot `tree` for one actor."""
    names = tree.joint_names
    index = {n: i for i, n in enumerate(names)}
    vectors, joints, seg_length = [], [], {}
    for s in SEGMENTS:
        j = index[s.joint]
        joints.append(j)
        if s.kind == 'facing':
            u = np.array([1.0, 0.0, 0.0])
        elif s.kind == 'up':
            u = np.array([0.0, 0.0, 1.0])
        elif s.kind == 'sole':
            u = np.cross(foot_vector(skeleton, s.name[0]), [0.0, 1.0, 0.0])
            u = u / np.linalg.norm(u)
        elif s.name.endswith('foot'):
            u = foot_vector(skeleton, s.name[0])
        elif s.name in _ROBOT_LINKS:
            offset = tree.offsets[index[_ROBOT_LINKS[s.name]]]
            seg_length[s.name] = float(np.linalg.norm(offset))
            u = offset / np.linalg.norm(offset)
        elif s.name.endswith('forearm'):
            # straight arm at zero: the forearm continues the upper arm
            offset = tree.offsets[j]
            u = offset / np.linalg.norm(offset)
            seg_length[s.name] = _forearm_length(model, tree.body_ids[j], u)
        else:
            raise MapError(s.name, None, 'segment has no robot vector')
        vectors.append(u)
    lengths = {limb: (seg_length[a], seg_length[b]) for limb, (a, b) in LIMBS.items()}
    return RobotSegments(joints=np.array(joints), vectors=np.array(vectors), lengths=lengths)


def human_lengths(skeleton):
    """Return limb -> (inner, outer) bone lengths of the actor."""
    bone = {s.name: s.bone for s in SEGMENTS}
    return {limb: (skeleton.bones[bone[a]].length, skeleton.bones[bone[b]].length)
            for limb, (a, b) in LIMBS.items()}


def limb_positions(directions, lengths):
    """Return limb -> (T, 3) end point relative to the limb's start, in limb lengths."""
    out = {}
    for limb, (a, b) in LIMBS.items():
        la, lb = lengths[limb]
        out[limb] = (la * directions[a] + lb * directions[b]) / (la + lb)
    return out
