"""The generator node's trajectories: limits, rest, the lead-in from joint_states."""
from fhmm_ros.core.trajectory import LIMITS, limits_for
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from test_nodes_support import check_trajectory, joint_state, seconds, spin_until
from trajectory_msgs.msg import JointTrajectory

pytestmark = pytest.mark.ros

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
LOWER, UPPER = limits_for(load_robot(), LIB.joint_names)
RATE = LIB.rate_hz


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    yield
    rclpy.shutdown()


class Probe:
    """Publish commands and joint states to a generator; record its trajectories."""

    def __init__(self, node_under_test):
        self.node = rclpy.create_node('generation_probe')
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node_under_test)
        self.executor.add_node(self.node)
        self.command = self.node.create_publisher(String, 'generator/command', 10)
        self.states = self.node.create_publisher(JointState, 'joint_states', QoSProfile(depth=10))
        self.trajectories = []
        self.node.create_subscription(JointTrajectory, 'joint_trajectory',
                                      self.trajectories.append, 10)

    def wait_for(self, condition, timeout=30.0):
        return spin_until(self.executor, condition, timeout)

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()


@pytest.fixture
def generator(ros, request):
    from fhmm_ros.nodes.generator import Generator
    overrides = [Parameter(k, value=v) for k, v in getattr(request, 'param', {}).items()]
    node = Generator(parameter_overrides=overrides)
    probe = Probe(node)
    assert probe.wait_for(lambda: probe.command.get_subscription_count() > 0)
    yield node, probe
    probe.close()
    node.destroy_node()


def arrays(msg):
    """Return (times, positions, velocities, accelerations) of a message, library order."""
    order = [list(msg.joint_names).index(n) for n in LIB.joint_names]
    times = np.array([seconds(p.time_from_start) for p in msg.points])
    get = [np.array([list(getattr(p, k)) for p in msg.points])[:, order]
           for k in ('positions', 'velocities', 'accelerations')]
    return (times, *get)


def assert_limits(times, Q, rate=RATE):
    dt = np.diff(times)[:, None]
    V = np.diff(Q, axis=0) / dt
    A = np.diff(V, axis=0) / dt[1:]
    assert np.abs(V).max() < LIMITS['max_velocity']
    assert np.abs(A).max() <= LIMITS['max_acceleration'] * (1 + 1e-6)


def perform(probe, label):
    before = len(probe.trajectories)
    probe.command.publish(String(data=label))
    assert probe.wait_for(lambda: len(probe.trajectories) > before)
    return probe.trajectories[-1]


def test_every_trajectory_is_at_rest_at_both_ends_with_accelerations(generator):
    node, _ = generator
    for label, (_, msg) in node.trajectories.items():
        check_trajectory(msg, LIB.joint_names, LOWER, UPPER, LIMITS['max_velocity'], RATE)
        times, Q, V, A = arrays(msg)
        assert A.shape == Q.shape, label
        np.testing.assert_array_equal(Q[0], Q[1])
        np.testing.assert_array_equal(Q[-1], Q[-2])
        assert not V[0].any() and not V[-1].any() and not A[0].any() and not A[-1].any()
        assert_limits(times, Q)
        assert times[0] == pytest.approx(node.lead_in_s)


def test_the_lead_in_is_planned_from_the_current_joint_states(generator):
    node, probe = generator
    _, cached = node.trajectories['squat1Reps']
    _, Q_motion, _, _ = arrays(cached)
    current = np.clip(Q_motion[0] + 0.8, LOWER, UPPER)      # far from the first pose
    probe.states.publish(joint_state(LIB.joint_names[::-1], current[::-1]))
    assert probe.wait_for(lambda: node.current_pose() is not None)
    msg = perform(probe, 'squat1Reps')
    times, Q, V, A = arrays(msg)
    assert times[0] == pytest.approx(1.0 / RATE)
    assert np.abs(Q[0] - current).max() < 0.01             # starts where the robot is
    np.testing.assert_allclose(Q[-len(Q_motion):], Q_motion)   # then the motion, unchanged
    lead = times[-len(Q_motion)]
    assert lead >= node.lead_in_s - 1e-9
    assert_limits(np.r_[0.0, times], np.vstack([current, Q]))
    check_trajectory(msg, LIB.joint_names, LOWER, UPPER, LIMITS['max_velocity'], RATE)


def test_incomplete_joint_states_are_counted_and_leave_the_fixed_lead_in(generator):
    node, probe = generator
    probe.states.publish(joint_state(LIB.joint_names[:5], np.zeros(5)))
    assert probe.wait_for(lambda: node.bad_joint_states == 1)
    msg = perform(probe, 'kickLFront1Reps')
    assert seconds(msg.points[0].time_from_start) == pytest.approx(node.lead_in_s)


@pytest.mark.parametrize('generator', [{'method': 'greedy'}], indirect=True)
def test_method_greedy_keeps_the_papers_generation_available(generator):
    node, probe = generator
    from fhmm_ros.core.generation import greedy_generate
    msg = perform(probe, 'squat1Reps')
    assert len(msg.points) == len(greedy_generate(LIB['squat1Reps'].model))
    times, Q, _, _ = arrays(msg)
    assert_limits(times, Q)


@pytest.mark.parametrize('generator', [{'method': 'polyline'}], indirect=True)
def test_method_polyline_publishes_the_cores_polyline_trajectory(generator):
    node, probe = generator
    from fhmm_ros.core.trajectory import generate
    m = LIB['squat1Reps']
    expected = generate(m.model, RATE, LIB.joint_names, LOWER, UPPER, method='polyline',
                        provenance=m.provenance)
    msg = perform(probe, 'squat1Reps')
    times, Q, _, _ = arrays(msg)
    np.testing.assert_allclose(Q, expected.positions, atol=1e-12)
    assert_limits(times, Q)
