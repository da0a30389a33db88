"""The recognizer and generator nodes in-process: topics, modes, refusals, parameters."""
import math
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
from fhmm_ros.core.trajectory import generate, limits_for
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
from std_srvs.srv import Trigger
from test_nodes_support import check_trajectory, joint_state, seconds, spin_until
from trajectory_msgs.msg import JointTrajectory

pytestmark = pytest.mark.ros

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
ROBOT = load_robot()
LOWER, UPPER = limits_for(ROBOT, LIB.joint_names)
RATE = LIB.rate_hz


def motion(label):
    """Return the default library's motion of label as the generator makes it, (T, 20)."""
    return generate(LIB[label].model, RATE, LIB.joint_names, LOWER, UPPER,
                    provenance=LIB[label].provenance).positions


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # pytest keeps ^C/TERM
    yield
    rclpy.shutdown()


class Probe:
    """A node publishing joint states and recording everything the nodes publish."""

    def __init__(self, node_under_test):
        self.node = rclpy.create_node('probe')
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node_under_test)
        self.executor.add_node(self.node)
        self.pub = self.node.create_publisher(JointState, 'joint_states', QoSProfile(depth=1000))
        self.command = self.node.create_publisher(String, 'generator/command', 10)
        self.recognized = self.node.create_publisher(String, 'recognizer/label', 10)
        self.labels, self.scores, self.diagnostics, self.trajectories = [], [], [], []
        self.node.create_subscription(String, 'recognizer/label',
                                      lambda m: self.labels.append(m.data), 100)
        self.node.create_subscription(JointState, 'recognizer/log_likelihoods',
                                      self.scores.append, 100)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self.diagnostics.append,
                                      100)
        self.node.create_subscription(JointTrajectory, 'joint_trajectory',
                                      self.trajectories.append, 10)

    def wait_for(self, condition, timeout=10.0):
        return spin_until(self.executor, condition, timeout)

    def stream(self, X, start_s=1.0, names=None, every=1):
        """Publish frames X (T, 20) at the model rate from start_s, spinning in between."""
        names = list(names or LIB.joint_names)
        self.wait_for(lambda: self.pub.get_subscription_count() > 0)
        for k, y in enumerate(X):
            self.pub.publish(joint_state(names, y, start_s + k / RATE))
            if k % every == 0:
                self.executor.spin_once(timeout_sec=0.002)
        return start_s + (len(X) - 1) / RATE

    def diagnostic(self, key):
        status = self.diagnostics[-1].status[0]
        return {kv.key: kv.value for kv in status.values}[key]

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


@pytest.fixture
def recognizer(ros, request):
    from fhmm_ros.nodes.recognizer import Recognizer
    overrides = [Parameter(k, value=v) for k, v in getattr(request, 'param', {}).items()]
    node = Recognizer(parameter_overrides=overrides + [
        Parameter('diagnostics_period_s', value=0.2)])
    probe = Probe(node)
    yield node, probe
    probe.close()
    node.destroy_node()


@pytest.fixture
def generator(ros, request):
    from fhmm_ros.nodes.generator import Generator
    overrides = [Parameter(k, value=v) for k, v in getattr(request, 'param', {}).items()]
    node = Generator(parameter_overrides=overrides + [
        Parameter('diagnostics_period_s', value=0.2)])
    probe = Probe(node)
    yield node, probe
    probe.close()
    node.destroy_node()


# -- recognizer -------------------------------------------------------------------------------
@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 0.0}], indirect=True)
def test_window_mode_labels_a_motion_mid_stream(recognizer):
    node, probe = recognizer
    X = motion('squat1Reps')
    probe.stream(X)
    assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
    assert probe.labels[-1] == 'squat1Reps'
    assert np.mean(np.array(probe.labels) == 'squat1Reps') > 0.8


@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 5.0}], indirect=True)
def test_likelihoods_name_every_model_and_carry_the_input_stamp(recognizer):
    node, probe = recognizer
    X = motion('kickLFront1Reps')
    last = probe.stream(X, start_s=100.0)
    # every frame taken in, and every result the node published received
    assert probe.wait_for(lambda: node.stats.accepted == len(X) and node.stats.published > 0
                          and len(probe.scores) == node.stats.published)
    inputs = 100.0 + np.arange(len(X)) / RATE
    for m in probe.scores:
        assert np.min(np.abs(inputs - seconds(m.header.stamp))) < 1e-6, 'an input stamp'
    assert last - seconds(probe.scores[-1].header.stamp) < 0.2 + 1e-6, 'one period at most'
    msg = probe.scores[-1]
    assert list(msg.name) == LIB.labels
    assert len(msg.position) == len(msg.velocity) == len(LIB)
    assert msg.name[int(np.argmax(msg.position))] == 'kickLFront1Reps'
    assert sum(msg.velocity) == pytest.approx(1.0)
    stamps = [seconds(m.header.stamp) for m in probe.scores]
    assert np.all(np.diff(stamps) >= 0.2 - 1e-6), 'publish_rate_hz limits results per stream s'


@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 0.0}], indirect=True)
def test_joints_are_matched_by_name_in_any_order_with_extras(recognizer):
    node, probe = recognizer
    X = motion('grabHighR')
    rng = np.random.default_rng(0)
    order = rng.permutation(len(LIB.joint_names))
    names = [LIB.joint_names[i] for i in order] + ['gripper']
    shuffled = np.hstack([X[:, order], np.zeros((len(X), 1))])
    probe.stream(shuffled, names=names)
    assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
    assert probe.labels[-1] == 'grabHighR'
    assert node.stats.rejected == 0


@pytest.mark.parametrize('recognizer', [{'mode': 'continuous', 'publish_rate_hz': 0.0,
                                         'gap_s': 30.0}], indirect=True)
def test_continuous_mode_follows_motions_back_to_back_and_resets(recognizer):
    node, probe = recognizer
    A, B = motion('squat1Reps'), motion('throwBasketball')
    probe.stream(np.vstack([A, B]))
    assert probe.wait_for(lambda: len(probe.labels) >= len(A) + len(B) - node.engine.min_frames)
    assert probe.labels[len(A) - node.engine.min_frames - 1] == 'squat1Reps'
    assert probe.labels[-1] == 'throwBasketball'
    assert node.stats.segments >= 1                  # the label change cut a segment
    assert sum(probe.scores[-1].velocity) == pytest.approx(1.0)
    client = probe.node.create_client(Trigger, 'recognizer/reset')
    assert client.wait_for_service(timeout_sec=5.0)
    future = client.call_async(Trigger.Request())
    assert probe.wait_for(future.done)
    assert future.result().success and 'restarted' in future.result().message
    assert 'throwBasketball' in future.result().message and node.engine.frames == 0


@pytest.mark.parametrize('recognizer', [{'mode': 'segment'}], indirect=True)
def test_segment_mode_publishes_each_segment_when_a_gap_ends_it(recognizer):
    node, probe = recognizer
    end = probe.stream(motion('hopBothLegs1hops'), start_s=10.0)
    probe.stream(motion('throwBasketball'), start_s=end + 2.0)   # stamp gap: segment 1 ends
    assert probe.wait_for(lambda: len(probe.labels) >= 2)           # silence: segment 2 ends
    assert probe.labels == ['hopBothLegs1hops', 'throwBasketball']
    assert node.stats.segments == 2


@pytest.mark.parametrize('recognizer', [{'mode': 'segment', 'gap_s': 30.0}], indirect=True)
def test_reset_service_ends_the_segment(recognizer):
    node, probe = recognizer
    probe.stream(motion('sneak2StepsLStart'))
    client = probe.node.create_client(Trigger, 'recognizer/reset')
    assert client.wait_for_service(timeout_sec=5.0)
    future = client.call_async(Trigger.Request())
    assert probe.wait_for(future.done)
    assert future.result().success and 'sneak2StepsLStart' in future.result().message
    assert probe.wait_for(lambda: probe.labels == ['sneak2StepsLStart'])


def test_reset_hands_out_a_held_short_segment_and_the_last_one(ros, tmp_path):
    """A library whose switching record merges short segments (the default's may not)."""
    from fhmm_ros.library import save_library
    from fhmm_ros.nodes.recognizer import Recognizer
    record = dict(LIB.records.get('recognition') or {})
    record['segment_switching'] = {**record['segment_switching'], 'merge_s': 1.5,
                                   'merge_nats': 8.0}
    folder = save_library(tmp_path / 'lib', list(LIB), records={'recognition': record}).path
    node = Recognizer(parameter_overrides=[
        Parameter('models_dir', value=str(folder)), Parameter('mode', value='segment'),
        Parameter('boundaries', value='switching'), Parameter('gap_s', value=30.0)])
    probe = Probe(node)
    try:
        hop, throw = motion('hopBothLegs1hops'), motion('throwBasketball')
        assert 0 < len(hop) < node.engine.merge_frames     # short: held back to be merged
        probe.stream(np.vstack([hop, throw]))
        assert probe.wait_for(lambda: node.stats.accepted == len(hop) + len(throw))
        assert node.stats.segments == 0 and node.engine.holding   # the hop waits for the throw
        client = probe.node.create_client(Trigger, 'recognizer/reset')
        assert client.wait_for_service(timeout_sec=5.0)
        future = client.call_async(Trigger.Request())
        assert probe.wait_for(future.done)
        # no one model explains a hop and a throw: both come out, in order; the reply names
        # the segment the reset ended
        assert probe.wait_for(lambda: len(probe.labels) == 2)
        assert probe.labels == ['hopBothLegs1hops', 'throwBasketball']
        assert future.result().success and 'throwBasketball' in future.result().message
        assert not node.engine.holding and node.stats.segments == 2
    finally:
        probe.close()
        node.destroy_node()


@pytest.mark.parametrize('recognizer', [{'threshold': 1e6, 'publish_rate_hz': 0.0}],
                         indirect=True)
def test_below_threshold_the_label_is_unknown(recognizer):
    node, probe = recognizer
    X = motion('squat1Reps')
    probe.stream(X)
    assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
    assert set(probe.labels) == {'unknown'}
    assert probe.scores[-1].name[int(np.argmax(probe.scores[-1].position))] == 'squat1Reps'


def test_threshold_can_be_changed_at_run_time_but_models_dir_cannot(recognizer):
    node, probe = recognizer
    assert node.set_parameters([Parameter('threshold', value=5.0)])[0].successful
    assert node.engine.threshold == 5.0
    assert not node.set_parameters([Parameter('models_dir', value='/tmp')])[0].successful
    assert not node.set_parameters([Parameter('threshold', value=math.nan)])[0].successful


def test_every_parameter_is_declared_with_a_description(recognizer, generator):
    for node in (recognizer[0], generator[0]):
        names = [n for n in node._parameters if n != 'use_sim_time']
        assert len(names) >= 8
        for descriptor in node.describe_parameters(names):
            assert descriptor.description, descriptor.name


@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 0.0}], indirect=True)
def test_bad_messages_are_counted_by_reason_and_good_ones_still_recognised(recognizer):
    node, probe = recognizer
    names = list(LIB.joint_names)
    good = motion('squat1Reps')
    bad = [
        ('length_mismatch', joint_state(names, good[0][:5], 0.5)),
        ('duplicate_names', joint_state(names[:-1] + names[:1], good[0], 0.5)),
        # a joint the library scores (l_sho_pitch; the head is left unscored by the default)
        ('missing_joints', joint_state(names[:2] + names[3:], np.delete(good[0], 2), 0.5)),
        ('non_finite', joint_state(names, np.where(np.arange(20) == 3, np.nan, good[0]), 0.5)),
        ('out_of_range', joint_state(names, good[0] + 1e6, 0.5)),
    ]
    probe.wait_for(lambda: probe.pub.get_subscription_count() > 0)
    for _, msg in bad:
        probe.pub.publish(msg)
    probe.wait_for(lambda: node.stats.received >= len(bad))
    end = probe.stream(good, start_s=1.0)
    probe.pub.publish(joint_state(names, good[-1], end - 0.5))       # stamp going backwards
    assert probe.wait_for(lambda: node.stats.reasons['stamp_not_increasing'] == 1)
    for reason, _ in bad:
        assert node.stats.reasons[reason] == 1, reason
    assert probe.labels[-1] == 'squat1Reps'
    assert probe.wait_for(lambda: probe.diagnostics and
                          probe.diagnostic('rejected.stamp_not_increasing') == '1')
    assert probe.diagnostic('messages_rejected') == str(len(bad) + 1)
    assert probe.diagnostic('messages_accepted') == str(len(good))


def test_diagnostics_report_counts_and_latency(recognizer):
    node, probe = recognizer
    probe.stream(motion('squat1Reps')[:20])
    assert probe.wait_for(lambda: probe.diagnostics and
                          probe.diagnostic('messages_received') == '20')
    status = probe.diagnostics[-1].status[0]
    assert status.name.startswith('/recognizer')
    keys = {kv.key for kv in status.values}
    assert {'latency_ms_p50', 'latency_ms_p99', 'latency_ms_max', 'frames_scored'} <= keys
    assert {f'rejected.{r}' for r in ('non_finite', 'missing_joints')} <= keys


def test_unstamped_messages_are_timed_on_receipt(recognizer):
    node, probe = recognizer
    probe.wait_for(lambda: probe.pub.get_subscription_count() > 0)
    for k, y in enumerate(motion('squat1Reps')[:5]):
        probe.pub.publish(joint_state(LIB.joint_names, y))
        assert probe.wait_for(lambda: node.stats.received == k + 1)   # received one by one
    assert node.stats.accepted == 5 and node.stats.rejected == 0


def test_a_bad_library_stops_the_node_with_a_clear_error(tmp_path):
    (tmp_path / 'index.yaml').write_text('format: fhmm_ros-motion-library\nschema_version: 9\n')
    proc = subprocess.run([sys.executable, '-m', 'fhmm_ros.nodes.recognizer', '--ros-args',
                           '-p', f'models_dir:={tmp_path}'], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1
    assert 'schema_version' in proc.stderr and 'Traceback' not in proc.stderr


# -- generator --------------------------------------------------------------------------------
def test_command_publishes_a_trajectory_a_controller_accepts(generator):
    node, probe = generator
    probe.wait_for(lambda: probe.command.get_subscription_count() > 0)
    probe.command.publish(String(data='squat1Reps'))
    assert probe.wait_for(lambda: probe.trajectories)
    msg = probe.trajectories[-1]
    positions = check_trajectory(msg, LIB.joint_names, LOWER, UPPER, max_velocity=6.0,
                                 rate_hz=RATE)
    assert seconds(msg.points[0].time_from_start) == pytest.approx(1.0)
    assert seconds(msg.header.stamp) == 0.0
    assert LIB.classify(positions)[0] == 'squat1Reps'


@pytest.mark.parametrize('label', ['no_such_motion', '', 'x' * 100_000])
def test_unknown_empty_or_huge_commands_publish_nothing(generator, label):
    node, probe = generator
    probe.wait_for(lambda: probe.command.get_subscription_count() > 0)
    probe.command.publish(String(data=label))
    assert probe.wait_for(lambda: node.stats.rejected == 1)
    assert node.stats.published == 0      # a performed command publishes in the same callback
    assert not probe.trajectories


def test_every_motion_of_the_library_gives_a_valid_trajectory(generator):
    node, _ = generator
    for label, (_, msg) in node.trajectories.items():
        check_trajectory(msg, LIB.joint_names, LOWER, UPPER, max_velocity=6.0, rate_hz=RATE)


@pytest.mark.parametrize('generator', [{'imitate': True}], indirect=True)
def test_imitate_performs_a_newly_recognised_motion_once(generator):
    node, probe = generator
    probe.wait_for(lambda: probe.recognized.get_subscription_count() > 0)
    for label in ['unknown', 'kickLFront1Reps', 'kickLFront1Reps', 'kickLFront1Reps']:
        probe.recognized.publish(String(data=label))
    assert probe.wait_for(lambda: len(probe.trajectories) == 1)
    # A final 'unknown' (ignored) marks the end: labels are handled in order on a reliable
    # topic, so once the generator has recorded it every repeat before it has been handled.
    probe.recognized.publish(String(data='unknown'))
    assert probe.wait_for(lambda: node._previous_label == 'unknown')
    assert node.stats.published == 1 and len(probe.trajectories) == 1
    assert node.imitations == 1


def test_without_imitate_recognised_labels_are_ignored(generator):
    node, probe = generator
    probe.wait_for(lambda: probe.recognized.get_subscription_count() > 0)
    probe.recognized.publish(String(data='squat1Reps'))
    assert probe.wait_for(lambda: node._previous_label == 'squat1Reps')   # handled, and ...
    assert node.stats.published == 0 and not probe.trajectories          # ... not performed


@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 0.0}], indirect=True)
def test_a_stream_restarting_from_earlier_stamps_is_recognised_again(recognizer):
    node, probe = recognizer
    probe.stream(motion('squat1Reps'), start_s=100.0)
    probe.pub.publish(joint_state(LIB.joint_names, motion('squat1Reps')[0], 1e6))  # far future
    probe.stream(motion('kickLFront1Reps'), start_s=1.0)                       # replay again
    assert probe.wait_for(lambda: probe.labels and probe.labels[-1] == 'kickLFront1Reps')
    assert node.engine.restarts == 1 and node.stats.rejected == 0


@pytest.fixture(scope='module')
def tilt_library(tmp_path_factory):
    """Save the default models observing a tilt pair upright, and a squat twin lying down."""
    from fhmm_ros.core.tilt import TILT_CHANNELS
    from fhmm_ros.library import MotionModel, save_library

    def with_tilt(m, label, tilt):
        hmm = m.model
        N = hmm.means_.shape[0]
        small = np.full((N, 2), 1e-4)
        tilted = type(hmm)(n_states=N, topology=hmm.topology)
        tilted.startprob_, tilted.transmat_ = hmm.startprob_, hmm.transmat_
        tilted.means_ = np.hstack([hmm.means_[:, :20], np.tile(tilt, (N, 1)), hmm.means_[:, 20:],
                                   np.zeros((N, 2))])
        tilted.covars_ = np.hstack([hmm.covars_[:, :20], small, hmm.covars_[:, 20:], small])
        return MotionModel(label, tilted, LIB.joint_names + TILT_CHANNELS, RATE,
                           provenance=m.provenance, features=m.features, emission=m.emission)
    models = [with_tilt(m, m.label, [0.0, 0.0]) for m in LIB]
    models.append(with_tilt(LIB['squat1Reps'], 'squatLying', [0.8, 0.0]))
    return str(save_library(tmp_path_factory.mktemp('tilt_lib'), models).path)


@pytest.mark.parametrize('tilt', ['auto', 'on', 'off'])
def test_body_tilt_channels_are_used_when_the_stream_has_them(ros, tilt_library, tilt):
    """The twins' joints are the same: only the tilt tells squatLying from squat1Reps."""
    from fhmm_ros.core.tilt import TILT_CHANNELS
    from fhmm_ros.nodes.recognizer import Recognizer
    names = list(LIB.joint_names) + list(TILT_CHANNELS)
    X = motion('squat1Reps')
    lying = np.hstack([X, np.tile([0.8, 0.0], (len(X), 1))])
    streams = {}
    for with_tilt in (True, False):
        node = Recognizer(parameter_overrides=[
            Parameter('models_dir', value=tilt_library), Parameter('body_tilt', value=tilt),
            Parameter('publish_rate_hz', value=0.0), Parameter('threshold', value=-1e6)])
        probe = Probe(node)
        try:
            if with_tilt:
                probe.stream(lying, names=names)
            else:
                probe.stream(X)
            assert probe.wait_for(lambda: node.stats.received == len(X))
            if tilt == 'on' and not with_tilt:
                assert node.stats.reasons['missing_joints'] == len(X) and not probe.labels
                continue
            assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
            used = with_tilt and tilt != 'off'
            assert node.library.observes_tilt == used
            streams[with_tilt] = np.mean(np.array(probe.labels[-30:]) == 'squatLying')
        finally:
            probe.close()
            node.destroy_node()
    if tilt != 'on':
        assert streams[False] == 0.0      # twins tie on the joints: the first, squat1Reps
    if tilt != 'off':
        assert streams[True] == 1.0       # the lying tilt decides


def imu_message(stamp_s, pitch, covariance0=0.0):
    """Return a sensor_msgs/Imu whose orientation is a pitch (rad) about y, orientation only."""
    from sensor_msgs.msg import Imu
    msg = Imu()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(round(stamp_s * 1e9)),
                                                            1_000_000_000)
    msg.orientation.y, msg.orientation.w = math.sin(pitch / 2), math.cos(pitch / 2)
    msg.orientation_covariance[0] = covariance0
    msg.angular_velocity_covariance[0] = msg.linear_acceleration_covariance[0] = -1.0
    return msg


@pytest.mark.parametrize('lying', [True, False])
def test_body_tilt_imu_takes_the_tilt_from_imu_messages_by_stamp(ros, tilt_library, lying):
    """joint_states without tilt channels; the Imu's pitch alone tells the twins apart."""
    from fhmm_ros.nodes.recognizer import Recognizer
    from sensor_msgs.msg import Imu
    node = Recognizer(parameter_overrides=[
        Parameter('models_dir', value=tilt_library), Parameter('body_tilt', value='imu'),
        Parameter('imu_max_age_s', value=0.02),
        Parameter('publish_rate_hz', value=0.0), Parameter('threshold', value=-1e6)])
    probe = Probe(node)
    imu = probe.node.create_publisher(Imu, 'imu', QoSProfile(depth=1000))
    pitch = -math.asin(0.8) if lying else 0.0      # up seen from the base: (0.8, 0) or (0, 0)
    X = motion('squat1Reps')
    try:
        assert node.library.observes_tilt
        probe.wait_for(lambda: imu.get_subscription_count() > 0)
        imu.publish(imu_message(0.5, pitch, covariance0=-1.0))   # no orientation: refused
        for k in range(len(X) + 1):              # at the model rate, half a frame early
            imu.publish(imu_message(1.0 + (k - 0.5) / RATE, pitch))
            probe.executor.spin_once(timeout_sec=0.002)
        assert probe.wait_for(lambda: node.imu_stats.received == len(X) + 2)
        assert node.imu_stats.reasons['imu_no_orientation'] == 1
        probe.stream(X)
        assert probe.wait_for(lambda: node.stats.received == len(X))
        assert node.stats.rejected == 0
        assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
        expected = 'squatLying' if lying else 'squat1Reps'
        assert set(probe.labels[-30:]) == {expected}
        # joint samples far from every Imu sample are refused, counted, and none is scored
        probe.stream(X[:10], start_s=100.0)
        assert probe.wait_for(lambda: node.stats.received == len(X) + 10)
        assert node.stats.reasons['no_imu'] == 10
        assert probe.wait_for(lambda: probe.diagnostics and any(
            kv.key == 'rejected.no_imu' and kv.value == '10'
            for kv in probe.diagnostics[-1].status[0].values))
        assert probe.diagnostic('imu_rejected.imu_no_orientation') == '1'
    finally:
        probe.close()
        node.destroy_node()


def test_joints_a_library_leaves_unscored_need_not_be_streamed(ros, tmp_path):
    """A record listing the head as unscored: the recognizer scores and needs the rest only."""
    from fhmm_ros.library import save_library
    from fhmm_ros.nodes.recognizer import Recognizer
    record = {**(LIB.records.get('recognition') or {}), 'unscored': ['head_pan', 'head_tilt']}
    folder = save_library(tmp_path / 'lib', list(LIB), records={'recognition': record}).path
    body = [i for i, n in enumerate(LIB.joint_names) if not n.startswith('head_')]
    X = motion('squat1Reps')
    node = Recognizer(parameter_overrides=[
        Parameter('models_dir', value=str(folder)), Parameter('publish_rate_hz', value=0.0),
        Parameter('threshold', value=-1e6)])
    probe = Probe(node)
    try:
        assert node.library.joint_names == tuple(LIB.joint_names[i] for i in body)
        probe.stream(X[:, body], names=[LIB.joint_names[i] for i in body])
        assert probe.wait_for(lambda: node.stats.received == len(X))
        assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
        assert node.stats.rejected == 0 and node.stats.accepted == len(X)
        assert probe.labels[-1] == 'squat1Reps'
    finally:
        probe.close()
        node.destroy_node()


@pytest.mark.parametrize('recognizer', [{'publish_rate_hz': 0.0, 'threshold': -1e6,
                                         'either_side': ['squat1Reps', 'lieDownFloor']}],
                         indirect=True)
def test_either_side_recognises_the_mirror_image_of_a_listed_class(recognizer):
    from fhmm_ros.mocap.sides import mirror_plan
    node, probe = recognizer
    assert node.library['squat1Reps'].states == 2 * LIB['squat1Reps'].states
    assert node.library['kickLFront1Reps'].states == LIB['kickLFront1Reps'].states
    source, sign = mirror_plan(LIB.joint_names, ROBOT)
    X = motion('squat1Reps')[:, source] * sign        # the squat led with the other side
    probe.stream(X)
    assert probe.wait_for(lambda: node.stats.received == len(X))
    assert probe.wait_for(lambda: len(probe.labels) >= len(X) - node.engine.min_frames)
    assert node.stats.rejected == 0 and probe.labels[-1] == 'squat1Reps'


def test_either_side_naming_no_model_stops_the_node_with_a_clear_error():
    proc = subprocess.run([sys.executable, '-m', 'fhmm_ros.nodes.recognizer', '--ros-args',
                           '-p', 'either_side:=[squatTypo]'], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1
    assert "no models labelled ['squatTypo']" in proc.stderr and 'Traceback' not in proc.stderr
