"""Window mode's label map: a penalised multinomial logistic regression on relative scores."""
import warnings

from fhmm_ros.core.label_map import fit_label_map, LabelMap
import numpy as np
import pytest
from scipy.special import logsumexp

LABELS = ('a', 'b', 'c')


def confused_scores(rng, n=600):
    """Scores where model 'c' wins most of class 'a' by a margin a map can learn."""
    truth = rng.integers(0, 3, n)
    scores = rng.normal(0.0, 1.0, (n, 3)) - 5.0
    scores[np.arange(n), truth] += 3.0
    a = truth == 0
    scores[a, 2] = scores[a, 0] + rng.uniform(0.5, 1.5, a.sum())     # c beats a's own model
    return scores, truth


def objective(m, scores, truth, penalty):
    z = m.logits(scores)
    log_p = z - logsumexp(z, axis=1, keepdims=True)
    return -log_p[np.arange(len(truth)), truth].mean() + penalty * np.sum(m.weights ** 2)


def test_the_fit_minimises_the_penalised_cross_entropy():
    rng = np.random.default_rng(0)
    scores, truth = confused_scores(rng)
    m = fit_label_map(LABELS, scores, truth, penalty=0.01)
    best = objective(m, scores, truth, 0.01)
    for _ in range(20):      # any nearby map is worse
        other = LabelMap(LABELS, m.weights + rng.normal(0, 1e-2, (3, 3)),
                         m.bias + rng.normal(0, 1e-2, 3))
        assert objective(other, scores, truth, 0.01) > best


def test_a_tiny_penalty_agrees_with_scikit_learns_logistic_regression():
    sklearn = pytest.importorskip('sklearn.linear_model')
    rng = np.random.default_rng(1)
    scores, truth = confused_scores(rng)
    penalty = 1e-3
    m = fit_label_map(LABELS, scores, truth, penalty)
    r = scores - scores.max(axis=1, keepdims=True)
    # scikit-learn: 0.5 alpha |W|^2 + sum of cross-entropies (alpha = 1 / C before 1.10)
    n = len(truth)
    kw = ({'alpha': 2 * penalty * n} if 'alpha' in sklearn.LogisticRegression().get_params()
          else {'C': 1 / (2 * penalty * n)})
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        ref = sklearn.LogisticRegression(max_iter=5000, tol=1e-10, **kw).fit(r, truth)
    np.testing.assert_allclose(m.weights, ref.coef_, atol=2e-3)
    np.testing.assert_allclose(m.bias - m.bias.mean(), ref.intercept_ - ref.intercept_.mean(),
                               atol=2e-3)


def test_the_map_corrects_a_model_that_wins_another_class():
    rng = np.random.default_rng(2)
    scores, truth = confused_scores(rng)
    assert np.mean(np.argmax(scores, 1) == truth) < 0.75        # 'a' goes to 'c'
    m = fit_label_map(LABELS, scores, truth, penalty=0.01)
    test, test_truth = confused_scores(np.random.default_rng(3))
    assert np.mean(m.winner(test) == test_truth) > 0.9
    p = m.probabilities(test)
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    # only score differences matter
    np.testing.assert_allclose(m.logits(test + 7.0), m.logits(test))


def test_records_round_trip_and_reorder_to_a_librarys_labels():
    rng = np.random.default_rng(4)
    m = LabelMap(LABELS, rng.normal(size=(3, 3)), rng.normal(size=3))
    again = LabelMap.from_record(m.record())
    np.testing.assert_array_equal(again.weights, m.weights)
    s = rng.normal(size=3)
    moved = m.for_labels(('c', 'a', 'b'))
    np.testing.assert_allclose(moved.logits(s[[2, 0, 1]]), m.logits(s)[[2, 0, 1]])
    assert m.for_labels(('a', 'b')) is None and m.for_labels(('a', 'b', 'd')) is None


def test_bad_shapes_and_values_are_refused():
    with pytest.raises(ValueError, match='weights'):
        LabelMap(LABELS, np.zeros((2, 3)), np.zeros(3))
    with pytest.raises(ValueError, match='finite'):
        LabelMap(LABELS, np.full((3, 3), np.nan), np.zeros(3))
    with pytest.raises(ValueError, match='scores'):
        fit_label_map(LABELS, np.zeros((4, 2)), np.zeros(4), 0.1)
    with pytest.raises(ValueError, match='penalty'):
        fit_label_map(LABELS, np.zeros((4, 3)), np.zeros(4), 0.0)
