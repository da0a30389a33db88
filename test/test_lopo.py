"""
The leave-one-performer-out protocol (fhmm_ros.experiments.lopo) against oracles.

Hand-made figures, and on real HDM05 takes the tools it must agree with (Library.classify,
the recognizer's engine).
"""
from dataclasses import asdict, replace
import math
import pathlib

from fhmm_ros.core import GaussianHMM
from fhmm_ros.core.engine import CONTINUOUS_DEFAULTS, RECORD, StreamRecognizer
from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.scoring import Emission
from fhmm_ros.experiments import heldout, lopo
from fhmm_ros.library import add_models, Library, load_library, MotionModel, save_library
from fhmm_ros.library.models import SCALED
import numpy as np
import pytest


# -- pure parts -------------------------------------------------------------------------------
def test_performer_and_settings_parsing():
    assert lopo.performer_of('HDM_bd_squat1Reps_001_120.amc') == 'bd'
    with pytest.raises(ValueError, match='performer'):
        lopo.performer_of('01_02.amc')
    assert lopo.parse_settings('fhmm:2x15@0.03') == {'kind': 'fhmm', 'chains': 2,
                                                     'states': 15, 'min_covar': 0.03}
    assert lopo.parse_settings('hmm:10@1e-3')['min_covar'] == 1e-3
    for bad in ('fhmm:15@0.1', 'hmm:15', 'gmm:3@1'):
        with pytest.raises(ValueError):
            lopo.parse_settings(bad)
    s = lopo.Settings(kind='hmm', chains=1, states=15, min_covar=0.03)
    assert s.train_arguments()[:2] == ['--model', 'hmm'] and '--chains' not in \
        s.train_arguments() and '0.03' in s.train_arguments()
    seg = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+seg'))
    assert seg.init == 'segments' and seg.name.endswith(', segments init, Student-t 10')
    assert seg.train_arguments()[-2:] == ['--init', 'segments']
    assert 'init' in seg.training_record() and 'init' not in s.training_record()   # old keys
    both = lopo.parse_settings('hmm:20@0.03+r+seg')
    assert both['recentre'] and both['init'] == 'segments'


def test_window_candidates_parse_into_a_length_and_scales():
    assert lopo.window_spec(1.0) == (1.0, (1.0,))
    assert lopo.window_spec('1+2') == (1.0, (1.0, 2.0))
    assert lopo.window_spec((0.5, 0.75, 1.5)) == (0.5, (1.0, 1.5, 3.0))
    assert lopo.window_name(2.0) == '2' and lopo.window_name('1+1.5+3') == '1+1.5+3'
    for bad in ('1+0', '', 'a+b', (1.0, -2.0)):
        with pytest.raises(ValueError):
            lopo.window_spec(bad)


def test_velocity_settings_parse_name_and_keep_old_cache_keys():
    v = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2'))
    assert (v.velocity_span, v.velocity_weight) == (4, 0.2)
    assert v.features == FeatureMap(4, 0.2) and v.name == 'HMM-20 floor 0.03 + velocity 4x0.2'
    assert lopo.parse_settings('hmm:20@0.03+v4')['velocity_weight'] == 0.1
    args = v.train_arguments()
    assert args[args.index('--velocity-span') + 1] == '4'
    assert args[args.index('--velocity-weight') + 1] == '0.2'
    plain = lopo.Settings(kind='hmm', chains=1, states=20, min_covar=0.03)
    assert 'velocity_span' not in plain.record()       # position-only records as before
    assert plain.record() == {k: x for k, x in asdict(plain).items()
                              if 'velocity' not in k and k not in ('emission_dof', 'states_per_s',
                                                                   'recentre', 'init',
                                                                   'floor_relative', 'speeds',
                                                                   'tilt', 'unscored',
                                                                   'mirror', 'either_side')}
    takes = [('a', 'HDM_bd_a_1', 'bd', np.zeros((3, 2)), None)]
    assert lopo.fingerprint(plain, takes) != lopo.fingerprint(v, takes)
    with pytest.raises(ValueError):
        lopo.parse_settings('hmm:20@0.03+v')


def test_states_per_second_settings_parse_name_and_train_as_train_would():
    d = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10+d7'))
    assert d.states_per_s == 7.0 and d.emission_dof == 10.0 and d.states == 20
    assert d.name == 'HMM-20 floor 0.03 + velocity 4x0.2 (>= 7 states/s), Student-t 10'
    args = d.train_arguments()
    assert args[args.index('--states-per-second') + 1] == '7'
    plain = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t10'))
    takes = [('a', 'HDM_bd_a_1', 'bd', np.zeros((3, 2)), None)]
    assert lopo.fingerprint(plain, takes) != lopo.fingerprint(d, takes)
    assert 'states_per_s' not in plain.record()


def test_student_t_settings_share_the_fold_training_of_their_gaussian_twin():
    t = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2+t5'))
    g = lopo.Settings(**lopo.parse_settings('hmm:20@0.03+v4x0.2'))
    assert t.emission == Emission(5.0) and g.emission.gaussian and 'emission_dof' not in g.record()
    assert t.name == 'HMM-20 floor 0.03 + velocity 4x0.2, Student-t 5'
    assert t.record()['emission_dof'] == 5.0 and t.record() != g.record()
    takes = [('a', 'HDM_bd_a_1', 'bd', np.zeros((3, 2)), None)]
    assert lopo.fingerprint(t, takes) == lopo.fingerprint(g, takes)   # scoring only
    args = t.train_arguments()
    assert args[args.index('--emission-dof') + 1] == '5'
    assert lopo.Settings(**lopo.parse_settings('hmm:20@0.03+t3')).emission_dof == 3.0


def test_a_cached_fold_library_is_scored_by_the_settings_emission(tmp_path):
    rng = np.random.default_rng(0)
    X = np.cumsum(rng.normal(0, 0.05, (40, 2)), axis=0)
    model = GaussianHMM(n_states=3, n_iter=3, random_state=0).fit([X])
    takes = [('a', 'HDM_bd_a_1', 'bd', X, None)]
    t = lopo.Settings(**lopo.parse_settings('hmm:3@0.03+t5'))
    folder = tmp_path / f'hmm-{lopo.fingerprint(t, takes)}'
    save_library(folder, [MotionModel('a', model, ('j0', 'j1'), 30.0)])
    from fhmm_ros.experiments import provenance
    (folder / lopo.TRAINED_BY).write_text(provenance.training_code())   # made by this code
    lib = lopo.fold_library(takes, t, tmp_path)
    assert lib.emission == Emission(5.0) and load_library(folder).emission.gaussian
    assert lopo.take_scores(lib, takes)[0, 0] == pytest.approx(Emission(5.0).score(model, X) / 40)


def test_the_switching_grid_skips_exits_that_would_hold_an_end_tighter_than_a_middle():
    grid = {'switch': (1e-2, 1e-4), 'scale': (0.1,), 'entry': ('start',),
            'end_switch': (None, 1e-2, 1e-3)}
    points = list(lopo.grid_points(grid))
    assert [(p['switch'], p['end_switch']) for p in points] == [
        (1e-2, None), (1e-4, None), (1e-4, 1e-2), (1e-4, 1e-3)]
    assert all(p['scale'] == 0.1 and p['entry'] == 'start' for p in points)
    old = {k: v for k, v in grid.items() if k != 'end_switch'}       # a grid without exits
    assert [p['end_switch'] for p in lopo.grid_points(old)] == [None, None]
    full = list(lopo.grid_points())
    assert len(full) == len({tuple(p.items()) for p in full})
    assert all(p['end_switch'] is None or p['end_switch'] > p['switch'] for p in full)


def test_logistic_offsets_undo_a_per_model_bias():
    rng = np.random.default_rng(0)
    truth = rng.integers(0, 3, 300)
    scores = rng.normal(0, 1, (300, 3))
    scores[np.arange(300), truth] += 2.0          # the right model is ahead by 2 on average
    biased = scores + [0.0, 0.0, 3.0]             # ... but model 2 absorbs everything
    before = np.mean(np.argmax(biased, 1) == truth)
    offsets = lopo.fit_offsets(biased, truth, 'logistic')
    after = np.mean(np.argmax(biased + offsets, 1) == truth)
    oracle = np.mean(np.argmax(scores, 1) == truth)
    assert before <= 0.5 and after >= oracle - 0.03
    assert offsets[2] - offsets[:2].mean() == pytest.approx(-3.0, abs=0.6)
    assert np.all(lopo.fit_offsets(biased, truth, 'none') == 0)
    med = lopo.fit_offsets(biased, truth, 'median')
    assert med[2] == pytest.approx(-np.median(biased[truth == 2, 2]))


def test_window_and_segment_figures_by_hand():
    bounds = [(0.0, 2.0, 'a', 0), (2.0, 5.0, 'b', 1), (5.0, 6.0, 'a', 2)]
    results = [(0.5, 0, 'b', 1.0),                # before 1 s into its take: not counted
               (1.5, 0, 'a', 1.0), (3.2, 1, 'b', -5.0), (4.0, 1, 'a', 1.0),
               (2.5, 1, 'b', 1.0)]               # 0.5 s into take b: not counted
    stream = {'bounds': bounds, 'results': results, 'segments': []}
    w = lopo.window_figures(stream)
    assert (w['results'], w['right']) == (3, 2)
    w = lopo.window_figures(stream, threshold=0.0)   # the -5 one becomes unknown
    assert (w['right'], w['unknown']) == (1, 1)
    stream['segments'] = [(0.0, 2.3, 'a', 0.0), (2.3, 5.0, 'b', 0.0), (5.0, 6.0, 'b', 0.0)]
    s = lopo.segment_figures(stream)
    assert (s['segments'], s['segments_right'], s['takes_right']) == (3, 2, 2)
    assert s['true_boundaries'] == 2
    assert s['signed_boundary_errors'] == pytest.approx([0.3, 0.0])
    assert s['time_accuracy'] == pytest.approx((2.0 + 2.7) / 6.0)


def test_the_fold_cache_key_follows_settings_and_frames():
    X = np.zeros((20, 2))
    takes = [('a', 'HDM_bd_a_1.amc', 'bd', X, None)]
    s = lopo.Settings()
    key = lopo.fingerprint(s, takes)
    assert key == lopo.fingerprint(s, list(takes))
    assert key != lopo.fingerprint(lopo.Settings(min_covar=0.03), takes)
    assert key != lopo.fingerprint(s, [('a', 'HDM_bd_a_1.amc', 'bd', X + 1e-9, None)])


# -- real data: one fold, small models --------------------------------------------------------
SMALL = lopo.Settings(kind='hmm', chains=1, states=10, iterations=15, min_covar=0.03)


@pytest.fixture(scope='module')
def fold(hdm05_root, tmp_path_factory):
    """Train on bd and bk, hold out dg (all classes, HMM-10, 15 EM iterations)."""
    takes = lopo.load_takes(hdm05_root)
    cache = tmp_path_factory.mktemp('lopo_cache')
    train = lopo.select(takes, ['bd', 'bk'])
    test = lopo.select(takes, ['dg'])
    lib = lopo.fold_library(train, SMALL, cache)
    return {'takes': takes, 'train': train, 'test': test, 'lib': lib, 'cache': cache}


@pytest.mark.slow
def test_a_cached_fold_library_trained_by_other_code_is_retrained_unless_reuse_is_asked(
        fold, tmp_path, monkeypatch):
    from fhmm_ros.experiments import provenance
    takes = [t for t in fold['train'] if t[0] in ('squat1Reps', 'hopBothLegs1hops')]
    tiny = lopo.Settings(kind='hmm', chains=1, states=3, iterations=2, min_covar=0.03)
    first = lopo.fold_library(takes, tiny, tmp_path)
    stamp = pathlib.Path(first.path) / lopo.TRAINED_BY
    assert stamp.read_text().strip() == provenance.training_code()
    trained = []
    real = lopo.train_models
    monkeypatch.setattr(lopo, 'train_models', lambda *a, **k: trained.append(1) or real(*a, **k))
    lopo.fold_library(takes, tiny, tmp_path)
    assert trained == []                                   # same code: the cache is used
    stamp.write_text('another-code\n')
    reuse = lopo.FoldCache(tmp_path, reuse_stale=True)
    lopo.fold_library(takes, tiny, reuse)
    assert trained == [] and reuse.stale == [str(first.path)]     # reused, and counted
    lopo.fold_library(takes, lopo.dataclasses.replace(tiny, emission_dof=10.0), reuse)
    assert reuse.stale == [str(first.path)]                # counted once per library
    again = lopo.fold_library(takes, tiny, lopo.FoldCache(tmp_path))
    assert trained == [1] and stamp.read_text().strip() == provenance.training_code()
    assert again.labels == first.labels
    stamp.unlink()                                         # a cache from before the stamp
    lopo.fold_library(takes, tiny, tmp_path)
    assert trained == [1, 1]


def test_fold_libraries_are_cached_and_trained_on_the_training_performers(fold):
    again = lopo.fold_library(fold['train'], SMALL, fold['cache'])
    assert again.path == fold['lib'].path
    for m in fold['lib']:
        assert m.provenance['min_covar'] == 0.03
        assert {lopo.performer_of(t) for t in m.provenance['takes']} <= {'bd', 'bk'}


@pytest.mark.slow
def test_per_take_scores_agree_with_classify_and_the_engine_in_segment_mode(fold):
    lib, test = fold['lib'], fold['test']
    scores = lopo.take_scores(lib, test)
    for k, t in enumerate(test[::7]):
        i = test.index(t)
        label, by_label = lib.classify(t[3])
        assert lib.labels[int(np.argmax(scores[i]))] == label
        np.testing.assert_allclose(scores[i], [by_label[x] for x in lib.labels], rtol=1e-10)
        engine = StreamRecognizer(lib, mode='segment', min_duration_s=0.0)
        for j, y in enumerate(t[3]):
            engine.push(1.0 + j / lib.rate_hz, y)
        result = engine.end_segment()
        np.testing.assert_allclose(result.log_likelihoods, scores[i], rtol=1e-8)
        assert result.label == label


@pytest.mark.slow
def test_unseen_performer_figures_beat_what_the_old_default_gives(fold):
    """Figures the issue's starting point (42 % of takes, 43 % of window results) fails."""
    lib, test = fold['lib'], fold['test']
    calib = {'offsets': np.zeros(len(lib)), 'threshold': {'segment': -math.inf,
                                                          'window': -math.inf},
             'by_quantile': {}, 'lag_s': 0.25}
    out = lopo.evaluate_outer(lib, test, calib, window_s=1.0, leave_out=False)
    take_accuracy = out['take_right'] / out['takes']
    seg = out['segment']
    print(f'\nLOPO dg, {SMALL.name} x{SMALL.iterations}: takes {take_accuracy:.1%}, window '
          f'{out["window"]["accuracy"]:.1%}, segments {seg["segment_accuracy"]:.1%}, '
          f'boundary median {seg["boundary_error_median_s"]:.2f} s')
    assert take_accuracy >= 0.8
    assert out['window']['accuracy'] >= 0.6
    assert out['segment']['take_accuracy'] >= 0.6
    assert sum(out['per_class'][x][1] for x in lib.labels) == len(test)


@pytest.mark.slow
def test_student_t_scoring_recognises_more_of_an_unseen_performers_takes(fold):
    """Scoring frames by a Student-t beats the fitted Gaussians on the held-out performer."""
    lib, test = fold['lib'], fold['test']
    truth = np.array([lib.labels.index(t[0]) for t in test])
    right = {}
    for dof in (None, 10.0):
        scores = lopo.take_scores(lib.scored_by(Emission(dof)), test)
        right[dof] = int(np.sum(np.argmax(scores, axis=1) == truth))
    print(f'\nLOPO dg, {SMALL.name} x{SMALL.iterations}: takes right, Gaussian {right[None]}, '
          f'Student-t 10 {right[10.0]} of {len(test)}')
    assert right[10.0] >= 0.88 * len(test) and right[10.0] >= right[None] + 3


@pytest.mark.slow
def test_continuous_mode_cuts_an_unseen_performers_stream_where_takes_change(fold):
    """Label-change cuts of the switching filter beat today's segment mode (labels) cuts."""
    lib, test = fold['lib'], fold['test']
    zero = np.zeros(len(lib))
    cont = lopo.run_stream(lib, test, 'continuous', zero, -math.inf, 1.0,
                           **CONTINUOUS_DEFAULTS)
    seg = lopo.segment_figures(lopo.run_stream(lib, test, 'segment', zero, -math.inf, 1.0,
                                               lag_s=0.25))
    c = lopo.segment_figures(cont)
    results = lopo.window_figures(cont)
    print(f'\nLOPO dg, {SMALL.name} x{SMALL.iterations}, continuous: results '
          f'{results["accuracy"]:.1%}, segments {c["segment_accuracy"]:.1%} (segment mode '
          f'{seg["segment_accuracy"]:.1%}), boundary median {c["boundary_error_median_s"]:.2f} s '
          f'(segment mode {seg["boundary_error_median_s"]:.2f} s)')
    assert c['boundary_error_median_s'] <= 0.15 < seg['boundary_error_median_s']
    assert c['segment_accuracy'] >= 0.65 > seg['segment_accuracy']
    assert results['accuracy'] >= 0.65
    assert c['segments'] >= 0.75 * c['true_boundaries']       # it does cut the stream


@pytest.mark.slow
def test_the_switching_grid_picks_the_same_on_two_processes_as_on_one(fold):
    """The grid's streams may run in worker processes: the choice and its scores are equal."""
    lib, test = fold['lib'], fold['test']
    folds = [{'lib': lib, 'takes': test[::3]}]
    grid = {'switch': (1e-3, 1e-5), 'scale': (0.03,), 'entry': ('start',),
            'end_switch': (None, 1e-3)}
    zero = np.zeros(len(lib))
    one = lopo.choose_continuous(folds, zero, 1.0, grid=grid)
    two = lopo.choose_continuous(folds, zero, 1.0, grid=grid, jobs=2)
    assert one[0] == two[0] and np.array_equal(one[1], two[1])
    picked, value = lopo.choose_switching(folds, zero, 1.0, grid=grid)
    assert (picked, value) == lopo.choose_switching(folds, zero, 1.0, grid=grid, jobs=2)
    figures = lopo.segment_figures(lopo.run_stream(lib, folds[0]['takes'], 'segment', zero,
                                                   -math.inf, 1.0, 0, boundaries='switching',
                                                   **picked))
    assert value == figures['segment_accuracy'] + figures['take_accuracy']   # the pick's own
    # the shortest segment a cut may close, chosen after the filter the same way
    chosen, best = lopo.choose_min_segment(folds, zero, picked, 1.0, grid=(0.0, 0.6, 5.0))
    assert {k: v for k, v in chosen.items() if k != 'min_segment_s'} == picked
    values = {}
    for shortest in (0.0, 0.6, 5.0):
        f = lopo.segment_figures(lopo.run_stream(
            lib, folds[0]['takes'], 'segment', zero, -math.inf, 1.0, 0,
            boundaries='switching', **picked, min_segment_s=shortest))
        values[shortest] = f['segment_accuracy'] + f['take_accuracy']
    assert values[0.0] == value and best == max(values.values())
    assert chosen['min_segment_s'] == min(k for k, v in values.items() if v == best)
    assert values[5.0] < values[0.0]       # 5 s swallows whole takes
    # merging a short segment with the next, chosen after that, the same way
    grid = ((0.0, 0.0), (1.5, 8.0), (30.0, 1e6))
    merged, top = lopo.choose_merge(folds, zero, chosen, 1.0, grid=grid, value=best)
    assert {k: v for k, v in merged.items() if k not in ('merge_s', 'merge_nats')} == chosen
    scored = {}
    for merge_s, merge_nats in grid:
        f = lopo.segment_figures(lopo.run_stream(
            lib, folds[0]['takes'], 'segment', zero, -math.inf, 1.0, 0,
            boundaries='switching', **chosen, merge_s=merge_s, merge_nats=merge_nats))
        scored[merge_s, merge_nats] = f['segment_accuracy'] + f['take_accuracy']
    assert scored[0.0, 0.0] == best and top == max(scored.values())
    assert (merged['merge_s'], merged['merge_nats']) == next(
        k for k in grid if scored[k] == top)
    assert scored[30.0, 1e6] < scored[0.0, 0.0]     # everything merged: takes lost


@pytest.mark.slow
def test_the_variance_scale_is_the_best_of_the_grid_by_take_and_window_accuracy(fold):
    lib, test = fold['lib'], fold['test'][::3]
    truth = np.array([lib.labels.index(t[0]) for t in test])
    folds = [{'lib': lib, 'takes': test, 'truth': truth, 'scores': lopo.take_scores(lib, test)}]
    zero = np.zeros(len(lib))
    grid = (1.0, 0.4, 1e4)
    picked, values = lopo.choose_variance_scale(folds, 'none', 1.0, grid=grid)
    for factor in grid:         # by hand: the library's view, its takes and its window stream
        wide = lib.with_variance_scale(factor)
        take = np.mean(np.argmax(lopo.take_scores(wide, test), axis=1) == truth)
        scores, right = lopo.counted_scores(lopo.run_stream(
            wide, test, 'window', zero, -math.inf, 1.0, 0, label_map=False), lib.labels)
        assert values[factor] == {'take_accuracy': take,
                                  'window_accuracy': np.mean(np.argmax(scores, 1) == right)}
    sums = {k: sum(v.values()) for k, v in values.items()}
    assert sums[picked] == max(sums.values()) and sums[1e4] < sums[1.0]    # far too wide
    assert lopo.choose_variance_scale(folds, 'none', 1.0, grid=(1.0, 1.0 + 1e-12))[0] == 1.0
    assert lopo.choose_variance_scale(folds, 'none', 1.0, grid=(1.0 + 1e-12, 1.0))[0] != 1.0
    scaled = lopo.scaled_fold(folds[0], picked)        # what calibrate goes on with
    assert scaled['lib'].records.get(SCALED, 1.0) == picked
    np.testing.assert_array_equal(scaled['scores'], lopo.take_scores(
        lib.with_variance_scale(picked), test))


@pytest.mark.slow
def test_the_calibration_record_reaches_the_engine(fold, tmp_path):
    lib = fold['lib']
    folder = tmp_path / 'lib'
    lib2 = Library([MotionModel(m.label, m.model, m.joint_names, m.rate_hz) for m in lib])
    from fhmm_ros.library import save_library
    save_library(folder, list(lib2))
    offsets = {x: 0.1 * k for k, x in enumerate(lib.labels)}
    add_models(folder, [], records={RECORD: {'offsets': offsets, 'lag_s': 0.2,
                                             'threshold': {'window': -7.5, 'segment': -3.0},
                                             'window_s': 1.0}})
    back = load_library(folder)
    for mode, expected in (('window', -7.5), ('segment', -3.0)):
        engine = StreamRecognizer(back, mode=mode, boundaries='labels' if mode == 'segment'
                                  else 'gap')
        assert engine.threshold == expected
        np.testing.assert_allclose(engine.offsets, [offsets[x] for x in back.labels])
    assert StreamRecognizer(back, mode='segment', boundaries='labels', window_s=1.0).lag == 6
    assert StreamRecognizer(back).window_scales == (1.0,)


@pytest.mark.slow
def test_a_stream_scored_over_two_window_lengths_is_the_engines_with_those_scales(fold):
    lib, test = fold['lib'], fold['test'][:4]
    offsets = np.zeros(len(lib))
    stream = lopo.run_stream(lib, test, 'window', offsets, window_s='1+2')
    engine = StreamRecognizer(lib, window_s=1.0, window_scales=(1, 2), min_duration_s=0.5,
                              offsets=offsets)
    order, k, results = lopo.stream_order(len(test), 0), 0, []
    for i in order:
        for y in test[i][3]:
            engine.push(k / lib.rate_hz, y)
            k += 1
            results.append(engine.current())
    by_stamp = {round(r.stamp * lib.rate_hz): r for r in results if r is not None}
    for stamp, _, label, score in stream['results']:
        r = by_stamp[round(stamp * lib.rate_hz)]
        assert (label, score) == (r.label, r.best_score)


def test_leave_class_out_counts_labels_given_to_motions_outside_the_library():
    rng = np.random.default_rng(1)
    models = []
    for label, mean in (('a', 0.0), ('b', 3.0), ('c', -3.0)):
        X = [rng.normal(mean, 0.3, (40, 2)) for _ in range(3)]
        models.append(MotionModel(label, GaussianHMM(n_states=2, n_iter=5,
                                                     random_state=0).fit(X), ('x', 'y'), 30.0))
    lib = Library(models)
    test = [(x, f'HDM_zz_{x}_{k}.amc', 'zz', rng.normal(m, 0.3, (60, 2)), None)
            for x, m in (('a', 0.0), ('b', 3.0), ('c', -3.0)) for k in range(2)]
    strict = {'threshold': {'segment': -5.0, 'window': -5.0}}
    out = lopo.leave_class_out(lib, test, np.zeros(3), strict, window_s=1.0)
    # each left-out class is 3 sd or more from the rest: far below -5 nats per frame
    assert out['takes'] == 6 and out['takes_labelled'] == 0 and out['window_labelled'] == 0
    lax = {'threshold': {'segment': -1e9, 'window': -1e9}}
    out = lopo.leave_class_out(lib, test, np.zeros(3), lax, window_s=1.0)
    assert out['takes_labelled'] == 6 and out['window_labelled'] == out['window_results'] > 0


def _first_takes(takes, n):
    """Return the first n takes of each class and performer, in their order."""
    counts, kept = {}, []
    for t in takes:
        counts[t[0], t[2]] = counts.get((t[0], t[2]), 0) + 1
        if counts[t[0], t[2]] <= n:
            kept.append(t)
    return kept


@pytest.mark.slow
def test_the_whole_protocol_and_the_calibration_it_writes_on_three_classes(
        fold, tmp_path, monkeypatch):
    # two grid points (one with an end-state hazard): the full grid is the protocol's, and
    # grid_points has its own test; here the protocol runs 13 calibrations
    monkeypatch.setattr(lopo, 'CONTINUOUS_GRID', {
        'switch': (1e-3,), 'scale': (0.03,), 'entry': ('start',), 'end_switch': (None, 1e-3)})
    monkeypatch.setattr(lopo, 'VARIANCE_GRID', (1.0, 0.3, 3.0))
    keep = ('hopBothLegs1hops', 'squat1Reps', 'throwBasketball')
    takes = _first_takes([t for t in fold['takes'] if t[0] in keep], 3)
    assert len(takes) == 27
    tiny = [lopo.Settings(kind='hmm', chains=1, states=5, iterations=5, min_covar=m)
            for m in (0.01, 0.1)]
    cache = tmp_path / 'cache'
    report = lopo.run(takes, tiny, windows=(1.0,), cache=cache)
    assert sorted(report['folds']) == ['bd', 'bk', 'dg']
    # the screen: the choice rule's figures alone, exactly as the protocol computes them
    screened = lopo.screen(takes, tiny, windows=(1.0,), cache=cache)
    assert screened['choice'] == report['choice']
    for p, f in report['folds'].items():
        assert sorted(screened['folds'][p]) == sorted(f['results'])
        for key, r in f['results'].items():
            got = screened['folds'][p][key]
            assert got['inner'] == pytest.approx(r['inner'], abs=1e-12)
            assert (got['take_right'], got['takes']) == (r['take_right_raw'], r['takes'])
            assert got['window'] == r['window']
    table = lopo.screen_markdown(screened)
    assert table.count('(chosen)') == 1 and f'{report["choice"]} (chosen)' in table
    for p, f in report['folds'].items():
        assert f['train'] == sorted({'bd', 'bk', 'dg'} - {p})
        assert f['nested_choice'] in f['results']
        for r in f['results'].values():
            assert r['takes'] == sum(t[2] == p for t in takes)
            assert 0 <= r['window']['right'] <= r['window']['results']
    halves = [lopo.run(takes, [s], windows=(1.0,), cache=cache) for s in tiny]   # cached
    merged = lopo.merge(halves)
    assert merged['choice'] == report['choice']
    for p, f in report['folds'].items():
        assert merged['folds'][p]['nested_choice'] == f['nested_choice']
        assert sorted(merged['folds'][p]['results']) == sorted(f['results'])
    summary = lopo.summaries(report)
    assert report['choice'] in summary and 'nested' in summary
    text = lopo.markdown(report)
    assert '(chosen)' in text and 'Nested picks' in text
    # segment mode ranked by its own inner figure: the sums of the results' inner_switching
    seg = lopo.segment_choice(report)
    for key in seg['sums']:
        assert seg['sums'][key] == pytest.approx(sum(
            f['results'][key]['inner_switching'] for f in report['folds'].values()))
    assert seg['sums'][seg['choice']] == max(seg['sums'].values())
    assert 'Segment mode ranked by its own inner figure' in text
    chosen = tiny[[s.name in report['choice'] for s in tiny].index(True)]
    lib = lopo.train_models(takes, chosen, tmp_path / 'all')
    sided = replace(chosen, either_side=('squat1Reps',))     # calibrated on the two sides
    record = lopo.write_calibration(lib.path, takes, sided, window_s=1.0, cache=cache,
                                    label_map=True)
    back = load_library(lib.path)
    assert back.records[RECORD]['threshold'] == record['threshold']
    assert record['either_side'] == ['squat1Reps']           # recognition scores with it
    assert back.recognition_view()['squat1Reps'].states == 2 * back['squat1Reps'].states
    assert back.recognition_view()['hopBothLegs1hops'].states == back['hopBothLegs1hops'].states
    assert record['variance_scale'] in lopo.VARIANCE_GRID     # recognition scores with it
    assert back.recognition_view().records.get(SCALED, 1.0) == record['variance_scale']
    assert [m.label for m in back] == [m.label for m in lib]      # models untouched
    engine = StreamRecognizer(back, mode='window', window_s=1.0)
    assert engine.threshold == record['threshold']['window'] > -math.inf
    # a label map fitted on the three folds' held-out windows, kept only if it beats the
    # argmax cross-fitted over them; window mode then decides by it
    fig = record['window_map_figures']
    assert fig['penalty'] in lopo.MAP_PENALTIES and 0.0 <= fig['crossfit_accuracy'] <= 1.0
    assert fig['kept'] == (fig['crossfit_accuracy'] > fig['unmapped_accuracy'])
    assert ('window_map' in record) == fig['kept'] == (engine.label_map is not None)
    cont = StreamRecognizer(back, mode='continuous', window_s=1.0)   # chosen on held-out folds
    assert cont.continuous == record['continuous'] and set(record['continuous']) == {
        'switch', 'scale', 'entry', 'end_switch'}
    assert cont.threshold == record['threshold']['continuous'] > -math.inf
    cut = StreamRecognizer(back, mode='segment', boundaries='switching')
    assert cut.continuous == record['segment_switching'] and set(
        record['segment_switching']) == {'switch', 'scale', 'entry', 'end_switch',
                                         'min_segment_s', 'merge_s', 'merge_nats'}
    assert cut.min_segment_s == record['segment_switching']['min_segment_s'] in (
        lopo.MIN_SEGMENT_GRID)
    for p, f in report['folds'].items():
        r = f['results'][f['nested_choice']]
        seg = r['segment_switching']
        assert 0 <= seg['segments_right'] <= seg['segments'] and seg['takes'] == r['takes']
        assert r['segment_switching_parameters']['scale'] in lopo.CONTINUOUS_GRID['scale']
        assert 0 <= r['continuous']['right'] <= r['continuous']['results']
        assert r['continuous']['results'] == r['window']['results']   # the same schedule
        assert r['continuous_parameters']['switch'] in lopo.CONTINUOUS_GRID['switch']
        assert r['continuous_parameters']['end_switch'] in lopo.CONTINUOUS_GRID['end_switch']
        filter_part = dict(r['segment_switching_parameters'])
        assert filter_part.pop('min_segment_s') in lopo.MIN_SEGMENT_GRID
        assert (filter_part.pop('merge_s'), filter_part.pop('merge_nats')) in lopo.MERGE_GRID
        assert filter_part in list(lopo.grid_points())
        assert r['window_map'] is None and 'window_unmapped' not in r   # no label map asked
        assert r['variance_scale'] in lopo.VARIANCE_GRID        # chosen on the inner folds
        assert r['inner'] == pytest.approx(r['inner_variance_scale'][r['variance_scale']])
        assert 0.0 <= r['inner_switching'] <= 2.0 and set(r['inner']) == {
            'take_accuracy', 'window_accuracy'}          # the choice rule's figures only
    assert 'continuous' in text and 'segment (switching)' in text
    with pytest.raises(ValueError, match='not the calibrated'):   # other settings
        lopo.write_calibration(fold['lib'].path, takes, chosen, window_s=1.0, cache=cache)
    with pytest.raises(ValueError, match='not the calibrated'):   # not trained per second
        lopo.write_calibration(lib.path, takes, replace(chosen, states_per_s=5.0),
                               window_s=1.0, cache=cache)
    with pytest.raises(ValueError, match='started EM random'):   # not from segments
        lopo.write_calibration(lib.path, takes, replace(chosen, init='segments'),
                               window_s=1.0, cache=cache)
    with pytest.raises(ValueError, match='is not recentred'):   # trained as they are
        lopo.write_calibration(lib.path, takes, replace(chosen, recentre=True),
                               window_s=1.0, cache=cache)
    with pytest.raises(ValueError, match='variance floor'):   # one floor, not per feature
        lopo.write_calibration(lib.path, takes, replace(chosen, floor_relative=0.25),
                               window_s=1.0, cache=cache)
    with pytest.raises(ValueError, match='scores frames by Gaussian'):   # not a Student-t
        lopo.write_calibration(lib.path, takes, replace(chosen, emission_dof=10.0),
                               window_s=1.0, cache=cache)
    relative = replace(chosen, floor_relative=0.25)
    per_feature = lopo.train_models(takes, relative, tmp_path / 'relative')
    lopo.check_trained_as(per_feature, relative)
    for other in (chosen, replace(relative, floor_relative=0.5),
                  replace(relative, min_covar=1e6)):   # bound above the floors it has
        with pytest.raises(ValueError, match='variance floor'):
            lopo.check_trained_as(per_feature, other)
    others = lopo.train_models([t for t in takes if t[0] != keep[0]], chosen, tmp_path / 'x')
    with pytest.raises(ValueError, match='labels'):
        lopo.write_calibration(others.path, takes, chosen, window_s=1.0, cache=cache)
    # end to end: dg's fold library, calibrated on its training performers alone and scored
    # on dg as the recognizer scores a library (evaluate_library), gives that fold's figures
    fold_dg = report['folds']['dg']
    pick = tiny[[s.name in fold_dg['nested_choice'] for s in tiny].index(True)]
    train = [t for t in takes if t[2] != 'dg']
    own = lopo.train_models(train, pick, tmp_path / 'fold_dg')
    lopo.write_calibration(own.path, train, pick, window_s=1.0, cache=cache)
    scored = heldout.evaluate(load_library(own.path).recognition_view(),
                              [t for t in takes if t[2] == 'dg'])['performers']['dg']
    for key in ('take_right', 'window', 'segment_switching', 'continuous'):
        assert scored[key] == fold_dg['results'][fold_dg['nested_choice']][key], key


def test_segment_modes_own_pick_ranks_by_the_inner_switching_figure(monkeypatch):
    """Each fold picks by its inner_switching; the pooled figures are of those picks."""
    def result(inner_switching, right):
        segments = [{'right': i < right, 'take_right': i < right} for i in range(4)]
        return {'inner_switching': inner_switching, 'switching': segments}

    report = {'folds': {'a': {'results': {'x': result(1.9, 4), 'y': result(1.8, 1)}},
                        'b': {'results': {'x': result(1.7, 2), 'y': result(1.85, 3)}}}}
    seen = []

    def fake_summary(results):
        seen.append(results)
        right = sum(s['right'] for r in results for s in r['switching'])
        return {'switching_segment_accuracy': right / 8, 'switching_segments': 8,
                'switching_segment_take_accuracy': right / 8}

    monkeypatch.setattr(lopo, 'switching_summary', fake_summary)   # pooling: own tests
    seg = lopo.segment_choice(report)
    assert seg['sums'] == pytest.approx({'x': 3.6, 'y': 3.65})
    assert seg['choice'] == 'y' and seg['nested'] == {'a': 'x', 'b': 'y'}
    assert seen == [[report['folds']['a']['results']['x'], report['folds']['b']['results']['y']]]
    assert seg['figures']['switching_segment_accuracy'] == 7 / 8
    del report['folds']['b']['results']['y']['inner_switching']      # an older report
    assert lopo.segment_choice(report) is None


def test_a_label_map_is_kept_only_where_it_beats_the_argmax_across_folds():
    rng = np.random.default_rng(5)
    labels = ('a', 'b', 'c')

    def fold(biased):
        truth = rng.integers(0, 3, 300)
        scores = rng.normal(0.0, 1.0, (300, 3))
        scores[np.arange(300), truth] += 2.0
        if biased:       # every fold: model c wins class a's windows
            a = truth == 0
            scores[a, 2] = scores[a, 0] + 1.0
        return scores, truth

    helped = lopo.choose_label_map(labels, [fold(True) for _ in range(3)])
    assert helped['kept'] and helped['crossfit_accuracy'] > helped['unmapped_accuracy']
    assert helped['penalty'] in lopo.MAP_PENALTIES
    assert sorted(helped['map'].labels) == sorted(labels)
    # no bias to learn: a map cannot beat the argmax of scores that are already right
    plain = lopo.choose_label_map(labels, [fold(False) for _ in range(3)])
    assert plain['unmapped_accuracy'] > 0.8
    one = lopo.choose_label_map(labels, [fold(True)])     # nothing to cross-fit on
    assert not one['kept'] and math.isnan(one['crossfit_accuracy'])


def test_the_screen_refuses_what_it_does_not_compute(capsys):
    from fhmm_ros.tools import evaluate_lopo
    for extra in (['--label-map'], ['--normalisers', 'median'], ['--merge', 'x.json'],
                  ['--calibrate', 'lib']):
        with pytest.raises(SystemExit) as exit_:
            evaluate_lopo.main(['no_data', '--screen', *extra])
        assert exit_.value.code == 2
        assert '--screen takes no' in capsys.readouterr().err


class _Named:
    def __init__(self, names):
        self.joint_names = tuple(names)


def test_unscored_joints_share_the_fold_training_and_score_the_marginal(tmp_path):
    u = lopo.Settings(**lopo.parse_settings('hmm:3@0.03+t5+uj1'))
    t = lopo.Settings(**lopo.parse_settings('hmm:3@0.03+t5'))
    assert u.unscored == ('j1',) and u.record()['unscored'] == ['j1']
    assert u.name == 'HMM-3 floor 0.03, Student-t 5, not scoring j1'
    assert u.training_record() == t.training_record()
    rng = np.random.default_rng(1)
    X = np.cumsum(rng.normal(0, 0.05, (40, 3)), axis=0)
    takes = [('a', 'HDM_bd_a_1', 'bd', X, _Named(['j0', 'j1', 'j2']))]
    assert lopo.fingerprint(u, takes) == lopo.fingerprint(t, takes)   # one training
    model = GaussianHMM(n_states=3, n_iter=3, random_state=0).fit([X])
    folder = tmp_path / f'hmm-{lopo.fingerprint(t, takes)}'
    save_library(folder, [MotionModel('a', model, ('j0', 'j1', 'j2'), 30.0)])
    from fhmm_ros.experiments import provenance
    (folder / lopo.TRAINED_BY).write_text(provenance.training_code())
    lib = lopo.fold_library(takes, u, tmp_path)
    assert lib.joint_names == ('j0', 'j2') and lib.emission == Emission(5.0)
    cut = lopo.scored_takes(lib, takes)
    assert np.array_equal(cut[0][3], X[:, [0, 2]]) and lopo.scored_takes(lib, cut) == cut
    sliced = GaussianHMM(n_states=3)                  # the oracle: the model sliced by hand
    sliced.startprob_, sliced.transmat_ = model.startprob_, model.transmat_
    sliced.means_, sliced.covars_ = model.means_[:, [0, 2]], model.covars_[:, [0, 2]]
    assert lopo.take_scores(lib, takes)[0, 0] == pytest.approx(
        Emission(5.0).score(sliced, X[:, [0, 2]]) / 40, rel=1e-12)
    with pytest.raises(ValueError, match='no channels'):
        lopo.scored_takes(lib, [('a', 'n', 'bd', X[:, :2], _Named(['j0', 'j1']))])
    with pytest.raises(ValueError, match='tilt channels'):
        lopo.parse_settings('hmm:3@0.03+ubody_tilt_x')
    with pytest.raises(ValueError, match='no joints'):
        lopo.fold_library(takes, replace(u, unscored=('zz',)), tmp_path)
