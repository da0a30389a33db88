"""
Convert Acclaim takes to one rosbag2 of the humanoid's JointStates, with the labels as truth.

    python -m fhmm_ros.tools.mocap2bag ../shared/data/hdm05 --out hdm05_bag [--rate 30]
        [--storage sqlite3|mcap] [--map MAP.yaml] [--gap S] [--no-tilt]

Each input is an .amc take, a class folder of takes or a dataset root (one folder per class).
The takes are written in the order given (dataset roots: classes, then takes, by name) at
--rate Hz, back to back, or with --gap S seconds of silence between one take's last frame and
the next take's first (a recognizer in segment mode then closes a segment per take):
  /joint_states         sensor_msgs/msg/JointState per frame (names, positions, velocities by
                        finite difference; header stamp = bag time, from 1 s), and after
                        the joints two more channels body_tilt_x, body_tilt_y: the world's
                        up direction seen from the pelvis (fhmm_ros.core.tilt), which the
                        default library observes; --no-tilt writes the joints alone (a
                        robot's joint_states without an IMU).
  /ground_truth/label   std_msgs/msg/String at each take's first frame: the take's label.
The bag's metadata.yaml also records every take (custom_data 'fhmm_ros/takes': JSON list of
label, source, start_ns, end_ns, frames, rate), so a test knows the truth for every frame.
All inputs are read before anything is written; a malformed input leaves no bag behind.
"""
import argparse
import json
import pathlib
import shutil
import sys

from fhmm_ros.mocap.bag import (BAG_VERSION, DEFAULT_START_NS, joint_state_bytes, JOINT_TOPIC,
                                JOINT_TYPE, label_bytes, LABEL_TOPIC, LABEL_TYPE, STORAGES,
                                TAKES_KEY, typestore, write_bag)
from fhmm_ros.mocap.dataset import class_folders, load_takes, takes
from fhmm_ros.mocap.errors import MocapError
from fhmm_ros.mocap.retarget import load_map
import numpy as np

NS = 1_000_000_000


def expand(inputs):
    """Return the .amc takes named by files, class folders and dataset roots, in order."""
    found = []
    for item in map(pathlib.Path, inputs):
        if item.is_file():
            found.append(item)
        elif item.is_dir() and takes(item):
            found.extend(takes(item))
        elif item.is_dir():
            for folder in class_folders(item):
                found.extend(takes(folder))
        else:
            raise MocapError(item, None, 'no such take or folder')
    return found


def write_gapped_bag(motions, path, gap_s, storage='sqlite3', start_ns=DEFAULT_START_NS):
    """
    Write Motions like fhmm_ros.mocap.bag.write_bag, with gap_s of silence between takes.

    Take k+1's first frame is stamped gap_s after take k's last frame (gap_s = 0: one frame
    period after it, exactly as write_bag). Returns the take records stored in the bag.
    """
    from rosbags.rosbag2 import Writer
    motions = list(motions)
    names, rate = motions[0].joint_names, motions[0].rate
    for m in motions:
        if m.joint_names != names or m.rate != rate:
            raise ValueError(f'{m.source} has joints/rate {m.rate} Hz unlike the first take')
    path = pathlib.Path(path)
    if path.exists():
        raise ValueError(f'{path}: output exists already; not overwriting')
    records, t0 = [], int(start_ns)
    try:
        with Writer(path, version=BAG_VERSION, storage_plugin=STORAGES[storage]) as writer:
            joints = writer.add_connection(JOINT_TOPIC, JOINT_TYPE, typestore=typestore())
            labels = writer.add_connection(LABEL_TOPIC, LABEL_TYPE, typestore=typestore())
            for m in motions:
                stamps = (t0 + np.rint(np.arange(len(m)) * NS / rate)).astype(np.int64)
                writer.write(labels, int(stamps[0]), label_bytes(m.label))
                velocities = (np.gradient(m.positions, 1.0 / rate, axis=0) if len(m) > 1
                              else np.zeros_like(m.positions))
                for ns, q, dq in zip(stamps, m.positions, velocities):
                    writer.write(joints, int(ns), joint_state_bytes(int(ns), names, q, dq))
                records.append({'label': m.label, 'source': m.source, 'start_ns': int(stamps[0]),
                                'end_ns': int(stamps[-1]), 'frames': len(m), 'rate': rate})
                step = NS / rate if gap_s <= 0 else gap_s * NS
                t0 = int(stamps[-1] + round(step))
            writer.set_custom_data(TAKES_KEY, json.dumps(records))
    except BaseException:
        shutil.rmtree(path, ignore_errors=True)
        raise
    return records


def parser():
    """Build the command-line parser."""
    p = argparse.ArgumentParser(
        prog='mocap2bag', description='Write Acclaim .amc takes (files, class folders or '
        'dataset roots) as sensor_msgs/JointState of the humanoid into one rosbag2, with '
        '/ground_truth/label at each take start.')
    p.add_argument('inputs', nargs='+', metavar='TAKE_OR_DIR', help='.amc file, class folder '
                   'or dataset root')
    p.add_argument('--out', required=True, metavar='BAG', help='bag folder to create')
    p.add_argument('--rate', type=float, default=30.0, help='frame rate in Hz (default 30)')
    p.add_argument('--storage', choices=sorted(STORAGES), default='sqlite3',
                   help='rosbag2 storage plugin (default sqlite3)')
    p.add_argument('--map', metavar='YAML', default=None,
                   help='retargeting map (default: fhmm_ros/data/hdm05_to_op3.yaml)')
    p.add_argument('--tilt', action=argparse.BooleanOptionalAction, default=True,
                   help='write the body tilt channels body_tilt_x, body_tilt_y (from each '
                   "take's root orientation) in every JointState, after the joints (default); "
                   '--no-tilt: the joints alone')
    p.add_argument('--gap', type=float, default=0.0, metavar='S',
                   help='seconds of silence between takes (default 0: back to back); more '
                   "than the recognizer's gap_s ends its segment at each take")
    return p


def main(argv=None):
    """Convert and report; exit status 0 on success, 2 on bad input."""
    args = parser().parse_args(argv)
    if not args.rate > 0:
        parser().error(f'--rate must be positive, got {args.rate}')
    if not args.gap >= 0:
        parser().error(f'--gap must be >= 0, got {args.gap}')
    try:
        mapping = load_map(args.map)
        motions = load_takes(expand(args.inputs), rate=args.rate, mapping=mapping,
                             tilt=args.tilt)
        if not motions:
            raise MocapError(args.inputs[0], None, 'no .amc takes found')
        if args.gap > 0:
            records = write_gapped_bag(motions, args.out, args.gap, storage=args.storage)
        else:
            records = write_bag(motions, args.out, storage=args.storage)
    except (MocapError, ValueError) as exc:
        print(f'mocap2bag: error: {exc}', file=sys.stderr)
        return 2
    frames = sum(r['frames'] for r in records)
    labels = sorted({r['label'] for r in records})
    span = (records[-1]['end_ns'] - records[0]['start_ns']) / NS + 1 / args.rate
    print(f'wrote {len(records)} takes, {frames} frames ({span:.1f} s at {args.rate:g} Hz'
          f'{f", {args.gap:g} s between takes" if args.gap > 0 else ""}), {len(labels)} '
          f'labels to {args.out} ({args.storage})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
