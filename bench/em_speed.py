"""
Seconds per EM iteration: FactorialHMM (2 x 15, D=20) vs hmmlearn on the flattened model.

Both start from the same parameters (hmmlearn gets the 225-state Kronecker product of the
FHMM), so their first E-step log-likelihoods must agree; the ratio is measured in this run.
With --baseline TREE (another checkout, e.g. /work/main) the FHMM timings are repeated in a
subprocess importing fhmm_ros from TREE, on the same data and start, alternating with this
tree, and printed as before/after ratios (best of --repeats), for the default start and for
a tight one (every variance at the 1e-3 floor: most sequences need the log-space path).
Usage: python bench/em_speed.py [--iterations 5] [--baseline /work/main] [--repeats 2]
"""
import argparse
import json
import logging
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import warnings

from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.emissions import joint_means
import numpy as np


def data(rng, n_seq=5, n_frames=200, n_features=20):
    """Smooth random-walk sequences, a stand-in for joint-angle trajectories."""
    return [np.cumsum(rng.normal(size=(n_frames, n_features)), axis=0) * 0.1
            for _ in range(n_seq)]


def flattened(model):
    """Return hmmlearn arrays equal to a factorial model: Kronecker transitions, joint means."""
    pi, A = model.startprob_[0], model.transmat_[0]
    for p, B in zip(model.startprob_[1:], model.transmat_[1:]):
        pi, A = np.kron(pi, p), np.kron(A, B)
    return pi, A, joint_means(list(model.means_)), np.tile(model.covars_, (len(pi), 1))


def time_fhmm(X, start, n_iter):
    model = FactorialHMM(n_chains=2, n_states=15, n_iter=n_iter, tol=-np.inf,
                         init_params='')
    model.startprob_, model.transmat_ = start.startprob_.copy(), start.transmat_.copy()
    model.means_, model.covars_ = start.means_.copy(), start.covars_.copy()
    t0 = time.perf_counter()
    model.fit(X)
    return (time.perf_counter() - t0) / n_iter, model.monitor_.history


def time_hmmlearn(X, start, n_iter, implementation):
    from hmmlearn.hmm import GaussianHMM
    pi, A, means, covars = flattened(start)
    model = GaussianHMM(n_components=len(pi), covariance_type='diag', n_iter=n_iter, tol=-1e300,
                        implementation=implementation, init_params='', min_covar=1e-3)
    model.startprob_, model.transmat_, model.means_, model.covars_ = pi, A, means, covars
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        model.fit(np.concatenate(X), [len(x) for x in X])
    return (time.perf_counter() - t0) / n_iter, list(model.monitor_.history)


def time_structured(rng, n_iter):
    X = data(rng)
    model = FactorialHMM(n_chains=6, n_states=10, topology='ergodic', inference='structured',
                         n_iter=n_iter, tol=-np.inf, random_state=0)
    t0 = time.perf_counter()
    model.fit(X)
    return time.perf_counter() - t0, model.monitor_.history


def fhmm_seconds(npz, n_iter):
    """Seconds per EM iteration of FactorialHMM 2x15 from the start saved in npz."""
    z = np.load(npz)
    start = FactorialHMM(n_chains=2, n_states=15)
    start.startprob_, start.transmat_ = z['pi'], z['A']
    start.means_, start.covars_ = z['W'], z['C']
    X = [z[f'x{i}'] for i in range(int(z['n']))]
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        sec, hist = time_fhmm(X, start, n_iter)
    return sec, hist[0]


def compare_trees(baseline, X, starts, n_iter, repeats):
    """Best-of-repeats seconds per iteration in `baseline` (subprocess) and in this tree."""
    here = pathlib.Path(__file__).resolve().parent
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, start in starts.items():
            npz = str(pathlib.Path(tmp) / f'{name}.npz')
            np.savez(npz, pi=start.startprob_, A=start.transmat_, W=start.means_,
                     C=start.covars_, n=len(X), **{f'x{i}': x for i, x in enumerate(X)})
            code = (f'import json, sys\nsys.path.insert(0, {str(here)!r})\n'
                    'from em_speed import fhmm_seconds\n'
                    f'print(json.dumps(fhmm_seconds({npz!r}, {n_iter})))\n')
            before, after = [], []
            for _ in range(repeats):
                out = subprocess.run([sys.executable, '-c', code], check=True, text=True,
                                     capture_output=True, cwd=str(baseline),
                                     env=dict(os.environ, PYTHONPATH=str(baseline)))
                before.append(json.loads(out.stdout.strip().splitlines()[-1]))
                after.append(fhmm_seconds(npz, n_iter))
            rows[name] = (min(b[0] for b in before), min(a[0] for a in after),
                          before[0][1], after[0][1])
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--iterations', type=int, default=5)
    parser.add_argument('--baseline', default=None,
                        help='another checkout (e.g. /work/main) to time the FHMM EM of')
    parser.add_argument('--repeats', type=int, default=2)
    args = parser.parse_args(argv)
    logging.getLogger('hmmlearn').setLevel(logging.ERROR)
    rng = np.random.default_rng(0)
    X = data(rng)
    start = FactorialHMM(n_chains=2, n_states=15, n_iter=0, random_state=0).fit(X)
    rows = [('fhmm_ros FactorialHMM 2x15 exact', *time_fhmm(X, start, args.iterations))]
    for impl in ('log', 'scaling'):
        rows.append((f'hmmlearn GaussianHMM 225 ({impl})',
                     *time_hmmlearn(X, start, args.iterations, impl)))
    base = rows[0][1]
    print(f'EM on 5 x 200 frames, D=20, {args.iterations} iterations each\n')
    print(f'{"model":<40} {"s/iter":>9} {"LL iter 1":>14} {"LL last":>14} {"ratio":>8}')
    for name, sec, hist in rows:
        print(f'{name:<40} {sec:>9.4f} {hist[0]:>14.4f} {hist[-1]:>14.4f} {sec / base:>7.1f}x')
    print('\nratio = seconds per iteration relative to FactorialHMM (higher = FHMM faster).')
    print("hmmlearn's M-step turns never-left rows of the left-to-right product into NaN;")
    print('its timing is unaffected. fhmm_ros keeps such rows (see core/mstep.py).')
    print(f'first-iteration log-likelihood difference (same parameters): '
          f'{abs(rows[0][2][0] - rows[1][2][0]):.2e}')
    if args.baseline:
        tight = FactorialHMM(n_chains=2, n_states=15, n_iter=0, random_state=0).fit(X)
        tight.covars_ = np.full_like(tight.covars_, 1e-3)
        rows = compare_trees(args.baseline, X, {'default start': start, 'tight start': tight},
                             args.iterations, args.repeats)
        print(f'\nFactorialHMM 2x15 EM, s/iter, best of {args.repeats}: baseline '
              f'{args.baseline} vs this tree')
        print(f'{"start":<16} {"baseline":>9} {"this":>9} {"ratio":>7} {"LL1 baseline":>15} '
              f'{"LL1 this":>15}')
        for name, (b, a, lb, la) in rows.items():
            print(f'{name:<16} {b:>9.4f} {a:>9.4f} {a / b:>6.2f}x {lb:>15.4f} {la:>15.4f}')
    seconds, hist = time_structured(rng, 20)
    print(f'\nstructured variational FactorialHMM 6x10, D=20, 5 x 200 frames: 20 iterations in '
          f'{seconds:.2f} s (bound {hist[0]:.1f} -> {hist[-1]:.1f})')


if __name__ == '__main__':
    main()
