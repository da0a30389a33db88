"""
One model library scored on the takes of people: the figures of a LOPO fold, for any library.

The measurements are a leave-one-performer-out fold's (lopo.evaluate_outer): whole takes,
classes and confusions, then each performer's takes streamed back to back in a seeded shuffled
order through the recognizer's engine in window, segment (label and switching boundaries) and
continuous mode, a window result counting from 1 s into each take. The library is scored as
the recognizer node scores it: its recognition view (unscored joints, either side, variance
scale) and its own calibration record (offsets, thresholds, window lengths, lag, switching
filters); a library without a record is scored with none (no offsets, never unknown, the
engine's defaults). Takes a model was trained on (its provenance lists them) are counted:
figures on them are not figures on people the library never saw.
"""
import math
import pathlib

from fhmm_ros.core.engine import calibration, MODES, RECORD
from fhmm_ros.core.tilt import TILT_CHANNELS
from fhmm_ros.experiments import lopo
from fhmm_ros.library.models import SCALED
import numpy as np

NO_RECORD_WINDOW_S = 2.0     # the recognizer's window when neither it nor the library gives one


def record_calibration(lib):
    """Return lopo.evaluate_outer's calibration dict from a library's recognition record."""
    record = dict(lib.records.get(RECORD) or {})
    offsets, given = calibration(lib)
    threshold = {mode: given.get(mode, -math.inf) for mode in MODES}
    quantile = record.get('unknown_quantile')
    return {'offsets': offsets, 'threshold': threshold,
            'variance_scale': float(lib.records.get(SCALED, 1.0)),   # the view's, if any
            'lag_s': record.get('lag_s'), 'window_map': record.get('window_map'),
            'continuous': record.get('continuous'),
            'segment_switching': record.get('segment_switching'),
            'by_quantile': {str(quantile): threshold} if given and quantile is not None else {}}


def record_window(lib):
    """Return the window lengths (seconds) the library's record gives window mode."""
    record = dict(lib.records.get(RECORD) or {})
    window_s = float(record.get('window_s') or NO_RECORD_WINDOW_S)
    return tuple(window_s * float(s) for s in record.get('window_scales') or (1.0,))


def training_takes(lib):
    """Return the names of the takes any of the library's models was trained on."""
    return {str(name) for m in lib for name in (m.provenance.get('takes') or ())}


def load(root, lib, performers=None):
    """
    Return (lopo take tuples, {reason: [take names] not loaded}) of a dataset folder for lib.

    Only the takes scored are read and retargeted: those of classes lib has a model for, by
    the performers asked for (None: all). The others are listed by reason ('outside the
    library', 'other performers'), and so are takes that cannot be read ('unreadable', with
    the reason). Loaded at lib's rate, with the body tilt if it observes it.
    """
    from fhmm_ros.mocap.asf import read_asf
    from fhmm_ros.mocap.dataset import class_folders, find_skeleton, load_motion, takes as listed
    from fhmm_ros.mocap.errors import MocapError
    from fhmm_ros.training.data import take_name
    left = {'outside the library': [], 'other performers': []}
    paths = []
    for folder in class_folders(root):
        for take in listed(folder):
            if folder.name not in lib.labels:
                left['outside the library'].append(take.name)
            elif performers is not None and lopo.performer_of(take.name) not in performers:
                left['other performers'].append(take.name)
            else:
                paths.append(take)
    out, skeletons, left['unreadable'] = [], {}, []
    for path in paths:
        try:
            asf = find_skeleton(path)
            if asf not in skeletons:      # each performer's skeleton read once
                skeletons[asf] = read_asf(asf)
            m = load_motion(path, rate=lib.rate_hz, skeleton=skeletons[asf],
                            tilt=lib.observes_tilt)
        except MocapError as exc:
            left['unreadable'].append(f'{path.name}: {exc}')
            continue
        out.append((m.label, take_name(m), lopo.performer_of(take_name(m)),
                    np.asarray(m.positions), m))
    return out, {k: v for k, v in left.items() if v}


def load_bags(bags, lib):
    """
    Return (lopo take tuples, {reason: [names] not scored}, lib to score them) of bags.

    Each rosbag2 recording of JointStates is one performer (named by the bag's folder) and
    its label segments (mocap.bag: /ground_truth/label) are its takes, named as training
    records a bag. A segment without a label ('unlabelled') or of a class lib has no model
    for, and a bag that cannot be read ('unreadable', with the reason), are not scored. When
    lib observes the body tilt and any scored take lacks it, every take is scored by the
    joints alone (lib.without_tilt(), as the node's body_tilt auto does for such a stream).
    """
    from fhmm_ros.mocap.bag import IF_PRESENT, load_bag
    from fhmm_ros.mocap.errors import MocapError
    from fhmm_ros.training.data import take_name
    left = {'outside the library': [], 'unlabelled': [], 'unreadable': []}
    out = []
    for bag in bags:
        who = pathlib.Path(bag).resolve().name
        try:
            motions = load_bag(bag, rate=lib.rate_hz,
                               tilt=IF_PRESENT if lib.observes_tilt else False)
        except MocapError as exc:
            left['unreadable'].append(f'{bag}: {exc}')
            continue
        for k, m in enumerate(motions):
            if m.label is None:
                left['unlabelled'].append(f'{who} segment {k}')
            elif m.label not in lib.labels:
                left['outside the library'].append(f'{who} segment {k} ({m.label})')
            else:
                out.append((m.label, take_name(m), who, np.asarray(m.positions), m))
    if lib.observes_tilt and not all(set(TILT_CHANNELS) <= set(t[4].joint_names) for t in out):
        lib = lib.without_tilt()
    return out, {k: v for k, v in left.items() if v}, lib


def split_takes(lib, takes, performers=None, exclude_seen=False):
    """
    Return (takes to score, {reason: [take names] left out}) of lopo take tuples.

    Left out: takes of a class the library has no model for ('outside the library'), of a
    performer not asked for, and, with exclude_seen, takes a model was trained on ('seen').
    """
    seen = training_takes(lib)
    kept, left = [], {'outside the library': [], 'other performers': [], 'seen': []}
    for take in takes:
        label, name, who = take[:3]
        if label not in lib.labels:
            left['outside the library'].append(name)
        elif performers is not None and who not in performers:
            left['other performers'].append(name)
        elif exclude_seen and name in seen:
            left['seen'].append(name)
        else:
            kept.append(take)
    return kept, {k: v for k, v in left.items() if v}


def evaluate(lib, takes, seed=0, leave_out=False, progress=None):
    """
    Return the report of lib (its recognition view) on takes, one stream per performer.

    Per performer: lopo.evaluate_outer's figures ('performers'); pooled over them: lopo's
    headline summary ('summary'); 'seen': how many scored takes a model was trained on.
    leave_out: also the motions outside the library (each class's model dropped in turn).
    """
    if not takes:
        raise ValueError('no takes to score')
    calib = record_calibration(lib)
    window = record_window(lib)
    seen = training_takes(lib)
    results = {}
    for who in lopo.performers(takes):
        if progress is not None:
            progress(f'performer {who}: {len(lopo.select(takes, [who]))} takes')
        results[who] = lopo.evaluate_outer(lib, lopo.select(takes, [who]), calib, window,
                                           seed, leave_out=leave_out)
    return {'library': str(lib.path), 'seed': seed, 'window': lopo.window_name(window),
            'takes': len(takes), 'seen': sum(t[1] in seen for t in takes),
            'seen_by_performer': {who: sum(t[1] in seen for t in lopo.select(takes, [who]))
                                  for who in results},
            'calibrated': bool(lib.records.get(RECORD)), 'body_tilt': lib.observes_tilt,
            'performers': results,
            'summary': lopo.summary(list(results.values()))}


def _share(right, n):
    return f'{right}/{n} ({100 * right / max(n, 1):.1f} %)'


def _row(name, r, seen=None):
    window, switching = r['window'], r['segment_switching']
    return (f'| {name} | {_share(r["take_right"], r["takes"])} | '
            f'{_share(window["right"], window["results"])} | '
            f'{_share(switching["segments_right"], switching["segments"])} | '
            f'{_share(r["continuous"]["right"], r["continuous"]["results"])} | '
            f'{_share(r["false_unknown_takes"], r["takes"])} |'
            + ('' if seen is None else f' {seen} |'))


def markdown(report):
    """Return the report as Markdown: a row per performer, pooled, the worst classes."""
    s = report['summary']
    folds = list(report['performers'].values())
    pooled = {'takes': s['takes'], 'take_right': s['take_right'],
              'false_unknown_takes': sum(r['false_unknown_takes'] for r in folds)}
    for key, right in (('window', 'right'), ('continuous', 'right'),
                       ('segment_switching', 'segments_right')):
        count = 'segments' if key == 'segment_switching' else 'results'
        pooled[key] = {right: sum(r[key][right] for r in folds),
                       count: sum(r[key][count] for r in folds)}
    lines = [f'Library {report["library"]} (window {report["window"]} s'
             + ('' if report['calibrated'] else ', no calibration record')
             + ('' if report.get('body_tilt', True) else ', the joints alone') + f'), '
             f'{report["takes"]} takes, stream order seed {report["seed"]}.', '']
    if report['seen']:
        lines += [f'**{report["seen"]} of the {report["takes"]} takes are in the library\'s '
                  'training data**: these figures are not on people it never saw.', '']
    seen = report['seen_by_performer'] if report['seen'] else {}
    lines += ['| performer | whole takes | window results | switching segments | '
              'continuous results | takes unknown |' + (' takes trained on |' if seen else ''),
              '|---|---|---|---|---|---|' + ('---|' if seen else '')]
    lines += [_row(who, r, seen.get(who)) for who, r in report['performers'].items()]
    if len(folds) > 1:
        lines.append(_row('all', pooled, report['seen'] if seen else None))
    missed = sorted((v, k) for k, v in s['per_class'].items() if v < 1)
    lines += ['', ('Classes below 100 % of whole takes: ' + ', '.join(
        f'{k} {100 * v:.1f} %' for v, k in missed) + '.') if missed
        else f'Every class: all of its {s["takes"]} takes right.']
    if not math.isnan(s['false_label_takes']):
        lines.append('Motions outside the library (each class model left out in turn): '
                     f'{100 * s["false_label_takes"]:.1f} % of takes and '
                     f'{100 * s["false_label_window"]:.1f} % of window results still given '
                     'a label.')
    confusions = {}
    for r in folds:
        for truth, row in r['confusion'].items():
            for said, n in row.items():
                if said != truth and n:
                    confusions[(truth, said)] = confusions.get((truth, said), 0) + n
    if confusions:
        top = sorted(confusions.items(), key=lambda kv: -kv[1])[:5]
        named = [f'{truth} as {said} ({n})' for (truth, said), n in top]
        lines.append('Whole takes confused: ' + ', '.join(named) + '.')
    return '\n'.join(lines) + '\n'
