"""The generator node with its trajectory cache: warm starts publish what cold ones do."""
import pathlib

from diagnostic_msgs.msg import DiagnosticArray
from fhmm_ros.library import load_library
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String
from test_nodes_support import spin_until
from trajectory_msgs.msg import JointTrajectory

pytestmark = pytest.mark.ros

LABELS = load_library().labels


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    yield
    rclpy.shutdown()


def start(**params):
    """Start a generator with these parameters; return (node, what it published) after the run."""
    from fhmm_ros.nodes.generator import Generator
    overrides = [Parameter(k, value=v) for k, v in params.items()]
    overrides.append(Parameter('diagnostics_period_s', value=0.2))
    return Generator(parameter_overrides=overrides)


def run(node, labels):
    """Command each label once; return ({label: JointTrajectory}, the last diagnostics values)."""
    probe = rclpy.create_node('cache_probe')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(probe)
    received, diagnostics = [], []
    command = probe.create_publisher(String, 'generator/command', 10)
    probe.create_subscription(JointTrajectory, 'joint_trajectory', received.append, 10)
    probe.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 10)
    try:
        assert spin_until(executor, lambda: command.get_subscription_count() > 0, 30.0)
        published = {}
        for label in labels:
            before = len(received)
            command.publish(String(data=label))
            assert spin_until(executor, lambda: len(received) > before, 30.0), label
            published[label] = received[-1]
        assert spin_until(executor, lambda: diagnostics, 30.0)
        status = diagnostics[-1].status[0]
        return published, {kv.key: kv.value for kv in status.values}
    finally:
        executor.remove_node(probe)
        executor.remove_node(node)
        probe.destroy_node()


def test_a_warm_start_publishes_exactly_the_cold_starts_trajectories(ros, tmp_path):
    cold = start(cache_dir=str(tmp_path))
    assert (cold.cache_report.generated, cold.cache_report.reused) == (len(LABELS), 0)
    cold_msgs, cold_values = run(cold, LABELS)
    cold.destroy_node()
    warm = start(cache_dir=str(tmp_path))
    assert (warm.cache_report.generated, warm.cache_report.reused) == (0, len(LABELS))
    warm_msgs, warm_values = run(warm, LABELS)
    warm.destroy_node()
    for label in LABELS:
        assert warm_msgs[label] == cold_msgs[label], label     # every field, bit for bit
        assert len(warm_msgs[label].points) > 10
    assert warm_values['cache_reused'] == str(len(LABELS))
    assert cold_values['cache_generated'] == str(len(LABELS))
    assert float(warm_values['startup_s']) == pytest.approx(warm.startup_s, abs=1e-3)
    assert float(cold_values['startup_s']) == pytest.approx(cold.startup_s, abs=1e-3)
    print(f'\ngenerator start-up (default method): cold {cold.startup_s:.2f} s, '
          f'warm {warm.startup_s:.2f} s (diagnostics startup_s {cold_values["startup_s"]}, '
          f'{warm_values["startup_s"]})')


def test_a_start_with_the_cache_off_publishes_the_same_and_writes_nothing(ros, tmp_path):
    cached = start(cache_dir=str(tmp_path / 'on'), method='median')
    cached_msgs, _ = run(cached, LABELS[:3])
    cached.destroy_node()
    off = start(cache_dir=str(tmp_path / 'off'), method='median', cache=False)
    assert (off.cache_report.generated, off.cache_report.reused) == (len(LABELS), 0)
    off_msgs, values = run(off, LABELS[:3])
    off.destroy_node()
    assert off_msgs == cached_msgs
    assert not (tmp_path / 'off').exists()
    assert values['cache_reused'] == '0'


def test_corrupt_entries_are_regenerated_and_the_node_starts(ros, tmp_path):
    start(cache_dir=str(tmp_path), method='median').destroy_node()
    files = sorted(pathlib.Path(tmp_path).glob('*.npz'))
    assert len(files) == len(LABELS)
    for i, path in enumerate(files):
        path.write_bytes(path.read_bytes()[:i * 100])      # empty, then ever longer cuts
    node = start(cache_dir=str(tmp_path), method='median')
    assert (node.cache_report.generated, node.cache_report.reused) == (len(LABELS), 0)
    msgs, _ = run(node, LABELS[:1])
    node.destroy_node()
    again = start(cache_dir=str(tmp_path), method='median')
    assert again.cache_report.reused == len(LABELS)
    again_msgs, _ = run(again, LABELS[:1])
    again.destroy_node()
    assert again_msgs == msgs


def test_an_unwritable_cache_folder_is_logged_and_the_node_starts(ros, tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('a file where the cache folder would be')
    node = start(cache_dir=str(blocker / 'cache'), method='median')
    assert node.cache_report.generated == len(LABELS)
    assert len(node.cache_report.unwritable) == len(LABELS)
    msgs, _ = run(node, LABELS[:1])
    node.destroy_node()
    assert len(msgs[LABELS[0]].points) > 10
