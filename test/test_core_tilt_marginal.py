"""The body tilt channels and marginal models: checked against scipy and numerical integration."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.marginal import marginal
from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import (joint_channels, TILT_CHANNELS, tilt_columns, tilt_of_quaternion,
                                tilt_of_rotation, WITHOUT_TILT)
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.library.models import Library, MotionModel
import numpy as np
import pytest
from scipy import integrate
from scipy.spatial.transform import Rotation
from scipy.stats import norm


def test_tilt_of_a_quaternion_is_world_up_seen_from_the_body():
    rng = np.random.default_rng(0)
    for q in rng.normal(size=(20, 4)):
        R = Rotation.from_quat(q).as_matrix()              # body -> world, scipy's (x, y, z, w)
        up = R.T @ np.array([0.0, 0.0, 1.0])
        np.testing.assert_allclose(tilt_of_quaternion(*(3.0 * q)), up[:2], atol=1e-12)
        np.testing.assert_allclose(tilt_of_rotation(R), up[:2], atol=1e-12)
    np.testing.assert_allclose(tilt_of_quaternion(0, 0, 0, 1), [0, 0], atol=0)
    on_back = Rotation.from_euler('y', -90, degrees=True).as_quat()   # nose up: x points up
    np.testing.assert_allclose(tilt_of_quaternion(*on_back), [1, 0], atol=1e-12)
    yawed = Rotation.from_euler('ZY', [70, -90], degrees=True).as_quat()
    np.testing.assert_allclose(tilt_of_quaternion(*yawed), [1, 0], atol=1e-12)   # heading-free
    for bad in ([0, 0, 0, 0], [np.nan, 0, 0, 1]):
        with pytest.raises(ValueError, match='zero or not finite'):
            tilt_of_quaternion(*bad)
    assert joint_channels(('a', TILT_CHANNELS[0], 'b', TILT_CHANNELS[1])) == ('a', 'b')


def hmm(rng, D=2, N=2):
    m = GaussianHMM(n_states=N, topology='ergodic')
    m.startprob_ = rng.dirichlet(np.ones(N))
    m.transmat_ = rng.dirichlet(np.ones(N), size=N)
    m.means_ = rng.normal(size=(N, D))
    m.covars_ = rng.uniform(0.3, 1.5, size=(N, D))
    return m


def fhmm(rng, D=2, M=2, N=2):
    m = FactorialHMM(n_chains=M, n_states=N, topology='ergodic')
    m.startprob_ = rng.dirichlet(np.ones(N), size=M)
    m.transmat_ = np.stack([rng.dirichlet(np.ones(N), size=N) for _ in range(M)])
    m.means_ = rng.normal(size=(M, N, D))
    m.covars_ = rng.uniform(0.3, 1.5, size=D)
    return m


def test_each_state_density_of_a_marginal_is_the_integral_of_the_full_one():
    """The oracle integrates the dropped column of every state's density numerically."""
    rng = np.random.default_rng(3)
    for make in (hmm, fhmm):
        model = make(rng)
        part = marginal(model, [0])
        for emission in (Emission(), Emission(4.0)):
            x0 = float(rng.normal())
            full = [lambda x1, k=k: np.exp(emission.log_densities(
                [[x0, x1]], model.state_means(), model.state_covars())[0, k])
                for k in range(len(model.state_means()))]
            want = [integrate.quad(f, -np.inf, np.inf, epsabs=1e-13, epsrel=1e-10)[0]
                    for f in full]
            got = np.exp(emission.log_densities([[x0]], part.state_means(),
                                                part.state_covars())[0])
            np.testing.assert_allclose(got, want, rtol=1e-7)


def test_a_marginal_sequence_score_is_the_integral_over_both_frames():
    """
    Two frames of an HMM, the second column integrated out of both.

    The oracle: the joint density by enumerating the four state paths (scipy.stats.norm), on
    a grid of both frames' second column, integrated by Simpson's rule.
    """
    rng = np.random.default_rng(6)
    model = hmm(rng)
    X = rng.normal(size=(2, 2))
    grid = np.linspace(-10, 10, 2001)
    mu, sd = model.means_, np.sqrt(model.covars_)

    def frame(t, k):          # the density of frame t's known column times the grid's column
        return norm.pdf(X[t, 0], mu[k, 0], sd[k, 0]) * norm.pdf(grid, mu[k, 1], sd[k, 1])
    joint = sum(model.startprob_[i] * model.transmat_[i, j] * np.outer(frame(0, i), frame(1, j))
                for i in range(2) for j in range(2))
    value = integrate.simpson(integrate.simpson(joint, x=grid, axis=1), x=grid)
    assert marginal(model, [0]).score(X[:, [0]]) == pytest.approx(np.log(value), abs=1e-9)


def test_a_marginal_keeps_the_chains_and_slices_floors_and_means():
    rng = np.random.default_rng(4)
    model = fhmm(rng, D=4)
    model.min_covar = np.array([0.1, 0.2, 0.3, 0.4])
    out = marginal(model, [3, 1])
    np.testing.assert_array_equal(out.means_, model.means_[..., [3, 1]])
    np.testing.assert_array_equal(out.covars_, model.covars_[[3, 1]])
    np.testing.assert_array_equal(out.min_covar, [0.4, 0.2])
    np.testing.assert_array_equal(out.transmat_, model.transmat_)
    assert model.means_.shape == (2, 2, 4)                  # the original is untouched
    for bad in ([], [4], [1, 1], [0.5]):
        with pytest.raises(ValueError, match='columns must'):
            marginal(model, bad)


def test_a_library_marginal_drops_the_tilt_from_positions_and_velocities():
    rng = np.random.default_rng(5)
    names = ('a', 'b') + TILT_CHANNELS
    features = FeatureMap(2, 0.2)
    emission = Emission(10.0)
    models = [MotionModel(label=x, model=hmm(rng, D=8, N=3), joint_names=names, rate_hz=30.0,
                          features=features, emission=emission) for x in 'pq']
    lib = Library(models, records={'recognition': {'window_s': 1.0}})
    assert lib.observes_tilt and lib.joints == ('a', 'b')
    joints = lib.marginal(lib.joints)
    assert not joints.observes_tilt and joints.joint_names == ('a', 'b')
    assert joints.records['marginal_of'] == list(TILT_CHANNELS)
    assert joints.records['recognition'] == {'window_s': 1.0}
    assert lib.marginal(names) is lib
    X = rng.normal(size=(12, 4))
    for full, part in zip(lib, joints):
        sliced = GaussianHMM(n_states=3, topology='ergodic')    # the oracle: sliced by hand
        sliced.startprob_, sliced.transmat_ = full.model.startprob_, full.model.transmat_
        sliced.means_ = full.model.means_[:, [0, 1, 4, 5]]
        sliced.covars_ = full.model.covars_[:, [0, 1, 4, 5]]
        want = emission.score(sliced, features.transform(X[:, :2], 30.0)) / len(X)
        assert joints.log_likelihoods(X[:, :2])[part.label] == pytest.approx(want, rel=1e-12)
    with pytest.raises(KeyError, match='no channels'):
        lib.marginal(['a', 'zz'])


def unscored_library(rng, unscored, names=('a', 'b', 'c') + TILT_CHANNELS):
    features = FeatureMap(2, 0.2)
    models = [MotionModel(label=x, model=hmm(rng, D=2 * len(names), N=3), joint_names=names,
                          rate_hz=30.0, features=features, emission=Emission(10.0))
              for x in 'pq']
    record = {'window_s': 1.0, 'unscored': unscored,
              WITHOUT_TILT: {'threshold': {'window': -3.0}}}
    return Library(models, records={'recognition': record})


def test_recognition_view_scores_the_marginal_without_the_unscored_joints():
    rng = np.random.default_rng(8)
    lib = unscored_library(rng, ['b'])
    view = lib.recognition_view()
    assert view.joint_names == ('a', 'c') + TILT_CHANNELS
    assert view.recognition_view() is view          # the joints are already out
    X = rng.normal(size=(15, 4))               # a, c and the tilt: what the view scores
    kept = [0, 2, 3, 4, 5, 7, 8, 9]             # their positions and velocities of the full
    for full in lib:
        sliced = GaussianHMM(n_states=3, topology='ergodic')    # the oracle: sliced by hand
        sliced.startprob_, sliced.transmat_ = full.model.startprob_, full.model.transmat_
        sliced.means_, sliced.covars_ = full.model.means_[:, kept], full.model.covars_[:, kept]
        want = Emission(10.0).score(sliced, FeatureMap(2, 0.2).transform(
            X, 30.0, tilt_columns(view.joint_names))) / len(X)
        assert view.log_likelihoods(X)[full.label] == pytest.approx(want, rel=1e-12)
    # the record was calibrated on the view: kept whole, so the joints alone still find theirs
    assert view.records['recognition'] == lib.records['recognition']
    joints = view.without_tilt()
    assert joints.joint_names == ('a', 'c')
    assert joints.records['recognition']['threshold'] == {'window': -3.0}
    assert joints.records['marginal_of'] == ['b', *TILT_CHANNELS]
    assert unscored_library(rng, []).recognition_view().joint_names == lib.joint_names


@pytest.mark.parametrize('bad, match', [(['zz'], 'no joints'), ('b', 'list of joint names'),
                                        ([TILT_CHANNELS[0]], 'tilt channels')])
def test_recognition_view_refuses_a_bad_unscored_list(bad, match):
    with pytest.raises(LibraryError, match=match):
        unscored_library(np.random.default_rng(9), bad).recognition_view()
