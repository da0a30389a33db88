"""Duration statistics and end states of training takes, and the model-derived fallback."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.durations import (chain_expected_frames, duration_stats, end_states,
                                     expected_frames, final_state_weights, generation_stats,
                                     stored_end_weights, stored_or_final_end_weights,
                                     stored_stats, typical_frames)
import numpy as np
import pytest


def left_to_right(stays):
    """Left-to-right matrix with self-transitions `stays` and an absorbing last state."""
    n = len(stays) + 1
    A = np.zeros((n, n))
    for i, a in enumerate(stays):
        A[i, i], A[i, i + 1] = a, 1 - a
    A[-1, -1] = 1.0
    return A


def hmm_with_means(A, means):
    model = GaussianHMM(n_states=len(A))
    model.startprob_ = np.eye(len(A))[0]
    model.transmat_ = A
    model.means_ = np.asarray(means, float)
    model.covars_ = np.full_like(model.means_, 0.01)
    return model


def test_duration_stats_in_frames_and_seconds():
    stats = duration_stats([30, 60, 90], 30.0)
    assert stats['mean_frames'] == 60.0 and stats['mean_s'] == 2.0
    assert stats['min_frames'] == 30.0 and stats['max_s'] == 3.0
    assert stats['std_frames'] == pytest.approx(np.std([30, 60, 90]))
    assert stats['n_takes'] == 3
    with pytest.raises(ValueError, match='lengths'):
        duration_stats([], 30.0)
    with pytest.raises(ValueError, match='rate_hz'):
        duration_stats([3], 0.0)


def test_expected_frames_is_the_sum_of_geometric_stays_plus_the_absorbing_frame():
    stays = [0.5, 0.75, 0.9]
    oracle = sum(1 / (1 - a) for a in stays) + 1
    assert chain_expected_frames(np.eye(4)[0], left_to_right(stays)) == pytest.approx(oracle)


def test_expected_frames_matches_simulated_absorption_times():
    A = left_to_right([0.6, 0.8])
    A[0, 2], A[0, 1] = 0.1, 0.3     # a skip
    rng = np.random.default_rng(0)
    lengths = []
    for _ in range(20000):
        s, n = 0, 1
        while s != 2:
            s = rng.choice(3, p=A[s])
            n += 1
        lengths.append(n)
    assert chain_expected_frames(np.eye(3)[0], A) == pytest.approx(np.mean(lengths), rel=0.02)


def test_expected_frames_of_an_fhmm_is_its_slowest_chain():
    model = FactorialHMM(n_chains=2, n_states=3)
    model.startprob_ = [np.eye(3)[0]] * 2
    model.transmat_ = [left_to_right([0.5, 0.5]), left_to_right([0.9, 0.9])]
    model.means_ = [np.zeros((3, 1))] * 2
    model.covars_ = np.ones(1)
    assert expected_frames(model) == pytest.approx(21.0)


def test_typical_frames_prefers_stored_statistics_and_falls_back_to_the_model():
    model = hmm_with_means(left_to_right([0.5, 0.5]), [[0.0], [1.0], [2.0]])
    assert typical_frames(model, {'durations': duration_stats([40, 50], 30.0)}) == 45
    assert typical_frames(model, {}) == 5           # 2 + 2 + the absorbing frame
    assert typical_frames(model, {'durations': {'mean_frames': 'x'}}) == 5
    assert typical_frames(model, {'frames': 100, 'takes': ['a', 'b', 'c', 'd']}) == 25
    assert stored_stats({'durations': {'mean_frames': float('nan')}}) is None


def test_end_states_find_where_the_takes_end():
    model = hmm_with_means(left_to_right([0.8, 0.8]), [[0.0], [1.0], [2.0]])
    takes = [np.r_[np.zeros(5), np.ones(6)][:, None], np.r_[np.zeros(4), np.ones(3)][:, None]]
    e = end_states(model, takes)
    assert e.sum() == pytest.approx(1.0)
    assert int(np.argmax(e)) == 1 and e[1] > 0.99


def test_generation_stats_round_trip_through_a_provenance():
    model = hmm_with_means(left_to_right([0.8, 0.8]), [[0.0], [1.0], [2.0]])
    takes = [np.r_[np.zeros(5), np.ones(3), 2 * np.ones(2)][:, None],
             np.r_[np.zeros(4), np.ones(6)][:, None]]
    stats = generation_stats(model, takes, 30.0)
    assert stats['durations']['n_takes'] == 2
    np.testing.assert_allclose(stored_end_weights(model, stats), end_states(model, takes),
                               atol=1e-5)
    assert stored_end_weights(model, {}) is None            # an old library
    assert stored_end_weights(model, {'end_states': [[7, 1.0]]}) is None   # no such state


def test_without_stored_end_states_a_left_to_right_chain_ends_in_its_last_state():
    lr = hmm_with_means(left_to_right([0.8, 0.8]), [[0.0], [1.0], [2.0]])
    np.testing.assert_array_equal(final_state_weights(lr), [0, 0, 1])
    ergodic = hmm_with_means(np.full((3, 3), 1 / 3), [[0.0], [1.0], [2.0]])
    np.testing.assert_allclose(final_state_weights(ergodic), np.full(3, 1 / 3))
    # chains (left-to-right of 3, ergodic of 2): the joint order is chain 0 slowest
    model = FactorialHMM(n_chains=2, n_states=[3, 2])
    model.startprob_ = [np.eye(3)[0], np.full(2, 0.5)]
    model.transmat_ = [left_to_right([0.8, 0.8]), np.full((2, 2), 0.5)]
    model.means_ = [np.zeros((3, 1)), np.zeros((2, 1))]
    model.covars_ = np.ones(1)
    e = final_state_weights(model)
    expect = np.zeros((3, 2))
    expect[2, :] = 0.5
    np.testing.assert_allclose(e, expect.ravel())
    # the stored end states win; an old library (none stored) gets the fallback
    takes = [np.r_[np.zeros(5), np.ones(6)][:, None]]
    stats = generation_stats(lr, takes, 30.0)
    np.testing.assert_allclose(stored_or_final_end_weights(lr, stats),
                               stored_end_weights(lr, stats))
    assert int(np.argmax(stored_or_final_end_weights(lr, stats))) == 1
    np.testing.assert_array_equal(stored_or_final_end_weights(lr, {}), [0, 0, 1])
