"""
Evaluate all-HMM, all-FHMM and hybrid libraries on HDM05, testing on an actor never trained on.

    python -m fhmm_ros.tools.evaluate_hybrid ../shared/data/hdm05 --jobs 2 --out docs/hybrid.md

Leave one actor out (bd, bk, dg): the libraries are trained on the takes of two actors and
tested on every take of the third. Per fold, train --hybrid's code (fhmm_ros.training.hybrid)
trains an HMM and an FHMM per class, measures the HMM space and picks the threshold by leaving
one *training* actor out; the all-HMM and all-FHMM libraries are those same models, so the three
differ only in which model each class keeps. Reported: whole-take accuracy (argmax of the
log-likelihood per frame), parameters, and the recognizer's cost per frame (BankScorer,
window mode as the node runs it; best of --repeats interleaved timings in this process).
Model-order selection (BIC and held-out likelihood) is reported per class on all takes.
The tables replace the part of --out between the evaluate_hybrid markers (the rest of the
file, e.g. the discussion, is kept); --json keeps every number. The protocol is
fhmm_ros.experiments.hybrid_protocol, the tables fhmm_ros.experiments.hybrid_report;
--scheduler runs the fits on a Dask cluster.
"""
import argparse
import json
import pathlib
import sys
import time

from fhmm_ros.experiments import provenance
from fhmm_ros.experiments.hybrid_protocol import actor_of, floor_name, load, run
from fhmm_ros.experiments.hybrid_report import markdown, summary, write_section
from fhmm_ros.tools._args import add_runner_arguments, positive_int, runner_of
from fhmm_ros.training.fit import DEFAULT_CANDIDATES, parse_specs


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='evaluate_hybrid',
                                description=__doc__.strip().splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(__doc__.strip().splitlines()[1:]))
    p.add_argument('data', help='HDM05 dataset folder (class folders, asf/)')
    p.add_argument('--out', default='hybrid.md', help='Markdown file to write the tables into')
    p.add_argument('--json', help='also write every number to this JSON file')
    p.add_argument('--hmm', default='hmm:15', help='HMM shape (default hmm:15)')
    p.add_argument('--fhmm', default='fhmm:2x15', help='FHMM shape (default fhmm:2x15)')
    p.add_argument('--iterations', type=positive_int, default=100)
    p.add_argument('--seed', type=int, default=0)
    add_runner_arguments(p, quiet=False)
    p.add_argument('--distance-samples', type=positive_int, default=10)
    p.add_argument('--window-s', type=float, default=2.0, help='recognizer window (default 2)')
    p.add_argument('--filters', type=positive_int, default=4)
    p.add_argument('--repeats', type=positive_int, default=3,
                   help='interleaved cost timings, best kept (default 3)')
    p.add_argument('--timed-frames', type=positive_int, default=900,
                   help='stream frames per cost timing (default 900, 30 s)')
    p.add_argument('--min-covar', type=float, nargs='+', default=[0.03],
                   help='variance floors of the full protocol (default 0.03); selection uses '
                   'the last')
    p.add_argument('--compare-floors', type=float, nargs='*', default=[1e-3],
                   help='floors for the cheap all-HMM/all-FHMM comparison (default 1e-3, '
                   'the core default)')
    p.add_argument('--actors', nargs='+', help='test actors (default: every actor found)')
    p.add_argument('--labels', nargs='+', help='only these classes')
    p.add_argument('--candidates', default=';'.join(DEFAULT_CANDIDATES.values()),
                   help='selection candidates; empty: skip the selection report')
    p.add_argument('--select-iterations', type=positive_int, default=20)
    p.add_argument('--restarts', type=positive_int, default=1)
    p.add_argument('--select-folds', type=positive_int, default=3)
    return p


def main(argv=None):
    """Run the evaluation; return the exit status."""
    args = parser().parse_args(argv)
    start = time.perf_counter()
    items, _ = load(args.data)
    if args.labels:
        items = {x: t for x, t in items.items() if x in args.labels}
    actors = args.actors or sorted({actor_of(n) for t in items.values() for n, _ in t} - {None})

    def floors(values):
        return [None if x == 1e-3 else float(x) for x in values]
    settings = {'seed': args.seed, 'iterations': args.iterations, 'jobs': args.jobs,
                'hmm': parse_specs(args.hmm)[0], 'fhmm': parse_specs(args.fhmm)[0],
                'distance_samples': args.distance_samples, 'window_s': args.window_s,
                'n_filters': args.filters, 'repeats': args.repeats, 'rate': 30.0,
                'actors': actors, 'timed_frames': args.timed_frames,
                'min_covar': floors(args.min_covar)}
    floor = settings['min_covar'][-1]
    candidates = parse_specs(args.candidates, min_covar=floor) if args.candidates else None
    select = {'candidates': args.candidates, 'iterations': args.select_iterations,
              'min_covar': floor, 'restarts': args.restarts, 'folds': args.select_folds}
    with runner_of(args) as runner:
        results = run(items, settings, runner, candidates, select,
                      floors(args.compare_floors or []),
                      log=lambda text: print(f'evaluate_hybrid: {text}', file=sys.stderr,
                                             flush=True))
    results = {'command': 'python -m fhmm_ros.tools.evaluate_hybrid ' + ' '.join(
        argv if argv is not None else sys.argv[1:]),
        'source': provenance.source_version() or 'unknown', **results}
    results['seconds'] = time.perf_counter() - start
    results['summary'] = {floor_name(x): summary(results, x) for x in settings['min_covar']}
    write_section(args.out, markdown(results))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1, default=float) + '\n',
                                           encoding='utf-8')
    print(f'evaluate_hybrid: wrote {args.out} ({results["seconds"] / 60:.1f} min)',
          file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
