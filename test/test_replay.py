"""
The replay tool against a real rclpy subscriber: every message, in order, at recorded pace.

Timing is judged on the median inter-arrival time and on the total span, both within 20% of
the bag's. Single gaps are not: on a loaded 2-core machine one callback can be late by tens of
milliseconds, and the player schedules every message against the start time, so one late
message does not delay the next; median and span measure exactly that schedule.
"""
import os
import signal
import subprocess
import sys
import threading
import time

from fhmm_ros.mocap import load_bag, load_robot, Motion
from fhmm_ros.mocap.bag import JOINT_TOPIC, JOINT_TYPE, LABEL_TOPIC, typestore, write_bag
import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import Reader, Writer
from sensor_msgs.msg import JointState
from std_msgs.msg import String

pytestmark = pytest.mark.ros


def _motion(label, frames, seed):
    t = np.arange(frames)[:, None] / 30.0
    phase = np.random.default_rng(seed).uniform(0, 6, size=20)
    return Motion(joint_names=load_robot().joint_names, positions=np.sin(t + phase), rate=30.0,
                  label=label)


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('replay') / 'bag'
    motions = [_motion('wave', 40, 1), _motion('bow', 35, 2)]
    write_bag(motions, path)
    with Reader(path) as reader:
        recorded = [(c.topic, ns, bytes(raw)) for c, ns, raw in reader.messages()]
    return path, recorded, np.concatenate([m.positions for m in motions])


class Listener:
    """Raw subscriptions in their own rclpy context, spun in a thread; arrival times kept."""

    def __init__(self, topics):
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('replay_listener', context=self.context)
        self.received = {t: [] for t in topics}
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        types = {JOINT_TOPIC: JointState, LABEL_TOPIC: String}
        for topic in topics:
            self.node.create_subscription(types[topic], topic, self._keep(topic), qos, raw=True)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _keep(self, topic):
        return lambda data: self.received[topic].append((time.monotonic(), bytes(data)))

    def wait_for(self, topic, count, timeout):
        deadline = time.monotonic() + timeout
        while len(self.received[topic]) < count and time.monotonic() < deadline:
            time.sleep(0.02)
        return len(self.received[topic])

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        self.thread.join(timeout=5)


@pytest.fixture
def listener():
    made = []

    def make(topics=(JOINT_TOPIC, LABEL_TOPIC)):
        made.append(Listener(topics))
        return made[-1]
    yield make
    for item in made:
        item.close()


def replay(path, *args):
    """Start the replay tool in its own process group (so signals reach it)."""
    return subprocess.Popen([sys.executable, '-m', 'fhmm_ros.tools.replay', str(path), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env=dict(os.environ))


def finish(proc, timeout=20):
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f'replay did not finish in {timeout} s:\n{err}')
    return proc.returncode, out, err


def unpadded(received, stored):
    """Check each received payload is the stored CDR plus DDS alignment padding (zeros)."""
    return len(received) == len(stored) and all(
        got[:len(raw)] == raw and len(got) - len(raw) < 4 and not any(got[len(raw):])
        for (_, got), raw in zip(received, stored))


def test_subscriber_gets_every_message_in_order_at_the_recorded_pace(bag, listener, tmp_path):
    path, recorded, positions = bag
    joints = [(ns, raw) for topic, ns, raw in recorded if topic == JOINT_TOPIC]
    labels = [raw for topic, _, raw in recorded if topic == LABEL_TOPIC]
    sub = listener()
    proc = replay(path, '--wait-subscribers', '1', '--wait-timeout', '20')
    got = sub.wait_for(JOINT_TOPIC, len(joints), timeout=40)
    code, _, err = finish(proc)
    assert code == 0, err
    assert got == len(joints)
    assert unpadded(sub.received[JOINT_TOPIC], [raw for _, raw in joints])
    assert unpadded(sub.received[LABEL_TOPIC], labels)
    arrivals = np.array([t for t, _ in sub.received[JOINT_TOPIC]])
    stamps = np.array([ns for ns, _ in joints]) / 1e9
    median_gap, recorded_gap = np.median(np.diff(arrivals)), np.median(np.diff(stamps))
    span, recorded_span = arrivals[-1] - arrivals[0], stamps[-1] - stamps[0]
    print(f'\nmedian gap {median_gap * 1e3:.2f} ms (bag {recorded_gap * 1e3:.2f} ms), '
          f'span {span:.3f} s (bag {recorded_span:.3f} s), '
          f'gaps within 20%: {np.mean(np.abs(np.diff(arrivals) / recorded_gap - 1) < 0.2):.0%}')
    assert median_gap == pytest.approx(recorded_gap, rel=0.2)
    assert span == pytest.approx(recorded_span, rel=0.2)
    # what a raw subscriber records (arrival times as bag times) loads back to the same motion
    with Writer(tmp_path / 'recorded', version=9) as writer:
        conn = writer.add_connection(JOINT_TOPIC, JOINT_TYPE, typestore=typestore())
        for arrival, raw in sub.received[JOINT_TOPIC]:
            writer.write(conn, int(arrival * 1e9), raw)
    (motion,) = load_bag(tmp_path / 'recorded')
    np.testing.assert_array_equal(motion.positions, positions)


def test_rate_scale_and_topic_filter(bag, listener):
    path, recorded, _ = bag
    joints = [ns for topic, ns, _ in recorded if topic == JOINT_TOPIC]
    sub = listener()
    proc = replay(path, '--rate-scale', '2', '--topics', JOINT_TOPIC, '--wait-subscribers', '1')
    got = sub.wait_for(JOINT_TOPIC, len(joints), timeout=40)
    code, _, err = finish(proc)
    assert code == 0 and got == len(joints), err
    assert sub.received[LABEL_TOPIC] == []
    arrivals = [t for t, _ in sub.received[JOINT_TOPIC]]
    span = (joints[-1] - joints[0]) / 1e9
    assert arrivals[-1] - arrivals[0] == pytest.approx(span / 2, rel=0.2)


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_looping_replay_stops_cleanly_on_a_signal(bag, listener, sig):
    path, _, _ = bag
    sub = listener()
    proc = replay(path, '--loop', '--wait-subscribers', '1')
    assert sub.wait_for(JOINT_TOPIC, 5, timeout=30) >= 5
    os.killpg(proc.pid, sig)
    code, _, err = finish(proc, timeout=10)
    assert code == 0, err
    assert 'Traceback' not in err


def test_missing_bag_is_a_clear_error_without_traceback(tmp_path):
    code, _, err = finish(replay(tmp_path / 'nope'))
    assert code == 1 and 'replay: error' in err and 'no such bag' in err
    assert 'Traceback' not in err


def test_wait_subscribers_is_one_count_or_a_count_per_topic():
    from fhmm_ros.tools.replay import wait_counts
    assert wait_counts(['2']) == 2
    assert wait_counts(['/joint_states=2', '/ground_truth/label=1']) == {
        '/joint_states': 2, '/ground_truth/label': 1}
    for bad in (['x'], ['/joint_states=-1'], ['=3'], ['1', '2']):
        with pytest.raises(Exception):
            wait_counts(bad)


def test_waiting_per_topic_holds_the_start_for_the_topic_named(bag, listener):
    path, recorded, _ = bag
    labels = [raw for topic, _, raw in recorded if topic == LABEL_TOPIC]
    sub = listener((LABEL_TOPIC,))   # no joint_states subscriber: that topic is not waited for
    proc = replay(path, '--wait-subscribers', f'{LABEL_TOPIC}=1', '--wait-timeout', '20')
    got = sub.wait_for(LABEL_TOPIC, len(labels), timeout=40)
    code, _, err = finish(proc)
    assert code == 0, err
    assert got == len(labels) and unpadded(sub.received[LABEL_TOPIC], labels)
    assert 'without enough subscribers' not in err


def test_waiting_for_a_topic_the_bag_lacks_is_a_clear_error(bag):
    path, _, _ = bag
    code, _, err = finish(replay(path, '--wait-subscribers', '/nope=1'))
    assert code == 1 and "topics ['/nope']" in err and 'Traceback' not in err
