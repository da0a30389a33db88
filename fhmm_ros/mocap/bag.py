"""
rosbag2 in and out with the pure-Python `rosbags` library (no ROS installation needed).

Written bags (rosbag2 format version 9, as ROS 2 Jazzy writes) hold the takes back to back:
  /joint_states         sensor_msgs/msg/JointState, one per frame: names, positions, velocities
                        by finite difference, header stamp = bag timestamp = frame time.
  /ground_truth/label   std_msgs/msg/String, one per take, at the stamp of the take's first
                        frame: the take's label. A label holds until the next one.
The same truth is in the bag's metadata (metadata.yaml, custom_data key 'fhmm_ros/takes'): a
JSON list of {label, source, start_ns, end_ns, frames, rate} with end_ns the last frame's stamp.

load_bag returns a list of Motions: one per label segment when the bag has label messages
(frames before the first label get the `label` argument), otherwise one Motion with `label`.
"""
import json
import pathlib
import shutil

from fhmm_ros.core.tilt import TILT_CHANNELS
import numpy as np
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores
import yaml

from .errors import BagError
from .motion import Motion
from .robot import load_robot
from .timebase import resample_times

JOINT_TOPIC = '/joint_states'
LABEL_TOPIC = '/ground_truth/label'
JOINT_TYPE = 'sensor_msgs/msg/JointState'
LABEL_TYPE = 'std_msgs/msg/String'
TAKES_KEY = 'fhmm_ros/takes'
BAG_VERSION = 9
STORAGES = {'sqlite3': StoragePlugin.SQLITE3, 'mcap': StoragePlugin.MCAP}
DEFAULT_START_NS = 1_000_000_000   # stamps start at 1 s: a zero stamp means "not stamped"
_NS = 1_000_000_000
IF_PRESENT = 'if_present'   # load_bag(tilt=...): the tilt channels when the bag has them

_TYPESTORE = None


def typestore():
    """Return the ROS 2 Jazzy message types of rosbags, built on first use."""
    global _TYPESTORE
    if _TYPESTORE is None:
        _TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
    return _TYPESTORE


def _stamp(ns):
    ts = typestore()
    return ts.types['builtin_interfaces/msg/Time'](sec=int(ns // _NS), nanosec=int(ns % _NS))


def joint_state_bytes(ns, names, positions, velocities):
    """Serialise one JointState to CDR bytes."""
    ts = typestore()
    header = ts.types['std_msgs/msg/Header'](stamp=_stamp(ns), frame_id='')
    msg = ts.types[JOINT_TYPE](header=header, name=list(names),
                               position=np.ascontiguousarray(positions, dtype=np.float64),
                               velocity=np.ascontiguousarray(velocities, dtype=np.float64),
                               effort=np.zeros(0, dtype=np.float64))
    return bytes(ts.serialize_cdr(msg, JOINT_TYPE))


def label_bytes(label):
    """Serialise one std_msgs/String to CDR bytes."""
    ts = typestore()
    return bytes(ts.serialize_cdr(ts.types[LABEL_TYPE](data=str(label)), LABEL_TYPE))


def _velocities(motion):
    if len(motion) < 2:
        return np.zeros_like(motion.positions)
    return np.gradient(motion.positions, 1.0 / motion.rate, axis=0)


def write_bag(motions, path, storage='sqlite3', start_ns=DEFAULT_START_NS):
    """
    Write Motions back to back into a new bag; return the take records stored in it.

    All motions must share joint names and rate. Nothing is left on disk if writing fails.
    """
    motions = list(motions)
    if not motions:
        raise ValueError('write_bag: no motions to write')
    if storage not in STORAGES:
        raise ValueError(f'storage: expected one of {sorted(STORAGES)}, got {storage!r}')
    names, rate = motions[0].joint_names, motions[0].rate
    for m in motions:
        if m.joint_names != names or m.rate != rate:
            raise ValueError(f'write_bag: {m.source} has joints/rate {m.rate} Hz unlike the '
                             f'first motion ({rate} Hz); resample or load with one map')
    path = pathlib.Path(path)
    if path.exists():
        raise BagError(path, None, 'output exists already; not overwriting')
    records, frame = [], 0
    try:
        with Writer(path, version=BAG_VERSION, storage_plugin=STORAGES[storage]) as writer:
            joints = writer.add_connection(JOINT_TOPIC, JOINT_TYPE, typestore=typestore())
            labels = writer.add_connection(LABEL_TOPIC, LABEL_TYPE, typestore=typestore())
            for m in motions:
                stamps = start_ns + np.rint((frame + np.arange(len(m))) * _NS / rate)
                stamps = stamps.astype(np.int64)
                writer.write(labels, int(stamps[0]), label_bytes(m.label))
                velocities = _velocities(m)
                for ns, q, dq in zip(stamps, m.positions, velocities):
                    writer.write(joints, int(ns), joint_state_bytes(int(ns), names, q, dq))
                records.append({'label': m.label, 'source': m.source, 'start_ns': int(stamps[0]),
                                'end_ns': int(stamps[-1]), 'frames': len(m), 'rate': rate})
                frame += len(m)
            writer.set_custom_data(TAKES_KEY, json.dumps(records))
    except BaseException:
        shutil.rmtree(path, ignore_errors=True)
        raise
    return records


def read_takes(path):
    """Return the take records of a bag written by write_bag, or None if it has none."""
    meta = pathlib.Path(path) / 'metadata.yaml'
    if not meta.is_file():
        return None
    try:
        info = yaml.safe_load(meta.read_text())['rosbag2_bagfile_information']
        text = (info.get('custom_data') or {}).get(TAKES_KEY)
        return json.loads(text) if text is not None else None
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise BagError(meta, None, f'unreadable {TAKES_KEY} metadata: {exc}')


def _read(path, topic):
    """Return ([(bag ns, msg)] on topic, [(bag ns, label)]) or raise BagError."""
    path = pathlib.Path(path)
    if not path.exists():
        raise BagError(path, None, 'no such bag')
    ts = typestore()
    samples, labels = [], []
    try:
        with Reader(path) as reader:
            wanted = [c for c in reader.connections if c.topic == topic]
            if not wanted:
                topics = sorted({c.topic for c in reader.connections})
                raise BagError(path, None, f'no topic {topic!r}; the bag has {topics}')
            for c in wanted:
                if c.msgtype != JOINT_TYPE:
                    raise BagError(path, None, f'topic {topic!r} has type {c.msgtype}, '
                                   f'expected {JOINT_TYPE}')
            marks = [c for c in reader.connections
                     if c.topic == LABEL_TOPIC and c.msgtype == LABEL_TYPE]
            for index, (conn, ns, raw) in enumerate(reader.messages(wanted + marks)):
                try:
                    msg = ts.deserialize_cdr(raw, conn.msgtype)
                except Exception as exc:   # rosbags raises assorted errors on corrupt CDR
                    raise BagError(path, None, f'message {index} on {conn.topic} at {ns} ns '
                                   f'cannot be decoded: {exc}')
                if conn.topic == topic:
                    samples.append((ns, msg))
                else:
                    labels.append((ns, msg.data))
    except BagError:
        raise
    except Exception as exc:   # ReaderError, sqlite3/mcap errors on corrupt or partial bags
        raise BagError(path, None, f'cannot read bag: {type(exc).__name__}: {exc}')
    return samples, labels


def _positions(path, topic, samples, joint_names):
    """Gather (bag ns, stamp ns, positions in joint order) arrays from JointState messages."""
    bag_ns = np.empty(len(samples), dtype=np.int64)
    stamp_ns = np.empty(len(samples), dtype=np.int64)
    positions = np.empty((len(samples), len(joint_names)))
    columns_for = {}
    for i, (ns, msg) in enumerate(samples):
        names = tuple(msg.name)
        if len(msg.position) != len(names):
            raise BagError(path, None, f'{topic} message {i} at {ns} ns: {len(names)} names '
                           f'but {len(msg.position)} positions')
        columns = columns_for.get(names)
        if columns is None:
            where = {n: k for k, n in enumerate(names)}
            missing = [n for n in joint_names if n not in where]
            if missing:
                raise BagError(path, None, f'{topic} message {i} at {ns} ns lacks joint '
                               f'{missing[0]!r}' + (f' (and {len(missing) - 1} more)'
                                                    if len(missing) > 1 else ''))
            columns = columns_for[names] = np.array([where[n] for n in joint_names])
        positions[i] = np.asarray(msg.position)[columns]
        bag_ns[i] = ns
        stamp_ns[i] = msg.header.stamp.sec * _NS + msg.header.stamp.nanosec
    if not np.isfinite(positions).all():
        bad = int(np.nonzero(~np.isfinite(positions).all(axis=1))[0][0])
        raise BagError(path, None, f'{topic} message {bad} has a non-finite position')
    return bag_ns, stamp_ns, positions


def load_bag(path, topic=JOINT_TOPIC, rate=30.0, label=None, joint_names=None, tilt=False):
    """
    Read JointStates from a bag as Motions of the humanoid at `rate` Hz (see module doc).

    Joints are matched by name (any order, extra joints ignored, a missing one is an error).
    Frames are timed by header stamps, or by bag timestamps when any stamp is zero, and
    resampled onto a regular grid from each segment's first frame. joint_names: default the
    robot's; tilt: True: the body tilt channels (core.tilt, e.g. from mocap2bag) follow them
    (a bag without them is then an error naming them); IF_PRESENT: they do when the first
    message has them (then every message must); False: the joints alone.
    """
    if tilt not in (True, False, IF_PRESENT):
        raise ValueError(f'tilt must be True, False or {IF_PRESENT!r}, got {tilt!r}')
    joint_names = tuple(joint_names) if joint_names is not None else load_robot().joint_names
    samples, labels = _read(path, topic)
    if not samples:
        raise BagError(path, None, f'topic {topic!r} has no messages')
    if tilt == IF_PRESENT:
        tilt = all(n in samples[0][1].name for n in TILT_CHANNELS)
    if tilt:
        joint_names += tuple(n for n in TILT_CHANNELS if n not in joint_names)
    bag_ns, stamp_ns, positions = _positions(path, topic, samples, joint_names)
    times = stamp_ns if (stamp_ns > 0).all() else bag_ns
    marks = sorted(labels, key=lambda x: x[0])
    segment = np.searchsorted(np.array([ns for ns, _ in marks], dtype=np.int64), bag_ns,
                              side='right') - 1     # -1: before the first label
    names = [label] + [text for _, text in marks]
    motions = []
    for k in np.unique(segment):
        rows = np.nonzero(segment == k)[0]
        order = rows[np.argsort(times[rows], kind='stable')]
        t = times[order]
        keep = np.concatenate([[True], np.diff(t) > 0])    # drop repeated stamps, keep first
        order, t = order[keep], t[keep]
        grid = resample_times((t - t[0]) / _NS, positions[order], rate)
        motions.append(Motion(joint_names=joint_names, positions=grid, rate=rate,
                              label=names[k + 1], source=str(path)))
    return motions
