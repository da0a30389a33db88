"""Command-line pieces shared by the tools: option types, the job runner, the HDM05 folder."""
import argparse
import os
import pathlib

from fhmm_ros.training.jobs import Runner

SCHEDULER_ENV = 'DASK_SCHEDULER_ADDRESS'


def find_hdm05(explicit=None):
    """
    Return the HDM05 folder, or None when there is none.

    explicit if given, else $FHMM_HDM05, else a shared/data/hdm05 above the package or the
    working folder.
    """
    if explicit:
        return pathlib.Path(explicit)
    if os.environ.get('FHMM_HDM05'):
        return pathlib.Path(os.environ['FHMM_HDM05'])
    places = [pathlib.Path(__file__).resolve(), pathlib.Path.cwd().resolve()]
    candidates = [p / 'shared' / 'data' / 'hdm05' for place in places
                  for p in [place] + list(place.parents)]
    candidates.append(pathlib.Path('/work/shared/data/hdm05'))
    return next((c for c in candidates if (c / 'asf').is_dir()), None)


def positive_int(text):
    """Parse a positive integer option."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f'expected a positive integer, got {value}')
    return value


def exemplars_arg(text):
    """Parse --exemplars: a positive integer or 'all'."""
    if text == 'all':
        return text
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer or 'all', got {text!r}")
    if value < 1:
        raise argparse.ArgumentTypeError(f'expected at least 1 exemplar, got {value}')
    return value


def add_runner_arguments(p, jobs=1, quiet=True):
    """Add --jobs, --scheduler (and --quiet) to a parser."""
    p.add_argument('--jobs', type=positive_int, default=jobs,
                   help=f'worker processes on this machine (default {jobs}; the results do not '
                   'depend on it)')
    p.add_argument('--scheduler', metavar='ADDRESS', default=os.environ.get(SCHEDULER_ENV),
                   help='run the fits on this dask.distributed scheduler, e.g. '
                   f'tcp://10.0.0.5:8786 (default ${SCHEDULER_ENV}; --jobs is then ignored)')
    if quiet:
        p.add_argument('--quiet', action='store_true', help='no progress output')


def runner_of(args):
    """Return the jobs.Runner the parsed --jobs, --scheduler and --quiet ask for."""
    return Runner(args.jobs, args.scheduler, progress=not getattr(args, 'quiet', False))
