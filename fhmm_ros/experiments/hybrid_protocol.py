"""
The hybrid-library protocol: leave one actor out, all-HMM vs all-FHMM vs hybrid.

Per fold, fhmm_ros.training.hybrid trains an HMM and an FHMM per class on the takes of the
other actors, measures the HMM space and picks the threshold by leaving one *training* actor
out; the all-HMM and all-FHMM libraries are those same models, so the three differ only in
which model each class keeps. Every fit is a job-runner task (jobs: a count or a Runner).
"""
import re
import time
import zlib

from fhmm_ros.core.bank import BankScorer
from fhmm_ros.training.data import dataset_motions, take_name
from fhmm_ros.training.fit import fit_task, with_floor
from fhmm_ros.training.hybrid import sweep, train_hybrid
from fhmm_ros.training.jobs import runner_of, Task
from fhmm_ros.training.selection import select_orders
import numpy as np

ACTOR = r'HDM_([a-z]+)_'
LIBRARIES = ('all-HMM', 'all-FHMM', 'hybrid')


def pct(x):
    """Return a share as a percentage with one decimal."""
    return f'{100 * x:.1f} %'


def floor_name(x):
    """Return a variance floor as the reports name it (None: the core's default)."""
    return 'core default (1e-3)' if x is None else f'{x:g}'


def actor_of(name):
    """Return the HDM05 actor of a take name (HDM_<actor>_...), or None."""
    match = re.search(ACTOR, str(name))
    return match.group(1) if match else None


def load(root, rate=30.0):
    """Load the dataset as {label: [(take name, (T, D) array)]} and the joint names."""
    motions = dataset_motions(root, rate)
    items = {label: [(take_name(m), np.asarray(m.positions)) for m in ms]
             for label, ms in sorted(motions.items())}
    names = next(iter(motions.values()))[0].joint_names
    return items, names


def long_enough(takes, frames):
    """Keep the takes with at least `frames` frames (left-to-right: one per state)."""
    return [(n, X) for n, X in takes if len(X) >= frames]


def selection(items, candidates, iterations, seed, jobs, restarts, folds):
    """Return BIC and held-out selection per class on all takes: {label: record}."""
    need = max(c['n_states'] for c in candidates)
    data = {x: [X for _, X in long_enough(t, need)] for x, t in items.items()}
    picked = select_orders(data, candidates, 'heldout', iterations, None, seed, restarts,
                           folds, jobs, progress=False)
    return {x: sel.record for x, sel in picked.items()}


def stream_of(test, rng):
    """Concatenate the test takes in a seeded order: (frames, per-frame true class index)."""
    order = rng.permutation(len(test))
    frames = np.concatenate([test[i][1] for i in order])
    truth = np.concatenate([np.full(len(test[i][1]), test[i][2]) for i in order])
    return frames, truth


def window_accuracy(models, frames, truth, window, n_filters):
    """Share of frames whose window-mode winner is the class of the frame being played."""
    bank = BankScorer(models, window=window, n_filters=n_filters)
    hits = 0
    with np.errstate(all='ignore'):
        for y, c in zip(frames, truth):
            log_p, _ = bank.update(y)
            hits += int(np.argmax(log_p) == c)
    return hits / len(frames)


def cost_per_frame(libraries, frames, window, n_filters, repeats):
    """
    Microseconds per frame of each library's BankScorer, window and segment mode.

    Timings are interleaved across libraries and the best of `repeats` is kept, so another
    process's load on a shared machine slows all libraries alike and is mostly filtered out.
    """
    best = {name: {'window': np.inf, 'segment': np.inf} for name in libraries}
    warm, timed = frames[:window], frames[window:]
    with np.errstate(all='ignore'):
        for _ in range(int(repeats)):
            for name, models in libraries.items():
                for mode, w in (('window', window), ('segment', None)):
                    bank = BankScorer(models, window=w, n_filters=n_filters)
                    for y in warm:
                        bank.update(y)
                    t0 = time.perf_counter()
                    for y in timed:
                        bank.update(y)
                    t = (time.perf_counter() - t0) / len(timed) * 1e6
                    best[name][mode] = min(best[name][mode], t)
    return best


def floor_comparison(items, actors, settings, floors, jobs):
    """
    Leave-one-actor-out take accuracy of the all-HMM and all-FHMM libraries per variance floor.

    The same folds, shapes, iterations and seed as the main protocol, without the hybrid's
    inner folds (so it is cheap); returns JSON-ready rows, one per floor.
    """
    labels = sorted(items)
    need = max(settings['hmm']['n_states'], settings['fhmm']['n_states'])
    tasks, truth = [], {}
    for floor in floors:
        pair = with_floor([settings['hmm'], settings['fhmm']], floor)
        for actor in actors:
            test = [(c, X) for c, x in enumerate(labels) for n, X in items[x]
                    if actor_of(n) == actor]
            truth[actor] = np.array([c for c, _ in test])
            for x in labels:
                train = [X for n, X in long_enough(items[x], need) if actor_of(n) != actor]
                for family, c in zip(('hmm', 'fhmm'), pair):
                    tasks.append(Task((floor, actor, x, family), fit_task, {
                        'spec': c, 'sequences': train, 'iterations': settings['iterations'],
                        'tol': None, 'seed': settings['seed'],
                        'score': [X for _, X in test]}, size=sum(len(X) for X in train)))
    done = runner_of(jobs, progress=False).run(tasks, 'floors')
    rows = []
    for floor in floors:
        row = {'min_covar': floor}
        for family, name in (('hmm', 'all-HMM'), ('fhmm', 'all-FHMM')):
            correct, takes, wrong = 0, 0, {}
            for actor in actors:
                S = np.array([done[(floor, actor, x, family)]['scores'] for x in labels]).T
                predicted = np.argmax(np.nan_to_num(S, nan=-np.inf), axis=1)
                correct += int(np.sum(predicted == truth[actor]))
                takes += len(predicted)
                for p in predicted[predicted != truth[actor]]:
                    wrong[labels[p]] = wrong.get(labels[p], 0) + 1
            row[name] = {'accuracy': correct / takes, 'correct': correct, 'takes': takes,
                         'wrong_answers': dict(sorted(wrong.items(), key=lambda kv: -kv[1]))}
        rows.append(row)
    return rows


def cost_scaling(models, frames, window, n_filters, repeats, factors=(1, 4, 10)):
    """
    Window-mode µs/frame of each library with every model repeated `factor` times.

    A bank costs a fixed overhead per group of same-shaped models plus arithmetic that grows
    with the models' joint states; repeating the models shows where the arithmetic, which a
    hybrid saves, starts to dominate.
    """
    out = {}
    for factor in factors:
        big = {name: list(ms) * int(factor) for name, ms in models.items()}
        costs = cost_per_frame(big, frames, window, n_filters, repeats)
        out[int(factor)] = {name: round(c['window'], 1) for name, c in costs.items()}
    return out


def run_fold(items, actor, settings, jobs, min_covar=None, scaling=False):
    """Train on every actor but `actor`, test on `actor`: one fold's results (JSON-ready)."""
    need = max(settings['hmm']['n_states'], settings['fhmm']['n_states'])
    hmm_c, fhmm_c = with_floor([settings['hmm'], settings['fhmm']], min_covar)
    labels = sorted(items)
    train_items = {x: long_enough([(n, X) for n, X in t if actor_of(n) != actor], need)
                   for x, t in items.items()}
    test = [(n, X, c) for c, x in enumerate(labels) for n, X in items[x]
            if actor_of(n) == actor]
    start = time.perf_counter()
    h = train_hybrid(train_items, hmm_c, fhmm_c, settings['iterations'], None,
                     settings['seed'], jobs, groups=actor_of,
                     distance_samples=settings['distance_samples'], progress=False,
                     score=[X for _, X, _ in test])
    seconds = time.perf_counter() - start
    truth = np.array([c for _, _, c in test])
    S_h, S_f = h.scores['hmm'], h.scores['fhmm']      # scored in the worker processes
    use = {'all-HMM': [False] * len(labels), 'all-FHMM': [True] * len(labels),
           'hybrid': [h.choice[x] == 'fhmm' for x in labels]}
    models = {name: [h.fhmms[x] if u else h.hmms[x] for x, u in zip(labels, flags)]
              for name, flags in use.items()}
    out = {'actor': actor, 'min_covar': min_covar,
           'train_takes': sum(len(t) for t in train_items.values()),
           'test_takes': len(test), 'train_seconds': round(seconds, 1),
           'threshold': h.threshold, 'choice': h.choice,
           'nearest': {x: [n, round(d, 4)] for x, (n, d) in h.nearest.items()},
           'heldout_sweep': h.record['heldout']['sweep'], 'libraries': {}}
    n_params = {x: (h.hmms[x].n_params, h.fhmms[x].n_params) for x in labels}
    # What the held-out choice could have been: the same sweep on this fold's test actor.
    test_sweep, _ = sweep(labels, h.nearest, S_h, S_f, truth, n_params)
    out['test_sweep'] = [{k: r[k] for k in ('n_fhmm', 'accuracy')} for r in test_sweep]
    rng = np.random.default_rng([settings['seed'], zlib.crc32(actor.encode('utf-8'))])
    frames, frame_truth = stream_of(test, rng)
    window = int(round(settings['window_s'] * settings['rate']))
    costs = cost_per_frame(models, frames[:window + settings['timed_frames']], window,
                           settings['n_filters'], settings['repeats'])
    if scaling:
        out['cost_scaling'] = cost_scaling(models, frames[:window + 300], window,
                                           settings['n_filters'], settings['repeats'])
    for name, flags in use.items():
        S = np.where(np.asarray(flags)[None, :], S_f, S_h)
        predicted = np.argmax(S, axis=1)
        wrong = [[labels[t], labels[p], n] for (n, _, _), t, p in zip(test, truth, predicted)
                 if t != p]
        out['libraries'][name] = {
            'accuracy': float(np.mean(predicted == truth)),
            'correct': int(np.sum(predicted == truth)),
            'per_class_correct': {x: int(np.sum((predicted == truth)[truth == c]))
                                  for c, x in enumerate(labels)},
            'per_class_takes': {x: int(np.sum(truth == c)) for c, x in enumerate(labels)},
            'errors': wrong,
            'errors_to_fhmm': int(sum(flags[labels.index(p)] for _, p, _ in wrong)),
            'n_fhmm': int(sum(flags)),
            'n_params': int(sum(m.n_params for m in models[name])),
            'us_per_frame_window': round(costs[name]['window'], 1),
            'us_per_frame_segment': round(costs[name]['segment'], 1),
            'window_frame_accuracy': window_accuracy(models[name], frames, frame_truth, window,
                                                     settings['n_filters']),
        }
    return out


def run(items, settings, jobs=1, candidates=None, select_settings=None, compare_floors=(),
        log=print):
    """
    Run the whole protocol: every fold per floor, the floor comparison, the selection.

    settings: the JSON-ready settings (seed, iterations, hmm, fhmm, min_covar, ...);
    candidates: selection specs (None: no selection). Returns the results dict without
    'command', 'source' and 'seconds', which the caller adds.
    """
    start = time.perf_counter()
    actors = settings['actors']
    results = {'labels': sorted(items), 'settings': settings, 'folds': []}
    for floor in settings['min_covar']:
        for actor in actors:
            scaling = floor == settings['min_covar'][-1]
            fold = run_fold(items, actor, settings, jobs, floor, scaling)
            results['folds'].append(fold)
            acc = ', '.join(f'{n} {pct(fold["libraries"][n]["accuracy"])}' for n in LIBRARIES)
            log(f'floor {floor_name(floor)}, test {actor}: {acc}; FHMMs for '
                f'{sum(c == "fhmm" for c in fold["choice"].values())} classes '
                f'({time.perf_counter() - start:.0f} s)')
    if compare_floors:
        results['floor_comparison'] = floor_comparison(items, actors, settings,
                                                       list(compare_floors), jobs)
        log(f'floor comparison done ({time.perf_counter() - start:.0f} s)')
    if candidates:
        s = select_settings
        settings['selection'] = dict(s)
        results['selection'] = selection(items, candidates, s['iterations'], settings['seed'],
                                         jobs, s['restarts'], s['folds'])
        log(f'selection done ({time.perf_counter() - start:.0f} s)')
    return results
