"""
The recognizer's stream logic without ROS: stamped joint vectors in, recognitions out.

Samples arrive at any rate with their stamps; they are interpolated onto the library's
frame grid (model rate, from the first sample of a segment), turned into what the models
observe (the library's FeatureMap: positions, maybe velocities, restarted with each segment),
each grid frame goes through the core's BankScorer, and a Recognition reports every model's
log-likelihood per frame.
A stamp jump longer than gap_s (or end_segment()) closes a segment; a stamp that does not
increase is refused, unless it lies more than gap_s back, or the stream was declared over
(end_stream(), e.g. after a silence): then the source restarted and the stream starts over.

Scores and the unknown threshold: a library may carry a calibration record (see
calibration()): a per-model offset added to each log-likelihood per frame before models are
compared (a broad model stops winning every poor fit), and a threshold per mode on that
calibrated score. threshold=None takes the library's; offsets=None the library's.

Segment boundaries: 'gap' (stamp gaps, silences and end_segment() only) or 'labels': a
sliding window (window_s) also runs, and when its label changes to another one that holds
for hold_s, the segment is cut lag_s before the change (a window label changes some time
after the motion does: lag_s comes from the library's calibration, else half a window).
To cut in the past, the segment scorer runs behind the stream by a bounded delay (hold + lag
frames); results come that much later. 'switching': continuous mode's switching filter runs
beside the segment scorer, and a change of its label cuts the segment where the filter
estimates the new run began (at most BACKDATE_S back, so the segment scorer runs BACKDATE_S
behind); each segment is then scored whole from the models' start states, as with any
segment. Its switch, scale, entry and end_switch: the library's 'segment_switching' record,
else its continuous ones. end_switch (None: off) is the switch hazard at a model's end
states, those its training takes ended in (provenance 'end_states', core/durations.py;
without them, where its transitions end: a left-to-right chain's last state, any state of
another chain; durations.stored_or_final_end_weights), switch the hazard elsewhere
(core/continuous.py): a motion is not cut before its model has played it. min_segment_s
(the record's, else 0): a label change that would close a segment shorter than that does not
cut; the segment goes on and is scored whole (a short piece of a motion read as another one
is not published on its own). merge_s and merge_nats (the record's, else 0: off): a
segment shorter than merge_s is held back until the next one closes; if one model scoring
both whole from its start states explains them within merge_nats per frame of the held one
of the two models scoring them apart, they are published as one segment (a motion whose
first part reads as another one stays whole; a short motion of its own, which no model of
its neighbour explains, stays apart). A held segment comes out when the next one closes,
one sample later than that one if they stay apart (pop_closed() hands out any segment still
waiting). Segments under min_duration_s are dropped either way.

Label map: in window mode, a library whose calibration holds a 'window_map' (a
core.label_map.LabelMap over its labels, fitted on LOPO held-out windows) labels each window
by the map's argmax over the calibrated scores; the posterior is then the map's
probabilities and the threshold applies to the winner's calibrated score. label_map=False
turns it off; a LabelMap given is used instead of the library's.

Window scales: the window (and the 'labels' boundary window) may be scored over several
lengths at once, window_scales x window_s (e.g. 1 and 2): a model's score is the mean over
them of its log-likelihood per frame, so the last window_s decides most and the longer ones
add context (core/bank.py MultiWindowScorer). None takes the library's, else (1,).

Mode 'continuous': one switching model over the library (core/continuous.py), a label that
changes rarely with each model's own state chain beneath it, filtered from the start of the
stream: current() is argmax P(label | everything so far), and push() returns a segment each
time that label changes, cut where the filter estimates the new label's run began
(E[start of the run | label, stream so far], at most BACKDATE_S back): no delay. Its free
parameters (switch hazard, emission scale, entry distribution) come from the library's
calibration record, chosen on LOPO inner folds (fhmm_ros.experiments.lopo), as is
end_switch.

Everything here is O(1) per sample: the models' filters are incremental, the resampler
keeps one previous sample and the delay lines are bounded.
"""
import collections
from dataclasses import dataclass
import math

from fhmm_ros.core.bank import BankScorer, MultiWindowScorer
from fhmm_ros.core.continuous import ContinuousScorer
from fhmm_ros.core.durations import stored_or_final_end_weights
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.label_map import LabelMap
from fhmm_ros.core.tilt import tilt_columns
import numpy as np

UNKNOWN = 'unknown'
MODES = ('window', 'segment', 'continuous')
BOUNDARIES = ('gap', 'labels', 'switching')
RECORD = 'recognition'   # the library index record holding the calibration
# Continuous mode without a calibration record: a switch every ~30 s of 30 Hz frames, an
# emission scale of 0.03 (30 correlated frames weigh like one), entry at the start states and
# the same hazard in every state (no end_switch).
CONTINUOUS_DEFAULTS = {'switch': 1e-3, 'scale': 0.03, 'entry': 'start', 'end_switch': None}
BACKDATE_S = 2.0   # continuous mode: how far back a label change may cut its segment


class Rejected(ValueError):
    """A sample refused for a reason counted on /diagnostics (reason is a short key)."""

    def __init__(self, reason, detail):
        self.reason = reason
        super().__init__(detail)


@dataclass(frozen=True)
class Recognition:
    """The models' scores over the frames of a window or segment ending at `stamp`."""

    labels: tuple
    log_likelihoods: np.ndarray    # (n_models,) log P / frames
    posterior: np.ndarray          # (n_models,) P(model | frames), equal priors
    frames: int
    label: str                     # the winner, or UNKNOWN below the threshold
    stamp: float                   # seconds, of the last sample used
    scores: np.ndarray = None      # (n_models,) calibrated: log P / frames + offsets
    start: float = None            # seconds, of the first frame scored
    winner: int = None             # the winning model when it is not argmax scores (continuous)

    @property
    def best(self):
        """Return the winning label, whatever the threshold."""
        values = self.log_likelihoods if self.scores is None else self.scores
        return self.labels[int(np.argmax(values)) if self.winner is None else self.winner]

    @property
    def best_score(self):
        """Return the calibrated score of the winning label (what the threshold is applied to)."""
        values = self.log_likelihoods if self.scores is None else self.scores
        return float(values[self.labels.index(self.best)])


def calibration(library):
    """
    Return (offsets (n_models,), {mode: threshold}) from a library's 'recognition' record.

    No record: zero offsets and no thresholds. Offsets of labels the record does not list
    are 0 (a model added later is not calibrated).
    """
    record = dict(getattr(library, 'records', {}).get(RECORD) or {})
    given = record.get('offsets') or {}
    offsets = np.array([float(given.get(label, 0.0)) for label in library.labels])
    thresholds = {k: float(v) for k, v in (record.get('threshold') or {}).items()
                  if k in MODES}
    return offsets, thresholds


def library_window_scales(library):
    """Return the window scales of a library's 'recognition' record, else (1.0,)."""
    record = dict(getattr(library, 'records', {}).get(RECORD) or {})
    return tuple(float(s) for s in record.get('window_scales') or (1.0,))


def library_label_map(library):
    """Return the library's window LabelMap (record 'window_map'), None if absent or stale."""
    record = dict(getattr(library, 'records', {}).get(RECORD) or {})
    given = record.get('window_map')
    if not given:
        return None
    return LabelMap.from_record(given).for_labels(library.labels)


def continuous_settings(library, key='continuous'):
    """
    Return a switching filter's {'switch', 'scale', 'entry', 'end_switch'}, else defaults.

    key 'continuous': continuous mode's; 'segment_switching': segment mode's switching
    boundaries', else continuous mode's.
    """
    record = dict(getattr(library, 'records', {}).get(RECORD) or {})
    own = record.get(key) or (record.get('continuous') if key != 'continuous' else None)
    return {**CONTINUOUS_DEFAULTS, **dict(own or {})}


def decide(labels, log_p, frames, threshold, stamp, offsets=None, start=None, label_map=None):
    """
    Turn total log-likelihoods over `frames` frames into a Recognition.

    label_map (a LabelMap over labels): the winner is its argmax and the posterior its
    probabilities; else the argmax of the calibrated scores and the models' posterior with
    equal priors. Either way the threshold applies to the winner's calibrated score.
    """
    per_frame = np.asarray(log_p, dtype=float) / max(int(frames), 1)
    scores = per_frame if offsets is None else per_frame + offsets
    if label_map is None:
        shifted = np.exp(np.asarray(log_p, dtype=float) - np.max(log_p))
        posterior = shifted / shifted.sum()
        best = int(np.argmax(scores))
    else:
        posterior = label_map.probabilities(scores)
        best = int(np.argmax(posterior))
    label = labels[best] if scores[best] >= threshold else UNKNOWN
    return Recognition(tuple(labels), per_frame, posterior, int(frames), label, float(stamp),
                       scores, None if start is None else float(start),
                       winner=None if label_map is None else best)


class StreamRecognizer:
    """
    Recognise motions in a stream of stamped joint vectors (library joint order).

    mode 'window': the last window_s seconds, chains entered in any state; 'segment':
    everything since the segment opened, from the models' start states; 'continuous': the
    switching model's filter since the stream (re)started. push() returns the Recognition of
    a segment it closed (segment and continuous modes), else None; current() gives the
    running Recognition, or None until min_duration_s has been scored.

    Continuous mode: current().posterior is P(label_t | everything since the restart) and
    the label its argmax ("unknown" if that label's score is below the threshold);
    log_likelihoods holds, per model, the mean over the last window_s of its predictive
    log-density per frame, (1 / scale) log E[b(y_t)^scale | label_t = model, the past], and
    scores those plus the offsets; winner is the argmax of the posterior. A closed segment
    holds the same means over its frames, its mean posterior, and as winner the label it was
    cut for. switch, scale, entry, end_switch: None takes the library's (continuous_settings);
    a record without end_switch has none (the same hazard in every state). min_segment_s,
    merge_s and merge_nats (switching boundaries): None takes the library's
    segment_switching record's, else 0. A closed segment that push() or end_segment() could
    not return in the same call (two closed at once when a held segment stays apart) waits
    for the next push(), or pop_closed().
    """

    def __init__(self, library, mode='window', window_s=2.0, n_filters=4, gap_s=0.5,
                 min_duration_s=0.5, threshold=None, offsets=None, boundaries='gap',
                 hold_s=0.3, lag_s=None, switch=None, scale=None, entry=None,
                 window_scales=None, end_switch=None, label_map=None, min_segment_s=None,
                 merge_s=None, merge_nats=None):
        if mode not in MODES:
            raise ValueError(f'mode must be one of {MODES}, got {mode!r}')
        if boundaries not in BOUNDARIES:
            raise ValueError(f'boundaries must be one of {BOUNDARIES}, got {boundaries!r}')
        if not window_s > 0 or not gap_s > 0 or not min_duration_s >= 0 or not hold_s > 0:
            raise ValueError('window_s, gap_s and hold_s must be positive, min_duration_s >= 0')
        self.labels = tuple(library.labels)
        self.rate = float(library.rate_hz)
        self.mode = mode
        self.gap_s = float(gap_s)
        self.min_duration_s = float(min_duration_s)
        lib_offsets, lib_thresholds = calibration(library)
        self.offsets = lib_offsets if offsets is None else np.asarray(offsets, dtype=float)
        if self.offsets.shape != (len(self.labels),) or not np.all(np.isfinite(self.offsets)):
            raise ValueError(f'offsets must be {len(self.labels)} finite numbers')
        self.threshold = float(lib_thresholds.get(mode, -math.inf) if threshold is None
                               else threshold)
        window = max(1, int(round(window_s * self.rate)))
        scales = library_window_scales(library) if window_scales is None else window_scales
        self.window_scales = tuple(float(x) for x in scales)
        if not self.window_scales or not all(x > 0 and math.isfinite(x)
                                             for x in self.window_scales):
            raise ValueError(f'window_scales must be positive numbers, got '
                             f'{self.window_scales!r}')
        windows = [max(1, int(round(x * window_s * self.rate))) for x in self.window_scales]
        self.window = window if mode == 'window' else None
        if label_map is None:
            label_map = library_label_map(library)
        elif label_map is False:
            label_map = None
        else:
            label_map = label_map.for_labels(self.labels)
            if label_map is None:
                raise ValueError("label_map: its labels are not the library's")
        self.label_map = label_map if mode == 'window' else None
        self.boundaries = boundaries if mode == 'segment' else 'gap'
        models = [m.model for m in library]
        # joint positions -> what the models observe (velocities restart with each segment)
        self._features = getattr(library, 'features', FeatureMap()).online(
            self.rate, tilt_columns(getattr(library, 'joint_names', ())))
        # how a frame is scored under a state: the models' Gaussians or the library's emission
        emission = getattr(library, 'emission', None)
        if mode == 'window':
            self._bank = MultiWindowScorer(models, windows, n_filters=n_filters,
                                           emission=emission)
        else:
            self._bank = BankScorer(models, n_filters=n_filters, emission=emission)
        self._labeller = self._switcher = None
        self._continuous = None
        given = {'switch': switch, 'scale': scale, 'entry': entry,
                 'end_switch': end_switch, 'min_segment_s': min_segment_s,
                 'merge_s': merge_s, 'merge_nats': merge_nats}
        if mode == 'continuous' or self.boundaries == 'switching':
            key = 'continuous' if mode == 'continuous' else 'segment_switching'
            self.continuous = {**continuous_settings(library, key),
                               **{k: v for k, v in given.items() if v is not None}}
            self.scale = float(self.continuous['scale'])
            if not self.scale > 0:
                raise ValueError(f'scale must be positive, got {self.scale!r}')
            end_switch = self.continuous['end_switch']
            ends = [stored_or_final_end_weights(m.model, getattr(m, 'provenance', None))
                    for m in library] if end_switch is not None else None
            switching = ContinuousScorer(models, self.continuous['switch'],
                                         self.continuous['entry'], self.offsets, self.scale,
                                         track_entry=True, end_switch=end_switch,
                                         end_weights=ends)
        if mode == 'continuous':
            self._continuous = switching
            self.window = window
            self.backdate = max(1, int(round(BACKDATE_S * self.rate)))
        if self.boundaries == 'switching':
            self._switcher = switching
            self.delay = max(1, int(round(BACKDATE_S * self.rate)))
            shortest = float(self.continuous.get('min_segment_s') or 0.0)
            if not (math.isfinite(shortest) and shortest >= 0):
                raise ValueError(f'min_segment_s must be >= 0, got {shortest!r}')
            self.min_segment_s = shortest
            self.min_segment = int(math.ceil(shortest * self.rate - 1e-9))
            self.merge_s = float(self.continuous.get('merge_s') or 0.0)
            self.merge_nats = float(self.continuous.get('merge_nats') or 0.0)
            if not (math.isfinite(self.merge_s) and self.merge_s >= 0 and
                    math.isfinite(self.merge_nats) and self.merge_nats >= 0):
                raise ValueError(f'merge_s and merge_nats must be >= 0, got {self.merge_s!r} '
                                 f'and {self.merge_nats!r}')
            self.merge_frames = int(math.ceil(self.merge_s * self.rate - 1e-9))
        self._auto = self.boundaries in ('labels', 'switching')
        if self.boundaries != 'switching':
            self.merge_s = self.merge_nats = 0.0
            self.merge_frames = 0
        self._segment_models, self._emission = models, emission   # a spare segment bank
        self._spare = None                    # a segment bank to score the next one with
        self._outbox = collections.deque()    # closed segments not yet handed out
        if self.boundaries == 'labels':
            self._labeller = MultiWindowScorer(models, windows, n_filters=n_filters,
                                               emission=emission)
            self.hold = max(1, int(round(hold_s * self.rate)))
            if lag_s is None:     # the library's calibrated lag, else half a window
                record = dict(getattr(library, 'records', {}).get(RECORD) or {})
                lag_s = float(record.get('lag_s', window_s / 2))
            self.lag = max(0, int(round(lag_s * self.rate)))
            self.delay = self.hold + self.lag
        self.frames_scored = 0
        self.restarts = 0
        self._last_stamp = None
        self._stream_over = False
        self._open()

    # -- segments ----------------------------------------------------------------------------
    def _open(self):
        self._bank.reset()
        self._features.reset()
        self._t0 = None          # stamp of grid frame 0
        self._k = 0              # next grid frame index
        self._prev = None        # (stamp, y) of the previous sample
        self._log_p = None
        self._n = 0              # frames in the current window / segment
        self._first = 0          # grid index of the segment's first frame
        if self._continuous is not None:
            self._continuous.reset()
            self._recent = np.zeros((self.window, len(self.labels)))   # ring of predictives
            self._recent_sum = np.zeros(len(self.labels))
            self._history = np.zeros((2, self.backdate, len(self.labels)))  # and posteriors
            self._segment_sums = None     # (sum of predictives, sum of posteriors) of a segment
            self._label = None            # the current continuous label (index)
            self._cut = None              # a segment closed by a label change, for push()
        if self._switcher is not None:
            self._switcher.reset()
        if self._labeller is not None:
            self._labeller.reset()
        if self._auto:
            self._pending = collections.deque()   # (grid frame, its densities) not yet in
            #                                       the segment bank
            self._fed = 0                         # grid index of the next frame to feed
            self._current_label = None            # the window label the segment stands for
            self._run_label, self._run_start = None, 0
            self._cut = None                      # a boundary waiting for the next push
            # merging: a held short segment [its Recognition, the bank that scored it and
            # goes on with every frame fed since, that bank's log P and frames]
            self._held = None

    @property
    def min_frames(self):
        """Return the frames needed before a result counts (at least one)."""
        return max(1, int(math.ceil(self.min_duration_s * self.rate - 1e-9)))

    @property
    def holding(self):
        """Tell whether a short segment is held back to be merged (switching boundaries)."""
        return self._auto and self._held is not None

    def pop_closed(self):
        """Return the oldest closed segment not handed out yet, or None."""
        return self._outbox.popleft() if self._outbox else None

    def end_segment(self):
        """
        Close the current segment/window; return its Recognition if long enough.

        A held segment is decided with it; if both come out, the second waits (pop_closed).
        """
        if self._auto:
            while self._pending:
                self._feed()
        if self._continuous is not None:
            result = self._segment_result(self._k)
        else:
            result = self._result() if self._n >= self.min_frames else None
        if self._auto:
            self._closed(result, final=True)
            result = self.pop_closed()
        self._open()
        return result

    def end_stream(self):
        """
        Close the segment and declare the stream over (the input fell silent).

        The next sample starts a new stream whatever its stamp: a replay restarting from
        earlier stamps after a silence is accepted (and counted in restarts).
        """
        result = self.end_segment()
        self._stream_over = self._last_stamp is not None
        return result

    def _stamp_of(self, k):
        return self._t0 + k / self.rate

    def _result(self):
        if self._continuous is not None:
            return self._continuous_result()
        if self._auto:
            stamp, start = self._stamp_of(self._fed - 1), self._stamp_of(self._first)
        else:
            start = self._stamp_of(self._k - self._n) if self._t0 is not None else None
            stamp = self._prev[0]
        return decide(self.labels, self._log_p, self._n, self.threshold, stamp, self.offsets,
                      start, self.label_map)

    def current(self):
        """Return the running Recognition (window or open segment), or None if too short."""
        if self._continuous is not None:
            return self._result() if self._k >= self.min_frames else None
        if self._log_p is None or self._n < self.min_frames:
            return None
        return self._result()

    @property
    def frames(self):
        """Return the frames in the current window or segment (scored so far)."""
        if self._continuous is not None:
            return self._k - self._first
        return self._n

    @property
    def pending(self):
        """Return the frames received but not yet in the segment (labels boundaries)."""
        return len(self._pending) if self._auto else 0

    # -- samples -----------------------------------------------------------------------------
    def push(self, stamp, y):
        """
        Add one sample y (D,) stamped `stamp` seconds; return a closed segment's result or None.

        A stamp at or up to gap_s before the previous one raises
        Rejected('stamp_not_increasing'); one more than gap_s before it, or any stamp after
        end_stream(), means the source restarted (a bag replayed again, a clock reset): the
        stream starts over from it.
        """
        restart = False
        if self._last_stamp is not None and not stamp > self._last_stamp:
            if self._last_stamp - stamp <= self.gap_s and not self._stream_over:
                raise Rejected('stamp_not_increasing', f'stamp {stamp:.9f} s is not after the '
                               f'previous {self._last_stamp:.9f} s')
            restart = True
            self.restarts += 1
        self._stream_over = False
        self._last_stamp = stamp
        closed = None
        if self._prev is not None and (restart or stamp - self._prev[0] > self.gap_s):
            closed = self.end_segment()
            if self.mode == 'window':     # a window just restarts; its results went out live
                closed = None
        elif self._auto and self._cut is not None:
            self._close_at(self._cut)
        y = np.asarray(y, dtype=float)
        if self._prev is None:
            self._t0, self._k = stamp, 0
        self._emit_until(stamp, y)
        self._prev = (stamp, y)
        if self._continuous is not None and self._cut is not None and closed is None:
            closed, self._cut = self._cut, None     # a label changed in this sample's frames
        if closed is None and self._auto:
            closed = self.pop_closed()
        return closed

    def _emit_until(self, stamp, y):
        """Score every grid frame up to `stamp`, interpolating from the previous sample."""
        dt = 1.0 / self.rate
        snap = 1e-3 * dt                       # stamps this close to a grid point hit it
        while self._t0 + self._k * dt <= stamp + snap:
            t = self._t0 + self._k * dt
            if self._prev is None or abs(stamp - t) <= snap:
                frame = y
            else:
                t_prev, y_prev = self._prev
                w = (t - t_prev) / (stamp - t_prev)
                frame = y_prev + w * (y - y_prev)
            frame = self._features.push(frame)
            if self._continuous is not None:
                self._continuous_frame(frame)
            elif not self._auto:
                self._log_p, self._n = self._bank.update(frame)
            else:
                self._label_frame(frame)
            self._k += 1
            self.frames_scored += 1

    # -- automatic boundaries ('labels') -----------------------------------------------------
    def _feed(self):
        """Move the oldest pending frame into the segment bank."""
        frame, densities = self._pending.popleft()
        self._log_p, self._n = self._bank.update(frame, densities)
        self._fed += 1
        if self._held is not None:
            held = self._held
            held[2], held[3] = held[1].update(frame, densities)

    def _label_frame(self, frame):
        """Label one grid frame; note a boundary; keep the segment `delay` behind."""
        densities = self._bank.group_densities(frame)   # scored once: labeller and segment
        self._pending.append((frame, densities))
        if self._switcher is not None:
            self._switch_frame(frame, densities)
        else:
            self._window_label_frame(frame, densities)
        while len(self._pending) > self.delay and (self._cut is None or self._fed < self._cut):
            self._feed()

    def _switch_frame(self, frame, densities):
        """Filter one frame by the switching model; its label change cuts where the run began."""
        posterior = self._switcher.update(self._bank.log_densities(frame, densities))
        label = int(np.argmax(posterior))
        if self._current_label is None:
            self._current_label = label
        elif label != self._current_label:
            if self._cut is None:
                begun = int(round(self._switcher.run_start(label)))
                cut = min(max(begun, self._fed, self._first + 1), self._k)
                if cut - self._first >= self.min_segment:   # else the segment goes on
                    self._cut = cut
            self._current_label = label

    def _window_label_frame(self, frame, densities):
        """Window-label one frame; a new label holding hold frames cuts lag frames before it."""
        log_w, n_w = self._labeller.update(frame, densities)
        if n_w >= self.min_frames:
            label = int(np.argmax(log_w / n_w + self.offsets))
            if label != self._run_label:
                self._run_label, self._run_start = label, self._k
            if self._current_label is None:
                self._current_label = label
            elif (label != self._current_label and self._cut is None and
                    self._k - self._run_start + 1 >= self.hold):
                self._cut = max(self._fed, self._run_start - self.lag, self._first + 1)
                self._current_label = label

    def _close_at(self, cut):
        """Close the segment before grid frame `cut`; the frames after it open the next."""
        while self._fed < cut:
            self._feed()
        self._closed(self._result() if self._n >= self.min_frames else None)
        self._bank.reset()
        self._log_p, self._n, self._first, self._cut = None, 0, cut, None
        while len(self._pending) > self.delay:
            self._feed()

    def _closed(self, result, final=False):
        """
        Hand out a closed segment (automatic boundaries), merging or holding it back.

        A held segment is merged with this one or comes out before it; this one is held in
        turn if it is shorter than merge_s (not at the end of a stream segment: final). A
        held segment keeps the bank that scored it, which goes on with the next segment's
        frames (its log P is then the two scored whole); the next one gets a spare bank.
        """
        held, self._held = self._held, None
        if held is not None:
            self._spare = held[1]
            if result is not None and self._merges(held[0], result, held[2], held[3]):
                self._outbox.append(decide(self.labels, held[2], held[3], self.threshold,
                                           result.stamp, self.offsets, held[0].start))
                return
            self._outbox.append(held[0])
        if result is None:
            return
        if result.frames < self.merge_frames and not final:
            self._held = [result, self._bank, self._log_p, self._n]
            self._bank = self._spare or BankScorer(self._segment_models,
                                                   emission=self._emission)
            self._spare = None                 # _close_at resets it for the next segment
        else:
            self._outbox.append(result)

    def _merges(self, first, second, log_p, frames):
        """Tell whether one model explains two segments nearly as well as two models do."""
        merged = float(np.max(np.asarray(log_p) / frames + self.offsets)) * frames
        apart = sum(float(np.max(r.scores)) * r.frames for r in (first, second))
        return merged >= apart - self.merge_nats * first.frames

    # -- continuous mode ---------------------------------------------------------------------
    def _continuous_frame(self, frame):
        """Filter one grid frame; a change of label cuts the segment where the new run began."""
        posterior = self._continuous.update(self._bank.log_densities(frame))
        predictive = self._continuous.log_predictive / self.scale       # includes offsets
        ring = self._k % self.window
        self._recent_sum += predictive - self._recent[ring]
        self._recent[ring] = predictive
        if ring == self.window - 1:          # re-add once per window: no drift on long streams
            self._recent_sum = self._recent.sum(axis=0)
        row = self._k % self.backdate
        self._history[0][row], self._history[1][row] = predictive, posterior
        if self._segment_sums is None:
            self._segment_sums = [predictive.copy(), posterior.copy()]
        else:
            self._segment_sums[0] += predictive
            self._segment_sums[1] += posterior
        label = int(np.argmax(posterior))
        if self._label is not None and label != self._label:
            # The filter's estimate of where the new label's run began, at most backdate back.
            begun = int(round(self._continuous.run_start(label)))
            cut = min(max(begun, self._first + 1, self._k - self.backdate + 1), self._k)
            rows = np.arange(cut, self._k + 1) % self.backdate
            moved = [self._history[0][rows].sum(axis=0), self._history[1][rows].sum(axis=0)]
            self._segment_sums = [a - b for a, b in zip(self._segment_sums, moved)]
            closed = self._segment_result(cut)
            if closed is not None and self._cut is None:   # push() returns one per sample
                self._cut = closed
            self._first, self._segment_sums = cut, moved
        self._label = label

    def _recognition(self, scores, posterior, frames, stamp, start, best):
        label = self.labels[best] if scores[best] >= self.threshold else UNKNOWN
        return Recognition(self.labels, scores - self.offsets, posterior, int(frames), label,
                           float(stamp), scores, float(start), winner=int(best))

    def _continuous_result(self):
        """Return the running result: the filter's posterior, scores over the last window."""
        n = min(self._k, self.window)
        scores = self._recent_sum / n
        posterior = self._continuous.posterior.copy()
        return self._recognition(scores, posterior, n, self._prev[0],
                                 self._stamp_of(self._k - n), int(np.argmax(posterior)))

    def _segment_result(self, end):
        """Return the segment of grid frames [first, end), or None if under min_duration_s."""
        n = end - self._first
        if self._segment_sums is None or n < self.min_frames:
            return None
        predictive, posterior = self._segment_sums
        return self._recognition(predictive / n, posterior / n, n, self._stamp_of(end - 1),
                                 self._stamp_of(self._first), self._label)
