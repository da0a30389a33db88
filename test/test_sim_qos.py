"""Every node's topics take rclpy's standard qos_overrides.* parameters (all three nodes)."""
import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

pytestmark = pytest.mark.ros


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    yield
    rclpy.shutdown()


def make(node_class, **overrides):
    return node_class(parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])


def test_recognizer_input_defaults_to_its_qos_parameters_and_obeys_the_override(ros):
    from fhmm_ros.nodes.recognizer import Recognizer
    node = make(Recognizer)
    assert node.sub.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
    assert node.sub.qos_profile.depth == 100
    assert node.get_parameter('qos_overrides./joint_states.subscription.reliability').value \
        == 'best_effort'
    node.destroy_node()
    node = make(Recognizer, **{'qos_overrides./joint_states.subscription.reliability':
                               'reliable',
                               'qos_overrides./joint_states.subscription.depth': 7})
    assert node.sub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    assert node.sub.qos_profile.depth == 7
    assert node.has_parameter('qos_overrides./recognizer/label.publisher.depth')
    node.destroy_node()


def test_generator_output_obeys_the_override(ros):
    from fhmm_ros.nodes.generator import Generator
    node = make(Generator, **{'qos_overrides./joint_trajectory.publisher.depth': 3})
    assert node.pub.qos_profile.depth == 3
    assert node.has_parameter('qos_overrides./generator/command.subscription.reliability')
    assert node.has_parameter('qos_overrides./recognizer/label.subscription.reliability')
    node.destroy_node()


def test_sim_joint_states_obey_the_override(ros):
    from fhmm_ros.nodes.sim import Sim
    node = make(Sim, fixed_base=True,
                **{'qos_overrides./joint_states.publisher.reliability': 'best_effort'})
    assert node.pub_states.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
    assert node.has_parameter('qos_overrides./sim/base_pose.publisher.depth')
    node.destroy_node()


def test_an_override_on_one_node_does_not_leak_to_the_next(ros):
    # rclpy applies overrides to the profile object it is given: nodes must not share one.
    from fhmm_ros.nodes.generator import Generator
    from fhmm_ros.nodes.recognizer import Recognizer
    first = make(Generator, **{'qos_overrides./joint_trajectory.publisher.depth': 3,
                               'qos_overrides./joint_trajectory.publisher.reliability':
                               'best_effort'})
    second = make(Recognizer)
    assert first.pub.qos_profile.depth == 3
    assert second.pub_label.qos_profile.depth == 10
    assert second.pub_label.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    first.destroy_node()
    second.destroy_node()
