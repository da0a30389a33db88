"""
A library at run time: labelled models sharing one joint order and rate, and their scores.

Nothing here reads or writes files (fhmm_ros.library.storage does); the recognizer and
classify use Library.columns, log_likelihoods and classify.
"""
from dataclasses import dataclass, field, replace
import math
import pathlib

from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.durations import stored_or_final_end_weights
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.marginal import marginal
from fhmm_ros.core.reflection import either_side, either_side_end_states
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import is_tilt, joint_channels, tilt_columns, WITHOUT_TILT
from fhmm_ros.core.widths import check_factor, scaled_variances
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.mocap.robot import load_robot
from fhmm_ros.mocap.sides import mirror_plan, SideError
import numpy as np

RECOGNITION = 'recognition'    # the index record of the recognizer's calibration (core.engine)
UNSCORED = 'unscored'          # in it: joints recognition leaves out (recognition_view)
VARIANCE_SCALE = 'variance_scale'   # in it: the factor recognition scales variances by
SCALED = 'variances_scaled_by'      # records of a view whose variances are scaled (not saved)
EITHER_SIDE = 'either_side'    # in it: labels recognised led with either side (with_either_side)
BRANCHED = 'either_side_of'    # records of a view whose models of these labels have two sides
NO_CLASS = 'none'              # recognising_either_side(['none']): no class either side


@dataclass(frozen=True, eq=False)
class MotionModel:
    """One labelled motion model with the joint order, rate and history it was trained with."""

    label: str
    model: object                      # a fitted FactorialHMM or GaussianHMM
    joint_names: tuple
    rate_hz: float
    provenance: dict = field(default_factory=dict)
    licence: str = 'unspecified'
    file: str = None                   # the .npz it was loaded from, if any
    features: FeatureMap = FeatureMap()   # what the model observes (default: the positions)
    emission: Emission = Emission()       # how recognition scores a frame (default: Gaussian)

    def observations(self, X):
        """Return what the model observes of (T, J) positions in joint_names order."""
        return self.features.transform(X, self.rate_hz, tilt_columns(self.joint_names))

    def score(self, Y):
        """Return log P(Y | model) of observations Y (T, F), frames scored by `emission`."""
        return self.emission.score(self.model, Y)

    @property
    def kind(self):
        """Return 'fhmm' or 'hmm'."""
        return 'fhmm' if isinstance(self.model, FactorialHMM) else 'hmm'

    @property
    def chains(self):
        """Return how many Markov chains the model has: 1 for an HMM."""
        return int(self.model.n_chains) if self.kind == 'fhmm' else 1

    @property
    def states(self):
        """Return the number of states per chain."""
        return int(self.model.n_states)

    @property
    def topology(self):
        """Return the transition topology: left-to-right or ergodic."""
        return self.model.topology


class Library:
    """An ordered set of motion models sharing one joint order and one frame rate."""

    def __init__(self, models, path=None, attribution=None, records=None):
        models = list(models)
        if not models:
            raise LibraryError(path or '<library>', 'models', 'a library needs at least one model')
        labels = [m.label for m in models]
        duplicates = sorted({x for x in labels if labels.count(x) > 1})
        if duplicates:
            raise LibraryError(path or '<library>', 'label', f'duplicate labels {duplicates}')
        first = models[0]
        for m in models[1:]:
            if tuple(m.joint_names) != tuple(first.joint_names):
                raise LibraryError(m.file or path or '<library>', 'joint_names',
                                   f'model {m.label!r} lists joints differing from '
                                   f'{first.label!r}; all models must share one joint order')
            if not math.isclose(m.rate_hz, first.rate_hz, rel_tol=1e-9):
                raise LibraryError(m.file or path or '<library>', 'rate_hz',
                                   f'model {m.label!r} is at {m.rate_hz} Hz, '
                                   f'{first.label!r} at {first.rate_hz} Hz')
            if m.features != first.features:
                raise LibraryError(m.file or path or '<library>', 'features',
                                   f'model {m.label!r} observes {m.features.describe()}, '
                                   f'{first.label!r} {first.features.describe()}; all models '
                                   'must observe the same features')
            if m.emission != first.emission:
                raise LibraryError(m.file or path or '<library>', 'emission',
                                   f'model {m.label!r} scores frames by '
                                   f'{m.emission.describe()}, {first.label!r} by '
                                   f'{first.emission.describe()}; all models must share one')
        self.models = models
        self.path = None if path is None else pathlib.Path(path)
        self.attribution = attribution
        self.records = dict(records or {})   # extra top-level index entries, verbatim

    @property
    def labels(self):
        """Return the model labels in library order."""
        return [m.label for m in self.models]

    @property
    def joint_names(self):
        """Return the joint order every model expects its observations in."""
        return tuple(self.models[0].joint_names)

    @property
    def rate_hz(self):
        """Return the frame rate the models were trained at."""
        return float(self.models[0].rate_hz)

    @property
    def features(self):
        """Return the FeatureMap every model observes its joint positions through."""
        return self.models[0].features

    @property
    def emission(self):
        """Return how every model's frames are scored in recognition (scoring.Emission)."""
        return self.models[0].emission

    def scored_by(self, emission):
        """Return this library with every model's frames scored by `emission` (not saved)."""
        return Library([replace(m, emission=emission) for m in self.models], path=self.path,
                       attribution=self.attribution, records=self.records)

    def observations(self, X):
        """Return what the models observe of (T, J) positions in the library's joint order."""
        return self.features.transform(X, self.rate_hz, tilt_columns(self.joint_names))

    @property
    def observes_tilt(self):
        """Tell whether the models observe the body tilt channels (core.tilt) beside joints."""
        return any(is_tilt(n) for n in self.joint_names)

    @property
    def joints(self):
        """Return the channel names that are joints: every one but the tilt channels."""
        return joint_channels(self.joint_names)

    def marginal(self, channels):
        """
        Return this library observing only `channels`, the others integrated out (exactly).

        channels: names out of joint_names, kept in the library's order (e.g. lib.joints to
        score or generate joints alone with a library that also observes the tilt). Each
        model is core.marginal's; provenance and records are kept, and the records name the
        channels left out under 'marginal_of' (not saved: a view for scoring and generation).
        When only tilt channels are left out, the recognition record's calibration of the
        joints alone (its WITHOUT_TILT part, if any) replaces the full models' one.
        """
        wanted = set(channels)
        unknown = sorted(wanted - set(self.joint_names))
        if unknown:
            raise KeyError(f'the library has no channels {unknown}')
        if wanted == set(self.joint_names):
            return self
        keep = [i for i, n in enumerate(self.joint_names) if n in wanted]
        names = tuple(self.joint_names[i] for i in keep)
        J = len(self.joint_names)
        columns = keep if self.features.identity else keep + [J + i for i in keep]
        models = [replace(m, model=marginal(m.model, columns), joint_names=names)
                  for m in self.models]
        records = dict(self.records)
        dropped = [n for n in self.joint_names if n not in wanted]
        records['marginal_of'] = list(self.records.get('marginal_of') or ()) + dropped
        calibration = dict(records.get(RECOGNITION) or {})
        alone = calibration.pop(WITHOUT_TILT, None)
        if alone is not None and all(is_tilt(n) for n in dropped):
            records[RECOGNITION] = {**calibration, **alone}     # calibrated on the joints
        elif alone is not None:
            records[RECOGNITION] = calibration
        view = Library(models, path=self.path, attribution=self.attribution, records=records)
        if SCALED in self.records:        # a recognition view: widths as its record now says
            return view.with_variance_scale(view.recorded_variance_scale())
        return view

    def without_tilt(self):
        """Return the library scoring the joints alone: marginal(joints); itself without tilt."""
        return self.marginal(self.joints)

    def recognition_view(self):
        """
        Return the library as recognition scores it: its record's either-side and unscored.

        A library whose recognition record lists labels under EITHER_SIDE has those models
        scored led with either side (with_either_side). One listing joints under UNSCORED
        (chosen by LOPO: joints that tell performers apart more than motions) is scored by
        its models' exact marginal over the other channels; that record, calibrated on the
        view, is kept whole (its joints-alone part included). Its VARIANCE_SCALE, if any
        (chosen by LOPO), scales every variance (with_variance_scale); a marginal of the view
        (a stream without the tilt) takes the scale of the record it gets. Generation uses
        the library itself. Without any of them, or when all are applied already: the
        library itself.
        """
        record = self.records.get(RECOGNITION) or {}
        listed = self._listed(record, UNSCORED, 'joint names')
        sided = self._listed(record, EITHER_SIDE, 'model labels')
        base = self.with_either_side(sided, field=f'{RECOGNITION}.{EITHER_SIDE}')
        gone = set(self.records.get('marginal_of') or ())     # already left out: a view
        view = base.without_joints([n for n in listed if n not in gone],
                                   f'{RECOGNITION}.{UNSCORED}')
        if view is not self:
            view = Library(view.models, path=self.path, attribution=self.attribution,
                           records={**view.records, RECOGNITION: record})
        alone = record.get(WITHOUT_TILT) or {}
        if SCALED in view.records or not (VARIANCE_SCALE in record or VARIANCE_SCALE in alone):
            return view
        return view.with_variance_scale(view.recorded_variance_scale())

    def _listed(self, record, key, what):
        """Return the recognition record's list under key (() if absent); LibraryError if bad."""
        listed = record.get(key) or ()
        if not isinstance(listed, (list, tuple)) or not all(isinstance(n, str) for n in listed):
            raise LibraryError(self.path or '<library>', f'{RECOGNITION}.{key}',
                               f'expected a list of {what}, got {listed!r}')
        return listed

    def recognising_either_side(self, labels):
        """
        Return the library whose recognition record lists `labels` under EITHER_SIDE.

        The record's own list, if any, is replaced (by none for [] or [NO_CLASS], the tools'
        spelling); recognition_view then applies it. Its thresholds stay as calibrated (on
        the models scored with the record's list).
        """
        labels = [] if list(labels) == [NO_CLASS] else labels
        record = dict(self.records.get(RECOGNITION) or {})
        record[EITHER_SIDE] = sorted({str(v) for v in labels})
        return Library(self.models, path=self.path, attribution=self.attribution,
                       records={**self.records, RECOGNITION: record})

    def with_either_side(self, labels, robot=None, field=EITHER_SIDE):
        """
        Return the library recognising the motions of `labels` led with either side.

        Each such HMM scores a stream as the mixture, half each, of itself and its mirror
        image in the body's sagittal plane (core.reflection.either_side: exact, twice the
        states), for a class whose task names no side (lie down, squat) while its training
        performers all led with one. The reflection comes from robot's axes (default: the
        package's OP3; mocap.sides); both branches end where the model ends. A view (not
        saved): its records list the labels under BRANCHED, and labels already there are not
        branched again. LibraryError (naming `field`) for an unknown label, a factorial
        model, or joints that cannot be mirrored (a joint without its partner).
        """
        wanted = sorted({str(v) for v in labels})
        unknown = [v for v in wanted if v not in self.labels]
        if unknown:
            raise LibraryError(self.path or '<library>', field,
                               f'no models labelled {unknown} (labels: {self.labels})')
        done = set(self.records.get(BRANCHED) or ())
        todo = [v for v in wanted if v not in done]
        if not todo:
            return self
        try:
            source, sign = mirror_plan(self.joint_names, robot or load_robot())
        except SideError as exc:
            raise LibraryError(self.path or '<library>', field, str(exc)) from None
        J = len(source)
        blocks = self.features.n_features(J) // J      # positions, then velocities if any
        source = np.concatenate([source + b * J for b in range(blocks)])
        sign = np.tile(sign, blocks)
        models = []
        for m in self.models:
            if m.label in todo:
                try:
                    model = either_side(m.model, source, sign)
                except TypeError as exc:
                    raise LibraryError(m.file or self.path or '<library>', field,
                                       f'{m.label!r}: {exc}') from None
                ends = stored_or_final_end_weights(m.model, m.provenance)
                m = replace(m, model=model, provenance={
                    **m.provenance,
                    'end_states': either_side_end_states(ends, int(m.model.n_states))})
            models.append(m)
        return Library(models, path=self.path, attribution=self.attribution,
                       records={**self.records, BRANCHED: sorted(done | set(todo))})

    def recorded_variance_scale(self):
        """Return the recognition record's VARIANCE_SCALE (1 when absent); LibraryError if bad."""
        record = self.records.get(RECOGNITION) or {}
        given = record.get(VARIANCE_SCALE, 1.0)
        try:
            return check_factor(given)
        except ValueError as exc:
            raise LibraryError(self.path or '<library>', f'{RECOGNITION}.{VARIANCE_SCALE}',
                               str(exc)) from None

    def with_variance_scale(self, factor):
        """
        Return the library with every model's variances `factor` times the fitted ones.

        A view (not saved): its records say the factor under SCALED (1 included), and a
        view of a view is scaled from the fitted variances, not from the view's. Its
        marginals keep the record's factor (marginal). Itself when that changes nothing.
        """
        factor = check_factor(factor)
        applied = float(self.records.get(SCALED, 1.0))
        if factor == applied and SCALED in self.records:
            return self
        models = self.models if factor == applied else [
            replace(m, model=scaled_variances(m.model, factor / applied)) for m in self.models]
        return Library(models, path=self.path, attribution=self.attribution,
                       records={**self.records, SCALED: factor})

    def without_joints(self, names, field='joints'):
        """
        Return the library scoring its models' exact marginal without the joints `names`.

        Itself when names is empty; LibraryError (naming `field`) for names it does not have
        or for tilt channels (body_tilt:=off leaves those out).
        """
        names = set(names)
        unknown = sorted(names - set(self.joint_names))
        if unknown:
            raise LibraryError(self.path or '<library>', field,
                               f'the library has no joints {unknown}')
        tilted = [n for n in self.joint_names if n in names and is_tilt(n)]
        if tilted:
            raise LibraryError(self.path or '<library>', field,
                               f'lists tilt channels {tilted} (body_tilt:=off leaves them out)')
        if not names:
            return self
        return self.marginal([n for n in self.joint_names if n not in names])

    def for_channels(self, names):
        """
        Return the library that scores a stream carrying channels `names`.

        Itself when every channel it observes is there; when only tilt channels are missing,
        its marginal over the channels that are (the joints alone); else KeyError naming
        the missing joints (as columns does).
        """
        present = set(names)
        missing = [n for n in self.joint_names if n not in present]
        if missing and all(is_tilt(n) for n in missing):
            return self.marginal([n for n in self.joint_names if n in present])
        self.columns(names)                   # raises KeyError for missing joints
        return self

    def __len__(self):
        """Return the number of models."""
        return len(self.models)

    def __iter__(self):
        """Iterate over the MotionModels in library order."""
        return iter(self.models)

    def __contains__(self, label):
        """Tell whether a model has this label."""
        return label in self.labels

    def __getitem__(self, label):
        """Return the MotionModel with this label, or raise KeyError listing the known ones."""
        for m in self.models:
            if m.label == label:
                return m
        raise KeyError(f'no model labelled {label!r}; known: {", ".join(self.labels)}')

    def columns(self, joint_names, channels=None):
        """
        Return indices picking the library's joints, in its order, out of joint_names.

        channels: the names to pick instead (default joint_names of the library, e.g. its
        joints alone when the tilt comes from elsewhere); a missing one is a KeyError.
        """
        wanted = self.joint_names if channels is None else tuple(channels)
        where = {n: i for i, n in enumerate(joint_names)}
        missing = [n for n in wanted if n not in where]
        if missing:
            raise KeyError(f'missing joints {missing} (the library needs {len(wanted)}'
                           f': {", ".join(wanted)})')
        return np.array([where[n] for n in wanted], dtype=int)

    def log_likelihoods(self, X):
        """Return {label: log P(X | model) / frames} for X (T, D) in the library's joint order."""
        Y = self.observations(X)
        return {m.label: float(m.score(Y)) / len(Y) for m in self.models}

    def classify(self, X):
        """Return (winning label, {label: log-likelihood per frame})."""
        scores = self.log_likelihoods(X)
        return max(scores, key=scores.get), scores
