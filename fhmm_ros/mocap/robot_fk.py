"""
Forward kinematics of the robot's joint tree, read once from its MuJoCo model.

The OP3 is a tree of hinge joints under a floating torso (`body_link`). `RobotTree` keeps, for
each joint of the robot in the project's order, its body's offset and rest orientation in the
parent body and its axis, all read from the MjModel; `forward(q)` returns every joint body's
rotation and origin in the torso frame for a batch of poses, by numpy only (no MuJoCo call), and
the Jacobians the IK needs follow from the axes it returns. test/test_mocap_ik.py checks it
against MuJoCo's own `mj_kinematics` on random poses.
"""
from dataclasses import dataclass

import numpy as np

from .errors import MapError
from .robot import load_robot, model_path

TORSO = 'body_link'


def quat_matrix(quat):
    """Return the rotation matrix of a unit quaternion (w, x, y, z) as MuJoCo stores it."""
    w, x, y, z = np.asarray(quat, dtype=float) / np.linalg.norm(quat)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def hinge_rotations(axes, angles):
    """Return rotations (..., J, 3, 3) about unit `axes` (J, 3) by `angles` (..., J)."""
    angles = np.asarray(angles, dtype=float)
    c, s = np.cos(angles)[..., None, None], np.sin(angles)[..., None, None]
    k = np.zeros(axes.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -axes[..., 2], axes[..., 1], -axes[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = axes[..., 2], -axes[..., 1], axes[..., 0]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def load_model(path=None):
    """Load the robot's MuJoCo model (default: the shipped OP3 without floor, op3.xml)."""
    import mujoco
    return mujoco.MjModel.from_xml_path(str(path or model_path('op3.xml')))


@dataclass(frozen=True)
class RobotTree:
    """The joint tree in the robot's joint order; index -1 as a parent means the torso."""

    joint_names: tuple
    parents: np.ndarray       # (J,) index of the parent joint body, -1 for the torso
    offsets: np.ndarray       # (J, 3) body origin in the parent body's frame
    rest: np.ndarray          # (J, 3, 3) body orientation in the parent body's frame
    anchors: np.ndarray       # (J, 3) joint anchor in the body's own frame (0 for the OP3)
    axes: np.ndarray          # (J, 3) unit joint axes in the body's own frame
    levels: tuple             # joint indices grouped by depth, torso children first
    ancestors: np.ndarray     # (J, J) bool: [b, j] True when joint j moves body b (j == b too)
    body_ids: tuple           # MuJoCo body id of each joint's body
    skews: tuple              # (K, K @ K) of the axes, for Rodrigues' formula

    def forward(self, q):
        """Return rotations (..., J, 3, 3) and origins (..., J, 3) of the bodies, torso frame."""
        q = np.asarray(q, dtype=float)
        hinge = hinge_rotations(self.axes, q)
        local = self.rest @ hinge
        # a joint anchored at a away from the body origin moves the origin by rest (a - H a)
        shift = self.anchors - np.einsum('...jab,jb->...ja', hinge, self.anchors)
        base = self.offsets + np.einsum('jab,...jb->...ja', self.rest, shift)
        shape = q.shape[:-1]
        rot = np.empty(shape + (len(self.joint_names), 3, 3))
        pos = np.empty(shape + (len(self.joint_names), 3))
        for level in self.levels:
            parent = self.parents[level]
            if (parent < 0).all():
                rot[..., level, :, :] = local[..., level, :, :]
                pos[..., level, :] = base[..., level, :]
                continue
            prot = rot[..., parent, :, :]
            rot[..., level, :, :] = prot @ local[..., level, :, :]
            pos[..., level, :] = (pos[..., parent, :]
                                  + np.einsum('...jab,...jb->...ja', prot, base[..., level, :]))
        return rot, pos

    def rotations(self, q):
        """Return each body's rotation matrix, (..., J, 3, 3), for poses q (..., J)."""
        k, k2 = self.skews
        q = np.asarray(q, dtype=float)
        local = self.rest @ (np.eye(3) + np.sin(q)[..., None, None] * k
                             + (1.0 - np.cos(q))[..., None, None] * k2)
        rot = np.empty_like(local)
        first = self.levels[0]
        rot[..., first, :, :] = local[..., first, :, :]
        for level in self.levels[1:]:
            rot[..., level, :, :] = rot[..., self.parents[level], :, :] @ local[..., level, :, :]
        return rot

    def world_axes(self, rot):
        """Return the joint axes (..., J, 3) in the torso frame from `forward`'s rotations."""
        return np.einsum('...jab,jb->...ja', rot, self.axes)


def _skews(axes):
    """Return the skew (cross-product) matrices K of unit axes (J, 3), and K @ K."""
    k = np.zeros((len(axes), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axes[:, 2], axes[:, 1], -axes[:, 0]
    k[:, 1, 0], k[:, 2, 0], k[:, 2, 1] = axes[:, 2], -axes[:, 1], axes[:, 0]
    return k, k @ k


def _tree_order(parents):
    depth = np.zeros(len(parents), dtype=int)
    for j in range(len(parents)):
        node = j
        while parents[node] >= 0:
            depth[j] += 1
            node = parents[node]
    return tuple(np.flatnonzero(depth == d) for d in range(depth.max() + 1))


def robot_tree(model=None, robot=None):
    """Read the joint tree of `robot` (default OP3) from its MuJoCo `model` (default shipped)."""
    model = load_model() if model is None else model
    robot = load_robot() if robot is None else robot
    import mujoco
    source = model_path('op3.xml')
    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, TORSO)
    if torso < 0:
        raise MapError(source, None, f'the model has no body {TORSO!r}')
    body_of = {}
    rows = []
    for name in robot.joint_names:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise MapError(source, None, f'the model has no joint {name!r} of {robot.source}')
        if model.jnt_type[jid] != mujoco.mjtJoint.mjJNT_HINGE:
            raise MapError(source, None, f'joint {name!r} is not a hinge')
        body = int(model.jnt_bodyid[jid])
        axis = np.array(model.jnt_axis[jid], dtype=float)
        rest = quat_matrix(model.body_quat[body])
        # op3.yaml gives the axis in the zero-pose body frame (the torso's for the OP3)
        rows.append((name, jid, body, axis, rest))
        body_of[body] = len(rows) - 1
    parents, offsets, rests, anchors, axes = [], [], [], [], []
    for i, (name, jid, body, axis, rest) in enumerate(rows):
        parent = int(model.body_parentid[body])
        if parent != torso and parent not in body_of:
            raise MapError(source, None, f'joint {name!r}: its body hangs from a body without '
                           'one of the robot joints')
        parents.append(-1 if parent == torso else body_of[parent])
        offsets.append(np.array(model.body_pos[body], dtype=float))
        rests.append(rest)
        anchors.append(np.array(model.jnt_pos[jid], dtype=float))
        axes.append(axis / np.linalg.norm(axis))
    parents = np.array(parents)
    levels = _tree_order(parents)
    rest_world = np.zeros((len(rows), 3, 3))
    for level in levels:
        for j in level:
            above = np.eye(3) if parents[j] < 0 else rest_world[parents[j]]
            rest_world[j] = above @ rests[j]
    for j, (name, *_rest) in enumerate(rows):
        zero_axis = rest_world[j] @ axes[j]
        if not np.allclose(zero_axis, robot.axes[j], atol=1e-6):
            raise MapError(source, None, f'joint {name!r}: axis {zero_axis.tolist()} at the zero '
                           f'pose differs from {robot.source} ({robot.axes[j].tolist()})')
    ancestors = np.zeros((len(rows), len(rows)), dtype=bool)
    for b in range(len(rows)):
        node = b
        while node >= 0:
            ancestors[b, node] = True
            node = parents[node]
    arrays = [parents, np.array(offsets), np.array(rests), np.array(anchors), np.array(axes)]
    for array in arrays + [ancestors]:
        array.setflags(write=False)
    return RobotTree(joint_names=robot.joint_names, parents=arrays[0], offsets=arrays[1],
                     rest=arrays[2], anchors=arrays[3], axes=arrays[4], levels=levels,
                     ancestors=ancestors, body_ids=tuple(r[2] for r in rows),
                     skews=_skews(arrays[4]))
