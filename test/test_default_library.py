"""The shipped library is what its settings file says; the shipped config keeps its calibration."""
import pathlib

from fhmm_ros.core.engine import RECORD
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import WITHOUT_TILT
from fhmm_ros.experiments.lopo import VARIANCE_GRID
from fhmm_ros.library import load_library
from fhmm_ros.library.models import SCALED
from fhmm_ros.training.build import default_settings
import numpy as np
import pytest
import rclpy
from rclpy.signals import SignalHandlerOptions

CONFIG = pathlib.Path(__file__).resolve().parents[1] / 'config' / 'fhmm_ros.yaml'


def test_default_library_has_the_settings_of_its_settings_file():
    s, lib = default_settings(), load_library()
    for m in lib:
        assert (m.kind, m.states, m.topology) == (s['model'], s['states'], s['topology'])
        assert m.provenance['min_covar'] == s['min_covar']
        assert m.provenance['max_iterations'] == s['iterations']
        assert 'durations' in m.provenance and 'end_states' in m.provenance
    assert lib.rate_hz == s['rate_hz']
    assert lib.features == FeatureMap(s.get('velocity_span', 0), s.get('velocity_weight', 0.1),
                                      s.get('body_tilt') or 1.0)
    assert lib.observes_tilt == (s.get('body_tilt') is not None)
    if lib.observes_tilt:          # streams without the tilt get their own calibration
        alone = lib.records[RECORD][WITHOUT_TILT]
        assert set(alone['threshold']) == {'window', 'segment', 'continuous'}
        assert set(alone['offsets']) == set(lib.labels)
        assert lib.without_tilt().records[RECORD]['threshold'] == alone['threshold']
        assert alone['variance_scale'] in VARIANCE_GRID     # chosen on the joints alone
        scored = lib.recognition_view().without_tilt()
        assert scored.records[SCALED] == alone['variance_scale']
    assert lib.emission == Emission(s.get('emission_dof'))


def test_default_library_carries_the_calibration_and_how_it_was_chosen():
    s, lib = default_settings(), load_library()
    record = lib.records[RECORD]
    assert record['window_s'] == s['recognition']['window_s']
    assert record['window_scales'] == s['recognition'].get('window_scales', [1.0])
    assert set(record['segment_switching']) == {'switch', 'scale', 'entry', 'end_switch',
                                                'min_segment_s', 'merge_s', 'merge_nats'}
    # segment mode with switching boundaries takes them all, its shortest cut segment too
    from fhmm_ros.core.engine import StreamRecognizer
    view = lib.recognition_view()
    cut = StreamRecognizer(view, mode='segment', boundaries='switching')
    assert cut.continuous == record['segment_switching']
    assert cut.min_segment_s == record['segment_switching']['min_segment_s']
    assert (cut.merge_s, cut.merge_nats) == tuple(record['segment_switching'][k]
                                                  for k in ('merge_s', 'merge_nats'))
    assert record['normaliser'] == s['recognition']['normaliser']
    assert record['variance_scale'] in VARIANCE_GRID and view.records[SCALED] == (
        record['variance_scale'])             # recognition scores with the calibrated widths
    for fitted, scored in zip(lib, view):
        np.testing.assert_allclose(scored.model.state_covars(), record['variance_scale'] * (
            fitted.model.state_covars()[:, [lib.joint_names.index(n) for n in view.joint_names]
                                        + [len(lib.joint_names) + lib.joint_names.index(n)
                                           for n in view.joint_names]]), rtol=1e-15)
    assert set(record['offsets']) == set(lib.labels)
    assert set(record['threshold']) == {'window', 'segment', 'continuous'}
    assert record['lopo'] == s['recognition']['lopo']


@pytest.fixture
def ros_with_config():
    context = rclpy.Context()
    rclpy.init(args=['--ros-args', '--params-file', str(CONFIG)], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    yield context
    rclpy.shutdown(context=context)


def test_shipped_config_leaves_window_and_threshold_to_the_library(ros_with_config):
    from fhmm_ros.nodes.recognizer import Recognizer
    node = Recognizer(context=ros_with_config)
    try:
        # body_tilt auto: until a message brings the tilt, the joints alone and their calibration
        record = load_library().without_tilt().records[RECORD]
        assert node.window_s == pytest.approx(record['window_s'])
        assert node.engine.window_scales == tuple(record.get('window_scales', [1.0]))
        assert node.engine.threshold == pytest.approx(record['threshold']['window'])
    finally:
        node.destroy_node()
