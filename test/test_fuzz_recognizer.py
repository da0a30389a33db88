"""
Property-based fuzzing of JointState into the recognizer node (hypothesis, derandomized).

Each example feeds a sequence of generated messages straight into
Recognizer._on_joint_state (the subscription callback, no executor): joint names shuffled,
missing, duplicated, unknown or arbitrary text; positions of the wrong length, NaN, inf, huge
or just over the limit; stamps going on, repeating, going back a little or far, jumping,
zero (time of receipt) or anywhere in builtin_interfaces/Time's range. An independent oracle
says what the node must do with each message. Then a clean motion follows, and what the node
publishes for it must equal, bit for bit, what a fresh node publishes for the same motion.
"""
import math
import time

from diagnostic_msgs.msg import DiagnosticStatus
from fhmm_ros.core.trajectory import generate, limits_for
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes import recognizer as recognizer_module
from hypothesis import event, given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from test_nodes_support import joint_state

pytestmark = pytest.mark.ros

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
NAMES = tuple(LIB.joint_names)
SCORED = tuple(LIB.recognition_view().joint_names)   # what the node needs and checks
LOWER, UPPER = limits_for(load_robot(), NAMES)
CLEAN = generate(LIB['squat1Reps'].model, LIB.rate_hz, NAMES, LOWER, UPPER).positions
CLEAN_S = (len(CLEAN) - 1) / LIB.rate_hz
GAP_S = 0.5          # the recognizer's defaults, passed explicitly
MAX_ABS = 20.0
START_S = 1000.0     # where the generated stamps begin
INT32 = (-2**31, 2**31 - 1)
UINT32_MAX = 2**32 - 1
FUZZ = settings(max_examples=100, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

# -- strategies -------------------------------------------------------------------------------
EXTRA = st.sampled_from(['gripper', 'head_tilt', 'r_finger', 'camera_pan'])
permuted = st.permutations(NAMES).map(list)
names_strategy = st.one_of(
    permuted, permuted, permuted,                                              # shuffled
    st.tuples(permuted, st.lists(EXTRA, max_size=3)).map(lambda t: t[0] + t[1]),  # + extras
    st.tuples(permuted, st.integers(0, len(NAMES) - 1)).map(              # one joint missing
        lambda t: t[0][:t[1]] + t[0][t[1] + 1:]),
    st.tuples(permuted, st.integers(0, len(NAMES) - 1)).map(              # one joint twice
        lambda t: t[0] + [t[0][t[1]]]),
    st.lists(st.one_of(st.sampled_from(NAMES), st.text(max_size=12)), max_size=24),
    st.just([]),
)
bad_value = st.one_of(st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308,
                                       MAX_ABS, -MAX_ABS, math.nextafter(MAX_ABS, math.inf)]),
                      st.floats(allow_nan=True, allow_infinity=True))
stamp_strategy = st.one_of(
    st.tuples(st.just('next'), st.floats(1e-4, 0.2)),        # the usual
    st.tuples(st.just('same'), st.just(0.0)),
    st.tuples(st.just('back'), st.floats(0.0, GAP_S)),        # refused
    st.tuples(st.just('far_back'), st.floats(GAP_S + 0.01, 1e4)),   # the source restarted
    st.tuples(st.just('jump'), st.floats(GAP_S + 0.01, 1e5)),   # a gap
    st.tuples(st.just('zero'), st.just(0.0)),                 # time of receipt
    st.tuples(st.just('raw'), st.tuples(st.integers(*INT32), st.integers(0, UINT32_MAX))),
)


@st.composite
def message_specs(draw):
    """Return (names, positions, stamp spec) of one JointState."""
    names = draw(names_strategy)
    frame = CLEAN[draw(st.integers(0, len(CLEAN) - 1))]
    by_name = dict(zip(NAMES, frame))
    positions = [float(by_name.get(n, 0.5)) for n in names]
    corrupt = draw(st.sampled_from([0, 0, 0, 0, 1, 2]))
    for _ in range(corrupt if positions else 0):                     # corrupt a few values
        positions[draw(st.integers(0, len(positions) - 1))] = draw(bad_value)
    resize = draw(st.sampled_from([0] * 12 + [-1, 1, 5]))            # mostly the right length
    if resize < 0:
        positions = positions[:resize]
    elif resize:
        positions = positions + [0.0] * resize
    return names, positions, draw(stamp_strategy)


@st.composite
def valid_specs(draw):
    """Return (names, positions, stamp spec) of a valid message, mostly stamped 1..50 ms on."""
    names = draw(permuted)
    by_name = dict(zip(NAMES, CLEAN[draw(st.integers(0, len(CLEAN) - 1))]))
    on_time = st.tuples(st.just('next'), st.floats(1e-3, 0.05))
    stamp = draw(st.one_of(on_time, on_time, on_time, stamp_strategy))
    return names, [float(by_name[n]) for n in names], stamp


# Mostly valid traffic with garbage mixed in, as from a flaky driver.
streams = st.lists(st.one_of(valid_specs(), message_specs()), min_size=1, max_size=120)


# -- the oracle -------------------------------------------------------------------------------
def to_sec_nsec(stamp_s):
    """Return (sec, nanosec) of a stamp in seconds, clamped into builtin_interfaces/Time."""
    ns = int(round(stamp_s * 1e9))
    sec, nsec = divmod(ns, 1_000_000_000)
    return min(max(sec, INT32[0]), INT32[1]), nsec


def resolve_stamp(spec, cursor):
    """Return ((sec, nanosec), new cursor) for a stamp spec relative to the cursor (s)."""
    kind, value = spec
    if kind == 'raw':
        return value, cursor
    if kind == 'zero':
        return (0, 0), cursor
    step = {'next': value, 'same': 0.0, 'back': -value, 'far_back': -value,
            'jump': value}[kind]
    cursor = min(max(cursor + step, 1.0), 2e9)
    return to_sec_nsec(cursor), cursor


def expected_outcome(names, positions, sec_nsec, last, now_range):
    """Return the reason the node must refuse the message for, None if accepted, '?' if either."""
    if len(positions) != len(names):
        return 'length_mismatch'
    if len(set(names)) != len(names):
        return 'duplicate_names'
    if not set(SCORED) <= set(names):
        return 'missing_joints'
    y = np.array([positions[names.index(n)] for n in SCORED])
    if not np.all(np.isfinite(y)):
        return 'non_finite'
    if np.any(np.abs(y) > MAX_ABS):
        return 'out_of_range'
    if last is None:
        return None
    sec, nsec = sec_nsec
    if sec == 0 and nsec == 0:              # stamped on receipt: somewhere in now_range
        early, late = now_range
        refused = [not s > last and last - s <= GAP_S for s in (early, late)]
        return 'stamp_not_increasing' if all(refused) else None if not any(refused) else '?'
    stamp = sec + nsec * 1e-9
    return 'stamp_not_increasing' if not stamp > last and last - stamp <= GAP_S else None


# -- the node ---------------------------------------------------------------------------------
class Recorder:
    """Stand-in publisher: keeps what the node publishes."""

    def __init__(self):
        self.messages = []

    def publish(self, msg):
        self.messages.append(msg)


@pytest.fixture(scope='module')
def ros():
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # pytest keeps ^C/TERM
    yield
    rclpy.shutdown()


def make_node(mode):
    """Return a Recognizer (default library loaded once) whose outputs are recorded."""
    rclpy.logging.set_logger_level('recognizer', rclpy.logging.LoggingSeverity.FATAL)
    original = recognizer_module.load_library
    recognizer_module.load_library = lambda path=None: LIB
    try:
        node = recognizer_module.Recognizer(parameter_overrides=[
            Parameter('mode', value=mode), Parameter('publish_rate_hz', value=0.0),
            Parameter('gap_s', value=GAP_S), Parameter('max_abs_position', value=MAX_ABS)])
    finally:
        recognizer_module.load_library = original
    node.pub_scores, node.pub_label, node.pub_diag = Recorder(), Recorder(), Recorder()
    return node


def results(node, since=0):
    """Return [(label, log-likelihoods, posterior, stamp s)] published from index `since`."""
    scores = node.pub_scores.messages[since:]
    labels = node.pub_label.messages[since:]
    assert len(scores) == len(labels)
    return [(lab.data, np.array(s.position), np.array(s.velocity),
             s.header.stamp.sec + s.header.stamp.nanosec * 1e-9)
            for s, lab in zip(scores, labels)]


def play_clean(node, start_s):
    """Feed the clean motion at the model rate from start_s; end the segment; return outputs."""
    since = len(node.pub_scores.messages)
    for k, y in enumerate(CLEAN):
        node._on_joint_state(joint_state(NAMES, y, start_s + k / LIB.rate_hz))
    node._end_segment()
    return [r for r in results(node, since) if start_s - 1e-6 <= r[3] <= start_s + CLEAN_S + 1e-6]


REFERENCE = {}


def reference(mode):
    """Return what a fresh node publishes for the clean motion (computed once per mode)."""
    if mode not in REFERENCE:
        node = make_node(mode)
        REFERENCE[mode] = play_clean(node, 10.0)
        node.destroy_node()
        assert REFERENCE[mode], 'the clean motion must produce results'
    return REFERENCE[mode]


def clean_start(last):
    """Return a start stamp at least gap_s away from the last accepted one, either way."""
    if last is None or last < 0 or last > 100:
        return 10.0
    return last + 50.0


def check_fuzzed_stream(mode, specs):
    ref = reference(mode)
    node = make_node(mode)
    try:
        expected = dict.fromkeys(recognizer_module.REASONS, 0)
        accepted, last, cursor = 0, None, START_S
        for names, positions, stamp_spec in specs:
            sec_nsec, cursor = resolve_stamp(stamp_spec, cursor)
            msg = joint_state(names, positions)
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec_nsec
            early = time.time()
            before = node.stats.accepted
            node._on_joint_state(msg)                   # must never raise
            outcome = expected_outcome(names, positions, sec_nsec, last, (early, time.time()))
            took = node.stats.accepted - before
            event(f'outcome: {outcome or "accepted"}')      # --hypothesis-show-statistics
            if outcome == '?':
                outcome = None if took else 'stamp_not_increasing'
            if outcome is None:
                assert took == 1, (names, positions, sec_nsec, last)
                accepted += 1
                last = node.engine._last_stamp
            else:
                assert took == 0, (outcome, names, positions, sec_nsec, last)
                expected[outcome] += 1
        assert node.stats.reasons == expected
        assert node.stats.reasons['internal_error'] == 0
        assert node.stats.accepted == accepted and node.stats.received == len(specs)
        assert len(node._columns) <= 65, 'the names cache is bounded'
        for label, log_p, posterior, _ in results(node):   # whatever garbage got through
            assert label in LIB or label == 'unknown'
            assert np.all(np.isfinite(log_p)) and posterior.sum() == pytest.approx(1.0)

        node._publish_diagnostics()                     # every refusal visible by reason
        status = node.pub_diag.messages[-1].status[0]
        values = {kv.key: kv.value for kv in status.values}
        for reason, count in expected.items():
            assert values[f'rejected.{reason}'] == str(count), reason
        assert values['messages_received'] == str(len(specs))
        assert values['messages_rejected'] == str(sum(expected.values()))
        warned = status.level == DiagnosticStatus.WARN
        assert warned == (sum(expected.values()) > 0), 'WARN after refusals'

        after = play_clean(node, clean_start(last))     # a valid stream after the garbage
        assert [r[0] for r in after] == [r[0] for r in ref]
        for (_, log_p, post, stamp), (_, ref_log_p, ref_post, ref_stamp) in zip(after, ref):
            np.testing.assert_array_equal(log_p, ref_log_p)
            np.testing.assert_array_equal(post, ref_post)
        assert node.stats.reasons['internal_error'] == 0
    finally:
        node.destroy_node()


@FUZZ
@given(specs=streams)
def test_window_mode_survives_any_joint_state_stream(ros, specs):
    check_fuzzed_stream('window', specs)


@FUZZ
@given(specs=streams)
def test_segment_mode_survives_any_joint_state_stream(ros, specs):
    check_fuzzed_stream('segment', specs)


def test_a_burst_of_thousands_of_mixed_messages_keeps_the_node_bounded(ros):
    rng = np.random.default_rng(0)
    node = make_node('window')
    try:
        n, good = 5000, 0
        for k in range(n):
            y, names = list(CLEAN[k % len(CLEAN)]), list(NAMES)
            kind = rng.integers(4)
            if kind == 1:                          # a joint the node scores
                y[NAMES.index(SCORED[rng.integers(len(SCORED))])] = math.nan
            elif kind == 2:                        # a new valid name list every time
                order = rng.permutation(len(NAMES))
                names = [NAMES[i] for i in order] + [f'extra_{k}']
                y = [y[i] for i in order] + [0.0]
            elif kind == 3:
                names = [f'joint_{rng.integers(1_000_000)}' for _ in NAMES]
            good += kind in (0, 2)
            node._on_joint_state(joint_state(names, y, START_S + k * 1e-3))   # 1 kHz stamps
        assert node.stats.accepted == good
        assert node.stats.reasons['non_finite'] + node.stats.reasons['missing_joints'] == n - good
        assert len(node._columns) <= 65 and len(node._latency) <= 10_000
        assert node.engine.frames_scored == pytest.approx(n * 1e-3 * LIB.rate_hz, abs=2)
        assert len(node.pub_scores.messages) <= node.engine.frames_scored
    finally:
        node.destroy_node()
