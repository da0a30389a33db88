"""Student-t scoring of frames: densities, sequence scores, library storage and the engine."""
import itertools

from fhmm_ros.core import chains, FactorialHMM, GaussianHMM
from fhmm_ros.core.bank import BankScorer
from fhmm_ros.core.engine import StreamRecognizer
from fhmm_ros.core.scoring import Emission
from fhmm_ros.library import Library, LibraryError, load_library, MotionModel, save_library
import numpy as np
import pytest
from scipy import stats
from scipy.special import logsumexp
from streams import feed, JOINTS, RATE, wave
import yaml

T5 = Emission(5.0)


def fitted(kind, seed=0):
    rng = np.random.default_rng(seed)
    X = [wave(1.0, 40, rng, p) for p in (0.0, 0.5)]
    if kind == 'fhmm':
        return FactorialHMM(n_chains=2, n_states=3, n_iter=5, random_state=seed).fit(X)
    return GaussianHMM(n_states=4, n_iter=5, random_state=seed).fit(X)


def brute_score(model, X, emission):
    """Return log P(X) by enumerating every joint state path (the oracle)."""
    startprobs, transmats = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    joint = list(itertools.product(*[range(n) for n in sizes]))
    log_b = np.array([[sum(stats.t.logpdf(y, emission.dof, mu, np.sqrt(var)))
                       for mu, var in zip(model.state_means(), model.state_covars())]
                      for y in X])
    with np.errstate(divide='ignore'):
        log_pi = [np.log(p) for p in startprobs]
        log_A = [np.log(A) for A in transmats]
    total = []
    for path in itertools.product(range(len(joint)), repeat=len(X)):
        s = [joint[k] for k in path]
        v = sum(log_pi[m][s[0][m]] for m in range(len(sizes))) + log_b[0, path[0]]
        for t in range(1, len(X)):
            v += sum(log_A[m][s[t - 1][m], s[t][m]] for m in range(len(sizes)))
            v += log_b[t, path[t]]
        total.append(v)
    return logsumexp(total)


def test_live_frame_densities_match_the_batch_ones_for_any_joint_count():
    rng = np.random.default_rng(4)
    emission = Emission(10.0)
    for D in (1, 7, 8, 13, 40):
        means, covars = rng.normal(size=(5, D)), rng.uniform(.03, 2, (5, D))
        terms = emission.terms(means, covars)
        for y in (rng.normal(size=D), np.full(D, 1e25), np.r_[1e140, np.zeros(D - 1)]):
            live = emission.frame_log_densities(y, terms)
            assert np.isfinite(live).all()
            np.testing.assert_allclose(live, emission.log_densities(y[None], means, covars)[0],
                                       rtol=1e-12)


def test_student_densities_are_scipys_per_joint_t_summed():
    rng = np.random.default_rng(1)
    X, means, covars = rng.normal(size=(7, 4)), rng.normal(size=(3, 4)), rng.uniform(.1, 2, (3, 4))
    for dof in (1.0, 3.0, 30.0):
        want = np.array([[stats.t.logpdf(x, dof, m, np.sqrt(c)).sum()
                          for m, c in zip(means, covars)] for x in X])
        np.testing.assert_allclose(Emission(dof).log_densities(X, means, covars), want,
                                   rtol=1e-12)
    gauss = np.array([[stats.norm.logpdf(x, m, np.sqrt(c)).sum() for m, c in zip(means, covars)]
                      for x in X])
    np.testing.assert_allclose(Emission().log_densities(X, means, covars), gauss, rtol=1e-12)


@pytest.mark.parametrize('kind', ['hmm', 'fhmm'])
def test_a_sequence_score_is_the_sum_over_every_state_path(kind):
    model = fitted(kind)
    X = wave(1.0, 4, np.random.default_rng(2))
    assert T5.score(model, X) == pytest.approx(brute_score(model, X, T5), rel=1e-10)


@pytest.mark.parametrize('kind', ['hmm', 'fhmm'])
def test_the_gaussian_emission_is_the_models_own_score(kind):
    model = fitted(kind)
    X = wave(1.0, 50, np.random.default_rng(3))
    assert Emission().score(model, X) == model.score(X)
    np.testing.assert_allclose(
        Emission().log_densities(X, model.state_means(), model.state_covars()),
        model.log_emissions(X), rtol=1e-10)
    # many degrees of freedom tend to the Gaussian
    assert Emission(1e7).score(model, X) == pytest.approx(model.score(X), rel=1e-5)


def test_a_gross_error_in_one_joint_costs_the_student_t_a_few_nats_not_its_square():
    means, covars = np.zeros((1, 3)), np.full((1, 3), 0.01)
    near, far = np.zeros((1, 3)), np.array([[0.0, 0.0, 3.0]])      # 30 sigma on one joint
    gauss = Emission().log_densities(near, means, covars) - Emission().log_densities(
        far, means, covars)
    t = T5.log_densities(near, means, covars) - T5.log_densities(far, means, covars)
    assert gauss[0, 0] == pytest.approx(450.0) and 15 < t[0, 0] < 25


@pytest.mark.parametrize('record', [{'family': 'student_t'}, {'family': 'cauchy'}, 'student_t',
                                    {'family': 'student_t', 'dof': -1},
                                    {'family': 'student_t', 'dof': 'five'}])
def test_bad_emission_records_are_refused(record):
    with pytest.raises(ValueError):
        Emission.from_record(record)


def test_emission_records_round_trip_and_the_gaussian_writes_none():
    assert Emission().to_record() is None and Emission.from_record(None) == Emission()
    assert Emission.from_record({'family': 'gaussian'}).gaussian
    assert Emission.from_record(T5.to_record()) == T5
    for bad in (0.0, -1.0, float('inf'), float('nan'), 'five', True, [5]):
        with pytest.raises(ValueError):
            Emission(bad)
    assert Emission('5').dof == 5.0


def test_bad_input_gets_the_models_own_error():
    model = fitted('hmm')
    with pytest.raises(ValueError, match='features'):
        T5.score(model, np.zeros((5, 4)))
    with pytest.raises(ValueError, match='finite|NaN|nan'):
        T5.score(model, np.full((5, 3), np.nan))


@pytest.fixture(scope='module')
def t_lib(tmp_path_factory):
    rng = np.random.default_rng(0)
    models = []
    for label, freq in (('slow', 0.5), ('fast', 2.0)):
        X = [wave(freq, 60, rng, p) for p in (0.0, 0.3, 0.6)]
        model = FactorialHMM(n_chains=2, n_states=3, n_iter=10, random_state=0).fit(X)
        models.append(MotionModel(label, model, JOINTS, RATE, emission=T5))
    return save_library(tmp_path_factory.mktemp('t'), models)


def test_a_library_stores_its_emission_and_scores_with_it(t_lib):
    index = yaml.safe_load((t_lib.path / 'index.yaml').read_text())
    assert index['models'][0]['emission'] == {'family': 'student_t', 'dof': 5.0}
    lib = load_library(t_lib.path)
    assert lib.emission == T5
    X = wave(2.0, 40, np.random.default_rng(3))
    scores = lib.log_likelihoods(X)
    assert scores['fast'] == pytest.approx(T5.score(lib['fast'].model, X) / 40, rel=1e-12)
    assert scores['fast'] != pytest.approx(lib['fast'].model.score(X) / 40, rel=1e-6)
    assert lib.classify(X)[0] == 'fast'


def test_an_index_without_an_emission_is_gaussian_and_a_bad_one_is_named(t_lib, tmp_path):
    folder = save_library(tmp_path / 'copy', list(load_library(t_lib.path))).path
    index = yaml.safe_load((folder / 'index.yaml').read_text())
    del index['models'][0]['emission'], index['models'][1]['emission']
    (folder / 'index.yaml').write_text(yaml.safe_dump(index))
    assert load_library(folder).emission.gaussian
    index['models'][0]['emission'] = {'family': 'student_t', 'dof': 0}
    (folder / 'index.yaml').write_text(yaml.safe_dump(index))
    with pytest.raises(LibraryError, match=r'models\[0\] \(slow\)\.emission'):
        load_library(folder)


def test_models_scored_differently_cannot_share_a_library(t_lib):
    lib = load_library(t_lib.path)
    plain = MotionModel('plain', fitted('hmm'), JOINTS, RATE)
    with pytest.raises(LibraryError, match='emission'):
        Library(list(lib) + [plain])


@pytest.mark.parametrize('kind', ['hmm', 'fhmm'])
def test_the_bank_filters_the_same_densities_and_scores(kind):
    models = [fitted(kind, 0), fitted(kind, 1)]
    X = wave(1.0, 30, np.random.default_rng(5))
    bank = BankScorer(models, window=None, emission=T5, exact=True)
    for y in X:
        np.testing.assert_allclose(
            bank.log_densities(y),
            [T5.log_densities(y, m.state_means(), m.state_covars())[0] for m in models],
            rtol=1e-12)
        values, frames = bank.update(y)
    assert frames == 30
    np.testing.assert_allclose(values, [T5.score(m, X) for m in models], rtol=1e-10)


def test_the_stream_engine_scores_frames_by_the_librarys_emission(t_lib):
    X = wave(2.0, 45, np.random.default_rng(1))
    engine = StreamRecognizer(t_lib, mode='segment', min_duration_s=0.0)
    feed(engine, X)
    result = engine.end_segment()
    exact = np.array([T5.score(m.model, X) / len(X) for m in t_lib])
    assert result.label == 'fast'
    np.testing.assert_allclose(result.log_likelihoods[1], exact[1], rtol=1e-9)


def test_window_mode_enters_the_chains_anywhere_under_the_librarys_emission(t_lib):
    X = wave(2.0, 45, np.random.default_rng(1))
    engine = StreamRecognizer(t_lib, mode='window', window_s=1.0, min_duration_s=0.0)
    feed(engine, X)
    result = engine.current()
    n = result.frames
    assert 0 < n <= 30
    m = t_lib['fast'].model
    startprobs, transmats = m.chain_parameters()
    uniform = [np.full(len(p), 1.0 / len(p)) for p in startprobs]
    log_b = T5.log_densities(X[-n:], m.state_means(), m.state_covars())
    want = chains.log_likelihood([log_b], uniform, transmats) / n
    assert result.label == 'fast'
    np.testing.assert_allclose(result.log_likelihoods[1], want, rtol=1e-9)
