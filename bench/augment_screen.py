"""
Screen training-data augmentation on leave-one-performer-out folds, against none in one run.

Each fold trains one HMM per class on the takes of every performer but one, optionally with
augmented copies of every TRAINING take: replayed at other tempos (--speeds: linear
interpolation of the 30 Hz angles at frame times i x speed, before the velocity features, so
velocities scale with the speed), with its deviation from its own first frame scaled
(--amplitudes), or shifted by a constant pose offset, each joint's drawn N(0, sigma^2)
(--offsets: one copy per value, a fresh draw per take and copy), or time-warped (--warps:
one copy per value sigma, the log speed drawn N(0, sigma^2) at 4 knots over the take and
interpolated between them, the duration kept). It then counts the held-out
performer's whole takes labelled right (score per frame, model start states, as `classify`)
and a cheap window proxy: 1 s windows (30 frames, every 3 frames, from 1 s into each take, a
uniform start over states) whose best model is the take's class. The baseline (no
augmentation) is trained with the same EM seeds in the same run; seeds move the figures by
several takes, so compare sums over --seeds. With --dof N frames are scored as recognition
scores them with a Student-t of N degrees per joint (the fitted mean, the fitted variance as
its squared scale: fhmm_ros.core.scoring). Copies
shorter than the states are dropped; with --symmetric a take's copy at speed s is kept only
if its copy at max(s, 1/s) is long enough, so that short takes do not get slower copies
without the matching faster ones.
Usage: python bench/augment_screen.py ../shared/data/hdm05 --speeds 0.8 0.9 1.1 1.25
[--amplitudes 0.9 1.1] [--offsets 0.05 0.05] [--warps 0.2 0.2] [--velocity-span 8] [--seeds 0 1 2]
[--symmetric] [--dof 10] [--jobs 1] [--takes-cache PKL]
"""
import argparse
import os
import pickle
import sys
import time
import warnings

from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.scoring import Emission
from fhmm_ros.experiments import lopo
from fhmm_ros.training.fit import make_model
from joblib import delayed, Parallel
import numpy as np
from scipy.special import logsumexp

RATE_HZ = 30.0
WINDOW, STEP, START = 30, 3, 30     # frames: 1 s windows every 0.1 s from 1 s into a take


def load(root, cache=None):
    """Return the takes as (label, name, performer, (T, J) angles), cached in a pickle."""
    if cache and os.path.exists(cache):
        with open(cache, 'rb') as f:
            return pickle.load(f)
    takes = [t[:4] for t in lopo.load_takes(root, RATE_HZ)]
    if cache:
        with open(cache, 'wb') as f:
            pickle.dump(takes, f)
    return takes


def resample(X, speed):
    """Return X played `speed` times as fast: linear interpolation at frame times i x speed."""
    last = len(X) - 1
    t = np.minimum(np.arange(int(round(last / speed)) + 1) * speed, last)
    i0 = np.floor(t).astype(int)
    i1 = np.minimum(i0 + 1, last)
    f = (t - i0)[:, None]
    return (1.0 - f) * X[i0] + f * X[i1]


def scaled(X, factor):
    """Return X with its deviation from its own first frame scaled by factor."""
    return X[:1] + factor * (X - X[:1])


def shifted(X, sigma, rng):
    """Return X plus one constant offset per joint, drawn N(0, sigma^2)."""
    return X + rng.normal(0.0, sigma, X.shape[1])


def warped(X, sigma, rng, knots=4):
    """Return X replayed at a smoothly varying speed (log speed N(0, sigma^2) at the knots)."""
    last = len(X) - 1
    log_speed = np.interp(np.linspace(0, knots - 1, last), np.arange(knots),
                          rng.normal(0.0, sigma, knots))
    steps = np.exp(log_speed)
    t = np.concatenate([[0.0], np.cumsum(steps * last / steps.sum())])
    i0 = np.minimum(np.floor(t).astype(int), last)
    i1 = np.minimum(i0 + 1, last)
    f = (t - i0)[:, None]
    return (1.0 - f) * X[i0] + f * X[i1]


def kept_speeds(n_frames, speeds, need, symmetric):
    """Return the speeds whose copy (and, if symmetric, its reciprocal's) has need frames."""
    def frames(s):
        return int(round((n_frames - 1) / s)) + 1
    return [s for s in speeds if frames(max(s, 1 / s) if symmetric else s) >= need]


def augmented(X, speeds, amplitudes, offsets=(), rng=None, warps=()):
    """Return the take and its augmented copies."""
    return [X] + [resample(X, s) for s in speeds] + [scaled(X, a) for a in amplitudes] + \
        [shifted(X, s, rng) for s in offsets] + [warped(X, s, rng) for s in warps]


def log_densities(model, Y, dof=None):
    """Return (T, K) frame log-densities: the model's Gaussians, or recognition's Student-t."""
    if dof is None:
        return model.log_emissions(Y)
    return Emission(dof).log_densities(Y, model.state_means(), model.state_covars())


def log_likelihood(model, E):
    """Return log P(take) from its (T, K) log-densities: the forward recursion."""
    (pi,), (A,) = model.chain_parameters()
    with np.errstate(divide='ignore'):
        log_a, alpha = np.log(A), np.log(pi) + E[0]
    for e in E[1:]:
        alpha = logsumexp(alpha[:, None] + log_a, axis=0) + e
    return logsumexp(alpha)


def windows_right(models, labels, Y, label, dof=None):
    """Return (right, counted) over the take's 1 s windows, uniform start over states."""
    starts = np.arange(START, len(Y) - WINDOW + 1, STEP)
    if not len(starts):
        return 0, 0
    scores = []
    for m in models:
        E = log_densities(m, Y, dof)
        (_,), (A,) = m.chain_parameters()
        log_a = np.log(np.maximum(A, 1e-300))
        alpha = E[starts] - np.log(E.shape[1])      # forward recursion, all windows at once
        for t in range(1, WINDOW):
            alpha = logsumexp(alpha[:, :, None] + log_a[None], axis=1) + E[starts + t]
        scores.append(logsumexp(alpha, axis=1))
    guess = np.asarray(labels)[np.argmax(np.array(scores), axis=0)]
    return int(np.sum(guess == label)), len(starts)


def fold(takes, test, features, spec, speeds, amplitudes, seed, offsets=(), symmetric=False,
         warps=(), dof=None):
    """Train on every performer but `test`; return (takes right, takes, windows right, n)."""
    train = [t for t in takes if t[2] != test]
    rng = np.random.default_rng([seed, 7])
    labels = sorted({t[0] for t in train})
    models = []
    for k, label in enumerate(labels):
        seqs = [features.transform(Z, RATE_HZ) for t in train if t[0] == label
                for Z in augmented(t[3], kept_speeds(len(t[3]), speeds, spec['n_states'],
                                                     symmetric), amplitudes, offsets, rng,
                                   warps)]
        with warnings.catch_warnings(), np.errstate(all='ignore'):
            warnings.simplefilter('ignore')
            model = make_model(spec, iterations=100, seed=seed * 100 + 1000 + k)
            model.fit([s for s in seqs if len(s) >= spec['n_states']])
        models.append(model)
    right = counted = windows = n_windows = 0
    for label, _, who, X in takes:
        if who != test:
            continue
        Y = features.transform(X, RATE_HZ)
        with np.errstate(all='ignore'):
            if dof is None:
                scores = [m.score(Y) for m in models]
            else:
                scores = [log_likelihood(m, log_densities(m, Y, dof)) for m in models]
            best = labels[int(np.argmax(scores))]
            a, b = windows_right(models, labels, Y, label, dof)
        right, counted = right + (best == label), counted + 1
        windows, n_windows = windows + a, n_windows + b
    return right, counted, windows, n_windows


def screen(takes, features, spec, speeds, amplitudes, seed, jobs, offsets=(), symmetric=False,
           warps=(), dof=None):
    """Return (takes right, takes, windows right, windows) summed over the LOPO folds."""
    out = Parallel(n_jobs=jobs)(delayed(fold)(takes, who, features, spec, speeds, amplitudes,
                                              seed, offsets, symmetric, warps, dof)
                                for who in lopo.performers(takes))
    return tuple(int(sum(r[i] for r in out)) for i in range(4))


def main(argv=None):
    """Print per seed and summed: baseline and augmented takes and windows right."""
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument('data', help='dataset folder (HDM05 class folders)')
    p.add_argument('--speeds', type=float, nargs='*', default=[])
    p.add_argument('--amplitudes', type=float, nargs='*', default=[])
    p.add_argument('--offsets', type=float, nargs='*', default=[], metavar='SIGMA',
                   help='one copy per value with a random pose offset (rad)')
    p.add_argument('--warps', type=float, nargs='*', default=[], metavar='SIGMA',
                   help='one time-warped copy per value (log-speed spread)')
    p.add_argument('--symmetric', action='store_true',
                   help='keep speed s of a take only if its copy at max(s, 1/s) is long enough')
    p.add_argument('--dof', type=float, help='score frames by a Student-t of DOF degrees')
    p.add_argument('--states', type=int, default=20)
    p.add_argument('--min-covar', type=float, default=0.03)
    p.add_argument('--velocity-span', type=int, default=4)
    p.add_argument('--velocity-weight', type=float, default=0.2)
    p.add_argument('--seeds', type=int, nargs='+', default=[0, 1, 2])
    p.add_argument('--jobs', type=int, default=1)
    p.add_argument('--takes-cache', help='pickle of the loaded takes (written if absent)')
    p.add_argument('--no-baseline', action='store_true',
                   help='skip the unaugmented runs (e.g. when screened already)')
    args = p.parse_args(argv)
    if not (args.speeds or args.amplitudes or args.offsets or args.warps):
        p.error('give --speeds, --amplitudes, --offsets and/or --warps')
    if any(s <= 0 for s in args.speeds):
        p.error('speeds must be positive')
    takes = load(args.data, args.takes_cache)
    features = FeatureMap(args.velocity_span, args.velocity_weight)
    spec = {'family': 'hmm', 'n_states': args.states, 'topology': 'left-to-right',
            'min_covar': args.min_covar}
    aug = ' '.join([f's{s:g}' for s in args.speeds] + [f'a{a:g}' for a in args.amplitudes] +
                   [f'o{o:g}' for o in args.offsets] + [f'w{w:g}' for w in args.warps]) + \
        (' symmetric' if args.symmetric else '')
    variants = ([('none', [], [], [], [])] if not args.no_baseline else []) + \
        [(aug, args.speeds, args.amplitudes, args.offsets, args.warps)]
    scoring = 'Gaussian' if args.dof is None else f'Student-t {args.dof:g} dof'
    print(f'{features.describe()}, HMM-{args.states} floor {args.min_covar:g}, {scoring}, '
          f'{len(takes)} takes', flush=True)
    sums = {}
    for seed in args.seeds:
        for name, speeds, amplitudes, offsets, warps in variants:
            start = time.perf_counter()
            r = screen(takes, features, spec, speeds, amplitudes, seed, args.jobs, offsets,
                       args.symmetric, warps, args.dof)
            sums[name] = [a + b for a, b in zip(sums.get(name, [0] * 4), r)]
            print(f'seed {seed} {name:28s} takes {r[0]}/{r[1]}  windows {r[2]}/{r[3]}  '
                  f'{time.perf_counter() - start:.0f} s', flush=True)
    for name, s in sums.items():
        print(f'sum {name:30s} takes {s[0]}/{s[1]} ({s[0] / s[1]:.1%})  windows '
              f'{s[2]}/{s[3]} ({s[2] / s[3]:.1%})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
