"""The augmentation screen (bench/augment_screen.py): its copies of a take and its scoring."""
import importlib.util
import pathlib

from fhmm_ros.training.fit import make_model
import numpy as np
import pytest
from scipy.stats import t as student_t

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / 'bench' / 'augment_screen.py'


@pytest.fixture(scope='module')
def screen():
    spec = importlib.util.spec_from_file_location('augment_screen', SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def per_joint_interp(X, times):
    return np.stack([np.interp(times, np.arange(len(X)), X[:, j]) for j in range(X.shape[1])],
                    axis=1)


@pytest.mark.parametrize('speed', [0.8, 0.9, 1.1, 1.25, 2.0])
def test_resample_is_linear_interpolation_at_frame_times_times_speed(screen, speed):
    X = np.random.default_rng(1).normal(size=(37, 4)).cumsum(axis=0)
    Y = screen.resample(X, speed)
    assert len(Y) == round(36 / speed) + 1         # same duration, played faster or slower
    times = np.minimum(np.arange(len(Y)) * speed, 36)
    np.testing.assert_allclose(Y, per_joint_interp(X, times), rtol=0, atol=1e-12)


def test_resample_of_a_ramp_scales_its_slope_by_the_speed(screen):
    X = np.arange(50.0)[:, None] * np.array([[0.01, -0.02]])
    np.testing.assert_allclose(np.diff(screen.resample(X, 1.25), axis=0),
                               1.25 * np.diff(X, axis=0)[:1].repeat(39, axis=0), atol=1e-12)


def test_warp_keeps_ends_and_duration_and_is_interpolation_at_increasing_times(screen):
    X = np.random.default_rng(2).normal(size=(40, 3)).cumsum(axis=0)
    Y = screen.warped(X, 0.3, np.random.default_rng(5))
    assert Y.shape == X.shape
    np.testing.assert_allclose(Y[[0, -1]], X[[0, -1]], atol=1e-9)
    # recover each frame's time from a ramp warped with the same draw: it must increase
    ramp = np.arange(40.0)[:, None]
    times = screen.warped(ramp, 0.3, np.random.default_rng(5))[:, 0]
    assert np.all(np.diff(times) > 0)
    np.testing.assert_allclose(Y, per_joint_interp(X, times), atol=1e-9)
    assert np.abs(times - np.arange(40)).max() > 0.5      # it does warp


def test_amplitude_scales_the_deviation_from_the_first_frame(screen):
    X = np.random.default_rng(3).normal(size=(10, 2))
    Y = screen.scaled(X, 1.1)
    np.testing.assert_allclose(Y - X[0], 1.1 * (X - X[0]), atol=1e-12)


def test_symmetric_keeps_a_slow_copy_only_when_its_fast_twin_is_long_enough(screen):
    speeds = [0.8, 0.9, 1.1, 1.25]
    assert screen.kept_speeds(22, speeds, 20, False) == [0.8, 0.9, 1.1]
    assert screen.kept_speeds(22, speeds, 20, True) == [0.9, 1.1]
    assert screen.kept_speeds(60, speeds, 20, True) == speeds


def small_model(rng):
    seqs = [rng.normal(size=(40, 3)).cumsum(axis=0) * 0.1 for _ in range(3)]
    model = make_model({'family': 'hmm', 'n_states': 5, 'topology': 'left-to-right',
                        'min_covar': 0.03}, iterations=5, seed=0)
    model.fit(seqs)
    return model, seqs[0]


def test_student_t_densities_equal_scipy_per_joint_product(screen):
    model, Y = small_model(np.random.default_rng(4))
    mu, var = model.state_means(), model.state_covars()
    oracle = np.array([[student_t.logpdf(y, 10, loc=mu[k], scale=np.sqrt(var[k])).sum()
                        for k in range(len(mu))] for y in Y])
    np.testing.assert_allclose(screen.log_densities(model, Y, 10.0), oracle, atol=1e-10)


def test_forward_of_the_gaussian_densities_equals_the_model_score(screen):
    model, Y = small_model(np.random.default_rng(6))
    assert screen.log_likelihood(model, screen.log_densities(model, Y)) == \
        pytest.approx(model.score(Y), abs=1e-9)
