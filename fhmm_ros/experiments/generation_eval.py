"""
Leave-one-performer-out (LOPO) comparison of generation methods on HDM05.

Per fold, one FHMM per class is trained on the takes of two performers with the default
library's settings (fhmm_ros/data/default_library.yaml) and each generation method
is scored on the third performer's takes, which no choice here ever looks at:

- duration ratio: generated duration / mean duration of the held-out takes of the class;
- DTW RMS (rad): mean over the held-out takes of dtw_rms(generated, take);
- spread (rad): mean DTW RMS between the training takes of *different* performers of the
  class (training fold only), i.e. how far one person's motion is from another's;
- range ratio: the generated motion's range (max - min) summed over the joints / the same
  sum for the held-out takes (mean range per joint): DTW RMS rewards an average pose, this
  shows a motion flattened by averaging (1: as much movement as a person);
- reference 'people': the mean DTW RMS between the held-out takes and the training takes
  of the class, over the spread: how far the training performers themselves are from the
  held-out one (a reference only, computed after the fact; nothing is chosen by it).

The fold libraries are trained once and cached in a folder (they carry the training-take
duration statistics in their provenance, as a library written by the trainer does).
"""
import pathlib
import re

from fhmm_ros import library
import numpy as np

PERFORMERS = ('bd', 'bk', 'dg')
RATE_HZ = 30.0
TAKE = re.compile(r'HDM_([a-z]+)_')


def performer_of(name):
    """Return the HDM05 performer code of a take file name (HDM_bd_... -> bd)."""
    match = TAKE.match(pathlib.Path(str(name)).name)
    if not match:
        raise ValueError(f'{name}: not an HDM05 take name (HDM_<performer>_...)')
    return match.group(1)


def load_takes(data_root, rate=RATE_HZ):
    """
    Return {label: [(take name, Motion)]} of a dataset root.

    With the body tilt channels when the default settings observe them (the fold libraries
    train on them); generation and its scores use the joints alone (joints_of).
    """
    from fhmm_ros.training.build import default_settings
    from fhmm_ros.training.data import dataset_motions, take_name
    tilt = default_settings().get('body_tilt') is not None
    return {label: [(take_name(m), m) for m in motions]
            for label, motions in dataset_motions(data_root, rate, tilt=tilt).items()}


def joints_of(data):
    """Return {label: [(name, Motion)]} without the body tilt channels (what is generated)."""
    from fhmm_ros.training.data import with_tilt
    return with_tilt(data, False)


def split(data, held_out):
    """Return (training, test) {label: [(name, Motion)]} with performer held_out as test."""
    train_part, test_part = {}, {}
    for label, items in data.items():
        train_part[label] = [it for it in items if performer_of(it[0]) != held_out]
        test_part[label] = [it for it in items if performer_of(it[0]) == held_out]
    return train_part, test_part


def fold_library(data, held_out, cache, jobs=1, progress=False):
    """Train (or load from cache) the fold library with performer held_out left out."""
    from fhmm_ros.core.durations import generation_stats
    from fhmm_ros.training.build import default_settings, train_with_settings
    folder = pathlib.Path(cache) / f'without_{held_out}'
    training, _ = split(data, held_out)
    if not (folder / 'index.yaml').is_file():
        train_with_settings(training, folder, default_settings(), jobs=jobs, progress=progress)
    lib = library.load_library(folder)
    missing = [m for m in lib if 'end_states' not in m.provenance]
    if missing:   # what the trainer stores with generation_stats (added here for the folds)
        stats = {m.label: generation_stats(
            m.model, [m.observations(mo.positions) for name, mo in training[m.label]
                      if name in m.provenance['takes']], m.rate_hz) for m in missing}
        lib = library.add_models(folder, [], provenance=stats)
    return lib.without_tilt()


# -- generation under test --------------------------------------------------------------------
def old_default(model, rate, lower, upper, cutoff_hz=2.0, max_velocity=6.0):
    """Reproduce the generator before issue 15: greedy, low-pass, clamp, slew-rate limit."""
    from fhmm_ros.core.filtering import lowpass
    from fhmm_ros.core.generation import greedy_generate
    X = greedy_generate(model)[:, :len(lower)]       # the positions (core.features)
    X = np.clip(lowpass(X, rate, cutoff_hz, 4), lower, upper)
    step = max_velocity / rate
    for t in range(1, len(X)):
        X[t] = X[t - 1] + np.clip(X[t] - X[t - 1], -step, step)
    return X


# name: (method, provenance: 'new' with the stored statistics, 'old' without them, as
# in a library trained before they were stored; shaped for the controller or not)
VARIANTS = {'greedy (before)': None, 'greedy': ('greedy', 'new', True),
            'viterbi': ('viterbi', 'new', True), 'expected': ('expected', 'new', True),
            'median': ('median', 'new', True), 'median, old library': ('median', 'old', True),
            'median, unshaped': ('median', 'new', False), 'polyline': ('polyline', 'new', True),
            'barycenter': ('barycenter', 'new', True)}
NEW_KEYS = ('durations', 'end_states')


def generated(m, variant, lower, upper, limits):
    """Return the generated positions (T, J) of a library model under one of VARIANTS."""
    from fhmm_ros.core.trajectory import generate, path
    if VARIANTS[variant] is None:
        return old_default(m.model, m.rate_hz, lower, upper)
    method, which, shaped = VARIANTS[variant]
    provenance = dict(m.provenance)
    if which == 'old':
        provenance = {k: v for k, v in provenance.items() if k not in NEW_KEYS}
    if not shaped:
        return path(m.model, method, provenance)[:, :len(m.joint_names)]
    return generate(m.model, m.rate_hz, m.joint_names, lower, upper, method=method,
                    provenance=provenance, **limits).positions


# -- metrics ----------------------------------------------------------------------------------
def spread(items):
    """Mean DTW RMS between takes [(name, Motion)] of different performers."""
    from fhmm_ros.core.dtw import dtw_rms
    values = [dtw_rms(a.positions, b.positions)
              for i, (na, a) in enumerate(items) for nb, b in items[i + 1:]
              if performer_of(na) != performer_of(nb)]
    return float(np.mean(values)) if values else float('nan')


def longest_run(mask):
    """Length of the longest run of True in a 1-D boolean array."""
    best = run = 0
    for v in mask:
        run = run + 1 if v else 0
        best = max(best, run)
    return best


def controller_checks(Q, rate, max_velocity):
    """Peak |acceleration|, |jerk| (finite differences), velocity-limit run, rest at the ends."""
    dt = 1.0 / rate
    V = np.diff(Q, axis=0) / dt
    A = np.diff(V, axis=0) / dt
    J = np.diff(A, axis=0) / dt
    at_limit = np.abs(V).max(axis=1) >= max_velocity * (1 - 1e-6)
    return {'peak_acceleration': float(np.abs(A).max()), 'peak_jerk': float(np.abs(J).max()),
            'velocity_limit_run': int(longest_run(at_limit)),
            'end_step_motion': float(max(np.abs(V[0]).max(), np.abs(V[-1]).max()) * dt)}


def evaluate_fold(lib, test, train_part, lower, upper, limits, variants=tuple(VARIANTS)):
    """Score every variant on one fold: {label: {'spread', 'human_s', variant: metrics}}."""
    from fhmm_ros.core.dtw import dtw_rms
    out = {}
    for m in lib:
        takes = test[m.label]
        row = {'spread': spread(train_part[m.label]),
               'human_s': float(np.mean([len(mo) for _, mo in takes])) / m.rate_hz,
               'held_out_takes': len(takes),
               'people': float(np.mean([dtw_rms(a.positions, b.positions) for _, a in takes
                                        for _, b in train_part[m.label]]))}
        row['people_ratio'] = row['people'] / row['spread']
        for v in variants:
            Q = generated(m, v, lower, upper, limits)
            metrics = {'duration_s': len(Q) / m.rate_hz,
                       'dtw_rms': float(np.mean([dtw_rms(Q, mo.positions) for _, mo in takes]))}
            metrics['duration_ratio'] = metrics['duration_s'] / row['human_s']
            human_range = np.mean([np.ptp(mo.positions, axis=0) for _, mo in takes], axis=0)
            metrics['range_ratio'] = float(np.ptp(Q, axis=0).sum() / human_range.sum())
            metrics['rms_ratio'] = metrics['dtw_rms'] / row['spread']
            metrics.update(controller_checks(Q, m.rate_hz, limits['max_velocity']))
            row[v] = metrics
        out[m.label] = row
    return out


def run(data_root, cache, jobs=1, progress=False, limits=None):
    """Train/load the three fold libraries and score them; return the results dict."""
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.core.trajectory import LIMITS, limits_for
    limits = dict(LIMITS, **(limits or {}))
    data = load_takes(data_root)
    folds = {}
    for held_out in PERFORMERS:
        lib = fold_library(data, held_out, cache, jobs=jobs, progress=progress)
        lower, upper = limits_for(load_robot(), lib.joint_names)
        train_part, test = split(joints_of(data), held_out)
        folds[held_out] = evaluate_fold(lib, test, train_part, lower, upper, limits)
    return {'limits': limits, 'variants': list(VARIANTS), 'folds': folds}


# -- summaries --------------------------------------------------------------------------------
def per_class(results, variant, key):
    """{label: [value per fold]} of one metric of one variant."""
    labels = sorted(next(iter(results['folds'].values())))
    return {lab: [results['folds'][f][lab][variant][key] for f in results['folds']]
            for lab in labels}


def targets(results, variant, tolerance=0.15):
    """Count the (fold, class) cells meeting each issue-15 target, out of the total."""
    limits = results['limits']
    cells = [row[variant] for fold in results['folds'].values() for row in fold.values()]
    return {'cells': len(cells),
            'duration_within_15pc': sum(abs(c['duration_ratio'] - 1) <= tolerance
                                        for c in cells),
            'rms_within_spread': sum(c['rms_ratio'] <= 1.0 for c in cells),
            'velocity_limit_run_le_3': sum(c['velocity_limit_run'] <= 3 for c in cells),
            'acceleration_within_limit': sum(c['peak_acceleration']
                                             <= limits['max_acceleration'] * (1 + 1e-9)
                                             for c in cells),
            'at_rest_at_ends': sum(c['end_step_motion'] <= 1e-9 for c in cells)}


def markdown(results):
    """Return the results as Markdown tables (per class, then the targets per variant)."""
    variants = results['variants']
    labels = sorted(next(iter(results['folds'].values())))
    lines = ['Duration ratio generated / held-out mean (mean over the 3 folds; worst fold):', '',
             '| class | human s | ' + ' | '.join(variants) + ' |',
             '|---|---:|' + '---:|' * len(variants)]
    for lab in labels:
        human = np.mean([results['folds'][f][lab]['human_s'] for f in results['folds']])
        cells = []
        for v in variants:
            r = per_class(results, v, 'duration_ratio')[lab]
            worst = max(r, key=lambda x: abs(x - 1))
            cells.append(f'{np.mean(r):.2f} ({worst:.2f})')
        lines.append(f'| {lab} | {human:.2f} | ' + ' | '.join(cells) + ' |')
    lines += ['', 'DTW RMS to the held-out takes / spread between performers (mean over the 3 '
              'folds; worst fold); spread in rad; people: the training takes themselves:', '',
              '| class | spread | people | ' + ' | '.join(variants) + ' |',
              '|---|---:|---:|' + '---:|' * len(variants)]
    for lab in labels:
        sp = np.mean([results['folds'][f][lab]['spread'] for f in results['folds']])
        people = [results['folds'][f][lab]['people_ratio'] for f in results['folds']]
        cells = [f'{np.mean(people):.2f} ({max(people):.2f})']
        for v in variants:
            r = per_class(results, v, 'rms_ratio')[lab]
            cells.append(f'{np.mean(r):.2f} ({max(r):.2f})')
        lines.append(f'| {lab} | {sp:.3f} | ' + ' | '.join(cells) + ' |')
    people = [row['people_ratio'] for fold in results['folds'].values() for row in fold.values()]
    lines += ['', f'people (training takes vs held-out takes): RMS <= spread in '
              f'{sum(r <= 1.0 for r in people)} of {len(people)} cells, median ratio '
              f'{np.median(people):.2f}.']
    lines += ['', 'Per fold (held-out performer), median over the classes of RMS / spread:', '',
              '| held out | people | ' + ' | '.join(variants) + ' |',
              '|---|---:|' + '---:|' * len(variants)]
    for f, fold in results['folds'].items():
        cells = [np.median([row['people_ratio'] for row in fold.values()])]
        cells += [np.median([row[v]['rms_ratio'] for row in fold.values()]) for v in variants]
        lines.append(f'| {f} | ' + ' | '.join(f'{c:.2f}' for c in cells) + ' |')
    lines += ['', 'Targets met, (fold, class) cells out of 33; medians over the cells:', '',
              '| variant | duration ±15 % | RMS ≤ spread | v-limit run ≤ 3 | peak acc ≤ '
              f'{results["limits"]["max_acceleration"]:g} | at rest at ends | median duration '
              'ratio | median RMS / spread | median range ratio | max peak acc | max peak '
              'jerk |', '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for v in variants:
        t = targets(results, v)
        cells = [row[v] for fold in results['folds'].values() for row in fold.values()]
        med_d = np.median([c['duration_ratio'] for c in cells])
        med_r = np.median([c['rms_ratio'] for c in cells])
        med_range = np.median([c['range_ratio'] for c in cells])
        acc = max(c['peak_acceleration'] for c in cells)
        jerk = max(c['peak_jerk'] for c in cells)
        lines.append(f'| {v} | {t["duration_within_15pc"]} | {t["rms_within_spread"]} | '
                     f'{t["velocity_limit_run_le_3"]} | {t["acceleration_within_limit"]} | '
                     f'{t["at_rest_at_ends"]} | {med_d:.2f} | {med_r:.2f} | {med_range:.2f} | '
                     f'{acc:.0f} | {jerk:.0f} |')
    return '\n'.join(lines) + '\n'


def figure(data_root, cache, label, joints, path, held_out='dg',
           variants=('greedy (before)', 'expected', 'median', 'barycenter')):
    """Plot a few joints of the generated motion over the held-out takes of one fold."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.core.trajectory import LIMITS, limits_for
    data = load_takes(data_root)
    lib = fold_library(data, held_out, cache)
    _, test = split(joints_of(data), held_out)
    m = lib[label]
    lower, upper = limits_for(load_robot(), lib.joint_names)
    outputs = {v: generated(m, v, lower, upper, LIMITS) for v in variants}
    fig, axes = plt.subplots(len(joints), 1, figsize=(7, 2.1 * len(joints)), sharex=True)
    styles = {'greedy (before)': ('tab:red', '--'), 'greedy': ('tab:red', '-'),
              'viterbi': ('tab:green', '-'), 'expected': ('tab:blue', '-'),
              'median': ('tab:purple', '-'), 'median, unshaped': ('tab:purple', ':'),
              'polyline': ('tab:orange', '-'), 'barycenter': ('k', '-')}
    for ax, joint in zip(np.atleast_1d(axes), joints):
        j = list(m.joint_names).index(joint)
        for k, (_, mo) in enumerate(test[label]):
            ax.plot(np.arange(len(mo)) / m.rate_hz, mo.positions[:, j], color='0.6', lw=1,
                    label=f'held-out takes ({held_out})' if k == 0 else None)
        for v, Q in outputs.items():
            color, ls = styles.get(v, ('k', '-'))
            ax.plot(np.arange(len(Q)) / m.rate_hz, Q[:, j], color=color, ls=ls, lw=2, label=v)
        ax.set_ylabel(f'{joint} (rad)')
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].legend(loc='best', fontsize=8)
    np.atleast_1d(axes)[0].set_title(f'{label}: generated by a model trained without '
                                     f"{held_out}, over {held_out}'s takes")
    np.atleast_1d(axes)[-1].set_xlabel('time (s)')
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
