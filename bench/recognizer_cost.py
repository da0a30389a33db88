"""
Per-frame cost of live recognition: incremental filtering vs re-scoring the whole window.

The default library's 11 FactorialHMMs (2 x 15, D = 20; --models random: untrained ones of
the same shape) score a stream: the library's own generated motions, or a random walk. For
each window length it times, in this process: the bank's incremental sliding window
(fhmm_ros.core.bank), the same with one WindowScorer per model, and re-scoring the whole
window with model.score every frame (the naive baseline), plus the bank in segment mode. The
arithmetic floor is the multiply-adds one frame needs (emissions + transitions), timed as
bare numpy products. With --baseline TREE (a checkout of another version, e.g. /work/main)
the same bank timings are taken in a subprocess that imports fhmm_ros from TREE, on the same
models and stream, in this run, and printed as a before/after ratio; the certified gaps of
this version and the exact log-space bank (exact=True) are timed too.
Usage: python bench/recognizer_cost.py [--frames 300] [--windows 30 60 120 240]
    [--models default|random] [--baseline /work/main] [--repeats 3]
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

from fhmm_ros.core import FactorialHMM
from fhmm_ros.core.bank import BankScorer
from fhmm_ros.core.online import frame_log_densities, WindowScorer
import numpy as np


def library(n_models=11, seed=0):
    """Small random-walk-trained models of the default library's shape."""
    rng = np.random.default_rng(seed)
    data = [np.cumsum(rng.normal(size=(120, 20)), axis=0) * 0.05 for _ in range(2)]
    return [FactorialHMM(n_chains=2, n_states=15, n_iter=2, random_state=s).fit(data)
            for s in range(n_models)]


def default_library(n_frames):
    """Return the default library's models and n_frames of their own motions, looped."""
    from fhmm_ros.library import load_library
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.core.trajectory import generate, limits_for
    lib = load_library().without_tilt()     # the joints, as the robot and nodes see them
    lower, upper = limits_for(load_robot(), lib.joint_names)
    X = np.concatenate([generate(m.model, lib.rate_hz, lib.joint_names, lower, upper).positions
                        for m in lib])
    X = lib.observations(np.resize(X, (n_frames, X.shape[1])))   # what the models observe
    return [m.model for m in lib], X


def per_frame(fn, frames):
    """Mean seconds per call of fn over frames."""
    t0 = time.perf_counter()
    for y in frames:
        fn(y)
    return (time.perf_counter() - t0) / len(frames)


def arithmetic_floor(n_models, n_filters, repeats=2000):
    """Seconds for the bare products of one frame: emissions (G*K x 2D) and 2 chain steps."""
    rng = np.random.default_rng(1)
    K, D, N = 225, 20, 15
    coef = rng.random((n_models * K, 2 * D))
    v = rng.random(2 * D)
    x = rng.random((n_models * n_filters * N, N))
    A = rng.random((N, N))
    t0 = time.perf_counter()
    for _ in range(repeats):
        coef @ v
        x @ A
        x @ A
    return (time.perf_counter() - t0) / repeats


def bank_costs(models, stream, windows, frames, n_filters, **kwargs):
    """Microseconds per frame of BankScorer in segment mode and per window (kwargs: exact)."""
    segment = BankScorer(models, window=None, **kwargs)
    out = {'segment': per_frame(segment.update, stream[:frames]) * 1e6}
    for w in windows:
        bank = BankScorer(models, window=w, n_filters=n_filters, **kwargs)
        for y in stream[:w]:
            bank.update(y)
        out[str(w)] = per_frame(bank.update, stream[w:w + frames]) * 1e6
    return out


def baseline_costs(tree, models, stream, windows, frames, n_filters):
    """Run bank_costs with fhmm_ros imported from another checkout, in a subprocess."""
    with tempfile.TemporaryDirectory() as tmp:
        arrays = {'stream': stream}
        for i, m in enumerate(models):
            arrays.update({f'{i}_pi': m.startprob_, f'{i}_A': m.transmat_,
                           f'{i}_W': m.means_, f'{i}_C': m.covars_,
                           f'{i}_shape': [m.n_chains, m.n_states]})
        np.savez(pathlib.Path(tmp) / 'bank.npz', **arrays)
        code = (
            'import json, sys, numpy as np\n'
            f'sys.path.insert(0, {str(pathlib.Path(__file__).parent)!r})\n'
            'from recognizer_cost import bank_costs\n'
            'from fhmm_ros.core import FactorialHMM\n'
            f'z = np.load({str(pathlib.Path(tmp) / "bank.npz")!r})\n'
            'models = []\n'
            f'for i in range({len(models)}):\n'
            "    m = FactorialHMM(n_chains=int(z[f'{i}_shape'][0]), "
            "n_states=int(z[f'{i}_shape'][1]))\n"
            "    m.startprob_, m.transmat_ = z[f'{i}_pi'], z[f'{i}_A']\n"
            "    m.means_, m.covars_ = z[f'{i}_W'], z[f'{i}_C']\n"
            '    models.append(m)\n'
            f"print(json.dumps(bank_costs(models, z['stream'], {list(windows)}, {frames}, "
            f'{n_filters})))\n')
        env = dict(os.environ, PYTHONPATH=str(tree))
        out = subprocess.run([sys.executable, '-c', code], env=env, cwd=str(tree), check=True,
                             capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--frames', type=int, default=300)
    parser.add_argument('--windows', type=int, nargs='+', default=[30, 60, 120, 240])
    parser.add_argument('--filters', type=int, default=4)
    parser.add_argument('--models', choices=('default', 'random'), default='default',
                        help='the default library and its motions, or random-walk models')
    parser.add_argument('--baseline', default=None,
                        help='another checkout (e.g. /work/main) to time the bank of, in this run')
    parser.add_argument('--repeats', type=int, default=3, help='alternating runs (--baseline)')
    args = parser.parse_args(argv)
    n_frames = max(args.windows) + args.frames
    if args.models == 'default':
        models, stream = default_library(n_frames)
    else:
        models = library()
        rng = np.random.default_rng(2)
        stream = np.cumsum(rng.normal(size=(n_frames, 20)), axis=0) * 0.05
    segment = BankScorer(models, window=None)
    t_segment = per_frame(segment.update, stream[:args.frames])
    print(f'{len(models)} models ({args.models}: FHMM 2x15, D=20), {args.filters} staggered '
          f'filters, microseconds/frame; bank in segment mode: {t_segment * 1e6:.0f} us\n')
    print(f'{"window":>7} {"bank":>10} {"per-model":>10} {"re-score":>11} {"re-score/bank":>14}')
    for w in args.windows:
        warm, timed = stream[:w], stream[w:w + args.frames]
        bank = BankScorer(models, window=w, n_filters=args.filters)
        for y in warm:
            bank.update(y)
        t_bank = per_frame(bank.update, timed)
        singles = [WindowScorer(m, window=w, n_filters=args.filters) for m in models]

        def single_update(y, singles=singles):
            for s, m in zip(singles, models):
                s.update(frame_log_densities(m, y))
        t_single = per_frame(single_update, timed[:max(20, args.frames // 5)])
        history = list(warm)

        def rescore(y, history=history, w=w):
            history.append(y)
            del history[:-w]
            window = np.asarray(history)
            for m in models:
                m.score(window)
        t_rescore = per_frame(rescore, timed[:max(10, args.frames // 20)])
        print(f'{w:>7d} {t_bank * 1e6:>10.0f} {t_single * 1e6:>10.0f} {t_rescore * 1e6:>11.0f} '
              f'{t_rescore / t_bank:>13.1f}x')
    floor = arithmetic_floor(len(models), args.filters)
    print(f'\narithmetic floor (bare numpy products of one frame): {floor * 1e6:.0f} us')
    if args.baseline:
        runs = {'before': [], 'after': [], 'exact': []}
        for _ in range(args.repeats):       # alternate the trees: the machine's load drifts
            runs['before'].append(baseline_costs(args.baseline, models, stream, args.windows,
                                                 args.frames, args.filters))
            runs['after'].append(bank_costs(models, stream, args.windows, args.frames,
                                            args.filters))
            runs['exact'].append(bank_costs(models, stream, args.windows, args.frames,
                                            args.filters, exact=True))
        before, after, exact = ({k: min(r[k] for r in rs) for k in rs[0]}
                                for rs in runs.values())
        print(f'\nbank, us/frame, best of {args.repeats} alternating runs: baseline '
              f'{args.baseline} vs this tree (certified) vs exact=True')
        print(f'{"mode":>8} {"baseline":>9} {"this":>9} {"ratio":>7} {"exact":>9} {"ratio":>7}')
        for key in before:
            print(f'{key:>8} {before[key]:>9.0f} {after[key]:>9.0f} '
                  f'{after[key] / before[key]:>6.2f}x {exact[key]:>9.0f} '
                  f'{exact[key] / before[key]:>6.2f}x')
        gaps = BankScorer(models, window=max(args.windows), n_filters=args.filters)
        uncertified = 0
        for y in stream[:max(args.windows) + args.frames]:
            gaps.update(y)
            uncertified += int(np.sum(~gaps.certified))
        print(f'uncertified (model, frame) values in window {max(args.windows)}: {uncertified} '
              f'of {len(models) * (max(args.windows) + args.frames)}')


if __name__ == '__main__':
    main()
