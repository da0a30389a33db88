"""Online scorers equal exact batch scoring of the same frames."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.online import frame_log_densities, SegmentScorer, uniform_entry, WindowScorer
import numpy as np
from oracles import random_fhmm_params
import pytest


@pytest.fixture
def model_and_stream():
    rng = np.random.default_rng(8)
    pi, A, W, C = random_fhmm_params(rng, 2, 4, 3, 'left-to-right')
    model = FactorialHMM(n_chains=2, n_states=4)
    model.startprob_, model.transmat_, model.means_, model.covars_ = pi, A, W, C
    X, _ = model.sample(90, random_state=3)
    return model, X


def with_start(model, startprobs):
    """Return a copy of model whose chains start from startprobs."""
    other = FactorialHMM(n_chains=model.n_chains, n_states=model.n_states)
    other.startprob_, other.transmat_ = np.array(startprobs), model.transmat_
    other.means_, other.covars_ = model.means_, model.covars_
    return other


def test_segment_scorer_equals_batch_score_at_every_frame(model_and_stream):
    model, X = model_and_stream
    scorer = SegmentScorer(model)
    for t, y in enumerate(X):
        value = scorer.update(frame_log_densities(model, y))
        if t in (0, 10, 89):
            assert value == pytest.approx(model.score(X[:t + 1]), rel=1e-10)
    assert scorer.n_frames == 90


def test_window_scorer_equals_batch_score_of_its_window(model_and_stream):
    model, X = model_and_stream
    entry_model = with_start(model, uniform_entry(model))
    scorer = WindowScorer(model, window=20, n_filters=4)
    for t, y in enumerate(X):
        log_p, length = scorer.update(frame_log_densities(model, y))
        assert min(t + 1, 15) <= length <= 20
        if t >= 30:
            window = X[t + 1 - length:t + 1]
            assert log_p == pytest.approx(entry_model.score(window), rel=1e-10)


def test_window_scorer_works_for_a_single_chain_hmm():
    rng = np.random.default_rng(1)
    model = GaussianHMM(n_states=3, topology='ergodic', n_iter=5, random_state=0)
    model.fit([rng.normal(size=(50, 2))])
    entry_model = GaussianHMM(n_states=3, topology='ergodic')
    entry_model.startprob_ = np.full(3, 1 / 3)
    entry_model.transmat_, entry_model.means_, entry_model.covars_ = (
        model.transmat_, model.means_, model.covars_)
    X = rng.normal(size=(40, 2))
    scorer = WindowScorer(model, window=10, n_filters=2)
    for y in X:
        log_p, length = scorer.update(frame_log_densities(model, y))
    assert log_p == pytest.approx(entry_model.score(X[-length:]), rel=1e-10)


def test_segment_scorer_reset_starts_over(model_and_stream):
    model, X = model_and_stream
    scorer = SegmentScorer(model)
    for y in X[:30]:
        scorer.update(frame_log_densities(model, y))
    scorer.reset()
    for y in X[30:40]:
        value = scorer.update(frame_log_densities(model, y))
    assert value == pytest.approx(model.score(X[30:40]), rel=1e-10)


def tight_model_and_stream(seed=4):
    """Return a left-to-right FHMM with variance 1e-3 and a stream that jumps back and forth."""
    rng = np.random.default_rng(seed)
    pi, A, W, _ = random_fhmm_params(rng, 2, 4, 3, 'left-to-right')
    model = FactorialHMM(n_chains=2, n_states=4)
    model.startprob_, model.transmat_, model.means_ = pi, A, W * 3.0
    model.covars_ = np.full(3, 1e-3)
    X, _ = model.sample(80, random_state=seed)
    X[30:45] = X[30:45][::-1] + rng.normal(0.0, 0.3, (15, 3))
    return model, X


@pytest.mark.parametrize('seed', range(4))
def test_segment_scorer_brackets_the_exact_value_by_its_gap(seed):
    model, X = tight_model_and_stream(seed)
    scorer = SegmentScorer(model)
    exact = SegmentScorer(model, exact=True)
    for t, y in enumerate(X):
        log_b = frame_log_densities(model, y)
        value, truth = scorer.update(log_b), exact.update(log_b)
        if t % 10 == 9:
            assert truth == pytest.approx(model.score(X[:t + 1]), rel=1e-10)
        tol = 1e-9 * abs(truth)
        assert value <= truth + tol
        assert truth <= value + scorer.gap + tol
        if scorer.certified:
            assert value == pytest.approx(truth, rel=1e-10)


def test_the_exact_window_scorer_equals_batch_score_on_a_tight_model():
    model, X = tight_model_and_stream(1)
    entry_model = with_start(model, uniform_entry(model))
    scorer = WindowScorer(model, window=20, n_filters=4, exact=True)
    bounded = WindowScorer(model, window=20, n_filters=4)
    for t, y in enumerate(X):
        log_b = frame_log_densities(model, y)
        log_p, length = scorer.update(log_b)
        value, _ = bounded.update(log_b)
        truth = entry_model.score(X[t + 1 - length:t + 1])
        assert log_p == pytest.approx(truth, rel=1e-10)
        assert value <= truth + 1e-9 * abs(truth) <= value + bounded.gap + 2e-9 * abs(truth)


def accumulated_advantage():
    """Return a left-to-right HMM (var 1e-3) and frames: 2 favour state 1, then 200 state 0."""
    model = GaussianHMM(n_states=3, topology='left-to-right')
    model.startprob_ = np.array([1.0, 0.0, 0.0])
    model.transmat_ = np.array([[0.9, 0.09, 0.01], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]])
    model.means_, model.covars_ = np.array([[0.0], [1.0], [5.0]]), np.full((3, 1), 1e-3)
    return model, np.concatenate([[[0.0]], np.ones((2, 1)), np.full((200, 1), 0.491)])


def test_a_lost_advantage_is_reported_as_a_gap_and_the_exact_scorer_keeps_it():
    model, X = accumulated_advantage()
    scorer, exact = SegmentScorer(model), SegmentScorer(model, exact=True)
    for y in X:
        log_b = frame_log_densities(model, y)
        value, truth = scorer.update(log_b), exact.update(log_b)
    assert truth == pytest.approx(model.score(X), rel=1e-12)
    assert value < truth - 100.0            # the scaled filter dropped state 0 ...
    assert not scorer.certified             # ... and says so
    assert truth <= value + scorer.gap
