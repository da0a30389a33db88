"""The continuous scorer is the forward filter of one big HMM over (class, state) pairs."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.bank import BankScorer
from fhmm_ros.core.continuous import ContinuousScorer, entry_distribution
from fhmm_ros.core.online import frame_log_densities
import numpy as np
import pytest
from scipy.special import logsumexp


@pytest.fixture(scope='module')
def models():
    rng = np.random.default_rng(3)
    data = [np.cumsum(rng.normal(size=(30, 2)), axis=0) * 0.3 for _ in range(3)]
    return [GaussianHMM(n_states=3, n_iter=3, random_state=0).fit(data),
            FactorialHMM(n_chains=2, n_states=[2, 3], topology='ergodic', n_iter=3,
                         random_state=1).fit(data),
            GaussianHMM(n_states=4, topology='ergodic', n_iter=3, random_state=2).fit(data)]


def hazards(models, switch, end_switch, end_weights):
    """(K,) per-state switch hazards of the joint state space, or the constant switch."""
    if end_switch is None:
        return switch
    rows = [np.ones(int(np.prod([len(p) for p in m.chain_parameters()[0]])))
            if e is None else np.asarray(e, dtype=float) for m, e in zip(models, end_weights)]
    return np.concatenate([switch + (end_switch - switch) * e / e.max() for e in rows])


def big_hmm(models, switch, entry, end_switch=None, end_weights=None):
    """Explicit start distribution and (K, K) transition matrix of the switching model."""
    C = len(models)
    blocks, entries = [], []
    for m in models:
        _, transmats = m.chain_parameters()
        A = np.ones((1, 1))
        for T in transmats:              # joint state index in C order: chain 0 slowest
            A = np.kron(A, T)
        e = np.ones(1)
        for p in entry_distribution(m, entry):
            e = np.kron(e, p)
        blocks.append(A)
        entries.append(e)
    sizes = [len(e) for e in entries]
    K = sum(sizes)
    start = np.concatenate(entries) / C
    trans = np.zeros((K, K))
    at = np.cumsum([0] + sizes)
    for c, A in enumerate(blocks):
        trans[at[c]:at[c + 1], at[c]:at[c + 1]] = A
    rho = np.broadcast_to(hazards(models, switch, end_switch, end_weights), (K,))[:, None]
    trans = (1 - rho) * trans + rho * start[None, :]   # from (c', s'): rho (1 / C) entry_c(s)
    np.testing.assert_allclose(trans.sum(axis=1), 1.0)
    return start, trans, at


def brute_filter(models, X, switch, entry, offsets, scale=1.0, end_switch=None,
                 end_weights=None):
    """Class posteriors, class predictives and evidence per frame, log-space brute force."""
    start, trans, at = big_hmm(models, switch, entry, end_switch, end_weights)
    with np.errstate(divide='ignore'):
        log_start, log_trans = np.log(start), np.log(trans)
    log_b = scale * np.concatenate([m.log_emissions(X) + o for m, o in zip(models, offsets)],
                                   axis=1)
    out, la = [], None
    for t in range(len(X)):
        pred = log_start if la is None else logsumexp(la[:, None] + log_trans, axis=0)
        joint = pred + log_b[t]
        evidence = logsumexp(joint)
        la = joint - evidence
        post = np.array([np.exp(logsumexp(la[a:b])) for a, b in zip(at[:-1], at[1:])])
        predictive = np.array([logsumexp(joint[a:b]) - logsumexp(pred[a:b])
                               for a, b in zip(at[:-1], at[1:])])
        out.append((post, predictive, evidence))
    return out


@pytest.mark.parametrize('switch,entry,scale', [(0.05, 'start', 1.0), (0.2, 'uniform', 0.3),
                                                (1e-4, 0.3, 0.05)])
def test_class_posteriors_equal_the_big_hmm_forward_filter(models, switch, entry, scale):
    rng = np.random.default_rng(7)
    X = rng.normal(size=(25, 2)) * 1.5
    offsets = np.array([0.0, 0.4, -0.3])
    expected = brute_filter(models, X, switch, entry, offsets, scale)
    scorer = ContinuousScorer(models, switch, entry, offsets, scale)
    bank = BankScorer(models)
    for y, (post, predictive, evidence) in zip(X, expected):
        got = scorer.update(bank.log_densities(y))
        np.testing.assert_allclose(got, post, rtol=0, atol=1e-9)
        np.testing.assert_allclose(scorer.log_predictive, predictive, rtol=0, atol=1e-9)
        assert scorer.log_evidence == pytest.approx(evidence, abs=1e-9)


def brute_run_starts(models, X, switch, entry, scale, end_switch=None, end_weights=None):
    """E[first frame of the run | c_t = c, y_1..t] from states augmented with that frame."""
    start, trans, at = big_hmm(models, switch, entry, end_switch, end_weights)
    K, C = len(start), len(models)
    rho = np.broadcast_to(hazards(models, switch, end_switch, end_weights), (K,))
    stay = trans - rho[:, None] * start[None, :]       # the no-switch part, block diagonal
    log_b = scale * np.concatenate([m.log_emissions(X) for m in models], axis=1)
    with np.errstate(divide='ignore'):
        log_start, log_stay = np.log(start), np.log(stay)
    la = np.full((len(X), K), -np.inf)                  # la[e, state]: the run began at e
    out = []
    for t in range(len(X)):
        if t == 0:
            la[0] = log_start + log_b[0]
        else:
            total = logsumexp(la + np.log(rho)[None])    # the switch mass, from every state
            la = logsumexp(la[:, :, None] + log_stay[None], axis=1) + log_b[t][None]
            la[t] = total + log_start + log_b[t]
        la -= logsumexp(la)
        w = np.exp(la)
        out.append(np.array([np.sum(w[:, a:b] * np.arange(len(X))[:, None]) / w[:, a:b].sum()
                             for a, b in zip(at[:-1], at[1:])]))
    assert len(out[0]) == C
    return out


@pytest.mark.parametrize('switch,entry,scale', [(0.1, 'start', 1.0), (0.01, 'uniform', 0.2)])
def test_run_starts_equal_the_augmented_brute_filter(models, switch, entry, scale):
    rng = np.random.default_rng(11)
    X = rng.normal(size=(14, 2)) * 1.2
    expected = brute_run_starts(models, X, switch, entry, scale)
    scorer = ContinuousScorer(models, switch, entry, scale=scale, track_entry=True)
    plain = ContinuousScorer(models, switch, entry, scale=scale)
    for y, starts in zip(X, expected):
        log_bs = [frame_log_densities(m, y) for m in models]
        np.testing.assert_array_equal(scorer.update(log_bs), plain.update(log_bs))
        got = [scorer.run_start(c) for c in range(len(models))]
        np.testing.assert_allclose(got, starts, rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match='track_entry'):
        plain.run_start(0)


# end weights per model (joint state order); None: every state ends the motion
END_WEIGHTS = [np.array([0.0, 0.2, 0.8]), np.array([0.0, 0.0, 0.5, 0.0, 0.1, 0.4]), None]


@pytest.mark.parametrize('switch,end_switch,entry,scale', [(1e-3, 0.2, 'start', 1.0),
                                                           (0.05, 0.01, 'uniform', 0.3),
                                                           (1e-4, 0.5, 0.3, 0.05)])
def test_end_hazards_equal_the_big_hmm_with_state_hazards(models, switch, end_switch, entry,
                                                          scale):
    """A state's switch hazard is rho + (end_switch - rho) e(s) / max e: brute force."""
    rng = np.random.default_rng(17)
    X = rng.normal(size=(25, 2)) * 1.5
    offsets = np.array([0.0, 0.4, -0.3])
    expected = brute_filter(models, X, switch, entry, offsets, scale, end_switch, END_WEIGHTS)
    starts = brute_run_starts(models, X, switch, entry, scale, end_switch, END_WEIGHTS)
    scorer = ContinuousScorer(models, switch, entry, offsets, scale, track_entry=True,
                              end_switch=end_switch, end_weights=END_WEIGHTS)
    bank = BankScorer(models)
    shifted = ContinuousScorer(models, switch, entry, np.zeros(3), scale, track_entry=True,
                               end_switch=end_switch, end_weights=END_WEIGHTS)
    for y, (post, predictive, evidence), start in zip(X, expected, starts):
        log_bs = bank.log_densities(y)
        got = scorer.update(log_bs)
        np.testing.assert_allclose(got, post, rtol=0, atol=1e-9)
        np.testing.assert_allclose(scorer.log_predictive, predictive, rtol=0, atol=1e-9)
        assert scorer.log_evidence == pytest.approx(evidence, abs=1e-9)
        shifted.update(log_bs)      # run starts do not depend on the offsets: brute has none
        np.testing.assert_allclose([shifted.run_start(c) for c in range(3)], start,
                                   rtol=0, atol=1e-9)


def test_exit_equal_to_switch_is_the_state_independent_filter(models):
    rng = np.random.default_rng(19)
    X = rng.normal(size=(20, 2))
    plain = ContinuousScorer(models, 0.02, 'start', track_entry=True)
    gated = ContinuousScorer(models, 0.02, 'start', track_entry=True, end_switch=0.02,
                             end_weights=END_WEIGHTS)
    for y in X:
        log_bs = [frame_log_densities(m, y) for m in models]
        np.testing.assert_allclose(gated.update(log_bs), plain.update(log_bs), atol=1e-12)
        np.testing.assert_allclose(gated.run_start(1), plain.run_start(1), atol=1e-9)


def test_a_run_is_not_cut_before_its_model_reaches_an_end_state():
    """Two left-to-right models; the second's start fits the first's middle a little better."""
    A = np.array([[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]])
    models = []
    for means in ([[0.0], [2.5], [4.0]], [[2.0], [6.0], [8.0]]):
        m = GaussianHMM(n_states=3, topology='left-to-right')
        m.startprob_, m.transmat_ = np.eye(3)[0], A
        m.means_, m.covars_ = np.array(means), np.full((3, 1), 0.1)
        models.append(m)
    ends = [np.array([0.0, 0.0, 1.0])] * 2
    X = np.array([[0.0]] * 8 + [[2.0]] * 6 + [[4.0]] * 8)   # model a's whole motion
    labels = {}
    for switch, end_switch in ((0.05, None), (1e-4, 0.05)):
        scorer = ContinuousScorer(models, switch, 'start', end_switch=end_switch, end_weights=ends)
        labels[end_switch] = [int(np.argmax(scorer.update([frame_log_densities(m, y)
                                                           for m in models]))) for y in X]
    assert 1 in labels[None][8:14]        # a constant hazard jumps into b's start
    assert labels[0.05] == [0] * len(X)   # inside a, a switch costs 1e-4: a runs on


def test_far_frames_do_not_underflow_and_still_match(models):
    """Frames thousands of nats from every state: log space keeps every class exact."""
    rng = np.random.default_rng(8)
    X = np.concatenate([rng.normal(size=(6, 2)), rng.normal(size=(6, 2)) * 60.0,
                        rng.normal(size=(6, 2))])
    expected = brute_filter(models, X, 1e-3, 'start', np.zeros(3))
    scorer = ContinuousScorer(models, 1e-3, 'start')
    for y, (post, _, evidence) in zip(X, expected):
        got = scorer.update([frame_log_densities(m, y) for m in models])
        np.testing.assert_allclose(got, post, rtol=0, atol=1e-9)
        assert np.isfinite(scorer.log_evidence)
        assert scorer.log_evidence == pytest.approx(evidence, rel=1e-12)


def test_reset_restarts_from_the_prior(models):
    rng = np.random.default_rng(9)
    X = rng.normal(size=(20, 2))
    scorer = ContinuousScorer(models, 0.01, 'start')
    for y in X:
        scorer.update([frame_log_densities(m, y) for m in models])
    scorer.reset()
    assert scorer.frames == 0
    fresh = ContinuousScorer(models, 0.01, 'start')
    for y in X[10:]:
        a = scorer.update([frame_log_densities(m, y) for m in models])
        b = fresh.update([frame_log_densities(m, y) for m in models])
    np.testing.assert_array_equal(a, b)


def test_bank_log_densities_are_each_models_own(models):
    bank = BankScorer(models)
    y = np.array([0.3, -0.2])
    for got, m in zip(bank.log_densities(y), models):
        np.testing.assert_allclose(got, frame_log_densities(m, y), rtol=1e-12)


def test_bad_parameters_are_refused_with_their_name(models):
    with pytest.raises(ValueError, match='switch'):
        ContinuousScorer(models, 0.0)
    with pytest.raises(ValueError, match='entry'):
        ContinuousScorer(models, 0.1, 'middle')
    with pytest.raises(ValueError, match='entry share'):
        ContinuousScorer(models, 0.1, 1.5)
    with pytest.raises(ValueError, match='offsets'):
        ContinuousScorer(models, 0.1, 'start', [0.0])
    with pytest.raises(ValueError, match='scale'):
        ContinuousScorer(models, 0.1, 'start', scale=0.0)
    with pytest.raises(ValueError, match='empty'):
        ContinuousScorer([], 0.1)
    with pytest.raises(ValueError, match='end_switch'):
        ContinuousScorer(models, 0.1, end_switch=1.0)
    with pytest.raises(ValueError, match='end weights of model 0'):
        ContinuousScorer(models, 0.1, end_switch=0.2, end_weights=[np.zeros(3), None, None])
    with pytest.raises(ValueError, match='one entry per model'):
        ContinuousScorer(models, 0.1, end_switch=0.2, end_weights=[None])
