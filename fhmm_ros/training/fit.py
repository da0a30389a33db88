"""
The one model factory and the one fit policy of every trainer.

A spec names a model shape: 'fhmm:2x15' (chains x states), 'hmm:15', or the same as a dict
{'family', 'n_chains', 'n_states', 'topology', 'min_covar'} (the form records keep). Seeds
are per task: a task's random state is a pure function of (base seed, task identity), never
of the worker that runs it. A model trained on all of a class's takes has the empty identity
(its random state is the base seed itself, as the committed libraries were trained); fold
models and retries append their identity ([seed, fold + 1], [..., attempt]).
"""
import math
import re
import time

from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.library import build_model, model_arrays
import numpy as np

FAMILIES = {'fhmm': FactorialHMM, 'hmm': GaussianHMM}
FIT_ATTEMPTS = 3           # fresh initialisations tried when EM fails numerically
DEFAULT_CANDIDATES = {'fhmm': 'fhmm:2x5,2x10,2x15,3x5', 'hmm': 'hmm:5,10,15'}
NUMERICAL_ERRORS = (ValueError, FloatingPointError, np.linalg.LinAlgError)
_ITEM = re.compile(r'^\s*(\d+)\s*(?:x\s*(\d+))?\s*$')


class FitError(RuntimeError):
    """EM failed numerically on every initialisation tried."""


# -- specs ------------------------------------------------------------------------------------
def parse_specs(text, topology='left-to-right', min_covar=None):
    """
    Parse 'fhmm:2x5,2x10;hmm:5,15' into spec dicts (family, chains, states, topology).

    An FHMM item is CHAINSxSTATES (a bare number means 2 chains); an HMM item is STATES.
    """
    specs = []
    for part in filter(None, (p.strip() for p in str(text).split(';'))):
        family, _, items = part.partition(':')
        family = family.strip().lower()
        if family not in FAMILIES or not items.strip():
            raise ValueError(f'candidates: expected fhmm:MxN,... or hmm:N,..., got {part!r}')
        for item in items.split(','):
            match = _ITEM.match(item)
            if not match:
                raise ValueError(f'candidates: cannot read {item!r} in {part!r}')
            a, b = int(match.group(1)), match.group(2)
            if family == 'hmm':
                if b is not None:
                    raise ValueError(f'candidates: an HMM has one chain, got {item!r}')
                spec = {'family': 'hmm', 'n_states': a}
            else:
                chains, states = (a, int(b)) if b is not None else (2, a)
                spec = {'family': 'fhmm', 'n_chains': chains, 'n_states': states}
            if min(spec.get('n_chains', 1), spec['n_states']) < 1:
                raise ValueError(f'candidates: chains and states must be >= 1, got {item!r}')
            spec['topology'] = topology
            if spec not in specs:
                specs.append(spec)
    if not specs:
        raise ValueError('candidates: none given')
    return with_floor(specs, min_covar)


def as_spec(spec, topology='left-to-right'):
    """Return a spec dict from a spec string ('hmm:15') or a spec dict (copied)."""
    if isinstance(spec, str):
        specs = parse_specs(spec, topology)
        if len(specs) != 1:
            raise ValueError(f'expected one model shape, got {spec!r}')
        return specs[0]
    return dict(spec)


def spec_name(spec):
    """Return 'fhmm:2x15' or 'hmm:15' for a spec."""
    spec = as_spec(spec)
    if spec['family'] == 'hmm':
        return f'hmm:{int(spec["n_states"])}'
    return f'fhmm:{int(spec.get("n_chains", 2))}x{int(spec["n_states"])}'


def shape(spec):
    """Return (kind, chains, states) of a spec, as the library index records them."""
    spec = as_spec(spec)
    chains = 1 if spec['family'] == 'hmm' else int(spec.get('n_chains', 2))
    return spec['family'], chains, int(spec['n_states'])


def with_floor(specs, min_covar):
    """Return specs trained with variance floor min_covar (None: the core's default)."""
    if min_covar is None:
        return [dict(c) for c in specs]
    if not float(min_covar) > 0:
        raise ValueError(f'min_covar must be positive, got {min_covar}')
    return [{**c, 'min_covar': float(min_covar)} for c in specs]


SMALLEST_FLOOR = 1e-6     # a relative floor never goes below this (a joint that never moves)


def relative_floor(sequences, fraction, min_covar=None):
    """
    Return one variance floor per feature: fraction x that feature's variance in sequences.

    sequences: every (T, F) observation array the library is trained on, of all its classes
    pooled, so that every class gets the same floor (a broad class must not get a broader
    one). min_covar, if given, is a lower bound (the absolute floor); SMALLEST_FLOOR always.
    """
    if isinstance(fraction, bool) or not (isinstance(fraction, (int, float)) and
                                          math.isfinite(fraction) and fraction > 0):
        raise ValueError(f'the relative floor must be a positive fraction, got {fraction!r}')
    Y = np.concatenate([np.asarray(X, dtype=float) for X in sequences])
    floor = np.maximum(float(fraction) * Y.var(axis=0), SMALLEST_FLOOR)
    if min_covar is not None:
        floor = np.maximum(floor, float(min_covar))
    return [float(v) for v in floor]


def make_model(spec, iterations=100, tol=None, seed=0, **overrides):
    """
    Return an untrained core model of a spec: the one factory.

    tol=None runs exactly `iterations` EM iterations; overrides go to the constructor.
    """
    kwargs = as_spec(spec)
    family = kwargs.pop('family', 'fhmm')
    if family not in FAMILIES:
        raise ValueError(f'family must be one of {sorted(FAMILIES)}, got {family!r}')
    kwargs.update(n_iter=int(iterations), tol=-np.inf if tol is None else float(tol),
                  random_state=seed)
    kwargs.update(overrides)
    return FAMILIES[family](**kwargs)


def factory(spec, iterations=100, tol=None):
    """Return random_state -> untrained model of spec (what core.selection expects)."""
    spec = as_spec(spec)

    def make(random_state):
        return make_model(spec, iterations, tol, random_state)
    return make


def model_of(spec, arrays):
    """Return a model of spec with its parameters set from arrays (model_arrays's dict)."""
    kind, chains, states = shape(spec)
    return build_model(kind, chains, states, as_spec(spec)['topology'], arrays)


# -- seeds ------------------------------------------------------------------------------------
def task_seed(seed, *identity):
    """Return the random state of a task: the base seed, then the task's identity."""
    base = [int(s) for s in seed] if isinstance(seed, (list, tuple)) else [int(seed)]
    parts = base + [int(i) for i in identity]
    return parts[0] if len(parts) == 1 else parts


# -- the fit policy ---------------------------------------------------------------------------
def fit_with_retries(make, sequences, attempts=FIT_ATTEMPTS, callback=None, name='model'):
    """
    Fit make(attempt) for attempt = 0, 1, ... until EM succeeds: the one fit policy.

    EM fails numerically when it raises (singular covariances, no reachable state) or ends on
    a non-finite log-likelihood; then a fresh initialisation is tried. Returns (model, the
    errors of the failed attempts) so a record can show it happened; raises FitError when
    every attempt failed. callback(monitor) is called after every E-step (progress).
    """
    errors = []
    for attempt in range(int(attempts)):
        model = make(attempt)
        try:
            with np.errstate(all='ignore'):
                model.fit(sequences, callback=callback)
            history = model.monitor_.history
            if not history or np.isfinite(history[-1]):
                return model, errors
            errors.append('non-finite log-likelihood')
        except NUMERICAL_ERRORS as exc:
            errors.append(f'{type(exc).__name__}: {str(exc)[:120]}')
    raise FitError(f'{name}: EM failed {attempts} times: {errors}')


def fit_model(spec, sequences, iterations=100, tol=None, seed=0, callback=None):
    """
    Fit a spec with the fit policy; attempt a is seeded task_seed(seed) then (seed, a).

    The segments start (GaussianHMM init='segments') does not depend on the seed, so a retry
    after it failed starts at random instead (the model's `init` says which start it kept).
    """
    segments = as_spec(spec).get('init') == 'segments'

    def make(attempt):
        overrides = {'init': 'random'} if attempt and segments else {}
        return make_model(spec, iterations, tol, seed if attempt == 0 else
                          task_seed(seed, attempt), **overrides)
    return fit_with_retries(make, sequences, callback=callback, name=spec_name(spec))


def per_frame_scores(model, sequences):
    """Return the log-likelihood per frame of each sequence (NaN kept: callers decide)."""
    with np.errstate(all='ignore'):
        return [float(model.score(X)) / len(X) for X in sequences]


def fit_task(spec, sequences, iterations=100, tol=None, seed=0, score=(), progress=None):
    """
    Fit one model and score further sequences with it: a pure task for the job runner.

    Returns plain data (the parameter arrays, the EM history, failed attempts, per-frame
    scores of `score`, the HMM start kept (None for an FHMM), seconds) so that it travels
    cheaply back from a worker.
    """
    start = time.perf_counter()
    model, errors = fit_model(spec, sequences, iterations, tol, seed, callback=progress)
    return {'arrays': model_arrays(model), 'history': list(model.monitor_.history),
            'errors': errors, 'scores': per_frame_scores(model, score),
            'init': getattr(model, 'init', None), 'seconds': time.perf_counter() - start}
