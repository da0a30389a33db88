"""
recognizer: tell which motion of the library a joint-state stream is performing.

Subscribes joint_states (sensor_msgs/JointState, joints matched by name) and publishes
~/label (std_msgs/String: the best model, or "unknown" below `threshold`), ~/log_likelihoods
(sensor_msgs/JointState used as a stamped name -> value list: name = model labels,
position = log-likelihood per frame, velocity = posterior probability with equal priors,
effort = calibrated score: log-likelihood per frame + the library's per-model offset, whose
argmax is the label; header.stamp = the last input's stamp) and /diagnostics. Window mode
with a library that carries a label map (its calibration's window_map, on by default:
parameter label_map) labels by the map instead: velocity is then the map's P(label | the
window's scores), whose argmax is the label. Service
~/reset (std_srvs/Trigger) ends the current segment (segment mode), clears the window or
restarts the continuous filter between the last sample received before it and the next one.
In continuous mode the velocity field is P(label | stream so far) and the label its argmax;
position/effort are per-frame scores over the last window_s. A library that observes the
body tilt (channels body_tilt_x/y, fhmm_ros.core.tilt) uses them when joint_states carries them
and scores the joints alone otherwise (parameter body_tilt); body_tilt:=imu takes the tilt from
sensor_msgs/Imu on `imu` instead (a robot's IMU; fhmm_ros.core.imu_tilt). See docs/ros.md.
"""
import collections
import math
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from fhmm_ros.core.engine import (BOUNDARIES, calibration, MODES, RECORD, Rejected,
                                  StreamRecognizer)
from fhmm_ros.core.imu_tilt import IMU_REASONS, ImuTilt, NO_IMU
from fhmm_ros.core.tilt import TILT_CHANNELS
from fhmm_ros.library import load_library
from fhmm_ros.library.models import BRANCHED, SCALED
from fhmm_ros.nodes import common
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

# Every reason a JointState can be refused for; each is counted on /diagnostics.
REASONS = ('length_mismatch', 'duplicate_names', 'missing_joints', 'non_finite',
           'out_of_range', 'stamp_not_increasing', NO_IMU, 'internal_error')
LIVE_MODES = ('window', 'continuous')   # modes publishing at publish_rate_hz
TILT_MODES = ('auto', 'on', 'off', 'imu')   # body_tilt: where a tilt library's tilt comes from
FROM_LIBRARY = -1e9     # threshold default: the library's calibrated one (or never unknown)
DEFAULT_WINDOW_S = 2.0  # window_s when neither the parameter nor the library gives one
AS_CALIBRATED = 'library'   # either_side default: the classes the library's record lists


class Recognizer(Node):
    """Score a JointState stream against a motion-model library and publish the winner."""

    def __init__(self, **kwargs):
        super().__init__('recognizer', **kwargs)
        p = common.Parameters(self)
        p.declare('models_dir', '', 'Model library folder; empty: the default library shipped '
                  'with fhmm_ros', read_only=True)
        p.declare('mode', 'window', f'Recognition mode, one of {MODES}: window = the last '
                  'window_s seconds, sliding; segment = everything since ~/reset or a gap; '
                  'continuous = a switching model over the library filtered since the '
                  'stream started (parameters from the library calibration)',
                  read_only=True, choices=MODES)
        p.declare('window_s', 0.0, 'Window length in seconds (window mode; segment mode with '
                  'boundaries:=labels; continuous mode: the span of its scores); 0 = the '
                  "library's calibrated one, else "
                  f'{DEFAULT_WINDOW_S:g}', read_only=True, low=0.0, high=60.0)
        p.declare('window_scales', [0.0], 'Window lengths scored together, as multiples of '
                  'window_s (window mode; boundaries:=labels): a model scores the mean over '
                  "them of its log-likelihood per frame. [0.0] = the library's calibrated "
                  'ones, else [1.0]; floats, e.g. [1.0, 2.0]', read_only=True)
        p.declare('label_map', True, "Window mode: decide by the library's label map (a "
                  'logistic map of the scores learned on performers the models never saw) '
                  'when its calibration has one; false = the argmax of the calibrated scores',
                  read_only=True)
        p.declare('n_filters', 4, 'Staggered forward filters per model (window mode): the '
                  'window spans window_s * (1 - 1/n_filters) .. window_s', read_only=True,
                  low=1, high=32)
        p.declare('publish_rate_hz', 10.0, 'Window and continuous modes: label/likelihood '
                  'messages per second of stream time; 0 = one per model frame', low=0.0,
                  high=1000.0)
        p.declare('threshold', FROM_LIBRARY, 'Calibrated score per frame the best model must '
                  'reach; below it the label is "unknown". -1e9 (default): the library\'s '
                  'calibrated threshold for the mode (never unknown if it has none)',
                  low=-1e9, high=1e9)
        p.declare('min_duration_s', 0.5, 'Stream time scored before a label is published (a '
                  'shorter segment is dropped)', low=0.0, high=60.0)
        p.declare('gap_s', 0.5, 'A stamp jump, or silence on the input, longer than this ends '
                  'the segment (segment mode) or restarts the window', low=0.01, high=3600.0)
        p.declare('boundaries', 'gap', f'Segment mode: what ends a segment, one of '
                  f'{BOUNDARIES}: gap = stamp gaps, silences and ~/reset; labels = also a '
                  'change of the window label that holds for hold_s; switching = also a '
                  "change of the switching model's label, cut where its run began "
                  '(parameters from the library calibration; segments come 2 s late). '
                  'labels and switching are for continuous streams',
                  read_only=True, choices=BOUNDARIES)
        p.declare('hold_s', 0.3, 'boundaries:=labels: seconds a new window label must hold '
                  'before the segment is cut', read_only=True, low=0.01, high=60.0)
        p.declare('log_period_s', 1.0, 'At most one INFO line per this many seconds of wall '
                  'time for window label changes (every segment result is logged)',
                  low=0.0, high=3600.0)
        p.declare('max_abs_position', 20.0, 'Joint positions beyond +-this (rad) are refused '
                  'as out_of_range', low=0.0, high=1e9)
        p.declare('diagnostics_period_s', 1.0, 'Period of /diagnostics reports', read_only=True,
                  low=0.05, high=3600.0)
        p.declare('body_tilt', 'auto', f'A library that observes the body tilt (channels '
                  f'{", ".join(TILT_CHANNELS)} of joint_states): auto = use them if the first '
                  'accepted message has them, else score the joints alone (the models with '
                  'the tilt integrated out, calibrated on joints alone); on = require them; '
                  'off = joints alone; imu = from the orientation of sensor_msgs/Imu on '
                  'imu (the IMU in a gravity-aligned frame; joint_states tilt channels are '
                  'then ignored). No effect on a library without tilt',
                  read_only=True, choices=TILT_MODES)
        p.declare('imu_max_age_s', 0.1, 'body_tilt:=imu: a joint_states message takes the tilt '
                  'at its stamp from the Imu messages within this many seconds of it '
                  '(interpolated between two); without one it is refused as no_imu',
                  read_only=True, low=0.001, high=10.0)
        p.declare('imu_mount_rpy', [0.0, 0.0, 0.0], 'body_tilt:=imu: roll, pitch, yaw (rad) '
                  'of the IMU frame in the base frame (URDF order; REP 103 base axes: x '
                  'forward, y left, z up)', read_only=True)
        p.declare('either_side', [AS_CALIBRATED], 'Classes recognised led with either side '
                  '(each model mixed half and half with its mirror image in the sagittal '
                  'plane: twice its states), for motions whose task names no side: '
                  f'["{AS_CALIBRATED}"] = those the library\'s calibration lists (none in the '
                  'shipped library); ["none"] = none; else model labels, e.g. '
                  '["lieDownFloor", "squat1Reps"] (thresholds stay as calibrated)',
                  read_only=True)
        common.declare_qos(p, 'qos', 'joint_states subscription', 'best_effort', 100)
        common.declare_qos(p, 'imu_qos', 'imu subscription (body_tilt:=imu)', 'best_effort',
                           100)
        self.params = p
        # the channels recognition scores: without the record's unscored joints, if any
        library = load_library(p.get('models_dir') or None)
        sided = list(p.get('either_side'))
        if sided != [AS_CALIBRATED]:
            library = library.recognising_either_side(sided)     # ['none']: none
        self.full_library = library.recognition_view()
        tilt = p.get('body_tilt') if self.full_library.observes_tilt else 'on'
        self._tilt_pending = tilt == 'auto'       # decided by the first accepted message
        self.library = (self.full_library if tilt in ('on', 'imu')
                        else self.full_library.without_tilt())
        self.imu = None                           # body_tilt:=imu: the tilt by stamp
        if tilt == 'imu':
            self.imu = ImuTilt(p.get('imu_max_age_s'), self._mount(p.get('imu_mount_rpy')))
            names = self.library.joint_names
            self._joint_slots = [i for i, n in enumerate(names) if n not in TILT_CHANNELS]
            self._tilt_slots = [names.index(n) for n in TILT_CHANNELS]
            self.imu_stats = common.Counters(IMU_REASONS + ('internal_error',))
        record = self.library.records.get(RECORD) or {}
        self.window_s = p.get('window_s') or float(record.get('window_s', DEFAULT_WINDOW_S))
        self.engine = self._make_engine()
        self.log_period = p.get('log_period_s')
        self._logged_label, self._logged_at = None, -math.inf
        self.max_abs = p.get('max_abs_position')
        self.period = self._period(p.get('publish_rate_hz'))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._columns = {}                        # names tuple -> library column indices
        self._last_stamp_msg = None
        self._last_publish = -math.inf
        self._published_frames = 0                # engine.frames_scored at the last result
        self._last_rx = None
        self.stats = common.Counters(REASONS)
        self._refusal_loggers = {}
        self._latency = collections.deque(maxlen=10_000)
        self._stamp_lag = collections.deque(maxlen=10_000)

        self.sub = self.create_subscription(JointState, 'joint_states', self._on_joint_state,
                                            common.qos_profile(p, 'qos'), **common.OVERRIDABLE)
        if self.imu is not None:
            self.sub_imu = self.create_subscription(Imu, 'imu', self._on_imu,
                                                    common.qos_profile(p, 'imu_qos'),
                                                    **common.OVERRIDABLE)
        elif p.get('body_tilt') == 'imu':
            self.get_logger().warning('body_tilt imu: the library does not observe the body '
                                      'tilt; no imu subscription')
        self.pub_label = self.create_publisher(String, '~/label', common.RELIABLE_10,
                                               **common.OVERRIDABLE)
        self.pub_scores = self.create_publisher(JointState, '~/log_likelihoods',
                                                common.RELIABLE_10, **common.OVERRIDABLE)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              common.RELIABLE_10, **common.OVERRIDABLE)
        self.srv_reset = self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_timer(min(0.1, p.get('gap_s') / 2), self._check_silence)
        self.create_timer(p.get('diagnostics_period_s'), self._publish_diagnostics)
        calibrated = 'calibrated' if record else 'no calibration record'
        unscored = self.full_library.records.get('marginal_of') or ()
        widths = float(self.library.records.get(SCALED, 1.0))    # the record's variance scale
        self.get_logger().info(
            f'{len(self.library)} models ({", ".join(self.library.labels)}) at '
            f'{self.library.rate_hz:g} Hz from {self.library.path} ({calibrated}; observing '
            f'{self.library.features.describe()}, frames scored by '
            f'{self.library.emission.describe()}'
            + (f' at {widths:g} x the fitted variances' if widths != 1.0 else '')
            + (f'; not scoring {", ".join(unscored)}' if unscored else '')
            + (f'; either side: {", ".join(self.full_library.records[BRANCHED])}'
               if self.full_library.records.get(BRANCHED) else '') + '); mode '
            f'{p.get("mode")}, window {self.window_s:g} s'
            + (f' x {list(self.engine.window_scales)}' if len(self.engine.window_scales) > 1
               else '')
            + (', label map' if self.engine.label_map is not None else '')
            + (f', body tilt {p.get("body_tilt")}' if self.full_library.observes_tilt else '')
            + (f' (imu within {self.imu.max_age_s:g} s)' if self.imu is not None else '')
            + f', threshold {self.engine.threshold:.4g}'
            + (f', boundaries {self.engine.boundaries}' if p.get('mode') == 'segment' else '')
            + (f' {self.engine.continuous}' if self.engine.boundaries == 'switching' else '')
            + (f', continuous {self.engine.continuous}' if p.get('mode') == 'continuous'
               else ''))

    def _make_engine(self):
        """Return the stream engine of self.library with the node's parameters."""
        p = self.params
        scales = list(p.get('window_scales'))
        return StreamRecognizer(
            self.library, mode=p.get('mode'), window_s=self.window_s,
            window_scales=None if scales == [0.0] else scales,
            n_filters=p.get('n_filters'), gap_s=p.get('gap_s'),
            min_duration_s=p.get('min_duration_s'), threshold=self._threshold(p.get('threshold')),
            boundaries=p.get('boundaries'), hold_s=p.get('hold_s'),
            label_map=None if p.get('label_map') else False)

    def _decide_tilt(self, names):
        """body_tilt auto: the first message carrying the tilt channels gets the full models."""
        self._tilt_pending = False
        if all(n in names for n in TILT_CHANNELS):
            self.library = self.full_library
            self.engine = self._make_engine()
            self._columns.clear()
            how = 'the joints and the body tilt'
        else:
            how = 'the joints alone (no body tilt channels in joint_states)'
        self.get_logger().info(f'body_tilt auto: scoring {how}')

    # -- parameters --------------------------------------------------------------------------
    def _threshold(self, value):
        """Return the engine threshold for a parameter value (FROM_LIBRARY: the library's)."""
        if value > FROM_LIBRARY:
            return float(value)
        return calibration(self.library)[1].get(self.params.get('mode'), -math.inf)

    @staticmethod
    def _mount(rpy):
        rpy = [float(x) for x in rpy]
        if len(rpy) != 3:
            raise ValueError(f'imu_mount_rpy must be [roll, pitch, yaw] in rad, got {rpy}')
        return rpy

    @staticmethod
    def _period(rate):
        return 0.0 if rate <= 0 else 1.0 / rate

    def _on_set_parameters(self, params):
        for param in params:
            if param.name == 'threshold':
                self.engine.threshold = self._threshold(float(param.value))
            elif param.name == 'publish_rate_hz':
                self.period = self._period(float(param.value))
            elif param.name == 'min_duration_s':
                self.engine.min_duration_s = float(param.value)
            elif param.name == 'log_period_s':
                self.log_period = float(param.value)
            elif param.name == 'gap_s':
                self.engine.gap_s = float(param.value)
            elif param.name == 'max_abs_position':
                self.max_abs = float(param.value)
        return SetParametersResult(successful=True)

    # -- input -------------------------------------------------------------------------------
    def _positions(self, msg, stamp):
        """Return the message's positions in library joint order, or raise Rejected."""
        names = tuple(msg.name)
        if len(msg.position) != len(names):
            raise Rejected('length_mismatch', f'{len(names)} names but {len(msg.position)} '
                           'positions')
        columns = self._columns.get(names)
        if columns is None:
            if len(set(names)) != len(names):
                raise Rejected('duplicate_names', 'a joint name appears twice')
            if self._tilt_pending:
                self._decide_tilt(names)
            try:
                columns = self.library.columns(
                    names, None if self.imu is None else self.library.joints)
            except KeyError as exc:
                raise Rejected('missing_joints', exc.args[0]) from None
            if len(self._columns) > 64:          # bounded cache against name churn
                self._columns.clear()
            self._columns[names] = columns
        y = np.asarray(msg.position, dtype=float)[columns]
        if not np.all(np.isfinite(y)):
            raise Rejected('non_finite', 'NaN or inf joint position')
        if np.any(np.abs(y) > self.max_abs):
            raise Rejected('out_of_range', f'a joint position exceeds +-{self.max_abs} rad')
        if self.imu is None:
            return y
        full = np.empty(len(self.library.joint_names))
        full[self._joint_slots] = y
        full[self._tilt_slots] = self.imu.at(stamp)
        return full

    def _on_joint_state(self, msg):
        start = time.perf_counter()
        self.stats.received += 1
        self._last_rx = time.monotonic()
        try:
            stamp_msg = self._stamp_of(msg)
            stamp = stamp_msg.sec + stamp_msg.nanosec * 1e-9
            y = self._positions(msg, stamp)
            closed = self.engine.push(stamp, y)
            self.stats.accepted += 1
            self._stamp_lag.append(self.get_clock().now().nanoseconds * 1e-9 - stamp)
            if closed is not None:
                self._segment_closed(closed, self._segment_stamp(closed, self._last_stamp_msg))
            self._last_stamp_msg = stamp_msg
            if self.engine.mode in LIVE_MODES:
                self._publish_window(stamp)
        except Exception as exc:   # never let a callback raise: count it and go on
            self._refuse(self.stats, 'joint_states', exc)
        self._latency.append(time.perf_counter() - start)

    def _stamp_of(self, msg):
        stamp = msg.header.stamp
        if stamp.sec == 0 and stamp.nanosec == 0:           # unstamped: time of receipt
            return self.get_clock().now().to_msg()
        return stamp

    def _on_imu(self, msg):
        self.imu_stats.received += 1
        try:
            stamp = self._stamp_of(msg)
            q = msg.orientation
            self.imu.push(stamp.sec + stamp.nanosec * 1e-9, (q.x, q.y, q.z, q.w),
                          msg.orientation_covariance[0])
            self.imu_stats.accepted += 1
        except Exception as exc:   # never let a callback raise: count it and go on
            self._refuse(self.imu_stats, 'imu', exc)

    def _refuse(self, stats, topic, exc):
        """Count a refused message by its reason and log it, throttled per topic."""
        # rclpy throttles per logger and call site: one child logger per topic keeps a burst
        # on one topic from hiding the other's messages
        if topic not in self._refusal_loggers:
            self._refusal_loggers[topic] = self.get_logger().get_child(topic)
        logger = self._refusal_loggers[topic]
        if isinstance(exc, Rejected):
            stats.reject(exc.reason)
            logger.warning(f'{topic} refused ({exc.reason}): {exc}', throttle_duration_sec=5.0)
        else:
            stats.reject('internal_error')
            logger.error(f'{topic} callback failed: {type(exc).__name__}: {exc}',
                         throttle_duration_sec=5.0)

    def _publish_window(self, stamp):
        if stamp < self._last_publish:          # the stream restarted from earlier stamps
            self._last_publish = -math.inf
        if self.engine.frames_scored == self._published_frames:
            return                              # no new model frame: nothing new to report
        if stamp - self._last_publish < self.period - 1e-9:
            return
        result = self.engine.current()
        if result is not None:
            self._publish(result, self._last_stamp_msg)
            self._last_publish = stamp
            self._published_frames = self.engine.frames_scored

    def _publish(self, result, stamp_msg):
        scores = JointState()
        if stamp_msg is not None:
            scores.header.stamp = stamp_msg
        scores.name = list(result.labels)
        scores.position = [float(v) for v in result.log_likelihoods]
        scores.velocity = [float(v) for v in result.posterior]
        scores.effort = [float(v) for v in (result.log_likelihoods if result.scores is None
                                            else result.scores)]
        self.pub_scores.publish(scores)
        self.pub_label.publish(String(data=result.label))
        self.stats.published += 1
        self._log_result(result)

    def _segment_closed(self, closed, stamp_msg):
        """Publish a closed segment (segment mode); continuous mode's label cuts are logged."""
        self.stats.segments += 1
        if self.engine.mode == 'segment':
            self._publish(closed, stamp_msg)
        else:                 # its labels went out live; a segment is its summary
            self._log_segment(closed)

    def _segment_stamp(self, closed, fallback):
        """Stamp a segment cut at a label change with its own last frame (it ends earlier)."""
        if self.engine.boundaries == 'gap' or not 0 <= closed.stamp < 2 ** 31:
            return fallback
        sec = int(math.floor(closed.stamp))
        stamp = type(fallback)() if fallback is not None else None
        if stamp is None:
            return fallback
        stamp.sec, stamp.nanosec = sec, min(int(round((closed.stamp - sec) * 1e9)), 999999999)
        return stamp

    def _log_result(self, result):
        """INFO per segment result; per window label change, at most one per log_period_s."""
        if self.engine.mode == 'segment':
            self._log_segment(result)
            return
        now = time.monotonic()
        if result.label != self._logged_label and now - self._logged_at >= self.log_period:
            self.get_logger().info(f'window at {result.stamp:.2f} s: {result.label}')
            self._logged_label, self._logged_at = result.label, now

    def _log_segment(self, result):
        start = '' if result.start is None else f'{result.start:.2f} .. '
        self.get_logger().info(f'segment {start}{result.stamp:.2f} s: {result.label} '
                               f'({result.frames} frames, best {result.best} '
                               f'{result.best_score:.3g}/frame)')

    # -- segment ends ------------------------------------------------------------------------
    def _end_segment(self, silence=False):
        """Close the segment (segment mode: publish it, and any held one); return the last."""
        closed = self.engine.end_stream() if silence else self.engine.end_segment()
        self._last_publish = -math.inf
        if closed is not None and self.engine.mode != 'window':
            self._segment_closed(closed, self._segment_stamp(closed, self._last_stamp_msg))
            more = self.engine.pop_closed()    # a held segment and the last one, apart
            while more is not None:
                self._segment_closed(more, self._segment_stamp(more, self._last_stamp_msg))
                closed, more = more, self.engine.pop_closed()
        return closed                          # the last one handed out

    def _check_silence(self):
        try:
            if self._last_rx is None or (self.engine.frames == 0 and not self.engine.pending
                                         and not self.engine.holding):
                return
            if time.monotonic() - self._last_rx > self.engine.gap_s:
                self._end_segment(silence=True)
        except Exception as exc:
            self.get_logger().error(f'silence check failed: {exc}', throttle_duration_sec=5.0)

    def _on_reset(self, request, response):
        try:
            closed = self._end_segment()
            response.success = True
            if self.engine.mode == 'window':
                response.message = 'window cleared'
            elif self.engine.mode == 'continuous':
                response.message = 'continuous filter restarted' + (
                    '' if closed is None else f'; last segment {closed.label} over '
                    f'{closed.frames} frames')
            elif closed is None:
                response.message = 'segment ended; too short to report'
            else:
                response.message = f'segment ended: {closed.label} over {closed.frames} frames'
        except Exception as exc:
            response.success = False
            response.message = f'{type(exc).__name__}: {exc}'
        return response

    # -- health ------------------------------------------------------------------------------
    def _publish_diagnostics(self):
        try:
            latency = np.array(self._latency) * 1e3
            lag = np.array(self._stamp_lag) * 1e3
            self._latency.clear()
            self._stamp_lag.clear()
            status = DiagnosticStatus(name=f'{self.get_fully_qualified_name()}: recognition',
                                      hardware_id='fhmm_ros')
            new_rejects = self.stats.period_rejects()
            imu_rejects = 0 if self.imu is None else self.imu_stats.period_rejects()
            if new_rejects or imu_rejects:
                status.level = DiagnosticStatus.WARN
                status.message = '; '.join(
                    f'{n} {what} refused in the last period' for n, what in
                    ((new_rejects, 'joint_states'), (imu_rejects, 'imu')) if n)
            elif not self.stats.received:
                status.level = DiagnosticStatus.OK
                status.message = 'waiting for joint_states'
            else:
                status.level = DiagnosticStatus.OK
                status.message = 'ok'
            values = {'mode': self.engine.mode, 'models': len(self.library),
                      'frames_scored': self.engine.frames_scored,
                      'frames_in_window': self.engine.frames,
                      'stream_restarts': self.engine.restarts,
                      'messages_received': self.stats.received,
                      'messages_accepted': self.stats.accepted,
                      'messages_rejected': self.stats.rejected,
                      'results_published': self.stats.published,
                      'segments_published': self.stats.segments}
            values.update({f'rejected.{r}': n for r, n in self.stats.reasons.items()})
            if self.imu is not None:
                values.update({'imu_received': self.imu_stats.received,
                               'imu_accepted': self.imu_stats.accepted,
                               'imu_rejected': self.imu_stats.rejected,
                               'imu_restarts': self.imu.restarts})
                values.update({f'imu_rejected.{r}': n
                               for r, n in self.imu_stats.reasons.items()})
            values.update(common.summary('latency_ms', latency))
            values.update(common.summary('stamp_age_ms', lag))
            common.publish_status(self, self.pub_diag, status, values)
        except Exception as exc:
            self.get_logger().error(f'diagnostics failed: {exc}', throttle_duration_sec=5.0)


def main(args=None):
    """Run the recognizer until Ctrl-C or SIGTERM."""
    common.run(Recognizer, args)


if __name__ == '__main__':
    main()
