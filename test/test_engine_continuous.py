"""The engine's continuous mode: the switching filter on the frame grid, cut where it changes."""
from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.continuous import ContinuousScorer
from fhmm_ros.core.engine import Rejected, StreamRecognizer
from fhmm_ros.core.online import frame_log_densities
from fhmm_ros.library import Library, MotionModel
from hypothesis import example, given
import numpy as np
import pytest
from streams import JOINTS, RATE, wave
from test_fuzz_engine import CLEAN, FUZZ, GAP_S, LIB as SHIPPED, stamp_streams

SHIFT = {'slow': 0.0, 'fast': 1.5}    # the two motions differ in pose as well as speed


@pytest.fixture(scope='module')
def lib():
    rng = np.random.default_rng(0)
    models = []
    for label, freq in (('slow', 0.5), ('fast', 2.0)):
        X = [wave(freq, 60, rng, p) + SHIFT[label] for p in (0.0, 0.3, 0.6)]
        model = FactorialHMM(n_chains=2, n_states=4, n_iter=10, random_state=0).fit(X)
        models.append(MotionModel(label, model, JOINTS, RATE))
    return Library(models)


def fuzz_engine(library):
    return StreamRecognizer(library, mode='continuous', window_s=1.0, gap_s=GAP_S,
                            min_duration_s=0.2)


def feed(engine, X, start=1.0):
    closed, live = [], []
    for k, y in enumerate(X):
        result = engine.push(start + k / RATE, y)
        if result is not None:
            closed.append(result)
        live.append(engine.current())
    return closed, live


def test_results_are_the_switching_filter_on_scaled_emissions(lib):
    X = np.concatenate([wave(0.5, 40, np.random.default_rng(1)),
                        wave(2.0, 40, np.random.default_rng(2)) + SHIFT['fast']])
    engine = StreamRecognizer(lib, mode='continuous', window_s=0.5, min_duration_s=0.0,
                              switch=0.01, scale=0.2, entry='uniform')
    models = [m.model for m in lib]
    oracle = ContinuousScorer(models, 0.01, 'uniform', scale=0.2)
    _, live = feed(engine, X)
    recent = []
    for y, result in zip(X, live):
        post = oracle.update([frame_log_densities(m, y) for m in models])
        recent = (recent + [oracle.log_predictive / 0.2])[-15:]
        np.testing.assert_allclose(result.posterior, post, rtol=0, atol=1e-12)
        np.testing.assert_allclose(result.scores, np.mean(recent, axis=0), rtol=1e-10)
        assert result.label == lib.labels[int(np.argmax(post))] == result.best
        assert result.frames == len(recent)
    assert live[30].label == 'slow' and live[-1].label == 'fast'


def test_a_label_change_cuts_the_segment_where_the_new_run_began(lib):
    X = np.concatenate([wave(0.5, 45, np.random.default_rng(3)),
                        wave(2.0, 45, np.random.default_rng(4)) + SHIFT['fast']])
    engine = StreamRecognizer(lib, mode='continuous', min_duration_s=0.3, scale=0.03,
                              switch=0.01)
    closed, live = feed(engine, X)
    labels = [r.label for r in live[9:]]
    changes = [k + 9 for k in range(1, len(labels)) if labels[k] != labels[k - 1]]
    assert len(closed) == len(changes) == 1
    first, last = closed[0], engine.end_segment()
    assert first.label == first.best == 'slow' and first.start == pytest.approx(1.0)
    assert first.best_score == first.scores[lib.labels.index('slow')]
    assert last.label == last.best == 'fast'
    assert last.stamp == pytest.approx(1.0 + (len(X) - 1) / RATE)
    cut = round((last.start - 1.0) * RATE)
    assert first.stamp == pytest.approx(1.0 + (cut - 1) / RATE)
    assert first.frames + last.frames == len(X)
    assert abs(cut - 45) <= 2 and cut < changes[0]    # near the true boundary, before the change
    # the segment's scores are its own frames' mean predictive scores
    whole = StreamRecognizer(lib, mode='continuous', min_duration_s=0.3, scale=0.03,
                             switch=0.01, window_s=cut / RATE)
    _, again = feed(whole, X[:cut])
    np.testing.assert_allclose(first.scores, again[-1].scores, rtol=1e-9)


def test_a_gap_restarts_the_filter(lib):
    rng = np.random.default_rng(5)
    A, B = wave(0.5, 40, rng), wave(2.0, 30, rng) + SHIFT['fast']
    engine = StreamRecognizer(lib, mode='continuous', min_duration_s=0.0, gap_s=0.5)
    feed(engine, A)
    closed, live = feed(engine, B, start=10.0)
    fresh = StreamRecognizer(lib, mode='continuous', min_duration_s=0.0)
    _, expected = feed(fresh, B, start=10.0)
    assert closed and closed[0].label == 'slow' and closed[0].frames == 40
    for a, b in zip(live, expected):
        np.testing.assert_array_equal(a.posterior, b.posterior)
    engine.end_segment()
    assert engine.frames == 0 and engine.current() is None


def test_library_calibration_sets_the_parameters_and_the_threshold(lib):
    record = {'continuous': {'switch': 0.02, 'scale': 0.5, 'entry': 'uniform'},
              'threshold': {'continuous': 1e9, 'window': 0.0}}
    cal = Library(list(lib), records={'recognition': record})
    engine = StreamRecognizer(cal, mode='continuous', min_duration_s=0.0)
    assert engine.continuous == {**record['continuous'], 'end_switch': None}
    assert engine.threshold == 1e9
    _, live = feed(engine, wave(2.0, 20, np.random.default_rng(6)) + SHIFT['fast'])
    last = live[-1]
    assert last.label == 'unknown' and last.best == lib.labels[int(np.argmax(last.posterior))]
    assert last.best_score == last.scores[lib.labels.index(last.best)] < 1e9
    own = StreamRecognizer(cal, mode='continuous', switch=0.1, scale=1.0, threshold=-1e9)
    assert own.continuous == {'switch': 0.1, 'scale': 1.0, 'entry': 'uniform', 'end_switch': None}
    with pytest.raises(ValueError, match='scale'):
        StreamRecognizer(lib, mode='continuous', scale=0.0)
    with pytest.raises(ValueError, match='switch'):
        StreamRecognizer(lib, mode='continuous', switch=1.0)


def follows(live, X, models, oracle, other):
    """Assert the live posteriors are the oracle filter's; return whether `other`'s differ."""
    differs = False
    for y, result in zip(X, live):
        log_bs = [frame_log_densities(m, y) for m in models]
        post = oracle.update(log_bs)
        differs |= not np.allclose(other.update(log_bs), post, atol=1e-6)
        np.testing.assert_allclose(result.posterior, post, rtol=0, atol=1e-12)
    return differs


def test_an_end_switch_uses_each_models_stored_end_states(lib):
    """end_switch: the filter's hazard is high at the end states the library recorded per model."""
    ends = {'slow': [[3, 1, 0.7], [3, 3, 0.3]], 'fast': [[2, 3, 1.0]]}
    with_ends = Library([MotionModel(m.label, m.model, m.joint_names, m.rate_hz,
                                     provenance={'end_states': ends[m.label]}) for m in lib])
    record = {'continuous': {'switch': 1e-4, 'scale': 0.2, 'entry': 'start', 'end_switch': 0.05}}
    cal = Library(list(with_ends), records={'recognition': record})
    X = np.concatenate([wave(0.5, 40, np.random.default_rng(7)),
                        wave(2.0, 40, np.random.default_rng(8)) + SHIFT['fast']])
    engine = StreamRecognizer(cal, mode='continuous', window_s=0.5, min_duration_s=0.0)
    assert engine.continuous == record['continuous']
    models = [m.model for m in lib]
    weights = []
    for m in models:
        w = np.zeros(16)
        for i, j, x in ends[lib.labels[len(weights)]]:
            w[4 * i + j] = x
        weights.append(w)
    oracle = ContinuousScorer(models, 1e-4, 'start', scale=0.2, end_switch=0.05,
                              end_weights=weights)
    plain = ContinuousScorer(models, 1e-4, 'start', scale=0.2)
    _, live = feed(engine, X)
    assert follows(live, X, models, oracle, plain)        # the end states change the filter
    # the segment mode's switching boundaries take the same record key's fallback
    seg = StreamRecognizer(cal, mode='segment', boundaries='switching')
    assert seg.continuous == record['continuous']


def test_a_model_without_stored_end_states_ends_where_its_chains_do(lib):
    """No end_states (a hand-built library): left-to-right chains end in their last states."""
    record = {'continuous': {'switch': 1e-4, 'scale': 0.2, 'entry': 'start', 'end_switch': 0.05}}
    cal = Library(list(lib), records={'recognition': record})
    X = np.concatenate([wave(0.5, 40, np.random.default_rng(7)),
                        wave(2.0, 40, np.random.default_rng(8)) + SHIFT['fast']])
    engine = StreamRecognizer(cal, mode='continuous', window_s=0.5, min_duration_s=0.0)
    models = [m.model for m in lib]
    last = np.eye(16)[15]            # both chains (4 states, left-to-right) in their last state
    oracle = ContinuousScorer(models, 1e-4, 'start', scale=0.2, end_switch=0.05,
                              end_weights=[last, last])
    anywhere = ContinuousScorer(models, 1e-4, 'start', scale=0.2, end_switch=0.05)
    _, live = feed(engine, X)
    assert follows(live, X, models, oracle, anywhere)     # not end_switch in every state


@FUZZ
@given(stream=stamp_streams)
@example(stream=(0.0, [0.0, 0.09375, 0.09375]))   # a segment long enough to close at the restart
def test_fuzzed_stamps_are_refused_and_recovered_from_as_in_the_other_modes(stream):
    start, step_list = stream
    shipped = SHIPPED
    eng = fuzz_engine(shipped)
    window = int(round(1.0 * shipped.rate_hz))
    last = None
    stamp = start
    for k, step in enumerate(step_list):
        stamp = stamp + step if k else stamp
        refused = last is not None and not stamp > last and last - stamp <= GAP_S
        scored = eng.frames_scored
        try:
            closed = eng.push(stamp, CLEAN[k % len(CLEAN)])
        except Rejected as exc:
            assert refused and exc.reason == 'stamp_not_increasing'
            continue
        assert not refused
        if closed is not None:
            assert closed.frames >= eng.min_frames and np.all(np.isfinite(closed.scores))
        assert eng.frames_scored - scored <= GAP_S * shipped.rate_hz + 1, 'bounded work'
        result = eng.current()
        if result is not None:
            assert result.stamp == stamp and 1 <= result.frames <= window
            assert np.all(np.isfinite(result.scores))
            assert result.posterior.sum() == pytest.approx(1.0)
        last = stamp
    far = last - 1e6 if last > 0 else last + 1e6     # far away: the stream starts over
    fresh = fuzz_engine(shipped)
    for k, y in enumerate(CLEAN):
        a, b = eng.push(far + k / shipped.rate_hz, y), fresh.push(far + k / shipped.rate_hz, y)
        if k == 0:     # the restart closes the old stream's segment, if it is long enough
            assert b is None and (a is None or a.frames >= eng.min_frames)
        else:
            assert (a is None) == (b is None)
        ra, rb = eng.current(), fresh.current()
        assert (ra is None) == (rb is None)
        if ra is not None:
            assert ra.label == rb.label and ra.frames == rb.frames
            np.testing.assert_array_equal(ra.posterior, rb.posterior)
