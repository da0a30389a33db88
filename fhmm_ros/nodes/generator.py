"""
generator: perform a motion of the library on the robot.

Subscribes ~/command (std_msgs/String: a motion label) and publishes joint_trajectory
(trajectory_msgs/JointTrajectory, remap it to /joint_trajectory_controller/joint_trajectory):
the library's joints, one point per model frame after a lead-in. Positions come from the
generation `method` (default 'barycenter': the class's typical duration, chains in step; or
'median', 'polyline', 'expected', 'viterbi', or the paper's 'greedy'), shaped within the joint
limits with bounded velocity, acceleration and jerk, at rest over the first and last step;
velocities and accelerations are filled. Trajectories are computed once at start-up and kept
on disk (fhmm_ros.library.cache: reused only for the same models, parameters and code), so a
restart is ready at once, and a command is answered at once. When the node has a recent
joint_states message with every joint, the trajectory starts with a minimum-jerk move planned
from that pose (at least lead_in_s long); otherwise the first point is the motion's first pose
at lead_in_s. A new command replaces the trajectory being executed (a controller given a new
trajectory abandons the old one). An unknown label is logged with the known ones and nothing is
published. With imitate:=true the node also listens to recognizer/label and performs a newly
recognised motion once (observe -> recognise -> perform).
"""
import time

from builtin_interfaces.msg import Duration
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from fhmm_ros.core.engine import UNKNOWN
from fhmm_ros.core.trajectory import DEFAULT_METHOD, lead_in_from, LIMITS, limits_for, METHODS
from fhmm_ros.library import load_library
from fhmm_ros.library.cache import library_trajectories, TrajectoryCache
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes import common
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

REASONS = ('unknown_label', 'empty', 'too_long', 'internal_error')
# the robot's pose for lead-ins: only the newest message matters, from any publisher
MAX_LABEL_CHARS = 256


def to_message(trajectory, lead_in_s):
    """Return a JointTrajectory message (stamp zero: start on receipt) of a Trajectory."""
    msg = JointTrajectory()
    msg.joint_names = list(trajectory.joint_names)
    accelerations = trajectory.accelerations
    if accelerations is None:
        accelerations = np.zeros_like(trajectory.positions)
    for t, q, v, a in zip(trajectory.times, trajectory.positions, trajectory.velocities,
                          accelerations):
        total = float(lead_in_s + t)
        sec = int(total)
        point = JointTrajectoryPoint(positions=[float(x) for x in q],
                                     velocities=[float(x) for x in v],
                                     accelerations=[float(x) for x in a])
        point.time_from_start = Duration(sec=sec, nanosec=int(round((total - sec) * 1e9)))
        if point.time_from_start.nanosec >= 1_000_000_000:
            point.time_from_start = Duration(sec=sec + 1, nanosec=0)
        msg.points.append(point)
    return msg


class Generator(Node):
    """Answer motion commands with joint trajectories generated from the library's models."""

    def __init__(self, **kwargs):
        started = time.monotonic()
        super().__init__('generator', **kwargs)
        p = common.Parameters(self)
        p.declare('models_dir', '', 'Model library folder; empty: the default library shipped '
                  'with fhmm_ros', read_only=True)
        p.declare('robot', '', 'Robot definition YAML with joint limits; empty: the OP3 file '
                  'shipped with fhmm_ros', read_only=True)
        p.declare('method', DEFAULT_METHOD, f'Generation method: {" | ".join(METHODS)} '
                  '(barycenter: typical duration, chains in step; greedy: paper Fig. 6)',
                  read_only=True, choices=METHODS)
        p.declare('cutoff_hz', 0.0, 'Cut-off of a zero-phase Butterworth low-pass applied to '
                  'the generated path before shaping (0: none)', read_only=True, low=0.0,
                  high=1000.0)
        p.declare('filter_order', 4, 'Order of the low-pass (doubled by the zero-phase pass)',
                  read_only=True, low=1, high=10)
        p.declare('max_velocity', LIMITS['max_velocity'], 'Joint speed limit in rad/s; points '
                  'stay below 90 % of it', read_only=True, low=0.01, high=1000.0)
        p.declare('max_acceleration', LIMITS['max_acceleration'], 'Joint acceleration limit '
                  'in rad/s^2 (finite differences of the points)', read_only=True, low=0.01,
                  high=1e5)
        p.declare('max_jerk', LIMITS['max_jerk'], 'Joint jerk limit in rad/s^3 (finite '
                  'differences of the points)', read_only=True, low=0.01, high=1e7)
        p.declare('lead_in_s', 1.0, "Shortest lead-in: the time of the motion's first point "
                  'without joint_states, the least duration of the move planned from them',
                  read_only=True, low=0.0, high=60.0)
        p.declare('joint_states_timeout_s', 0.5, 'A lead-in is planned from joint_states '
                  'received at most this long ago (0: never plan from joint_states)',
                  read_only=True, low=0.0, high=3600.0)
        p.declare('imitate', False, 'Perform a motion newly recognised on recognizer/label')
        p.declare('diagnostics_period_s', 1.0, 'Period of /diagnostics reports', read_only=True,
                  low=0.05, high=3600.0)
        p.declare('cache', True, 'Reuse the trajectories generated by an earlier start with the '
                  'same models, parameters and code (kept in cache_dir)', read_only=True)
        p.declare('cache_dir', '', 'Trajectory cache folder; empty: $FHMM_ROS_CACHE_DIR, else '
                  '$ROS_HOME/fhmm_ros/cache, else ~/.ros/fhmm_ros/cache', read_only=True)
        self.params = p
        self.imitate = p.get('imitate')
        self.library = load_library(p.get('models_dir') or None)
        self.library = self.library.without_tilt()   # joints, not body tilt
        robot = load_robot(p.get('robot') or None)
        lower, upper = limits_for(robot, self.library.joint_names)
        method = self.method = p.get('method')
        self.limits = {k: p.get(k) for k in LIMITS}
        cache = TrajectoryCache(p.get('cache_dir') or None) if p.get('cache') else None
        generated, self.cache_report = library_trajectories(
            self.library, lower, upper, method, cutoff_hz=p.get('cutoff_hz'),
            order=p.get('filter_order'), limits=self.limits, cache=cache)
        self.trajectories = {label: (t, to_message(t, p.get('lead_in_s')))
                             for label, t in generated.items()}
        if self.cache_report.unwritable:
            self.get_logger().warning(f'trajectory cache: {len(self.cache_report.unwritable)} '
                                      f'entries not written ({self.cache_report.unwritable[0]})')
        self.lead_in_s = p.get('lead_in_s')
        self.joint_states_timeout_s = p.get('joint_states_timeout_s')
        self.bad_joint_states = 0  # joint_states without every joint or with non-finite values
        self._current = None     # (monotonic receipt time, (J,) pose in library joint order)
        self.stats = common.Counters(REASONS)
        self.imitations = 0
        self._busy_until = 0.0
        self._previous_label = None
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.pub = self.create_publisher(JointTrajectory, 'joint_trajectory', common.RELIABLE_10,
                                         **common.OVERRIDABLE)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              common.RELIABLE_10, **common.OVERRIDABLE)
        self.create_subscription(String, '~/command', self._on_command, common.RELIABLE_10,
                                 **common.OVERRIDABLE)
        self.create_subscription(String, 'recognizer/label', self._on_recognized,
                                 common.RELIABLE_10, **common.OVERRIDABLE)
        self._subscribe_joint_states()
        self.create_timer(p.get('diagnostics_period_s'), self._publish_diagnostics)
        self.startup_s = time.monotonic() - started
        where = f'cache {cache.folder}' if cache else 'cache disabled'
        self.get_logger().info(f'{len(self.trajectories)} motions ready in {self.startup_s:.2f} s '
                               f'({self.cache_report.reused} reused, '
                               f'{self.cache_report.generated} generated; {where}): '
                               f'{", ".join(self.library.labels)}')

    def _subscribe_joint_states(self):
        """Listen to joint_states (best effort, latest only) to plan lead-ins from them."""
        if self.joint_states_timeout_s > 0:
            latest = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
            self.create_subscription(JointState, 'joint_states', self._on_joint_states, latest,
                                     **common.OVERRIDABLE)

    def _on_joint_states(self, msg):
        """Keep the latest complete, finite pose of the library's joints."""
        try:
            index = {n: i for i, n in enumerate(msg.name)}
            names = self.library.joint_names
            if len(msg.position) != len(msg.name) or any(n not in index for n in names):
                self.bad_joint_states += 1
                return
            q = np.array([msg.position[index[n]] for n in names], dtype=float)
            if not np.all(np.isfinite(q)):
                self.bad_joint_states += 1
                return
            self._current = (time.monotonic(), q)
        except Exception as exc:
            self.bad_joint_states += 1
            self.get_logger().error(f'joint_states failed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=5.0)

    def current_pose(self):
        """Return the robot's pose from a recent joint_states message, or None."""
        if self._current is None:
            return None
        received, q = self._current
        if time.monotonic() - received > self.joint_states_timeout_s:
            return None
        return q

    def message_for(self, label):
        """Return (JointTrajectory, duration s) of a known label, lead-in included."""
        trajectory, msg = self.trajectories[label]
        q = self.current_pose()
        if q is None:
            return msg, self.lead_in_s + trajectory.duration
        planned = lead_in_from(q, trajectory, self.library.rate_hz, self.lead_in_s,
                               **self.limits)
        return to_message(planned, 0.0), planned.duration

    def _on_set_parameters(self, params):
        for param in params:
            if param.name == 'imitate':
                self.imitate = bool(param.value)
        return SetParametersResult(successful=True)

    def perform(self, label):
        """Publish the trajectory of a label; return its duration, or None if refused."""
        if not label:
            self.stats.reject('empty')
            self.get_logger().error(f'empty command; known motions: '
                                    f'{", ".join(self.library.labels)}')
            return None
        if len(label) > MAX_LABEL_CHARS:
            self.stats.reject('too_long')
            self.get_logger().error(f'command of {len(label)} characters refused (a label has '
                                    f'at most {MAX_LABEL_CHARS})', throttle_duration_sec=1.0)
            return None
        if label not in self.trajectories:
            self.stats.reject('unknown_label')
            self.get_logger().error(f'unknown motion {label!r}; known motions: '
                                    f'{", ".join(self.library.labels)}')
            return None
        msg, duration = self.message_for(label)
        self.pub.publish(msg)
        self.stats.published += 1
        self.get_logger().info(f'performing {label}: {len(msg.points)} points, '
                               f'{duration:.2f} s')
        return duration

    def _on_command(self, msg):
        self.stats.received += 1
        try:
            self.perform(msg.data.strip())
        except Exception as exc:   # never let a callback raise
            self.stats.reject('internal_error')
            self.get_logger().error(f'command failed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=5.0)

    def _on_recognized(self, msg):
        """Imitate: perform a label when it changes to a known motion and nothing is running."""
        try:
            label, previous = msg.data, self._previous_label
            self._previous_label = label
            if not self.imitate or label == previous or label == UNKNOWN:
                return
            if label not in self.trajectories or time.monotonic() < self._busy_until:
                return
            duration = self.perform(label)
            if duration is not None:
                self.imitations += 1
                self._busy_until = time.monotonic() + duration
        except Exception as exc:
            self.stats.reject('internal_error')
            self.get_logger().error(f'imitation failed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=5.0)

    def _publish_diagnostics(self):
        try:
            status = DiagnosticStatus(name=f'{self.get_fully_qualified_name()}: generation',
                                      hardware_id='fhmm_ros', level=DiagnosticStatus.OK,
                                      message='ok')
            if self.stats.period_rejects():
                status.level = DiagnosticStatus.WARN
                status.message = 'commands refused in the last period'
            values = {'motions': len(self.trajectories), 'imitate': self.imitate,
                      'commands_received': self.stats.received,
                      'trajectories_published': self.stats.published,
                      'imitations': self.imitations, 'method': self.method,
                      'joint_states_refused': self.bad_joint_states,
                      'commands_rejected': self.stats.rejected,
                      'startup_s': round(self.startup_s, 3),
                      'cache_reused': self.cache_report.reused,
                      'cache_generated': self.cache_report.generated}
            values.update({f'rejected.{r}': n for r, n in self.stats.reasons.items()})
            common.publish_status(self, self.pub_diag, status, values)
        except Exception as exc:
            self.get_logger().error(f'diagnostics failed: {exc}', throttle_duration_sec=5.0)


def main(args=None):
    """Run the generator until Ctrl-C or SIGTERM."""
    common.run(Generator, args)


if __name__ == '__main__':
    main()
