"""
Property-based fuzzing of the recognizer's stream logic (StreamRecognizer, no ROS).

Any sequence of stamps (on time, repeated, a little or far back, jumping, at any magnitude a
ROS stamp can have) with joint vectors: the engine refuses exactly the stamps the rule in
docs/ros.md refuses, puts the accepted ones on the 30 Hz grid from each segment's first stamp,
keeps the (longest) window within its bounds, never does more than gap_s of frames for one
sample, and after a restart scores a clean motion exactly as a fresh engine does.
"""
import math

from fhmm_ros.core.engine import Rejected, StreamRecognizer
from fhmm_ros.library import load_library
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest

LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
RATE = LIB.rate_hz
GAP_S = 0.5
WINDOW_S = 1.0
N_FILTERS = 4
FUZZ = settings(max_examples=100, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])
RNG = np.random.default_rng(0)
CLEAN = np.cumsum(RNG.normal(0, 0.02, (45, len(LIB.joint_names))), axis=0)

steps = st.one_of(
    st.floats(1e-4, 0.1), st.floats(1e-4, 0.1), st.floats(1e-4, 0.1),   # on time
    st.just(0.0),                                                        # repeated
    st.floats(-GAP_S, 0.0),                                              # a little back
    st.floats(-1e5, -GAP_S - 1e-6),                                      # far back: restart
    st.floats(GAP_S + 1e-6, 1e5),                                        # a gap
)
stamp_streams = st.tuples(st.floats(-2.0**31, 2.0**31 - 1, allow_nan=False),
                          st.lists(steps, min_size=1, max_size=80))


def engine(mode):
    return StreamRecognizer(LIB, mode=mode, window_s=WINDOW_S, n_filters=N_FILTERS,
                            gap_s=GAP_S, min_duration_s=0.2)


def grid_frames(first, stamp):
    """Return the grid frames from a segment's first stamp up to stamp (the engine's snap)."""
    dt = 1.0 / RATE
    return int(math.floor((stamp - first + 1e-3 * dt) / dt)) + 1


def check_stream(mode, start, step_list):
    eng = engine(mode)
    window = int(round(max(eng.window_scales) * WINDOW_S * RATE))   # the longest window's
    stride = window // N_FILTERS
    last, first, stamp = None, None, start
    for k, step in enumerate(step_list):
        stamp = stamp + step if k else stamp
        y = CLEAN[k % len(CLEAN)]
        refused = last is not None and not stamp > last and last - stamp <= GAP_S
        scored = eng.frames_scored
        try:
            closed = eng.push(stamp, y)
        except Rejected as exc:
            assert refused and exc.reason == 'stamp_not_increasing'
            continue
        assert not refused, (stamp, last)
        opens = last is None or not stamp > last or stamp - last > GAP_S
        if opens:
            if closed is not None:
                assert mode == 'segment' and closed.frames >= eng.min_frames
                assert np.all(np.isfinite(closed.log_likelihoods))
            first = stamp
        else:
            assert closed is None
        assert eng.frames_scored - scored <= GAP_S * RATE + 1, 'bounded work per sample'
        total = grid_frames(first, stamp)
        if mode == 'segment':
            assert eng.frames == total
        else:
            assert eng.frames == total if total <= window else window - stride < eng.frames
            assert eng.frames <= window
        result = eng.current()
        if result is not None:
            assert result.frames == eng.frames and result.stamp == stamp
            assert np.all(np.isfinite(result.log_likelihoods))
            assert result.posterior.sum() == pytest.approx(1.0)
        last = stamp
    return eng, last


def clean_results(eng, start):
    """Return the Recognitions of CLEAN at the model rate from start, plus the closed segment."""
    out = []
    for k, y in enumerate(CLEAN):
        eng.push(start + k / RATE, y)
        if eng.current() is not None:
            out.append(eng.current())
    out.append(eng.end_segment())
    return out


def same(results, reference):
    assert len(results) == len(reference)
    for r, ref in zip(results, reference):
        assert r.label == ref.label and r.frames == ref.frames
        np.testing.assert_array_equal(r.log_likelihoods, ref.log_likelihoods)


@pytest.mark.parametrize('mode', ['window', 'segment'])
@FUZZ
@given(stream=stamp_streams)
def test_stamps_are_refused_gridded_and_recovered_from_as_documented(mode, stream):
    eng, last = check_stream(mode, *stream)
    start = last - 1e6 if last > 0 else last + 1e6     # far away: the stream starts over
    same(clean_results(eng, start), clean_results(engine(mode), start))
