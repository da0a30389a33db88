"""
The nodes under bad and heavy input.

Bursts over DDS, any input rate, generator commands arriving while a trajectory runs or
refused, and a damaged library stopping the executables.
"""
import io
import math
import os
import subprocess
import sys
import zipfile

from diagnostic_msgs.msg import DiagnosticArray
from fhmm_ros.core.trajectory import generate, limits_for
from fhmm_ros.library import load_library, save_library, sha256_of
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes import recognizer as recognizer_module
from fhmm_ros.nodes.generator import Generator
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from test_nodes_support import check_trajectory, joint_state, spin_until
from trajectory_msgs.msg import JointTrajectory
import yaml

pytestmark = pytest.mark.ros

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
NAMES = LIB.joint_names
LOWER, UPPER = limits_for(load_robot(), NAMES)
RATE = LIB.rate_hz


def motion(label):
    return generate(LIB[label].model, RATE, NAMES, LOWER, UPPER).positions


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # pytest keeps ^C/TERM
    yield
    rclpy.shutdown()


class Probe:
    """Publish to and record from one node under test, spinning both in this thread."""

    def __init__(self, node):
        self.node = rclpy.create_node('reliability_probe')
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node)
        self.executor.add_node(self.node)
        self.joints = self.node.create_publisher(JointState, 'joint_states',
                                                 QoSProfile(depth=1000))
        self.command = self.node.create_publisher(String, 'generator/command', 100)
        self.recognized = self.node.create_publisher(String, 'recognizer/label', 10)
        self.labels, self.trajectories, self.diagnostics = [], [], {}
        self.node.create_subscription(String, 'recognizer/label',
                                      lambda m: self.labels.append(m.data), 1000)
        self.node.create_subscription(JointTrajectory, 'joint_trajectory',
                                      self.trajectories.append, 100)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 100)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            self.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    def diagnostic(self, prefix):
        return next((v for k, v in self.diagnostics.items() if k.startswith(prefix)), {})

    def wait_for(self, condition, timeout=10.0):
        return spin_until(self.executor, condition, timeout)

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture
def recognizer(ros):
    node = recognizer_module.Recognizer(parameter_overrides=[
        Parameter('publish_rate_hz', value=0.0), Parameter('diagnostics_period_s', value=0.2)])
    probe = Probe(node)
    yield node, probe
    probe.close()
    node.destroy_node()


@pytest.fixture
def generator(ros, request):
    overrides = [Parameter(k, value=v) for k, v in getattr(request, 'param', {}).items()]
    node = Generator(parameter_overrides=overrides + [
        Parameter('diagnostics_period_s', value=0.2)])
    node.get_logger().set_level(rclpy.logging.LoggingSeverity.FATAL)   # refusals are expected
    probe = Probe(node)
    assert probe.wait_for(lambda: probe.command.get_subscription_count() > 0)
    yield node, probe
    probe.close()
    node.destroy_node()


# -- recognizer -------------------------------------------------------------------------------
@pytest.mark.parametrize('rate_hz', [10.0, 30.0, 1000.0])
def test_window_results_follow_model_frames_whatever_the_input_rate(ros, rate_hz):
    """publish_rate_hz 0 is one result per scored model frame, not one per input message."""
    node = recognizer_module.Recognizer(parameter_overrides=[
        Parameter('publish_rate_hz', value=0.0)])
    published = []
    node._publish = lambda result, stamp_msg: published.append(result)
    X = motion('squat1Reps')
    t_model = np.arange(len(X)) / RATE
    t = np.arange(0.0, t_model[-1] + 1e-9, 1.0 / rate_hz)
    for s in t:
        y = [np.interp(s, t_model, x) for x in X.T]
        node._on_joint_state(joint_state(NAMES, y, 5.0 + s))
    frames = node.engine.frames_scored
    grid = np.floor(t * RATE + 1e-3).astype(int) + 1             # frames scored up to t
    assert frames == grid[-1]
    if rate_hz >= RATE:             # one per frame (the message completing it) once scored
        assert len(published) == frames - node.engine.min_frames + 1
    else:                           # one per message (each completing several frames)
        assert len(published) == np.sum(grid >= node.engine.min_frames)
    assert published[-1].label == 'squat1Reps'
    node.destroy_node()


def test_a_burst_over_dds_is_counted_and_the_node_recovers(recognizer):
    """Thousands of messages, a third of them refused: every one received is counted."""
    node, probe = recognizer
    assert probe.wait_for(lambda: probe.joints.get_subscription_count() > 0)
    X = motion('kickLFront1Reps')
    sent = 3000
    for k in range(sent):
        y = X[k % len(X)].copy()
        if k % 3 == 0:
            y[k % len(y)] = math.nan
        probe.joints.publish(joint_state(NAMES, y, 100.0 + k * 1e-3))   # 1 kHz of stamps
        if k % 20 == 0:
            probe.executor.spin_once(timeout_sec=0)
    # Best effort: how many arrive is unknown, so wait until the node's own report agrees with
    # its live count (compared in this thread, no spinning in between), not for a fixed time.
    assert probe.wait_for(lambda: node.stats.received >= 100 and probe.diagnostic(
        '/recognizer').get('messages_received') == str(node.stats.received), timeout=30.0)
    received = node.stats.received
    assert 100 <= received <= sent   # best effort, keep last 100: a burst overflows the queue
    assert node.stats.accepted + node.stats.reasons['non_finite'] == received
    assert node.stats.reasons['internal_error'] == 0
    values = probe.diagnostic('/recognizer')
    assert values['rejected.non_finite'] == str(node.stats.reasons['non_finite'])
    assert values['messages_accepted'] == str(node.stats.accepted)

    probe.labels.clear()                     # afterwards, a clean motion at 30 Hz
    X = motion('squat1Reps')
    for k, y in enumerate(X):
        probe.joints.publish(joint_state(NAMES, y, 200.0 + k / RATE))
        probe.executor.spin_once(timeout_sec=0.002)
    assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
    assert probe.labels[-1] == 'squat1Reps'


# -- generator --------------------------------------------------------------------------------
def performed(probe, msg):
    """Return the label whose precomputed trajectory a message is."""
    positions = check_trajectory(msg, NAMES, LOWER, UPPER, max_velocity=6.0, rate_hz=RATE)
    return LIB.classify(positions)[0]


def test_a_command_while_a_trajectory_runs_replaces_it(generator):
    node, probe = generator
    probe.command.publish(String(data='throwBasketball'))     # 6 s long
    assert probe.wait_for(lambda: len(probe.trajectories) == 1)
    probe.command.publish(String(data='squat1Reps'))          # while it is being performed
    assert probe.wait_for(lambda: len(probe.trajectories) == 2)
    assert [performed(probe, m) for m in probe.trajectories] == ['throwBasketball', 'squat1Reps']
    assert node.stats.published == 2 and node.stats.rejected == 0


def test_the_same_command_twice_starts_the_motion_again(generator):
    node, probe = generator
    for _ in range(2):
        probe.command.publish(String(data='squat1Reps'))
    assert probe.wait_for(lambda: len(probe.trajectories) == 2)
    first, second = probe.trajectories
    assert [list(p.positions) for p in first.points] == [list(p.positions) for p in second.points]


def test_refused_commands_are_counted_by_reason_and_performed_ones_are_trimmed(generator):
    node, probe = generator
    commands = {
        '': 'empty', '   \t\n': 'empty', 'x' * 257: 'too_long', 'y' * 10_000_000: 'too_long',
        'u' * 256: 'unknown_label', 'squat1reps': 'unknown_label',
        'squat1Reps\u200b': 'unknown_label', 'unknown': 'unknown_label',
        '../squat1Reps': 'unknown_label', '\x00': 'empty',   # a C string: NUL ends it
        '  squat1Reps\n': None,
    }
    for text in commands:
        probe.command.publish(String(data=text))
        probe.executor.spin_once(timeout_sec=0.01)
    assert probe.wait_for(lambda: node.stats.received == len(commands))
    expected = {r: list(commands.values()).count(r) for r in ('empty', 'too_long',
                                                              'unknown_label')}
    assert {r: node.stats.reasons[r] for r in expected} == expected
    assert node.stats.reasons['internal_error'] == 0
    assert probe.wait_for(lambda: len(probe.trajectories) == 1)
    assert performed(probe, probe.trajectories[0]) == 'squat1Reps'
    assert probe.wait_for(lambda: probe.diagnostic('/generator').get('commands_received') ==
                          str(len(commands)))
    values = probe.diagnostic('/generator')
    for reason, count in expected.items():
        assert values[f'rejected.{reason}'] == str(count)
    assert values['trajectories_published'] == '1'


def same_points(msg, expected):
    """Tell whether two JointTrajectory messages carry the same positions at the same times."""
    return len(msg.points) == len(expected.points) and all(
        list(a.positions) == list(b.positions) and a.time_from_start == b.time_from_start
        for a, b in zip(msg.points, expected.points))


def test_a_burst_of_commands_ends_with_the_last_one_performed(generator):
    node, probe = generator
    labels = LIB.labels * 5
    for label in labels:
        probe.command.publish(String(data=label))
        probe.executor.spin_once(timeout_sec=0.005)
    last = node.trajectories[labels[-1]][1]
    # Wait for exactly the newest command's trajectory (point counts alone can match another
    # motion's). Commands are handled in order and the newest is never dropped, so once it is
    # the last one received every assertion below holds in any later state too.
    assert probe.wait_for(lambda: probe.trajectories and same_points(probe.trajectories[-1],
                                                                     last), timeout=30.0)
    assert performed(probe, probe.trajectories[-1]) == labels[-1]   # the newest always
    assert 10 <= node.stats.received <= len(labels)      # keep last 10: a burst may lose old ones
    assert node.stats.published == node.stats.received and node.stats.rejected == 0


@pytest.mark.parametrize('generator', [{'imitate': True}], indirect=True)
def test_a_command_during_an_imitation_is_performed_and_imitation_waits(generator):
    node, probe = generator
    probe.recognized.publish(String(data='squat1Reps'))      # imitated: 1 s lead-in + motion
    assert probe.wait_for(lambda: len(probe.trajectories) == 1)
    probe.command.publish(String(data='grabHighR'))          # a command always goes through
    assert probe.wait_for(lambda: len(probe.trajectories) == 2)
    probe.recognized.publish(String(data='kickLFront1Reps'))  # imitation still busy: ignored
    # Wait until the generator has handled that label (it records it), then nothing more may
    # have been published: a performed label is published inside the same callback.
    assert probe.wait_for(lambda: node._previous_label == 'kickLFront1Reps')
    assert node.stats.published == 2
    assert [performed(probe, m) for m in probe.trajectories] == ['squat1Reps', 'grabHighR']
    assert node.imitations == 1


# -- a damaged library stops the executables --------------------------------------------------
def damaged_library(tmp_path, how):
    """Save two default models into tmp_path, replace the first one's covars; fix its sha256."""
    folder = tmp_path / 'lib'
    path = save_library(folder, list(LIB)[:2]).models[0].file
    marker = tmp_path / 'executed'

    class Payload:
        def __reduce__(self):
            return (os.system, (f'touch {marker}',))

    if how == 'pickle':             # an object array: loading it would run os.system
        covars = np.empty(1, dtype=object)
        covars[0] = Payload()
    else:                           # a denormal variance: every score would be NaN
        covars = np.full(len(NAMES), 1e-310)
    buffer = io.BytesIO()
    np.save(buffer, covars, allow_pickle=True)
    with zipfile.ZipFile(path) as archive:
        members = {n: archive.read(n) for n in archive.namelist()}
    members['covars.npy'] = buffer.getvalue()
    with zipfile.ZipFile(path, 'w') as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    index = yaml.safe_load((folder / 'index.yaml').read_text())
    index['models'][0]['sha256'] = sha256_of(path)
    (folder / 'index.yaml').write_text(yaml.safe_dump(index, sort_keys=False))
    return folder, path, marker


@pytest.mark.parametrize('node, how', [('recognizer', 'pickle'), ('generator', 'variance')])
def test_a_damaged_model_file_stops_the_node_naming_it(tmp_path, node, how):
    folder, path, marker = damaged_library(tmp_path, how)
    proc = subprocess.run([sys.executable, '-m', f'fhmm_ros.nodes.{node}', '--ros-args',
                           '-p', f'models_dir:={folder}'], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1
    errors = [line for line in proc.stderr.splitlines() if 'error' in line]
    assert len(errors) == 1 and path in errors[0] and 'covars' in errors[0], proc.stderr
    assert 'Traceback' not in proc.stderr
    assert not marker.exists()
