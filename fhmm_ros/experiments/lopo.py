"""
Leave-one-performer-out (LOPO): recognise people the library has never seen.

Folds: train on every performer but one (HDM05: bd, bk, dg), test on every take of the one
left out. Per fold and setting this measures per-take accuracy (classify: the whole take,
model start states), per-class accuracy, confusions, and the stream figures: the held-out
performer's takes concatenated in a seeded shuffled order into one continuous 30 Hz stream,
scored by the recognizer node's own engine (fhmm_ros.core.engine) in window mode (a result
every publish period, counted from 1 s into each take) and in segment mode with automatic
boundaries (per-segment accuracy, boundary error), and in continuous mode (the switching
model's filter: its results scored as window mode's, its label-change cuts as segments).

Settings are chosen without the test takes (nested): for an outer fold, each candidate is
scored by the inner LOPO on the training performers only (train on one, test on the other),
and the per-model offsets and unknown thresholds are calibrated on those inner held-out
scores as well (after the factor recognition scales every variance by, VARIANCE_GRID), and so
are the continuous mode's switch hazard, emission scale, entry and
end-state hazard end_switch (CONTINUOUS_GRID, best inner share of results right; segment mode's
switching boundaries by the inner segment figures). The default library's calibration
comes from the outer folds' held-out scores (its performers are all of them).

Training goes through train_models() only, so it can be re-pointed to another training
layer in one place. Fold libraries are cached by a hash of (settings, training takes and
their frames) in a cache folder: a changed retargeting or setting trains afresh, and so does
changed training code (each cached library records its code's hash; FoldCache).
"""
import dataclasses
from dataclasses import asdict, dataclass
import hashlib
import json
import math
import os
import pathlib
import re

from fhmm_ros.core.engine import CONTINUOUS_DEFAULTS, StreamRecognizer, UNKNOWN
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.label_map import fit_label_map
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import is_tilt, WITHOUT_TILT
from fhmm_ros.experiments import provenance
from fhmm_ros.library import load_library
from fhmm_ros.library.models import EITHER_SIDE, UNSCORED, VARIANCE_SCALE
from fhmm_ros.training.mirror import check_labels as mirror_labels
from fhmm_ros.training.tempo import check_speeds as tempo_speeds
import numpy as np
from scipy.optimize import minimize

PERFORMER = re.compile(r'HDM_([A-Za-z0-9]+)_')
NORMALISERS = ('none', 'median', 'logistic')
FROM_S = 1.0              # a window result counts from this far into a take
PUBLISH_RATE_HZ = 10.0    # window results per second of stream (the node's default)
UNKNOWN_QUANTILE = 0.02   # the share of held-out library results the threshold turns unknown
LAG_SHARES = (0.25, 0.5, 0.75)   # segment cuts: lag_s candidates, as shares of window_s
QUANTILES = (0.02, 0.05, 0.1, 0.25)   # the trade-off reported: false unknown vs false label
LIVE_MODES = ('window', 'continuous')   # modes publishing a result every publish period
# Continuous mode's (and segment mode's switching boundaries') free parameters, chosen on
# the inner folds: per-frame switch hazard, emission scale (the weight of one 30 Hz frame's
# log-density; frames are far from independent), where a model is entered, and the hazard
# at a model's end states (None: the same everywhere; core/continuous.py).
CONTINUOUS_GRID = {'switch': (1e-2, 1e-3, 1e-4, 1e-5), 'scale': (0.1, 0.03, 0.01),
                   'entry': ('start', 'uniform'), 'end_switch': (None, 1e-2, 1e-3)}
# Segment mode's switching boundaries: the shortest segment a label change may close
# (seconds; shorter ones go on and are scored whole), chosen on the inner folds after the
# filter. 0 first: ties keep cutting wherever the label changes.
MIN_SEGMENT_GRID = (0.0, 0.4, 0.6, 0.8)
# Merging a short switching segment with the next (core/engine.py merge_s, merge_nats):
# (seconds under which a segment is held, nats per frame of it that one model may lose
# against two), chosen after min_segment_s. Off first: ties keep segments apart.
MERGE_GRID = ((0.0, 0.0), (1.5, 4.0), (1.5, 8.0), (1.5, 12.0), (2.0, 4.0), (2.0, 8.0))
# The factor recognition scales every model's variances by (core/widths.py), chosen first
# in a calibration by the folds' take and window accuracy. 1 first: ties keep the fitted ones.
VARIANCE_GRID = (1.0, 0.25, 0.35, 0.5, 0.7, 1.5, 2.0, 3.0)
# Window mode's label map (core/label_map.py): its weight penalties, one chosen per
# calibration by fitting on all but one held-out fold and scoring the fold left out.
MAP_PENALTIES = (0.01, 0.03, 0.1, 0.3)


def window_spec(window):
    """
    Return (window_s, scales) of a window-mode candidate.

    window: seconds (1.0), several lengths in seconds joined by '+' ('1+2') or a sequence of
    them ((1, 2)): the first is window_s, the others are scored with it as multiples of it
    (the engine's window_scales).
    """
    if isinstance(window, str):
        window = [float(x) for x in window.split('+')]
    seconds = [float(x) for x in np.atleast_1d(window)]
    if not seconds or not all(x > 0 and math.isfinite(x) for x in seconds):
        raise ValueError(f'window lengths must be positive seconds, got {window!r}')
    return seconds[0], tuple(x / seconds[0] for x in seconds)


def window_name(window):
    """Return a window candidate as it appears in keys: '1' or '1+2' (seconds)."""
    base, scales = window_spec(window)
    return '+'.join(f'{base * x:g}' for x in scales)


@dataclass(frozen=True)
class Settings:
    """How a fold library is trained (the arguments of fhmm_ros.training.build.train_library)."""

    kind: str = 'fhmm'
    chains: int = 2
    states: int = 15
    iterations: int = 100
    min_covar: float = 1e-3
    seed: int = 0
    topology: str = 'left-to-right'
    velocity_span: int = 0         # frames (0: the models observe positions only)
    velocity_weight: float = 0.1   # seconds
    emission_dof: float = None     # recognition's Student-t degrees (None: Gaussian)
    states_per_s: float = None     # long motions get more states (build.states_of; None: not)
    recentre: bool = False         # performers moved onto one neutral pose (training.recentre)
    init: str = 'random'           # how EM starts an HMM: 'random' or 'segments' (core.hmm)
    floor_relative: float = None   # floors per feature: this x its variance, >= min_covar
    speeds: tuple = None           # EM also sees each take replayed at these speeds (tempo)
    tilt: float = None             # the body tilt channels, times this weight (None: not)
    unscored: tuple = None         # joints recognition leaves out (scored by the marginal)
    mirror: tuple = None           # labels EM also sees mirrored left to right (mirror)
    either_side: tuple = None      # labels recognition scores led with either side

    def __post_init__(self):
        if self.speeds is not None:     # a list from JSON: one hashable, canonical tuple
            object.__setattr__(self, 'speeds', tempo_speeds(self.speeds))
        if self.mirror is not None:
            object.__setattr__(self, 'mirror', mirror_labels(self.mirror))
        if self.unscored is not None:
            object.__setattr__(self, 'unscored', check_unscored(self.unscored))
        if self.either_side is not None:
            object.__setattr__(self, 'either_side', check_either_side(self.either_side))
            if self.kind != 'hmm':
                raise ValueError('either side: a mixture of two factorial models is not '
                                 f'factorial; {self.kind} cannot be scored so (use hmm)')

    @property
    def emission(self):
        """Return how the fold libraries' frames are scored (scoring.Emission)."""
        return Emission(self.emission_dof)

    @property
    def features(self):
        """Return the FeatureMap the fold libraries observe."""
        return FeatureMap(self.velocity_span, self.velocity_weight,
                          1.0 if self.tilt is None else self.tilt)

    @property
    def name(self):
        """Return a short name, e.g. FHMM 2x15 floor 0.03 (+ velocity 4 frames)."""
        shape = f'FHMM {self.chains}x{self.states}' if self.kind == 'fhmm' else \
            f'HMM-{self.states}'
        name = f'{shape} floor {self.min_covar:g}'
        if self.floor_relative is not None:
            name += f' or {self.floor_relative:g} x variance'
        if self.velocity_span:
            name += f' + velocity {self.velocity_span}x{self.velocity_weight:g}'
        if self.states_per_s is not None:
            name += f' (>= {self.states_per_s:g} states/s)'
        if self.recentre:
            name += ', recentred'
        if self.init != 'random':
            name += f', {self.init} init'
        if self.speeds is not None:
            name += ', tempos x' + '/'.join(f'{v:g}' for v in self.speeds)
        if self.tilt is not None:
            name += f', body tilt x{self.tilt:g}'
        if self.mirror is not None:
            name += ', mirrored ' + ','.join(self.mirror)
        if self.emission_dof is not None:
            name += f', Student-t {self.emission_dof:g}'
        if self.unscored is not None:
            name += ', not scoring ' + ','.join(self.unscored)
        if self.either_side is not None:
            name += ', either side ' + ','.join(self.either_side)
        return name

    def record(self):
        """Return the settings as a dict (velocity keys only when velocities are observed)."""
        out = asdict(self)
        if not self.velocity_span:
            del out['velocity_span'], out['velocity_weight']
        if not self.recentre:
            del out['recentre']
        if self.init == 'random':
            del out['init']
        for key in ('emission_dof', 'states_per_s', 'floor_relative', 'speeds', 'tilt',
                    'unscored', 'mirror', 'either_side'):     # optional: absent when unset
            if out[key] is None:
                del out[key]
            elif isinstance(out[key], tuple):
                out[key] = list(out[key])
        return out

    def training_record(self):
        """Return what training depends on (record() less how recognition scores)."""
        out = self.record()
        out.pop('emission_dof', None)
        out.pop('unscored', None)
        out.pop('either_side', None)
        return out

    def train_arguments(self):
        """Return the command-line arguments of `train` giving these settings."""
        args = ['--model', self.kind, '--states', str(self.states), '--iterations',
                str(self.iterations), '--seed', str(self.seed), '--topology', self.topology,
                '--min-covar', f'{self.min_covar:g}', '--short-takes', 'skip']
        if self.velocity_span:
            args += ['--velocity-span', str(self.velocity_span), '--velocity-weight',
                     f'{self.velocity_weight:g}']
        if self.emission_dof is not None:
            args += ['--emission-dof', f'{self.emission_dof:g}']
        if self.states_per_s is not None:
            args += ['--states-per-second', f'{self.states_per_s:g}']
        if self.recentre:
            args += ['--recentre-by', PERFORMER.pattern]
        if self.init != 'random':
            args += ['--init', self.init]
        if self.floor_relative is not None:
            args += ['--min-covar-relative', f'{self.floor_relative:g}']
        if self.speeds is not None:
            args += ['--speeds'] + [f'{v:g}' for v in self.speeds]
        if self.tilt is not None:
            args += ['--body-tilt', f'{self.tilt:g}']
        if self.mirror is not None:
            args += ['--mirror'] + list(self.mirror)
        if self.kind == 'fhmm':
            args[2:2] = ['--chains', str(self.chains)]
        return args


def parse_settings(text):
    """
    Parse a setting: 'fhmm:2x15@0.03' or 'hmm:15@0.1[r0.25]', then options (+v4 ... +eLABEL).

    The options, in this order: +v4[x0.1] +t5 +d7 +r +seg +x0.8,1.25 +b2 +mLABEL,LABEL
    +uJOINT,JOINT +eLABEL,LABEL.

    Iterations and seed come from the caller; @FLOORrFRACTION floors each feature's variance
    at FRACTION x its variance over the training frames, never below FLOOR (a tiny FLOOR, e.g.
    1e-6: the relative floor alone; fhmm_ros.training.fit.relative_floor); +vSPAN[xWEIGHT]
    adds the joint velocities over SPAN frames, times WEIGHT seconds (default 0.1), to what
    the models observe; +tDOF scores recognition's frames by a Student-t of DOF degrees of
    freedom (fhmm_ros.core.scoring); +dRATE gives a class at least RATE states per second of
    its median take (the states are then a minimum: fhmm_ros.training.build.states_of); +r
    moves each training performer onto one neutral pose before training
    (fhmm_ros.training.recentre); +seg starts EM from equal runs of each take instead of at
    random (GaussianHMM init 'segments'); +xS1,S2,... also trains on every take replayed at
    those speed factors (fhmm_ros.training.tempo); +bWEIGHT adds the body tilt channels
    (fhmm_ros.core.tilt), times WEIGHT, to what the models observe; +mLABEL,LABEL,... also
    trains those classes on their takes mirrored left to right (fhmm_ros.training.mirror);
    +uJOINT,JOINT,...
    leaves those joints out of recognition's scores (the models' exact marginal over the
    others: Library.recognition_view), training unchanged; +eLABEL,LABEL,... scores those
    classes led with either side (each HMM and its mirror image: Library.with_either_side),
    training unchanged.
    """
    match = re.fullmatch(r'(fhmm|hmm):(?:(\d+)x)?(\d+)@([0-9.eE-]+)(?:r([0-9.eE-]+))?'
                         r'(?:\+v(\d+)(?:x([0-9.eE-]+))?)?(?:\+t([0-9.eE]+))?'
                         r'(?:\+d([0-9.eE]+))?(\+r)?(\+seg)?(?:\+x([0-9.,eE]+))?'
                         r'(?:\+b([0-9.eE]+))?(?:\+m([A-Za-z0-9_,]+))?'
                         r'(?:\+u([A-Za-z0-9_,]+))?(?:\+e([A-Za-z0-9_,]+))?', text.strip())
    if not match:
        raise ValueError(f'setting {text!r}: expected e.g. fhmm:2x15@0.03, hmm:15@0.1 or '
                         'hmm:20@0.03+v4')
    (kind, chains, states, floor, relative, span, weight, dof, per_s, recentre, seg, speeds,
     tilt, mirror, unscored, sided) = match.groups()
    if kind == 'fhmm' and chains is None:
        raise ValueError(f'setting {text!r}: an fhmm needs CHAINSxSTATES')
    out = {'kind': kind, 'chains': int(chains or 1), 'states': int(states),
           'min_covar': float(floor)}
    if relative is not None:
        out['floor_relative'] = float(relative)
    if span is not None:
        out['velocity_span'] = int(span)
        out['velocity_weight'] = float(weight) if weight is not None else 0.1
    if dof is not None:
        out['emission_dof'] = float(dof)
    if per_s is not None:
        out['states_per_s'] = float(per_s)
    if recentre:
        out['recentre'] = True
    if seg:
        out['init'] = 'segments'
    if speeds is not None:
        try:
            out['speeds'] = tempo_speeds([float(v) for v in speeds.split(',') if v])
        except ValueError as exc:
            raise ValueError(f'setting {text!r}: {exc}') from None
    if tilt is not None:
        if not float(tilt) > 0:
            raise ValueError(f'setting {text!r}: the tilt weight must be positive')
        out['tilt'] = float(tilt)
    if mirror is not None:
        try:
            out['mirror'] = mirror_labels(mirror.split(','))
        except ValueError as exc:
            raise ValueError(f'setting {text!r}: {exc}') from None
    if unscored is not None:
        try:
            out['unscored'] = check_unscored(unscored.split(','))
        except ValueError as exc:
            raise ValueError(f'setting {text!r}: {exc}') from None
    if sided is not None:
        try:
            out['either_side'] = check_either_side(sided.split(','))
        except ValueError as exc:
            raise ValueError(f'setting {text!r}: {exc}') from None
    return out


def check_unscored(names):
    """Return joint names to leave unscored as a sorted, unique tuple; ValueError if bad."""
    names = tuple(sorted({str(n).strip() for n in names}))
    if not names or not all(names):
        raise ValueError(f'unscored joints: expected joint names, got {list(names)!r}')
    tilted = [n for n in names if is_tilt(n)]
    if tilted:
        raise ValueError(f'unscored joints: {tilted} are tilt channels (a setting without +b '
                         'does not observe them)')
    return names


def check_either_side(labels):
    """Return labels to score led with either side as a sorted, unique tuple; ValueError if bad."""
    try:
        return mirror_labels(labels)
    except ValueError:
        raise ValueError(f'either side: expected class labels, got {list(labels)!r}') from None


# -- data -------------------------------------------------------------------------------------
def performer_of(name):
    """Return the performer of a take from its file name (HDM_bd_... -> bd)."""
    match = PERFORMER.search(str(name))
    if not match:
        raise ValueError(f'take {name!r}: no performer in its name (expected HDM_<who>_)')
    return match.group(1)


def load_takes(root, rate=30.0, tilt=False):
    """
    Load a dataset as a list of (label, take name, performer, (T, D) positions, Motion).

    tilt: the body tilt channels follow the joints (mocap.tilt); candidates that do not
    observe them get the takes without (with_channels).
    """
    from fhmm_ros.training.data import dataset_motions, take_name
    out = []
    for label, motions in sorted(dataset_motions(root, rate, tilt=tilt).items()):
        for m in motions:
            name = take_name(m)
            out.append((label, name, performer_of(name), np.asarray(m.positions), m))
    return out


def with_channels(takes, settings):
    """
    Return takes as settings observe them: without the tilt channels unless settings.tilt.

    Takes without tilt channels are returned as they are, and refused (ValueError) when the
    settings observe the tilt. The joints' columns are the same floats either way, so the
    fold libraries' cache keys do not change.
    """
    names = takes[0][4].joint_names if takes else ()
    tilted = [i for i, n in enumerate(names) if is_tilt(n)]
    if settings.tilt is not None:
        if not tilted:
            raise ValueError(f'{settings.name} observes the body tilt; load the takes with '
                             'tilt=True (evaluate_lopo does for a +b setting)')
        return takes
    if not tilted:
        return takes
    from fhmm_ros.training.data import joints_only
    out = []
    for label, name, who, _, m in takes:
        m = joints_only(m)
        out.append((label, name, who, np.asarray(m.positions), m))
    return out


def performers(takes):
    """Return the performers of the takes, sorted."""
    return sorted({t[2] for t in takes})


def select(takes, who):
    """Return the takes of the performers in `who`."""
    return [t for t in takes if t[2] in set(who)]


def fingerprint(settings, takes):
    """Hash of settings and training takes (names and frames): the cache key of a library."""
    h = hashlib.sha256(json.dumps(settings.training_record(), sort_keys=True).encode())
    for label, name, _, X, _ in sorted(takes, key=lambda t: (t[0], t[1])):
        h.update(f'{label}/{name}/{X.shape}'.encode())
        h.update(np.ascontiguousarray(X, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


# -- training (the one place that calls the training layer) ----------------------------------
def train_models(takes, settings, out, jobs=1):
    """Train one model per label on takes with settings; save and return the Library."""
    from fhmm_ros.training.build import train_library
    data = {}
    for label, name, _, _, motion in takes:
        data.setdefault(label, []).append((name, motion))
    return train_library(
        data, out, kind=settings.kind, chains=settings.chains, states=settings.states,
        topology=settings.topology, iterations=settings.iterations, tol=None,
        seed=settings.seed, jobs=jobs, short_takes='skip', min_covar=settings.min_covar,
        features=settings.features, states_per_s=settings.states_per_s, progress=False,
        recentre_by=PERFORMER.pattern if settings.recentre else None,
        init=None if settings.init == 'random' else settings.init,
        min_covar_relative=settings.floor_relative, speeds=settings.speeds,
        mirror=settings.mirror, data_name='HDM05 (LOPO fold)',
        description=f'LOPO fold library: {settings.name}, performers '
        f'{", ".join(performers(takes))}')


class FoldCache(os.PathLike):
    """
    A fold-library cache folder, and whether libraries trained by other code may be reused.

    Each cached library records the training code's hash (provenance.training_code()) in
    TRAINED_BY. One without it, or with another, is retrained, unless reuse_stale: then it is
    reused and listed in `stale` (a report says how many). A plain path means no reuse.
    """

    def __init__(self, path, reuse_stale=False):
        self.path = pathlib.Path(path)
        self.reuse_stale = bool(reuse_stale)
        self.stale = []

    def __fspath__(self):
        return str(self.path)


TRAINED_BY = 'trained_by.txt'


def fold_library(takes, settings, cache, jobs=1):
    """
    Return the library trained on takes with settings, from the cache when it is there.

    Fold libraries are cached as trained (their frames scored as Gaussians); the settings'
    emission, either-side labels and unscored joints are applied on loading (the returned
    library scores the models' marginal without those joints: scored_takes gives it their
    columns), so settings differing only in them share one training. A cached library
    trained by other code is retrained (see FoldCache).
    """
    folder = pathlib.Path(cache) / f'{settings.kind}-{fingerprint(settings, takes)}'
    code = provenance.training_code()
    stamp = folder / TRAINED_BY
    made_by = stamp.read_text(encoding='utf-8').strip() if stamp.is_file() else None
    reuse = getattr(cache, 'reuse_stale', False)
    if (folder / 'index.yaml').is_file() and (made_by == code or reuse):
        if made_by != code and str(folder) not in cache.stale:
            cache.stale.append(str(folder))
        lib = load_library(folder)
    else:
        lib = train_models(takes, dataclasses.replace(settings, emission_dof=None,
                                                      unscored=None, either_side=None),
                           folder, jobs=jobs)
        stamp.write_text(code + '\n', encoding='utf-8')
    return (lib.scored_by(settings.emission)
            .with_either_side(settings.either_side or (), field=f'{settings.name}: either side')
            .without_joints(settings.unscored or (), f'{settings.name}: unscored'))


def scored_takes(lib, takes):
    """
    Return takes with the columns lib scores, in its order (lopo take tuples).

    A take's Motion names its columns as loaded; a library scoring fewer channels
    (Settings.unscored) gets those columns, the Motion kept. A take already cut (fewer
    columns than its Motion names) or without a Motion must have lib's number of columns;
    ValueError otherwise.
    """
    names = tuple(lib.joint_names)
    out = []
    for label, name, who, X, m in takes:
        have = None if m is None else tuple(m.joint_names)
        if have is None or X.shape[1] != len(have):    # unnamed, or cut before for lib
            if X.shape[1] != len(names):
                raise ValueError(f'take {name}: {X.shape[1]} columns, the library scores '
                                 f'{len(names)}')
        elif have != names:
            missing = [n for n in names if n not in have]
            if missing:
                raise ValueError(f'take {name}: no channels {missing} for the library')
            X = X[:, [have.index(n) for n in names]]
        out.append((label, name, who, X, m))
    return out


# -- scoring ----------------------------------------------------------------------------------
def take_scores(lib, takes):
    """Return (n_takes, n_models) log-likelihood per frame of every take under every model."""
    takes = scored_takes(lib, takes)
    with np.errstate(all='ignore'):
        observed = [lib.observations(t[3]) for t in takes]
        return np.array([[m.score(Y) / len(Y) for m in lib] for Y in observed])


def fit_offsets(scores, truth, kind):
    """
    Per-model offsets added to the scores (n, M) before the argmax, from held-out scores.

    'median': minus each model's median score on its own class's takes; 'logistic': the
    biases of a multinomial logistic regression (one shared scale) maximising the held-out
    likelihood of the true labels; 'none': zeros.
    """
    n, M = scores.shape
    if kind == 'none':
        return np.zeros(M)
    if kind == 'median':
        return np.array([-np.median(scores[truth == m, m]) if np.any(truth == m) else 0.0
                         for m in range(M)])
    if kind != 'logistic':
        raise ValueError(f'normaliser must be one of {NORMALISERS}, got {kind!r}')
    S = np.clip(scores, -1e4, None)
    S = S - S.max(axis=1, keepdims=True)

    def loss(params):
        a, b = math.exp(params[0]), params[1:]
        Z = a * S + b
        Z = Z - Z.max(axis=1, keepdims=True)
        log_p = Z - np.log(np.exp(Z).sum(axis=1, keepdims=True))
        return -log_p[np.arange(n), truth].mean() + 1e-3 * np.sum(b * b)

    best = minimize(loss, np.zeros(M + 1), method='L-BFGS-B')
    b = best.x[1:] / math.exp(best.x[0])
    return b - b.mean()


def stream_order(n, seed):
    """Return a seeded shuffled order of n takes."""
    return np.random.default_rng(int(seed)).permutation(n)


def run_stream(lib, takes, mode, offsets, threshold=-math.inf, window_s=2.0, seed=0,
               labels=None, **engine_options):
    """
    Stream takes back to back (seeded shuffled order) through the engine; score its results.

    Returns a dict: window and continuous modes 'results' [(stamp, stream take index, label,
    the winner's calibrated score)] at PUBLISH_RATE_HZ and 'scores' [every model's calibrated
    score (M,)] beside them; segment and continuous modes
    'segments' [(start, end, label, score)] with boundaries from the window labels (segment)
    or where the continuous label changes; 'bounds' [(start, end, label, take index)] of the
    takes in stream order.
    """
    rate = lib.rate_hz
    takes = scored_takes(lib, takes)
    order = stream_order(len(takes), seed)
    window_s, scales = window_spec(window_s)
    engine_options.setdefault('window_scales', scales)
    engine_options.setdefault('boundaries', 'labels' if mode == 'segment' else 'gap')
    engine = StreamRecognizer(lib, mode=mode, window_s=window_s, min_duration_s=0.5,
                              threshold=threshold, offsets=offsets,
                              **engine_options)   # continuous, switching: switch, scale, entry
    bounds, results, segments, vectors = [], [], [], []
    k, last_publish = 0, -math.inf
    for i in order:
        X = takes[i][3]
        bounds.append((k / rate, (k + len(X)) / rate, takes[i][0], int(i)))
        for y in X:
            stamp = k / rate
            closed = engine.push(stamp, y)
            if closed is not None:
                segments.append((closed.start, closed.stamp + 1 / rate, closed.label,
                                 closed.best_score))
            if mode in LIVE_MODES and stamp - last_publish >= 1 / PUBLISH_RATE_HZ - 1e-9:
                result = engine.current()
                if result is not None:
                    results.append((stamp, len(bounds) - 1, result.label,
                                    result.best_score))
                    vectors.append(result.scores)
                    last_publish = stamp
            k += 1
    closed = engine.end_segment()
    while closed is not None and mode != 'window':
        segments.append((closed.start, closed.stamp + 1 / rate, closed.label,
                         closed.best_score))
        closed = engine.pop_closed()
    return {'bounds': bounds, 'results': results, 'segments': segments, 'scores': vectors}


def counted_results(stream, from_s=FROM_S):
    """Return the window results from from_s into each take: [(label, truth, score)]."""
    return [(label, stream['bounds'][j][2], score) for stamp, j, label, score
            in stream['results'] if stamp >= stream['bounds'][j][0] + from_s - 1e-9]


def counted_scores(stream, labels, from_s=FROM_S):
    """Return the counted results' score vectors (n, M) and true label indices (n,)."""
    keep = [(vector, labels.index(stream['bounds'][j][2])) for (stamp, j, _, _), vector
            in zip(stream['results'], stream['scores'])
            if stamp >= stream['bounds'][j][0] + from_s - 1e-9]
    return (np.array([v for v, _ in keep]).reshape(len(keep), len(labels)),
            np.array([t for _, t in keep], dtype=int))


def window_figures(stream, threshold=-math.inf, from_s=FROM_S):
    """Share of window results right (unknown below threshold), from from_s into each take."""
    counted = [(label if score >= threshold else UNKNOWN, truth)
               for label, truth, score in counted_results(stream, from_s)]
    right = sum(a == b for a, b in counted)
    unknown = sum(a == UNKNOWN for a, _ in counted)
    return {'results': len(counted), 'right': right, 'unknown': unknown,
            'accuracy': right / max(len(counted), 1)}


def _overlap(a0, a1, b0, b1):
    return max(0.0, min(a1, b1) - max(a0, b0))


def segment_figures(stream):
    """
    Return the segment-mode figures of a stream.

    Per-segment accuracy (truth: the take label covering most of a segment), per-take
    accuracy (the segment covering most of a take) and boundary errors (true boundaries
    between takes of different labels, to the nearest detected boundary).
    """
    bounds, segs = stream['bounds'], stream['segments']
    seg_right = 0
    frame_right = frame_all = 0.0
    for s0, s1, label, _ in segs:
        cover = {}
        for b0, b1, truth, _ in bounds:
            cover[truth] = cover.get(truth, 0.0) + _overlap(s0, s1, b0, b1)
        seg_right += label == max(cover, key=cover.get)
        frame_right += cover.get(label, 0.0)
        frame_all += s1 - s0
    take_right = 0
    for b0, b1, truth, _ in bounds:
        best = max(segs, key=lambda s: _overlap(s[0], s[1], b0, b1)) if segs else None
        take_right += best is not None and best[2] == truth
    cuts = [s[0] for s in segs[1:]]
    true_cuts = [bounds[j][0] for j in range(1, len(bounds)) if bounds[j][2] != bounds[j - 1][2]]
    signed = [min((c - t for c in cuts), key=abs) if cuts else math.inf for t in true_cuts]
    errors = [abs(e) for e in signed]
    return {'segments': len(segs), 'segments_right': seg_right,
            'segment_accuracy': seg_right / max(len(segs), 1),
            'time_accuracy': frame_right / max(frame_all, 1e-9),
            'takes': len(bounds), 'takes_right': take_right,
            'take_accuracy': take_right / max(len(bounds), 1),
            'true_boundaries': len(true_cuts),
            'boundary_error_median_s': float(np.median(errors)) if errors else 0.0,
            'boundary_within_0.5s': float(np.mean(np.array(errors) <= 0.5)) if errors else 1.0,
            'signed_boundary_errors': [float(e) for e in signed]}


# -- calibration ------------------------------------------------------------------------------
def _accuracy(scores, truth, offsets):
    return float(np.mean(np.argmax(scores + offsets, axis=1) == truth))


def _threshold(best, quantile=UNKNOWN_QUANTILE):
    """Return the calibrated-score quantile letting 1 - quantile of `best` through."""
    return float(np.quantile(best, quantile)) if len(best) else -math.inf


def heldout(takes, settings, cache, jobs=1, window_s=2.0, seed=0):
    """
    LOPO over the performers of takes: per fold, the held-out scores and truths.

    Returns [{'test': performer, 'lib': Library, 'scores': (n, M), 'truth': (n,),
    'takes': [...]}] with truths as library column indices.
    """
    folds = []
    for who in performers(takes):
        train = [t for t in takes if t[2] != who]
        test = [t for t in takes if t[2] == who]
        lib = fold_library(train, settings, cache, jobs)
        truth = np.array([lib.labels.index(t[0]) for t in test])
        folds.append({'test': who, 'lib': lib, 'scores': take_scores(lib, test),
                      'truth': truth, 'takes': test})
    return folds


def calibrate(folds, normaliser, window_s=2.0, seed=0, jobs=1, label_map=False):
    """
    Offsets, thresholds, window mode's label map and the switching filters from held-out folds.

    Returns {'offsets': (M,), 'threshold': {'segment': x, 'window': y, 'continuous': z},
    'window_map': with label_map, a LabelMap fitted on every fold's window results
    (choose_label_map) if its cross-fitted accuracy beats the scores' argmax, else None;
    'window_map_figures': its penalty and cross-fitted accuracy, or None without label_map;
    'window_accuracy': the folds' mean share of window results right by the argmax of the
    scores, 'crossfit_accuracy': take accuracy of each fold with offsets fitted on the other
    folds, 'segment_switching': segment mode's switching filter (choose_switching) with its
    min_segment_s (choose_min_segment), merge_s and merge_nats (choose_merge), ...}. The
    window threshold is the quantile of the
    window winners' calibrated scores (the map's winners when it is kept). 'variance_scale':
    the factor every variance is scaled by (choose_variance_scale), chosen first: every other
    value is calibrated on the folds' libraries scaled by it; 'variance_scale_value': the
    figure of each factor tried.
    """
    kept_streams = {}
    variance_scale, variance_value = choose_variance_scale(folds, normaliser, window_s, seed,
                                                           keep=kept_streams)
    folds, offsets, windows = kept_streams[variance_scale]
    scores = np.concatenate([f['scores'] for f in folds])
    window_map = choose_label_map(folds[0]['lib'].labels, windows) if label_map else None
    kept = window_map['map'] if window_map and window_map['kept'] else None
    window_best = np.concatenate([v[np.arange(len(v)), kept.winner(v)] if kept is not None
                                  else v.max(axis=1) for v, _ in windows])
    seg_best = np.max(scores + offsets, axis=1)
    lags = {}
    base = window_spec(window_s)[0]
    for share in LAG_SHARES:                    # how far back a label change is cut
        figures = [segment_figures(run_stream(f['lib'], f['takes'], 'segment', offsets,
                                              -math.inf, window_s, seed,
                                              lag_s=share * base)) for f in folds]
        lags[share * base] = float(np.mean([g['segment_accuracy'] + g['take_accuracy']
                                            for g in figures]))
    continuous, continuous_best = choose_continuous(folds, offsets, window_s, seed, jobs=jobs)
    switching, switching_value = choose_switching(folds, offsets, window_s, seed, jobs=jobs)
    switching, switching_value = choose_min_segment(folds, offsets, switching, window_s, seed,
                                                    value=switching_value)
    switching, switching_value = choose_merge(folds, offsets, switching, window_s, seed,
                                              value=switching_value)
    return {'offsets': offsets, 'lag_s': max(lags, key=lags.get),
            'variance_scale': variance_scale, 'variance_scale_value': variance_value,
            'window_map': kept, 'window_map_figures': window_map and {
                k: v for k, v in window_map.items() if k != 'map'},
            'window_accuracy': window_share(windows),
            'continuous': continuous,
            'segment_switching': switching, 'segment_switching_value': switching_value,
            'threshold': {'segment': _threshold(seg_best), 'window': _threshold(window_best),
                          'continuous': _threshold(continuous_best)},
            'by_quantile': {q: {'segment': _threshold(seg_best, q),
                                'window': _threshold(window_best, q),
                                'continuous': _threshold(continuous_best, q)}
                            for q in QUANTILES},
            'crossfit_accuracy': crossfit_accuracy(folds, normaliser)}


def scaled_fold(fold, factor):
    """Return a heldout() fold whose library scales every variance by factor, rescored."""
    if factor == fold.get('variance_scale', 1.0):
        return fold
    lib = fold['lib'].with_variance_scale(factor)
    return {**fold, 'lib': lib, 'scores': take_scores(lib, fold['takes']),
            'variance_scale': factor}


def crossfit_accuracy(folds, normaliser):
    """Return the folds' mean take accuracy, each with offsets fitted on the other folds."""
    cross = []
    for i, f in enumerate(folds):
        others = [g for j, g in enumerate(folds) if j != i]
        if not others:
            continue
        o = fit_offsets(np.concatenate([g['scores'] for g in others]),
                        np.concatenate([g['truth'] for g in others]), normaliser)
        cross.append(_accuracy(f['scores'], f['truth'], o))
    return float(np.mean(cross)) if cross else math.nan


def window_scores(folds, offsets, window_s=2.0, seed=0):
    """Return each fold's counted window results as (scores (n, M), truth (n,)), no map."""
    return [counted_scores(run_stream(f['lib'], f['takes'], 'window', offsets, -math.inf,
                                      window_s, seed, label_map=False), f['lib'].labels)
            for f in folds]


def window_share(windows):
    """Return the folds' mean share of window results right (window_scores; their argmax)."""
    return float(np.mean([np.mean(np.argmax(v, axis=1) == t) for v, t in windows]))


def choose_variance_scale(folds, normaliser, window_s=2.0, seed=0, grid=None, keep=None):
    """
    Return (factor, {factor: {'take_accuracy', 'window_accuracy'}}): the best variance scale.

    Its figures are the ones run() ranks settings by, summed: the folds' take accuracy with
    offsets cross-fitted (crossfit_accuracy; with one fold, offsets fitted on it) and their
    share of window results right, the window streams calibrated by offsets fitted on every
    fold. grid: the factors tried (None: VARIANCE_GRID); ties keep the first (VARIANCE_GRID's
    1: the fitted variances). keep: a dict that receives, under the chosen factor, (the scaled
    folds, their offsets, their window_scores), so a caller calibrating at it streams nothing
    twice.
    """
    values, made = {}, {}
    for factor in VARIANCE_GRID if grid is None else grid:
        scaled = [scaled_fold(f, factor) for f in folds]
        scores = np.concatenate([f['scores'] for f in scaled])
        truth = np.concatenate([f['truth'] for f in scaled])
        offsets = fit_offsets(scores, truth, normaliser)
        take = (crossfit_accuracy(scaled, normaliser) if len(folds) > 1
                else _accuracy(scores, truth, offsets))
        windows = window_scores(scaled, offsets, window_s, seed)
        values[float(factor)] = {'take_accuracy': take, 'window_accuracy': window_share(windows)}
        if keep is not None:
            made[float(factor)] = (scaled, offsets, windows)
    sums = {k: sum(v.values()) for k, v in values.items()}
    best = next(k for k, v in sums.items() if v == max(sums.values()))
    if keep is not None:
        keep[best] = made[best]
    return best, values


def choose_label_map(labels, windows, penalties=MAP_PENALTIES):
    """
    Fit window mode's label map to held-out window results [(scores (n, M), truth (n,))].

    The penalty: the best mean accuracy over the folds of maps fitted on the other folds
    (ties keep the first of penalties); with one fold, the first. Returns {'map': the map
    fitted on every fold, 'penalty', 'crossfit_accuracy' (of that penalty, nan with one
    fold), 'unmapped_accuracy' (the argmax of the scores on the same folds), 'kept': whether
    the cross-fitted accuracy beats the unmapped one (the map is only used if it does)}.
    """
    scores = np.concatenate([v for v, _ in windows])
    truth = np.concatenate([t for _, t in windows])
    crossfit = {}
    if len(windows) > 1:
        for penalty in penalties:
            right = []
            for i, (v, t) in enumerate(windows):
                others = [w for j, w in enumerate(windows) if j != i]
                fitted = fit_label_map(labels, np.concatenate([w[0] for w in others]),
                                       np.concatenate([w[1] for w in others]), penalty)
                right.append(float(np.mean(fitted.winner(v) == t)))
            crossfit[penalty] = float(np.mean(right))
    penalty = max(crossfit, key=crossfit.get) if crossfit else penalties[0]
    unmapped = float(np.mean([np.mean(np.argmax(v, axis=1) == t) for v, t in windows]))
    return {'map': fit_label_map(labels, scores, truth, penalty), 'penalty': penalty,
            'crossfit_accuracy': crossfit.get(penalty, math.nan),
            'unmapped_accuracy': unmapped,
            'kept': bool(crossfit.get(penalty, -math.inf) > unmapped)}


def grid_points(grid=None):
    """
    Yield a switching filter's parameter dicts over a grid (CONTINUOUS_GRID), in its order.

    An end_switch at or below the switch hazard is skipped: it would make a motion's end
    harder to leave than its middle. A grid without 'end_switch': the state-independent one.
    """
    grid = CONTINUOUS_GRID if grid is None else grid
    for switch in grid['switch']:
        for scale in grid['scale']:
            for entry in grid['entry']:
                for end in grid.get('end_switch', (None,)):
                    if end is None or end > switch:
                        yield {'switch': switch, 'scale': scale, 'entry': entry,
                               'end_switch': end}


def grid_stream(lib, takes, mode, offsets, window_s, seed, params):
    """
    One grid point on one fold (a runner task): the figures a switching filter is chosen by.

    mode 'continuous': (share of results right, best calibrated scores of the counted
    results); 'switching' (segment mode's boundaries): segment accuracy plus take accuracy.
    """
    if mode == 'continuous':
        stream = run_stream(lib, takes, 'continuous', offsets, -math.inf, window_s, seed,
                            **params)
        return (window_figures(stream)['accuracy'],
                [score for _, _, score in counted_results(stream)])
    figures = segment_figures(run_stream(lib, takes, 'segment', offsets, -math.inf, window_s,
                                         seed, boundaries='switching', **params))
    return figures['segment_accuracy'] + figures['take_accuracy']


def _grid(folds, offsets, window_s, seed, grid, mode, jobs):
    """Return the grid points and {(point, fold): grid_stream(...)}, run on jobs processes."""
    from fhmm_ros.training.jobs import Runner, Task
    points = list(grid_points(grid))
    tasks = [Task((i, j), grid_stream, {'lib': f['lib'], 'takes': f['takes'], 'mode': mode,
                                        'offsets': offsets, 'window_s': window_s,
                                        'seed': seed, 'params': params})
             for i, params in enumerate(points) for j, f in enumerate(folds)]
    with Runner(jobs, progress=False) as runner:
        return points, runner.run(tasks, what=f'{mode} grid')


def choose_continuous(folds, offsets, window_s=2.0, seed=0, grid=None, jobs=1):
    """
    Pick continuous mode's parameters by the held-out folds' share of results right.

    Returns ({'switch', 'scale', 'entry', 'end_switch'}, best calibrated scores of the pick's
    counted results, pooled over folds: the unknown threshold's calibration data). Ties keep
    the first candidate of the grid (grid_points' order); jobs only says where streams run.
    """
    points, values = _grid(folds, offsets, window_s, seed, grid, 'continuous', jobs)
    best, best_accuracy, best_scores = None, -1.0, np.empty(0)
    for i, params in enumerate(points):
        accuracy = float(np.mean([values[i, j][0] for j in range(len(folds))]))
        if accuracy > best_accuracy:
            best, best_accuracy = params, accuracy
            best_scores = np.array([x for j in range(len(folds)) for x in values[i, j][1]])
    return best, best_scores


def choose_switching(folds, offsets, window_s=2.0, seed=0, grid=None, jobs=1):
    """
    Pick segment mode's switching-boundary parameters by the held-out folds' segment figures.

    Returns ({'switch', 'scale', 'entry', 'end_switch'}, its value): the best mean over the
    folds of segment accuracy plus take accuracy (as the label boundaries' lag is chosen; 0 to
    2); ties keep the first of the grid.
    """
    points, values = _grid(folds, offsets, window_s, seed, grid, 'switching', jobs)
    best, best_value = None, -1.0
    for i, params in enumerate(points):
        value = float(np.mean([values[i, j] for j in range(len(folds))]))
        if value > best_value:
            best, best_value = params, value
    return best, best_value


def _best_switching(folds, offsets, window_s, seed, candidates):
    """
    Return the best (switching parameters, figure) of candidates [(params, figure or None)].

    A candidate without a figure is streamed on every fold (grid_stream's segment plus take
    accuracy, averaged over the folds); ties keep the first.
    """
    best, best_value = None, -1.0
    for params, known in candidates:
        if known is None:
            known = np.mean([grid_stream(f['lib'], f['takes'], 'switching', offsets, window_s,
                                         seed, params) for f in folds])
        if float(known) > best_value:
            best, best_value = params, float(known)
    return best, best_value


def choose_min_segment(folds, offsets, switching, window_s=2.0, seed=0,
                       grid=MIN_SEGMENT_GRID, value=None):
    """
    Pick the switching boundaries' min_segment_s for the chosen filter on the held-out folds.

    Returns (switching with 'min_segment_s', its value): the best mean over the folds of
    segment accuracy plus take accuracy (grid_stream's figure, as choose_switching ranks);
    ties keep the first. value: the filter's own figure if known (choose_switching's), which
    is min_segment_s 0's, so that point is not streamed again.
    """
    return _best_switching(folds, offsets, window_s, seed, [
        ({**switching, 'min_segment_s': float(shortest)}, value if shortest == 0 else None)
        for shortest in grid])


def choose_merge(folds, offsets, switching, window_s=2.0, seed=0, grid=MERGE_GRID, value=None):
    """
    Pick the switching boundaries' merge_s and merge_nats for the chosen filter.

    Returns (switching with 'merge_s' and 'merge_nats', its value): the best mean over the
    folds of segment accuracy plus take accuracy, as choose_min_segment ranks; ties keep the
    first (off). value: the figure without merging if known (choose_min_segment's).
    """
    return _best_switching(folds, offsets, window_s, seed, [
        ({**switching, 'merge_s': float(merge_s), 'merge_nats': float(merge_nats)},
         value if merge_s == 0 else None) for merge_s, merge_nats in grid])


# -- one outer fold ---------------------------------------------------------------------------
def confusion(truth, predicted, labels):
    """Return {true label: {predicted label: count}} (predicted may be unknown)."""
    out = {}
    for t, p in zip(truth, predicted):
        row = out.setdefault(labels[t], {})
        row[p] = row.get(p, 0) + 1
    return out


def evaluate_outer(lib, test, calib, window_s=2.0, seed=0, leave_out=True):
    """Score the held-out performer's takes with a fold library and its calibration."""
    lib = lib.with_variance_scale(calib.get('variance_scale', 1.0))
    labels = lib.labels
    offsets, thr = calib['offsets'], calib['threshold']
    truth = np.array([labels.index(t[0]) for t in test])
    scores = take_scores(lib, test)
    calibrated = scores + offsets
    predicted = [labels[i] for i in np.argmax(calibrated, axis=1)]
    with_unknown = [p if calibrated[k].max() >= thr['segment'] else UNKNOWN
                    for k, p in enumerate(predicted)]
    out = {'takes': len(test), 'take_right': int(np.sum(np.argmax(calibrated, 1) == truth)),
           'take_right_raw': int(np.sum(np.argmax(scores, 1) == truth)),
           'false_unknown_takes': int(sum(p == UNKNOWN for p in with_unknown)),
           'per_class': {}, 'confusion': confusion(truth, predicted, labels)}
    for m, label in enumerate(labels):
        sel = truth == m
        out['per_class'][label] = [int(np.sum(np.argmax(calibrated[sel], 1) == m)),
                                   int(np.sum(sel))]
    label_map = calib.get('window_map') or False
    window = run_stream(lib, test, 'window', offsets, -math.inf, window_s, seed,
                        label_map=label_map)
    out['window'] = window_figures(window)
    if label_map:     # the same stream decided by the argmax of the scores
        out['window_unmapped'] = window_figures(run_stream(
            lib, test, 'window', offsets, -math.inf, window_s, seed, label_map=False))
    out['window_thresholded'] = window_figures(window, thr['window'])
    segment = run_stream(lib, test, 'segment', offsets, -math.inf, window_s, seed,
                         lag_s=calib['lag_s'])
    out['segment'] = segment_figures(segment)
    switching = calib.get('segment_switching') or calib.get('continuous') or CONTINUOUS_DEFAULTS
    out['segment_switching'] = segment_figures(run_stream(
        lib, test, 'segment', offsets, -math.inf, window_s, seed, boundaries='switching',
        **switching))
    out['segment_switching_parameters'] = dict(switching)
    params = calib.get('continuous') or CONTINUOUS_DEFAULTS
    continuous = run_stream(lib, test, 'continuous', offsets, -math.inf, window_s, seed,
                            **params)
    out['continuous'] = window_figures(continuous)
    out['continuous_thresholded'] = window_figures(continuous,
                                                   thr.get('continuous', -math.inf))
    out['continuous_segment'] = segment_figures(continuous)
    out['continuous_parameters'] = dict(params)
    best_take = calibrated.max(axis=1)
    best_window = np.array([score for _, _, score in counted_results(window)])
    out['tradeoff'] = {q: {'false_unknown_takes': float(np.mean(best_take < t['segment'])),
                           'false_unknown_window': float(np.mean(best_window < t['window']))}
                       for q, t in calib['by_quantile'].items()}
    if leave_out:
        out['leave_class_out'] = leave_class_out(lib, test, offsets, calib, window_s, seed)
        for q, t in calib['by_quantile'].items():
            lco = out['leave_class_out']
            out['tradeoff'][q]['false_label_takes'] = float(np.mean(
                np.array(lco['take_scores']) >= t['segment']))
            out['tradeoff'][q]['false_label_window'] = float(np.mean(
                np.array(lco['window_scores']) >= t['window']))
    return out


def leave_class_out(lib, test, offsets, calib, window_s=2.0, seed=0):
    """
    Motions outside the library: drop each class's model, present that class's takes.

    Returns counts of takes (segment threshold), window results (window threshold, from 1 s
    into each take, the class's takes streamed alone) and continuous results (its threshold,
    the same schedule) that got a label anyway.
    """
    from fhmm_ros.library import Library
    thr = calib['threshold']
    params = calib.get('continuous') or CONTINUOUS_DEFAULTS
    take_scores_out, window_scores_out, continuous_out = [], [], []
    for m, label in enumerate(lib.labels):
        keep = [i for i in range(len(lib)) if i != m]
        sub = Library([lib.models[i] for i in keep])
        outside = [t for t in test if t[0] == label]
        if not outside:
            continue
        s = take_scores(sub, outside) + offsets[keep]
        take_scores_out.extend(map(float, s.max(axis=1)))
        stream = run_stream(sub, outside, 'window', offsets[keep], -math.inf, window_s, seed)
        window_scores_out.extend(score for _, _, score in counted_results(stream))
        stream = run_stream(sub, outside, 'continuous', offsets[keep], -math.inf, window_s,
                            seed, **params)
        continuous_out.extend(score for _, _, score in counted_results(stream))
    return {'takes': len(take_scores_out),
            'takes_labelled': int(np.sum(np.array(take_scores_out) >= thr['segment'])),
            'window_results': len(window_scores_out),
            'window_labelled': int(np.sum(np.array(window_scores_out) >= thr['window'])),
            'continuous_results': len(continuous_out),
            'continuous_labelled': int(np.sum(np.array(continuous_out) >= thr.get(
                'continuous', -math.inf))),
            'take_scores': take_scores_out, 'window_scores': window_scores_out}


# -- the whole protocol -----------------------------------------------------------------------
def run(takes, candidates, normalisers=('none',), windows=(2.0,), cache='/tmp/lopo_cache',
        jobs=1, seed=0, progress=None, label_map=False):
    """
    Nested LOPO over candidates x normalisers x window lengths; return every figure.

    For each outer fold (test performer), every (settings, normaliser, window_s) is evaluated
    on the outer test takes (reported for all), and the inner LOPO on the training performers
    alone picks one (by cross-fitted inner take accuracy, then inner window accuracy): the
    fold's 'nested_choice', whose outer result is the honest figure. The overall 'choice' is
    the one with the best inner figures summed over the outer folds (it never looks at a
    fold's test takes either). label_map: window mode may decide by a label map fitted on
    the inner folds' windows (calibrate); its results are keyed '... / label map'.
    """
    say = progress or (lambda text: None)
    who = performers(takes)
    report = {'performers': who, 'seed': seed, 'folds': {}, 'windows': list(windows),
              'candidates': [c.record() for c in candidates], 'normalisers': list(normalisers),
              'unknown_quantile': UNKNOWN_QUANTILE, 'from_s': FROM_S,
              'publish_rate_hz': PUBLISH_RATE_HZ, 'label_map': bool(label_map)}
    inner_rank = {}
    for p in who:
        train_all = [t for t in takes if t[2] != p]
        test_all = [t for t in takes if t[2] == p]
        fold = report['folds'][p] = {'train': performers(train_all), 'results': {}}
        for settings in candidates:
            say(f'fold {p}: {settings.name}: training (or cache)')
            train, test = with_channels(train_all, settings), with_channels(test_all, settings)
            inner = heldout(train, settings, cache, jobs, seed=seed)
            lib = fold_library(train, settings, cache, jobs)
            for norm in normalisers:
                for window_s in windows:
                    key = f'{settings.name} / {norm} / window {window_name(window_s)} s' + (
                        ' / label map' if label_map else '')
                    say(f'fold {p}: {key}: scoring')
                    calib = calibrate(inner, norm, window_s, seed, jobs, label_map)
                    inner_window = calib['window_accuracy']     # the scores' argmax
                    result = evaluate_outer(lib, test, calib, window_s, seed)
                    result['inner'] = {'take_accuracy': calib['crossfit_accuracy'],
                                       'window_accuracy': inner_window}
                    # recorded beside the choice rule's figures, not summed into them
                    result['inner_switching'] = calib['segment_switching_value']
                    result['label_map'] = bool(label_map)
                    result['window_map'] = calib['window_map_figures']
                    result['threshold'] = calib['threshold']
                    result['lag_s'] = calib['lag_s']
                    result['variance_scale'] = calib['variance_scale']
                    result['inner_variance_scale'] = calib['variance_scale_value']
                    result['offsets'] = dict(zip(lib.labels, map(float, calib['offsets'])))
                    result['settings'] = settings.record()
                    result['normaliser'], result['window_s'] = norm, window_s
                    fold['results'][key] = result
                    rank = inner_rank.setdefault(key, [0.0, 0.0])
                    rank[0] += calib['crossfit_accuracy']
                    rank[1] += inner_window
        fold['nested_choice'] = max(fold['results'], key=lambda k: sum(
            fold['results'][k]['inner'].values()))
    report['choice'] = max(inner_rank, key=lambda k: sum(inner_rank[k]))
    return report


def screen(takes, candidates, windows=(2.0,), cache='/tmp/lopo_cache', jobs=1, seed=0,
           progress=None):
    """
    Return the choice rule's figures alone (no offsets, calibration or grids): a first look.

    Per outer fold and candidate (normaliser none): the inner folds' take and window
    accuracy exactly as run() ranks by (at the variance scale the inner folds choose), and
    the outer fold's whole takes and window results at that scale (argmax of the scores,
    nothing thresholded), from the same cached fold libraries. The window streams are the
    only ones run, so this costs a small part of run(). Returns
    {'folds': {p: {key: {'inner': {...}, 'take_right', 'takes', 'window'}}},
    'inner_sums': {key: summed inner figures}, 'choice': the key run() would choose}.
    """
    say = progress or (lambda text: None)
    report = {'performers': performers(takes), 'screen': True, 'folds': {}, 'inner_sums': {}}
    for p in report['performers']:
        train_all = [t for t in takes if t[2] != p]
        test_all = [t for t in takes if t[2] == p]
        fold = report['folds'][p] = {}
        for settings in candidates:
            say(f'fold {p}: {settings.name}: training (or cache)')
            train, test = with_channels(train_all, settings), with_channels(test_all, settings)
            inner = heldout(train, settings, cache, jobs, seed=seed)
            trained = fold_library(train, settings, cache, jobs)
            truth = np.array([trained.labels.index(t[0]) for t in test])
            zeros = np.zeros(len(trained.labels))
            for window_s in windows:
                key = f'{settings.name} / none / window {window_name(window_s)} s'
                say(f'fold {p}: {key}: screening')
                factor, values = choose_variance_scale(inner, 'none', window_s, seed)
                figures = values[factor]
                lib = trained.with_variance_scale(factor)
                right = int(np.sum(np.argmax(take_scores(lib, test), axis=1) == truth))
                outer = run_stream(lib, test, 'window', zeros, -math.inf, window_s, seed,
                                   label_map=False)
                fold[key] = {'inner': figures, 'take_right': right, 'takes': len(test),
                             'window': window_figures(outer), 'variance_scale': factor}
                report['inner_sums'][key] = report['inner_sums'].get(key, 0.0) + sum(
                    figures.values())
    report['choice'] = max(report['inner_sums'], key=report['inner_sums'].get)
    return report


def screen_markdown(report):
    """Return a screen() report as a markdown table, best inner sum first."""
    rows = ['| setting / normaliser / window | inner take + window (summed over folds) | '
            'variance scale per fold | whole takes right | window results right |',
            '|---|---|---|---|---|']
    for key in sorted(report['inner_sums'], key=report['inner_sums'].get, reverse=True):
        folds = [f[key] for f in report['folds'].values()]
        right, n = sum(f['take_right'] for f in folds), sum(f['takes'] for f in folds)
        w_right = sum(f['window']['right'] for f in folds)
        w_n = sum(f['window']['results'] for f in folds)
        mark = ' (chosen)' if key == report['choice'] else ''
        scales = ', '.join(f'{f.get("variance_scale", 1.0):g}' for f in folds)
        rows.append(f'| {key}{mark} | {report["inner_sums"][key]:.3f} | {scales} | {right}/{n} '
                    f'({right / max(n, 1):.1%}) | {w_right / max(w_n, 1):.1%} |')
    return '\n'.join(rows) + '\n'


def merge(reports):
    """
    Merge reports of runs over the same folds (other candidates); re-pick the choices.

    The nested and overall choices are made again over every candidate, by the same inner
    figures run() uses, so splitting candidates over runs changes nothing.
    """
    merged = {**reports[0], 'folds': {}, 'candidates': [], 'windows': [], 'normalisers': []}
    for r in reports:
        if r['performers'] != reports[0]['performers']:
            raise ValueError('reports over different performers cannot be merged')
        for key in ('candidates', 'windows', 'normalisers'):
            merged[key] += [x for x in r[key] if x not in merged[key]]
        for p, f in r['folds'].items():
            into = merged['folds'].setdefault(p, {'train': f['train'], 'results': {}})
            into['results'].update(f['results'])
    rank = {}
    for f in merged['folds'].values():
        f['nested_choice'] = max(f['results'], key=lambda k: sum(
            f['results'][k]['inner'].values()))
        for k, r in f['results'].items():
            rank[k] = rank.get(k, 0.0) + sum(r['inner'].values())
    merged['choice'] = max(rank, key=rank.get)
    merged['stale_cache_reused'] = sum(r.get('stale_cache_reused', 0) for r in reports)
    merged.pop('summaries', None)
    return merged


def default_calibration(takes, settings, normaliser, cache, jobs=1, window_s=2.0, seed=0,
                        label_map=False):
    """
    Return the calibration record of a library trained on every performer (outer folds).

    label_map: also fit window mode's label map on the folds' held-out windows; the record
    holds it ('window_map') only if it beats the scores' argmax cross-fitted over the folds,
    and its figures either way ('window_map_figures').
    """
    takes = with_channels(takes, settings)
    folds = heldout(takes, settings, cache, jobs, window_s, seed)
    calib = calibrate(folds, normaliser, window_s, seed, jobs, label_map)
    labels = folds[0]['lib'].labels
    extra = {}
    if settings.tilt is not None:          # streams without the tilt: the joints alone
        extra[WITHOUT_TILT] = calibration_without_tilt(folds, normaliser, window_s, seed, jobs)
    if calib['window_map'] is not None:
        extra['window_map'] = calib['window_map'].record()
    if calib['window_map_figures'] is not None:
        extra['window_map_figures'] = calib['window_map_figures']
    return {**extra, **calibration_values(calib, labels),
            'normaliser': normaliser, 'window_s': window_spec(window_s)[0],
            'window_scales': list(window_spec(window_s)[1]),
            'unknown_quantile': UNKNOWN_QUANTILE,
            'chosen_by': 'leave-one-performer-out (fhmm_ros.experiments.lopo); offsets and '
            'thresholds from the held-out scores of the folds trained on all but one '
            'performer',
            'train_arguments': settings.train_arguments(),
            **({} if settings.unscored is None else {UNSCORED: list(settings.unscored)}),
            **({} if settings.either_side is None
               else {EITHER_SIDE: list(settings.either_side)})}


def joints_alone(fold):
    """Return a heldout() fold scored on the joints alone: its library's marginal, no tilt."""
    lib = fold['lib'].without_tilt()
    takes = with_channels(fold['takes'], Settings())
    return {**fold, 'lib': lib, 'takes': takes, 'scores': take_scores(lib, takes)}


def calibration_without_tilt(folds, normaliser, window_s=2.0, seed=0, jobs=1):
    """
    Return the calibration of a tilt library's joints alone, from the same folds' libraries.

    A stream without the tilt channels is scored by the library's marginal (Library.
    for_channels), whose scores differ from the full models'; its offsets, thresholds, cut
    lag and switching parameters come from the folds' held-out takes scored that way. Stored
    in the 'recognition' record under WITHOUT_TILT; Library.marginal applies it.
    """
    calib = calibrate([joints_alone(f) for f in folds], normaliser, window_s, seed, jobs)
    return calibration_values(calib, folds[0]['lib'].labels)


def calibration_values(calib, labels):
    """Return the recognition record's calibrated values of a calibrate() result."""
    return {'offsets': dict(zip(labels, map(float, calib['offsets']))),
            VARIANCE_SCALE: float(calib['variance_scale']),
            'threshold': {k: float(v) for k, v in calib['threshold'].items()},
            'lag_s': calib['lag_s'], 'continuous': calib['continuous'],
            'segment_switching': calib['segment_switching']}


def check_trained_as(lib, settings):
    """Raise ValueError unless every model of the loaded library was trained with settings."""
    for m in lib:
        shape = (m.kind, m.chains, m.states, m.provenance.get('states_per_s'))
        states_ok = (m.states == settings.states if settings.states_per_s is None
                     else m.states >= settings.states)     # long motions may have more
        if not states_ok or shape[:2] + shape[3:] != (settings.kind, settings.chains,
                                                      settings.states_per_s):
            raise ValueError(f'{lib.path}: model {m.label!r} is {shape} (kind, chains, '
                             f'states, states per second), not the calibrated {settings.name}')
        relative = m.provenance.get('min_covar_relative')
        floor = m.provenance.get('min_covar')
        if relative is None:       # one floor for every feature, as given
            floor_ok = settings.floor_relative is None and floor == settings.min_covar
        else:                      # floors per feature, none below the given bound
            floor_ok = (relative == settings.floor_relative and (
                settings.min_covar is None or min(floor) >= settings.min_covar))
        if not floor_ok:
            had = floor if relative is None else f'{relative:g} x each feature variance'
            raise ValueError(f'{lib.path}: model {m.label!r} has variance floor {had}, not '
                             f'the calibrated {settings.name}')
        recentred = 'recentred_by' in m.provenance
        if recentred != bool(settings.recentre):
            state = 'recentred' if recentred else 'not recentred'
            raise ValueError(f'{lib.path}: model {m.label!r} is {state} (training.recentre), '
                             f'unlike the calibrated {settings.name}')
        init = m.provenance.get('init', 'random')
        if init != settings.init:
            raise ValueError(f'{lib.path}: model {m.label!r} started EM {init} (init), unlike '
                             f'the calibrated {settings.name}')
        speeds = m.provenance.get('speeds')
        if (None if speeds is None else tempo_speeds(speeds)) != settings.speeds:
            raise ValueError(f'{lib.path}: model {m.label!r} was trained at speeds {speeds} '
                             f'(tempo), unlike the calibrated {settings.name}')
        mirrored = bool(m.provenance.get('mirrored'))
        if mirrored != (settings.mirror is not None and m.label in settings.mirror):
            state = 'was' if mirrored else 'was not'
            raise ValueError(f'{lib.path}: model {m.label!r} {state} trained on mirrored takes '
                             f'(training.mirror), unlike the calibrated {settings.name}')
        if m.features != settings.features or lib.observes_tilt != (settings.tilt is not None):
            raise ValueError(f'{lib.path}: model {m.label!r} observes '
                             f'{m.features.describe()} (body tilt: {lib.observes_tilt}), '
                             f'unlike the calibrated {settings.name}')
        if m.emission != settings.emission:     # the calibration scored frames that way
            raise ValueError(f'{lib.path}: model {m.label!r} scores frames by '
                             f'{m.emission.describe()}, unlike the calibrated {settings.name} '
                             f'({settings.emission.describe()}; train --emission-dof)')


def write_calibration(folder, takes, settings, normaliser='none', window_s=2.0,
                      cache='/tmp/lopo_cache', jobs=1, seed=0, lopo_figures=None,
                      label_map=False):
    """
    Write the 'recognition' record into the library at folder; return the record.

    The library must hold one model per label of takes, trained with settings on all of them
    (e.g. by build_default_library). Only its index is rewritten (add_models with no model).
    """
    from fhmm_ros.library import add_models, load_library
    from fhmm_ros.core.engine import RECORD
    lib = load_library(folder)
    check_trained_as(lib, settings)
    record = default_calibration(takes, settings, normaliser, cache, jobs, window_s, seed,
                                 label_map)
    if lopo_figures is not None:
        record['lopo'] = lopo_figures
    if sorted(lib.labels) != sorted(record['offsets']):
        raise ValueError(f'{folder}: labels {lib.labels} differ from the calibrated ones '
                         f'{sorted(record["offsets"])}')
    add_models(folder, [], records={RECORD: record})
    return record


# -- summaries --------------------------------------------------------------------------------
def describe_switching(params):
    """Return a switching filter's parameters as text (end_switch when it is set)."""
    text = f'switch {params["switch"]:g}, scale {params["scale"]:g}, entry {params["entry"]}'
    return (text + (f', end switch {params["end_switch"]:g}'
                    if params.get('end_switch') is not None else '')
            + (f', segments from {params["min_segment_s"]:g} s'
               if params.get('min_segment_s') else '')
            + (f', merged under {params["merge_s"]:g} s within {params["merge_nats"]:g} nats'
               if params.get('merge_s') else ''))


def summary(results):
    """Pool one setting's outer results over folds into the headline figures."""
    takes = sum(r['takes'] for r in results)
    right = sum(r['take_right'] for r in results)
    per_class = {}
    for r in results:
        for label, (ok, n) in r['per_class'].items():
            c = per_class.setdefault(label, [0, 0])
            c[0] += ok
            c[1] += n
    pooled = {}
    for key in ('window', 'window_thresholded'):
        n = sum(r[key]['results'] for r in results)
        pooled[key] = sum(r[key]['right'] for r in results) / max(n, 1)
    # the same streams decided by the argmax of the scores (reports with a label map)
    unmapped = [r.get('window_unmapped', r['window']) for r in results]
    pooled['window_unmapped'] = sum(u['right'] for u in unmapped) / max(
        sum(u['results'] for u in unmapped), 1)
    win_unknown = sum(r['window_thresholded']['unknown'] for r in results) / max(
        sum(r['window_thresholded']['results'] for r in results), 1)
    seg = [r['segment'] for r in results]
    cont = continuous_summary(results)
    lco = [r['leave_class_out'] for r in results if 'leave_class_out' in r]
    tradeoff = {q: {k: float(np.mean([r['tradeoff'][q][k] for r in results]))
                    for k in results[0]['tradeoff'][q]} for q in results[0]['tradeoff']}
    return {
        'tradeoff': tradeoff,
        'take_accuracy': right / max(takes, 1), 'takes': takes, 'take_right': right,
        'take_accuracy_raw': sum(r['take_right_raw'] for r in results) / max(takes, 1),
        'per_class': {k: v[0] / max(v[1], 1) for k, v in per_class.items()},
        'worst_class': min(per_class, key=lambda k: per_class[k][0] / max(per_class[k][1], 1)),
        'window_accuracy': pooled['window'],
        'window_accuracy_thresholded': pooled['window_thresholded'],
        'window_accuracy_unmapped': pooled['window_unmapped'],
        'window_false_unknown': win_unknown,
        **pooled_segments(seg, ''),
        'segment_time_accuracy': float(np.mean([s['time_accuracy'] for s in seg])),
        'true_boundaries': sum(s['true_boundaries'] for s in seg),
        'boundary_within_0.5s': float(np.mean([s['boundary_within_0.5s'] for s in seg])),
        **cont, **switching_summary(results),
        'false_unknown_takes': sum(r['false_unknown_takes'] for r in results) / max(takes, 1),
        'false_label_takes': sum(x['takes_labelled'] for x in lco) / max(
            sum(x['takes'] for x in lco), 1) if lco else math.nan,
        'false_label_window': sum(x['window_labelled'] for x in lco) / max(
            sum(x['window_results'] for x in lco), 1) if lco else math.nan,
    }


def continuous_summary(results):
    """Pool continuous mode's figures over folds (NaN for reports that predate it)."""
    if not all('continuous' in r for r in results):
        return {k: math.nan for k in ('continuous_accuracy', 'continuous_accuracy_thresholded',
                                      'continuous_segment_accuracy',
                                      'continuous_segment_take_accuracy',
                                      'continuous_boundary_error_median_s',
                                      'continuous_false_unknown', 'continuous_false_label')} | {
            'continuous_segments': 0}
    n = sum(r['continuous']['results'] for r in results)
    seg = [r['continuous_segment'] for r in results]
    lco = [r['leave_class_out'] for r in results if 'continuous_results' in r.get(
        'leave_class_out', {})]
    return {
        'continuous_false_unknown': sum(r['continuous_thresholded']['unknown']
                                        for r in results) / max(n, 1),
        'continuous_false_label': sum(x['continuous_labelled'] for x in lco) / max(
            sum(x['continuous_results'] for x in lco), 1) if lco else math.nan,
        'continuous_accuracy': sum(r['continuous']['right'] for r in results) / max(n, 1),
        'continuous_accuracy_thresholded': sum(r['continuous_thresholded']['right']
                                               for r in results) / max(n, 1),
        **pooled_segments(seg, 'continuous_'),
    }


def pooled_segments(seg, prefix):
    """Pool segment_figures of folds: accuracy, count, take accuracy, median boundary error."""
    return {
        f'{prefix}segment_accuracy': sum(s['segments_right'] for s in seg) / max(
            sum(s['segments'] for s in seg), 1),
        f'{prefix}segments': sum(s['segments'] for s in seg),
        f'{prefix}segment_take_accuracy': sum(s['takes_right'] for s in seg) / max(
            sum(s['takes'] for s in seg), 1),
        f'{prefix}boundary_error_median_s': float(np.median(
            [s['boundary_error_median_s'] for s in seg])),
    }


def switching_summary(results):
    """Pool segment mode's switching-boundary figures over folds (NaN for older reports)."""
    if not all('segment_switching' in r for r in results):
        return {'switching_segment_accuracy': math.nan, 'switching_segments': 0,
                'switching_segment_take_accuracy': math.nan,
                'switching_boundary_error_median_s': math.nan}
    return pooled_segments([r['segment_switching'] for r in results], 'switching_')


def summaries(report):
    """Return {setting key: summary over folds} plus 'nested' (each fold's own pick)."""
    keys = list(next(iter(report['folds'].values()))['results'])
    out = {k: summary([f['results'][k] for f in report['folds'].values()]) for k in keys}
    out['nested'] = summary([f['results'][f['nested_choice']]
                             for f in report['folds'].values()])
    return out


def segment_choice(report):
    """
    Return segment mode's own pick: the candidates ranked by the inner switching figure.

    The choice rule ranks candidates by whole takes and window results; segment mode's
    switching boundaries have their own inner figure (segment plus take accuracy of the
    inner folds' best switching parameters, `inner_switching`). This is what ranking by it
    would pick: {'sums': {key: summed over the outer folds}, 'choice': the best key,
    'nested': each fold's pick by its own inner figure, 'figures': the pooled held-out
    switching segment figures of the nested picks}; None if a result lacks the figure.
    """
    folds = report['folds'].values()
    if not all('inner_switching' in r for f in folds for r in f['results'].values()):
        return None
    sums = {}
    for f in folds:
        for k, r in f['results'].items():
            sums[k] = sums.get(k, 0.0) + r['inner_switching']
    nested = {p: max(f['results'], key=lambda k: f['results'][k]['inner_switching'])
              for p, f in report['folds'].items()}
    pooled = switching_summary([f['results'][nested[p]] for p, f in report['folds'].items()])
    return {'sums': sums, 'choice': max(sums, key=sums.get), 'nested': nested,
            'figures': pooled}


def markdown(report):
    """Render the report's figures as Markdown tables."""
    s = summaries(report)
    pct = '{:.1%}'.format
    lines = ['| setting (train / normaliser / window) | take | worst class | window | '
             'window, no label map | window, unknown on | segment (auto) | segment takes | '
             'boundary median s | '
             'segment (switching) | switching takes | switching boundary median s | '
             'continuous | continuous, unknown on | continuous segments | continuous '
             'segment takes | continuous boundary median s | '
             'false unknown (takes / window) | false label (takes / window) |',
             '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|']
    for key, v in s.items():
        name = '**nested: each fold picks by inner LOPO**' if key == 'nested' else key
        if key == report['choice']:
            name += ' (chosen)'
        lines.append(
            f"| {name} | {pct(v['take_accuracy'])} ({v['take_right']}/{v['takes']}) | "
            f"{v['worst_class']} {pct(v['per_class'][v['worst_class']])} | "
            f"{pct(v['window_accuracy'])} | {pct(v['window_accuracy_unmapped'])} | "
            f"{pct(v['window_accuracy_thresholded'])} | "
            f"{pct(v['segment_accuracy'])} ({v['segments']} segments) | "
            f"{pct(v['segment_take_accuracy'])} | {v['boundary_error_median_s']:.2f} | "
            f"{pct(v['switching_segment_accuracy'])} ({v['switching_segments']} segments) | "
            f"{pct(v['switching_segment_take_accuracy'])} | "
            f"{v['switching_boundary_error_median_s']:.2f} | "
            f"{pct(v['continuous_accuracy'])} | {pct(v['continuous_accuracy_thresholded'])} | "
            f"{pct(v['continuous_segment_accuracy'])} ({v['continuous_segments']} segments) | "
            f"{pct(v['continuous_segment_take_accuracy'])} | "
            f"{v['continuous_boundary_error_median_s']:.2f} | "
            f"{pct(v['false_unknown_takes'])} / {pct(v['window_false_unknown'])} | "
            f"{pct(v['false_label_takes'])} / {pct(v['false_label_window'])} |")
    lines += ['', f"Unknown threshold trade-off ({report['choice']}; thresholds from the inner "
              'held-out quantile q of the best calibrated score; false label: a class left out '
              'of the library, its takes presented; mean of folds):', '',
              '| q | false unknown, takes | false unknown, window | false label, takes | '
              'false label, window |', '|---|---|---|---|---|']
    for q, v in s[report['choice']]['tradeoff'].items():
        lines.append(f"| {q} | {pct(v['false_unknown_takes'])} | "
                     f"{pct(v['false_unknown_window'])} | {pct(v.get('false_label_takes'))} | "
                     f"{pct(v.get('false_label_window'))} |")
    lines.append('')
    if report.get('stale_cache_reused'):
        lines.append(f"{report['stale_cache_reused']} fold libraries were trained by other "
                     'code than this run (reused with --reuse-stale-cache).')
        lines.append('')
    lines.append('Nested picks: ' + '; '.join(f'{p}: {f["nested_choice"]}'
                                              for p, f in report['folds'].items()))
    scales = [f['results'][f['nested_choice']].get('variance_scale')
              for f in report['folds'].values()]
    if all(x is not None for x in scales):
        lines.append('')
        lines.append('Variance scale (inner folds): ' + '; '.join(
            f'{p}: {x:g}' for p, x in zip(report['folds'], scales)))
    picks = [f['results'][f['nested_choice']].get('continuous_parameters')
             for f in report['folds'].values()]
    if all(picks):
        lines.append('')
        lines.append('Continuous parameters (inner folds): ' + '; '.join(
            f'{p}: {describe_switching(c)}' for p, c in zip(report['folds'], picks)))
        picks = [f['results'][f['nested_choice']].get('segment_switching_parameters')
                 for f in report['folds'].values()]
        if all(picks):
            lines.append('Segment mode, switching boundaries (inner folds): ' + '; '.join(
                f'{p}: {describe_switching(c)}' for p, c in zip(report['folds'], picks)))
        v = s['nested']
        lines.append(f'Continuous unknown (nested): false unknown '
                     f"{pct(v['continuous_false_unknown'])} of library results, false label "
                     f"{pct(v['continuous_false_label'])} of results on a left-out class.")
    seg = segment_choice(report)
    if seg is not None and len(seg['sums']) > 1:
        v = seg['figures']
        lines += ['', 'Segment mode ranked by its own inner figure (switching boundaries: '
                  'segment + take accuracy, summed over the outer folds): ' + '; '.join(
                      f'{k}{" (its pick)" if k == seg["choice"] else ""}: {x:.3f}'
                      for k, x in sorted(seg['sums'].items(), key=lambda kv: -kv[1]))
                  + '. Each fold picking so: switching segments '
                  f"{pct(v['switching_segment_accuracy'])} of {v['switching_segments']} "
                  f"({pct(v['switching_segment_take_accuracy'])} of takes)."]
    return '\n'.join(lines) + '\n'
