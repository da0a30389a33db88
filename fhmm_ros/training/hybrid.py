"""
Hybrid libraries: an FHMM only for the classes whose motions crowd, an HMM elsewhere.

A hybrid library answers the paper's closing question. It trains an HMM and an FHMM per class,
measures the motion space with the HMMs (the sampled symmetrised distance of
fhmm_ros.core.distance, nats per frame) and keeps an FHMM only for the classes whose nearest
neighbour is closer than a threshold. The threshold is chosen on held-out takes: for
k = 0..C, the k classes with the closest neighbours get FHMMs, the held-out takes are
classified by models trained without them, and the cheapest k with the best accuracy wins.

Recognition across mixed model types is fair as it stands: every model, HMM or FHMM, gives
the exact log density (forward algorithm, no variational bound) of the same frames in the
same units, divided by the same number of frames, so the argmax is the Bayes decision with
equal priors. No BIC-like penalty is added: the frames scored are new to every model, and a
penalty corrects only for scoring a model on the data it was fitted to.
"""
from dataclasses import dataclass, field
import zlib

from fhmm_ros.core.distance import rate_column, symmetrise
from fhmm_ros.core.selection import folds
from fhmm_ros.library import model_arrays
from fhmm_ros.training.fit import as_spec, fit_task, model_of, spec_name, task_seed
from fhmm_ros.training.jobs import runner_of, Task
import numpy as np

SPACE = 'hmm_space'        # sub-folder of a hybrid library holding its distance-space HMMs
RULE = ('keep an FHMM for a class whose nearest neighbour in the HMM space is closer than '
        'threshold (symmetrised sampled distance, nats/frame); an HMM otherwise')


# -- the HMM space ----------------------------------------------------------------------------
def distance_task(models, j, n_samples, n_frames, seed):
    """Column j of the sampled rate matrix (samples from model j): a pure task."""
    models = [model_of(c, a) for c, a in models]
    with np.errstate(all='ignore'):
        return rate_column(models, j, n_samples, n_frames, np.random.default_rng(seed))


def distances(models, specs, lengths, n_samples=10, seed=0, jobs=1, progress=False):
    """
    Symmetrised sampled distances between models (fhmm_ros.core.distance), one task per column.

    Column j draws n_samples sequences of lengths[j] frames from models[j] with its own
    generator [seed, 7, j], so the matrix does not depend on how many workers computed it.
    """
    shared = [(c, model_arrays(m)) for c, m in zip(specs, models)]
    tasks = [Task(('distance', j), distance_task,
                  {'models': shared, 'j': j, 'n_samples': int(n_samples),
                   'n_frames': int(lengths[j]), 'seed': task_seed(seed, 7, j)})
             for j in range(len(models))]
    done = runner_of(jobs, progress=progress).run(tasks, 'distances')
    R = np.column_stack([done[('distance', j)] for j in range(len(models))])
    return symmetrise(R)


# -- the hybrid rule --------------------------------------------------------------------------
def nearest_neighbours(labels, d):
    """Return {label: (nearest other label, its distance)} from a distance matrix."""
    d = np.asarray(d, dtype=float)
    out = {}
    for i, label in enumerate(labels):
        others = [j for j in range(len(labels)) if j != i]
        j = min(others, key=lambda k: (d[i, k], labels[k]))
        out[label] = (labels[j], float(d[i, j]))
    return out


def fhmm_order(labels, nearest):
    """Classes by increasing nearest-neighbour distance: the order they get FHMMs in."""
    return sorted(labels, key=lambda x: (nearest[x][1], x))


def threshold_between(distances, k):
    """
    Threshold giving FHMMs to the k closest of sorted nearest-neighbour distances.

    0 for k = 0 (no class), inf for all; otherwise the geometric mean of the k-th and
    (k+1)-th distances (they span orders of magnitude, so the midpoint would sit too high).
    """
    distances = sorted(float(x) for x in distances)
    if k <= 0:
        return 0.0
    if k >= len(distances):
        return float('inf')
    lo, hi = max(distances[k - 1], 1e-12), max(distances[k], 1e-12)
    return float(np.sqrt(lo * hi))


def mixed_accuracy(scores_hmm, scores_fhmm, truth, use_fhmm):
    """
    Accuracy of argmax over classes, class c scored by its FHMM where use_fhmm[c].

    scores_*: (n_takes, n_classes) log-likelihoods per frame of held-out takes; truth: the
    class index of each take.
    """
    S = np.where(np.asarray(use_fhmm, bool)[None, :], scores_fhmm, scores_hmm)
    return float(np.mean(np.argmax(S, axis=1) == np.asarray(truth)))


def sweep(labels, nearest, scores_hmm, scores_fhmm, truth, n_params):
    """
    Held-out accuracy and size of the libraries giving FHMMs to the k closest classes.

    n_params: {label: (hmm params, fhmm params)}. Returns rows for k = 0..C and the index of
    the chosen row: the best accuracy, ties to the fewest FHMMs. A threshold cannot separate
    classes at the same distance (mutual nearest neighbours), so such k are skipped.
    """
    order = fhmm_order(labels, nearest)
    distances = [nearest[x][1] for x in order]
    rows = []
    for k in range(len(labels) + 1):
        if 0 < k < len(labels) and distances[k - 1] >= distances[k]:
            continue
        chosen = set(order[:k])
        use = [x in chosen for x in labels]
        size = sum(n_params[x][1] if x in chosen else n_params[x][0] for x in labels)
        rows.append({'n_fhmm': k, 'threshold': threshold_between(distances, k),
                     'accuracy': mixed_accuracy(scores_hmm, scores_fhmm, truth, use),
                     'n_params': int(size), 'fhmm_classes': sorted(chosen)})
    best = max(range(len(rows)), key=lambda i: (rows[i]['accuracy'], -rows[i]['n_fhmm']))
    return rows, best


def inner_folds(items, n_folds, seed, groups=None):
    """
    Held-out folds over the takes of every class: [{label: [test take indices]}].

    groups (take name -> group or None): leave one group out, e.g. one actor, when the names
    give at least two groups; otherwise a seeded k-fold over each class's takes. A class
    never has all its takes in one fold (it would have nothing to train on): such a test
    set is dropped. Returns (folds, the groups or None).
    """
    out, found = None, None
    if groups is not None:
        names = {label: [groups(name) for name, _ in takes] for label, takes in items.items()}
        found = sorted({g for gs in names.values() for g in gs if g is not None})
        if len(found) >= 2:
            out = [{label: [i for i, g in enumerate(gs) if g == group]
                    for label, gs in names.items()} for group in found]
        else:
            found = None
    if out is None:
        out = [{} for _ in range(max(2, int(n_folds)))]
        for label, takes in items.items():
            if len(takes) < 2:
                continue
            rng = np.random.default_rng([int(seed), zlib.crc32(label.encode('utf-8'))])
            for k, part in enumerate(folds(len(takes), n_folds, rng)):
                out[k][label] = part
    for part in out:
        for label in list(part):
            if len(part[label]) >= len(items[label]):
                part[label] = []
    return out, found


@dataclass
class Hybrid:
    """Both families per class, the distance space, the held-out sweep and the choice."""

    labels: list
    hmms: dict                 # label -> GaussianHMM trained on all takes
    fhmms: dict                # label -> FactorialHMM trained on all takes
    specs: dict                # label -> (hmm candidate, fhmm candidate)
    distances: np.ndarray      # (C, C) HMM-space distances, labels order
    nearest: dict              # label -> (neighbour, distance)
    threshold: float
    choice: dict               # label -> 'fhmm' or 'hmm'
    record: dict               # the index's 'hybrid' record
    provenance: dict           # label -> the model's 'hybrid' provenance
    histories: dict = field(default_factory=dict)   # (label, family) -> EM log-likelihoods
    heldout: dict = field(default_factory=dict)     # score tables of the held-out sweep
    scores: dict = field(default_factory=dict)      # the `score` sequences, (n, C) per family

    def models(self):
        """Return {label: the chosen model}."""
        return {x: (self.fhmms[x] if self.choice[x] == 'fhmm' else self.hmms[x])
                for x in self.labels}


def _per_label(spec, labels):
    """One candidate for every label, or a {label: candidate} mapping as given."""
    if isinstance(spec, str) or isinstance(spec, dict) and 'family' in spec:
        return {x: as_spec(spec) for x in labels}
    return {x: spec[x] for x in labels}


def reason(label, nearest, threshold, kind):
    """One sentence saying why a class got its model type."""
    neighbour, d = nearest
    rel = '<' if kind == 'fhmm' else '>='
    return (f'nearest neighbour {neighbour} at {d:.4g} nats/frame {rel} threshold '
            f'{threshold:.4g}: {kind.upper()}')


def train_hybrid(items, hmm, fhmm, iterations=100, tol=None, seed=0, jobs=1, n_folds=3,
                 groups=None, distance_samples=10, progress=True, score=()):
    """
    Train HMM and FHMM per class, measure the HMM space, choose the threshold held out.

    items: {label: [(take name, (T, D) array)]}; hmm and fhmm: a candidate dict, or one per
    label. Models on all takes are seeded with `seed` (as train does); fold models with
    [seed, fold]. Distances use distance_samples sequences per model of its mean take length.
    score: further sequences to score with the final models, in the worker processes; their
    (n, C) per-frame log-likelihoods come back in Hybrid.scores['hmm'] and ['fhmm'].
    """
    labels = sorted(items)
    if len(labels) < 2:
        raise ValueError('a hybrid library needs at least 2 classes (neighbours)')
    hmm, fhmm = _per_label(hmm, labels), _per_label(fhmm, labels)
    specs = {x: (hmm[x], fhmm[x]) for x in labels}
    parts, groups_found = inner_folds(items, n_folds, seed, groups)
    # Each fold's held-out takes, scored in the workers by every class's fold models.
    held = [[(c, items[x][i][1]) for c, x in enumerate(labels) for i in part.get(x, [])]
            for part in parts]
    tasks = []
    for x in labels:
        takes = [X for _, X in items[x]]
        for fold in [None] + list(range(len(parts))):
            test = set(parts[fold].get(x, [])) if fold is not None else set()
            train = [X for i, X in enumerate(takes) if i not in test]
            extra = list(score) if fold is None else [X for _, X in held[fold]]
            for family, c in zip(('hmm', 'fhmm'), specs[x]):
                tasks.append(Task((x, family, fold), fit_task, {
                    'spec': c, 'sequences': train, 'iterations': iterations, 'tol': tol,
                    'score': extra,
                    'seed': seed if fold is None else task_seed(seed, fold + 1)},
                    steps=int(iterations), size=sum(len(X) for X in train) * (
                        int(c.get('n_chains', 1)) * int(c['n_states']))))
    runner = runner_of(jobs, progress=progress)
    fits = runner.run(tasks, 'hybrid')
    model = {k: model_of(specs[k[0]][k[1] == 'fhmm'], r['arrays']) for k, r in fits.items()}
    hmms = {x: model[(x, 'hmm', None)] for x in labels}
    fhmms = {x: model[(x, 'fhmm', None)] for x in labels}
    lengths = [int(round(np.mean([len(X) for _, X in items[x]]))) for x in labels]
    d = distances([hmms[x] for x in labels], [specs[x][0] for x in labels], lengths,
                  distance_samples, seed, runner)
    nearest = nearest_neighbours(labels, d)

    def scored(family, fold):
        return np.array([fits[(y, family, fold)]['scores'] for y in labels], float).T

    truth = [c for fold_takes in held for c, _ in fold_takes]
    tables = {f: [scored(f, k) for k in range(len(parts)) if held[k]] for f in ('hmm', 'fhmm')}
    S_h, S_f = (np.nan_to_num(np.concatenate(tables[f]) if tables[f] else np.empty((0, 0)),
                              nan=-np.inf) for f in ('hmm', 'fhmm'))
    n_params = {x: (hmms[x].n_params, fhmms[x].n_params) for x in labels}
    if truth:
        table, best = sweep(labels, nearest, S_h, S_f, truth, n_params)
    else:                            # one take per class: nothing to hold out, keep all FHMMs
        table, best = [], None
    k = table[best]['n_fhmm'] if table else len(labels)
    threshold = threshold_between([nearest[x][1] for x in labels], k)
    choice = {x: 'fhmm' if nearest[x][1] < threshold else 'hmm' for x in labels}
    names = [(spec_name(h), spec_name(f)) for h, f in specs.values()]
    common = max(sorted(set(names)), key=names.count)     # the shape a new class gets
    record = {
        'rule': RULE, 'threshold': threshold, 'space': SPACE,
        'hmm': common[0], 'fhmm': common[1],
        'fhmm_classes': [x for x in labels if choice[x] == 'fhmm'],
        'distance': {'labels': labels, 'matrix': np.round(d, 6).tolist(),
                     'n_samples': int(distance_samples), 'n_frames': lengths,
                     'unit': 'nats/frame', 'seed': int(seed)},
        'heldout': {'folds': ('leave one group out: ' + ', '.join(map(str, groups_found))
                              if groups_found else f'{len(parts)}-fold over takes per class'),
                    'takes': len(truth), 'iterations': int(iterations),
                    'sweep': table, 'chosen': k,
                    'choice': 'best held-out accuracy, ties to the fewest FHMMs'},
        'fairness': 'log-likelihood per frame, exact for both types, no penalty',
    }
    floors = {c.get('min_covar') for pair in specs.values() for c in pair}
    if len(floors) == 1 and None not in floors:
        record['min_covar'] = floors.pop()        # new classes are trained with it too
    provenance = {x: {'choice': choice[x], 'nearest': nearest[x][0],
                      'distance': round(nearest[x][1], 6), 'threshold': threshold,
                      'reason': reason(x, nearest[x], threshold, choice[x]),
                      'hmm': spec_name(specs[x][0]), 'fhmm': spec_name(specs[x][1])}
                  for x in labels}
    histories = {(x, f): fits[(x, f, None)]['history'] for x in labels for f in ('hmm', 'fhmm')}
    scores = {f: np.nan_to_num(scored(f, None), nan=-np.inf) for f in ('hmm', 'fhmm')}
    return Hybrid(labels, hmms, fhmms, specs, d, nearest, threshold, choice, record, provenance,
                  histories, {'hmm': S_h, 'fhmm': S_f, 'truth': truth}, scores)
