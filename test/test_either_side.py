"""A motion recognised led with either side (core.reflection, Library.with_either_side, +e)."""
from dataclasses import replace

from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.durations import stored_or_final_end_weights
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.reflection import check_reflection, either_side, either_side_end_states
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import TILT_CHANNELS
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.library.models import BRANCHED, Library, MotionModel
from fhmm_ros.mocap import sides
from fhmm_ros.mocap.robot import load_robot
import numpy as np
import pytest
from scipy.special import logsumexp

NAMES = ('l_knee', 'r_knee', 'head_pan') + TILT_CHANNELS


def left_to_right(rng, N, D):
    m = GaussianHMM(n_states=N)
    m.startprob_ = np.eye(N)[0]
    A = np.diag(rng.uniform(0.5, 0.9, N))
    A[np.arange(N - 1), np.arange(1, N)] = 1.0 - np.diag(A)[:-1]
    A[-1, -1] = 1.0
    m.transmat_ = A
    m.means_ = rng.normal(size=(N, D))
    m.covars_ = rng.uniform(0.2, 1.5, size=(N, D))
    return m


def mirrored(X, names):
    source, sign = sides.mirror_plan(names, load_robot())
    return X[:, source] * sign


def test_the_two_sided_hmm_scores_the_mixture_of_the_sequence_and_its_mirror_image():
    # oracle: log(1/2 P(Y) + 1/2 P(S Y)) by the model as fitted, per sequence
    rng = np.random.default_rng(0)
    model = left_to_right(rng, 4, 3)
    source, sign = np.array([1, 0, 2]), np.array([-1.0, -1.0, 1.0])
    both = either_side(model, source, sign)
    assert both.n_states == 8 and model.n_states == 4       # the model itself is untouched
    for _ in range(5):
        Y = rng.normal(size=(12, 3))
        want = logsumexp([model.score(Y), model.score(Y[:, source] * sign)]) - np.log(2)
        assert both.score(Y) == pytest.approx(want, rel=1e-12)
    Y = rng.normal(size=(12, 3))                             # its own mirror image scores alike
    assert both.score(Y[:, source] * sign) == pytest.approx(both.score(Y), rel=1e-12)
    t = Emission(5.0)                                        # and a Student-t per frame
    assert t.score(both, Y) == pytest.approx(
        logsumexp([t.score(model, Y), t.score(model, Y[:, source] * sign)]) - np.log(2),
        rel=1e-12)


@pytest.mark.parametrize('source, sign, match', [
    ([1, 2, 0], [1, 1, 1], 'its own inverse'), ([1, 0, 2], [1, -1, 1], 'its own inverse'),
    ([0, 0, 2], [1, 1, 1], 'exactly one'), ([0, 1, 2], [1, 2, 1], r'\+1 or -1'),
    ([0, 1], [1, 1], '3 integer sources')])
def test_a_reflection_must_be_a_signed_permutation_that_undoes_itself(source, sign, match):
    with pytest.raises(ValueError, match=match):
        check_reflection(np.array(source), np.array(sign, dtype=float), 3)


def test_a_factorial_model_cannot_be_scored_with_either_side():
    with pytest.raises(TypeError, match='not factorial'):
        either_side(FactorialHMM(n_chains=2, n_states=3), np.arange(2), np.ones(2))


def library(rng, features=FeatureMap(2, 0.2, 2.0), provenance=None):
    F = features.n_features(len(NAMES))
    return Library([MotionModel(label, left_to_right(rng, 3, F), NAMES, 30.0,
                                provenance=dict(provenance or {}), features=features,
                                emission=Emission(10.0)) for label in ('lie', 'kick')],
                   records={'recognition': {'either_side': ['lie']}})


def test_a_library_scores_a_listed_class_by_its_model_and_the_mirror_image_of_the_stream():
    # oracle: the original library on the stream and on the stream mirrored by the robot's
    # axes (velocities and the weighted tilt included), mixed half each
    rng = np.random.default_rng(1)
    lib = library(rng)
    view = lib.recognition_view()
    assert view.records[BRANCHED] == ['lie'] and view.recognition_view() is view
    assert view['lie'].states == 6 and view['kick'].model is lib['kick'].model
    X = np.cumsum(rng.normal(0, 0.1, (20, len(NAMES))), axis=0)
    T = len(X)
    plain, flipped = lib.log_likelihoods(X), lib.log_likelihoods(mirrored(X, NAMES))
    got = view.log_likelihoods(X)
    assert got['lie'] * T == pytest.approx(
        logsumexp([plain['lie'] * T, flipped['lie'] * T]) - np.log(2), rel=1e-12)
    assert got['kick'] == plain['kick']
    joints = view.without_tilt()             # a stream without the tilt: its marginal, still
    assert joints.joint_names == NAMES[:3] and joints.records[BRANCHED] == ['lie']
    alone = lib.without_tilt()
    assert joints.log_likelihoods(X[:, :3])['lie'] * T == pytest.approx(
        logsumexp([alone.log_likelihoods(X[:, :3])['lie'] * T,
                   alone.log_likelihoods(mirrored(X[:, :3], NAMES[:3]))['lie'] * T])
        - np.log(2), rel=1e-12)


def test_both_sides_end_where_the_model_ends():
    rng = np.random.default_rng(2)
    stored = library(rng, provenance={'end_states': [[1, 0.25], [2, 0.75]]})
    got = stored.with_either_side(['lie'])['lie']
    np.testing.assert_allclose(stored_or_final_end_weights(got.model, got.provenance),
                               [0, 0.125, 0.375, 0, 0.125, 0.375])
    bare = library(rng).with_either_side(['lie'])['lie']     # none stored: the last state
    np.testing.assert_allclose(stored_or_final_end_weights(bare.model, bare.provenance),
                               [0, 0, 0.5, 0, 0, 0.5])
    assert either_side_end_states([0, 2, 2], 3) == [[1, 0.25], [2, 0.25], [4, 0.25], [5, 0.25]]


def test_either_side_refuses_an_unknown_label_a_lone_joint_and_a_bad_record():
    rng = np.random.default_rng(3)
    lib = library(rng)
    with pytest.raises(LibraryError, match=r"no models labelled \['squat'\]"):
        lib.with_either_side(['squat'])
    lone = Library([MotionModel('lie', left_to_right(rng, 3, 2), ('l_knee', 'head_pan'),
                                30.0)])
    with pytest.raises(LibraryError, match="'l_knee' has no partner 'r_knee'"):
        lone.with_either_side(['lie'])
    fhmm = Library([replace(lib['lie'], model=FactorialHMM(n_chains=2, n_states=2))])
    with pytest.raises(LibraryError, match='not factorial'):
        fhmm.with_either_side(['lie'])
    bad = Library(lib.models, records={'recognition': {'either_side': 'lie'}})
    with pytest.raises(LibraryError, match=r'\[recognition.either_side\]: expected a list'):
        bad.recognition_view()
    assert lib.with_either_side([]) is lib


def test_the_default_library_scored_with_either_side_matches_the_mixture_on_its_own_data():
    # the shipped library as recognition sees it: Student-t, velocities, tilt, unscored joints
    view = load_library().recognition_view()
    assert BRANCHED not in view.records                      # off by default
    both = view.with_either_side(['lieDownFloor', 'squat1Reps'])
    rng = np.random.default_rng(4)
    X = np.cumsum(rng.normal(0, 0.02, (45, len(view.joint_names))), axis=0)
    T = len(X)
    plain = view.log_likelihoods(X)
    flipped = view.log_likelihoods(mirrored(X, view.joint_names))
    got = both.log_likelihoods(X)
    for label in view.labels:
        want = (logsumexp([plain[label] * T, flipped[label] * T]) - np.log(2)
                if label in ('lieDownFloor', 'squat1Reps') else plain[label] * T)
        assert got[label] * T == pytest.approx(want, rel=1e-10)


def test_lopo_settings_score_either_side_without_a_second_training():
    e = lopo.Settings(**lopo.parse_settings('hmm:3@0.03+t5+uj1+elie,squat'))
    plain = lopo.Settings(**lopo.parse_settings('hmm:3@0.03+t5+uj1'))
    assert e.either_side == ('lie', 'squat') and e.record()['either_side'] == ['lie', 'squat']
    assert e.name.endswith('not scoring j1, either side lie,squat')
    assert e.training_record() == plain.training_record()
    assert 'either_side' not in plain.record()
    with pytest.raises(ValueError, match='not factorial'):
        lopo.Settings(**lopo.parse_settings('fhmm:2x3@0.03+elie'))
    with pytest.raises(ValueError, match='either side: expected class labels'):
        lopo.Settings(either_side=[' '], kind='hmm')
