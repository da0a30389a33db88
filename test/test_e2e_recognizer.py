"""
End to end: held-out HDM05 takes replayed from a rosbag2 into the colcon-installed nodes.

A small library is trained on a few takes per class; other takes of the same classes, with
1 s gaps between them, are written to a bag and replayed (faster than real time; the nodes
go by stamps) into the installed recognizer in window and segment mode. Labels recorded from
the topics are compared with the truth the bag records. The same takes back to back (one
continuous stream) in segment mode with label and with switching boundaries: the node cuts
and labels as the engine does offline. Also: killing and restarting the recognizer
mid-replay, signals, and the installed generator's output.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

from fhmm_ros.core.trajectory import limits_for
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_motion, load_robot
from fhmm_ros.mocap.bag import joint_state_bytes, label_bytes, typestore
from fhmm_ros.tools import train
import numpy as np
import pytest
from test_nodes_support import check_trajectory, seconds

pytestmark = [pytest.mark.ros, pytest.mark.slow]

TRAIN_TAKES = 6         # exemplars per class in the test library
ITERATIONS = 20         # EM iterations of the test library
THRESHOLD = -100.0      # the recognizer's default, passed explicitly
TEST_TAKES = 2          # held-out takes per class replayed
GAP_S = 1.0             # silence between takes in the bag
SPEED = 4.0             # replay speed-up
RESULTS = {}


# -- data -------------------------------------------------------------------------------------
def write_gapped_bag(motions, path, gap_s=GAP_S, start_ns=1_000_000_000):
    """Write Motions to a bag with gap_s of silence between them; return the truth records."""
    from rosbags.rosbag2 import Writer
    records, t0 = [], start_ns
    with Writer(path, version=9) as writer:
        joints = writer.add_connection('/joint_states', 'sensor_msgs/msg/JointState',
                                       typestore=typestore())
        labels = writer.add_connection('/ground_truth/label', 'std_msgs/msg/String',
                                       typestore=typestore())
        for m in motions:
            stamps = t0 + np.rint(np.arange(len(m)) * 1e9 / m.rate).astype(np.int64)
            writer.write(labels, int(stamps[0]), label_bytes(m.label))
            zero = np.zeros(len(m.joint_names))
            for ns, q in zip(stamps, m.positions):
                writer.write(joints, int(ns), joint_state_bytes(int(ns), m.joint_names, q, zero))
            records.append({'label': m.label, 'start': stamps[0] * 1e-9,
                            'end': stamps[-1] * 1e-9, 'source': str(m.source),
                            'positions': m.positions})
            t0 = int(stamps[-1] + gap_s * 1e9)
    return records


def truth_at(records, stamp):
    """Return the label of the take whose frames span stamp, or None between takes."""
    for r in records:
        if r['start'] - 1e-6 <= stamp <= r['end'] + 1e-6:
            return r['label']
    return None


@pytest.fixture(scope='module')
def held_out(hdm05_root, tmp_path_factory):
    """Train a library on TRAIN_TAKES takes per class; bag TEST_TAKES other takes per class."""
    tmp = tmp_path_factory.mktemp('e2e')
    t0 = time.perf_counter()
    data = {k: [(train.take_name(m), m) for m in v]
            for k, v in train.dataset_motions(hdm05_root, 30.0).items()}
    lib = train.train_library(data, tmp / 'lib', iterations=ITERATIONS, exemplars=TRAIN_TAKES,
                              seed=0, progress=False, data_name='hdm05 (test subset)',
                              short_takes='skip')
    RESULTS['test_library_s'] = round(time.perf_counter() - t0, 1)
    rng = np.random.default_rng(0)
    motions = []
    for m in lib:
        used = set(m.provenance['takes'])
        rest = [t for t in sorted((hdm05_root / m.label).glob('*.amc')) if t.name not in used]
        assert len(rest) >= TEST_TAKES
        for take in (rest[0], rest[-1])[:TEST_TAKES]:
            motions.append(load_motion(take, rate=30.0))
    motions = [motions[i] for i in rng.permutation(len(motions))]
    records = write_gapped_bag(motions, tmp / 'held_out_bag')
    return tmp / 'lib', tmp / 'held_out_bag', records


# -- processes --------------------------------------------------------------------------------
def start(install, executable, args, log):
    """Start an installed executable the way `ros2 run` does, in its own process group."""
    exe = install / 'fhmm_ros' / 'lib' / 'fhmm_ros' / executable
    script = f'source {install}/setup.bash && exec {exe} ' + ' '.join(args)
    out = open(log, 'w')
    return subprocess.Popen(['bash', '-c', script], stdout=out, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(proc, sig=signal.SIGINT, timeout=15.0):
    """Signal a process group and return the exit status."""
    os.killpg(proc.pid, sig)
    return proc.wait(timeout=timeout)


def replay(bag, speed, subscribers, log):
    return subprocess.Popen([sys.executable, '-m', 'fhmm_ros.tools.replay', str(bag),
                             '--rate-scale', str(speed), '--topics', '/joint_states',
                             '--wait-subscribers', str(subscribers), '--wait-timeout', '30'],
                            stdout=open(log, 'w'), stderr=subprocess.STDOUT,
                            start_new_session=True)


class Recorder:
    """Record the nodes' outputs (label strings, stamped likelihoods) with arrival times."""

    def __init__(self, names):
        from diagnostic_msgs.msg import DiagnosticArray
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # pytest keeps ^C/TERM
        self.node = rclpy.create_node('e2e_recorder')
        self.labels = {n: [] for n in names}
        self.scores = {n: [] for n in names}
        self.subs = []
        for n in names:
            self.subs.append(self.node.create_subscription(
                String, f'/{n}/label',
                lambda m, n=n: self.labels[n].append((time.monotonic(), m.data)), 1000))
            self.subs.append(self.node.create_subscription(
                JointState, f'/{n}/log_likelihoods',
                lambda m, n=n: self.scores[n].append(m), 1000))
        self.trajectories, self.diagnostics = [], {}
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 100)
        self.node.create_subscription(JointTrajectory, '/joint_trajectory',
                                      self.trajectories.append, 10)
        self.command = self.node.create_publisher(String, '/generator/command', 10)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        try:
            self.executor.spin()
        except Exception:
            pass

    def _on_diagnostics(self, msg):
        for status in msg.status:
            self.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    def wait(self, condition, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if condition():
                return True
            time.sleep(0.02)
        return condition()

    def connected(self):
        return all(s.get_publisher_count() > 0 for s in self.subs)

    def close(self):
        import rclpy
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()


def labelled(scores, threshold=THRESHOLD):
    """Return [(stamp, label)] of likelihood messages (label as the recognizer decides it)."""
    out = []
    for m in scores:
        best = int(np.argmax(m.position))
        out.append((seconds(m.header.stamp),
                    m.name[best] if m.position[best] >= threshold else 'unknown'))
    return out


def assert_clean_exit(rc, log):
    text = pathlib.Path(log).read_text()
    assert rc == 0, text[-2000:]
    assert 'Traceback' not in text, text[-2000:]


# -- tests ------------------------------------------------------------------------------------
def test_colcon_install_carries_the_default_library(colcon_install):
    found = list(colcon_install.glob('fhmm_ros/lib/python3*/site-packages/fhmm_ros/models/'
                                     'default/index.yaml'))
    assert found, 'default library not installed'
    lib = load_library(found[0].parent)
    assert len(lib) == 11 and 'CC BY-SA 3.0' in lib.attribution


def test_replay_into_installed_recognizer_in_both_modes(colcon_install, held_out, tmp_path):
    lib_dir, bag, records = held_out
    labels = load_library(lib_dir).labels
    recorder = Recorder(['recognizer', 'segment_recognizer'])
    common = [f'-p models_dir:={lib_dir}', '-p gap_s:=0.5', f'-p threshold:={THRESHOLD}']
    window = start(colcon_install, 'recognizer',
                   ['--ros-args', *common, '-p publish_rate_hz:=0.0'], tmp_path / 'window.log')
    segment = start(colcon_install, 'recognizer',
                    ['--ros-args', '-r', '__node:=segment_recognizer', *common,
                     '-p mode:=segment'], tmp_path / 'segment.log')
    try:
        assert recorder.wait(recorder.connected, 30.0), 'recognizers did not come up'
        t0 = time.perf_counter()
        player = replay(bag, SPEED, 2, tmp_path / 'replay.log')
        assert player.wait(timeout=120) == 0, (tmp_path / 'replay.log').read_text()
        recorder.wait(lambda: len(recorder.labels['segment_recognizer']) >= len(records), 5.0)
        RESULTS['replay_s'] = round(time.perf_counter() - t0, 1)
        sent = sum(len(r['positions']) for r in records)
        name = '/recognizer: recognition'
        recorder.wait(lambda: recorder.diagnostics.get(name, {}).get('messages_received')
                      == str(sent), 3.0)
        RESULTS['window_node_received'] = f'{recorder.diagnostics[name]["messages_received"]}' \
                                          f'/{sent}'
        rc_window, rc_segment = stop(window), stop(segment)
    finally:
        for proc in (window, segment):
            if proc.poll() is None:
                stop(proc, signal.SIGKILL)
        recorder.close()
    assert_clean_exit(rc_window, tmp_path / 'window.log')
    assert_clean_exit(rc_segment, tmp_path / 'segment.log')

    # segment mode: one result per take, stamped with the take's last frame
    segments = labelled(recorder.scores['segment_recognizer'])
    seg_labels = [x for _, x in recorder.labels['segment_recognizer']]
    assert [x for _, x in segments] == seg_labels, 'label topic disagrees with likelihoods'
    assert len(segments) == len(records)
    right = [truth_at(records, s) == x for s, x in segments]
    segment_accuracy = float(np.mean(right))
    lib = load_library(lib_dir)   # oracle: batch classification of each whole take
    offline = [lib.classify(r['positions']) for r in sorted(records, key=lambda r: r['start'])]
    offline = [x if scores[x] >= THRESHOLD else 'unknown' for x, scores in offline]
    agree = float(np.mean([a == b for a, b in zip(offline, seg_labels)]))

    # window mode: one result per frame once min_duration_s is scored
    frames = labelled(recorder.scores['recognizer'])
    win_labels = [x for _, x in recorder.labels['recognizer']]
    assert [x for _, x in frames] == win_labels, 'label topic disagrees with likelihoods'
    truth = [truth_at(records, s) for s, _ in frames]
    assert None not in truth
    window_accuracy = float(np.mean([t == x for t, (_, x) in zip(truth, frames)]))
    for m in recorder.scores['recognizer'][:1] + recorder.scores['segment_recognizer'][:1]:
        assert list(m.name) == labels
    RESULTS.update({'takes': len(records), 'segment_accuracy': round(segment_accuracy, 3),
                    'segment_agrees_with_batch_classify': round(agree, 3),
                    'window_results': len(frames),
                    'window_frame_accuracy': round(window_accuracy, 3)})
    print('\nE2E', json.dumps(RESULTS))
    assert agree >= 0.9, RESULTS
    assert segment_accuracy >= 0.7, RESULTS
    assert window_accuracy >= 0.6, RESULTS


@pytest.mark.parametrize('boundaries', ['labels', 'switching'])
def test_a_continuous_bag_is_cut_exactly_as_the_engine_cuts_it(
        colcon_install, held_out, tmp_path, boundaries):
    """
    mocap2bag's back-to-back bag into segment mode with automatic boundaries: node == engine.

    Switching boundaries run with a library record that merges short segments (merge_s,
    merge_nats), so the node also hands out segments held back and the second of two closed
    at once as the engine does.
    """
    import shutil
    from fhmm_ros.mocap import Motion
    from fhmm_ros.mocap.bag import write_bag
    from fhmm_ros.core.engine import CONTINUOUS_DEFAULTS, RECORD, StreamRecognizer
    from fhmm_ros.library.storage import add_models
    lib_dir, _, records = held_out
    if boundaries == 'switching':
        lib_dir = shutil.copytree(lib_dir, tmp_path / 'merging')
        add_models(lib_dir, [], records={RECORD: {'segment_switching': {
            **CONTINUOUS_DEFAULTS, 'merge_s': 3.0, 'merge_nats': 8.0}}})
    names = load_robot().joint_names
    motions = [Motion(joint_names=names, positions=r['positions'], rate=30.0, label=r['label'])
               for r in sorted(records, key=lambda r: r['start'])]
    bag = tmp_path / 'continuous'
    stored = write_bag(motions, bag)
    lib = load_library(lib_dir)
    engine = StreamRecognizer(lib, mode='segment', window_s=1.0, gap_s=0.5,
                              boundaries=boundaries, threshold=THRESHOLD)
    expected, held = [], 0
    for k, y in enumerate(np.concatenate([m.positions for m in motions])):
        closed = engine.push(stored[0]['start_ns'] * 1e-9 + k / 30.0, y)
        if closed is not None:
            expected.append((closed.stamp, closed.label))
        held += engine.holding
    closed = engine.end_segment()
    while closed is not None:
        expected.append((closed.stamp, closed.label))
        closed = engine.pop_closed()
    assert len(expected) > len({r['label'] for r in records}) // 2, 'engine did not cut'
    assert (held > 0) == (boundaries == 'switching'), 'a short segment was held (merging)'
    recorder = Recorder(['recognizer'])
    node = start(colcon_install, 'recognizer',
                 ['--ros-args', f'-p models_dir:={lib_dir}', '-p mode:=segment',
                  f'-p boundaries:={boundaries}', '-p window_s:=1.0', '-p gap_s:=0.5',
                  f'-p threshold:={THRESHOLD}', '-p qos.reliability:=reliable'],
                 tmp_path / 'node.log')
    try:
        assert recorder.wait(recorder.connected, 30.0), 'recognizer did not come up'
        player = replay(bag, SPEED, 1, tmp_path / 'replay.log')
        assert player.wait(timeout=120) == 0, (tmp_path / 'replay.log').read_text()
        got = recorder.labels['recognizer']
        assert recorder.wait(lambda: len(got) >= len(expected), 10.0), (got, expected)
        rc = stop(node)
    finally:
        if node.poll() is None:
            stop(node, signal.SIGKILL)
        recorder.close()
    assert_clean_exit(rc, tmp_path / 'node.log')
    published = [(seconds(m.header.stamp), x) for m, (_, x) in
                 zip(recorder.scores['recognizer'], recorder.labels['recognizer'])]
    assert [x for _, x in published] == [x for _, x in expected]
    np.testing.assert_allclose([t for t, _ in published], [t for t, _ in expected], atol=1e-6)
    RESULTS.update({f'continuous_segments_{boundaries}': len(published),
                    'continuous_takes': len(stored)})
    print('\nE2E continuous', json.dumps(RESULTS))
    assert 'segment ' in (tmp_path / 'node.log').read_text(), 'no INFO line per segment'


def test_recognizer_killed_and_restarted_mid_replay_resumes(colcon_install, held_out, tmp_path):
    lib_dir, bag, records = held_out
    recorder = Recorder(['recognizer'])
    args = ['--ros-args', f'-p models_dir:={lib_dir}', '-p publish_rate_hz:=0.0',
            f'-p threshold:={THRESHOLD}']
    first = start(colcon_install, 'recognizer', args, tmp_path / 'first.log')
    second = None
    try:
        assert recorder.wait(recorder.connected, 30.0)
        player = replay(bag, SPEED, 1, tmp_path / 'replay.log')
        got = recorder.labels['recognizer']
        assert recorder.wait(lambda: len(got) >= 60, 30.0), 'no labels before the kill'
        assert stop(first, signal.SIGKILL) == -signal.SIGKILL
        killed_at = time.monotonic()
        time.sleep(0.5)
        before = len(got)
        time.sleep(0.5)
        assert len(got) == before, 'labels kept coming from a killed recognizer'
        second = start(colcon_install, 'recognizer', args, tmp_path / 'second.log')
        assert recorder.wait(lambda: len(got) > before + 30, 30.0), 'no labels after restart'
        assert player.poll() is None, 'replay ended before the restarted node published'
        RESULTS['restart_to_first_label_s'] = round(
            next(t for t, _ in got[before:]) - killed_at - 1.0, 2)
        recorder.wait(lambda: len(got) > before + 150 or player.poll() is not None, 30.0)
        if player.poll() is None:
            assert stop(player, signal.SIGINT) == 0      # enough seen: stop the replay early
        scores = labelled(recorder.scores['recognizer'][before:])
        after = [truth_at(records, s) == x for s, x in scores]
        # Which takes play after the restart depends on timing (on held-out takes the window
        # accuracy is ~70 % overall but 58-80 % over such stretches); chance is 1/11. A node
        # that resumed with a broken state would be near chance; under load the stretch
        # after the restart was seen at 37 %, so the bound is well above chance and below that.
        assert np.mean(after) >= 0.25, f'{np.mean(after):.1%} right after the restart'
        RESULTS['window_accuracy_after_restart'] = round(float(np.mean(after)), 3)
        print('\nE2E restart', json.dumps(RESULTS))
        rc = stop(second, signal.SIGTERM)
    finally:
        for proc in (first, second):
            if proc is not None and proc.poll() is None:
                stop(proc, signal.SIGKILL)
        recorder.close()
    assert_clean_exit(rc, tmp_path / 'second.log')


def test_installed_generator_output_is_valid_for_a_controller(colcon_install, tmp_path):
    from std_msgs.msg import String
    recorder = Recorder([])
    generator = start(colcon_install, 'generator', ['--ros-args', '-p', 'max_velocity:=6.0'],
                      tmp_path / 'generator.log')
    lib = load_library().without_tilt()
    lower, upper = limits_for(load_robot(), lib.joint_names)
    try:
        assert recorder.wait(lambda: recorder.command.get_subscription_count() > 0, 30.0)
        for label in ('squat1Reps', 'no_such_motion', 'kickLFront1Reps'):
            recorder.command.publish(String(data=label))
        assert recorder.wait(lambda: len(recorder.trajectories) >= 2, 10.0)
        time.sleep(0.3)
        assert len(recorder.trajectories) == 2
        for msg, label in zip(recorder.trajectories, ('squat1Reps', 'kickLFront1Reps')):
            positions = check_trajectory(msg, lib.joint_names, lower, upper, max_velocity=6.0,
                                         rate_hz=lib.rate_hz)
            assert lib.classify(positions)[0] == label
        rc = stop(generator, signal.SIGINT)
    finally:
        if generator.poll() is None:
            stop(generator, signal.SIGKILL)
        recorder.close()
    assert_clean_exit(rc, tmp_path / 'generator.log')
    log = (tmp_path / 'generator.log').read_text()
    assert "unknown motion 'no_such_motion'; known motions: depositFloorR" in log
