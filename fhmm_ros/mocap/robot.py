"""The humanoid as data: joint names, axes and limits from a YAML file (default: ROBOTIS OP3)."""
from dataclasses import dataclass
import importlib.resources
import pathlib

import numpy as np
import yaml

from .errors import MapError

DEFAULT_ROBOT = 'op3.yaml'


def data_path(name):
    """Return the path of a file shipped in fhmm_ros/data."""
    return pathlib.Path(str(importlib.resources.files('fhmm_ros') / 'data' / name))


def model_path(name='scene.xml'):
    """Return the path of the shipped OP3 MuJoCo model (scene.xml: robot and floor; op3.xml)."""
    return pathlib.Path(str(importlib.resources.files('fhmm_ros') / 'robots' / 'robotis_op3'
                            / name))


@dataclass(frozen=True)
class Robot:
    """Joint names in order, unit axes (zero pose, body frame) and limits in radians."""

    name: str
    joint_names: tuple
    axes: np.ndarray     # (J, 3)
    lower: np.ndarray    # (J,)
    upper: np.ndarray    # (J,)
    source: str

    def index(self, joint):
        """Return the column of a joint, or raise KeyError naming the robot."""
        try:
            return self.joint_names.index(joint)
        except ValueError:
            raise KeyError(f'joint {joint!r} is not a joint of {self.name} ({self.source})')

    def clamp(self, positions):
        """Clip positions (..., J) into the joint limits."""
        positions = np.asarray(positions, dtype=float)
        if positions.shape[-1:] != (len(self.joint_names),):
            raise ValueError(f'positions: expected last axis {len(self.joint_names)} '
                             f'({self.name}), got shape {positions.shape}')
        return np.clip(positions, self.lower, self.upper)

    def within_limits(self, positions):
        """Return a boolean array (..., J): True where a position lies inside its limits."""
        positions = np.asarray(positions, dtype=float)
        return (positions >= self.lower) & (positions <= self.upper)


def _joint(path, i, entry):
    if not isinstance(entry, dict):
        raise MapError(path, None, f'joints[{i}]: expected a mapping, got {entry!r}')
    for key in ('name', 'axis', 'lower_deg', 'upper_deg'):
        if key not in entry:
            raise MapError(path, None, f'joints[{i}]: missing field {key!r}')
    axis = np.asarray(entry['axis'], dtype=float)
    if axis.shape != (3,) or not np.isfinite(axis).all() or np.linalg.norm(axis) == 0:
        raise MapError(path, None, f'joints[{i}] ({entry["name"]}): axis must be 3 numbers, '
                       f'not all zero, got {entry["axis"]!r}')
    lower, upper = float(entry['lower_deg']), float(entry['upper_deg'])
    if not lower < upper:
        raise MapError(path, None, f'joints[{i}] ({entry["name"]}): lower_deg {lower} must be '
                       f'below upper_deg {upper}')
    return str(entry['name']), axis / np.linalg.norm(axis), np.radians(lower), np.radians(upper)


def load_robot(path=None):
    """Load a robot definition YAML (default: the OP3 file shipped with the package)."""
    path = pathlib.Path(path) if path is not None else data_path(DEFAULT_ROBOT)
    try:
        spec = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise MapError(path, None, f'cannot read robot definition: {exc.strerror}')
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        raise MapError(path, mark.line + 1 if mark else None, f'invalid YAML: {exc}')
    if not isinstance(spec, dict) or not isinstance(spec.get('joints'), list):
        raise MapError(path, None, 'expected a mapping with a "joints" list')
    joints = [_joint(path, i, e) for i, e in enumerate(spec['joints'])]
    names = tuple(j[0] for j in joints)
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates or not names:
        raise MapError(path, None, f'joint names must be unique and non-empty: {duplicates}')
    arrays = [np.array([j[k] for j in joints]) for k in (1, 2, 3)]
    for array in arrays:
        array.setflags(write=False)
    return Robot(name=str(spec.get('name', path.stem)), joint_names=names, axes=arrays[0],
                 lower=arrays[1], upper=arrays[2], source=str(path))
