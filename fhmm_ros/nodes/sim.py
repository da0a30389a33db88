"""
sim: a simulated ROBOTIS OP3 (MuJoCo, headless) that executes joint trajectories.

Subscribes joint_trajectory (trajectory_msgs/JointTrajectory) with the contract of
ros2_control's joint_trajectory_controller (see fhmm_ros.sim.trajectory) and drives the
model's position servos with the sampled setpoint. Publishes joint_states
(sensor_msgs/JointState: the 20 joints' position, velocity, effort), ~/base_pose
(geometry_msgs/PoseStamped, frame "world") and ~/imu (sensor_msgs/Imu of the torso, frame
"body_link": orientation and angular velocity, an ideal IMU without acceleration; the
recognizer's body_tilt:=imu reads it) at rate_hz of simulated time, and /diagnostics
(tracking error, fallen, trajectories refused by reason). Service ~/reset (std_srvs/Trigger)
puts the robot back in its start pose. Stamps are the node's start time plus simulated time,
so with real_time_factor 1 they follow the ROS clock; a trajectory's non-zero header.stamp
is read on that same time line.
"""
import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes import common
from fhmm_ros.sim.robot_sim import RobotSim
from fhmm_ros.sim.trajectory import REASONS, Refused, TrajectorySampler, validate
from geometry_msgs.msg import PoseStamped
import numpy as np
from rclpy.node import Node
from rclpy.time import Time
from sensor_msgs.msg import Imu, JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

MAX_SIM_PER_TICK_S = 0.1     # a late tick catches up at most this much (the sim then lags)


def seconds(duration):
    """Return a builtin_interfaces Duration or Time in seconds."""
    return duration.sec + duration.nanosec * 1e-9


class Sim(Node):
    """Step the OP3 model in real time (scaled) and serve it as a trajectory controller."""

    def __init__(self, **kwargs):
        super().__init__('sim', **kwargs)
        p = common.Parameters(self)
        p.declare('model_xml', '', 'MuJoCo model file; empty: the OP3 shipped with fhmm_ros',
                  read_only=True)
        p.declare('robot', '', 'Robot definition YAML (joint names and limits); empty: the '
                  'OP3 file shipped with fhmm_ros', read_only=True)
        p.declare('fixed_base', False, 'Hang the robot on a fixed torso (no free joint, feet '
                  'off the floor) instead of standing on the floor', read_only=True)
        p.declare('real_time_factor', 1.0, 'Simulated seconds per wall-clock second',
                  read_only=True, low=0.01, high=1000.0)
        p.declare('rate_hz', 100.0, 'joint_states and ~/base_pose per second of simulated '
                  'time', read_only=True, low=1.0, high=1000.0)
        p.declare('kp_scale', 1.0, "Multiplier of the model servos' stiffness (stock kp "
                  '21.1 N m/rad)', read_only=True, low=0.01, high=100.0)
        p.declare('velocity_feedforward', True, 'Add the commanded velocity to the servo '
                  'setpoint (ctrl = q + damping/kp * qdot) so damping does not make it lag',
                  read_only=True)
        p.declare('self_collision', False, "Let the robot's links collide with each other "
                  '(their collision meshes are convex hulls, bulkier than the links)',
                  read_only=True)
        p.declare('max_points', 100_000, 'Trajectories with more points are refused',
                  read_only=True, low=1, high=10_000_000)
        p.declare('diagnostics_period_s', 1.0, 'Period of /diagnostics reports', read_only=True,
                  low=0.05, high=3600.0)
        self.params = p
        self.robot = load_robot(p.get('robot') or None)
        self.sim = RobotSim(self.robot.joint_names, model_xml=p.get('model_xml') or None,
                            fixed_base=p.get('fixed_base'), kp_scale=p.get('kp_scale'),
                            velocity_feedforward=p.get('velocity_feedforward'),
                            self_collision=p.get('self_collision'))
        self.start_pose = self.sim.positions()
        self.sampler = TrajectorySampler(self.start_pose)
        self.rtf = p.get('real_time_factor')
        self.publish_period = 1.0 / p.get('rate_hz')
        self.stats = common.Counters(REASONS + ('internal_error',))
        self.falls = 0
        self.resets = 0
        self.lag_s = 0.0
        self._fallen = False
        self._errors = []                 # mean squared tracking error at each publication
        self._setpoint = self.start_pose.copy()
        self._next_publish = 0.0
        self.epoch_ns = self.get_clock().now().nanoseconds
        self._wall0 = time.monotonic()
        self._sim0 = 0.0
        self.pub_states = self.create_publisher(JointState, 'joint_states', common.RELIABLE_10,
                                                **common.OVERRIDABLE)
        self.pub_pose = self.create_publisher(PoseStamped, '~/base_pose', common.RELIABLE_10,
                                              **common.OVERRIDABLE)
        self.pub_imu = self.create_publisher(Imu, '~/imu', common.RELIABLE_10,
                                             **common.OVERRIDABLE)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              common.RELIABLE_10, **common.OVERRIDABLE)
        self.create_subscription(JointTrajectory, 'joint_trajectory', self._on_trajectory,
                                 common.RELIABLE_10, **common.OVERRIDABLE)
        self.create_service(Trigger, '~/reset', self._on_reset)
        tick = max(0.001, min(0.02, self.publish_period / self.rtf))
        self.create_timer(tick, self._tick)
        self.create_timer(p.get('diagnostics_period_s'), self._publish_diagnostics)
        self.get_logger().info(
            f'{self.robot.name}: {len(self.robot.joint_names)} joints, '
            f'{"fixed base" if self.sim.fixed_base else "free-standing"}, '
            f'real_time_factor {self.rtf:g}, timestep {self.sim.timestep * 1e3:g} ms')

    # -- time line ------------------------------------------------------------------------
    def stamp(self, sim_time):
        """Return the ROS Time message of a simulated time."""
        return Time(nanoseconds=self.epoch_ns + int(round(sim_time * 1e9))).to_msg()

    def sim_time_of(self, stamp):
        """Return the simulated time of a ROS time stamp (message)."""
        return (stamp.sec * 1_000_000_000 + stamp.nanosec - self.epoch_ns) * 1e-9

    # -- input ----------------------------------------------------------------------------
    def _on_trajectory(self, msg):
        self.stats.received += 1
        try:
            now = self.sim.time
            stamp = msg.header.stamp
            start = now if stamp.sec == 0 and stamp.nanosec == 0 else self.sim_time_of(stamp)
            points = msg.points
            if len(points) > self.params.get('max_points'):
                raise Refused('too_large', f'{len(points)} points')
            plan = validate(msg.joint_names, [seconds(pt.time_from_start) for pt in points],
                            [pt.positions for pt in points], self.robot.joint_names,
                            self.robot.lower, self.robot.upper,
                            velocities=[pt.velocities for pt in points],
                            accelerations=[pt.accelerations for pt in points], start=start,
                            max_points=self.params.get('max_points'))
            self.sampler.submit(plan, now)
            self.stats.accepted += 1
            self.get_logger().info(f'executing {len(points)} points over '
                                   f'{plan.times[-1]:.2f} s from t={plan.start:.2f} s')
        except Refused as exc:
            self.stats.reject(exc.reason)
            self.get_logger().warning(f'trajectory refused ({exc}); holding',
                                      throttle_duration_sec=1.0)
        except Exception as exc:      # never let a callback raise
            self.stats.reject('internal_error')
            self.get_logger().error(f'trajectory failed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=5.0)

    def _on_reset(self, request, response):
        try:
            self.sim.reset()
            self.sampler.hold_here(self.start_pose)
            self._fallen = False
            self.resets += 1
            response.success, response.message = True, 'robot back in its start pose'
        except Exception as exc:
            response.success, response.message = False, f'{type(exc).__name__}: {exc}'
        return response

    # -- stepping -------------------------------------------------------------------------
    def _tick(self):
        try:
            target = self._sim0 + (time.monotonic() - self._wall0) * self.rtf
            if target - self.sim.time > MAX_SIM_PER_TICK_S:    # late: slow down, count it
                self.lag_s += target - self.sim.time - MAX_SIM_PER_TICK_S
                self._sim0 -= target - self.sim.time - MAX_SIM_PER_TICK_S
                target = self.sim.time + MAX_SIM_PER_TICK_S
            dt = self.sim.timestep
            while self.sim.time + 0.5 * dt <= target:
                q, v = self.sampler.sample(self.sim.time)
                self._setpoint = q
                self.sim.command(q, v)
                self.sim.step()
                if self.sim.time + 1e-9 >= self._next_publish:
                    self._publish_state()
                    self._next_publish += self.publish_period
        except Exception as exc:
            self.stats.reject('internal_error')
            self.get_logger().error(f'step failed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=5.0)

    def _publish_state(self):
        sim = self.sim
        stamp = self.stamp(sim.time)
        position, quat = sim.base_pose()
        pose = PoseStamped()
        pose.header.stamp, pose.header.frame_id = stamp, 'world'
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = position.tolist()
        (pose.pose.orientation.w, pose.pose.orientation.x, pose.pose.orientation.y,
         pose.pose.orientation.z) = quat.tolist()
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp, 'body_link'
        imu.orientation = pose.pose.orientation
        (imu.angular_velocity.x, imu.angular_velocity.y,
         imu.angular_velocity.z) = sim.base_angular_velocity().tolist()
        imu.linear_acceleration_covariance[0] = -1.0      # not simulated
        self.pub_imu.publish(imu)          # before the joints: a consumer pairing them by
        q = sim.positions()                # stamp usually has the Imu first
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = list(self.robot.joint_names)
        msg.position = q.tolist()
        msg.velocity = sim.velocities().tolist()
        msg.effort = sim.efforts().tolist()
        self.pub_states.publish(msg)
        self.pub_pose.publish(pose)
        self.stats.published += 1
        self._errors.append(float(np.mean((q - self._setpoint) ** 2)))
        fallen = sim.fallen()
        if fallen and not self._fallen:
            self.falls += 1
            self.get_logger().warning(f'the robot fell at t={sim.time:.2f} s (call ~/reset)')
        self._fallen = fallen

    def _publish_diagnostics(self):
        try:
            errors, self._errors = self._errors, []
            status = DiagnosticStatus(name=f'{self.get_fully_qualified_name()}: simulation',
                                      hardware_id='fhmm_ros', level=DiagnosticStatus.OK,
                                      message='ok')
            if self._fallen:
                status.level, status.message = DiagnosticStatus.WARN, 'the robot has fallen'
            elif self.stats.period_rejects():
                status.level = DiagnosticStatus.WARN
                status.message = 'trajectories refused in the last period'
            values = {'sim_time_s': self.sim.time, 'fixed_base': self.sim.fixed_base,
                      'executing': self.sampler.active, 'fallen': self._fallen,
                      'falls': self.falls, 'resets': self.resets, 'lag_s': self.lag_s,
                      'tracking_rms_rad': math.sqrt(np.mean(errors)) if errors else math.nan,
                      'tracking_worst_rms_rad': math.sqrt(max(errors)) if errors else math.nan,
                      'joint_states_published': self.stats.published,
                      'trajectories_received': self.stats.received,
                      'trajectories_accepted': self.stats.accepted,
                      'trajectories_refused': self.stats.rejected}
            values.update({f'refused.{r}': n for r, n in self.stats.reasons.items()})
            common.publish_status(self, self.pub_diag, status, values)
        except Exception as exc:
            self.get_logger().error(f'diagnostics failed: {exc}', throttle_duration_sec=5.0)


def main(args=None):
    """Run the simulated robot until Ctrl-C or SIGTERM."""
    common.run(Sim, args)


if __name__ == '__main__':
    main()
