"""evaluate_library scores one library as the recognizer node does, on any performers' takes."""
import dataclasses
import json
import math

from fhmm_ros.core.engine import calibration, StreamRecognizer
from fhmm_ros.experiments import heldout, lopo
from fhmm_ros.library import Library, load_library
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.mocap.robot import load_robot
from fhmm_ros.mocap.sides import mirror_plan
from fhmm_ros.tools import classify, evaluate_library
from fhmm_ros.training.data import joints_only
import numpy as np
import pytest

PERFORMER = 'bk'
SKIPPED = 'hopBothLegs1hops'      # a class with takes too short to train on: not all seen


@pytest.fixture(scope='module')
def view():
    return load_library().recognition_view()


@pytest.fixture(scope='module')
def subset(hdm05_root, tmp_path_factory):
    """Return a dataset folder of links to two takes per class of one performer (no copies)."""
    root = tmp_path_factory.mktemp('heldout_subset')
    (root / 'asf').symlink_to(hdm05_root / 'asf')
    for folder in sorted(p for p in hdm05_root.iterdir() if p.is_dir() and p.name != 'asf'):
        if folder.name == SKIPPED:
            continue
        (root / folder.name).mkdir()
        for take in sorted(folder.glob(f'HDM_{PERFORMER}_*.amc'))[:2]:
            (root / folder.name / take.name).symlink_to(take)
    return root


def test_the_calibration_is_the_one_the_engine_reads_from_the_record(view):
    record = view.records['recognition']
    calib = heldout.record_calibration(view)
    offsets, thresholds = calibration(view)
    np.testing.assert_array_equal(calib['offsets'], offsets)
    assert calib['threshold'] == thresholds and set(thresholds) == set(heldout.MODES)
    assert calib['variance_scale'] == record['variance_scale']
    assert calib['segment_switching'] == record['segment_switching']
    assert heldout.record_window(view) == pytest.approx(
        [record['window_s'] * s for s in record['window_scales']])


def test_a_library_without_a_record_is_scored_with_no_calibration(view):
    bare = Library(view.models)
    calib = heldout.record_calibration(bare)
    assert calib['threshold'] == {m: -math.inf for m in heldout.MODES}
    assert not calib['offsets'].any() and calib['by_quantile'] == {}
    assert calib['variance_scale'] == 1.0 and calib['lag_s'] is None
    assert heldout.record_window(bare) == (heldout.NO_RECORD_WINDOW_S,)


def test_takes_outside_the_library_of_other_performers_or_seen_are_left_out(view):
    trained = view.models[0].provenance['takes'][0]
    who = lopo.performer_of(trained)
    takes = [(view.labels[0], trained, who), (view.labels[1], 'HDM_zz_new_001.amc', 'zz'),
             ('danceTango', 'HDM_zz_danceTango_001.amc', 'zz'),
             (view.labels[2], 'HDM_yy_x_001.amc', 'yy')]
    kept, left = heldout.split_takes(view, takes, performers=[who, 'zz'])
    assert kept == takes[:2]
    assert left == {'outside the library': ['HDM_zz_danceTango_001.amc'],
                    'other performers': ['HDM_yy_x_001.amc']}
    kept, left = heldout.split_takes(view, takes, performers=[who, 'zz'], exclude_seen=True)
    assert kept == takes[1:2] and left['seen'] == [trained]


def _node_engine_window_right(lib, takes, seed):
    """Stream the takes as the protocol does through an engine made as the node makes it."""
    record = lib.records['recognition']
    engine = StreamRecognizer(lib, mode='window', window_s=record['window_s'],
                              min_duration_s=0.5)      # scales, threshold: the library's
    rate, k, last, right, counted = lib.rate_hz, 0, -math.inf, 0, 0
    for i in lopo.stream_order(len(takes), seed):
        label, _, _, X, motion = takes[i]
        X = X[:, [motion.joint_names.index(n) for n in lib.joint_names]]
        start = k / rate
        for y in X:
            stamp = k / rate
            engine.push(stamp, y)
            if stamp - last >= 0.1 - 1e-9:
                result = engine.current()
                if result is not None:
                    last = stamp
                    if stamp >= start + 1.0 - 1e-9:
                        counted += 1
                        right += result.label == label
            k += 1
    return right, counted


def mirrored(takes):
    """Return the takes mirrored left to right: motions the library did not see as such."""
    names = takes[0][4].joint_names
    source, sign = mirror_plan(names, load_robot())
    return [(label, name, who, X[:, source] * sign, m) for label, name, who, X, m in takes]


def test_window_figures_are_the_node_engine_on_the_same_stream(view, subset):
    takes = mirrored(lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt))
    report = heldout.evaluate(view, takes, seed=3)
    assert list(report['performers']) == [PERFORMER]
    window = report['performers'][PERFORMER]['window']
    assert (window['right'], window['results']) == _node_engine_window_right(view, takes, 3)
    assert 100 < window['results'] and 0.5 * window['results'] < window['right'] < window[
        'results']     # a stream with errors, so the window lengths and widths matter


def test_the_tool_loads_the_takes_as_the_protocol_does(view, subset):
    ours, left = heldout.load(subset, view)
    theirs = lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt)
    assert left == {} and [t[:3] for t in ours] == [t[:3] for t in theirs]
    for a, b in zip(ours, theirs):
        np.testing.assert_array_equal(a[3], b[3])


def test_take_figures_are_what_classify_prints_for_the_files(view, subset):
    takes = lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt)
    report = heldout.evaluate(view, takes)
    files = sorted(subset.glob('*/*.amc'))
    labels = [row['label'] for take in files for row in classify.classify_file(view, take)]
    r = report['performers'][PERFORMER]
    assert r['takes'] == len(takes) == len(files) == 20
    assert r['take_right'] == sum(a == f.parent.name for a, f in zip(labels, files))
    assert report['seen'] == len(takes)      # the default library was trained on them all


def test_a_library_not_trained_on_the_takes_counts_none_seen(view, subset):
    forgot = Library([dataclasses.replace(m, provenance={**m.provenance, 'takes': []})
                      for m in view.models], records=view.records)
    takes = lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt)[:4]
    report = heldout.evaluate(forgot, takes, leave_out=True)
    text = heldout.markdown(report)
    assert report['seen'] == 0 and 'training data' not in text
    lco = report['performers'][PERFORMER]['leave_class_out']
    assert lco['takes'] == 4 and f'{100 * lco["takes_labelled"] / 4:.1f} % of takes' in text


def test_the_tool_writes_the_table_and_json_and_refuses_an_empty_selection(subset, tmp_path,
                                                                           capsys):
    out, md = tmp_path / 'r.json', tmp_path / 'r.md'
    assert evaluate_library.main([str(subset), '--quiet', '--out', str(out),
                                  '--markdown', str(md)]) == 0
    text = capsys.readouterr().out
    assert text == md.read_text()
    assert '20 of the 20 takes are in the library' in text and f'| {PERFORMER} | ' in text
    report = json.loads(out.read_text())
    assert report['summary']['takes'] == 20 and report['left_out'] == {}
    assert evaluate_library.main([str(subset), '--quiet', '--exclude-seen']) == 2
    assert 'no takes left to score' in capsys.readouterr().err
    assert evaluate_library.main([str(subset), '--quiet', '--performers', 'zz']) == 2
    assert evaluate_library.main([str(tmp_path / 'nowhere')]) == 2
    assert evaluate_library.main([str(subset), '--models', str(tmp_path)]) == 2
    assert 'evaluate_library:' in capsys.readouterr().err


def test_unreadable_takes_and_classes_outside_the_library_are_left_out_and_counted(
        subset, tmp_path, capsys):
    root = tmp_path / 'data'
    root.mkdir()
    for entry in subset.iterdir():
        if entry.name != 'squat1Reps':
            (root / entry.name).symlink_to(entry)
    (root / 'squat1Reps').mkdir()       # its takes, and one that cannot be read
    for take in (subset / 'squat1Reps').iterdir():
        (root / 'squat1Reps' / take.name).symlink_to(take)
    (root / 'squat1Reps' / f'HDM_{PERFORMER}_squat1Reps_999_120.amc').write_text('garbage\n')
    (root / 'danceTango').mkdir()
    (root / 'danceTango' / f'HDM_{PERFORMER}_danceTango_001_120.amc').write_text('1\n')
    out = tmp_path / 'r.json'
    assert evaluate_library.main([str(root), '--quiet', '--out', str(out)]) == 0
    report = json.loads(out.read_text())
    assert report['left_out'] == {'outside the library': 1, 'unreadable': 1}
    assert report['takes'] == 20
    assert f'unreadable: HDM_{PERFORMER}_squat1Reps_999_120.amc' in capsys.readouterr().err
    takes, left = heldout.load(root, load_library(), ['zz'])
    assert takes == [] and len(left['other performers']) == 21


def test_a_bag_of_the_takes_gives_the_figures_of_the_takes(view, subset, tmp_path):
    takes = lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt)
    write_bag([t[4] for t in takes], tmp_path / 'alice')
    from_bag, left, lib = heldout.load_bags([tmp_path / 'alice'], view)
    assert left == {} and lib is view and [t[0] for t in from_bag] == [t[0] for t in takes]
    ours = heldout.evaluate(lib, from_bag, seed=2)['performers']['alice']
    theirs = heldout.evaluate(view, takes, seed=2)['performers'][PERFORMER]
    for key in ('take_right', 'window', 'segment_switching', 'continuous'):
        assert ours[key] == theirs[key], key


def test_a_bag_without_the_tilt_is_scored_by_the_joints_alone(view, subset, tmp_path, capsys):
    takes = lopo.load_takes(subset, rate=view.rate_hz, tilt=view.observes_tilt)[:6]
    write_bag([joints_only(t[4]) for t in takes], tmp_path / 'bob')
    (tmp_path / 'broken').mkdir()
    from_bag, left, lib = heldout.load_bags([tmp_path / 'bob', tmp_path / 'broken'], view)
    assert not lib.observes_tilt and list(left) == ['unreadable'] and len(from_bag) == 6
    window = heldout.evaluate(lib, from_bag)['performers']['bob']['window']
    alone = heldout.evaluate(view.without_tilt(), takes)['performers'][PERFORMER]['window']
    assert window == alone
    out = tmp_path / 'r.json'
    assert evaluate_library.main([str(tmp_path / 'bob'), '--quiet', '--out', str(out)]) == 0
    assert 'the joints alone' in capsys.readouterr().out
    assert json.loads(out.read_text())['body_tilt'] is False
    assert evaluate_library.main([str(subset), str(tmp_path / 'bob'), '--quiet',
                                  '--out', str(out)]) == 0      # a dataset and a bag
    report = json.loads(out.read_text())
    assert sorted(report['performers']) == sorted(['bob', PERFORMER]) and report['takes'] == 26
    with pytest.raises(SystemExit) as stop:
        evaluate_library.main(['--quiet'])                      # no input
    assert stop.value.code == 2
