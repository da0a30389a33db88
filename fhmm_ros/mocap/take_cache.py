"""
Retargeted takes kept on disk, so that loading a take again skips its inverse kinematics.

IK (mocap.ik) is nine tenths of the time of loading a take. Its result depends on the take's
and its skeleton's files, the two rates, the robot (fhmm_ros/data, the shipped MuJoCo model)
and the code and libraries that solve it; the key holds all of them (SHA-256 of the files'
bytes, the sources of fhmm_ros.mocap, numpy, scipy and mujoco versions), so an entry is used
only for exactly the inputs it was computed from, and equals a fresh solve bit for bit.
joblib.Memory keeps the entries (written atomically; one it cannot read is recomputed).

Only the default retargeter is cached (a custom IKRetargeter is solved every time). The
folder: <cache>/retarget, where <cache> is library.cache.default_cache_dir()
($FHMM_ROS_CACHE_DIR, else $ROS_HOME/fhmm_ros/cache, else ~/.ros/fhmm_ros/cache). Deleting
it is always safe; beyond MAX_BYTES the least recently used entries go.
"""
import functools
import hashlib
import pathlib
import threading
import warnings

import numpy as np

CACHE_FORMAT = 1
SUBFOLDER = 'retarget'
MAX_BYTES = 256 << 20     # HDM05's 188 takes at 30 Hz are about 10 MB
_MEMORIES = {}
_UNUSABLE = set()        # folders already warned about
_LOCK = threading.Lock()


def default_folder():
    """Return the retarget cache folder under the fhmm_ros cache folder."""
    from fhmm_ros.library.cache import default_cache_dir
    return default_cache_dir() / SUBFOLDER


def file_digest(path):
    """Return the SHA-256 (hex) of a file's bytes."""
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


@functools.lru_cache(maxsize=1)
def code_fingerprint():
    """Return the SHA-256 of what IK depends on besides the take: code, robot, libraries."""
    import mujoco
    import scipy
    from .robot import data_path, model_path
    here = pathlib.Path(__file__).resolve().parent
    digest = hashlib.sha256(f'format {CACHE_FORMAT} numpy {np.__version__} scipy '
                            f'{scipy.__version__} mujoco {mujoco.__version__}'.encode())
    files = [*sorted(here.glob('*.py')), *sorted(data_path('.').glob('*.yaml')),
             *sorted(model_path('.').glob('*.xml'))]
    for path in files:
        digest.update(path.name.encode() + b'\0' + path.read_bytes() + b'\0')
    return digest.hexdigest()


@functools.lru_cache(maxsize=1)
def default_joint_names():
    """Return the joint names of the default retargeter's robot (the shipped OP3)."""
    from .robot import load_robot
    return load_robot().joint_names


def _solve(amc_path, asf_path, rate, source_rate, key):
    """Return the default retargeter's joint angles (T, J) of a take (key: the cache key)."""
    from .amc import read_amc
    from .asf import read_asf
    from .ik import retarget_ik
    amc = read_amc(amc_path, read_asf(asf_path))
    return np.asarray(retarget_ik(amc, rate, source_rate), dtype=np.float64)


def _memory(folder):
    """Return the joblib Memory of a folder and the cached solver, made once per process."""
    import joblib
    folder = str(pathlib.Path(folder).expanduser())
    with _LOCK:
        if folder not in _MEMORIES:
            memory = joblib.Memory(folder, verbose=0)
            try:
                memory.reduce_size(bytes_limit=MAX_BYTES)
            except OSError:
                pass
            _MEMORIES[folder] = memory.cache(_solve, ignore=['amc_path', 'asf_path'])
        return _MEMORIES[folder]


def cached_ik(amc_path, asf_path, rate, source_rate, folder=None):
    """
    Return the default retargeter's joint angles (T, J) of a take, from the cache if there.

    The files are read again only when the entry is missing. A folder that cannot be made
    or written (or no joblib) warns once per folder, and the take is solved without the cache.
    """
    args = (str(amc_path), str(asf_path), float(rate), float(source_rate))
    key = (code_fingerprint(), file_digest(amc_path), file_digest(asf_path), *args[2:])
    folder = default_folder() if folder is None else pathlib.Path(folder)
    try:
        return np.array(_memory(folder)(*args, key))
    except (OSError, ImportError) as exc:
        if str(folder) not in _UNUSABLE:
            _UNUSABLE.add(str(folder))
            warnings.warn(f'retarget cache {folder} is not usable ({exc}); solving IK '
                          f'without it', RuntimeWarning, stacklevel=2)
        return _solve(*args, key)
