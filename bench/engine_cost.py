"""
Per-frame cost of the recognizer's engine (fhmm_ros.core.engine), now against a baseline.

The baseline is the engine and the default library as committed at --baseline REF (git show,
git archive), loaded in this same process, on the same kind of stream (a random walk in the
joint space): window mode (a result every frame, as
publish_rate_hz:=0), segment mode with gap boundaries and, for this engine only, segment mode
with label boundaries (window labeller + segment scorer), segment mode with switching
boundaries (switching filter + segment scorer) and continuous mode (the switching
filter, a result every frame), the last column its ratio to this engine's window mode on
the same library (the continuous mode's target: <= 1.5x). Each library's cases are timed
round-robin --repeat times: µs/frame is each case's fastest run (the least disturbed by other
load on the machine; the baseline's window mode too, timed --repeat times first), the last
column the median over rounds of its time / window mode's time in the same round.
--models LIB times another library
(e.g. one with HMM-15 models) beside the default one. Libraries are timed as the recognizer
scores them (Library.recognition_view: without joints their record leaves unscored).
--either-side LABEL ... also times the default library with those classes scored led with
either side (Library.with_either_side: each model and its mirror image, twice its states).
--hdm05 ROOT streams real takes instead of the random walk: one performer's (--performer)
HDM05 takes back to back in the LOPO protocol's shuffled order, with the body tilt for the
libraries that observe it, the first --frames of them. On such a stream the switching
boundaries cut often and segment mode holds short segments back to merge them (its cost
shows beside 'switching, no merge'), which a random walk rarely makes it do.
Prints µs per frame and the ratio.
Usage: python bench/engine_cost.py [--frames 1500] [--repeat 3] [--baseline 694d9ea]
[--models DIR ...] [--either-side LABEL ...] [--hdm05 ../shared/data/hdm05 [--performer bk]]
"""
import argparse
import importlib.util
import pathlib
import subprocess
import sys
import tempfile
import time

from fhmm_ros.core import engine as current
from fhmm_ros.library import load_library
import numpy as np


def baseline_engine(ref):
    """Import the engine module as it was at git ref `ref`."""
    root = pathlib.Path(__file__).resolve().parents[1]
    for where in ('fhmm_ros/core/engine.py', 'fhmm_ros/nodes/engine.py'):  # it moved to core
        shown = subprocess.run(['git', 'show', f'{ref}:{where}'], cwd=root,
                               capture_output=True, text=True)
        if shown.returncode == 0:
            break
    shown.check_returncode()
    text = shown.stdout
    path = pathlib.Path(tempfile.mkdtemp()) / 'engine_baseline.py'
    path.write_text(text)
    spec = importlib.util.spec_from_file_location('engine_baseline', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def stream(lib, frames, seed=0):
    """Return a random walk in the library's joint space, frames long."""
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(0, 0.02, (frames, len(lib.joint_names))), axis=0)


def hdm05_stream(lib, root, performer, frames):
    """Return a performer's takes back to back (LOPO order) in lib's columns, frames long."""
    from fhmm_ros.experiments import lopo
    takes = [t for t in lopo.load_takes(root, tilt=lib.observes_tilt) if t[2] == performer]
    if not takes:
        raise SystemExit(f'engine_cost: no takes of performer {performer!r} under {root}')
    takes = lopo.scored_takes(lib, takes)
    order = lopo.stream_order(len(takes), 0)
    return np.concatenate([takes[i][3] for i in order])[:frames]


def per_frame(make, X, rate, window):
    """Mean seconds per pushed frame (plus current() per frame in window mode)."""
    eng = make()
    t0 = time.perf_counter()
    for k, y in enumerate(X):
        eng.push(1.0 + k / rate, y)
        if window:
            eng.current()
    return (time.perf_counter() - t0) / len(X)


def baseline_library(ref):
    """Load the default library as committed at git ref `ref` (extracted to a temp folder)."""
    root = pathlib.Path(__file__).resolve().parents[1]
    where = 'fhmm_ros/models/default'
    out = pathlib.Path(tempfile.mkdtemp())
    archive = subprocess.run(['git', 'archive', ref, where], cwd=root, capture_output=True,
                             check=True).stdout
    subprocess.run(['tar', '-x', '-C', str(out)], input=archive, check=True)
    return load_library(out / where)


def main(argv=None):
    """Print the table; return 0."""
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument('--frames', type=int, default=1500)
    p.add_argument('--repeat', type=int, default=3, help='timed runs per case (the fastest kept)')
    p.add_argument('--baseline', default='694d9ea', help='git ref of the baseline engine')
    p.add_argument('--models', nargs='*', default=[], help='more library folders to time')
    p.add_argument('--hdm05', type=pathlib.Path, default=None,
                   help='stream HDM05 takes from this folder instead of a random walk')
    p.add_argument('--performer', default='bk', help='--hdm05: whose takes (default bk)')
    p.add_argument('--either-side', nargs='+', default=None, metavar='LABEL',
                   help='also time the default library with these classes led with either side')
    args = p.parse_args(argv)

    def make_stream(lib):
        if args.hdm05 is None:
            return stream(lib, args.frames)
        return hdm05_stream(lib, args.hdm05, args.performer, args.frames)

    old = baseline_engine(args.baseline)
    what = (f'HDM05 takes of {args.performer} back to back' if args.hdm05 is not None
            else 'a random walk')
    print(f'engine per-frame cost, {args.frames} frames of {what}; baseline engine at '
          f'{args.baseline} timed in this run (the machine may be loaded: compare ratios)')
    base_lib = baseline_library(args.baseline)
    X0 = make_stream(base_lib)
    base_us = min(per_frame(lambda: old.StreamRecognizer(base_lib, mode='window', window_s=2.0),
                            X0, base_lib.rate_hz, True)
                  for _ in range(max(1, args.repeat))) * 1e6     # the fastest, as for the rest
    print(f'{"library":<40} {"mode":<28} {"µs/frame":>9} {"vs baseline window":>19} '
          f'{"vs window here":>15}')
    print(f'{"default at baseline (baseline engine)":<40} {"window 2 s":<28} {base_us:9.1f} '
          f'{1.0:18.2f}x')
    libraries = [('default', load_library().recognition_view())]   # as the recognizer scores
    if args.either_side:
        libraries.append(('default, either side',
                          libraries[0][1].with_either_side(args.either_side)))
    libraries += [(pathlib.Path(folder).name, load_library(folder).recognition_view())
                  for folder in args.models]
    for name, lib in libraries:
        X = make_stream(lib)
        record = lib.records.get(current.RECORD) or {}
        w = float(record.get('window_s', 2.0))
        scales = record.get('window_scales') or [1.0]     # the engine takes the record's
        w_name = '+'.join(f'{w * x:g}' for x in scales)
        cases = [(f'window {w_name} s', {'mode': 'window', 'window_s': w}, True),
                 (f'window {w:g} s, one scale', {'mode': 'window', 'window_s': w,
                                                 'window_scales': [1.0]}, True),
                 ('segment, gap', {'mode': 'segment'}, False),
                 (f'segment, labels ({w_name} s)', {'mode': 'segment', 'window_s': w,
                                                    'boundaries': 'labels'}, False),
                 ('segment, switching', {'mode': 'segment', 'boundaries': 'switching'}, False),
                 ('segment, switching, no merge', {'mode': 'segment', 'boundaries': 'switching',
                                                   'merge_s': 0.0}, False),
                 ('continuous', {'mode': 'continuous', 'window_s': w}, True)]
        runs = {label: [] for label, _, _ in cases}
        for _ in range(max(1, args.repeat)):
            for label, kwargs, window in cases:
                runs[label].append(per_frame(lambda: current.StreamRecognizer(lib, **kwargs),
                                             X, lib.rate_hz, window) * 1e6)
        here = np.array(runs[cases[0][0]])           # the first case: window mode
        for label, times in runs.items():
            us = min(times)
            ratio = float(np.median(np.array(times) / here))
            print(f'{name:<40} {label:<28} {us:9.1f} {us / base_us:18.2f}x {ratio:14.2f}x')
        if name == 'default':
            seg = per_frame(lambda: old.StreamRecognizer(base_lib, mode='segment'), X0,
                            base_lib.rate_hz, False) * 1e6
            print(f'{"default at baseline (baseline engine)":<40} {"segment, gap":<28} '
                  f'{seg:9.1f} {seg / base_us:18.2f}x')
    return 0


if __name__ == '__main__':
    sys.exit(main())
