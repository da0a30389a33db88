"""
How faithfully robot joint angles reproduce a take: per-segment direction errors and more.

Independent of either retargeter: the actor's side comes from fhmm_ros.mocap.human_fk (bone
end points from the ASF/AMC), the robot's from MuJoCo's own `mj_kinematics` at the angles
given. Both sides use the segment definitions of fhmm_ros.mocap.segments. Per take:

* direction error (deg) of every segment, per frame, between actor and robot in the body frame;
* hand (wrist) and ankle position error, relative to limb length (both sides scaled to a limb
  of length 1 from shoulder / hip);
* frames with any joint outside the robot's limits, and the largest joint step between frames.

Frame k of the angles (at `rate` Hz) is compared with the take's frame nearest to k * source_rate
/ rate (the exact frame for 120 -> 30 Hz).
"""
from dataclasses import dataclass

import numpy as np

from .human_fk import HumanPose
from .robot import load_robot
from .robot_fk import load_model, robot_tree, TORSO
from .segments import (BASIS, check_bones, KNEE_AXIS, LIMBS, robot_segments, SEGMENTS,
                       sole_normal)

LIMB_BONES = {'l_hand': ('lhumerus', 'lradius'), 'r_hand': ('rhumerus', 'rradius'),
              'l_ankle': ('lfemur', 'ltibia'), 'r_ankle': ('rfemur', 'rtibia')}
LIMB_FRAMES = {'l_hand': 'thorax', 'r_hand': 'thorax', 'l_ankle': 'root', 'r_ankle': 'root'}
# robot: limb start body (its origin) for each limb
_LIMB_START = {'l_hand': 'l_sho_roll', 'r_hand': 'r_sho_roll', 'l_ankle': 'l_hip_pitch',
               'r_ankle': 'r_hip_pitch'}
_BONE_ENDS = {'l_upper_arm': ('l_sho_roll', 'l_el'), 'r_upper_arm': ('r_sho_roll', 'r_el'),
              'l_thigh': ('l_hip_pitch', 'l_knee'), 'r_thigh': ('r_hip_pitch', 'r_knee'),
              'l_shank': ('l_knee', 'l_ank_pitch'), 'r_shank': ('r_knee', 'r_ank_pitch')}


@dataclass
class TakeFidelity:
    """Per-frame figures of one take."""

    source: str
    direction_deg: dict      # segment -> (T,)
    position_error: dict     # limb -> (T,), in limb lengths
    outside: np.ndarray      # (T,) bool: some joint outside its limits
    steps: np.ndarray        # (T-1,) largest joint step between consecutive frames, radians


def human_segments(pose):
    """Return ({segment: (T, 3)}, {limb: (T, 3)}) of the actor, body frame, robot axes."""
    bones = pose.skeleton.bones
    directions = {}
    for s in SEGMENTS:
        if s.kind == 'facing':
            d = pose.axis(s.bone, s.frame, [0.0, 0.0, 1.0])
        elif s.kind == 'up':
            d = pose.axis(s.bone, s.frame, [0.0, 1.0, 0.0])
        elif s.kind == 'sole':
            tibia = s.bone[0] + 'tibia'
            d = sole_normal(pose.direction(s.bone, s.frame),
                            pose.axis(tibia, s.frame, pose.frame_axis(tibia, KNEE_AXIS)))
        else:
            d = pose.direction(s.bone, s.frame)
        directions[s.name] = d @ BASIS.T
    limbs = {}
    for limb, (inner, outer) in LIMB_BONES.items():
        length = bones[inner].length + bones[outer].length
        limbs[limb] = pose.point(outer, LIMB_FRAMES[limb], inner) @ BASIS.T / length
    return directions, limbs


class RobotFK:
    """MuJoCo forward kinematics of the robot's segments at given joint angles."""

    def __init__(self, model=None, robot=None):
        import mujoco
        self.mujoco = mujoco
        self.model = load_model() if model is None else model
        self.robot = load_robot() if robot is None else robot
        self.data = mujoco.MjData(self.model)
        self.tree = robot_tree(self.model, self.robot)
        ids = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, n)
               for n in self.robot.joint_names]
        self.qpos_index = np.array([self.model.jnt_qposadr[i] for i in ids])
        self.body = {n: self.model.jnt_bodyid[i] for n, i in zip(self.robot.joint_names, ids)}
        self.torso = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, TORSO)

    def frames(self, positions):
        """Return (xpos (T, nbody, 3), xmat (T, nbody, 3, 3)) in the torso frame."""
        positions = np.asarray(positions, dtype=float)
        xpos = np.empty((len(positions), self.model.nbody, 3))
        xmat = np.empty((len(positions), self.model.nbody, 3, 3))
        for t, q in enumerate(positions):
            self.data.qpos[:] = self.model.qpos0
            self.data.qpos[self.qpos_index] = q
            self.mujoco.mj_kinematics(self.model, self.data)
            torso_rot = self.data.xmat[self.torso].reshape(3, 3)
            xpos[t] = (self.data.xpos - self.data.xpos[self.torso]) @ torso_rot
            xmat[t] = torso_rot.T @ self.data.xmat.reshape(-1, 3, 3)
        return xpos, xmat

    def segments(self, positions, skeleton):
        """Return ({segment: (T, 3)}, {limb: (T, 3)}) of the robot, limbs in limb lengths."""
        segs = robot_segments(self.tree, self.model, skeleton)
        xpos, xmat = self.frames(positions)
        directions = {}
        for i, s in enumerate(SEGMENTS):
            if s.name in _BONE_ENDS:
                a, b = (self.body[n] for n in _BONE_ENDS[s.name])
                d = xpos[:, b] - xpos[:, a]
                directions[s.name] = d / np.linalg.norm(d, axis=1, keepdims=True)
            else:
                directions[s.name] = xmat[:, self.body[s.joint]] @ segs.vectors[i]
        limbs = {}
        for limb, (inner, outer) in LIMBS.items():
            la, lb = segs.lengths[limb]
            start = xpos[:, self.body[_LIMB_START[limb]]]
            if limb.endswith('hand'):
                elbow = xpos[:, self.body[limb[0] + '_el']]
                end = elbow + lb * directions[outer]
            else:
                end = xpos[:, self.body[limb[0] + '_ank_pitch']]
            limbs[limb] = (end - start) / (la + lb)
        return directions, limbs


def angle_deg(a, b):
    """Return the angle in degrees between rows of unit vectors a and b."""
    cos = np.clip(np.einsum('ij,ij->i', a, b), -1.0, 1.0)
    return np.degrees(np.arccos(cos))


def take_fidelity(amc, positions, rate, source_rate=120.0, robot_fk=None):
    """Compare robot angles (T, J) at `rate` Hz with the take `amc` (see the module doc)."""
    check_bones(amc.skeleton)
    robot_fk = RobotFK() if robot_fk is None else robot_fk
    positions = np.asarray(positions, dtype=float)
    pose = HumanPose(amc)
    index = np.minimum(np.round(np.arange(len(positions)) * source_rate / rate).astype(int),
                       amc.n_frames - 1)
    human_dir, human_limb = human_segments(pose)
    robot_dir, robot_limb = robot_fk.segments(positions, amc.skeleton)
    direction = {n: angle_deg(robot_dir[n], human_dir[n][index]) for n in robot_dir}
    position = {n: np.linalg.norm(robot_limb[n] - human_limb[n][index], axis=1)
                for n in robot_limb}
    robot = robot_fk.robot
    outside = ~robot.within_limits(positions).all(axis=1)
    steps = np.abs(np.diff(positions, axis=0)).max(axis=1) if len(positions) > 1 else \
        np.zeros(0)
    return TakeFidelity(source=amc.path, direction_deg=direction, position_error=position,
                        outside=outside, steps=steps)


def summarise(results):
    """Return a dict of dataset figures from a list of TakeFidelity."""
    out = {'takes': len(results), 'frames': int(sum(len(r.outside) for r in results))}
    for name in results[0].direction_deg:
        values = np.concatenate([r.direction_deg[name] for r in results])
        out[name] = (float(np.percentile(values, 50)), float(np.percentile(values, 95)))
    for name in results[0].position_error:
        values = np.concatenate([r.position_error[name] for r in results])
        out[name] = (float(np.percentile(values, 50)), float(np.percentile(values, 95)))
    out['outside_pct'] = 100.0 * float(np.concatenate([r.outside for r in results]).mean())
    steps = [r.steps.max() for r in results if len(r.steps)]
    out['max_step'] = float(max(steps)) if steps else 0.0
    worst = max(results, key=lambda r: r.steps.max() if len(r.steps) else 0.0)
    out['max_step_take'] = worst.source
    return out
