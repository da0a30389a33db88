"""What models observe: positions and causal velocities, the same in a take and a live stream."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.engine import StreamRecognizer
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.trajectory import generate
from fhmm_ros.library import Library, LibraryError, load_library, MotionModel, save_library
from fhmm_ros.mocap.motion import Motion
from fhmm_ros.training.build import train_library
import numpy as np
import pytest
from streams import feed, JOINTS, RATE, wave
import yaml

VEL = FeatureMap(4, 0.1)


def test_velocity_is_the_causal_difference_over_the_span_with_the_first_frame_repeated():
    X = np.random.default_rng(0).normal(size=(9, 3))
    Y = VEL.transform(X, RATE)
    assert Y.shape == (9, 6)
    np.testing.assert_array_equal(Y[:, :3], X)
    for t in range(9):      # brute definition, one frame at a time
        before = X[max(t - 4, 0)]
        np.testing.assert_allclose(Y[t, 3:], 0.1 * (X[t] - before) * RATE / 4, rtol=1e-12)


@pytest.mark.parametrize('features', [FeatureMap(), FeatureMap(1, 0.5), VEL, FeatureMap(7, 0.1)])
@pytest.mark.parametrize('frames', [1, 3, 20])
def test_online_features_equal_the_batch_transform(features, frames):
    X = np.random.default_rng(frames).normal(size=(frames, 3))
    online = features.online(RATE)
    for _ in range(2):          # and again after a reset: a new sequence
        Y = np.array([online.push(y) for y in X])
        np.testing.assert_allclose(Y, features.transform(X, RATE), rtol=1e-12, atol=1e-15)
        online.reset()


def test_positions_only_is_the_identity_and_writes_no_record():
    X = np.arange(6.0).reshape(2, 3)
    assert FeatureMap().transform(X, RATE) is not None
    np.testing.assert_array_equal(FeatureMap().transform(X, RATE), X)
    assert FeatureMap().to_record() is None and FeatureMap.from_record(None) == FeatureMap()
    assert FeatureMap.from_record(VEL.to_record()) == VEL


def test_the_tilt_weight_scales_the_tilt_columns_and_their_velocities_only():
    X = np.random.default_rng(1).normal(size=(9, 3))
    tilted = FeatureMap(4, 0.1, tilt_weight=2.5)
    Y = tilted.transform(X, RATE, tilt_columns=(2,))
    want = VEL.transform(X * [1, 1, 2.5], RATE)           # the brute definition
    np.testing.assert_allclose(Y, want, rtol=1e-12)
    np.testing.assert_array_equal(tilted.transform(X, RATE), VEL.transform(X, RATE))
    online = tilted.online(RATE, (2,))
    np.testing.assert_allclose([online.push(y) for y in X], Y, rtol=1e-12)
    np.testing.assert_array_equal(X, np.random.default_rng(1).normal(size=(9, 3)))  # unchanged
    only = FeatureMap(tilt_weight=3.0)
    np.testing.assert_allclose(only.transform(X, RATE, (0,)), X * [3, 1, 1], rtol=1e-12)
    assert FeatureMap.from_record(tilted.to_record()) == tilted
    assert only.to_record() == {'tilt_weight': 3.0} and 'tilt x 3' in only.describe()
    assert FeatureMap.from_record(only.to_record()) == only


@pytest.mark.parametrize('record', [{'velocity_span': -1}, {'velocity_span': 2.5},
                                    {'velocity_span': 2, 'velocity_weight': 0},
                                    {'tilt_weight': 0}, {'tilt_weight': float('nan')},
                                    {'span': 3}, [4, 0.1]])
def test_bad_feature_records_are_refused(record):
    with pytest.raises(ValueError):
        FeatureMap.from_record(record)


@pytest.fixture(scope='module')
def velocity_lib(tmp_path_factory):
    rng = np.random.default_rng(0)
    models = []
    for label, freq in (('slow', 0.5), ('fast', 2.0)):
        X = [VEL.transform(wave(freq, 60, rng, p), RATE) for p in (0.0, 0.3, 0.6)]
        model = FactorialHMM(n_chains=2, n_states=4, n_iter=10, random_state=0).fit(X)
        models.append(MotionModel(label, model, JOINTS, RATE, features=VEL))
    return save_library(tmp_path_factory.mktemp('vel'), models)


def test_a_library_stores_its_features_and_loads_them(velocity_lib):
    index = yaml.safe_load((velocity_lib.path / 'index.yaml').read_text())
    assert index['models'][0]['features'] == {'velocity_span': 4, 'velocity_weight': 0.1}
    lib = load_library(velocity_lib.path)
    assert lib.features == VEL and lib['fast'].model.state_means().shape[1] == 6
    X = wave(2.0, 40, np.random.default_rng(3))
    scores = lib.log_likelihoods(X)
    assert scores['fast'] == pytest.approx(lib['fast'].model.score(VEL.transform(X, RATE)) / 40)
    assert lib.classify(X)[0] == 'fast'


def test_an_index_whose_features_do_not_fit_the_arrays_is_refused(velocity_lib, tmp_path):
    lib = load_library(velocity_lib.path)
    folder = save_library(tmp_path / 'copy', list(lib)).path
    index = yaml.safe_load((folder / 'index.yaml').read_text())
    del index['models'][0]['features']           # says positions (3) where the arrays have 6
    (folder / 'index.yaml').write_text(yaml.safe_dump(index))
    with pytest.raises(LibraryError, match='shape'):
        load_library(folder)


def test_models_observing_different_features_cannot_share_a_library(velocity_lib):
    lib = load_library(velocity_lib.path)
    other = GaussianHMM(n_states=2, n_iter=2, random_state=0).fit(
        [wave(1.0, 30, np.random.default_rng(4))])
    with pytest.raises(LibraryError, match='features'):
        Library(list(lib) + [MotionModel('plain', other, JOINTS, RATE)])


def test_the_stream_engine_scores_what_the_models_observe(velocity_lib):
    X = wave(2.0, 45, np.random.default_rng(1))
    engine = StreamRecognizer(velocity_lib, mode='segment', min_duration_s=0.0)
    feed(engine, X)
    result = engine.end_segment()
    Y = VEL.transform(X, RATE)
    exact = np.array([m.model.score(Y) / len(Y) for m in velocity_lib])
    # the winner exactly; a far worse model's live value may be a certified lower bound
    assert result.label == 'fast' and velocity_lib.labels[int(np.argmax(exact))] == 'fast'
    np.testing.assert_allclose(result.log_likelihoods[1], exact[1], rtol=1e-10)
    assert exact[1] - 50 > exact[0] >= result.log_likelihoods[0] - 1e-9
    feed(engine, X, start=10.0)      # a new segment: its velocities start afresh
    np.testing.assert_allclose(engine.end_segment().log_likelihoods, result.log_likelihoods,
                               rtol=1e-10)


def test_generation_returns_joint_positions_only(velocity_lib):
    m = velocity_lib['fast']
    lower, upper = np.full(3, -3.0), np.full(3, 3.0)
    trajectory = generate(m.model, RATE, JOINTS, lower, upper)
    assert trajectory.positions.shape[1] == 3 and trajectory.joint_names == JOINTS


def test_training_with_velocities_fits_and_records_the_observed_features(tmp_path):
    rng = np.random.default_rng(5)
    data = {label: [(f'{label}{i}', Motion(JOINTS, wave(freq, 50, rng, 0.2 * i), RATE))
                    for i in range(3)] for label, freq in (('slow', 0.5), ('fast', 2.0))}
    lib = train_library(data, tmp_path / 'lib', kind='hmm', states=3, iterations=5,
                        progress=False, features=VEL)
    lib = load_library(lib.path)
    assert lib.features == VEL
    m = lib['fast']
    observed = [VEL.transform(motion.positions, RATE) for _, motion in data['fast']]
    assert m.model.state_means().shape == (3, 6)
    assert m.provenance['final_log_likelihood'] == pytest.approx(
        sum(m.model.score(Y) for Y in observed), rel=1e-10)
