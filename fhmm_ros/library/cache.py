"""
The generator's trajectories, kept on disk so that a restart reuses them instead of recomputing.

An entry is one shaped Trajectory (core.trajectory.generate) in an .npz named by the SHA-256
of its key. The key holds everything the trajectory depends on: the model's parameter arrays
(content hash) and class, its provenance (durations and end states), joint names and rate,
the method, the low-pass, the velocity/acceleration/jerk limits, the robot's joint limits, a
fingerprint of the source code of fhmm_ros.core and of this module and of the numpy/scipy
versions (a code change or an upgrade can change the numbers), and CACHE_FORMAT. The full
key is stored in the entry and compared on load, so an entry is used only for exactly the
inputs it was made from; one that is missing, unreadable, corrupt or mismatching is
recomputed and rewritten. Entries are written to a
temporary file and renamed, so a reader never sees half an entry; beyond MAX_ENTRIES the
least recently used are deleted. Deleting the folder is always safe.

The folder: $FHMM_ROS_CACHE_DIR if set, else $ROS_HOME/fhmm_ros/cache, else
~/.ros/fhmm_ros/cache (ROS_HOME's default is ~/.ros).
"""
from dataclasses import dataclass, field
import functools
import hashlib
import json
import os
import pathlib
import tempfile
import time

import fhmm_ros.core
from fhmm_ros.core.trajectory import generate, LIMITS, Trajectory
import numpy as np
import scipy

CACHE_FORMAT = 1
ENV_DIR = 'FHMM_ROS_CACHE_DIR'
ARRAYS = ('positions', 'velocities', 'accelerations', 'times')
MAX_ENTRY_BYTES = 64 << 20     # 10 000 frames x 20 joints x 4 arrays is 6 MB
MAX_ENTRIES = 256              # the default library's 11 motions take 1 MB per setting
STALE_TMP_S = 3600.0           # a temporary file this old was left by a writer that died


def default_cache_dir(environ=None):
    """Return $FHMM_ROS_CACHE_DIR, else $ROS_HOME/fhmm_ros/cache, else ~/.ros/fhmm_ros/cache."""
    environ = os.environ if environ is None else environ
    if environ.get(ENV_DIR):
        return pathlib.Path(environ[ENV_DIR]).expanduser()
    ros_home = environ.get('ROS_HOME') or os.path.join('~', '.ros')
    return pathlib.Path(ros_home).expanduser() / 'fhmm_ros' / 'cache'


@functools.lru_cache(maxsize=1)
def code_fingerprint():
    """Return the SHA-256 of the core's and this module's sources and numpy's, scipy's versions."""
    digest = hashlib.sha256(f'numpy {np.__version__} scipy {scipy.__version__}'.encode())
    # every core module, not only those generation imports today: a new import stays covered
    sources = sorted(pathlib.Path(fhmm_ros.core.__file__).parent.glob('*.py'))
    for source in [*sources, pathlib.Path(__file__)]:
        digest.update(source.name.encode() + b'\0' + source.read_bytes() + b'\0')
    return digest.hexdigest()


def model_digest(model):
    """Return the SHA-256 of a model's class and parameter arrays (dtype, shape and bytes)."""
    startprobs, transmats = model.chain_parameters()
    arrays = [*startprobs, *transmats, *model.chain_means(), np.asarray(model.covars_)]
    digest = hashlib.sha256(f'{type(model).__module__}.{type(model).__qualname__} '
                            f'{model.topology}'.encode())
    for a in map(np.asarray, arrays):
        digest.update(f'{a.dtype.str} {a.shape}'.encode() + np.ascontiguousarray(a).tobytes())
    return digest.hexdigest()


def _plain(value):
    """Return a JSON-serialisable copy of a provenance value (numpy scalars as Python ones)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def settings(library, lower, upper, method, cutoff_hz=0.0, order=4, limits=None):
    """
    Return what a library's trajectories depend on besides each model, as a JSON-able dict.

    Arguments as core.trajectory.generate (limits: its max_* keyword arguments, None or
    missing ones taking LIMITS as generate does).
    """
    limits = dict(limits or {})
    unknown = sorted(set(limits) - set(LIMITS))
    if unknown:
        raise ValueError(f'limits may hold {", ".join(LIMITS)}, got {unknown}')
    return {'joint_names': list(library.joint_names), 'rate_hz': float(library.rate_hz),
            'method': str(method), 'cutoff_hz': float(cutoff_hz or 0.0), 'order': int(order),
            'limits': {k: float(limits.get(k) or LIMITS[k]) for k in LIMITS},
            'lower': [float(x) for x in lower], 'upper': [float(x) for x in upper]}


def trajectory_key(motion, generation):
    """Return the key of a MotionModel's trajectory under settings() `generation`."""
    return {'format': CACHE_FORMAT, 'code': code_fingerprint(),
            'model': model_digest(motion.model),
            'provenance': json.dumps(motion.provenance, sort_keys=True, default=_plain),
            **generation}


def key_text(key):
    """Return the canonical JSON text of a key (what an entry stores and is compared on)."""
    return json.dumps(key, sort_keys=True, separators=(',', ':'))


class TrajectoryCache:
    """A folder of trajectory entries, one .npz per key, the least recently used pruned."""

    def __init__(self, folder=None, max_entries=MAX_ENTRIES):
        self.folder = pathlib.Path(folder).expanduser() if folder else default_cache_dir()
        self.max_entries = int(max_entries)

    def path(self, key):
        """Return the entry's file for a key."""
        digest = hashlib.sha256(key_text(key).encode()).hexdigest()
        return self.folder / f'{digest}.npz'

    def load(self, key):
        """Return the Trajectory stored for the key, or None if absent, corrupt or not this key."""
        path = self.path(key)
        try:
            if path.stat().st_size > MAX_ENTRY_BYTES:
                return None
            with np.load(path, allow_pickle=False) as entry:
                if str(entry['key']) != key_text(key):
                    return None
                arrays = {k: entry[k] for k in ARRAYS}
        except Exception:       # missing, truncated, not a zip, a member missing or unreadable
            return None
        trajectory = _checked(arrays, key['joint_names'])
        if trajectory is not None:
            try:
                os.utime(path)  # used now: pruned last
            except OSError:
                pass
        return trajectory

    def store(self, key, trajectory):
        """Write a trajectory under its key (atomically); raise OSError if the folder refuses."""
        self.folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix='.entry-', suffix='.tmp')
        try:
            with os.fdopen(fd, 'wb') as f:
                np.savez(f, key=np.array(key_text(key)),
                         **{k: np.asarray(getattr(trajectory, k), dtype=np.float64)
                            for k in ARRAYS})
            os.replace(tmp, self.path(key))
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        self.prune(keep=self.path(key))

    def prune(self, keep=None):
        """Delete the least recently used entries beyond max_entries, and stale temporaries."""
        now = time.time()
        entries = []
        for path in self.folder.iterdir():
            try:
                mtime = path.stat().st_mtime_ns / 1e9
                if path.suffix == '.tmp' and path.name.startswith('.entry-'):
                    if now - mtime > STALE_TMP_S:
                        path.unlink()
                elif path.suffix == '.npz' and path != keep:
                    entries.append((mtime, path))
            except OSError:     # removed meanwhile by another node: nothing to do
                pass
        entries.sort()
        for _, path in entries[:max(0, len(entries) + (keep is not None) - self.max_entries)]:
            try:
                path.unlink()
            except OSError:
                pass


def _checked(arrays, joint_names):
    """Return a Trajectory of an entry's arrays, or None when they do not form one."""
    Q, times = arrays['positions'], arrays['times']
    if Q.ndim != 2 or Q.shape[0] < 1 or Q.shape[1] != len(joint_names):
        return None
    if times.shape != Q.shape[:1] or any(arrays[k].shape != Q.shape
                                         for k in ('velocities', 'accelerations')):
        return None
    if any(a.dtype != np.float64 or not np.all(np.isfinite(a)) for a in arrays.values()):
        return None
    return Trajectory(tuple(joint_names), Q, arrays['velocities'], times,
                      arrays['accelerations'])


@dataclass
class Report:
    """What a library_trajectories call did: entries reused, generated, and write failures."""

    reused: int = 0
    generated: int = 0
    unwritable: list = field(default_factory=list)   # OSError messages, one per failed write


def library_trajectories(library, lower, upper, method, cutoff_hz=0.0, order=4, limits=None,
                         cache=None):
    """
    Return ({label: Trajectory}, Report) of every model of a library, reusing cached ones.

    Arguments as core.trajectory.generate (limits: its max_* keyword arguments); cache: a
    TrajectoryCache, or None to generate everything. Each trajectory equals generate()'s
    for the library's rate and joint names exactly.
    """
    limits = dict(limits or {})
    generation = settings(library, lower, upper, method, cutoff_hz, order, limits)
    trajectories, report = {}, Report()
    for m in library:
        key = None if cache is None else trajectory_key(m, generation)
        trajectory = None if cache is None else cache.load(key)
        if trajectory is not None:
            report.reused += 1
        else:
            trajectory = generate(m.model, library.rate_hz, library.joint_names, lower, upper,
                                  cutoff_hz=cutoff_hz, order=order, method=method,
                                  provenance=m.provenance, **limits)
            report.generated += 1
            if cache is not None:
                try:
                    cache.store(key, trajectory)
                except OSError as exc:
                    report.unwritable.append(f'{cache.folder}: {exc}')
        trajectories[m.label] = trajectory
    return trajectories, report
