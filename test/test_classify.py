"""The classify tool prints one correct JSON object per input with the default library."""
import json
import subprocess
import sys

from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import classify
import numpy as np
import pytest


def sample_takes(root, per_class):
    """Return the first and last takes of every class folder (at most per_class each)."""
    takes = []
    for folder in sorted(p for p in root.iterdir() if p.is_dir() and p.name != 'asf'):
        files = sorted(folder.glob('*.amc'))
        takes += [files[0], files[-1]][:per_class]
    return takes


def test_default_library_labels_hdm05_takes_correctly(hdm05_root, capsys):
    takes = sample_takes(hdm05_root, 2)
    assert classify.main([str(t) for t in takes]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r['file'] for r in rows] == [str(t) for t in takes]
    labels = load_library().labels
    for row in rows:
        assert set(row) == {'file', 'label', 'log_likelihoods'}
        assert list(row['log_likelihoods']) == labels
        assert row['label'] == max(row['log_likelihoods'], key=row['log_likelihoods'].get)
    correct = sum(r['label'] == r['file'].split('/')[-2] for r in rows)
    assert correct == len(rows), [(r['file'], r['label']) for r in rows]


def test_log_likelihoods_are_per_frame(hdm05_root, capsys):
    take = sample_takes(hdm05_root, 1)[0]
    classify.main([str(take)])
    row = json.loads(capsys.readouterr().out)
    lib = load_library().recognition_view()           # without the joints it leaves unscored
    motion = load_motion(take, tilt=lib.observes_tilt)
    X = lib.observations(np.asarray(motion.positions)[:, lib.columns(motion.joint_names)])
    expected = lib[row['label']].score(X) / len(X)    # frames scored by the library's emission
    assert row['log_likelihoods'][row['label']] == pytest.approx(expected)


def test_a_bag_of_several_takes_gives_one_line_per_take(hdm05_root, tmp_path, capsys):
    takes = [load_motion(t) for t in sample_takes(hdm05_root, 1)[:3]]
    write_bag(takes, tmp_path / 'three')
    assert classify.main([str(tmp_path / 'three')]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r['segment'] for r in rows] == [0, 1, 2]
    assert [r['label'] for r in rows] == [t.label for t in takes]


def test_unreadable_input_is_reported_and_the_others_still_printed(hdm05_root, tmp_path, capsys):
    bad = tmp_path / 'bad.amc'
    bad.write_text('garbage\n')
    good = sample_takes(hdm05_root, 1)[0]
    assert classify.main([str(bad), str(good)]) == 1
    captured = capsys.readouterr()
    assert 'bad.amc' in captured.err and len(captured.out.splitlines()) == 1


def test_module_runs_as_a_program(hdm05_root, tmp_path):
    take = sample_takes(hdm05_root, 1)[0]
    proc = subprocess.run([sys.executable, '-m', 'fhmm_ros.tools.classify', str(take)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)['label'] == take.parent.name


def test_either_side_scores_listed_classes_by_the_model_and_its_mirror_image(hdm05_root, capsys):
    take = hdm05_root / 'lieDownFloor' / sorted(
        p.name for p in (hdm05_root / 'lieDownFloor').glob('*.amc'))[0]
    assert classify.main([str(take), '--either-side', 'lieDownFloor', 'squat1Reps']) == 0
    both = json.loads(capsys.readouterr().out)['log_likelihoods']
    assert classify.main([str(take), '--either-side', 'none']) == 0
    plain = json.loads(capsys.readouterr().out)['log_likelihoods']
    lib = load_library().recognition_view().with_either_side(['lieDownFloor', 'squat1Reps'])
    motion = load_motion(take, tilt=lib.observes_tilt)
    X = lib.observations(np.asarray(motion.positions)[:, lib.columns(motion.joint_names)])
    for label in ('lieDownFloor', 'squat1Reps'):
        assert both[label] == pytest.approx(lib[label].score(X) / len(X))
        assert both[label] >= plain[label] - np.log(2) / len(X) - 1e-9   # the mixture's floor
    assert {k: v for k, v in both.items() if k not in ('lieDownFloor', 'squat1Reps')} == {
        k: v for k, v in plain.items() if k not in ('lieDownFloor', 'squat1Reps')}
    assert classify.main([str(take), '--either-side', 'squatTypo']) == 1
    assert "no models labelled ['squatTypo']" in capsys.readouterr().err
