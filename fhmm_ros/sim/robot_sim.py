"""
The OP3 in MuJoCo without ROS: load the model, drive its position servos, read its state.

fixed_base removes the torso's free joint and hangs the robot HANG_M above its standing
height (a robot on a stand: the feet never reach the floor); otherwise it stands on the
floor and may fall. The servos are the model's position actuators (torque = kp (ctrl - q)
- damping qdot, clipped to +-5 N m). kp_scale multiplies the stock kp (21.1 N m/rad, a soft
servo): the real OP3's Dynamixel servos are much stiffer position loops. With
velocity_feedforward the commanded velocity is added to the setpoint as ctrl = q_ref +
(damping / kp) qdot_ref, so that the joint damping does not make the servo lag a moving
setpoint (what a servo's velocity feed-forward does).
"""
import numpy as np

HANG_M = 0.25            # how far a fixed-base robot is lifted above its standing pose
FALL_HEIGHT_M = 0.18     # torso lower than this: fallen
FALL_TILT_DEG = 60.0     # torso tilted further than this from upright: fallen


def _mujoco():
    import mujoco
    return mujoco


class RobotSim:
    """A MuJoCo humanoid whose named hinge joints each have a position actuator <joint>_act."""

    def __init__(self, joint_names, model_xml=None, fixed_base=False, kp_scale=1.0,
                 velocity_feedforward=False, self_collision=True, base_body='body_link'):
        mujoco = _mujoco()
        if model_xml is None:
            from fhmm_ros.mocap.robot import model_path
            model_xml = model_path()
        spec = mujoco.MjSpec.from_file(str(model_xml))
        base = spec.body(base_body)
        if base is None:
            raise ValueError(f'model {model_xml}: no body named {base_body!r}')
        if fixed_base:
            for joint in list(base.joints):
                if joint.type == mujoco.mjtJoint.mjJNT_FREE:
                    spec.delete(joint)
            base.pos = [base.pos[0], base.pos[1], base.pos[2] + HANG_M]
            # Welded to the world, the torso loses MuJoCo's parent-child contact filter (the
            # world is nobody's parent there): exclude its contacts with its children again.
            for child in base.bodies:
                spec.add_exclude(bodyname1=base.name, bodyname2=child.name)
        if not self_collision:    # the robot's geoms still touch the floor, not each other
            for geom in spec.geoms:
                if geom.parent.name != 'world':
                    geom.conaffinity = 0
        self.fixed_base = bool(fixed_base)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.joint_names = tuple(joint_names)
        m = self.model
        try:
            joints = [m.joint(n) for n in self.joint_names]
            actuators = [m.actuator(f'{n}_act') for n in self.joint_names]
        except KeyError as exc:
            raise ValueError(f'model {model_xml}: {exc}') from None
        self.qpos_index = np.array([int(j.qposadr[0]) for j in joints])
        self.dof_index = np.array([int(j.dofadr[0]) for j in joints])
        self.actuator_index = np.array([a.id for a in actuators])
        self.base_id = m.body(base_body).id
        if kp_scale != 1.0:      # a position actuator: gain kp, bias -kp q (and -kv qdot)
            m.actuator_gainprm[self.actuator_index, 0] *= kp_scale
            m.actuator_biasprm[self.actuator_index, 1] *= kp_scale
        self.kp = m.actuator_gainprm[self.actuator_index, 0].copy()
        self.lead = m.dof_damping[self.dof_index] / self.kp if velocity_feedforward else None
        self.ctrl_low = m.actuator_ctrlrange[self.actuator_index, 0].copy()
        self.ctrl_high = m.actuator_ctrlrange[self.actuator_index, 1].copy()
        mujoco.mj_forward(m, self.data)

    @property
    def timestep(self):
        """Return the physics step in seconds."""
        return float(self.model.opt.timestep)

    @property
    def time(self):
        """Return the simulated time in seconds."""
        return float(self.data.time)

    def command(self, positions, velocities=None):
        """Set the servos' targets (in joint_names order)."""
        ctrl = np.asarray(positions, dtype=float)
        if self.lead is not None and velocities is not None:
            ctrl = ctrl + self.lead * np.asarray(velocities, dtype=float)
        self.data.ctrl[self.actuator_index] = np.clip(ctrl, self.ctrl_low, self.ctrl_high)

    def step(self, n=1):
        """Advance the physics by n steps."""
        _mujoco().mj_step(self.model, self.data, nstep=int(n))

    def reset(self):
        """Put the robot back in the model's initial state at rest; the clock goes on."""
        mujoco, now = _mujoco(), self.data.time
        mujoco.mj_resetData(self.model, self.data)
        self.data.time = now
        mujoco.mj_forward(self.model, self.data)

    def set_positions(self, positions):
        """Put the joints at positions at rest (and the servos' targets there)."""
        self.data.qpos[self.qpos_index] = positions
        self.data.qvel[self.dof_index] = 0.0
        self.command(positions)
        _mujoco().mj_forward(self.model, self.data)

    def positions(self):
        """Return the joint angles in rad."""
        return self.data.qpos[self.qpos_index].copy()

    def velocities(self):
        """Return the joint speeds in rad/s."""
        return self.data.qvel[self.dof_index].copy()

    def efforts(self):
        """Return the servo torques in N m."""
        return self.data.actuator_force[self.actuator_index].copy()

    def base_pose(self):
        """Return the torso's world position (3,) and orientation quaternion (w, x, y, z)."""
        return (self.data.xpos[self.base_id].copy(), self.data.xquat[self.base_id].copy())

    def base_angular_velocity(self):
        """Return the torso's angular velocity (3,) in rad/s, in its own frame (a gyro's)."""
        mujoco, out = _mujoco(), np.zeros(6)     # [angular, linear], local frame (flag 1)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self.base_id,
                                 out, 1)
        return out[:3]

    def tilt_deg(self):
        """Return the angle between the torso's z axis and the vertical, degrees."""
        z = self.data.xmat[self.base_id].reshape(3, 3)[:, 2]
        return float(np.degrees(np.arccos(np.clip(z[2], -1.0, 1.0))))

    def fallen(self):
        """Return whether a free-standing robot is down (torso low or tilted)."""
        if self.fixed_base:
            return False
        return bool(self.data.xpos[self.base_id][2] < FALL_HEIGHT_M
                    or self.tilt_deg() > FALL_TILT_DEG)
