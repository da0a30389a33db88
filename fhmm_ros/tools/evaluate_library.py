r"""
Score a model library on the takes of a dataset: whole takes, then each performer's stream.

    evaluate_library DATA                          # the default library
    evaluate_library DATA --models my_library --performers mm tr --exclude-seen \
        --out heldout.json --markdown heldout.md
    evaluate_library alice_bag bob_bag             # labelled JointState recordings

Each input is a dataset folder or a rosbag2 recording. A dataset folder holds one folder of
.amc takes per class (HDM05's layout, skeletons in DATA/asf); each take's performer comes from
its name (HDM_<who>_...). A bag is one performer (named by its folder) whose label segments
(/ground_truth/label, as mocap2bag writes) are the takes; a bag without the body tilt is
scored by the joints alone. The figures are those of a
leave-one-performer-out fold (docs/results.md) for this one library, scored as the recognizer
node scores it with its calibration record: whole takes right, per class, and each
performer's takes streamed back to back (seeded shuffled order) through the node's engine,
window results counted from 1 s into each take, segments with switching boundaries, continuous
mode. Takes of classes the library has no model for are left out and counted, and so are
unreadable inputs (named on stderr). The report says how many takes the library was trained
on (their figures are not on people it never saw); --exclude-seen leaves them out. Exit
status 2 when nothing is left to score or the library cannot be loaded.
"""
import argparse
import json
import pathlib
import sys

from fhmm_ros.experiments import heldout
from fhmm_ros.library import LibraryError, load_library


def parser():
    """Return the command-line parser."""
    lines = __doc__.strip().splitlines()
    p = argparse.ArgumentParser(prog='evaluate_library', description=lines[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(lines[1:]))
    p.add_argument('inputs', nargs='+', metavar='DATA_OR_BAG',
                   help='dataset folders (class folders of .amc takes) and rosbag2 recordings '
                   '(one performer each, takes by their labels)')
    p.add_argument('--models', help='library folder (default: the library shipped inside)')
    p.add_argument('--performers', nargs='+', metavar='WHO',
                   help='score only these performers (default: every one in DATA)')
    p.add_argument('--exclude-seen', action='store_true',
                   help='leave out takes any model of the library was trained on')
    p.add_argument('--leave-class-out', action='store_true',
                   help="also motions outside the library: drop each class's model in turn "
                   'and count the takes and window results still given a label (slower)')
    p.add_argument('--seed', type=int, default=0, help='stream order seed (default 0)')
    p.add_argument('--out', help='write every figure as JSON here')
    p.add_argument('--markdown', help='write the summary table here too')
    p.add_argument('--quiet', action='store_true', help='no progress lines on stderr')
    return p


def is_bag(path):
    """Tell whether a path is a rosbag2 recording (its folder, or its storage file)."""
    return (path / 'metadata.yaml').is_file() or path.suffix in ('.db3', '.mcap')


def main(argv=None):
    """Run the tool; return its exit status."""
    args = parser().parse_args(argv)

    def say(text):
        if not args.quiet:
            print(f'evaluate_library: {text}', file=sys.stderr, flush=True)
    try:
        lib = load_library(args.models).recognition_view()
    except (LibraryError, OSError) as exc:
        print(f'evaluate_library: {exc}', file=sys.stderr)
        return 2
    takes, left, bags = [], {}, []
    for given in map(pathlib.Path, args.inputs):
        if is_bag(given):
            bags.append(given)
            continue
        if not given.is_dir():
            print(f'evaluate_library: {given} is neither a dataset folder nor a bag',
                  file=sys.stderr)
            return 2
        say(f'loading {given} at {lib.rate_hz:g} Hz')
        try:
            loaded, not_loaded = heldout.load(given, lib, args.performers)
        except ValueError as exc:   # no class folders; a take named without its performer
            print(f'evaluate_library: {exc}', file=sys.stderr)
            return 2
        takes += loaded
        for reason, names in not_loaded.items():
            left.setdefault(reason, []).extend(names)
    if bags:
        from_bags, bag_left, lib = heldout.load_bags(bags, lib)
        takes += from_bags
        for reason, names in bag_left.items():
            left.setdefault(reason, []).extend(names)
    found = len(takes) + sum(len(v) for v in left.values())
    kept, dropped = heldout.split_takes(lib, takes, args.performers, args.exclude_seen)
    for reason, names in dropped.items():      # bags' other performers, and seen takes
        left.setdefault(reason, []).extend(names)
    for reason, names in left.items():
        say(f'left out ({reason}): {len(names)} takes')
    for line in left.get('unreadable', ()):
        print(f'evaluate_library: unreadable: {line}', file=sys.stderr)
    if not kept:
        print(f'evaluate_library: no takes left to score (of {found} found)', file=sys.stderr)
        return 2
    report = heldout.evaluate(lib, kept, seed=args.seed, leave_out=args.leave_class_out,
                              progress=say)
    report['left_out'] = {reason: len(names) for reason, names in left.items()}
    text = heldout.markdown(report)
    print(text, end='')
    if args.markdown:
        pathlib.Path(args.markdown).write_text(text)
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(report, indent=1, default=float) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
