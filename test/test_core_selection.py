"""Model-order selection recovers the number of states that generated the data."""
from fhmm_ros.core import GaussianHMM
from fhmm_ros.core.selection import bic, fit_best, folds, heldout_log_likelihood, select
import numpy as np
import pytest


@pytest.fixture(scope='module')
def three_state_data():
    truth = GaussianHMM(n_states=3, topology='ergodic')
    truth.startprob_ = np.array([1.0, 0.0, 0.0])
    truth.transmat_ = np.array([[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.1, 0.0, 0.9]])
    truth.means_ = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    truth.covars_ = np.full((3, 2), 0.3)
    return [truth.sample(150, random_state=s)[0] for s in range(6)]


CANDIDATES = [1, 2, 3, 6]


def hmm_factory(n_iter):
    """Return candidate (number of states) -> make(random_state), an ergodic GaussianHMM."""
    def factory(n_states):
        return lambda seed: GaussianHMM(n_states=n_states, topology='ergodic', n_iter=n_iter,
                                        random_state=seed)
    return factory


def test_bic_picks_the_generating_number_of_states(three_state_data):
    result = select(three_state_data, CANDIDATES, hmm_factory(30), 'bic')
    assert result.best == 3
    assert len(result.table) == 4


def test_heldout_prefers_three_states_over_too_few(three_state_data):
    ll = {n: heldout_log_likelihood(hmm_factory(30)(n), three_state_data, n_folds=3)
          for n in (1, 2, 3)}
    assert ll[3] > ll[2] > ll[1]


def test_bic_is_minus_two_log_likelihood_plus_parameter_penalty(three_state_data):
    model = hmm_factory(20)(3)(0).fit(three_state_data)
    n = sum(len(X) for X in three_state_data)
    log_l = sum(model.score(X) for X in three_state_data)
    assert model.n_params == 3 * 2 + 2 + 2 * 3 * 2
    assert bic(model, three_state_data) == pytest.approx(-2 * log_l + model.n_params * np.log(n))


def test_restarts_never_do_worse_than_one_initialisation(three_state_data):
    make = hmm_factory(20)(3)
    one = fit_best(make, three_state_data, n_init=1, random_state=4)
    many = fit_best(make, three_state_data, n_init=4, random_state=4)
    score = lambda m: sum(m.score(X) for X in three_state_data)  # noqa: E731
    assert score(many) >= score(one) - 1e-9


def test_folds_cover_every_item_once():
    parts = folds(7, 3, np.random.default_rng(0))
    assert sorted(i for p in parts for i in p) == list(range(7))
    assert all(parts)


def test_unknown_criterion_and_empty_candidates_are_rejected(three_state_data):
    with pytest.raises(ValueError, match="criterion must be 'bic' or 'heldout'"):
        select(three_state_data, CANDIDATES, hmm_factory(5), 'aic')
    with pytest.raises(ValueError, match='candidates is empty'):
        select(three_state_data, [], hmm_factory(5))
