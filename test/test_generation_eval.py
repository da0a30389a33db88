"""The LOPO generation comparison's pieces: performers, folds, metrics on hand-made arrays."""
from types import SimpleNamespace

from fhmm_ros.experiments.generation_eval import (controller_checks, longest_run, old_default,
                                                  performer_of, split, spread, targets)
import numpy as np
import pytest


def take(name, X):
    return (name, SimpleNamespace(positions=np.asarray(X, float)))


def test_performer_of_an_hdm05_take_name():
    assert performer_of('/x/HDM_bk_squat1Reps_007_120.amc') == 'bk'
    with pytest.raises(ValueError, match='HDM05'):
        performer_of('squat.amc')


def test_split_holds_out_one_performer_in_every_class():
    data = {'a': [take('HDM_bd_a_1.amc', [[0.0]]), take('HDM_dg_a_2.amc', [[1.0]])],
            'b': [take('HDM_dg_b_1.amc', [[2.0]])]}
    train, test = split(data, 'dg')
    assert [n for n, _ in train['a']] == ['HDM_bd_a_1.amc'] and train['b'] == []
    assert [n for n, _ in test['a']] == ['HDM_dg_a_2.amc'] and len(test['b']) == 1


def test_spread_pairs_only_takes_of_different_performers():
    items = [take('HDM_bd_x_1.amc', np.zeros((5, 2))), take('HDM_bd_x_2.amc', np.ones((5, 2))),
             take('HDM_bk_x_3.amc', np.full((5, 2), 0.5))]
    assert spread(items) == pytest.approx(0.5)    # the bd-bd pair (distance 1) is left out


def test_longest_run_and_controller_checks():
    assert longest_run(np.array([1, 1, 0, 1, 1, 1, 0], bool)) == 3
    Q = np.zeros((10, 1))
    Q[5:] = 0.2 / 30                     # one step at 0.2 rad/s
    c = controller_checks(Q, 30.0, 6.0)
    assert c['peak_acceleration'] == pytest.approx(0.2 * 30)
    assert c['velocity_limit_run'] == 0 and c['end_step_motion'] == 0.0
    c = controller_checks(np.arange(6.0)[:, None] * 0.2, 30.0, 6.0)   # 6 rad/s all along
    assert c['velocity_limit_run'] == 5 and c['end_step_motion'] == pytest.approx(0.2)


def test_old_default_is_slew_limited():
    from fhmm_ros.core import GaussianHMM
    model = GaussianHMM(n_states=2)
    model.startprob_ = np.array([1.0, 0.0])
    model.transmat_ = np.array([[0.9, 0.1], [0.0, 1.0]])
    model.means_ = np.array([[0.0], [3.0]])
    model.covars_ = np.ones((2, 1))
    X = old_default(model, 30.0, np.array([-5.0]), np.array([5.0]))
    assert np.abs(np.diff(X[:, 0])).max() <= 6.0 / 30 + 1e-12


def test_targets_count_the_cells_meeting_each_target():
    cell = {'duration_ratio': 1.1, 'rms_ratio': 0.9, 'velocity_limit_run': 0,
            'peak_acceleration': 29.0, 'end_step_motion': 0.0}
    bad = {'duration_ratio': 1.3, 'rms_ratio': 1.2, 'velocity_limit_run': 5,
           'peak_acceleration': 31.0, 'end_step_motion': 0.1}
    results = {'limits': {'max_acceleration': 30.0},
               'folds': {'bd': {'a': {'m': cell}, 'b': {'m': bad}}}}
    t = targets(results, 'm')
    assert t['cells'] == 2
    assert all(t[k] == 1 for k in t if k != 'cells')
