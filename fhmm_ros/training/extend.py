"""
Adding a class to a library without retraining the others (the adapt tool, train --add).

Only the new model's .npz and the index are written. A plain library's new model is trained
as its models were: their shape, variance floor, EM start (init) and replayed speeds, read
from their provenance. In a hybrid library the new class's HMM
is measured against the library's HMM space; it gets an FHMM only if its nearest neighbour is
closer than the library's threshold, and the classes whose nearest neighbour is now the new
class are re-evaluated with the same rule (recorded, never silently retrained).
"""
from dataclasses import dataclass
import sys

from fhmm_ros.core.distance import model_distance
from fhmm_ros.core.durations import generation_stats
from fhmm_ros.core.topology import min_frames
from fhmm_ros.library import add_models, load_library, MotionModel
from fhmm_ros.training import tempo
from fhmm_ros.training.build import final_likelihood, provenance_of
from fhmm_ros.training.data import check_takes, TrainingError
from fhmm_ros.training.fit import fit_model, parse_specs, spec_name
from fhmm_ros.training.hybrid import nearest_neighbours, reason, SPACE
import numpy as np


@dataclass
class Addition:
    """What adding a class did: its model, why, and how its neighbours' rule changed."""

    model: object
    kind: str
    record: dict               # appended to the index's 'adaptations' list
    records: dict              # the library's updated top-level records
    neighbours: dict           # label -> updated 'hybrid' provenance of affected classes
    provenance: dict           # the new model's 'hybrid' provenance (hybrid libraries)
    space_model: object = None  # the class's HMM for the distance space (hybrid libraries)
    min_covar: object = None   # the variance floor it was trained with: a number, one per
    #                            feature (a list), or None (the core's)
    init: str = None           # the EM start it was trained from (None: the core's default)


def mean_length(m):
    """Return the mean take length recorded in a model's provenance (100 when unknown)."""
    p = m.provenance or {}
    takes = p.get('takes') or []
    if p.get('frames') and takes:
        return max(1, int(round(p['frames'] / len(takes))))
    return 100


def shared_spec(lib):
    """Return the spec every model of a library shares (floor, EM start); refuse a mix."""
    shapes = {(m.kind, m.chains, m.states, m.topology) for m in lib}
    if len(shapes) != 1:
        raise ValueError('the library mixes model shapes; say which one to train')
    kind, chains, states, topology = shapes.pop()
    candidate = {'family': kind, 'n_states': states, 'topology': topology}
    if kind == 'fhmm':
        candidate['n_chains'] = chains
    floors = {floor_key((m.provenance or {}).get('min_covar')) for m in lib}
    if len(floors) == 1 and None not in floors:
        floor = floors.pop()
        candidate['min_covar'] = list(floor) if isinstance(floor, tuple) else floor
    init = shared_init(lib)
    if init is not None:
        candidate['init'] = init
    return candidate


def shared_init(lib):
    """
    Return the EM start a library's models were trained from, or None (none recorded).

    'segments' if any model records it: a model that records 'random' beside it is one whose
    segments start failed (fit_model then starts at random), and a new class is trained the
    same way, fallback included.
    """
    inits = {(m.provenance or {}).get('init') for m in lib} - {None}
    if 'segments' in inits:
        return 'segments'
    return inits.pop() if inits else None


def shared_speeds(lib):
    """
    Return the replay speeds (training.tempo) a library's models were trained with, or None.

    Models that record none (added before speeds were reused, or trained without) are left
    out of the vote; models recording different speeds are refused as a mix.
    """
    speeds = {tuple(float(v) for v in p['speeds'])
              for p in ((m.provenance or {}) for m in lib) if p.get('speeds')}
    if len(speeds) > 1:
        raise ValueError(f"the library's models were trained at different speeds "
                         f'{sorted(speeds)}; retrain it as one library')
    return speeds.pop() if speeds else None


def floor_key(floor):
    """Return a provenance 'min_covar' (a number, one per feature, or None) as a set key."""
    if floor is None:
        return None
    if isinstance(floor, (list, tuple)):
        return tuple(float(v) for v in floor)
    return float(floor)


def add_class(lib, label, sequences, iterations=100, tol=None, seed=0, distance_samples=10,
              candidate=None, fit_sequences=None):
    """
    Train a model for a new class of a loaded library without touching the others.

    A hybrid library (records['hybrid']) gets the class's HMM for its distance space, the
    distances to every class there, and an FHMM only if the nearest neighbour is closer than
    the library's threshold. Each old class whose nearest neighbour is now the new class is
    re-evaluated with the same rule; a class the rule would now give another type is marked
    stale (retrain it with train --hybrid) and its model is kept. Other libraries get a model
    of `candidate` (default: the shape all their models share), distances in their own space.
    EM sees fit_sequences (default: sequences; e.g. the takes and their replays); distances
    are measured at the takes' mean length.
    """
    if label in lib:
        raise ValueError(f'{label!r} is already in the library; pick another label')
    hybrid = lib.records.get('hybrid')
    length = int(round(np.mean([len(X) for X in sequences])))
    rng = np.random.default_rng([int(seed), 11])
    errors = []
    if hybrid is not None:
        space = load_library(lib.path / hybrid.get('space', SPACE))
        topology = space.models[0].topology
        floor = hybrid.get('min_covar')
        probe, errs = fit_model(parse_specs(hybrid['hmm'], topology, floor)[0],
                                sequences, iterations, tol, seed)
        reference = {m.label: m.model for m in space}
        lengths = dict(zip(hybrid['distance']['labels'], hybrid['distance']['n_frames']))
    else:
        candidate = candidate or shared_spec(lib)
        probe, errs = fit_model(candidate, fit_sequences or sequences, iterations, tol, seed)
        reference = {m.label: m.model for m in lib}
        lengths = {m.label: mean_length(m) for m in lib}
    errors += errs
    with np.errstate(all='ignore'):
        dist = {x: model_distance(probe, ref, distance_samples, [length, lengths[x]], rng)
                for x, ref in reference.items()}
    neighbour = min(dist, key=lambda x: (dist[x], x))
    record = {'added': label, 'takes': len(sequences), 'nearest': neighbour,
              'distance': round(dist[neighbour], 6),
              'distances': {x: round(v, 6) for x, v in sorted(dist.items())}}
    records = dict(lib.records)
    if hybrid is None:
        record.update(choice=spec_name(candidate),
                      reason='not a hybrid library: the shape its models share')
        records['adaptations'] = list(records.get('adaptations', [])) + [record]
        init = None
        if candidate.get('init') is not None:     # the start kept: random after a failed one
            init = getattr(probe, 'init', None) or candidate['init']
        return Addition(probe, candidate['family'], record, records, {}, {},
                        min_covar=candidate.get('min_covar'), init=init)
    threshold = float(hybrid['threshold'])
    kind = 'fhmm' if dist[neighbour] < threshold else 'hmm'
    why = reason(label, (neighbour, dist[neighbour]), threshold, kind)
    record.update(choice=kind, threshold=threshold, reason=why)
    model = probe
    if kind == 'fhmm':
        model, errs = fit_model(parse_specs(hybrid['fhmm'], topology, floor)[0],
                                sequences, iterations, tol, seed)
        errors += errs
    old_labels = list(hybrid['distance']['labels'])
    d_old = np.asarray(hybrid['distance']['matrix'], float)
    nearest_old = nearest_neighbours(old_labels, d_old) if len(old_labels) > 1 else {}
    kinds = {m.label: m.kind for m in lib}
    checked, neighbours = [], {}
    for x in old_labels:
        was = nearest_old.get(x, (None, float('inf')))
        if x not in kinds or dist[x] >= was[1]:
            continue                   # its nearest neighbour did not change
        rule = 'fhmm' if dist[x] < threshold else 'hmm'
        entry = {'label': x, 'was_nearest': was[0], 'was_distance': round(was[1], 6),
                 'now_nearest': label, 'now_distance': round(dist[x], 6),
                 'rule_now': rule, 'kept': kinds[x], 'stale': rule != kinds[x]}
        checked.append(entry)
        prov = dict(lib[x].provenance.get('hybrid', {}))
        prov['reevaluated'] = {k: v for k, v in entry.items() if k != 'label'}
        prov['reevaluated']['reason'] = reason(x, (label, dist[x]), threshold, rule) + (
            f' (model kept as {kinds[x].upper()}: retrain with train --hybrid)'
            if rule != kinds[x] else ' (unchanged)')
        neighbours[x] = prov
    record['neighbours_reevaluated'] = checked
    record['stale'] = [e['label'] for e in checked if e['stale']]
    if errors:
        record['fit_errors'] = errors
    updated = dict(hybrid)
    updated['distance'] = extended_distance_record(hybrid['distance'], label, dist, length)
    if kind == 'fhmm':
        updated['fhmm_classes'] = sorted(list(hybrid.get('fhmm_classes', [])) + [label])
    records['hybrid'] = updated
    records['adaptations'] = list(records.get('adaptations', [])) + [record]
    provenance = {'choice': kind, 'nearest': neighbour, 'distance': round(dist[neighbour], 6),
                  'threshold': threshold, 'reason': why, 'hmm': hybrid['hmm'],
                  'fhmm': hybrid['fhmm'], 'added_to_library': True}
    return Addition(model, kind, record, records, neighbours, provenance, probe, floor)


def extended_distance_record(old, label, dist, length):
    """Return the 'distance' record with the new class's row and column appended."""
    labels = list(old['labels']) + [label]
    d = np.asarray(old['matrix'], float)
    row = np.array([dist[x] for x in old['labels']])
    new = np.zeros((len(labels), len(labels)))
    new[:-1, :-1], new[-1, :-1], new[:-1, -1] = d, row, row
    return {**old, 'labels': labels, 'matrix': np.round(new, 6).tolist(),
            'n_frames': list(old['n_frames']) + [int(length)]}


def states_needed(lib):
    """Return the most states a model added to lib may have (left-to-right takes need them)."""
    record = lib.records.get('hybrid')
    if record:
        return max(c['n_states'] for n in (record['hmm'], record['fhmm'])
                   for c in parse_specs(n))
    return max(m.states for m in lib)


def add_to_library(path, items, label, iterations=100, tol=None, seed=0, distance_samples=10,
                   data_name=None, licence=None, short_takes='error'):
    """
    Add class `label` trained on items [(take name, Motion)] to the library folder `path`.

    Returns (the reloaded Library, Addition).
    """
    lib = load_library(path)
    topology = lib.models[0].topology
    usable, skipped = check_takes(label, items, 'model', states_needed(lib), topology,
                                  short_takes)
    for name in skipped:
        print(f'adapt: warning: {label}: skipping take {name} (too short)', file=sys.stderr)
    rates = {float(m.rate) for _, m in usable}
    if rates != {lib.rate_hz}:
        raise TrainingError(f'{label}: takes at {sorted(rates)} Hz, the library is at '
                            f'{lib.rate_hz} Hz')
    try:
        columns = lib.columns(usable[0][1].joint_names)
    except KeyError as exc:
        raise TrainingError(f'{label}: {exc.args[0]}') from None
    sequences = [lib.observations(np.asarray(m.positions)[:, columns]) for _, m in usable]
    speeds = None if lib.records.get('hybrid') else shared_speeds(lib)
    fit_sequences = None
    if speeds is not None:
        seen = tempo.with_tempos(usable, speeds, min_frames(states_needed(lib), topology))
        fit_sequences = [lib.observations(np.asarray(m.positions)[:, columns])
                         for _, m in seen]
    add = add_class(lib, label, sequences, iterations, tol, seed, distance_samples,
                    fit_sequences=fit_sequences)
    provenance = provenance_of(usable, list(add.model.monitor_.history), iterations, tol,
                               seed, 'all', data_name, skipped, trainer='fhmm_ros.tools.adapt')
    licence = licence or 'unspecified'
    if add.min_covar is not None:
        floor = floor_key(add.min_covar)
        provenance['min_covar'] = list(floor) if isinstance(floor, tuple) else floor
    if speeds is not None:
        provenance['speeds'] = list(speeds)
    if add.init is not None:
        provenance['init'] = add.init
    if add.provenance:
        provenance['hybrid'] = add.provenance
    final_likelihood(provenance, add.model, sequences)
    provenance.update(generation_stats(add.model, sequences, lib.rate_hz))
    if add.space_model is not None:
        space_provenance = dict(provenance, iterations=len(add.space_model.monitor_.history))
        final_likelihood(space_provenance, add.space_model, sequences)
        space = lib.path / lib.records['hybrid'].get('space', SPACE)
        add_models(space, [MotionModel(label=label, model=add.space_model,
                                       joint_names=lib.joint_names, rate_hz=lib.rate_hz,
                                       provenance=space_provenance, licence=licence,
                                       features=lib.features, emission=lib.emission)])
    new = MotionModel(label=label, model=add.model, joint_names=lib.joint_names,
                      rate_hz=lib.rate_hz, provenance=provenance, licence=licence,
                      features=lib.features, emission=lib.emission)
    out = add_models(lib.path, [new], records=add.records,
                     provenance={x: {'hybrid': p} for x, p in add.neighbours.items()})
    return out, add


def summary(add, label):
    """Return the lines telling what the addition did."""
    r = add.record
    lines = [f'added {label} as {add.kind.upper()}: {r.get("reason", "")}'.rstrip(': ')]
    lines.append(f'nearest class: {r["nearest"]} at {r["distance"]:.4g} nats/frame')
    for e in r.get('neighbours_reevaluated', []):
        state = 'STALE, retrain with train --hybrid' if e['stale'] else 'unchanged'
        lines.append(f'  {e["label"]}: nearest now {label} at {e["now_distance"]:.4g} (was '
                     f'{e["was_nearest"]} at {e["was_distance"]:.4g}); rule says '
                     f'{e["rule_now"].upper()}, kept {e["kept"].upper()}: {state}')
    return lines
