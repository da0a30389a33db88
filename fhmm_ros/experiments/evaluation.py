"""
The paper's experiments end to end: load the takes, run the protocol's tasks, collect results.

Per class and trial the tasks of fhmm_ros.experiments.protocol train the three families and
score every take; distance tasks measure the motion spaces. Tasks are pure functions of
(settings, data, trial, index), run by the one job runner, so the results do not depend on
how many workers ran them or where (--jobs, --scheduler).
"""
import time

from fhmm_ros.experiments import protocol
from fhmm_ros.training.jobs import runner_of, Task
import numpy as np

FIGURE_CLASSES = ('squat1Reps', 'jogLeftCircle4StepsRstart')
FIGURE_JOINTS = ('l_knee', 'r_knee')


def load_takes(root, rate, classes=None):
    """Load {label: [(T, 20) arrays]} and the joint names, only for the requested classes."""
    from fhmm_ros.mocap import load_motion
    from fhmm_ros.mocap.dataset import class_folders, takes
    folders = class_folders(root)
    if classes:
        known = {f.name: f for f in folders}
        missing = [c for c in classes if c not in known]
        if missing:
            raise ValueError(f'unknown classes {missing}; the dataset has '
                             f'{sorted(known)}')
        folders = [known[c] for c in classes]
    data, joint_names = {}, None
    for folder in folders:
        motions = [load_motion(p, rate=rate, label=folder.name) for p in takes(folder)]
        data[folder.name] = [np.asarray(m.positions, dtype=float) for m in motions]
        joint_names = list(motions[0].joint_names)
    return data, joint_names


def distance_task(settings, models, lengths, task):
    """One distance task: ('between', trial, j) a rate column, ('within', trial, j) a pair."""
    kind, trial, j = task
    if kind == 'between':
        return protocol.distance_column(settings, models[trial], lengths[trial], trial, j)
    return protocol.within_class_distance(settings, models[trial - 1][j], models[trial][j],
                                          [lengths[trial - 1][j], lengths[trial][j]], trial, j)


def run(settings, data, joint_names, jobs=1, log=print, figure_classes=FIGURE_CLASSES,
        figure_joints=FIGURE_JOINTS, progress=False):
    """
    Run the whole protocol; return the JSON-ready results dict (models are not kept).

    jobs: a count of worker processes or a jobs.Runner (e.g. on a Dask cluster).
    """
    runner = runner_of(jobs, progress=progress)
    labels = list(data)
    start = time.perf_counter()
    tasks = [(t, c) for t in range(settings.trials) for c in range(len(labels))]
    names = settings.family_names()

    log(f'training {len(tasks)} class x trial tasks ({runner.kind}, {runner.jobs} process(es))')
    done = runner.run([Task(('train', t, labels[c]), protocol.train_class,
                            {'settings': settings, 'data': data, 'trial': t, 'class_index': c})
                       for t, c in tasks], 'train')
    trained = [done[('train', t, labels[c])] for t, c in tasks]
    for r in trained:
        fits = ', '.join(f'{names[f]} {r["seconds"][f]:.1f} s/{r["iterations"][f]} it'
                         for f in protocol.FAMILIES)
        log(f'trial {r["trial"]} {r["label"]}: {fits}')
    per_trial = [[r for r in trained if r['trial'] == t] for t in range(settings.trials)]

    models, lengths = [], []
    for runs in per_trial:
        models.append([r['models'][f] for f in protocol.DISTANCE_FAMILIES for r in runs])
        mean_len = [int(round(np.mean([len(data[r['label']][i]) for i in r['train']])))
                    for r in runs]
        lengths.append(mean_len * len(protocol.DISTANCE_FAMILIES))
    K = len(models[0])
    dtasks = [('between', t, j) for t in range(settings.trials) for j in range(K)]
    dtasks += [('within', t, j) for t in range(1, settings.trials) for j in range(K)]
    log(f'model distances: {settings.trials} x {K} columns between classes, '
        f'{settings.trials - 1} x {K} pairs within classes, {settings.distance_samples} '
        f'samples each')
    done = runner.run([Task(task, distance_task, {'settings': settings, 'models': models,
                                                  'lengths': lengths, 'task': task})
                       for task in dtasks], 'distances')
    rates = np.zeros((settings.trials, K, K))
    within = np.zeros((settings.trials - 1, K))
    for (kind, trial, j), value in done.items():
        if kind == 'between':
            rates[trial, :, j] = value
        else:
            within[trial - 1, j] = value

    fig_labels = [c for c in figure_classes if c in data] or labels[:2]
    joints = [joint_names.index(j) for j in figure_joints if j in joint_names]
    figures = {}
    for r in per_trial[0]:
        if r['label'] in fig_labels:
            figures[r['label']] = {
                'train': [data[r['label']][i][:, joints].tolist() for i in r['train']],
                'greedy': {f: r['greedy'][f][:, joints].tolist() for f in protocol.FAMILIES}}
    return {
        'settings': settings.as_dict(),
        'families': names,
        'labels': labels,
        'joint_names': joint_names,
        'figure_joints': [joint_names[j] for j in joints],
        'lengths': {lab: [len(X) for X in takes] for lab, takes in data.items()},
        'trials': [[{k: r[k] for k in ('label', 'train', 'scores', 'rms', 'iterations',
                                       'seconds', 'fit_errors')} for r in runs]
                   for runs in per_trial],
        'distance_families': list(protocol.DISTANCE_FAMILIES),
        'rates': rates.tolist(),
        'within': within.tolist(),
        'figures': figures,
        'seconds': time.perf_counter() - start,
    }
