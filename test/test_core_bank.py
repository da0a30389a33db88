"""A bank of models scores each model exactly as the single-model online scorers do."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.bank import BankScorer, MultiWindowScorer
from fhmm_ros.core.online import frame_log_densities, SegmentScorer, WindowScorer
import numpy as np
import pytest


@pytest.fixture(scope='module')
def library():
    rng = np.random.default_rng(0)
    data = [np.cumsum(rng.normal(size=(40, 3)), axis=0) * 0.2 for _ in range(3)]
    models = [FactorialHMM(n_chains=2, n_states=4, n_iter=3, random_state=s).fit(data)
              for s in range(3)]
    models.append(FactorialHMM(n_chains=2, n_states=[3, 5], topology='ergodic', n_iter=3,
                               random_state=9).fit(data))
    models.append(GaussianHMM(n_states=6, n_iter=3, random_state=1).fit(data))
    X = np.cumsum(rng.normal(size=(70, 3)), axis=0) * 0.2
    return models, X


def test_bank_segment_scores_equal_each_model_alone(library):
    models, X = library
    bank = BankScorer(models)
    singles = [SegmentScorer(m) for m in models]
    for y in X:
        log_p, n = bank.update(y)
        expected = [s.update(frame_log_densities(m, y)) for s, m in zip(singles, models)]
    np.testing.assert_allclose(log_p, expected, rtol=1e-10)
    assert n == len(X)
    np.testing.assert_allclose(log_p, [m.score(X) for m in models], rtol=1e-10)


def test_bank_window_scores_equal_each_model_alone(library):
    models, X = library
    bank = BankScorer(models, window=16, n_filters=4)
    singles = [WindowScorer(m, window=16, n_filters=4) for m in models]
    for y in X:
        log_p, n = bank.update(y)
        expected = [s.update(frame_log_densities(m, y)) for s, m in zip(singles, models)]
        np.testing.assert_allclose(log_p, [e[0] for e in expected], rtol=1e-10)
        assert {e[1] for e in expected} == {n}


def test_several_windows_score_the_mean_of_each_windows_score_per_frame(library):
    models, X = library
    multi = MultiWindowScorer(models, [9, 24], n_filters=3)
    short, long = (BankScorer(models, window=w, n_filters=3) for w in (9, 24))
    for k, y in enumerate(X):
        value, frames = multi.update(y)
        (a, na), (b, nb) = short.update(y), long.update(y)
        assert frames == nb == min(k + 1, frames) and nb >= na
        np.testing.assert_allclose(value / frames, (a / na + b / nb) / 2, rtol=1e-12)
    multi.reset()
    value, frames = multi.update(X[0])
    assert frames == 1        # a new stream: both windows hold one frame, entered anywhere
    np.testing.assert_allclose(value, BankScorer(models, window=9).update(X[0])[0],
                               rtol=1e-12)


def test_one_window_of_a_multi_window_scorer_is_that_bank_exactly(library):
    models, X = library
    multi, bank = MultiWindowScorer(models, [16]), BankScorer(models, window=16)
    for y in X:
        (a, na), (b, nb) = multi.update(y), bank.update(y)
        assert na == nb and np.array_equal(a, b)
    with pytest.raises(ValueError, match='windows'):
        MultiWindowScorer(models, [])


def test_densities_given_to_a_bank_are_those_it_would_compute(library):
    models, X = library
    given, own = BankScorer(models, window=12), BankScorer(models, window=12)
    for y in X:
        (a, _), (b, _) = given.update(y, own.group_densities(y)), own.update(y)
        assert np.array_equal(a, b)


def test_one_frames_densities_serve_a_segment_bank_and_a_window_labeller(library):
    # The engine's automatic boundaries score each frame once: a segment bank's groups feed
    # the labeller's windows and the per-model rows the switching filter reads.
    models, X = library
    segment, labeller = BankScorer(models), MultiWindowScorer(models, [8, 16])
    own_segment, own_labeller = BankScorer(models), MultiWindowScorer(models, [8, 16])
    for y in X:
        densities = segment.group_densities(y)
        rows = segment.log_densities(y, densities)
        for m, row in zip(models, rows):
            np.testing.assert_allclose(row, frame_log_densities(m, y), rtol=1e-12)
        (a, na), (b, nb) = labeller.update(y, densities), own_labeller.update(y)
        assert na == nb and np.array_equal(a, b)
        (a, na), (b, nb) = segment.update(y, densities), own_segment.update(y)
        assert na == nb and np.array_equal(a, b)


def test_bank_reset_starts_a_new_segment(library):
    models, X = library
    bank = BankScorer(models)
    for y in X[:20]:
        bank.update(y)
    bank.reset()
    for y in X[20:35]:
        log_p, n = bank.update(y)
    assert n == 15
    np.testing.assert_allclose(log_p, [m.score(X[20:35]) for m in models], rtol=1e-10)


def test_the_exact_bank_equals_batch_score_on_tight_models(library):
    models, X = library
    tight = []
    for m in models[:2] + models[-1:]:
        t = type(m)(n_chains=m.n_chains, n_states=m.n_states) if hasattr(m, 'n_chains') else (
            GaussianHMM(n_states=m.n_states))
        t.startprob_, t.transmat_, t.means_ = m.startprob_, m.transmat_, m.means_
        t.covars_ = np.full_like(np.asarray(m.covars_, float), 1e-3)
        tight.append(t)
    exact = BankScorer(tight, exact=True)
    bounded = BankScorer(tight)
    for t, y in enumerate(X[:40]):
        log_p, n = exact.update(y)
        value, _ = bounded.update(y)
        truth = np.array([m.score(X[:t + 1]) for m in tight])
        np.testing.assert_allclose(log_p, truth, rtol=1e-10)
        assert np.all(value <= truth + 1e-9 * np.abs(truth))
        assert np.all(truth <= value + bounded.gaps + 1e-9 * np.abs(truth))
        assert np.all(value[bounded.certified] == pytest.approx(truth[bounded.certified],
                                                                rel=1e-10))


def test_a_bank_reports_the_gap_of_a_lost_advantage_and_its_exact_mode_keeps_it():
    model = GaussianHMM(n_states=3, topology='left-to-right')
    model.startprob_ = np.array([1.0, 0.0, 0.0])
    model.transmat_ = np.array([[0.9, 0.09, 0.01], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]])
    model.means_, model.covars_ = np.array([[0.0], [1.0], [5.0]]), np.full((3, 1), 1e-3)
    X = np.concatenate([[[0.0]], np.ones((2, 1)), np.full((200, 1), 0.491)])
    bank, exact = BankScorer([model]), BankScorer([model], exact=True)
    for y in X:
        value, _ = bank.update(y)
        truth, _ = exact.update(y)
    assert truth[0] == pytest.approx(model.score(X), rel=1e-12)
    assert value[0] < truth[0] - 100.0 and not bank.certified[0]
    assert truth[0] <= value[0] + bank.gaps[0]


def test_on_real_takes_the_exact_score_lies_within_each_value_and_its_gap(hdm05_root):
    from fhmm_ros.library import load_library
    from fhmm_ros.mocap.dataset import class_folders, load_takes, takes
    lib = load_library()
    models = [m.model for m in lib]
    paths = [takes(folder)[0] for folder in class_folders(hdm05_root)[::3]]
    bank = BankScorer(models)
    n_certified = 0
    for motion in load_takes(paths, rate=lib.rate_hz, tilt=lib.observes_tilt):
        X = lib.observations(motion.positions)
        bank.reset()
        for y in X:
            value, _ = bank.update(y)
        truth = np.array([m.score(X) for m in models])
        tol = 1e-9 * np.abs(truth)
        assert np.all(value <= truth + tol) and np.all(truth <= value + bank.gaps + tol)
        certified = bank.certified
        np.testing.assert_allclose(value[certified], truth[certified], rtol=1e-9)
        n_certified += int(certified.sum())
    assert n_certified > 0


def test_windows_stacked_in_one_bank_score_as_one_bank_per_window(library):
    # Three windows' filters in one stack (strides 1, 3 and 5; the 2-frame window has only
    # two filters) give each window's values and gaps exactly as a bank of its own.
    models, X = library
    lengths = [2, 9, 20]
    stacked = BankScorer(models, window=lengths, n_filters=4)
    alone = [BankScorer(models, window=w, n_filters=4) for w in lengths]
    assert stacked.window == 2 and stacked.n_filters == alone[0].n_filters == 2
    for y in X:
        log_p, frames = stacked.update_windows(y)
        for w, bank in enumerate(alone):
            value, n = bank.update(y)
            assert frames[w] == n
            np.testing.assert_allclose(log_p[w], value, rtol=1e-12)
        np.testing.assert_allclose(stacked.gaps, alone[0].gaps, rtol=1e-9, atol=1e-300)
    with pytest.raises(ValueError, match='window'):
        BankScorer(models, window=[])
    with pytest.raises(ValueError, match='window'):
        BankScorer(models, window=[8, 0])


def test_the_exact_bank_stacks_windows_too(library):
    models, X = library
    stacked = BankScorer(models, window=[5, 12], exact=True)
    alone = [BankScorer(models, window=w, exact=True) for w in (5, 12)]
    for y in X[:30]:
        log_p, frames = stacked.update_windows(y)
        for w, bank in enumerate(alone):
            value, n = bank.update(y)
            assert frames[w] == n
            np.testing.assert_allclose(log_p[w], value, rtol=1e-12)
