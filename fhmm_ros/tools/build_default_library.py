"""
Regenerate the default model library shipped in fhmm_ros/models/default/ from HDM05.

    python -m fhmm_ros.tools.build_default_library [--data ../shared/data/hdm05] [--jobs 2]

The settings live in fhmm_ros/data/default_library.yaml, where leave-one-performer-out chose
them (docs/results.md): the model per HDM05 class, its variance floor, every take at 30 Hz,
exactly 100 EM iterations, seed 0 (a take shorter than the states cannot train a
left-to-right chain: it is skipped and listed in the provenance). With a `recognition`
section the index also gets the recognizer's calibration (unknown thresholds, window length,
segment cut lag) from the held-out scores of LOPO folds trained with the same settings
(fhmm_ros.experiments.lopo.write_calibration), and the LOPO figures of the choice. Deterministic:
the same data, settings and numpy give byte-identical files, whatever --jobs or --scheduler.
The models derive from HDM05 and carry its CC BY-SA 3.0 attribution.
"""
import argparse
import pathlib
import sys
import tempfile
import time

from fhmm_ros.tools._args import add_runner_arguments, find_hdm05, runner_of
from fhmm_ros.training.build import default_settings, train_with_settings
from fhmm_ros.training.data import dataset_motions, take_name
import numpy as np

OUT = pathlib.Path(__file__).resolve().parents[1] / 'models' / 'default'
ATTRIBUTION = """# Attribution and licence of the default models

The motion models in this folder (*.npz, index.yaml) were trained on the Motion Capture
Database HDM05 (actors bd, bk, dg; 11 motion classes), retargeted to the 20 joints of the
ROBOTIS OP3. They are a derived work of HDM05 and are licensed, like HDM05, under the
Creative Commons Attribution-ShareAlike 3.0 Unported License (CC BY-SA 3.0,
https://creativecommons.org/licenses/by-sa/3.0/). The rest of fhmm_ros is Apache-2.0.

Attribution:

M. Müller, T. Röder, M. Clausen, B. Eberhardt, B. Krüger, A. Weber.
Documentation Mocap Database HDM05. Technical Report CG-2007-2, Universität Bonn, June 2007.

Changes made: joint angles retargeted from the HDM05 skeletons to the OP3 joint set,
resampled from 120 Hz to 30 Hz, and summarised as factorial hidden Markov model parameters
(python -m fhmm_ros.tools.build_default_library).
"""


def description(s):
    """Return the index description written from the settings."""
    shape = (f'{s["chains"]} chains x {s["states"]} {s["topology"]} states' if
             s['model'] == 'fhmm' else f'{s["states"]} {s["topology"]} states')
    if s.get('states_per_s') is not None:
        shape += f', more for long motions ({s["states_per_s"]:g} per second of a take)'
    takes = 'all takes' if s['exemplars'] == 'all' else f'{s["exemplars"]} takes'
    floor = '' if s.get('min_covar') is None else f', variance floor {s["min_covar"]:g} rad^2'
    relative = s.get('min_covar_relative')
    if relative is not None:
        floor += (f' or {relative:g} x each feature variance, if higher' if floor else
                  f', variance floor {relative:g} x each feature variance')
    if s.get('velocity_span'):
        floor += (f', observing joint positions and velocities (over {s["velocity_span"]} '
                  f'frames, x {s.get("velocity_weight", 0.1):g} s)')
    if s.get('speeds'):
        floor += (', each take also replayed at x' + '/'.join(f'{v:g}' for v in s['speeds'])
                  + ' speed')
    if s.get('init') == 'segments':
        floor += ', EM started from equal runs of each take'
    if s.get('recentre_by'):
        floor += ", each actor's takes moved onto one neutral pose"
    if s.get('body_tilt') is not None:
        floor += (f', also observing the body tilt (channels body_tilt_x, body_tilt_y, x '
                  f'{s["body_tilt"]:g}; a stream without them is scored on the joints alone)')
    if s.get('emission_dof') is not None:
        floor += (f', recognition scoring each joint by a Student-t of {s["emission_dof"]:g} '
                  'degrees of freedom')
    return (f'Default fhmm_ros library: one {s["model"].upper()} ({shape}) per HDM05 class, '
            f'{takes} of actors bd, bk, dg at {s["rate_hz"]:g} Hz, {s["iterations"]} EM '
            f'iterations{floor}, seed {s["seed"]}. Regenerate with python -m '
            'fhmm_ros.tools.build_default_library.')


def lopo_cache(folder, reuse_stale):
    """Return the fold cache at folder (lopo.FoldCache), reusing stale libraries if asked."""
    from fhmm_ros.experiments import lopo
    return lopo.FoldCache(folder, reuse_stale)


def _recentre(s):
    """Tell whether the settings recentre performers (the folds group them as LOPO does)."""
    from fhmm_ros.experiments import lopo
    pattern = s.get('recentre_by')
    if pattern and pattern != lopo.PERFORMER.pattern:
        raise ValueError(f'recentre_by {pattern!r}: LOPO folds group performers by '
                         f'{lopo.PERFORMER.pattern!r}; use that')
    return bool(pattern)


def calibrate(out, data, s, cache, jobs):
    """Write the recognition record (unknown thresholds, window, cut lag) by LOPO folds."""
    from fhmm_ros.experiments import lopo
    rec = s['recognition']
    takes = [(label, name, lopo.performer_of(name), np.asarray(m.positions), m)
             for label, items in sorted(data.items()) for name, m in items]
    settings = lopo.Settings(kind=s['model'], chains=s['chains'] if s['model'] == 'fhmm' else 1,
                             states=s['states'], iterations=s['iterations'],
                             min_covar=s['min_covar'], seed=s['seed'], topology=s['topology'],
                             velocity_span=int(s.get('velocity_span', 0)),
                             velocity_weight=float(s.get('velocity_weight', 0.1)),
                             emission_dof=s.get('emission_dof'),
                             states_per_s=s.get('states_per_s'),
                             recentre=_recentre(s), init=s.get('init') or 'random',
                             floor_relative=s.get('min_covar_relative'),
                             speeds=s.get('speeds'), tilt=s.get('body_tilt'),
                             unscored=rec.get('unscored'),
                             either_side=rec.get('either_side'))
    window = tuple(rec['window_s'] * x for x in rec.get('window_scales', [1.0]))
    with tempfile.TemporaryDirectory() as scratch:
        lopo.write_calibration(out, takes, settings, rec['normaliser'], window,
                               cache=cache or scratch, jobs=jobs, seed=s['seed'],
                               lopo_figures=rec.get('lopo'),
                               label_map=bool(rec.get('label_map', False)))


def main(argv=None):
    """Train the default library and write it; return the exit status."""
    p = argparse.ArgumentParser(prog='build_default_library',
                                description=__doc__.strip().splitlines()[0])
    p.add_argument('--data', type=pathlib.Path, default=None,
                   help='HDM05 folder (default: $FHMM_HDM05 or ../shared/data/hdm05)')
    p.add_argument('--out', type=pathlib.Path, default=OUT,
                   help=f'library folder to write (default: {OUT})')
    p.add_argument('--cache', type=pathlib.Path, default=None,
                   help='folder of the fold libraries the calibration trains (default: a '
                   'temporary one)')
    p.add_argument('--reuse-stale-cache', action='store_true',
                   help='reuse cached fold libraries trained by other code instead of '
                   'retraining them (see evaluate_lopo)')
    add_runner_arguments(p, jobs=2)
    args = p.parse_args(argv)
    data_root = args.data or find_hdm05()
    if data_root is None or not (data_root / 'asf').is_dir():
        print('build_default_library: error: HDM05 not found; pass --data or set FHMM_HDM05',
              file=sys.stderr)
        return 1
    s = default_settings()
    start = time.perf_counter()
    try:
        data = {k: [(take_name(m), m) for m in v]
                for k, v in dataset_motions(data_root, s['rate_hz'],
                                            tilt=s.get('body_tilt') is not None).items()}
        with runner_of(args) as runner:
            lib = train_with_settings(data, args.out, s, jobs=runner, progress=not args.quiet,
                                      attribution=ATTRIBUTION, description=description(s))
        if s.get('recognition'):
            cache = args.cache and lopo_cache(args.cache, args.reuse_stale_cache)
            calibrate(args.out, data, s, cache, args.jobs)
    except (ValueError, OSError, RuntimeError) as exc:
        print(f'build_default_library: error: {exc}', file=sys.stderr)
        return 1
    print(f'wrote {len(lib)} models to {lib.path} in {time.perf_counter() - start:.1f} s',
          file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
