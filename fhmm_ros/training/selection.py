"""
Model order per class: each label's shape chosen among candidate specs by BIC or held out.

The maths is fhmm_ros.core.selection; here every (label, candidate) is one job-runner task,
and the record keeps the whole table (BIC always, the held-out per-frame log-likelihood when
that is the criterion), so both criteria can be reported side by side.
"""
from dataclasses import dataclass
import time

from fhmm_ros.core.selection import bic, fit_best, heldout_log_likelihood
from fhmm_ros.library import model_arrays
from fhmm_ros.training.fit import factory, model_of, NUMERICAL_ERRORS, spec_name
from fhmm_ros.training.jobs import runner_of, Task
import numpy as np


@dataclass
class Selected:
    """One class's selection: the winning spec, its fitted model, the table, EM history."""

    candidate: dict
    model: object
    record: dict
    history: list


def selection_task(spec, sequences, criterion, iterations, tol, seed, n_init, n_folds):
    """Score one spec on one class: BIC of the best of n_init fits, held-out if asked."""
    start = time.perf_counter()
    make = factory(spec, iterations, tol)
    row = {'candidate': spec_name(spec)}
    arrays, history = None, None
    try:
        with np.errstate(all='ignore'):
            model = fit_best(make, sequences, n_init, seed)
            frames = sum(len(X) for X in sequences)
            log_l = sum(model.score(X) for X in sequences)
            row.update(n_params=int(model.n_params), bic=float(bic(model, sequences)),
                       log_likelihood_per_frame=float(log_l / frames))
            if criterion == 'heldout':
                row['heldout_ll_per_frame'] = float(heldout_log_likelihood(
                    make, sequences, n_folds, seed, n_init))
        if not all(np.isfinite(v) for k, v in row.items() if k != 'candidate'):
            raise ValueError('non-finite score')
        arrays, history = model_arrays(model), list(model.monitor_.history)
    except NUMERICAL_ERRORS as exc:
        row['error'] = f'{type(exc).__name__}: {str(exc)[:120]}'
    row['seconds'] = round(time.perf_counter() - start, 3)
    return {'row': row, 'arrays': arrays, 'history': history}


def select_orders(data, candidates, criterion='bic', iterations=100, tol=None, seed=0,
                  n_init=1, n_folds=3, jobs=1, progress=True):
    """
    Choose each class's model shape among candidate specs by 'bic' or 'heldout'.

    data: {label: [(T, D) arrays]}; jobs: a count of processes or a jobs.Runner. Returns
    {label: Selected}.
    """
    if criterion not in ('bic', 'heldout'):
        raise ValueError(f"criterion must be 'bic' or 'heldout', got {criterion!r}")
    for label, seqs in data.items():
        if criterion == 'heldout' and len(seqs) < 2:
            raise ValueError(f'{label}: held-out selection needs at least 2 takes, '
                             f'got {len(seqs)}')
    tasks = [Task((label, spec_name(c)), selection_task,
                  {'spec': c, 'sequences': list(seqs), 'criterion': criterion,
                   'iterations': iterations, 'tol': tol, 'seed': int(seed),
                   'n_init': int(n_init), 'n_folds': int(n_folds)},
                  size=sum(len(X) for X in seqs))
             for label, seqs in data.items() for c in candidates]
    results = runner_of(jobs, progress=progress).run(tasks, 'select')
    chosen = {}
    for label in data:
        rows = [results[(label, spec_name(c))]['row'] for c in candidates]
        ok = [(c, r) for c, r in zip(candidates, rows) if 'error' not in r]
        if not ok:
            raise RuntimeError(f'{label}: every candidate failed: {rows}')
        if criterion == 'bic':
            best, _ = min(ok, key=lambda cr: cr[1]['bic'])
        else:
            best, _ = max(ok, key=lambda cr: cr[1]['heldout_ll_per_frame'])
        by_bic = min(ok, key=lambda cr: cr[1]['bic'])[0]
        record = {'criterion': criterion, 'chosen': spec_name(best),
                  'chosen_by_bic': spec_name(by_bic),
                  'iterations': int(iterations), 'restarts': int(n_init), 'seed': int(seed),
                  'table': rows}
        if 'min_covar' in best:
            record['min_covar'] = best['min_covar']
        if criterion == 'heldout':
            record['folds'] = int(n_folds)
        result = results[(label, spec_name(best))]
        chosen[label] = Selected(best, model_of(best, result['arrays']), record,
                                 result['history'])
    return chosen
