"""msg_examples/*.yaml build real ROS messages, and the nodes accept the ones they consume."""
import importlib
import pathlib

from fhmm_ros.core.trajectory import limits_for
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from test_nodes_support import check_trajectory, spin_until
import yaml

pytestmark = pytest.mark.ros
EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / 'msg_examples'
FILES = sorted(EXAMPLES.glob('*.yaml'))


def header_of(path):
    """Return the '# topic:' and '# type:' values an example declares."""
    fields = {}
    for line in path.read_text().splitlines():
        if line.startswith('# ') and ':' in line:
            key, _, value = line[2:].partition(':')
            fields.setdefault(key.strip(), value.strip())
    return fields['topic'], fields['type']


def message_class(type_name):
    """Return the Python class of 'pkg/msg/Name' (or 'pkg/Name')."""
    parts = type_name.split('/')
    package, name = parts[0], parts[-1]
    return getattr(importlib.import_module(f'{package}.msg'), name)


def fill(msg, values, where='msg'):
    """Set a message's fields from a YAML mapping, as `ros2 topic pub` does; unknown keys fail."""
    types = msg.get_fields_and_field_types()
    assert isinstance(values, dict), f'{where}: expected a mapping, got {values!r}'
    for key, value in values.items():
        assert key in types, f'{where}: {type(msg).__name__} has no field {key!r}'
        kind = types[key]
        if kind.startswith('sequence<') and '/' in kind:
            item_class = message_class(kind[len('sequence<'):-1])
            value = [fill(item_class(), v, f'{where}.{key}[{i}]') for i, v in enumerate(value)]
        elif '/' in kind:
            value = fill(message_class(kind)(), value, f'{where}.{key}')
        elif kind == 'octet':
            value = bytes([value])
        elif kind.startswith('sequence<'):
            value = list(value)
        setattr(msg, key, value)
    return msg


def build(path):
    topic, type_name = header_of(path)
    return topic, fill(message_class(type_name)(), yaml.safe_load(path.read_text()), path.name)


def test_there_is_an_example_for_every_topic_in_and_out():
    topics = {header_of(p)[0] for p in FILES}
    assert {'/joint_states', '/generator/command', '/recognizer/label',
            '/recognizer/log_likelihoods', '/joint_trajectory', '/diagnostics'} <= topics


@pytest.mark.parametrize('path', FILES, ids=[p.stem for p in FILES])
def test_example_builds_a_real_message(path):
    topic, msg = build(path)
    from rclpy.serialization import deserialize_message, serialize_message
    again = deserialize_message(serialize_message(msg), type(msg))
    assert again == msg


def test_joint_state_example_has_the_20_library_joints():
    _, msg = build(EXAMPLES / 'joint_states.yaml')
    assert sorted(msg.name) == sorted(load_library().joints)
    assert len(msg.position) == 20


def test_likelihoods_example_names_the_default_models():
    _, msg = build(EXAMPLES / 'log_likelihoods.yaml')
    assert list(msg.name) == load_library().labels
    assert len(msg.position) == len(msg.velocity) == len(msg.name)


def test_trajectory_example_is_valid_for_a_controller():
    _, msg = build(EXAMPLES / 'joint_trajectory.yaml')
    lib = load_library().without_tilt()
    lower, upper = limits_for(load_robot(), lib.joint_names)
    check_trajectory(msg, lib.joint_names, lower, upper, max_velocity=6.0)


@pytest.fixture(scope='module')
def nodes():
    from fhmm_ros.nodes.generator import Generator
    from fhmm_ros.nodes.recognizer import Recognizer
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # pytest keeps ^C/TERM
    recognizer = Recognizer(parameter_overrides=[Parameter('min_duration_s', value=0.0),
                                                 Parameter('publish_rate_hz', value=0.0)])
    generator = Generator(parameter_overrides=[Parameter('imitate', value=True)])
    probe = rclpy.create_node('example_probe')
    executor = SingleThreadedExecutor()
    for node in (recognizer, generator, probe):
        executor.add_node(node)
    yield recognizer, generator, probe, executor
    executor.shutdown()
    for node in (recognizer, generator, probe):
        node.destroy_node()
    rclpy.shutdown()


def publish(nodes, path):
    """Publish an example on its topic once a subscriber is there."""
    _, _, probe, executor = nodes
    topic, msg = build(path)
    pub = probe.create_publisher(type(msg), topic, 10)
    assert spin_until(executor, lambda: pub.get_subscription_count() > 0)
    pub.publish(msg)
    return msg


def test_recognizer_accepts_the_joint_state_example(nodes):
    recognizer = nodes[0]
    publish(nodes, EXAMPLES / 'joint_states.yaml')
    assert spin_until(nodes[3], lambda: recognizer.stats.received == 1)
    assert recognizer.stats.accepted == 1 and recognizer.stats.rejected == 0
    assert np.isfinite(recognizer.engine.current().log_likelihoods).all()


@pytest.mark.parametrize('example', ['command.yaml', 'label.yaml'])
def test_generator_performs_the_command_and_label_examples(nodes, example):
    generator, probe, executor = nodes[1], nodes[2], nodes[3]
    from trajectory_msgs.msg import JointTrajectory
    received = []
    sub = probe.create_subscription(JointTrajectory, 'joint_trajectory', received.append, 10)
    generator._busy_until = 0.0
    generator._previous_label = None
    assert spin_until(executor, lambda: sub.get_publisher_count() > 0)
    publish(nodes, EXAMPLES / example)
    assert spin_until(executor, lambda: received)
    assert generator.stats.rejected == 0
    probe.destroy_subscription(sub)


def test_a_recognizer_with_body_tilt_imu_takes_the_imu_example(nodes):
    from fhmm_ros.nodes.recognizer import Recognizer
    executor = nodes[3]
    node = Recognizer(cli_args=['--ros-args', '-r', '__node:=imu_recognizer'],
                      parameter_overrides=[Parameter('body_tilt', value='imu')])
    executor.add_node(node)
    try:
        publish(nodes, EXAMPLES / 'imu.yaml')
        assert spin_until(executor, lambda: node.imu_stats.received == 1)
        assert node.imu_stats.accepted == 1
        np.testing.assert_allclose(node.imu.samples[-1][1], [0.5, 0.0], atol=1e-6)
    finally:
        executor.remove_node(node)
        node.destroy_node()
