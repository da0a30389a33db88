r"""
Leave-one-performer-out evaluation: recognise performers the models never saw.

    evaluate_lopo ../shared/data/hdm05 --settings fhmm:2x15@0.03 hmm:15@0.03 \\
        --windows 1 2 --out lopo.json --markdown lopo.md [--cache /tmp/lopo_cache]
    evaluate_lopo ../shared/data/hdm05 --settings fhmm:2x15@0.1 --windows 1 \\
        --calibrate fhmm_ros/models/default     # write the recognition record into a library

Each setting is KIND:[CHAINSx]STATES@VARIANCE_FLOOR. Fold libraries are cached by a hash of
the settings and the training takes, so re-scoring reuses them; one trained by other code (its
recorded training-code hash differs) is retrained unless --reuse-stale-cache. --calibrate
writes the calibration (per-model offsets, unknown thresholds per mode, window length, how it
was chosen and the LOPO figures of the choice) into that library's index as the
'recognition' record, which the recognizer node reads; the library must have been trained
with the same settings on every performer. See fhmm_ros.experiments.lopo and
docs/results.md.
"""
import argparse
import json
import pathlib
import sys
import time

from fhmm_ros.core.engine import RECORD
from fhmm_ros.experiments import lopo


def window_arg(text):
    """Parse one --windows value: seconds (a float), or lengths joined by '+' (kept as text)."""
    try:
        lopo.window_spec(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return float(text) if '+' not in text else lopo.window_name(text)


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='evaluate_lopo', description=__doc__.strip().splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(__doc__.strip().splitlines()[1:]))
    p.add_argument('data', help='dataset folder (class folders of HDM05 takes)')
    p.add_argument('--settings', nargs='+', default=['fhmm:2x15@0.03', 'hmm:15@0.03'],
                   help='candidate settings, e.g. fhmm:2x15@0.03 hmm:15@0.1 hmm:20@0.03+v4 '
                   '(+vSPAN[xWEIGHT]: also observe joint velocities over SPAN frames; +tDOF: '
                   'score frames by a Student-t of DOF degrees; +dRATE: at least RATE states '
                   "per second of a class's median take, e.g. hmm:20@0.03+v4x0.2+t5+d7; "
                   'the full list of options: fhmm_ros.experiments.lopo.parse_settings, e.g. '
                   '+eLABEL,LABEL: score those classes led with either side)')
    p.add_argument('--iterations', type=int, default=100, help='EM iterations (default 100)')
    p.add_argument('--seed', type=int, default=0, help='training and stream-order seed')
    p.add_argument('--normalisers', nargs='+', default=['none'], choices=lopo.NORMALISERS,
                   help='per-model score offsets to compare (default none)')
    p.add_argument('--windows', nargs='+', type=window_arg, default=[2.0],
                   help='window lengths (s) to compare for window mode (default 2); 1+2 '
                   "scores a 1 s and a 2 s window together (the engine's window_scales)")
    p.add_argument('--cache', default='/tmp/lopo_cache', help='fold library cache folder')
    p.add_argument('--reuse-stale-cache', action='store_true',
                   help='reuse cached fold libraries trained by other code (another training '
                   'code hash, or none recorded) instead of retraining them; the report '
                   'counts them')
    p.add_argument('--jobs', type=int, default=1, help='models trained in parallel')
    p.add_argument('--out', help='write every figure as JSON here')
    p.add_argument('--markdown', help='write the summary tables here')
    p.add_argument('--label-map', action='store_true',
                   help="window mode may decide by a label map (a logistic map of the models' "
                   "scores) fitted on the inner folds' windows, used where it beats the "
                   'argmax cross-fitted over them; results are keyed ... / label map')
    p.add_argument('--calibrate', metavar='LIBRARY',
                   help="write the chosen setting's calibration into this library's index")
    p.add_argument('--merge', nargs='+', metavar='JSON',
                   help='also merge the results of earlier runs (their --out files) over '
                   'the same folds; choices are made again over every candidate')
    p.add_argument('--screen', action='store_true',
                   help="only the choice rule's figures (inner and outer whole takes and "
                   'window results, no offsets, thresholds or grids): a cheap first look at '
                   'costly candidates; not with --normalisers, --label-map, --calibrate or '
                   '--merge')
    p.add_argument('--quiet', action='store_true')
    return p


def main(argv=None):
    """Run the protocol; return the exit status."""
    args = parser().parse_args(argv)
    try:
        candidates = [lopo.Settings(iterations=args.iterations, seed=args.seed,
                                    **lopo.parse_settings(s)) for s in args.settings]
    except ValueError as exc:
        parser().error(str(exc))
    start = time.perf_counter()

    def say(text):
        if not args.quiet:
            print(f'[{time.perf_counter() - start:7.1f} s] {text}', file=sys.stderr, flush=True)

    if args.screen:
        return screen(args, candidates, say, start)
    try:
        takes = lopo.load_takes(args.data, tilt=any(c.tilt is not None for c in candidates))
        cache = args.cache = lopo.FoldCache(args.cache, args.reuse_stale_cache)
        report = lopo.run(takes, candidates, args.normalisers, args.windows, cache,
                          args.jobs, args.seed, say, label_map=args.label_map)
        report['stale_cache_reused'] = len(cache.stale)
        if cache.stale:
            say(f'{len(cache.stale)} cached fold libraries were trained by other code '
                '(--reuse-stale-cache): their figures may differ from a fresh run')
        if args.merge:
            earlier = [json.loads(pathlib.Path(f).read_text(encoding='utf-8'))
                       for f in args.merge]
            report = lopo.merge([_float_keys(r) for r in earlier] + [report])
            candidates += [lopo.Settings(**c) for c in report['candidates']
                           if c not in [x.record() for x in candidates]]
    except (ValueError, OSError) as exc:
        print(f'evaluate_lopo: error: {exc}', file=sys.stderr)
        return 1
    report['summaries'] = lopo.summaries(report)
    report['seconds'] = time.perf_counter() - start
    publish(args, report, lopo.markdown(report))
    if args.calibrate:
        return calibrate(args, takes, candidates, report, say)
    return 0


def screen(args, candidates, say, start):
    """Run lopo.screen: print its table, write --out and --markdown; return the status."""
    if args.normalisers != ['none'] or args.label_map or args.calibrate or args.merge:
        parser().error('--screen takes no --normalisers, --label-map, --calibrate or --merge')
    try:
        cache = lopo.FoldCache(args.cache, args.reuse_stale_cache)
        tilt = any(c.tilt is not None for c in candidates)
        takes = lopo.load_takes(args.data, tilt=tilt)
        report = lopo.screen(takes, candidates, args.windows, cache, args.jobs, args.seed, say)
    except (ValueError, OSError) as exc:
        print(f'evaluate_lopo: error: {exc}', file=sys.stderr)
        return 1
    report['stale_cache_reused'] = len(cache.stale)
    report['seconds'] = time.perf_counter() - start
    publish(args, report, lopo.screen_markdown(report))
    return 0


def publish(args, report, text):
    """Print a report's tables; write the report to --out and the tables to --markdown."""
    print(text)
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(report, indent=1, default=float),
                                          encoding='utf-8')
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text, encoding='utf-8')


def _float_keys(report):
    """Restore the float quantile keys JSON turned into strings."""
    for f in report['folds'].values():
        for r in f['results'].values():
            r['tradeoff'] = {float(q): v for q, v in r['tradeoff'].items()}
    return report


def calibrate(args, takes, candidates, report, say):
    """Write the chosen setting's calibration into the library --calibrate names."""
    key = report['choice']
    chosen = next(r for f in report['folds'].values() for k, r in f['results'].items()
                  if k == key)
    settings = next(c for c in candidates if c.record() == chosen['settings'])
    say(f'calibrating {args.calibrate} with {key}')
    s = report['summaries']
    figures = {'choice': key, 'figures': {k: v for k, v in s[key].items() if k != 'per_class'},
               'nested': {k: v for k, v in s['nested'].items() if k != 'per_class'},
               'candidates': [lopo.Settings(**c).name for c in report['candidates']],
               'normalisers': report['normalisers'],
               'windows': report['windows'], 'iterations': args.iterations}
    try:
        record = lopo.write_calibration(args.calibrate, takes, settings, chosen['normaliser'],
                                        chosen['window_s'], args.cache, args.jobs, args.seed,
                                        figures, label_map=chosen.get('label_map', False))
    except (ValueError, OSError) as exc:
        print(f'evaluate_lopo: error: {exc}', file=sys.stderr)
        return 1
    say(f'wrote the {RECORD!r} record: thresholds {record["threshold"]}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
