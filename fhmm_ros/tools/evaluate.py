"""
Reproduce the paper's experiments on a motion dataset; write a Markdown report and figures.

Per class and trial: train FHMM (2 x 15 left-to-right), HMM-225 and HMM-15 on 5 random takes;
score every take (training / novel same-class / other-class log-likelihoods and recognition
of held-out takes); measure model distances and their MDS motion spaces; generate each class's
motion greedily and compare it with the training takes after dynamic time warping.

    python -m fhmm_ros.tools.evaluate --data ../shared/data/hdm05 --out eval_out
    python -m fhmm_ros.tools.evaluate --trials 100 --scheduler tcp://HOST:8786 --out paper

The protocol is fhmm_ros.experiments (protocol: the tasks; evaluation: running them).
"""
import argparse
import json
import os
import pathlib
import sys

from fhmm_ros.experiments import evaluation, protocol, provenance, report
from fhmm_ros.tools._args import add_runner_arguments, runner_of

SOURCE_TREE_DATA = pathlib.Path(__file__).resolve().parents[3] / 'shared' / 'data' / 'hdm05'
DEFAULT_DATA = pathlib.Path(os.environ.get('FHMM_HDM05', SOURCE_TREE_DATA))


def build_parser():
    """Command-line options."""
    p = argparse.ArgumentParser(prog='evaluate', description=__doc__.strip().splitlines()[0])
    p.add_argument('--data', type=pathlib.Path, default=DEFAULT_DATA,
                   help='dataset root: one folder of .amc takes per class (default: %(default)s)')
    p.add_argument('--out', type=pathlib.Path, default=pathlib.Path('evaluation'),
                   help='output folder for report.md, results.json and the PNG figures')
    p.add_argument('--classes', nargs='+', default=None,
                   help='class folders to use (default: all)')
    p.add_argument('--trials', type=int, default=3, help='random trials (paper: 100)')
    p.add_argument('--seed', type=int, default=0, help='master seed of every random choice')
    p.add_argument('--iterations', type=int, default=100, help='EM iterations (paper: 100)')
    p.add_argument('--tol', type=float, default=float('-inf'),
                   help='stop EM early when an iteration gains less (default: never, the '
                        'paper runs all iterations)')
    p.add_argument('--states', type=int, default=15, help='states per chain (paper: 15)')
    p.add_argument('--chains', type=int, default=2, help='FHMM chains (paper: 2)')
    p.add_argument('--big-topology', choices=protocol.BIG_TOPOLOGIES, default='product',
                   help='transitions of the HMM with states**chains states')
    p.add_argument('--train-size', type=int, default=5, help='training takes per class')
    p.add_argument('--distance-samples', type=int, default=10,
                   help='sequences sampled per model for each distance')
    p.add_argument('--rate', type=float, default=30.0, help='frame rate of the data, Hz')
    p.add_argument('--cutoff', type=float, default=3.0,
                   help='low-pass cutoff of the generated command, Hz')
    add_runner_arguments(p, jobs=min(2, os.cpu_count() or 1), quiet=False)
    p.add_argument('--render', type=pathlib.Path, default=None,
                   help='only re-render the report from an earlier results.json')
    p.add_argument('--quiet', action='store_true', help='no progress output')
    return p


def main(argv=None):
    """Run the evaluation (or re-render one) and write OUT/report.md, results.json, PNGs."""
    args = build_parser().parse_args(argv)

    def log(msg):
        if not args.quiet:
            print(msg, file=sys.stderr, flush=True)

    command = 'python -m fhmm_ros.tools.evaluate ' + ' '.join(
        sys.argv[1:] if argv is None else list(argv))
    if args.render is not None:
        results = json.loads(args.render.read_text())
    else:
        settings = protocol.Settings(
            seed=args.seed, trials=args.trials, iterations=args.iterations, tol=args.tol,
            n_chains=args.chains, n_states=args.states, big_topology=args.big_topology,
            train_size=args.train_size, distance_samples=args.distance_samples, rate=args.rate)
        if settings.trials < 1 or settings.iterations < 0 or settings.distance_samples < 1:
            raise SystemExit('evaluate: --trials and --distance-samples must be >= 1, '
                             '--iterations >= 0')
        log(f'loading {args.data} at {args.rate:g} Hz')
        try:
            data, joint_names = evaluation.load_takes(args.data, args.rate, args.classes)
        except ValueError as exc:
            raise SystemExit(f'evaluate: {exc}') from None
        if len(data) < 2:
            raise SystemExit('evaluate: need at least two classes')
        with runner_of(args) as runner:
            results = evaluation.run(settings, data, joint_names, jobs=runner, log=log)
        results['command'] = command
        results['cutoff_hz'] = args.cutoff
        results['data'] = str(args.data)
        results['source'] = provenance.source_version()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.render is None:
        (args.out / 'results.json').write_text(json.dumps(results))
    path = report.write(results, args.out)
    log(f'wrote {path} ({results["seconds"]:.0f} s of computation)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
