"""
Find takes and their skeletons on disk and load them as Motions of the humanoid.

Layout: a root folder with one sub-folder per motion class holding .amc takes; skeletons in
`<root>/asf/` or beside the takes. A take's skeleton is the .asf whose file stem is the longest
prefix of the take's stem that ends at a word boundary (HDM_bd.asf for
HDM_bd_squat1Reps_001_120.amc, 01.asf for 01_02.amc, never 01.asf for 010_02.amc).
"""
import pathlib

from fhmm_ros.core.tilt import TILT_CHANNELS
import numpy as np

from .amc import read_amc
from .asf import read_asf
from .errors import AmcError, MocapError
from .motion import Motion
from .retarget import load_map, retarget as _map_retarget
from .tilt import take_tilt
from .timebase import resample_regular, unwrap

# Acclaim .amc files carry no frame rate; HDM05 and CMU both capture at 120 Hz.
ACCLAIM_RATE = 120.0
SKELETON_DIR = 'asf'


def _is_amc(path):
    return path.is_file() and path.suffix.lower() == '.amc'


def _prefix_length(skeleton_stem, take_stem):
    """Return len(skeleton_stem) if it prefixes take_stem at a word boundary, else -1."""
    if not take_stem.startswith(skeleton_stem):
        return -1
    rest = take_stem[len(skeleton_stem):]
    return len(skeleton_stem) if not rest or not rest[0].isalnum() else -1


def skeleton_dirs(take):
    """Return the folders searched for a take's skeleton, nearest first."""
    take = pathlib.Path(take)
    dirs = [take.parent, take.parent / SKELETON_DIR, take.parent.parent / SKELETON_DIR]
    unique = []
    for d in dirs:
        if d.is_dir() and d.resolve() not in [u.resolve() for u in unique]:
            unique.append(d)
    return unique


def _skeleton_files(take):
    """Return the .asf files of a take's skeleton folders, nearest folder first."""
    return [c for folder in skeleton_dirs(take) for c in sorted(folder.iterdir())
            if c.suffix.lower() == '.asf' and c.is_file()]


def find_skeleton(take, candidates=None):
    """Return the .asf file belonging to a take, or raise AmcError saying where it looked."""
    take = pathlib.Path(take)
    candidates = _skeleton_files(take) if candidates is None else candidates
    best, best_length = None, -1
    for candidate in candidates:
        length = _prefix_length(candidate.stem, take.stem)
        if length > best_length:
            best, best_length = candidate, length
    if best is None:
        looked = ', '.join(str(d) for d in skeleton_dirs(take)) or str(take.parent)
        raise AmcError(take, None, f'no skeleton: no .asf whose stem prefixes {take.stem!r} in '
                       f'{looked}')
    return best


RETARGETERS = ('ik', 'map')


def _check_method(method):
    if method not in RETARGETERS:
        raise ValueError(f'retarget: expected one of {RETARGETERS}, got {method!r}')
    return method


def load_motion(path, rate=30.0, label=None, skeleton=None, mapping=None,
                source_rate=ACCLAIM_RATE, retarget='ik', retargeter=None, cache=True,
                tilt=False):
    """
    Load one .amc take as a Motion of the humanoid at `rate` Hz.

    label defaults to the take's folder name (its class); skeleton to find_skeleton(path).
    retarget='ik' (default) solves inverse kinematics on the OP3 model within the joint limits
    at `rate` Hz (fhmm_ros.mocap.ik); retarget='map' applies the YAML map `mapping` (default
    HDM05 -> OP3) at the source rate and resamples; retargeter replaces the default
    IKRetargeter (other weights). Malformed files raise a MocapError. cache: the default
    retargeter's solutions are kept on disk (mocap.take_cache) unless False; a folder puts
    them there instead of the default one. tilt: the body tilt channels (core.tilt, from the
    root's orientation; mocap.tilt) follow the joints as two more columns.
    """
    method = _check_method(retarget)
    path = pathlib.Path(path)
    if not _is_amc(path):
        raise AmcError(path, None, 'not an .amc file')
    if skeleton is None or isinstance(skeleton, (str, pathlib.Path)):
        skeleton = read_asf(skeleton if skeleton is not None else find_skeleton(path))
    if (method == 'ik' and retargeter is None and cache is not False
            and pathlib.Path(skeleton.path or '').is_file()):
        from .take_cache import cached_ik, default_joint_names
        positions = cached_ik(path, skeleton.path, rate, source_rate,
                              folder=None if cache is True else cache)
        names = default_joint_names()
    elif method == 'ik':
        from .ik import default_retargeter, retarget_ik
        solver = retargeter if retargeter is not None else default_retargeter()
        positions = retarget_ik(read_amc(path, skeleton), rate, source_rate, solver)
        names = solver.robot.joint_names
    else:
        amc = read_amc(path, skeleton)
        mapping = mapping if mapping is not None else load_map()
        # unwrap again at the new rate: fewer frames may turn a fast spin into a jump above pi
        positions = unwrap(resample_regular(_map_retarget(amc, mapping), source_rate, rate))
        names = mapping.robot.joint_names
    if tilt:
        channels = take_tilt(read_amc(path, skeleton), rate, source_rate)
        if len(channels) != len(positions):
            raise AmcError(path, None, f'{len(channels)} tilt frames for {len(positions)} '
                           'frames of joint angles')
        positions = np.hstack([positions, channels])
        names = tuple(names) + TILT_CHANNELS
    return Motion(joint_names=names, positions=positions, rate=rate,
                  label=label if label is not None else path.parent.name, source=str(path))


def class_folders(root):
    """Return the sub-folders of a dataset root that hold .amc takes, sorted by name."""
    root = pathlib.Path(root)
    if not root.is_dir():
        raise MocapError(root, None, 'dataset root is not a folder')
    folders = [d for d in sorted(root.iterdir())
               if d.is_dir() and d.name != SKELETON_DIR and any(map(_is_amc, d.iterdir()))]
    if not folders:
        raise MocapError(root, None, 'no class folders with .amc takes')
    return folders


def takes(folder):
    """Return the .amc files of one class folder, sorted by name."""
    return [p for p in sorted(pathlib.Path(folder).iterdir()) if _is_amc(p)]


def load_takes(paths, rate=30.0, mapping=None, source_rate=ACCLAIM_RATE, _skeletons=None,
               retarget='ik', cache=True, tilt=False):
    """Load .amc takes as Motions labelled by folder, reading each skeleton once (load_motion)."""
    _check_method(retarget)
    if retarget == 'map':
        mapping = mapping if mapping is not None else load_map()
    skeletons = {} if _skeletons is None else _skeletons
    listings = {}
    motions = []
    for take in map(pathlib.Path, paths):
        if take.parent not in listings:
            listings[take.parent] = _skeleton_files(take)
        asf = find_skeleton(take, listings[take.parent])
        if asf not in skeletons:
            skeletons[asf] = read_asf(asf)
        motions.append(load_motion(take, rate=rate, skeleton=skeletons[asf], mapping=mapping,
                                   source_rate=source_rate, retarget=retarget, cache=cache,
                                   tilt=tilt))
    return motions


def load_dataset(root, rate=30.0, mapping=None, source_rate=ACCLAIM_RATE, retarget='ik',
                 cache=True, tilt=False):
    """Load every take under root as {label: [Motion, ...]}, labels and takes sorted by name."""
    _check_method(retarget)
    if retarget == 'map':
        mapping = mapping if mapping is not None else load_map()
    skeletons = {}
    return {folder.name: load_takes(takes(folder), rate=rate, mapping=mapping,
                                    source_rate=source_rate, _skeletons=skeletons,
                                    retarget=retarget, cache=cache, tilt=tilt)
            for folder in class_folders(root)}
