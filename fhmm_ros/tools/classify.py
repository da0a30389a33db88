"""
Classify motion takes (.amc) or rosbag2 recordings with a model library; print JSON lines.

    python -m fhmm_ros.tools.classify ../shared/data/hdm05/squat1Reps/*.amc
    python -m fhmm_ros.tools.classify --models my_library recording_bag/

One JSON object per input: {"file", "label", "log_likelihoods": {label: log P / frames}};
the label is the model with the highest likelihood. A bag holding several labelled takes
gives one line per take, with its index in "segment". The default library is used unless
--models names another. Unreadable inputs are reported on stderr (exit status 1).
"""
import argparse
import json
import pathlib
import sys

from fhmm_ros.library import load_library
import numpy as np


_MAPS = {}


def motions_of(path, rate, tilt=False):
    """Return [(segment index or None, Motion)] for an .amc take (with tilt) or a bag."""
    path = pathlib.Path(path)
    if (path / 'metadata.yaml').is_file() or path.suffix in ('.db3', '.mcap'):
        from fhmm_ros.mocap import load_bag
        from fhmm_ros.mocap.bag import IF_PRESENT
        motions = load_bag(path, rate=rate, tilt=IF_PRESENT if tilt else False)
        return [(k if len(motions) > 1 else None, m) for k, m in enumerate(motions)]
    from fhmm_ros.mocap import load_map, load_motion
    if 'default' not in _MAPS:       # parsing the retargeting map once saves 50 ms a take
        _MAPS['default'] = load_map()
    return [(None, load_motion(path, rate=rate, mapping=_MAPS['default'], tilt=tilt))]


def classify_file(lib, path):
    """Return the JSON-ready result dicts of one input file."""
    results = []
    for segment, motion in motions_of(path, lib.rate_hz, lib.observes_tilt):
        try:
            scorer = lib.for_channels(motion.joint_names)     # no tilt: the joints alone
            columns = scorer.columns(motion.joint_names)
        except KeyError as exc:
            raise ValueError(f'{path}: {exc.args[0]}') from None
        X = np.asarray(motion.positions)[:, columns]
        label, scores = scorer.classify(X)
        result = {'file': str(path), 'label': label, 'log_likelihoods': scores}
        if segment is not None:
            result['segment'] = segment
        results.append(result)
    return results


def main(argv=None):
    """Run the classify command; return its exit status."""
    p = argparse.ArgumentParser(prog='classify', description=__doc__.strip().splitlines()[0])
    p.add_argument('files', nargs='+', metavar='FILE', help='.amc takes or rosbag2 bags')
    p.add_argument('--models', help='library folder (default: the library shipped inside)')
    p.add_argument('--either-side', nargs='+', metavar='LABEL',
                   help='score these classes led with either side (each model mixed with its '
                   "mirror image; 'none': none), instead of the ones the library's "
                   'calibration lists (none in the shipped library)')
    args = p.parse_args(argv)
    try:
        lib = load_library(args.models)
        if args.either_side is not None:
            lib = lib.recognising_either_side(args.either_side)   # ['none']: none
        lib = lib.recognition_view()
    except ValueError as exc:
        print(f'classify: error: {exc}', file=sys.stderr)
        return 1
    status = 0
    for path in args.files:
        try:
            results = classify_file(lib, path)
        except (ValueError, OSError) as exc:
            print(f'classify: error: {exc}', file=sys.stderr)
            status = 1
            continue
        for result in results:
            print(json.dumps(result), flush=True)
    return status


if __name__ == '__main__':
    sys.exit(main())
