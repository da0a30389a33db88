"""The train tool: datasets and bags in, a valid library with honest provenance out."""
import io
import pathlib
import sys

from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot, Motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import train
from fhmm_ros.training import build, data as tdata
import numpy as np
import pytest

SMALL = ['--states', '5', '--iterations', '4', '--quiet']
LABELS = ['squat1Reps', 'hopBothLegs1hops']


def synthetic(label, n, rng, frames=40):
    """Return n noisy sine takes of a label on the robot's joints."""
    joints = load_robot().joint_names
    t = np.arange(frames)[:, None] / 30.0
    freq = 1.0 if label == 'slow' else 3.0
    return [Motion(joint_names=joints, rate=30.0, label=label, source=f'{label}_{k}',
                   positions=np.sin(2 * np.pi * freq * t + np.arange(len(joints)))
                   + rng.normal(0, 0.05, (frames, len(joints)))) for k in range(n)]


@pytest.fixture(scope='module')
def dataset_library(hdm05_root, tmp_path_factory):
    out = tmp_path_factory.mktemp('trained') / 'lib'
    rc = train.main([str(hdm05_root), '--out', str(out), '--labels', *LABELS,
                     '--exemplars', '3', '--seed', '4', *SMALL])
    assert rc == 0
    return out


def test_dataset_training_writes_one_model_per_label_with_provenance(dataset_library):
    lib = load_library(dataset_library)
    assert lib.labels == sorted(LABELS)
    for m in lib:
        p = m.provenance
        assert len(p['takes']) == 3 and all(t.endswith('.amc') for t in p['takes'])
        assert (p['iterations'], p['seed'], p['exemplars']) == (4, 4, 3)
        assert m.label in p['takes'][0] and p['data'] == 'hdm05'
        assert np.isfinite(p['final_log_likelihood'])
        assert (m.chains, m.states) == (2, 5)


def test_hdm05_training_carries_its_licence_and_attribution(dataset_library):
    lib = load_library(dataset_library)
    assert all(m.licence == 'CC-BY-SA-3.0' for m in lib)
    assert 'Müller' in lib.attribution


def test_final_log_likelihood_is_that_of_the_saved_parameters(dataset_library, hdm05_root):
    from fhmm_ros.mocap import load_motion
    m = load_library(dataset_library)['squat1Reps']
    takes = [load_motion(hdm05_root / 'squat1Reps' / t) for t in m.provenance['takes']]
    total = sum(m.model.score(x.positions) for x in takes)
    assert total == pytest.approx(m.provenance['final_log_likelihood'], rel=1e-9)


def test_parallel_jobs_give_the_same_models(tmp_path):
    rng = np.random.default_rng(0)
    data = {k: [(m.source, m) for m in synthetic(k, 3, rng)] for k in ('slow', 'fast')}
    kwargs = {'states': 4, 'iterations': 3, 'progress': False}
    one = build.train_library(data, tmp_path / 'one', jobs=1, **kwargs)
    two = build.train_library(data, tmp_path / 'two', jobs=2, **kwargs)
    for a, b in zip(one, two):
        assert pathlib.Path(a.file).read_bytes() == pathlib.Path(b.file).read_bytes()


def test_exemplars_are_a_seeded_draw(tmp_path):
    items = [(f't{k}', None) for k in range(10)]
    first = tdata.choose_exemplars(items, 4, 0, 'x')
    assert first == tdata.choose_exemplars(items, 4, 0, 'x')
    assert first != tdata.choose_exemplars(items, 4, 1, 'x')
    assert len(first) == 4 and tdata.choose_exemplars(items, 'all', 0, 'x') == items


def test_take_shorter_than_the_chain_is_an_error_naming_it_or_skipped(tmp_path, capsys):
    rng = np.random.default_rng(1)
    takes = synthetic('slow', 2, rng) + synthetic('slow', 1, rng, frames=3)
    data = {'slow': [(f'take{k}', m) for k, m in enumerate(takes)]}
    with pytest.raises(tdata.TrainingError, match='take2 has 3 frames'):
        build.train_library(data, tmp_path / 'lib', states=4, iterations=2, progress=False)
    lib = build.train_library(data, tmp_path / 'lib', states=4, iterations=2, progress=False,
                              short_takes='skip')
    assert lib['slow'].provenance['skipped_short_takes'] == ['take2']
    assert 'skipping take take2' in capsys.readouterr().err


def test_states_per_second_gives_long_motions_more_states(tmp_path, capsys):
    rng = np.random.default_rng(3)
    data = {'slow': [(m.source, m) for m in synthetic('slow', 3, rng, frames=90)],   # 3 s
            'fast': [(m.source, m) for m in synthetic('fast', 2, rng, frames=30)]}   # 1 s
    assert build.states_of(data, 4) == {'slow': 4, 'fast': 4}
    assert build.states_of(data, 4, 2.5) == {'slow': 8, 'fast': 4}     # round(7.5), at least 4
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', states=4, iterations=2,
                              progress=False, states_per_s=2.5)
    assert (lib['slow'].states, lib['fast'].states) == (8, 4)
    assert lib['slow'].provenance['states_per_s'] == 2.5
    with pytest.raises(tdata.TrainingError, match='positive'):
        build.states_of(data, 4, 0.0)
    with pytest.raises(tdata.TrainingError, match=r'slow: 1 chains x 75 states \(25 states/s'):
        build.train_library(data, tmp_path / 'big', kind='hmm', states=4, iterations=1,
                            progress=False, states_per_s=25)   # the library could not load
    with pytest.raises(SystemExit):
        train.main(['x', '--out', str(tmp_path / 'b'), '--select', 'bic',
                    '--states-per-second', '3'])
    assert '--states-per-second sizes a plain library' in capsys.readouterr().err


def test_hmm_option_trains_single_chain_models(tmp_path):
    rng = np.random.default_rng(2)
    data = {'fast': [(m.source, m) for m in synthetic('fast', 2, rng)]}
    lib = build.train_library(data, tmp_path / 'lib', kind='hmm', chains=3, states=4,
                              iterations=2, progress=False)
    assert (lib['fast'].kind, lib['fast'].chains) == ('hmm', 1)


def test_bags_train_by_recorded_label_or_by_the_given_one(tmp_path):
    rng = np.random.default_rng(3)
    bag = tmp_path / 'demo_bag'
    write_bag(synthetic('slow', 2, rng) + synthetic('fast', 2, rng), bag)
    rc = train.main(['--bag', str(bag), '--out', str(tmp_path / 'by_bag'), *SMALL])
    assert rc == 0
    lib = load_library(tmp_path / 'by_bag')
    assert lib.labels == ['fast', 'slow'] and lib.joint_names == load_robot().joint_names
    assert lib['slow'].provenance['takes'] == ['demo_bag[0]', 'demo_bag[1]']
    rc = train.main(['--bag', str(bag), '--label', 'any', '--out', str(tmp_path / 'one'),
                     *SMALL])
    assert rc == 0 and load_library(tmp_path / 'one').labels == ['any']


def test_folder_of_bags_per_label(tmp_path):
    rng = np.random.default_rng(4)
    for label in ('slow', 'fast'):
        for k, motion in enumerate(synthetic(label, 2, rng)):
            write_bag([motion], tmp_path / 'bags' / label / f'{label}{k}')
    rc = train.main([str(tmp_path / 'bags'), '--out', str(tmp_path / 'lib'), *SMALL])
    assert rc == 0
    lib = load_library(tmp_path / 'lib')
    assert lib.labels == ['fast', 'slow'] and len(lib['fast'].provenance['takes']) == 2


class Terminal(io.StringIO):
    """A stderr that says it is a terminal, so tqdm draws."""

    def isatty(self):
        return True


@pytest.mark.parametrize('jobs', [1, 2])
def test_progress_draws_every_model_and_em_iteration_on_a_terminal(tmp_path, monkeypatch,
                                                                   jobs):
    rng = np.random.default_rng(5)
    data = {k: [(m.source, m) for m in synthetic(k, 2, rng)] for k in ('slow', 'fast')}
    monkeypatch.setattr(sys, 'stderr', Terminal())
    build.train_library(data, tmp_path / 'lib', states=4, iterations=3, jobs=jobs)
    text = sys.stderr.getvalue()
    assert 'train' in text and '2/2' in text                 # the overall bar, finished
    for label in ('slow', 'fast'):                           # a bar per fit, with its LL
        assert any(label in x and '3/3' in x and 'LL' in x for x in text.split('\r'))


def test_no_progress_output_without_a_terminal_or_with_quiet(tmp_path, capsys, monkeypatch):
    rng = np.random.default_rng(5)
    data = {k: [(m.source, m) for m in synthetic(k, 2, rng)] for k in ('slow', 'fast')}
    build.train_library(data, tmp_path / 'lib', states=4, iterations=3)
    assert capsys.readouterr().err == ''
    for k, (_, m) in enumerate(data['slow']):
        write_bag([m], tmp_path / f'bag{k}')
    monkeypatch.setattr(sys, 'stderr', Terminal())
    rc = train.main(['--bag', str(tmp_path / 'bag0'), '--bag', str(tmp_path / 'bag1'),
                     '--label', 'slow', '--out', str(tmp_path / 'lib2'), *SMALL])
    assert rc == 0 and sys.stderr.getvalue() == ''


def test_unusable_input_exits_with_an_error_message(tmp_path, capsys):
    assert train.main([str(tmp_path), '--out', str(tmp_path / 'lib'), '--quiet']) == 1
    assert 'train: error' in capsys.readouterr().err
