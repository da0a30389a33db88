"""
Train a motion-model library: one FHMM (or HMM) per label from takes or rosbag2 demonstrations.

    python -m fhmm_ros.tools.train ../shared/data/hdm05 --out models/hdm05
    python -m fhmm_ros.tools.train --bag wave1 --bag wave2 --label wave --out models/mine
    python -m fhmm_ros.tools.train bags_by_label/ --out models/mine   # <label>/<bag>/ folders
    python -m fhmm_ros.tools.train ../shared/data/hdm05 --out m --select bic   # shape per label
    python -m fhmm_ros.tools.train ../shared/data/hdm05 --out m --hybrid       # HMM/FHMM mix
    python -m fhmm_ros.tools.train --add --models m --bag wave1 --label wave   # one more class
    python -m fhmm_ros.tools.train ../shared/data/hdm05 --out m --scheduler tcp://HOST:8786

A source folder is a dataset (class folders of .amc takes, skeletons in asf/) or a folder of
rosbag2 bags per label. A --bag without --label contributes one sequence per label segment
it records (its /ground_truth/label messages). Without --tol every model runs exactly
--iterations EM iterations (the paper's protocol). The work is done by fhmm_ros.training.
"""
import argparse
import pathlib
import sys

from fhmm_ros.core.features import FeatureMap
from fhmm_ros.core.hmm import GaussianHMM
from fhmm_ros.core.scoring import Emission
from fhmm_ros.tools import adapt
from fhmm_ros.tools._args import add_runner_arguments, exemplars_arg, positive_int, runner_of
from fhmm_ros.training import build, data as training_data
from fhmm_ros.training.build import train_library  # noqa: F401 (public since before the layer)
from fhmm_ros.training.data import dataset_motions, take_name  # noqa: F401 (idem)
from fhmm_ros.training.fit import DEFAULT_CANDIDATES, parse_specs

DEFAULTS = {'model': 'fhmm', 'chains': 2, 'states': 15, 'iterations': 100, 'seed': 0,
            'topology': 'left-to-right', 'rate': 30.0}


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='train', description=__doc__.strip().splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(__doc__.strip().splitlines()[1:]))
    p.add_argument('source', nargs='?', help='dataset folder, or folder of <label>/<bag>/')
    p.add_argument('--bag', action='append', default=[], metavar='PATH',
                   help='a rosbag2 demonstration (repeatable)')
    p.add_argument('--label', help='label of every --bag (default: the labels they record)')
    p.add_argument('--out', help='library folder to write (required unless --add)')
    p.add_argument('--model', choices=('fhmm', 'hmm'), default=DEFAULTS['model'])
    p.add_argument('--chains', type=positive_int, default=DEFAULTS['chains'],
                   help='Markov chains of an FHMM (default 2)')
    p.add_argument('--states', type=positive_int, default=DEFAULTS['states'],
                   help='states per chain (default 15)')
    p.add_argument('--states-per-second', type=float, default=None, metavar='RATE',
                   help='give a long motion more states: max(--states, RATE x the median '
                   'length of its takes in seconds) per chain (default: --states for all)')
    p.add_argument('--topology', choices=('left-to-right', 'ergodic'),
                   default=DEFAULTS['topology'])
    p.add_argument('--iterations', type=positive_int, default=DEFAULTS['iterations'],
                   help='EM iterations (default 100)')
    p.add_argument('--tol', type=float, default=None,
                   help='stop early when the log-likelihood gains less (default: never)')
    p.add_argument('--exemplars', type=exemplars_arg, default='all',
                   help="takes per label, drawn with --seed, or 'all' (default)")
    p.add_argument('--labels', nargs='+', help='train only these labels')
    p.add_argument('--rate', type=float, default=DEFAULTS['rate'],
                   help='frame rate of the models in Hz (default 30)')
    p.add_argument('--seed', type=int, default=DEFAULTS['seed'])
    p.add_argument('--licence', help='licence of the data (default: from the dataset README)')
    p.add_argument('--attribution', help='attribution text file to ship with the models')
    p.add_argument('--short-takes', choices=('error', 'skip'), default='error',
                   help='takes shorter than the left-to-right states: fail (default) or skip')
    p.add_argument('--min-covar', type=float, default=None, metavar='VAR',
                   help="variance floor of every joint in rad^2 (default: the core's 1e-3); "
                   'see docs/hybrid.md for its effect on unseen performers')
    p.add_argument('--min-covar-relative', type=float, default=None, metavar='FRACTION',
                   help="floor each observed feature's variance at FRACTION x its variance "
                   "over all the library's training frames (the same floors for every "
                   'class; --min-covar, if given, bounds them below); see docs/training.md')
    p.add_argument('--speeds', type=float, nargs='+', default=None, metavar='FACTOR',
                   help='also train on every take replayed at these speed factors, e.g. '
                   '0.8 1.25 (a new performer may move faster or slower than the takes); '
                   'see docs/training.md')
    p.add_argument('--mirror', nargs='+', default=None, metavar='LABEL',
                   help='also train these classes on their takes mirrored left to right '
                   '(for tasks that name no side, e.g. lieDownFloor, not depositFloorR: a new '
                   'performer may lead with the other side); see docs/training.md')
    p.add_argument('--velocity-span', type=int, default=0, metavar='FRAMES',
                   help='also observe each joint velocity, a causal difference over FRAMES '
                   'frames (default 0: positions only; the default library uses 4)')
    p.add_argument('--velocity-weight', type=float, default=0.1, metavar='SECONDS',
                   help='velocity (rad/s) x SECONDS is what the models see (default 0.1)')
    p.add_argument('--body-tilt', type=float, default=None, metavar='WEIGHT',
                   help='also observe the body tilt (which way is up, seen from the pelvis; '
                   "two channels from each take's root orientation, fhmm_ros.core.tilt) "
                   'times WEIGHT; .amc takes only, or bags that record the channels '
                   '(default: joints only); see docs/training.md')
    p.add_argument('--emission-dof', type=float, default=None, metavar='DOF',
                   help='recognition scores each joint of a frame by a Student-t with DOF '
                   'degrees of freedom (fitted mean, variance as scale; robust to a joint a '
                   'new performer holds differently) instead of the Gaussian EM fits '
                   '(default: Gaussian; the default library uses 10)')
    p.add_argument('--init', choices=GaussianHMM.INITS, default=None,
                   help="how EM starts: random (the paper's; default) or segments (each take "
                   'cut into equal runs, one per state, in order, staggered per FHMM chain; '
                   'the model does not depend on the seed; the default library uses it)')
    p.add_argument('--recentre-by', metavar='REGEX',
                   help="move each performer's takes onto one neutral pose before training "
                   "(the median of their take starts onto the performers' mean); performers "
                   "are named by the regex's first group in the take name, e.g. "
                   "'HDM_([A-Za-z0-9]+)_' for HDM05 (tried there and not kept: see "
                   'docs/training.md)')
    add_runner_arguments(p)
    g = p.add_argument_group('model selection and hybrid libraries (fhmm_ros.training)')
    g.add_argument('--select', choices=('bic', 'heldout'),
                   help="choose each label's shape among --candidates by BIC or by held-out "
                   'log-likelihood (cross-validated over takes)')
    g.add_argument('--candidates', metavar='SPEC',
                   help="shapes to choose from, e.g. 'fhmm:2x5,2x10,2x15;hmm:5,10,15' "
                   f"(default {DEFAULT_CANDIDATES['fhmm']!r} for --model fhmm, "
                   f"{DEFAULT_CANDIDATES['hmm']!r} for hmm, both with --hybrid)")
    g.add_argument('--restarts', type=positive_int, default=1,
                   help='EM initialisations per candidate, best kept (default 1)')
    g.add_argument('--select-folds', type=positive_int, default=3,
                   help='folds over takes for --select heldout (default 3)')
    g.add_argument('--hybrid', action='store_true',
                   help='train HMM and FHMM per label; keep the FHMM only for labels whose '
                   'nearest neighbour in the HMM space is closer than a held-out threshold')
    g.add_argument('--hmm-states', type=positive_int,
                   help="states of the hybrid library's HMMs (default: --states)")
    g.add_argument('--hybrid-folds', type=positive_int, default=3,
                   help='folds over takes choosing the threshold (default 3)')
    g.add_argument('--group-by', metavar='REGEX',
                   help="hold out groups of takes instead, named by the regex's first group "
                   "in the take name, e.g. 'HDM_([a-z]+)_' leaves one actor out")
    g.add_argument('--distance-samples', type=positive_int, default=10,
                   help='sampled sequences per model for the distances (default 10)')
    a = p.add_argument_group('adding a class to a library (same as the adapt tool)')
    a.add_argument('--add', action='store_true',
                   help='add --label from --bag to the library --models; the other models '
                   'are not retrained and their files are not rewritten')
    a.add_argument('--models', metavar='DIR', help='the library --add extends')
    return p


def _train(args, runner):
    """Load the data the arguments name and train the library they ask for."""
    data, data_name, licence, attribution = training_data.load_source(
        args.source, args.bag, args.label, args.rate, args.labels,
        tilt=args.body_tilt is not None)
    data = training_data.with_tilt(data, args.body_tilt is not None)
    if args.attribution:
        attribution = pathlib.Path(args.attribution).read_text(encoding='utf-8')
    common = {'iterations': args.iterations, 'tol': args.tol, 'seed': args.seed,
              'jobs': runner, 'exemplars': args.exemplars, 'data_name': data_name,
              'licence': args.licence or licence or 'unspecified', 'attribution': attribution,
              'progress': not args.quiet, 'short_takes': args.short_takes,
              'min_covar': args.min_covar,
              'features': FeatureMap(args.velocity_span, args.velocity_weight,
                                     args.body_tilt or 1.0),
              'emission': Emission(args.emission_dof)}
    candidates = parse_specs(args.candidates, args.topology) if args.candidates else None
    if args.hybrid:
        return build.hybrid_library(
            data, args.out, chains=args.chains, states=args.states, hmm_states=args.hmm_states,
            topology=args.topology, select=args.select, candidates=candidates,
            restarts=args.restarts, select_folds=args.select_folds, folds=args.hybrid_folds,
            group_by=args.group_by, distance_samples=args.distance_samples, **common)
    if args.select:
        candidates = candidates or parse_specs(DEFAULT_CANDIDATES[args.model], args.topology)
        return build.select_library(data, args.out, candidates, args.select,
                                    restarts=args.restarts, folds=args.select_folds, **common)
    return build.train_library(data, args.out, kind=args.model, chains=args.chains,
                               states=args.states, topology=args.topology,
                               states_per_s=args.states_per_second,
                               recentre_by=args.recentre_by, init=args.init,
                               min_covar_relative=args.min_covar_relative,
                               speeds=args.speeds, mirror=args.mirror, **common)


def main(argv=None):
    """Run the train command; return its exit status."""
    args = parser().parse_args(argv)
    if args.add:
        if args.source or not (args.bag and args.label and args.models):
            parser().error('--add needs --models DIR, --bag PATH and --label NAME')
        if args.recentre_by:
            parser().error('--recentre-by trains a whole library; --add does not recentre')
        if args.min_covar_relative is not None:
            parser().error('--min-covar-relative trains a whole library; --add trains with '
                           'the floors the library records')
        if args.speeds is not None:
            parser().error('--speeds trains a whole library; --add trains the new class at '
                           'the speeds the library records')
        if args.mirror is not None:
            parser().error('--mirror trains a whole library; --add does not mirror')
        return adapt.run(args.models, args.bag, args.label, iterations=args.iterations,
                         tol=args.tol, seed=args.seed, distance_samples=args.distance_samples,
                         licence=args.licence, short_takes=args.short_takes, quiet=args.quiet)
    if not args.out:
        parser().error('--out DIR is required')
    if bool(args.source) == bool(args.bag):
        parser().error('give a source folder or --bag PATH (not both)')
    if args.states_per_second is not None and (args.select or args.hybrid):
        parser().error('--states-per-second sizes a plain library; --select and --hybrid '
                       'choose their own shapes')
    if args.init is not None and (args.select or args.hybrid or args.model != 'hmm'):
        parser().error('--init starts a plain HMM library (--model hmm, not --select or '
                       '--hybrid)')
    if args.min_covar_relative is not None and (args.select or args.hybrid):
        parser().error('--min-covar-relative floors a plain library (not --select or '
                       '--hybrid)')
    if args.speeds is not None and (args.select or args.hybrid):
        parser().error('--speeds trains a plain library (not --select or --hybrid)')
    if args.mirror is not None and (args.select or args.hybrid):
        parser().error('--mirror trains a plain library (not --select or --hybrid)')
    if args.recentre_by and (args.select or args.hybrid):
        parser().error('--recentre-by trains a plain library (not --select or --hybrid)')
    try:
        with runner_of(args) as runner:
            lib = _train(args, runner)
    except (ValueError, OSError, RuntimeError) as exc:   # TrainingError, LibraryError, FitError
        print(f'train: error: {exc}', file=sys.stderr)   # name the file and the field
        return 1
    if not args.quiet:
        print(f'wrote {len(lib)} models to {lib.path}', file=sys.stderr)
        record = lib.records.get('hybrid')
        if record:
            print(f'hybrid: threshold {record["threshold"]:.4g} nats/frame; FHMMs for '
                  f'{", ".join(record["fhmm_classes"]) or "no class"}', file=sys.stderr)
        for m in lib:
            sel = m.provenance.get('selection')
            if sel and 'chosen' in sel:
                print(f'{m.label}: {sel["chosen"]} by {sel["criterion"]} (BIC: '
                      f'{sel["chosen_by_bic"]})', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
