"""The training layer: one factory, one fit policy, one runner; same models on every runner."""
import io
import pathlib
import sys

from fhmm_ros.core import FactorialHMM, GaussianHMM
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot, Motion
from fhmm_ros.mocap.bag import write_bag
from fhmm_ros.tools import train
from fhmm_ros.training import build, fit, jobs
import numpy as np
import pytest


def synthetic(label, n, rng, frames=30):
    """Return n noisy sine takes of a label on the robot's joints."""
    joints = load_robot().joint_names
    t = np.arange(frames)[:, None] / 30.0
    freq = {'slow': 1.0, 'fast': 3.0, 'mid': 2.0}[label]
    return [Motion(joint_names=joints, rate=30.0, label=label, source=f'{label}_{k}',
                   positions=np.sin(2 * np.pi * freq * t + np.arange(len(joints)))
                   + rng.normal(0, 0.05, (frames, len(joints)))) for k in range(n)]


def dataset(seed=0):
    rng = np.random.default_rng(seed)
    return {k: [(m.source, m) for m in synthetic(k, 2, rng)] for k in ('slow', 'fast', 'mid')}


def digests(lib):
    return {m.label: pathlib.Path(m.file).read_bytes() for m in lib}


class Terminal(io.StringIO):
    """A stderr that says it is a terminal, so tqdm draws."""

    def isatty(self):
        return True


# -- the factory and the fit policy -----------------------------------------------------------
def test_spec_strings_build_the_models_they_name():
    m = fit.make_model('fhmm:3x4', iterations=7, seed=2)
    assert isinstance(m, FactorialHMM) and (m.n_chains, m.n_states, m.n_iter) == (3, 4, 7)
    assert m.tol == -np.inf and m.topology == 'left-to-right' and m.random_state == 2
    h = fit.make_model(fit.parse_specs('hmm:6', 'ergodic', min_covar=0.01)[0], tol=0.5)
    assert isinstance(h, GaussianHMM) and (h.n_states, h.topology, h.tol) == (6, 'ergodic', 0.5)
    assert h.min_covar == 0.01
    assert fit.spec_name('fhmm:12') == 'fhmm:2x12' and fit.shape('hmm:5') == ('hmm', 1, 5)
    with pytest.raises(ValueError, match='family must be one of'):
        fit.make_model({'family': 'lstm', 'n_states': 2})
    with pytest.raises(ValueError, match='one model shape'):
        fit.as_spec('hmm:2,3')


def test_task_seeds_are_the_base_seed_then_the_task_identity():
    assert fit.task_seed(4) == 4                       # a model on all takes: the seed itself
    assert fit.task_seed(4, 2) == [4, 2] and fit.task_seed([4, 2], 1) == [4, 2, 1]


class Flaky:
    """A model whose fit fails numerically on the attempts listed."""

    def __init__(self, attempt, failing, history):
        self.attempt, self.failing, self.history = attempt, failing, history

    def fit(self, sequences, callback=None):
        if self.attempt in self.failing:
            raise np.linalg.LinAlgError('singular')
        self.monitor_ = type('Monitor', (), {'history': self.history})()
        return self


def test_fit_policy_retries_a_numerical_failure_and_records_it():
    model, errors = fit.fit_with_retries(lambda a: Flaky(a, {0}, [1.0]), [])
    assert model.attempt == 1 and errors == ['LinAlgError: singular']
    model, errors = fit.fit_with_retries(lambda a: Flaky(a, set(), [np.nan] if a < 2 else [2.0]),
                                         [])
    assert model.attempt == 2 and errors == ['non-finite log-likelihood'] * 2
    with pytest.raises(fit.FitError, match='EM failed 3 times'):
        fit.fit_with_retries(lambda a: Flaky(a, {0, 1, 2}, [1.0]), [], name='x')


def test_fit_reports_every_em_iteration_through_the_callback():
    seen = []
    rng = np.random.default_rng(0)
    X = [rng.normal(size=(20, 2)) for _ in range(2)]
    model, _ = fit.fit_model('hmm:2', X, iterations=4, callback=lambda m: seen.append(m.iter))
    assert seen == [1, 2, 3, 4] == list(range(1, len(model.monitor_.history) + 1))


def test_runner_refuses_duplicate_keys():
    with pytest.raises(ValueError, match='unique'):
        jobs.Runner().run([jobs.Task(('a',), abs, {'x': 1})] * 2)


# -- the same models everywhere ---------------------------------------------------------------
@pytest.fixture(scope='module')
def cluster():
    distributed = pytest.importorskip('distributed')
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host='127.0.0.1', dashboard_address=None) as c:
        yield c


@pytest.fixture(scope='module')
def local_models(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('local')
    kwargs = {'states': 4, 'iterations': 3, 'progress': False}
    return {n: digests(build.train_library(dataset(), tmp / f'jobs{n}', jobs=n, **kwargs))
            for n in (1, 2)}


def test_jobs_one_and_two_give_byte_identical_models(local_models):
    assert local_models[1] == local_models[2] and len(local_models[1]) == 3


def test_a_dask_cluster_gives_the_same_models_as_local_jobs(cluster, local_models, tmp_path):
    with jobs.Runner(scheduler=cluster.scheduler_address, progress=False) as runner:
        assert runner.kind == 'dask'
        lib = build.train_library(dataset(), tmp_path / 'dask', states=4, iterations=3,
                                  jobs=runner)
    assert digests(lib) == local_models[1]


def test_train_cli_on_a_cluster_writes_a_library_that_loads(cluster, tmp_path, monkeypatch):
    for label, items in dataset(1).items():
        for k, (_, motion) in enumerate(items):
            write_bag([motion], tmp_path / 'bags' / label / f'{label}{k}')
    small = ['--states', '4', '--iterations', '3', '--quiet']
    monkeypatch.setenv('DASK_SCHEDULER_ADDRESS', cluster.scheduler_address)  # the default
    assert train.main([str(tmp_path / 'bags'), '--out', str(tmp_path / 'dask'), *small]) == 0
    monkeypatch.delenv('DASK_SCHEDULER_ADDRESS')
    assert train.main([str(tmp_path / 'bags'), '--out', str(tmp_path / 'two'), '--jobs', '2',
                       *small]) == 0
    dask_lib, two = load_library(tmp_path / 'dask'), load_library(tmp_path / 'two')
    assert dask_lib.labels == ['fast', 'mid', 'slow'] and digests(dask_lib) == digests(two)


def test_hybrid_training_on_a_cluster_matches_two_local_processes(cluster, tmp_path):
    kwargs = {'chains': 2, 'states': 3, 'iterations': 2, 'distance_samples': 2,
              'progress': False, 'folds': 2}
    two = build.hybrid_library(dataset(2), tmp_path / 'two', jobs=2, **kwargs)
    with jobs.Runner(scheduler=cluster.scheduler_address, progress=False) as runner:
        on = build.hybrid_library(dataset(2), tmp_path / 'dask', jobs=runner, **kwargs)
    assert digests(on) == digests(two)
    assert on.records['hybrid'] == two.records['hybrid']


def test_progress_of_cluster_fits_reaches_this_terminal(cluster, tmp_path, monkeypatch):
    monkeypatch.setattr(sys, 'stderr', Terminal())
    with jobs.Runner(scheduler=cluster.scheduler_address) as runner:
        build.train_library(dataset(), tmp_path / 'lib', states=4, iterations=3, jobs=runner)
    text = sys.stderr.getvalue()
    assert '3/3' in text                                     # the overall bar, finished
    for label in ('slow', 'fast', 'mid'):                    # a bar per fit, ticked remotely
        assert any(label in x and 'LL' in x for x in text.split('\r'))
