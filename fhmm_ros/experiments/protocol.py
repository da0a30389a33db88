"""
The paper's protocol as independent tasks: train one class in one trial, or one distance column.

A task is a pure function of (settings, data, trial, index) with its own random generator
seeded by (seed, trial, index), so results do not depend on how tasks are spread over worker
processes. Three model families are trained per class:

- fhmm:  FactorialHMM, n_chains x n_states left-to-right chains (paper: 2 x 15);
- big:   GaussianHMM with n_states ** n_chains states (paper: 225), the FHMM's joint state
         space without the factorisation; see big_topology below;
- small: GaussianHMM with n_states left-to-right states (paper: 15).

big_topology: 'product' (default) allows exactly the FHMM's joint transitions (each chain
coordinate stays or moves +1/+2, start in (0, 0)) with free per-state parameters; 'ergodic'
allows every transition. A 225-state left-to-right *chain* would need training takes of at
least 225 frames, which HDM05's cut takes are not (14-226 frames at 30 Hz).
"""
from dataclasses import asdict, dataclass
import time

from fhmm_ros.core.distance import distance_matrix, rate_column
from fhmm_ros.core.dtw import dtw_rms
from fhmm_ros.core.generation import greedy_generate
from fhmm_ros.core.topology import min_frames, random_transmat, transition_mask
from fhmm_ros.training import fit
import numpy as np

FAMILIES = ('fhmm', 'big', 'small')
BIG_TOPOLOGIES = ('product', 'ergodic')
DISTANCE_FAMILIES = ('small', 'fhmm')  # Tables III-V: HMM-15 and FHMM motion spaces
MAX_FIT_ATTEMPTS = 3  # fresh random initialisations tried when EM fails numerically
GREEDY_CAP = 4  # greedy output capped at this many times the longest training take


@dataclass
class Settings:
    """Everything a task needs besides the data; stored with the results."""

    seed: int = 0
    trials: int = 3
    iterations: int = 100
    tol: float = float('-inf')
    n_chains: int = 2
    n_states: int = 15
    big_topology: str = 'product'
    train_size: int = 5
    distance_samples: int = 10
    rate: float = 30.0

    def family_names(self):
        """Human-readable family names, e.g. FHMM 2x15, HMM-225, HMM-15."""
        return {'fhmm': f'FHMM {self.n_chains}x{self.n_states}',
                'big': f'HMM-{self.n_states ** self.n_chains}',
                'small': f'HMM-{self.n_states}'}

    def min_train_frames(self):
        """Frames a take needs to train every family (left-to-right: one per state)."""
        return min_frames(self.n_states, 'left-to-right')

    def as_dict(self):
        """Plain dict for JSON."""
        return asdict(self)


def task_rng(settings, trial, index, stream=0):
    """Independent generator for one task, a pure function of (seed, stream, trial, index)."""
    return np.random.default_rng([int(settings.seed), int(stream), int(trial), int(index)])


def product_transitions(sizes, rng):
    """Random transition matrix of one chain over the joint state space of left-to-right chains."""
    mask = np.ones((1, 1), dtype=bool)
    for n in sizes:
        mask = np.kron(mask, transition_mask(n, 'left-to-right')).astype(bool)
    A = rng.uniform(0.0, 1.0, mask.shape) * mask
    return A / A.sum(axis=1, keepdims=True)


def make_model(settings, family, rng):
    """Return an unfitted model of a family with a random initialisation drawn from rng."""
    S, M = settings.n_states, settings.n_chains
    common = {'iterations': settings.iterations, 'tol': settings.tol,
              'seed': int(rng.integers(2 ** 31))}
    if family == 'fhmm':
        return fit.make_model({'family': 'fhmm', 'n_chains': M, 'n_states': S,
                               'topology': 'left-to-right'}, **common)
    if family == 'small':
        return fit.make_model({'family': 'hmm', 'n_states': S, 'topology': 'left-to-right'},
                              **common)
    if family != 'big':
        raise ValueError(f'family must be one of {FAMILIES}, got {family!r}')
    if settings.big_topology not in BIG_TOPOLOGIES:
        raise ValueError(f'big_topology must be one of {BIG_TOPOLOGIES}, '
                         f'got {settings.big_topology!r}')
    K = S ** M
    model = fit.make_model({'family': 'hmm', 'n_states': K, 'topology': 'ergodic'},
                           init_params='mc', **common)
    if settings.big_topology == 'product':
        model.transmat_ = product_transitions([S] * M, rng)
        model.startprob_ = np.eye(K)[0]
    else:
        model.transmat_ = random_transmat(K, 'ergodic', rng)
        model.startprob_ = rng.dirichlet(np.ones(K))
    return model


def fit_with_restarts(settings, family, sequences, rng):
    """Fit a fresh model by the one fit policy; each retry draws its initialisation from rng."""
    return fit.fit_with_retries(lambda attempt: make_model(settings, family, rng), sequences,
                                attempts=MAX_FIT_ATTEMPTS, name=family)


def choose_training(settings, takes, rng):
    """Pick train_size random takes long enough to train on; the rest are held out."""
    eligible = [i for i, X in enumerate(takes) if len(X) >= settings.min_train_frames()]
    if len(eligible) < settings.train_size or len(takes) <= settings.train_size:
        raise ValueError(f'need more than {settings.train_size} takes, {settings.train_size} '
                         f'of them >= {settings.min_train_frames()} frames; got {len(takes)} '
                         f'({len(eligible)} long enough)')
    return sorted(int(i) for i in rng.choice(eligible, settings.train_size, replace=False))


def train_class(settings, data, trial, class_index):
    """
    Train the three families on one class in one trial; score every take; generate.

    data: {label: [(T, D) arrays]} in a fixed label order. Returns a plain dict with the
    models, the training take indices, log-likelihoods {family: {label: [per take]}}, greedy
    outputs, DTW RMS against each training take, iterations run and fit timings.
    """
    labels = list(data)
    label = labels[class_index]
    rng = task_rng(settings, trial, class_index)
    train = choose_training(settings, data[label], rng)
    sequences = [data[label][i] for i in train]
    out = {'trial': trial, 'label': label, 'train': train, 'models': {}, 'scores': {},
           'greedy': {}, 'rms': {}, 'iterations': {}, 'seconds': {}, 'fit_errors': {}}
    for family in FAMILIES:
        start = time.perf_counter()
        model, errors = fit_with_restarts(settings, family, sequences, rng)
        out['seconds'][family] = time.perf_counter() - start
        out['fit_errors'][family] = errors
        out['iterations'][family] = model.monitor_.iter
        out['models'][family] = model
        with np.errstate(all='ignore'):
            out['scores'][family] = {lab: [float(model.score(X)) for X in takes]
                                     for lab, takes in data.items()}
        Y = greedy_generate(model, max_frames=GREEDY_CAP * max(len(X) for X in sequences))
        out['greedy'][family] = Y
        out['rms'][family] = [dtw_rms(Y, X) for X in sequences]
    return out


def distance_column(settings, models, lengths, trial, j):
    """Column j of the raw rate matrix R[i, j] (samples drawn from models[j]), as a list."""
    with np.errstate(all='ignore'):
        col = rate_column(models, j, settings.distance_samples, int(lengths[j]),
                          task_rng(settings, trial, j, stream=1))
    return col.tolist()


def within_class_distance(settings, model_a, model_b, lengths, trial, k):
    """
    Distance between two models of one class trained in different trials (other takes).

    This is the spread of a class's models caused by the choice of training takes and the
    random initialisation: the yardstick for how far apart two classes' models are.
    """
    with np.errstate(all='ignore'):
        d = distance_matrix([model_a, model_b], settings.distance_samples,
                            [int(n) for n in lengths], task_rng(settings, trial, k, stream=2))
    return float(d[0, 1])
