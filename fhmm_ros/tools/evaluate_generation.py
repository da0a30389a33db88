"""
Compare generation methods leave-one-performer-out on HDM05 (issue 15's numbers and figures).

    python -m fhmm_ros.tools.evaluate_generation --data ../shared/data/hdm05 \
        --cache /tmp/gen_lopo --json docs/generation.json --markdown docs/generation_tables.md \
        --figures docs/figures

Trains (once; cached in --cache) one FHMM 2x15 per class on two performers with the default
library's settings, scores each method against the third performer's takes, and prints the
tables (fhmm_ros.experiments.generation_eval says what each number is).
"""
import argparse
import json
import pathlib
import sys

from fhmm_ros.experiments import generation_eval
from fhmm_ros.tools._args import find_hdm05, positive_int

FIGURES = {'squat1Reps': ('l_hip_pitch', 'l_knee', 'l_sho_pitch'),
           'kickLFront1Reps': ('l_hip_pitch', 'l_knee', 'r_sho_roll')}


def main(argv=None):
    """Run the comparison; return the exit status."""
    p = argparse.ArgumentParser(prog='evaluate_generation',
                                description=__doc__.strip().splitlines()[0])
    p.add_argument('--data', type=pathlib.Path, default=None,
                   help='HDM05 folder (default: $FHMM_HDM05 or ../shared/data/hdm05)')
    p.add_argument('--cache', type=pathlib.Path, required=True,
                   help='folder of the fold libraries (trained if missing)')
    p.add_argument('--jobs', type=positive_int, default=1, help='models trained in parallel')
    p.add_argument('--json', type=pathlib.Path, default=None, help='write the results here')
    p.add_argument('--markdown', type=pathlib.Path, default=None,
                   help='write the tables here')
    p.add_argument('--figures', type=pathlib.Path, default=None,
                   help='write generation_lopo_<class>.png here')
    args = p.parse_args(argv)
    root = args.data or find_hdm05()
    if root is None or not (root / 'asf').is_dir():
        print('evaluate_generation: error: HDM05 not found; pass --data or set FHMM_HDM05',
              file=sys.stderr)
        return 1
    try:
        results = generation_eval.run(root, args.cache, jobs=args.jobs)
        tables = generation_eval.markdown(results)
        if args.json:
            args.json.write_text(json.dumps(results, indent=1, sort_keys=True) + '\n')
        if args.markdown:
            args.markdown.write_text(tables)
        if args.figures:
            args.figures.mkdir(parents=True, exist_ok=True)
            for label, joints in FIGURES.items():
                generation_eval.figure(root, args.cache, label, joints,
                                       args.figures / f'generation_lopo_{label}.png')
    except (ValueError, OSError) as exc:
        print(f'evaluate_generation: error: {exc}', file=sys.stderr)
        return 1
    print(tables)
    return 0


if __name__ == '__main__':
    sys.exit(main())
