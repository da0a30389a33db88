"""Generation: greedy paths of paper Fig. 6, timed paths on the joint chain, sampling, replay."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.generation import (barycenter_generate, conditioned_paths, emit_means,
                                      end_weights, expected_generate,
                                      fixed_length_viterbi, greedy_chain_path, greedy_generate,
                                      greedy_states, joint_transmat, median_generate,
                                      median_knots, median_path, minimum_jerk,
                                      polyline_generate, sample_generate, stay_duration,
                                      viterbi_generate, viterbi_length_generate)
import numpy as np
import pytest


def bakis(self_probs, skip=0.0):
    """Left-to-right matrix with the given self-transitions, +2 jumps of weight skip."""
    n = len(self_probs)
    A = np.zeros((n, n))
    for i, a in enumerate(self_probs):
        A[i, i] = a
        rest = 1.0 - a
        if i + 2 < n and skip:
            A[i, i + 2] = skip * rest
            A[i, i + 1] = (1 - skip) * rest
        elif i + 1 < n:
            A[i, i + 1] = rest
        else:
            A[i, i] = 1.0
    return A


def hand_hmm(A, means, start=None):
    n = A.shape[0]
    model = GaussianHMM(n_states=n)
    model.startprob_ = np.eye(n)[0] if start is None else np.asarray(start, float)
    model.transmat_ = A
    model.means_ = np.asarray(means, float)
    model.covars_ = np.ones_like(model.means_)
    return model


def test_stay_duration_is_rounded_expected_stay():
    assert stay_duration(0.0) == 1
    assert stay_duration(0.5) == 2
    assert stay_duration(0.75) == 4
    assert stay_duration(0.8) == 5
    assert stay_duration(0.6) == 3  # 1 / 0.4 = 2.5 rounds half up
    assert stay_duration(1.0) is None


def test_greedy_hmm_durations_and_terminal_frame():
    # stays 1/(1-a): 0.5 -> 2, 0.75 -> 4, 0.9 -> 10; the absorbing last state emits one frame
    A = bakis([0.5, 0.75, 0.9, 1.0])
    model = hand_hmm(A, [[0.0], [1.0], [2.0], [3.0]])
    X, states = greedy_generate(model, return_states=True)
    expected = [0] * 2 + [1] * 4 + [2] * 10 + [3]
    assert states[:, 0].tolist() == expected
    np.testing.assert_array_equal(X[:, 0], np.asarray(expected, float))


def test_greedy_follows_the_largest_off_diagonal_transition():
    A = bakis([0.5, 0.5, 0.5, 0.5, 1.0], skip=0.7)  # the +2 jump beats +1 where it exists
    path = greedy_chain_path(np.eye(5)[0], A)
    assert path.tolist() == [0, 0, 2, 2, 4]


def test_greedy_starts_at_argmax_startprob():
    A = np.array([[0.5, 0.5, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    path = greedy_chain_path([0.2, 0.8, 0.0], A)
    assert path.tolist() == [1, 2]


def test_greedy_n_frames_truncates_or_holds_the_terminal_state():
    A = bakis([0.5, 0.75, 1.0])
    model = hand_hmm(A, [[0.0], [1.0], [2.0]])
    assert greedy_states(model, 3)[:, 0].tolist() == [0, 0, 1]
    assert greedy_states(model, 9)[:, 0].tolist() == [0, 0, 1, 1, 1, 1, 2, 2, 2]


def test_greedy_ergodic_chain_stops_after_one_cycle():
    A = np.array([[0.5, 0.4, 0.1], [0.1, 0.0, 0.9], [0.8, 0.1, 0.1]])
    path = greedy_chain_path([1.0, 0.0, 0.0], A)
    assert path.tolist() == [0, 0, 1, 2]
    assert greedy_chain_path([1.0, 0.0, 0.0], A, n_frames=7).tolist() == [0, 0, 1, 2, 0, 0, 1]


def hand_fhmm():
    model = FactorialHMM(n_chains=2, n_states=3)
    model.startprob_ = np.array([[1.0, 0, 0], [1.0, 0, 0]])
    model.transmat_ = np.stack([bakis([0.5, 0.5, 1.0]), bakis([0.8, 0.0, 1.0])])
    model.means_ = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
                             [[0.0, 0.0], [0.0, 10.0], [0.0, 20.0]]])
    model.covars_ = np.ones(2)
    return model


def test_greedy_fhmm_sums_chain_means_and_holds_finished_chains():
    model = hand_fhmm()
    X, states = greedy_generate(model, return_states=True)
    # chain 0: 2 + 2 + 1 frames; chain 1: 5 + 1 + 1 frames; chain 0 holds state 2 at the end
    assert states[:, 0].tolist() == [0, 0, 1, 1, 2, 2, 2]
    assert states[:, 1].tolist() == [0, 0, 0, 0, 0, 1, 2]
    expected = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [2, 0], [2, 10], [2, 20]], float)
    np.testing.assert_array_equal(X, expected)


def test_emit_means_checks_the_number_of_chains():
    with pytest.raises(ValueError, match='states must have shape'):
        emit_means(hand_fhmm(), np.zeros((4, 3), int))


def test_greedy_rejects_nonpositive_n_frames():
    with pytest.raises(ValueError, match='n_frames'):
        greedy_generate(hand_fhmm(), 0)


def test_sample_generate_is_reproducible_and_shaped():
    model = hand_fhmm()
    X1, s1 = sample_generate(model, 50, random_state=3, return_states=True)
    X2 = sample_generate(model, 50, random_state=3)
    assert X1.shape == (50, 2) and s1.shape == (50, 2)
    np.testing.assert_array_equal(X1, X2)
    hmm = hand_hmm(bakis([0.5, 1.0]), [[0.0], [1.0]])
    assert sample_generate(hmm, 10, random_state=0, return_states=True)[1].shape == (10, 1)


def test_viterbi_generate_reproduces_a_noise_free_performance():
    model = hand_fhmm()
    model.covars_ = np.full(2, 1e-2)
    X = greedy_generate(model, n_frames=12)
    Y, states = viterbi_generate(model, X, return_states=True)
    np.testing.assert_allclose(Y, X)
    np.testing.assert_array_equal(states, greedy_states(model, 12))


def test_greedy_caps_a_near_absorbing_state_at_max_frames():
    A = bakis([0.5, 1.0 - 1e-9, 1.0])
    path = greedy_chain_path([1.0, 0.0, 0.0], A, max_frames=50)
    assert path.tolist() == [0, 0] + [1] * 48
    model = hand_hmm(A, [[0.0], [1.0], [2.0]])
    assert greedy_generate(model, max_frames=50).shape == (50, 1)


# -- timed generation: oracles by enumerating every joint path ---------------------------------
def tiny_fhmm(seed=0):
    """Two left-to-right chains of 3 states with random stays and 2-D means."""
    rng = np.random.default_rng(seed)
    model = FactorialHMM(n_chains=2, n_states=3)
    model.startprob_ = [np.eye(3)[0], np.eye(3)[0]]
    model.transmat_ = [bakis(rng.uniform(0.3, 0.8, 3)), bakis(rng.uniform(0.3, 0.8, 3))]
    model.means_ = [rng.normal(size=(3, 2)), rng.normal(size=(3, 2))]
    model.covars_ = np.ones(2)
    return model


def enumerate_paths(model, T, end):
    """Every joint path of T frames with its prior probability times the end weight."""
    import itertools
    (p1, p2), (A1, A2) = model.startprob_, model.transmat_
    paths, weights = [], []
    for s1 in itertools.product(range(3), repeat=T):
        for s2 in itertools.product(range(3), repeat=T):
            w = p1[s1[0]] * p2[s2[0]]
            for t in range(1, T):
                w *= A1[s1[t - 1], s1[t]] * A2[s2[t - 1], s2[t]]
            w *= end[s1[-1] * 3 + s2[-1]]
            paths.append(np.stack([s1, s2], axis=1))
            weights.append(w)
    return paths, np.asarray(weights)


def test_joint_transmat_is_the_product_of_the_chain_transitions():
    model = tiny_fhmm()
    A = joint_transmat(model.transmat_)
    A1, A2 = model.transmat_
    for i, j, k, m in [(0, 0, 1, 2), (1, 2, 2, 2), (0, 1, 0, 1)]:
        assert A[i * 3 + j, k * 3 + m] == pytest.approx(A1[i, k] * A2[j, m])
    np.testing.assert_allclose(A.sum(axis=1), 1.0)


@pytest.mark.parametrize('end', [None, 'last', 'weights'])
def test_expected_generate_is_the_mean_over_every_path_ending_in_the_end_states(end):
    model = tiny_fhmm(1)
    T = 4
    e = np.random.default_rng(2).uniform(size=9) if end == 'weights' else end
    paths, w = enumerate_paths(model, T, end_weights(model, e))
    X, gamma = expected_generate(model, T, e, return_posteriors=True)
    oracle = sum(wi * emit_means(model, p) for p, wi in zip(paths, w)) / w.sum()
    np.testing.assert_allclose(X, oracle, atol=1e-12)
    np.testing.assert_allclose(gamma.sum(axis=1), 1.0)


def test_fixed_length_viterbi_is_the_most_likely_path_to_the_end_states():
    model = tiny_fhmm(3)
    e = np.random.default_rng(4).uniform(size=9)
    for T in (3, 4):
        paths, w = enumerate_paths(model, T, end_weights(model, e))
        states = fixed_length_viterbi(model, T, e)
        assert states.shape == (T, 2)
        best = paths[int(np.argmax(w))]
        np.testing.assert_array_equal(states, best)


def test_last_end_makes_both_chains_arrive_at_the_final_frame():
    model = tiny_fhmm(5)
    states = fixed_length_viterbi(model, 6, 'last')
    assert states[-1].tolist() == [2, 2]
    X, gamma = expected_generate(model, 6, 'last', return_posteriors=True)
    assert gamma[-1, 8] == pytest.approx(1.0)
    np.testing.assert_allclose(X[-1], model.means_[0][2] + model.means_[1][2])


def test_an_end_no_path_of_that_length_reaches_is_refused():
    model = tiny_fhmm()   # left-to-right without skips: the last states need 3 frames
    with pytest.raises(ValueError, match='no path'):
        expected_generate(model, 2, 'last')
    with pytest.raises(ValueError, match='no path'):
        fixed_length_viterbi(model, 2, 'last')
    with pytest.raises(ValueError, match='end weights'):
        expected_generate(model, 4, np.ones(4))
    with pytest.raises(ValueError, match='n_frames'):
        viterbi_length_generate(model, 0)


def test_median_path_enters_each_state_when_half_the_paths_have_entered_it():
    model = tiny_fhmm(6)
    T = 5
    e = np.random.default_rng(7).uniform(size=9)
    paths, w = enumerate_paths(model, T, end_weights(model, e))
    w = w / w.sum()
    states = median_path(model, T, e)
    for m in range(2):
        for t in range(T):
            entered = [sum(wi for p, wi in zip(paths, w) if p[t, m] >= i) for i in range(3)]
            median = max(i for i in range(3) if entered[i] >= 0.5)
            assert states[t, m] == median
    assert np.all(np.diff(states, axis=0) >= 0)        # a left-to-right path
    X = median_generate(model, T, e)
    np.testing.assert_allclose(X, emit_means(model, states))


# -- polyline: straight moves between the poses of the median path ------------------------------
def brute_force_median_path(model, T, e):
    """Each chain's posterior-median state per frame, by enumerating every joint path."""
    paths, w = enumerate_paths(model, T, end_weights(model, e))
    w = w / w.sum()
    states = np.empty((T, 2), dtype=int)
    for m in range(2):
        for t in range(T):
            entered = [sum(wi for p, wi in zip(paths, w) if p[t, m] >= i) for i in range(3)]
            states[t, m] = max(i for i in range(3) if entered[i] >= 0.5)
    return states


def runs_of(states):
    """(first frame, last frame, joint state) of each run of equal rows, by a plain loop."""
    runs, first = [], 0
    for t in range(1, len(states) + 1):
        if t == len(states) or tuple(states[t]) != tuple(states[first]):
            runs.append((first, t - 1, tuple(states[first])))
            first = t
    return runs


def test_polyline_knots_are_the_median_runs_at_their_centre_frames():
    model = tiny_fhmm(8)
    T = 6
    e = np.random.default_rng(9).uniform(size=9)
    runs = runs_of(brute_force_median_path(model, T, e))
    times, poses = median_knots(model, T, e)
    assert len(times) == len(runs) > 1
    for (a, b, s), t, pose in zip(runs, times, poses):
        assert t == pytest.approx(0.5 * (a + b))
        np.testing.assert_allclose(pose, model.means_[0][s[0]] + model.means_[1][s[1]])


def test_polyline_without_minimum_jerk_is_piecewise_linear_through_the_knots():
    model = tiny_fhmm(10)
    T = 12
    X, (times, poses) = polyline_generate(model, T, 'last', minjerk=0.0, return_knots=True)
    assert X.shape == (T, 2) and len(times) >= 3
    for t in range(T):
        if t <= times[0]:
            expected = poses[0]
        elif t >= times[-1]:
            expected = poses[-1]
        else:
            k = max(i for i in range(len(times)) if times[i] <= t)
            f = (t - times[k]) / (times[k + 1] - times[k])
            expected = poses[k] + f * (poses[k + 1] - poses[k])
        np.testing.assert_allclose(X[t], expected, atol=1e-12)


def test_polyline_with_full_minimum_jerk_follows_its_law_on_a_monotone_path():
    # 1-D means rising along the chain: the polyline is a segment, progress is the pose
    model = hand_hmm(bakis([0.6, 0.7, 0.5, 1.0]), [[0.0], [0.5], [2.0], [3.0]])
    T = 15
    X, (_, poses) = polyline_generate(model, T, 'last', minjerk=1.0, return_knots=True)
    x = np.arange(T) / (T - 1)
    law = 10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5
    np.testing.assert_allclose(X[:, 0], poses[0, 0] + (poses[-1, 0] - poses[0, 0]) * law,
                               atol=1e-12)
    assert X[0, 0] == 0.0 and X[-1, 0] == pytest.approx(3.0)


def test_minimum_jerk_law_is_at_rest_at_both_ends():
    x = np.array([0.0, 1e-6, 0.5, 1 - 1e-6, 1.0])
    s = minimum_jerk(x)
    assert s[0] == 0.0 and s[-1] == 1.0 and s[2] == pytest.approx(0.5)
    assert (s[1] - s[0]) / 1e-6 < 1e-9 and (s[-1] - s[-2]) / 1e-6 < 1e-9


def test_polyline_keeps_the_chains_in_step_on_the_joint_polyline():
    model = tiny_fhmm(11)
    T = 10
    X, (times, poses) = polyline_generate(model, T, 'last', return_knots=True)
    np.testing.assert_allclose(X[0], poses[0])
    np.testing.assert_allclose(X[-1], model.means_[0][2] + model.means_[1][2])
    for x in X:       # every frame lies on one of the polyline's segments
        on = False
        for a, b in zip(poses[:-1], poses[1:]):
            f = np.dot(x - a, b - a) / np.dot(b - a, b - a)
            on |= -1e-9 <= f <= 1 + 1e-9 and np.allclose(a + f * (b - a), x, atol=1e-9)
        assert on


def test_polyline_of_one_frame_or_one_pose_holds_the_pose():
    model = hand_hmm(bakis([0.5, 1.0]), [[1.5], [1.5]])
    np.testing.assert_array_equal(polyline_generate(model, 7), np.full((7, 1), 1.5))
    assert polyline_generate(tiny_fhmm(), 1).shape == (1, 2)


def test_polyline_rejects_a_minimum_jerk_share_outside_zero_to_one():
    with pytest.raises(ValueError, match='minjerk'):
        polyline_generate(tiny_fhmm(), 5, minjerk=1.5)


# -- barycenter: the DTW average of motions drawn under the conditioning ------------------------
def test_conditioned_paths_are_drawn_with_their_posterior_probabilities():
    model = tiny_fhmm(12)
    T = 3
    e = np.random.default_rng(13).uniform(size=9)
    paths, w = enumerate_paths(model, T, end_weights(model, e))
    exact = {tuple(np.ravel_multi_index(p.T, (3, 3))): wi / w.sum() for p, wi in zip(paths, w)}
    n = 40000
    drawn = conditioned_paths(model, T, n, e, random_state=0)
    keys, counts = np.unique(drawn, axis=0, return_counts=True)
    freq = {tuple(k): c / n for k, c in zip(keys, counts)}
    assert set(freq) <= {k for k, p in exact.items() if p > 0}
    for k, p in exact.items():     # 4.5 standard errors at most
        assert abs(freq.get(k, 0.0) - p) <= 4.5 * np.sqrt(p * (1 - p) / n) + 1e-12, k


def test_conditioned_paths_end_in_the_end_states_and_repeat_with_the_seed():
    model = tiny_fhmm(14)
    drawn = conditioned_paths(model, 6, 50, 'last', random_state=3)
    assert drawn.shape == (50, 6) and np.all(drawn[:, -1] == 8)
    np.testing.assert_array_equal(drawn, conditioned_paths(model, 6, 50, 'last', random_state=3))
    with pytest.raises(ValueError, match='n_samples'):
        conditioned_paths(model, 6, 0)


def test_barycenter_of_a_model_with_a_single_path_is_that_path():
    # three states without skips, three frames, ending in the last: only 0, 1, 2 is possible
    model = hand_hmm(bakis([0.5, 0.5, 1.0]), [[0.0, 1.0], [2.0, -1.0], [5.0, 0.5]])
    X = barycenter_generate(model, 3, 'last')
    np.testing.assert_allclose(X, model.means_, atol=1e-12)


def test_barycenter_has_T_frames_and_repeats_with_the_seed():
    model = tiny_fhmm(15)
    X = barycenter_generate(model, 9, 'last', n_samples=8, n_iter=2, random_state=4)
    assert X.shape == (9, 2)
    np.testing.assert_array_equal(X, barycenter_generate(model, 9, 'last', n_samples=8,
                                                         n_iter=2, random_state=4))
