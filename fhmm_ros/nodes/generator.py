"""
generator: perform a motion of the library on the robot.

Subscribes ~/command (std_msgs/String: a motion label) and publishes joint_trajectory
(trajectory_msgs/JointTrajectory, remap it to /joint_trajectory_controller/joint_trajectory):
the library's joints, one point per model frame after a lead-in, positions from greedy
generation (paper Fig. 6) low-passed, clamped to the joint limits and speed-limited,
velocities by finite differences. Trajectories are computed once at start-up, so a command
is answered at once; a new command replaces the trajectory being executed (a controller
given a new trajectory abandons the old one). An unknown label is logged with the known ones
and nothing is published. With imitate:=true the node also listens to recognizer/label and
performs a newly recognised motion once (observe -> recognise -> perform).
"""
import time

from builtin_interfaces.msg import Duration
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes import common
from fhmm_ros.nodes.engine import UNKNOWN
from fhmm_ros.nodes.trajectory import generate, limits_for
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

REASONS = ('unknown_label', 'empty', 'too_long', 'internal_error')
MAX_LABEL_CHARS = 256


def to_message(trajectory, lead_in_s):
    """Return a JointTrajectory message (stamp zero: start on receipt) of a Trajectory."""
    msg = JointTrajectory()
    msg.joint_names = list(trajectory.joint_names)
    for t, q, v in zip(trajectory.times, trajectory.positions, trajectory.velocities):
        total = float(lead_in_s + t)
        sec = int(total)
        point = JointTrajectoryPoint(positions=[float(x) for x in q],
                                     velocities=[float(x) for x in v])
        point.time_from_start = Duration(sec=sec, nanosec=int(round((total - sec) * 1e9)))
        if point.time_from_start.nanosec >= 1_000_000_000:
            point.time_from_start = Duration(sec=sec + 1, nanosec=0)
        msg.points.append(point)
    return msg


class Generator(Node):
    """Answer motion commands with joint trajectories generated from the library's models."""

    def __init__(self, **kwargs):
        super().__init__('generator', **kwargs)
        p = common.Parameters(self)
        p.declare('models_dir', '', 'Model library folder; empty: the default library shipped '
                  'with fhmm_ros', read_only=True)
        p.declare('robot', '', 'Robot definition YAML with joint limits; empty: the OP3 file '
                  'shipped with fhmm_ros', read_only=True)
        p.declare('cutoff_hz', 2.0, 'Cut-off of the zero-phase Butterworth low-pass applied to '
                  'generated positions (0: none)', read_only=True, low=0.0, high=1000.0)
        p.declare('filter_order', 4, 'Order of the low-pass (doubled by the zero-phase pass)',
                  read_only=True, low=1, high=10)
        p.declare('max_velocity', 6.0, 'Joint speed limit in rad/s applied to the generated '
                  'positions (0: none)', read_only=True, low=0.0, high=1000.0)
        p.declare('lead_in_s', 1.0, 'time_from_start of the first point: the controller moves '
                  'from the current pose to it over this time', read_only=True, low=0.0,
                  high=60.0)
        p.declare('imitate', False, 'Perform a motion newly recognised on recognizer/label')
        p.declare('diagnostics_period_s', 1.0, 'Period of /diagnostics reports', read_only=True,
                  low=0.05, high=3600.0)
        self.params = p
        self.imitate = p.get('imitate')
        self.library = load_library(p.get('models_dir') or None)
        robot = load_robot(p.get('robot') or None)
        lower, upper = limits_for(robot, self.library.joint_names)
        self.trajectories = {}
        for m in self.library:
            trajectory = generate(m.model, self.library.rate_hz, self.library.joint_names,
                                  lower, upper, cutoff_hz=p.get('cutoff_hz'),
                                  order=p.get('filter_order'),
                                  max_velocity=p.get('max_velocity'))
            self.trajectories[m.label] = (trajectory, to_message(trajectory, p.get('lead_in_s')))
        self.lead_in_s = p.get('lead_in_s')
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
        self.create_timer(p.get('diagnostics_period_s'), self._publish_diagnostics)
        self.get_logger().info(f'{len(self.trajectories)} motions ready: '
                               f'{", ".join(self.library.labels)}')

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
        trajectory, msg = self.trajectories[label]
        self.pub.publish(msg)
        self.stats.published += 1
        self.get_logger().info(f'performing {label}: {len(msg.points)} points, '
                               f'{self.lead_in_s + trajectory.duration:.2f} s')
        return self.lead_in_s + trajectory.duration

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
                      'imitations': self.imitations,
                      'commands_rejected': self.stats.rejected}
            values.update({f'rejected.{r}': n for r, n in self.stats.reasons.items()})
            status.values = [KeyValue(key=k, value=common.text(v)) for k, v in values.items()]
            array = DiagnosticArray(status=[status])
            array.header.stamp = self.get_clock().now().to_msg()
            self.pub_diag.publish(array)
        except Exception as exc:
            self.get_logger().error(f'diagnostics failed: {exc}', throttle_duration_sec=5.0)


def main(args=None):
    """Run the generator until Ctrl-C or SIGTERM."""
    common.run(Generator, args)


if __name__ == '__main__':
    main()
