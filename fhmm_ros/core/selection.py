"""
Model-order selection per motion class: BIC and held-out likelihood.

The maths only: how to compare candidate shapes, not how to build them. A factory
make(random_state) returns an unfitted model of one candidate (fhmm_ros.training.fit.factory
builds them from specs such as 'fhmm:2x10'). BIC uses all demonstrations (lower is better:
-2 log L + p ln n_frames, p = free parameters). Held-out selection trains on all but one fold
of demonstrations and scores the left-out fold, so it measures generalisation to new
performances directly (higher per-frame log-likelihood wins).
"""
from dataclasses import dataclass, field

import numpy as np


def fit_best(make, sequences, n_init=3, random_state=0):
    """
    Fit n_init models make(seed) and keep the one with the highest likelihood.

    EM finds local optima; restarts make the comparison between model orders about the
    orders, not about one unlucky initialisation. The seeds are drawn from random_state.
    """
    rng = np.random.default_rng(random_state)
    best, best_ll = None, -np.inf
    for _ in range(max(1, int(n_init))):
        model = make(int(rng.integers(2 ** 31)))
        model.fit(sequences)
        ll = sum(model.score(X) for X in sequences)
        if ll > best_ll:
            best, best_ll = model, ll
    return best


def bic(model, sequences):
    """Bayesian information criterion of a fitted model on its sequences (lower is better)."""
    n_frames = sum(len(X) for X in sequences)
    log_l = sum(model.score(X) for X in sequences)
    return -2.0 * log_l + model.n_params * np.log(n_frames)


def folds(n_items, n_folds, rng):
    """Split the item indices into n_folds shuffled, near-equal, non-empty folds."""
    n_folds = int(min(max(2, n_folds), n_items))
    order = rng.permutation(n_items)
    return [sorted(order[k::n_folds].tolist()) for k in range(n_folds)]


def heldout_log_likelihood(make, sequences, n_folds=5, random_state=0, n_init=3):
    """Mean per-frame log-likelihood of left-out demonstrations (cross-validated by take)."""
    if len(sequences) < 2:
        raise ValueError('held-out selection needs at least 2 demonstrations')
    rng = np.random.default_rng(random_state)
    total, frames = 0.0, 0
    for test in folds(len(sequences), n_folds, rng):
        train = [X for i, X in enumerate(sequences) if i not in test]
        model = fit_best(make, train, n_init, int(rng.integers(2 ** 31)))
        total += sum(model.score(sequences[i]) for i in test)
        frames += sum(len(sequences[i]) for i in test)
    return total / frames


@dataclass
class Selection:
    """Outcome of a selection: the winning candidate and every candidate's scores."""

    criterion: str
    best: object
    table: list = field(default_factory=list)


def select(sequences, candidates, factory, criterion='bic', n_folds=5, random_state=0,
           n_init=3):
    """
    Score every candidate by BIC or held-out likelihood and return a Selection.

    factory(candidate) returns the candidate's make(random_state).
    """
    if criterion not in ('bic', 'heldout'):
        raise ValueError(f"criterion must be 'bic' or 'heldout', got {criterion!r}")
    if not candidates:
        raise ValueError('candidates is empty')
    rows = []
    for candidate in candidates:
        make = factory(candidate)
        model = fit_best(make, sequences, n_init, random_state)
        row = {'candidate': candidate, 'n_params': model.n_params,
               'bic': float(bic(model, sequences))}
        if criterion == 'heldout':
            row['heldout_ll_per_frame'] = float(heldout_log_likelihood(
                make, sequences, n_folds, random_state, n_init))
        rows.append(row)
    if criterion == 'bic':
        best = min(rows, key=lambda r: r['bic'])
    else:
        best = max(rows, key=lambda r: r['heldout_ll_per_frame'])
    return Selection(criterion, best['candidate'], rows)
