"""Variance floors per feature, relative to each feature's variance (training.fit, core)."""
from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.experiments import lopo
from fhmm_ros.library import load_library
from fhmm_ros.mocap import Motion
from fhmm_ros.tools import train
from fhmm_ros.training import build, extend
from fhmm_ros.training.fit import relative_floor, SMALLEST_FLOOR
import numpy as np
import pytest

JOINTS = ('a', 'b', 'c')


def take(name, rng, scale, frames=40, label='wave'):
    """Return a noisy sine take whose three joints move by `scale` (3,) rad."""
    t = np.arange(frames)[:, None] / 30.0
    X = scale * np.sin(2 * np.pi * t + np.arange(3)) + rng.normal(0, 0.01, (frames, 3))
    return name, Motion(joint_names=JOINTS, positions=X, rate=30.0, label=label, source=name)


def dataset(rng):
    """Two labels; joint a swings 1 rad, b 0.1 rad, c 0.01 rad (variances 100x apart)."""
    scale = np.array([1.0, 0.1, 0.01])
    return {label: [take(f'{label}_{k}', rng, scale * (1 + 0.5 * i), label=label)
                    for k in range(3)] for i, label in enumerate(('wave', 'nod'))}


def test_the_floor_is_a_fraction_of_each_features_pooled_variance():
    rng = np.random.default_rng(0)
    sd = [1.0, 0.1, 0.0]
    seqs = [rng.normal(0, sd, (50, 3)), rng.normal([2, 2, 0], sd, (30, 3))]
    var = np.concatenate(seqs).var(axis=0)
    floor = relative_floor(seqs, 0.2)
    np.testing.assert_allclose(floor[:2], 0.2 * var[:2], rtol=1e-12)
    assert floor[2] == SMALLEST_FLOOR                    # a feature that never moves
    bounded = relative_floor(seqs, 0.2, min_covar=0.01)
    np.testing.assert_allclose(bounded, np.maximum(0.2 * var, 0.01), rtol=1e-12)
    for bad in (0, -0.1, float('nan'), True, '0.2'):
        with pytest.raises(ValueError, match='positive fraction'):
            relative_floor(seqs, bad)


def test_the_core_floors_each_feature_at_its_own_value():
    rng = np.random.default_rng(1)
    X = [rng.normal(0, [1.0, 0.01], (60, 2)) for _ in range(2)]
    floor = np.array([0.5, 0.2])          # both above the data's own spread in some states
    hmm = GaussianHMM(n_states=3, n_iter=5, min_covar=floor, random_state=0).fit(X)
    assert (hmm.state_covars() >= floor - 1e-12).all()
    assert np.isclose(hmm.state_covars()[:, 1], 0.2).all()      # joint 2 sits at its floor
    fhmm = FactorialHMM(n_chains=2, n_states=2, n_iter=3, min_covar=floor,
                        random_state=0).fit(X)
    assert (fhmm.state_covars() >= floor - 1e-12).all()
    # one number floors every feature the same, as before
    same = GaussianHMM(n_states=3, n_iter=5, min_covar=0.2, random_state=0).fit(X)
    twice = GaussianHMM(n_states=3, n_iter=5, min_covar=[0.2, 0.2], random_state=0).fit(X)
    np.testing.assert_array_equal(same.state_covars(), twice.state_covars())
    for bad, match in (([0.5, 0.2, 0.1], '3 floors, the data'), ([0.5, 0.0], 'positive'),
                       ([[0.5, 0.2]], 'positive'), ([], 'positive')):
        with pytest.raises(ValueError, match=match):
            GaussianHMM(n_states=3, n_iter=1, min_covar=bad).fit(X)


def test_a_library_records_its_floors_and_adding_a_class_reuses_them(tmp_path):
    rng = np.random.default_rng(2)
    data = dataset(rng)
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=3, iterations=3,
                              progress=False, min_covar=1e-4, min_covar_relative=0.1)
    seqs = [np.asarray(m.positions) for items in data.values() for _, m in items]
    want = relative_floor(seqs, 0.1, 1e-4)
    for m in load_library(tmp_path / 'lib'):
        assert m.provenance['min_covar'] == pytest.approx(want, rel=1e-12)   # every class
        assert m.provenance['min_covar_relative'] == 0.1
        assert (m.model.state_covars() >= np.array(want) - 1e-12).all()
    assert lib['wave'].provenance['min_covar'][0] > 100 * lib['wave'].provenance['min_covar'][2]
    spec = extend.shared_spec(lib)
    assert spec['min_covar'] == pytest.approx(want, rel=1e-12)
    plain = build.train_library(data, tmp_path / 'plain', kind='hmm', states=3, iterations=3,
                                progress=False, min_covar=1e-4)
    assert plain['wave'].provenance['min_covar'] == 1e-4
    assert 'min_covar_relative' not in plain['wave'].provenance
    assert extend.shared_spec(plain)['min_covar'] == 1e-4


def test_lopo_setting_and_train_tool(tmp_path, capsys):
    s = lopo.Settings(**lopo.parse_settings('hmm:20@0.03r0.25+v4x0.2+t10+seg'))
    assert (s.min_covar, s.floor_relative, s.init) == (0.03, 0.25, 'segments')
    assert s.name.startswith('HMM-20 floor 0.03 or 0.25 x variance + velocity')
    assert s.record()['floor_relative'] == 0.25
    assert 'floor_relative' not in lopo.Settings().record()
    args = s.train_arguments()
    assert args[args.index('--min-covar-relative') + 1] == '0.25'
    with pytest.raises(SystemExit):
        train.main(['x', '--out', str(tmp_path / 'b'), '--select', 'bic',
                    '--min-covar-relative', '0.25'])
    assert '--min-covar-relative floors a plain library' in capsys.readouterr().err
