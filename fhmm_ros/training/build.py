"""
Libraries from data: one model per label, a selected shape per label, or a hybrid library.

Every function takes {label: [(take name, Motion)]} (fhmm_ros.training.data), fits through the
one fit policy (fhmm_ros.training.fit) on the one job runner (jobs: a process count or a
jobs.Runner, e.g. on a Dask cluster), writes the library with save_library and returns it
loaded back. Each model's provenance names its takes, iterations, seed and final
log-likelihood.
"""
import importlib.resources
import pathlib

from fhmm_ros.core.durations import generation_stats
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.hmm import GaussianHMM
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.topology import min_frames
from fhmm_ros.library import MotionModel, save_library
from fhmm_ros.library.storage import MAX_CHAIN_STATES, MAX_JOINT_STATES
from fhmm_ros.mocap.robot import load_robot
from fhmm_ros.training import hybrid, mirror as mirroring, recentre, tempo
from fhmm_ros.training.data import (group_function, observations, prepare, sequences_of,
                                    TrainingError, with_tilt)
from fhmm_ros.training.fit import (DEFAULT_CANDIDATES, fit_task, model_of, parse_specs,
                                   relative_floor, with_floor)
from fhmm_ros.training.jobs import runner_of, Task
from fhmm_ros.training.selection import select_orders
import numpy as np
import yaml


def provenance_of(items, history, iterations, tol, seed, exemplars='all', data_name=None,
                  skipped=(), trainer='fhmm_ros.tools.train'):
    """Return the provenance of a model trained on items [(take name, Motion)]."""
    frames = int(sum(len(m) for _, m in items))
    provenance = {
        'data': data_name or 'unspecified',
        'takes': [name for name, _ in items],
        'frames': frames,
        'exemplars': exemplars if exemplars == 'all' else int(exemplars),
        'iterations': len(history),
        'max_iterations': int(iterations),
        'tol': None if tol is None else float(tol),
        'seed': int(seed),
        'trainer': trainer,
    }
    if skipped:
        provenance['skipped_short_takes'] = list(skipped)
    return provenance


def final_likelihood(provenance, model, sequences):
    """Record the log-likelihood of the training takes under the saved (final) parameters."""
    final = float(sum(model.score(X) for X in sequences))
    provenance['final_log_likelihood'] = final
    provenance['final_log_likelihood_per_frame'] = final / sum(len(X) for X in sequences)
    return provenance


def with_model_facts(provenance, model, items, rate, features=None):
    """
    Add what the saved model says of its training takes [(name, Motion)].

    That is the final log-likelihood and the durations and end states that timed generation
    needs (features: what the model observes, default the positions).
    """
    sequences = [np.asarray(X, dtype=float) for X in observations(items, features)]
    final_likelihood(provenance, model, sequences)
    provenance.update(generation_stats(model, sequences, rate))
    return provenance


def default_settings():
    """Return the default library's settings, read from fhmm_ros/data/default_library.yaml."""
    text = (importlib.resources.files('fhmm_ros') / 'data' / 'default_library.yaml').read_text(
        encoding='utf-8')
    return yaml.safe_load(text)


def train_with_settings(data, out, settings, jobs=1, progress=True, attribution=None,
                        description=None):
    """
    Train a library with a settings dict shaped like default_settings() (train_library).

    body_tilt: every take must carry the tilt channels (TrainingError otherwise); without it
    they are dropped, so the library observes the tilt exactly when its settings say so.
    """
    s = settings
    data = with_tilt(data, s.get('body_tilt') is not None)
    return train_library(
        data, out, kind=s['model'], chains=s['chains'], states=s['states'],
        topology=s['topology'], iterations=s['iterations'], tol=s['tol'], seed=s['seed'],
        jobs=jobs, exemplars=s['exemplars'], data_name=s['data_name'], licence=s['licence'],
        attribution=attribution, progress=progress, description=description,
        short_takes=s['short_takes'], min_covar=s.get('min_covar'),
        features=features_of(s), emission=emission_of(s), states_per_s=s.get('states_per_s'),
        recentre_by=s.get('recentre_by'), init=s.get('init'),
        min_covar_relative=s.get('min_covar_relative'), speeds=s.get('speeds'),
        mirror=s.get('mirror'))


def emission_of(settings):
    """Return the Emission a settings dict asks for (no emission_dof key: Gaussian)."""
    dof = settings.get('emission_dof')
    return Emission(None if dof is None else float(dof))


def features_of(settings):
    """Return the FeatureMap a settings dict asks for (no velocity keys: positions only)."""
    return FeatureMap(int(settings.get('velocity_span', 0)),
                      float(settings.get('velocity_weight', 0.1)),
                      float(settings.get('body_tilt') or 1.0))


def states_of(data, states, states_per_s=None):
    """
    Return {label: states per chain} of data {label: [(take name, Motion)]}.

    states_per_s None: `states` for every label. Otherwise a long motion gets more:
    max(states, round(states_per_s x the median length of its takes in seconds)), so that a
    state covers about as much of the motion in every class (lieDownFloor's takes last ~6 s,
    most classes' 1-3 s).
    """
    if states_per_s is None:
        return {label: int(states) for label in data}
    if not states_per_s > 0:
        raise TrainingError(f'states per second must be positive, got {states_per_s!r}')
    out = {}
    for label, items in data.items():
        seconds = float(np.median([len(m) / m.rate for _, m in items])) if items else 0.0
        out[label] = max(int(states), int(round(states_per_s * seconds)))
    return out


def train_library(data, out, kind='fhmm', chains=2, states=15, topology='left-to-right',
                  iterations=100, tol=None, seed=0, jobs=1, exemplars='all', data_name=None,
                  licence='unspecified', attribution=None, progress=True, description=None,
                  short_takes='error', min_covar=None, features=None,
                  emission=None, states_per_s=None, recentre_by=None, init=None,
                  min_covar_relative=None, speeds=None, mirror=None):
    """
    Train one model per label of data {label: [(take name, Motion)]}; save it to `out`.

    Returns the saved Library. Every model is seeded with `seed` (its task identity is the
    label alone, so the seed is the base seed); takes are chosen per label by
    choose_exemplars(seed) and listed in each model's provenance (with any skipped ones).
    min_covar: the variance floor (None: the core's default, not recorded); features: the
    FeatureMap the models observe (None: the positions); emission: how recognition scores
    their frames (a scoring.Emission; None: the Gaussians EM fits); states_per_s: more states
    for long motions (states_of; None: `states` for all, recorded per model otherwise);
    recentre_by: a regex grouping the takes by performer, whose groups are moved onto one
    neutral pose first (fhmm_ros.training.recentre; recorded in the index as 'recentred');
    init: how EM starts (None or 'random': the paper's random start; 'segments': from equal
    runs of each take, core.hmm.GaussianHMM, staggered per chain for an FHMM,
    core.fhmm.FactorialHMM; recorded per model when set);
    min_covar_relative: a floor per observed feature, this fraction of its variance over all
    the library's training frames (fit.relative_floor; min_covar, if given, bounds it below);
    each model's provenance then records the floors as its 'min_covar' list. speeds: EM also
    sees every chosen take replayed at each of these speed factors (training.tempo; recorded
    per model as 'speeds'; the provenance's takes, durations and end states stay the takes').
    mirror: labels whose takes EM also sees mirrored left to right, before any tempo
    (training.mirror; the robot's axes give the signs; recorded per model as 'mirrored').
    """
    if speeds is not None:
        speeds = tempo.check_speeds(speeds)
    if mirror is not None:
        mirror = mirroring.check_labels(mirror)
        missing = sorted(set(mirror) - set(data))
        if missing:
            raise TrainingError(f'mirror: no takes of {missing} to mirror (labels: '
                                f'{sorted(data)})')
    if init is not None and init not in GaussianHMM.INITS:
        raise TrainingError(f'init must be one of {GaussianHMM.INITS}, got {init!r}')
    features = features or FeatureMap()
    records = None
    if recentre_by:
        data, record = recentre.recentred(data, recentre_by)
        records = {recentre.RECORD: record}
    chains = 1 if kind == 'hmm' else int(chains)
    if kind not in ('fhmm', 'hmm'):
        raise TrainingError(f'model must be fhmm or hmm, got {kind!r}')
    sizes = states_of(data, states, states_per_s)
    for label, n in sorted(sizes.items()):
        if chains * n > MAX_CHAIN_STATES or n ** chains > MAX_JOINT_STATES:
            how = (f' ({states_per_s:g} states/s)' if states_per_s is not None and n > states
                   else '')
            raise TrainingError(f'{label}: {chains} chains x {n} states{how} is more than a '
                                f'library may hold ({MAX_CHAIN_STATES} chains x states, '
                                f'{MAX_JOINT_STATES} joint states)')
    specs, chosen, skipped, rates = {}, {}, {}, set()
    for label, n in sorted(sizes.items()):
        spec = {'family': kind, 'n_states': n, 'topology': topology}
        if kind == 'fhmm':
            spec['n_chains'] = chains
        if init is not None:
            spec['init'] = init
        specs[label] = with_floor([spec], min_covar)[0]
        c, s, r = prepare({label: data[label]}, kind, n, topology, short_takes, exemplars,
                          seed)
        chosen.update(c)
        skipped.update(s)
        rates.add(r)
    if len(rates) != 1:
        raise TrainingError(f'takes come at different rates {sorted(rates)}')
    rate = rates.pop()
    seen = chosen
    if mirror is not None:
        robot = load_robot()
        seen = {label: mirroring.with_mirrors(items, robot) if label in mirror else items
                for label, items in seen.items()}
    if speeds is not None:
        seen = {label: tempo.with_tempos(items, speeds, min_frames(sizes[label], topology))
                for label, items in seen.items()}
    sequences = sequences_of(seen, features)
    if min_covar_relative is not None:
        floor = relative_floor([X for seqs in sequences.values() for X in seqs],
                               min_covar_relative, min_covar)
        specs = {label: {**spec, 'min_covar': floor} for label, spec in specs.items()}
    tasks = [Task((label,), fit_task, {'spec': specs[label], 'sequences': seqs,
                                       'iterations': int(iterations), 'tol': tol,
                                       'seed': int(seed)},
                  steps=int(iterations), size=sum(len(X) for X in seqs))
             for label, seqs in sequences.items()]
    results = runner_of(jobs, progress=progress).run(tasks, 'train')
    models = []
    for label, items in chosen.items():
        result = results[(label,)]
        provenance = provenance_of(items, result['history'], iterations, tol, seed, exemplars,
                                   data_name, skipped[label])
        if result['errors']:
            provenance['fit_errors'] = result['errors']
        if min_covar_relative is not None:
            provenance['min_covar'] = list(specs[label]['min_covar'])
            provenance['min_covar_relative'] = float(min_covar_relative)
        elif min_covar is not None:
            provenance['min_covar'] = float(min_covar)
        if states_per_s is not None:
            provenance['states_per_s'] = float(states_per_s)
        if speeds is not None:
            provenance['speeds'] = list(speeds)
        if mirror is not None and label in mirror:
            provenance['mirrored'] = True
        if recentre_by:
            provenance['recentred_by'] = str(recentre_by)
        if init is not None:                 # the start kept: random after a failed one
            provenance['init'] = result.get('init') or init
        model = model_of(specs[label], result['arrays'])
        with_model_facts(provenance, model, items, rate, features)
        models.append(MotionModel(label=label, model=model,
                                  joint_names=items[0][1].joint_names, rate_hz=rate,
                                  provenance=provenance, licence=licence, features=features,
                                  emission=emission or Emission()))
    return save_library(out, models, attribution=attribution, description=description,
                        records=records)


def select_library(data, out, candidates, criterion='bic', iterations=100, tol=None, seed=0,
                   jobs=1, restarts=1, folds=3, exemplars='all', data_name=None,
                   licence='unspecified', attribution=None, progress=True, short_takes='error',
                   min_covar=None, features=None, emission=None):
    """
    Train each label's model of the shape chosen among candidates by BIC or held-out likelihood.

    The selection table (every candidate's parameters, BIC and, for 'heldout', the held-out
    log-likelihood per frame) goes into each model's provenance under 'selection'.
    """
    candidates = with_floor(candidates, min_covar)
    features = features or FeatureMap()
    runner = runner_of(jobs, progress=progress)
    topology = candidates[0]['topology']
    most = max(int(c['n_states']) for c in candidates)
    chosen, skipped, rate = prepare(data, 'model', most, topology, short_takes, exemplars, seed)
    selected = select_orders(sequences_of(chosen, features), candidates, criterion, iterations,
                             tol, seed, restarts, folds, runner, progress)
    models = []
    for label, items in chosen.items():
        sel = selected[label]
        provenance = provenance_of(items, sel.history, iterations, tol, seed, exemplars,
                                   data_name, skipped[label])
        provenance['selection'] = sel.record
        if min_covar is not None:
            provenance['min_covar'] = float(min_covar)
        with_model_facts(provenance, sel.model, items, rate, features)
        models.append(MotionModel(label=label, model=sel.model,
                                  joint_names=items[0][1].joint_names, rate_hz=rate,
                                  provenance=provenance, licence=licence, features=features,
                                  emission=emission or Emission()))
    return save_library(out, models, attribution=attribution)


def hybrid_library(data, out, chains=2, states=15, hmm_states=None, topology='left-to-right',
                   iterations=100, tol=None, seed=0, jobs=1, exemplars='all', data_name=None,
                   licence='unspecified', attribution=None, progress=True, short_takes='error',
                   select=None, candidates=None, restarts=1, select_folds=3, folds=3,
                   group_by=None, distance_samples=10, min_covar=None, features=None,
                   emission=None):
    """
    Train an HMM and an FHMM per label and keep the FHMM only where neighbours are close.

    See fhmm_ros.training.hybrid. The index records the rule, the threshold, the distance
    matrix and the held-out sweep ('hybrid'); each model's provenance says which neighbour
    decided it. The HMMs of every class are saved in the 'hmm_space' sub-folder, so a class can
    be added later (adapt) and measured in the same space. With select, each family's shape
    is chosen per label among its candidates first (recorded under 'selection').
    """
    runner = runner_of(jobs, progress=progress)
    features = features or FeatureMap()
    hmm_c, fhmm_c = with_floor([
        {'family': 'hmm', 'n_states': int(hmm_states or states), 'topology': topology},
        {'family': 'fhmm', 'n_chains': int(chains), 'n_states': int(states),
         'topology': topology}], min_covar)
    if select:
        candidates = with_floor(candidates or parse_specs(
            ';'.join(DEFAULT_CANDIDATES.values()), topology), min_covar)
    shapes = [hmm_c, fhmm_c] + list(candidates or [])
    most = max(int(c['n_states']) for c in shapes)
    chosen, skipped, rate = prepare(data, 'model', most, topology, short_takes, exemplars, seed)
    specs = {'hmm': hmm_c, 'fhmm': fhmm_c}
    selections = {label: {} for label in chosen}
    if select:
        for family in ('hmm', 'fhmm'):
            family_candidates = [c for c in candidates if c['family'] == family] or \
                parse_specs(DEFAULT_CANDIDATES[family], topology, min_covar)
            picked = select_orders(sequences_of(chosen, features), family_candidates, select,
                                   iterations, tol, seed, restarts, select_folds, runner,
                                   progress)
            specs[family] = {label: sel.candidate for label, sel in picked.items()}
            for label, sel in picked.items():
                selections[label][family] = sel.record
    items = {label: list(zip([name for name, _ in takes], observations(takes, features)))
             for label, takes in chosen.items()}
    h = hybrid.train_hybrid(items, specs['hmm'], specs['fhmm'], iterations, tol, seed, runner,
                            folds, group_function(group_by), distance_samples, progress)
    h.record['heldout']['group_by'] = group_by
    models, space = [], []
    for label, takes in chosen.items():
        names = takes[0][1].joint_names
        for family, into in (('hmm', space), (h.choice[label], models)):
            provenance = provenance_of(takes, h.histories[(label, family)], iterations, tol,
                                       seed, exemplars, data_name, skipped[label])
            provenance['hybrid'] = h.provenance[label]
            if selections[label]:
                provenance['selection'] = selections[label]
            if min_covar is not None:
                provenance['min_covar'] = float(min_covar)
            model = h.fhmms[label] if family == 'fhmm' else h.hmms[label]
            with_model_facts(provenance, model, takes, rate, features)
            into.append(MotionModel(label=label, model=model, joint_names=names,
                                    rate_hz=rate, provenance=provenance, licence=licence,
                                    features=features, emission=emission or Emission()))
    save_library(pathlib.Path(out) / hybrid.SPACE, space, attribution=attribution,
                 description='HMMs measuring the distance space of the hybrid '
                 'library one folder up (not a recognition library)')
    return save_library(out, models, attribution=attribution, records={'hybrid': h.record})
