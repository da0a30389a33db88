"""The recognizer node with a calibrated library: threshold default, offsets, restarts, logs."""
import shutil
import time

from fhmm_ros.core.engine import RECORD
from fhmm_ros.library import add_models, default_library_path, load_library
import numpy as np
import pytest
from rclpy.parameter import Parameter
from test_nodes import motion, Probe, ros  # noqa: F401  (ros: the rclpy fixture)

pytestmark = pytest.mark.ros

LIB = load_library()
RECORD_VALUES = {'offsets': {x: 0.01 * k for k, x in enumerate(LIB.labels)},
                 'threshold': {'window': -123.0, 'segment': -45.0}, 'window_s': 1.5,
                 'lag_s': 0.2, 'window_scales': [1.0, 2.0]}


@pytest.fixture(scope='module')
def calibrated_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp('calibrated') / 'lib'
    shutil.copytree(default_library_path(), folder)
    add_models(folder, [], records={RECORD: RECORD_VALUES})
    return folder


@pytest.fixture
def node(ros, calibrated_dir, request):  # noqa: F811
    from fhmm_ros.nodes.recognizer import Recognizer
    params = {'models_dir': str(calibrated_dir), 'diagnostics_period_s': 0.2,
              **getattr(request, 'param', {})}
    node = Recognizer(parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
    probe = Probe(node)
    yield node, probe
    probe.close()
    node.destroy_node()


class Lines:
    """Collect a node's INFO lines (stands in for its rclpy logger)."""

    def __init__(self):
        self.info_lines = []

    def info(self, text, **_):
        self.info_lines.append(text)

    def warning(self, text, **_):
        pass

    error = warning


def test_threshold_and_window_default_to_the_library_calibration(node):
    node, probe = node
    assert node.engine.threshold == -123.0 and node.window_s == 1.5
    assert node.engine.window == round(1.5 * LIB.rate_hz)
    assert node.engine.window_scales == (1.0, 2.0)
    np.testing.assert_allclose(node.engine.offsets, [0.01 * k for k in range(len(LIB))])
    assert node.set_parameters([Parameter('threshold', value=5.0)])[0].successful
    assert node.engine.threshold == 5.0
    assert node.set_parameters([Parameter('threshold', value=-1e9)])[0].successful
    assert node.engine.threshold == -123.0          # back to the library's


@pytest.mark.parametrize('node', [{'window_scales': [1.0, 3.0, 4.5]}], indirect=True)
def test_window_scales_given_as_a_parameter_win_over_the_librarys(node):
    assert node[0].engine.window_scales == (1.0, 3.0, 4.5)


@pytest.mark.parametrize('node', [{'mode': 'segment', 'threshold': -2.0e3}], indirect=True)
def test_an_explicit_threshold_wins_and_effort_carries_the_calibrated_scores(node):
    node, probe = node
    assert node.engine.threshold == -2.0e3
    probe.stream(motion('squat1Reps'))
    node._end_segment()
    assert probe.wait_for(lambda: len(probe.scores) >= 1)
    msg = probe.scores[-1]
    np.testing.assert_allclose(np.array(msg.effort) - np.array(msg.position),
                               node.engine.offsets, atol=1e-9)
    assert probe.labels[-1] == msg.name[int(np.argmax(msg.effort))]


@pytest.mark.parametrize('node', [{'gap_s': 0.3}], indirect=True)
def test_after_a_silence_a_stream_with_earlier_stamps_is_a_new_stream(node):
    node, probe = node
    X = motion('squat1Reps')
    end = probe.stream(X, start_s=1.0)
    assert probe.wait_for(lambda: node.stats.accepted == len(X))
    deadline = time.monotonic() + 10
    while node.engine.frames and time.monotonic() < deadline:   # the silence check ends it
        probe.executor.spin_once(timeout_sec=0.05)
    assert node.engine.frames == 0
    assert end - 1.0 < 0.3 + 2.0                 # the replay restarts within gap_s-ish back
    probe.stream(X, start_s=end - 0.2)           # earlier than the last stamp, within gap_s
    assert probe.wait_for(lambda: node.stats.accepted == 2 * len(X))
    assert node.stats.rejected == 0 and node.engine.restarts == 1


@pytest.mark.parametrize('node', [{'mode': 'segment', 'boundaries': b, 'gap_s': 30.0}
                                  for b in ('labels', 'switching')], indirect=True)
def test_segment_mode_cuts_a_continuous_stream_and_logs_each_segment(node):
    node, probe = node
    lines = Lines()
    node.get_logger = lambda: lines
    X = np.concatenate([motion('squat1Reps'), motion('throwBasketball'),
                        motion('squat1Reps')])
    probe.stream(X)
    assert probe.wait_for(lambda: node.stats.accepted == len(X))
    node._end_segment()
    assert probe.wait_for(lambda: len(probe.labels) == node.stats.segments >= 3)
    assert probe.labels[:1] == ['squat1Reps'] and 'throwBasketball' in probe.labels
    assert probe.labels[-1] == 'squat1Reps'
    segment_lines = [t for t in lines.info_lines if t.startswith('segment ')]
    assert len(segment_lines) == len(probe.labels)
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in probe.scores]
    assert stamps == sorted(stamps) and stamps[0] < 1.0 + len(X) / LIB.rate_hz - 1.0


@pytest.mark.parametrize('node', [{'log_period_s': 3600.0, 'publish_rate_hz': 0.0,
                                   'window_scales': [1.0]}], indirect=True)
def test_window_label_changes_are_logged_at_most_once_per_period(node):
    node, probe = node
    lines = Lines()
    node.get_logger = lambda: lines
    X = np.concatenate([motion('squat1Reps'), motion('throwBasketball')])
    probe.stream(X)
    assert probe.wait_for(lambda: node.stats.accepted == len(X))
    assert probe.wait_for(lambda: len(set(probe.labels)) >= 2)     # the label has changed
    window_lines = [t for t in lines.info_lines if t.startswith('window ')]
    assert len(window_lines) == 1


@pytest.fixture(scope='module')
def mapped_dir(tmp_path_factory):
    from fhmm_ros.core.label_map import LabelMap
    folder = tmp_path_factory.mktemp('mapped') / 'lib'
    shutil.copytree(default_library_path(), folder)
    k = len(LIB.labels)
    label_map = LabelMap(LIB.labels, np.eye(k), np.arange(k, dtype=float))
    add_models(folder, [], records={RECORD: {**RECORD_VALUES,
                                             'window_map': label_map.record()}})
    return folder


@pytest.mark.parametrize('use', [True, False])
def test_window_mode_labels_by_the_librarys_map_unless_told(ros, mapped_dir, use):  # noqa: F811
    from fhmm_ros.nodes.recognizer import Recognizer
    node = Recognizer(parameter_overrides=[Parameter('models_dir', value=str(mapped_dir)),
                                           Parameter('label_map', value=use)])
    try:
        if use:
            np.testing.assert_array_equal(node.engine.label_map.bias, np.arange(len(LIB)))
            assert node.engine.label_map.labels == tuple(LIB.labels)
        else:
            assert node.engine.label_map is None
    finally:
        node.destroy_node()
