"""Variances scaled for recognition: scores against path enumeration, and the library view."""
import itertools
import math

from fhmm_ros.core.scoring import Emission
from fhmm_ros.core.tilt import TILT_CHANNELS, WITHOUT_TILT
from fhmm_ros.core.widths import scaled_variances
from fhmm_ros.library.errors import LibraryError
from fhmm_ros.library.models import Library, MotionModel, SCALED
import numpy as np
import pytest
from scipy.special import logsumexp
from scipy.stats import norm, t as student_t
from test_core_tilt_marginal import fhmm, hmm


def enumerated(model, X, factor, dof=None):
    """Return log P(X), summed over every joint state path with densities scaled by hand."""
    pis, As = model.chain_parameters()
    means, covars = model.state_means(), model.state_covars() * factor
    sizes = [len(p) for p in pis]
    joint = list(itertools.product(*[range(n) for n in sizes]))     # state_means' order
    if dof is None:
        log_b = norm.logpdf(X[:, None, :], means[None], np.sqrt(covars)[None]).sum(-1)
    else:
        log_b = student_t.logpdf(X[:, None, :], dof, means[None],
                                 np.sqrt(covars)[None]).sum(-1)
    paths = []
    for path in itertools.product(range(len(joint)), repeat=len(X)):
        s = [joint[k] for k in path]
        lp = sum(math.log(pis[m][s[0][m]]) for m in range(len(sizes)))
        for t in range(1, len(X)):
            lp += sum(math.log(As[m][s[t - 1][m], s[t][m]]) for m in range(len(sizes)))
        paths.append(lp + sum(log_b[t, k] for t, k in enumerate(path)))
    return logsumexp(paths)


@pytest.mark.parametrize('make', [hmm, fhmm])
@pytest.mark.parametrize('dof', [None, 4.0])
def test_a_scaled_model_scores_as_its_states_with_scaled_variances(make, dof):
    rng = np.random.default_rng(1)
    model = make(rng)
    X = rng.normal(size=(4, 2))
    for factor in (0.35, 1.0, 2.5):
        wide = scaled_variances(model, factor)
        np.testing.assert_allclose(wide.state_covars(), factor * model.state_covars(),
                                   rtol=1e-15)
        np.testing.assert_array_equal(wide.state_means(), model.state_means())
        got = Emission(dof).score(wide, X)
        assert got == pytest.approx(enumerated(model, X, factor, dof), rel=1e-10)
    assert np.shape(model.covars_) == np.shape(wide.covars_)        # the original untouched


@pytest.mark.parametrize('bad', [0, -1.0, math.nan, math.inf, True, 'wide', None])
def test_a_variance_scale_must_be_a_positive_number(bad):
    with pytest.raises(ValueError, match='positive number'):
        scaled_variances(hmm(np.random.default_rng(2)), bad)


def library(rng, record):
    names = ('a', 'b') + TILT_CHANNELS
    models = [MotionModel(label=x, model=hmm(rng, D=len(names), N=3), joint_names=names,
                          rate_hz=30.0, emission=Emission(4.0)) for x in 'pq']
    return Library(models, records={'recognition': record})


def test_recognition_scores_with_the_recorded_scale_and_the_joints_alone_with_theirs():
    rng = np.random.default_rng(3)
    lib = library(rng, {'variance_scale': 0.5, WITHOUT_TILT: {'variance_scale': 2.0}})
    view = lib.recognition_view()
    assert view.records[SCALED] == 0.5 and view.recognition_view() is view
    X = rng.normal(size=(9, 4))
    for m in lib:
        want = Emission(4.0).score(scaled_variances(m.model, 0.5), X) / len(X)
        assert view.log_likelihoods(X)[m.label] == pytest.approx(want, rel=1e-12)
    np.testing.assert_array_equal(lib.models[0].model.covars_,          # the library as saved
                                  library(np.random.default_rng(3), {}).models[0].model.covars_)
    joints = view.without_tilt()          # its own calibration: 2 x the fitted, not 0.5 x 2
    assert joints.records[SCALED] == 2.0
    for full, part in zip(lib, joints):
        np.testing.assert_allclose(part.model.covars_, 2.0 * full.model.covars_[:, :2],
                                   rtol=1e-15)
    one = library(rng, {'variance_scale': 0.5})
    plain = one.recognition_view().without_tilt()     # no joints-alone record: the full one's
    assert plain.records[SCALED] == 0.5
    for full, part in zip(one, plain):
        np.testing.assert_allclose(part.model.covars_, 0.5 * full.model.covars_[:, :2],
                                   rtol=1e-15)
    # a record whose joints alone want a scale, the full one none: the tilt-free view has it
    other = library(rng, {WITHOUT_TILT: {'variance_scale': 0.35}})
    assert other.recognition_view().without_tilt().records[SCALED] == 0.35
    unscaled = library(rng, {'offsets': {'p': 1.0}})
    assert unscaled.recognition_view() is unscaled


@pytest.mark.parametrize('bad', [0.0, -2, 'wide', [1.0]])
def test_a_bad_recorded_scale_is_a_library_error_naming_the_field(bad):
    with pytest.raises(LibraryError, match='recognition.variance_scale'):
        library(np.random.default_rng(4), {'variance_scale': bad}).recognition_view()
