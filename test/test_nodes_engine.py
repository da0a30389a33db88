"""The recognizer's ROS-free stream logic against batch scoring of the same frames."""
from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.engine import Rejected, StreamRecognizer
from fhmm_ros.library import Library, MotionModel
import numpy as np
import pytest
from streams import feed, JOINTS, RATE, wave


@pytest.fixture(scope='module')
def lib():
    rng = np.random.default_rng(0)
    models = []
    for label, freq in (('slow', 0.5), ('fast', 2.0)):
        X = [wave(freq, 60, rng, p) for p in (0.0, 0.3, 0.6)]
        model = FactorialHMM(n_chains=2, n_states=4, n_iter=10, random_state=0).fit(X)
        models.append(MotionModel(label, model, JOINTS, RATE))
    return Library(models)


def test_segment_scores_equal_batch_scores(lib):
    X = wave(2.0, 45, np.random.default_rng(1))
    engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0)
    feed(engine, X)
    result = engine.end_segment()
    expected = [m.model.score(X) / len(X) for m in lib]
    np.testing.assert_allclose(result.log_likelihoods, expected, rtol=1e-10)
    assert result.label == 'fast' and result.frames == len(X)


def test_a_faster_stream_is_resampled_onto_the_model_frames(lib):
    X = wave(0.5, 40, np.random.default_rng(2))
    t = np.arange(len(X)) / RATE
    fine_t = np.arange(0, t[-1] + 1e-9, 1 / 120.0)
    fine = np.stack([np.interp(fine_t, t, X[:, j]) for j in range(3)], axis=1)
    engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0)
    feed(engine, fine, rate=120.0)
    result = engine.end_segment()
    assert result.frames == len(X)
    np.testing.assert_allclose(result.log_likelihoods, [m.model.score(X) / len(X) for m in lib],
                               rtol=1e-9)


def test_a_slower_stream_is_interpolated(lib):
    X10 = wave(0.5, 12, np.random.default_rng(3))
    engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0)
    feed(engine, X10, rate=10.0)
    result = engine.end_segment()
    t10 = np.arange(len(X10)) / 10.0
    grid = np.arange(0, t10[-1] + 1e-9, 1 / RATE)
    X = np.stack([np.interp(grid, t10, X10[:, j]) for j in range(3)], axis=1)
    assert result.frames == len(X)
    np.testing.assert_allclose(result.log_likelihoods, [m.model.score(X) / len(X) for m in lib],
                               rtol=1e-9)


def test_window_length_stays_within_its_bounds(lib):
    engine = StreamRecognizer(lib, mode='window', window_s=1.0, n_filters=4,
                              min_duration_s=0.0)
    for k, y in enumerate(wave(2.0, 120, np.random.default_rng(4))):
        engine.push(1.0 + k / RATE, y)
        if k >= 30:
            assert 23 <= engine.frames <= 30
    scaled = StreamRecognizer(lib, mode='window', window_s=1.0, window_scales=(1, 2),
                              n_filters=4, min_duration_s=0.0)
    for k, y in enumerate(wave(2.0, 150, np.random.default_rng(4))):
        scaled.push(1.0 + k / RATE, y)
        assert scaled.frames <= min(k + 1, 60)     # the longest window's
        if k >= 60:
            assert 45 <= scaled.frames


def test_a_stamp_gap_closes_the_segment(lib):
    rng = np.random.default_rng(5)
    engine = StreamRecognizer(lib, mode='segment', gap_s=0.5, min_duration_s=0.0)
    closed = feed(engine, wave(2.0, 30, rng), start=1.0)
    closed += feed(engine, wave(0.5, 30, rng), start=3.0)
    assert [c.label for c in closed] == ['fast']
    assert closed[0].frames == 30 and closed[0].stamp == pytest.approx(1.0 + 29 / RATE)
    assert engine.end_segment().label == 'slow'


def test_window_mode_restarts_silently_after_a_gap(lib):
    rng = np.random.default_rng(6)
    engine = StreamRecognizer(lib, mode='window', gap_s=0.5, min_duration_s=0.0)
    assert feed(engine, wave(2.0, 30, rng), start=1.0) == []
    assert feed(engine, wave(0.5, 5, rng), start=3.0) == []
    assert engine.frames == 5


def test_stamps_going_back_a_little_are_refused_far_back_restart_the_stream(lib):
    rng = np.random.default_rng(7)
    engine = StreamRecognizer(lib, mode='segment', gap_s=0.5, min_duration_s=0.0)
    feed(engine, wave(2.0, 30, rng), start=10.0)
    with pytest.raises(Rejected) as info:
        engine.push(10.5, np.zeros(3))
    assert info.value.reason == 'stamp_not_increasing'
    with pytest.raises(Rejected):
        engine.push(10.0 + 29 / RATE, np.zeros(3))
    closed = engine.push(1.0, np.zeros(3))         # far back: a replay started again
    assert closed is not None and closed.frames == 30
    assert engine.restarts == 1 and engine.frames == 1


def test_nothing_is_reported_before_min_duration(lib):
    engine = StreamRecognizer(lib, mode='window', min_duration_s=0.5)
    feed(engine, wave(2.0, 14, np.random.default_rng(8)))
    assert engine.current() is None
    engine.push(1.0 + 14 / RATE, np.zeros(3))
    assert engine.current() is not None


def test_below_the_threshold_the_label_is_unknown(lib):
    engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0, threshold=1e9)
    feed(engine, wave(2.0, 20, np.random.default_rng(9)))
    result = engine.end_segment()
    assert result.label == 'unknown' and result.best == 'fast'
    assert result.posterior.sum() == pytest.approx(1.0)


def test_unknown_mode_is_refused(lib):
    with pytest.raises(ValueError, match='mode'):
        StreamRecognizer(lib, mode='batch')


# -- calibration, stream restarts, reset timing, automatic boundaries --------------------------
def calibrated(lib, offsets, thresholds):
    record = {'offsets': dict(zip(lib.labels, offsets)), 'threshold': thresholds}
    return Library(list(lib), records={'recognition': record})


def test_library_offsets_decide_the_winner_and_its_thresholds_the_unknown(lib):
    X = wave(2.0, 45, np.random.default_rng(10))
    raw = np.array([m.model.score(X) / len(X) for m in lib])
    margin = raw[1] - raw[0]                     # 'fast' wins by this much per frame
    assert margin > 0
    cal = calibrated(lib, [margin + 1.0, 0.0], {'segment': raw[1] + 0.5, 'window': 0.0})
    engine = StreamRecognizer(cal, mode='segment', min_duration_s=0.0)
    assert engine.threshold == pytest.approx(raw[1] + 0.5)
    feed(engine, X)
    result = engine.end_segment()
    np.testing.assert_allclose(result.log_likelihoods, raw, rtol=1e-10)
    np.testing.assert_allclose(result.scores, raw + [margin + 1.0, 0.0], rtol=1e-10)
    assert result.best == 'slow' and result.label == 'slow'     # offset moved the winner
    strict = StreamRecognizer(cal, mode='segment', min_duration_s=0.0, threshold=1e9)
    feed(strict, X)
    assert strict.end_segment().label == 'unknown'
    assert StreamRecognizer(lib, mode='window').threshold == -np.inf   # no record: never
    assert StreamRecognizer(cal, mode='window').threshold == 0.0
    with pytest.raises(ValueError, match='offsets'):
        StreamRecognizer(lib, offsets=[0.0])


def test_after_end_stream_a_stream_restarting_from_earlier_stamps_is_accepted(lib):
    rng = np.random.default_rng(11)
    engine = StreamRecognizer(lib, mode='segment', gap_s=0.5, min_duration_s=0.0)
    feed(engine, wave(2.0, 30, rng), start=1.0)   # last stamp 1.967 s
    with pytest.raises(Rejected):                  # 0.27 s back (< gap_s), no silence
        engine.push(1.7, np.zeros(3))
    closed = engine.end_stream()                   # the node saw a silence longer than gap_s
    assert closed.frames == 30
    X = wave(0.5, 40, rng)
    feed(engine, X, start=1.7)                     # the same source starts again earlier
    assert engine.restarts == 1
    result = engine.end_segment()
    assert result.frames == len(X)
    np.testing.assert_allclose(result.log_likelihoods, [m.model.score(X) / len(X) for m in lib],
                               rtol=1e-10)


def test_a_reset_takes_effect_between_the_samples_either_side_of_it(lib):
    """No frame lost or gained: the closed segment ends with the last sample before it."""
    rng = np.random.default_rng(12)
    A, B = wave(2.0, 37, rng), wave(0.5, 41, rng)
    engine = StreamRecognizer(lib, mode='segment', gap_s=0.5, min_duration_s=0.0)
    feed(engine, A, start=1.0)
    first = engine.end_segment()                   # ~/reset between A's last and B's first
    feed(engine, B, start=1.0 + len(A) / RATE)     # B continues the stamps: no gap
    second = engine.end_segment()
    assert (first.frames, second.frames) == (len(A), len(B))
    for result, X in ((first, A), (second, B)):
        np.testing.assert_allclose(result.log_likelihoods,
                                   [m.model.score(X) / len(X) for m in lib], rtol=1e-10)
    assert first.stamp == pytest.approx(1.0 + (len(A) - 1) / RATE)
    assert second.start == pytest.approx(1.0 + len(A) / RATE)


def test_label_boundaries_cut_a_continuous_stream_into_its_motions(lib):
    rng = np.random.default_rng(13)
    parts = [wave(0.5, 60, rng), wave(2.0, 60, rng), wave(0.5, 60, rng, 0.3)]
    X = np.concatenate(parts)
    engine = StreamRecognizer(lib, mode='segment', window_s=1.0, gap_s=0.5,
                              min_duration_s=0.0, boundaries='labels', hold_s=0.3)
    closed = feed(engine, X)
    closed.append(engine.end_segment())
    assert [c.label for c in closed] == ['slow', 'fast', 'slow']
    assert sum(c.frames for c in closed) == len(X)             # no frame lost or gained
    cuts = np.cumsum([c.frames for c in closed])[:-1]
    assert np.all(np.abs(cuts - [60, 120]) <= 15), cuts         # within 0.5 s
    k = 0
    for c in closed:                  # each segment scores exactly its frames from the start
        seg = X[k:k + c.frames]
        np.testing.assert_allclose(c.log_likelihoods,
                                   [m.model.score(seg) / len(seg) for m in lib], rtol=1e-9)
        assert c.start == pytest.approx(1.0 + k / RATE)
        k += c.frames
    assert engine.pending == 0


def test_label_boundaries_keep_the_segment_a_bounded_delay_behind(lib):
    engine = StreamRecognizer(lib, mode='segment', window_s=1.0, min_duration_s=0.0,
                              boundaries='labels', hold_s=0.3)
    done = 0
    for k, y in enumerate(np.concatenate([wave(f, 60, np.random.default_rng(14))
                                          for f in (0.5, 2.0, 0.5, 2.0)])):
        closed = engine.push(1.0 + k / RATE, y)
        done += 0 if closed is None else closed.frames
        assert engine.pending <= engine.delay
        assert done + engine.frames + engine.pending == k + 1     # every frame accounted for
    assert done > 0
    with pytest.raises(ValueError, match='boundaries'):
        StreamRecognizer(lib, mode='segment', boundaries='magic')


def test_window_scales_score_the_mean_per_frame_of_each_window_length(lib):
    X = np.concatenate([wave(0.5, 50, np.random.default_rng(15)),
                        wave(2.0, 40, np.random.default_rng(16))])
    both = StreamRecognizer(lib, mode='window', window_s=0.5, window_scales=(1, 3),
                            min_duration_s=0.0)
    alone = [StreamRecognizer(lib, mode='window', window_s=w, min_duration_s=0.0)
             for w in (0.5, 1.5)]
    for k, y in enumerate(X):
        for engine in (both, *alone):
            engine.push(1.0 + k / RATE, y)
        r, parts = both.current(), [e.current() for e in alone]
        np.testing.assert_allclose(r.log_likelihoods,
                                   (parts[0].log_likelihoods + parts[1].log_likelihoods) / 2,
                                   rtol=1e-12)
        assert r.frames == parts[1].frames and r.start == pytest.approx(parts[1].start)
    assert both.current().best == 'fast'
    one = StreamRecognizer(lib, mode='window', window_s=0.5, window_scales=(1,))
    plain = StreamRecognizer(lib, mode='window', window_s=0.5)
    for k, y in enumerate(X):
        one.push(1.0 + k / RATE, y)
        plain.push(1.0 + k / RATE, y)
    assert np.array_equal(one.current().log_likelihoods, plain.current().log_likelihoods)


def test_window_scales_come_from_the_library_record_unless_given(lib):
    scaled = Library(list(lib), records={'recognition': {'window_scales': [1, 2.5]}})
    assert StreamRecognizer(scaled, mode='window').window_scales == (1.0, 2.5)
    assert StreamRecognizer(scaled, window_scales=[1]).window_scales == (1.0,)
    assert StreamRecognizer(lib, mode='window').window_scales == (1.0,)
    for bad in ([], [1, 0], [1, float('nan')]):
        with pytest.raises(ValueError, match='window_scales'):
            StreamRecognizer(lib, window_scales=bad)


def test_switching_boundaries_cut_where_the_switching_filter_changes_label(lib):
    rng = np.random.default_rng(17)
    X = np.concatenate([wave(0.5, 60, rng), wave(2.0, 60, rng), wave(0.5, 60, rng, 0.3)])
    engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0, boundaries='switching',
                              switch=1e-3, scale=0.1)
    assert engine.continuous == {'switch': 1e-3, 'scale': 0.1, 'entry': 'start',
                                 'end_switch': None}
    closed = []
    for k, y in enumerate(X):
        result = engine.push(1.0 + k / RATE, y)
        assert engine.pending <= engine.delay
        if result is not None:
            closed.append(result)
    closed.append(engine.end_segment())
    assert [c.label for c in closed] == ['slow', 'fast', 'slow']
    assert sum(c.frames for c in closed) == len(X)             # no frame lost or gained
    cuts = np.cumsum([c.frames for c in closed])[:-1]
    assert np.all(np.abs(cuts - [60, 120]) <= 15), cuts
    k = 0
    for c in closed:                  # each segment is scored whole, from the start states
        seg = X[k:k + c.frames]
        np.testing.assert_allclose(c.log_likelihoods,
                                   [m.model.score(seg) / len(seg) for m in lib], rtol=1e-9)
        k += c.frames


def test_a_switching_cut_that_would_close_a_segment_under_min_segment_s_is_not_made(lib):
    rng = np.random.default_rng(17)
    X = np.concatenate([wave(0.5, 60, rng), wave(2.0, 60, rng), wave(0.5, 60, rng, 0.3)])
    options = {'mode': 'segment', 'min_duration_s': 0.0, 'boundaries': 'switching',
               'switch': 1e-3, 'scale': 0.1}

    def segments(engine):
        closed = [r for k, y in enumerate(X) if (r := engine.push(1.0 + k / RATE, y))]
        return closed + [engine.end_segment()]

    free = segments(StreamRecognizer(lib, **options))
    assert [c.label for c in free] == ['slow', 'fast', 'slow']
    # the first cut (near frame 60) would close a segment shorter than 2.5 s: the segment
    # goes on through 'fast', and the next change cuts it, at the same place as before
    shortest = StreamRecognizer(lib, min_segment_s=2.5, **options)
    assert shortest.min_segment == int(np.ceil(2.5 * RATE))
    merged = segments(shortest)
    assert len(merged) == 2 and sum(c.frames for c in merged) == len(X)
    assert merged[0].frames == free[0].frames + free[1].frames
    head = X[:merged[0].frames]          # scored whole, from the start states
    np.testing.assert_allclose(merged[0].log_likelihoods,
                               [m.model.score(head) / len(head) for m in lib], rtol=1e-9)
    assert merged[1].label == 'slow'
    # the library's segment record gives it; an explicit value wins; a bad one is refused
    cal = Library(list(lib), records={'recognition': {'segment_switching': {
        'switch': 1e-3, 'scale': 0.1, 'min_segment_s': 2.5}}})
    assert StreamRecognizer(cal, mode='segment', boundaries='switching').min_segment_s == 2.5
    assert StreamRecognizer(cal, mode='segment', boundaries='switching',
                            min_segment_s=0.5).min_segment_s == 0.5
    for bad in (-1.0, float('nan')):
        with pytest.raises(ValueError, match='min_segment_s'):
            StreamRecognizer(lib, min_segment_s=bad, **options)


def _switching_segments(engine, X):
    """Push X, then end the segment; return every closed segment in the order handed out."""
    closed = feed(engine, X)
    last = engine.end_segment()
    while last is not None:
        closed.append(last)
        last = engine.pop_closed()
    return closed


def _total(segment):
    return float(np.max(segment.scores)) * segment.frames


def _slow_fast_slow():
    """Return three motions back to back and switching-boundary options that cut them."""
    rng = np.random.default_rng(17)
    X = np.concatenate([wave(0.5, 60, rng), wave(2.0, 60, rng), wave(0.5, 60, rng, 0.3)])
    return X, {'mode': 'segment', 'min_duration_s': 0.0, 'boundaries': 'switching',
               'switch': 1e-3, 'scale': 0.1}


def test_a_short_switching_segment_merges_with_the_next_when_one_model_explains_both(lib):
    X, options = _slow_fast_slow()
    free = _switching_segments(StreamRecognizer(lib, **options), X)
    assert [c.label for c in free] == ['slow', 'fast', 'slow']
    first, second = free[0], free[1]
    both = X[:first.frames + second.frames]
    merged_total = max(m.model.score(both) for m in lib)
    need = (_total(first) + _total(second) - merged_total) / first.frames   # the oracle
    assert need > 0                       # two models explain two motions better than one
    short = {'merge_s': (first.frames + 0.5) / RATE, **options}   # only the first is short
    assert second.frames >= first.frames + 1 and free[2].frames < first.frames
    kept = _switching_segments(StreamRecognizer(lib, merge_nats=need * 0.99, **short), X)
    assert len(kept) == 3                 # apart: the same segments, in order, none lost
    for a, b in zip(kept, free):
        assert (a.label, a.frames, a.start, a.stamp) == (b.label, b.frames, b.start, b.stamp)
        np.testing.assert_allclose(a.log_likelihoods, b.log_likelihoods, rtol=1e-12)
    joined = _switching_segments(StreamRecognizer(lib, merge_nats=need * 1.01, **short), X)
    assert len(joined) == 2 and sum(c.frames for c in joined) == len(X)
    assert joined[0].frames == len(both) and joined[0].start == first.start
    assert joined[0].stamp == second.stamp
    np.testing.assert_allclose(joined[0].log_likelihoods,       # scored whole, from the start
                               [m.model.score(both) / len(both) for m in lib], rtol=1e-9)
    assert (joined[1].label, joined[1].frames) == (free[2].label, free[2].frames)
    # merge_s below the first segment's length: nothing is held, whatever merge_nats
    long = _switching_segments(StreamRecognizer(lib, merge_s=first.frames / RATE - 0.1,
                                                merge_nats=1e9, **options), X)
    assert [(c.label, c.frames) for c in long] == [(c.label, c.frames) for c in free]


def test_a_held_segment_comes_out_at_the_next_close_or_the_end_of_the_stream(lib):
    X, options = _slow_fast_slow()
    free = _switching_segments(StreamRecognizer(lib, **options), X)
    engine = StreamRecognizer(lib, merge_s=10.0, merge_nats=0.0, **options)  # all are short
    closed = feed(engine, X)
    # the first is held until the second closes; they stay apart (nats 0): the first goes
    # out and the second is held in its turn, until the stream ends
    assert [(c.label, c.frames) for c in closed] == [(free[0].label, free[0].frames)]
    assert engine.holding
    out = [engine.end_stream()]                # the end of a stream holds nothing back
    out.append(engine.pop_closed())
    assert [(c.label, c.frames, c.start) for c in out] == [
        (c.label, c.frames, c.start) for c in free[1:]]
    assert engine.pop_closed() is None and not engine.holding
    cal = Library(list(lib), records={'recognition': {'segment_switching': {
        'switch': 1e-3, 'scale': 0.1, 'merge_s': 1.5, 'merge_nats': 8.0}}})
    got = StreamRecognizer(cal, mode='segment', boundaries='switching')
    assert (got.merge_s, got.merge_nats, got.merge_frames) == (1.5, 8.0, int(1.5 * RATE))
    assert StreamRecognizer(cal, mode='segment', boundaries='switching',
                            merge_s=0.0).merge_frames == 0
    assert StreamRecognizer(cal, mode='segment').merge_frames == 0     # gap boundaries
    for bad in ({'merge_s': -1.0}, {'merge_nats': float('nan')}, {'merge_s': float('inf')}):
        with pytest.raises(ValueError, match='merge_s and merge_nats'):
            StreamRecognizer(lib, **bad, **options)


def test_switching_boundaries_take_the_librarys_segment_record_else_its_continuous_one(lib):
    both = {'continuous': {'switch': 1e-4, 'scale': 0.01, 'entry': 'uniform'},
            'segment_switching': {'switch': 1e-2, 'scale': 0.1, 'entry': 'start'}}
    only = {'continuous': both['continuous']}
    for record, expected in ((both, both['segment_switching']), (only, only['continuous'])):
        cal = Library(list(lib), records={'recognition': record})
        engine = StreamRecognizer(cal, mode='segment', boundaries='switching')
        assert engine.continuous == {**expected, 'end_switch': None}
        assert StreamRecognizer(cal, mode='continuous').continuous == {
            **both['continuous'], 'end_switch': None}


def test_a_window_label_map_decides_the_winner_and_its_probabilities_the_posterior(lib):
    from fhmm_ros.core.label_map import LabelMap
    X = wave(2.0, 45, np.random.default_rng(20))
    plain = StreamRecognizer(lib, mode='window', window_s=1.0)
    feed(plain, X)
    assert plain.current().best == 'fast' and plain.label_map is None
    # a map whose bias outweighs any score difference turns every window into 'slow'
    swap = LabelMap(('fast', 'slow'), np.eye(2), np.array([0.0, 1e6]))
    mapped = Library(list(lib), records={'recognition': {'window_map': swap.record(),
                                                         'threshold': {'window': -1e9}}})
    engine = StreamRecognizer(mapped, mode='window', window_s=1.0)
    feed(engine, X)
    r, p = engine.current(), plain.current()
    assert r.best == 'slow' and r.label == 'slow' and r.winner == lib.labels.index('slow')
    np.testing.assert_array_equal(r.scores, p.scores)       # the scores are unchanged
    np.testing.assert_allclose(r.posterior, swap.for_labels(lib.labels).probabilities(
        r.scores))
    assert r.best_score == r.scores[lib.labels.index('slow')]
    # the threshold applies to the map's winner's score
    strict = StreamRecognizer(mapped, mode='window', window_s=1.0,
                              threshold=float(r.scores[lib.labels.index('slow')]) + 1e-9)
    feed(strict, X)
    assert strict.current().label == 'unknown'
    # off on request, in the other modes, and for a library with other labels
    off = StreamRecognizer(mapped, mode='window', window_s=1.0, label_map=False)
    assert off.label_map is None
    assert StreamRecognizer(mapped, mode='segment').label_map is None
    other = LabelMap(('fast', 'jump'), np.eye(2), np.zeros(2))
    stale = Library(list(lib), records={'recognition': {'window_map': other.record()}})
    assert StreamRecognizer(stale, mode='window').label_map is None
    with pytest.raises(ValueError, match='label_map'):
        StreamRecognizer(lib, mode='window', label_map=other)
