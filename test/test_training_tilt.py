"""Libraries that observe the body tilt: training, LOPO settings, and the joints-alone view."""
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.tilt import TILT_CHANNELS, WITHOUT_TILT
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.mocap.motion import Motion
from fhmm_ros.training import build
from fhmm_ros.training.data import TrainingError, with_tilt
import numpy as np
import pytest

NAMES = ('a', 'b') + TILT_CHANNELS


def take(label, k, rng, lying):
    """Two joints that swing alike in both classes; the tilt says standing or lying."""
    t = np.arange(60) / 30.0
    joints = np.stack([np.sin(2 * t + k), 0.5 * np.cos(2 * t + k)], axis=1)
    tilt = np.tile([1.0 if lying else 0.0, 0.0], (60, 1))
    X = np.hstack([joints, tilt]) + rng.normal(0, 0.05, (60, 4))
    return (f'HDM_{"bd" if k % 2 else "bk"}_{label}_{k:03d}_120.amc',
            Motion(NAMES, X, 30.0, label, f'{label}_{k}'))


@pytest.fixture(scope='module')
def data():
    rng = np.random.default_rng(0)
    return {label: [take(label, k, rng, label == 'lie') for k in range(4)]
            for label in ('lie', 'stand')}


def test_a_library_trained_on_the_tilt_tells_lying_from_standing(data, tmp_path):
    features = FeatureMap(2, 0.2, tilt_weight=2.0)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=3, iterations=5,
                              progress=False, min_covar=0.01, features=features)
    lib = load_library(tmp_path / 'lib')
    assert lib.observes_tilt and lib.joints == ('a', 'b')
    assert lib.features == features                          # the weight is in the index
    for label in ('lie', 'stand'):
        X = np.asarray(data[label][0][1].positions)
        assert lib.classify(X)[0] == label
    joints = lib.for_channels(('b', 'a'))                    # a stream without the tilt
    assert joints.joint_names == ('a', 'b') and not joints.observes_tilt
    scores = joints.log_likelihoods(np.asarray(data['lie'][0][1].positions)[:, :2])
    assert abs(scores['lie'] - scores['stand']) < 1.0       # the joints cannot tell them
    assert lib.for_channels(NAMES + ('extra',)) is lib
    with pytest.raises(KeyError, match='missing joints'):
        lib.for_channels(('a',) + TILT_CHANNELS)


def test_without_tilt_takes_lose_the_channels_and_tilted_settings_need_them(data):
    plain = with_tilt(data, False)
    assert plain['lie'][0][1].joint_names == ('a', 'b')
    np.testing.assert_array_equal(plain['lie'][0][1].positions,
                                  np.asarray(data['lie'][0][1].positions)[:, :2])
    assert with_tilt(data, True) == data
    with pytest.raises(TrainingError, match='no body tilt channels'):
        with_tilt(plain, True)


def test_lopo_settings_with_the_tilt():
    s = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+seg+x0.8,1.25+b2'))
    assert s.tilt == 2.0 and s.features == FeatureMap(4, 0.2, 2.0)
    assert s.name.endswith('body tilt x2, Student-t 10')
    assert s.record()['tilt'] == 2.0 and 'tilt' not in lopo.Settings().record()
    args = s.train_arguments()
    assert args[args.index('--body-tilt') + 1] == '2'
    with pytest.raises(ValueError, match='tilt weight must be positive'):
        lopo.parse_settings('hmm:20@0.03+b0')


def test_lopo_gives_each_candidate_the_channels_it_observes(data):
    takes = [(label, name, lopo.performer_of(name), np.asarray(m.positions), m)
             for label, items in data.items() for name, m in items]
    tilted = lopo.Settings(kind='hmm', states=3, tilt=1.0)
    assert lopo.with_channels(takes, tilted) is takes
    plain = lopo.with_channels(takes, lopo.Settings(kind='hmm', states=3))
    assert plain[0][3].shape[1] == 2 and plain[0][4].joint_names == ('a', 'b')
    assert lopo.fingerprint(lopo.Settings(), plain) == lopo.fingerprint(
        lopo.Settings(), [(a, b, c, np.ascontiguousarray(X[:, :2]), m)
                          for a, b, c, X, m in takes])      # same bytes: same cache key
    with pytest.raises(ValueError, match='observes the body tilt'):
        lopo.with_channels(plain, tilted)


def test_the_joints_alone_get_their_own_calibration(data, tmp_path):
    record = {'offsets': {'lie': 1.0, 'stand': 2.0}, 'threshold': {'window': -5.0},
              'window_s': 1.0,
              WITHOUT_TILT: {'offsets': {'lie': 0.0, 'stand': 0.5},
                             'threshold': {'window': -3.0}}}
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=3, iterations=2,
                              progress=False, min_covar=0.01, features=FeatureMap(2, 0.2))
    from fhmm_ros.library import add_models
    lib = add_models(tmp_path / 'lib', [], records={'recognition': record})
    joints = lib.marginal(lib.joints)
    assert joints.records['recognition'] == {'offsets': {'lie': 0.0, 'stand': 0.5},
                                             'threshold': {'window': -3.0}, 'window_s': 1.0}
    partial = lib.marginal(('a',) + TILT_CHANNELS)           # not the joints alone
    assert partial.records['recognition'] == {k: v for k, v in record.items()
                                              if k != WITHOUT_TILT}
