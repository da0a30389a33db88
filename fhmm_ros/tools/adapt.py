"""
Add a motion class to an existing library from new demonstrations; the others stay as they are.

    python -m fhmm_ros.tools.adapt --models my_library --bag wave1 --bag wave2 --label wave
    python -m fhmm_ros.tools.train --add --models my_library --bag wave1 --label wave  # same

Only the new model's .npz and the index are written: no other model is retrained and no
other model file is rewritten. In a hybrid library (train --hybrid) the new class's HMM is
measured against the library's HMM space; it gets an FHMM only if its nearest neighbour is
closer than the library's threshold. Classes whose nearest neighbour is now the new class are
re-evaluated with the same rule, and the index records it (top-level 'adaptations', and
'hybrid.reevaluated' in their provenance); one the rule would now give an FHMM is reported
as stale, to be retrained with train --hybrid when its data is at hand.
The work is done by fhmm_ros.training.extend.
"""
import argparse
import pathlib
import sys

from fhmm_ros.library import load_library
from fhmm_ros.tools._args import positive_int
from fhmm_ros.training.data import bag_motions
from fhmm_ros.training.extend import add_to_library, summary


def run(models, bags, label, iterations=100, tol=None, seed=0, distance_samples=10,
        licence=None, short_takes='error', quiet=False):
    """Add `label` from rosbag2 demonstrations to the library `models`; return exit status."""
    try:
        rate = load_library(models).rate_hz
        data = bag_motions(bags, label, rate)
        data_name = ', '.join(pathlib.Path(b).name for b in bags)
        lib, add = add_to_library(models, data[label], label, iterations, tol, seed,
                                  distance_samples, data_name, licence, short_takes)
    except (ValueError, OSError, RuntimeError) as exc:
        print(f'adapt: error: {exc}', file=sys.stderr)
        return 1
    if not quiet:
        for line in summary(add, label):
            print(line, file=sys.stderr)
        print(f'library {lib.path} now has {len(lib)} models', file=sys.stderr)
    return 0


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='adapt', description=__doc__.strip().splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(__doc__.strip().splitlines()[1:]))
    p.add_argument('--models', required=True, metavar='DIR', help='library folder to extend')
    p.add_argument('--bag', action='append', required=True, metavar='PATH',
                   help='a rosbag2 demonstration of the new class (repeatable)')
    p.add_argument('--label', required=True, help='label of the new class')
    p.add_argument('--iterations', type=positive_int, default=100,
                   help='EM iterations (default 100)')
    p.add_argument('--tol', type=float, default=None,
                   help='stop early when the log-likelihood gains less (default: never)')
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--distance-samples', type=positive_int, default=10,
                   help='sampled sequences per model for the distances (default 10)')
    p.add_argument('--licence', help='licence of the new data (default: unspecified)')
    p.add_argument('--short-takes', choices=('error', 'skip'), default='error')
    p.add_argument('--quiet', action='store_true')
    return p


def main(argv=None):
    """Run the adapt command; return its exit status."""
    args = parser().parse_args(argv)
    return run(args.models, args.bag, args.label, args.iterations, args.tol, args.seed,
               args.distance_samples, args.licence, args.short_takes, args.quiet)


if __name__ == '__main__':
    sys.exit(main())
