"""The sim node in-process: joint_states follow a trajectory, bad ones are refused and held."""
from builtin_interfaces.msg import Duration
from diagnostic_msgs.msg import DiagnosticArray
from fhmm_ros.mocap import load_robot
from geometry_msgs.msg import PoseStamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Imu, JointState
from test_nodes_support import spin_until
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

pytestmark = pytest.mark.ros

ROBOT = load_robot()
NAMES = list(ROBOT.joint_names)


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    yield
    rclpy.shutdown()


class Probe:
    """Publish trajectories to the sim and record what it publishes."""

    def __init__(self, sim):
        self.node = rclpy.create_node('sim_probe')
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(sim)
        self.executor.add_node(self.node)
        self.pub = self.node.create_publisher(JointTrajectory, 'joint_trajectory', 10)
        self.states, self.poses, self.diagnostics = [], [], []
        self.node.create_subscription(JointState, 'joint_states', self.states.append, 1000)
        self.node.create_subscription(PoseStamped, 'sim/base_pose', self.poses.append, 1000)
        self.imus = []
        self.node.create_subscription(Imu, 'sim/imu', self.imus.append, 1000)
        self.node.create_subscription(DiagnosticArray, '/diagnostics',
                                      self.diagnostics.append, 100)

    def wait_for(self, condition, timeout=30.0):
        return spin_until(self.executor, condition, timeout)

    def send(self, msg):
        assert self.wait_for(lambda: self.pub.get_subscription_count() > 0)
        self.pub.publish(msg)

    def diagnostic(self, key):
        if not self.diagnostics:
            return None
        values = {kv.key: kv.value for kv in self.diagnostics[-1].status[0].values}
        return values.get(key)

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture
def sim(ros, request):
    from fhmm_ros.nodes.sim import Sim
    overrides = {'fixed_base': True, 'diagnostics_period_s': 0.2}
    overrides.update(getattr(request, 'param', {}))
    node = Sim(parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])
    probe = Probe(node)
    yield node, probe
    probe.close()
    node.destroy_node()


def trajectory(names, rows, times, velocities=None):
    msg = JointTrajectory()
    msg.joint_names = list(names)
    for k, (row, t) in enumerate(zip(rows, times)):
        point = JointTrajectoryPoint(positions=[float(x) for x in row])
        if velocities is not None:
            point.velocities = [float(x) for x in velocities[k]]
        point.time_from_start = Duration(sec=int(t), nanosec=int(round((t % 1) * 1e9)))
        msg.points.append(point)
    return msg


def target_pose():
    """Return a pose inside the limits that moves every joint (in robot order)."""
    return np.clip(0.3 * np.sin(np.arange(len(NAMES)) + 1.0), ROBOT.lower, ROBOT.upper)


def positions(state):
    return np.array([state.position[state.name.index(n)] for n in NAMES])


def test_joint_states_follow_a_trajectory_and_hold_its_last_point(sim):
    node, probe = sim
    goal = target_pose()
    order = NAMES[::-1]                 # the message's joint order is not the robot's
    msg = trajectory(order, [goal[::-1] * 0.5, goal[::-1]], [0.5, 1.0])
    assert probe.wait_for(lambda: probe.states)
    probe.send(msg)
    assert probe.wait_for(lambda: probe.diagnostic('trajectories_accepted') == '1')
    start = node.sim.time
    assert probe.wait_for(lambda: node.sim.time > start + 2.0)
    last = probe.states[-1]
    assert list(last.name) == NAMES
    assert len(last.velocity) == len(last.effort) == len(NAMES)
    np.testing.assert_allclose(positions(last), goal, atol=0.03)
    assert np.abs(last.velocity).max() < 0.05
    stamps = [s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec for s in probe.states]
    assert np.all(np.diff(stamps) > 0)
    # joint_states at rate_hz of simulated time: 100 Hz -> 10 ms steps between stamps
    np.testing.assert_allclose(np.median(np.diff(stamps)), 0.01, atol=1e-6)


def test_the_middle_of_a_motion_is_tracked(sim):
    node, probe = sim
    goal = target_pose()
    times = np.linspace(0.5, 2.5, 21)
    rows = [goal * np.sin(np.pi * (t - 0.5) / 2.0) for t in times]
    assert probe.wait_for(lambda: probe.states)
    probe.send(trajectory(NAMES, rows, times))
    assert probe.wait_for(lambda: probe.diagnostic('trajectories_accepted') == '1')
    start = node.sim.time
    # Sample the robot halfway through (t = 1.5 s: sin(pi/2) = 1, the goal).
    assert probe.wait_for(lambda: node.sim.time >= start + 1.5)
    seen = positions(probe.states[-1])
    np.testing.assert_allclose(seen, goal, atol=0.08)


@pytest.mark.parametrize('sim', [{'max_points': 50}], indirect=True)
def test_bad_trajectories_are_refused_by_reason_and_the_robot_holds(sim):
    node, probe = sim
    goal = target_pose()
    ok = [goal]
    bad = {
        'unknown_joints': trajectory(NAMES + ['tail'], [list(goal) + [0.0]], [1.0]),
        'missing_joints': trajectory(NAMES[1:], [goal[1:]], [1.0]),
        'bad_times': trajectory(NAMES, [goal, goal], [1.0, 1.0]),
        'non_finite': trajectory(NAMES, [np.where(np.arange(20) == 3, np.nan, goal)], [1.0]),
        'beyond_limits': trajectory(NAMES, [ROBOT.upper + 0.5], [1.0]),
        'too_large': trajectory(NAMES, ok * 51, np.arange(1, 52) * 0.01),
        'size_mismatch': trajectory(NAMES, [goal[:5]], [1.0]),
        'duplicate_joints': trajectory(NAMES + [NAMES[0]], [list(goal) + [0.0]], [1.0]),
        'empty': JointTrajectory(joint_names=NAMES),
    }
    assert probe.wait_for(lambda: probe.states)
    for msg in bad.values():
        probe.send(msg)
    assert probe.wait_for(lambda: probe.diagnostic('trajectories_received') == str(len(bad)))
    assert probe.wait_for(lambda: probe.diagnostic('trajectories_refused') == str(len(bad)))
    for reason in bad:
        assert probe.diagnostic(f'refused.{reason}') == '1', reason
    assert probe.diagnostic('trajectories_accepted') == '0'
    start = node.sim.time
    assert probe.wait_for(lambda: node.sim.time > start + 1.0)
    np.testing.assert_allclose(positions(probe.states[-1]), 0.0, atol=0.03)


def test_base_pose_of_a_hung_robot_stays_put(sim):
    node, probe = sim
    assert probe.wait_for(lambda: len(probe.poses) >= 50)
    first, last = probe.poses[0].pose.position, probe.poses[-1].pose.position
    assert probe.poses[-1].header.frame_id == 'world'
    assert last.z > 0.5 and abs(last.z - first.z) < 1e-9
    assert probe.diagnostic('fallen') in (None, 'False')


def test_imu_is_the_torso_orientation_at_the_joint_states_stamps(sim):
    from fhmm_ros.core.tilt import tilt_of_quaternion
    node, probe = sim
    assert probe.wait_for(lambda: len(probe.imus) >= 20 and len(probe.poses) >= 20)
    stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in probe.poses}
    for imu in probe.imus[:20]:
        assert (imu.header.stamp.sec, imu.header.stamp.nanosec) in stamps
        assert imu.header.frame_id == 'body_link'
        assert imu.linear_acceleration_covariance[0] == -1.0
        q = imu.orientation
        np.testing.assert_allclose(tilt_of_quaternion(q.x, q.y, q.z, q.w), 0.0, atol=1e-9)
        w = imu.angular_velocity
        assert abs(w.x) + abs(w.y) + abs(w.z) < 1e-9      # hung: it does not turn


def test_a_recognizer_takes_the_body_tilt_from_the_sims_imu(sim):
    from fhmm_ros.nodes.recognizer import Recognizer
    node, probe = sim
    recognizer = Recognizer(cli_args=['--ros-args', '-r', 'imu:=sim/imu'],
                            parameter_overrides=[Parameter('body_tilt', value='imu')])
    probe.executor.add_node(recognizer)
    try:
        assert recognizer.library.observes_tilt
        assert probe.wait_for(lambda: recognizer.stats.accepted >= 50)
        assert recognizer.imu_stats.rejected == 0
        # only joint_states that came before the first Imu may be refused (topics are not
        # ordered with each other); after it every one has an Imu sample at its stamp
        assert recognizer.stats.rejected == recognizer.stats.reasons['no_imu'] <= 2
        np.testing.assert_allclose(recognizer.imu.samples[-1][1], 0.0, atol=1e-9)  # hung
    finally:
        probe.executor.remove_node(recognizer)
        recognizer.destroy_node()


@pytest.mark.parametrize('sim', [{'fixed_base': False}], indirect=True)
def test_free_standing_robot_stands_at_rest(sim):
    node, probe = sim
    assert probe.wait_for(lambda: node.sim.time > 1.0)
    z = probe.poses[-1].pose.position.z
    assert 0.25 < z < 0.3, z
    from fhmm_ros.core.tilt import tilt_of_quaternion
    q = probe.imus[-1].orientation
    assert np.linalg.norm(tilt_of_quaternion(q.x, q.y, q.z, q.w)) < 0.1    # upright
    assert probe.wait_for(lambda: probe.diagnostic('fallen') is not None)
    assert probe.diagnostic('fallen') == 'False'


def test_parameters_are_declared_with_descriptions(sim):
    node, _ = sim
    for name in ('fixed_base', 'real_time_factor', 'model_xml', 'rate_hz', 'kp_scale'):
        assert node.describe_parameter(name).description, name
    assert node.has_parameter('qos_overrides./joint_states.publisher.reliability')
    assert node.has_parameter('qos_overrides./joint_trajectory.subscription.depth')


@pytest.mark.parametrize('sim', [{'real_time_factor': 4.0}], indirect=True)
def test_real_time_factor_scales_simulated_time(sim):
    import time
    node, probe = sim
    assert probe.wait_for(lambda: node.sim.time > 0.1)
    wall0, sim0 = time.monotonic(), node.sim.time
    assert probe.wait_for(lambda: node.sim.time >= sim0 + 4.0)
    wall = time.monotonic() - wall0
    assert 0.9 < wall < 3.0, wall      # 4 simulated seconds in about 1 s, not free-running


def test_reset_puts_the_robot_back_at_rest(sim):
    from std_srvs.srv import Trigger
    node, probe = sim
    goal = target_pose()
    assert probe.wait_for(lambda: probe.states)
    probe.send(trajectory(NAMES, [goal], [0.5]))
    assert probe.wait_for(lambda: np.abs(positions(probe.states[-1]) - goal).max() < 0.05)
    client = probe.node.create_client(Trigger, 'sim/reset')
    assert probe.wait_for(client.service_is_ready)
    future = client.call_async(Trigger.Request())
    assert probe.wait_for(future.done)
    assert future.result().success
    count = len(probe.states)
    assert probe.wait_for(lambda: len(probe.states) > count + 20)
    np.testing.assert_allclose(positions(probe.states[-1]), 0.0, atol=0.03)
    assert node.resets == 1
