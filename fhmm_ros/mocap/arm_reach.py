"""
The best any retargeter can do with an OP3 arm: per frame, the smallest pair of direction errors.

For one human frame's upper-arm and forearm directions (thorax frame, robot axes, as the
fidelity check compares them), search every arm configuration (shoulder pitch, shoulder roll,
elbow) within op3.yaml's limits for the smallest max(upper-arm error, forearm error). No
retargeter, whatever it optimises, does better on that frame: the bound ignores the speed
bound, the hand position and the other frames, which can only make a retargeter worse.

How: the upper arm depends on pitch and roll only, so those two run over a grid of the robot's
own kinematics (fhmm_ros.mocap.robot_fk, read from the MuJoCo model); at each grid point the
forearm turns about the elbow axis a, f(e) = (a.f0) a + cos(e) (f0 - (a.f0) a) + sin(e) a x f0,
so the elbow within its limits that brings it closest to the target is solved in closed form
(the unconstrained optimum, else the better limit).

Resolution: changing pitch and roll by (dp, dr) turns every arm direction by at most
|dp| + |dr| (the relative rotation is a product of the two hinge turns), so both errors, and
their max, change by at most that much; the elbow is exact. With grid steps (sp, sr) every
configuration is within (sp/2, sr/2) of a grid point, hence
    true minimum <= bound <= true minimum + resolution,  resolution = sp/2 + sr/2
(0.5 deg at the default 0.5 deg steps): a frame is surely beyond a threshold t when its bound
exceeds t + resolution, surely within when the bound is <= t.

The same Lipschitz argument makes the search cheap and still exact on the fine grid: a coarse
grid (every k-th fine point) is evaluated first, and only the fine points in coarse cells whose
value minus the coarse resolution does not exceed the best coarse value can hold the fine
grid's minimum (branch and bound); the answer equals the dense fine grid's.
"""
from dataclasses import dataclass
import pathlib

import numpy as np

from .fidelity import human_segments
from .human_fk import HumanPose
from .robot import load_robot
from .robot_fk import robot_tree
from .segments import check_bones

SIDES = ('l', 'r')
THRESHOLD_DEG = 25.0


@dataclass(frozen=True)
class ArmGrid:
    """An arm's (pitch, roll) grid: upper arm, elbow axis and forearm terms per point."""

    side: str
    shape: tuple              # (pitch points, roll points) of the fine grid
    coarse: int               # the coarse grid takes every `coarse`-th point
    angles: np.ndarray        # (G, 2) shoulder pitch, roll (rad), G = prod(shape), row-major
    upper: np.ndarray         # (G, 3) unit upper-arm direction, torso frame
    axis: np.ndarray          # (G, 3) unit elbow axis, torso frame
    along: np.ndarray         # (G,) a . f0, f0 the forearm at elbow zero
    perp: np.ndarray          # (G, 3) f0 - (a . f0) a
    cross: np.ndarray         # (G, 3) a x f0
    elbow_limits: tuple       # (lower, upper), radians
    resolution_deg: float     # the bound over-estimates the true minimum by at most this
    coarse_resolution_deg: float


@dataclass(frozen=True)
class ArmBound:
    """Per frame, the best configuration's errors (deg) and angles (pitch, roll, elbow; rad)."""

    minmax_deg: np.ndarray    # (T,) min over q of max(upper error, forearm error)
    upper_deg: np.ndarray     # (T,) the upper-arm error at that q
    forearm_deg: np.ndarray   # (T,) the forearm error at that q
    q: np.ndarray             # (T, 3)
    resolution_deg: float

    def blocked(self, threshold=THRESHOLD_DEG):
        """Return (T,) bool: no q has both errors <= threshold, up to the resolution."""
        return self.minmax_deg > threshold


def arm_joints(names, side):
    """Return the indices of `side`'s shoulder pitch, shoulder roll and elbow in `names`."""
    return [list(names).index(side + j) for j in ('_sho_pitch', '_sho_roll', '_el')]


def _arm_vectors(tree, side):
    """Return the robot's upper-arm and forearm unit vectors, in the roll and elbow bodies."""
    # as fhmm_ros.mocap.segments defines them: both along the elbow body's offset (the upper
    # arm from shoulder to elbow; the forearm continues it at elbow zero)
    offset = tree.offsets[list(tree.joint_names).index(side + '_el')]
    vector = offset / np.linalg.norm(offset)
    return vector, vector


def arm_grid(side, step_deg=0.5, coarse=8, tree=None, robot=None, unlimited=False):
    """
    Return the ArmGrid of arm `side` ('l' or 'r'), grid steps at most `step_deg`.

    `unlimited`: let the three arm joints turn fully (-pi..pi) instead of op3.yaml's limits, to
    tell what the limits block from what the joint axes block.
    """
    if side not in SIDES:
        raise ValueError(f'side must be one of {SIDES}, got {side!r}')
    if not step_deg > 0:
        raise ValueError(f'step_deg must be positive, got {step_deg!r}')
    if int(coarse) != coarse or coarse < 2 or coarse % 2:
        raise ValueError(f'coarse must be an even integer >= 2, got {coarse!r}')
    robot = load_robot() if robot is None else robot
    tree = robot_tree(robot=robot) if tree is None else tree
    pitch_j, roll_j, elbow_j = arm_joints(tree.joint_names, side)
    limits = {j: (-np.pi, np.pi) if unlimited else (float(robot.lower[j]), float(robot.upper[j]))
              for j in (pitch_j, roll_j, elbow_j)}
    axes = []
    for j in (pitch_j, roll_j):
        lo, hi = limits[j]
        cells = int(np.ceil(np.degrees(hi - lo) / (step_deg * coarse) - 1e-9))
        axes.append(np.linspace(lo, hi, cells * coarse + 1))   # coarse points nest in it
    steps = [float(np.degrees(a[1] - a[0])) for a in axes]
    pitch, roll = (a.ravel() for a in np.meshgrid(*axes, indexing='ij'))
    upper_vec, forearm_vec = _arm_vectors(tree, side)
    upper, forearm0, axis = (np.empty((len(pitch), 3)) for _ in range(3))
    for start in range(0, len(pitch), 8192):
        part = slice(start, start + 8192)
        q = np.zeros((len(pitch[part]), len(tree.joint_names)))
        q[:, pitch_j], q[:, roll_j] = pitch[part], roll[part]
        rot = tree.rotations(q)
        upper[part] = rot[:, roll_j] @ upper_vec
        forearm0[part] = rot[:, elbow_j] @ forearm_vec
        axis[part] = tree.world_axes(rot)[:, elbow_j]
    along = np.einsum('gi,gi->g', axis, forearm0)
    resolution = steps[0] / 2 + steps[1] / 2
    return ArmGrid(side=side, shape=(len(axes[0]), len(axes[1])), coarse=int(coarse),
                   angles=np.stack([pitch, roll], axis=1), upper=upper,
                   axis=axis, along=along, perp=forearm0 - along[:, None] * axis,
                   cross=np.cross(axis, forearm0),
                   elbow_limits=limits[elbow_j],
                   resolution_deg=resolution, coarse_resolution_deg=coarse * resolution)


def _forearm_terms(grid, rows, forearm):
    """Return alpha, beta, gamma (G', T): cos(forearm error) = alpha + beta cos e + gamma sin e."""
    alpha = grid.along[rows, None] * (grid.axis[rows] @ forearm.T)  # what the elbow cannot turn
    return alpha, grid.perp[rows] @ forearm.T, grid.cross[rows] @ forearm.T


def _best_forearm_cos(grid, alpha, beta, gamma):
    """Return the largest alpha + beta cos e + gamma sin e over the elbow's limits."""
    lo, hi = grid.elbow_limits
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    amplitude = np.hypot(beta, gamma)
    # the unconstrained optimum, direction (beta, gamma), is within the limits when it lies
    # within half their range of their middle; else the better of the two limits is the best
    inside = beta * np.cos(mid) + gamma * np.sin(mid) >= amplitude * np.cos(half)
    limits = np.maximum(beta * np.cos(lo) + gamma * np.sin(lo),
                        beta * np.cos(hi) + gamma * np.sin(hi))
    return alpha + np.where(inside, amplitude, limits)


def _best_elbow(grid, beta, gamma):
    """Return the elbow angle within the limits maximising beta cos e + gamma sin e."""
    lo, hi = grid.elbow_limits
    turns = np.arctan2(gamma, beta)[None] + 2 * np.pi * np.arange(-1, 2)[:, None]
    fits = (turns >= lo) & (turns <= hi)
    at_lo = beta * np.cos(lo) + gamma * np.sin(lo)
    at_hi = beta * np.cos(hi) + gamma * np.sin(hi)
    limit = np.where(at_lo >= at_hi, lo, hi)
    first = np.take_along_axis(turns, np.argmax(fits, axis=0)[None], axis=0)[0]
    return np.where(fits.any(axis=0), first, limit)


def _cos_values(grid, rows, upper, forearm):
    """Return (cos upper error, cos best forearm error, beta, gamma), each (G', T)."""
    alpha, beta, gamma = _forearm_terms(grid, rows, forearm)
    return grid.upper[rows] @ upper.T, _best_forearm_cos(grid, alpha, beta, gamma), beta, gamma


def grid_values(grid, upper, forearm):
    """Return (G, T): max(upper error, best forearm error) in deg at every fine grid point."""
    upper, forearm = _unit_rows(upper, 'upper'), _unit_rows(forearm, 'forearm')
    cos_u, cos_f, _, _ = _cos_values(grid, slice(None), upper, forearm)
    return np.degrees(np.arccos(np.clip(np.minimum(cos_u, cos_f), -1.0, 1.0)))


def _unit_rows(x, name):
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f'{name} must be (T, 3) directions, got shape {x.shape}')
    norm = np.linalg.norm(x, axis=1, keepdims=True)
    if not (np.isfinite(x).all() and (norm > 0).all()):
        raise ValueError(f'{name} must be finite non-zero directions')
    return x / norm


def _coarse_rows(grid):
    """Return the fine-grid rows of the coarse points and the coarse grid's shape."""
    k = grid.coarse
    i, j = np.arange(0, grid.shape[0], k), np.arange(0, grid.shape[1], k)
    return (i[:, None] * grid.shape[1] + j[None, :]).ravel(), (len(i), len(j))


def _cell_rows(grid, coarse_index, coarse_shape):
    """Return the unique fine-grid rows within half a coarse step of the given coarse points."""
    k, half = grid.coarse, grid.coarse // 2
    ci, cj = np.unravel_index(coarse_index, coarse_shape)
    offsets = np.arange(-half, half + 1)
    fi = np.clip(ci[:, None] * k + offsets[None, :], 0, grid.shape[0] - 1)
    fj = np.clip(cj[:, None] * k + offsets[None, :], 0, grid.shape[1] - 1)
    return np.unique((fi[:, :, None] * grid.shape[1] + fj[:, None, :]).ravel())


def arm_bound(grid, upper, forearm, chunk=64):
    """
    Return the ArmBound of human directions `upper`, `forearm` (T, 3; thorax frame, robot axes).

    Per frame the min over the fine grid of max(upper error, best forearm error), found by
    branch and bound from the coarse grid (see the module doc); `chunk` frames share the coarse
    pass.
    """
    upper, forearm = _unit_rows(upper, 'upper'), _unit_rows(forearm, 'forearm')
    if len(upper) != len(forearm):
        raise ValueError(f'upper and forearm differ in length: {len(upper)} != {len(forearm)}')
    n = len(upper)
    upper_deg, forearm_deg, q = np.empty(n), np.empty(n), np.empty((n, 3))
    coarse_rows, coarse_shape = _coarse_rows(grid)
    margin = grid.coarse_resolution_deg + 1e-9
    for start in range(0, n, chunk):
        part = np.arange(start, min(n, start + chunk))
        cos_u, cos_f, _, _ = _cos_values(grid, coarse_rows, upper[part], forearm[part])
        coarse = np.degrees(np.arccos(np.clip(np.minimum(cos_u, cos_f), -1.0, 1.0)))
        best = coarse.min(axis=0)
        for col, t in enumerate(part):
            rows = _cell_rows(grid, np.flatnonzero(coarse[:, col] <= best[col] + margin),
                              coarse_shape)
            cu, cf, beta, gamma = _cos_values(grid, rows, upper[t:t + 1], forearm[t:t + 1])
            g = int(np.argmax(np.minimum(cu, cf)[:, 0]))
            upper_deg[t], forearm_deg[t] = np.degrees(np.arccos(np.clip(
                [cu[g, 0], cf[g, 0]], -1.0, 1.0)))
            q[t, :2] = grid.angles[rows[g]]
            q[t, 2] = _best_elbow(grid, beta[g], gamma[g])[0]
    return ArmBound(minmax_deg=np.maximum(upper_deg, forearm_deg), upper_deg=upper_deg,
                    forearm_deg=forearm_deg, q=q, resolution_deg=grid.resolution_deg)


@dataclass
class TakeArmBound:
    """The arm bounds of one take's frames at the output rate."""

    source: str
    bounds: dict              # side -> ArmBound
    index: np.ndarray         # (T,) the take's frame compared at each output frame


def frame_index(n_source, rate, source_rate=120.0, n_frames=None):
    """Return the take frames compared at `rate` Hz, as fhmm_ros.mocap.fidelity picks them."""
    ratio = float(source_rate) / float(rate)
    if n_frames is None:       # as many as resampling to `rate` gives (timebase)
        n_frames = int(np.floor((n_source - 1) / ratio + 1e-9)) + 1 if n_source else 0
    return np.minimum(np.round(np.arange(n_frames) * ratio).astype(int), n_source - 1)


def take_arm_bound(amc, rate=30.0, source_rate=120.0, grids=None, n_frames=None):
    """Return the TakeArmBound of an AmcTake; `grids` {side: ArmGrid} are built if not given."""
    check_bones(amc.skeleton)
    grids = {s: arm_grid(s) for s in SIDES} if grids is None else grids
    directions, _ = human_segments(HumanPose(amc))
    index = frame_index(amc.n_frames, rate, source_rate, n_frames)
    bounds = {side: arm_bound(grids[side], directions[side + '_upper_arm'][index],
                              directions[side + '_forearm'][index]) for side in grids}
    return TakeArmBound(source=str(amc.path), bounds=bounds, index=index)


def infeasible_floor(lower_bounds, share=0.05):
    """
    Return x such that no retargeter has both arm segments' p95 below x on these frames.

    `lower_bounds` are per frame lower bounds of max(upper error, forearm error). If both
    segments' np.percentile(., 95) were <= x, each would exceed x on at most c = n - 1 -
    floor(0.95 (n - 1)) frames, so max(...) > x on at most 2c frames: x cannot be below the
    (2c + 1)-th largest lower bound.
    """
    values = np.sort(np.asarray(lower_bounds, dtype=float))
    n = len(values)
    c = n - 1 - int(np.floor((1.0 - share) * (n - 1)))
    return float(values[n - 2 * c - 1]) if n > 2 * c else float('-inf')


def summarise(takes, ik=None, threshold=THRESHOLD_DEG):
    """
    Return a dict of per-arm figures of TakeArmBounds, overall and per class (take folder).

    `ik`: the matching fhmm_ros.mocap.fidelity TakeFidelity list of a retargeter, same frames,
    compared with the bound frame by frame.
    """
    out = {'takes': len(takes), 'threshold': threshold, 'arms': {}, 'classes': {}}
    classes = [pathlib.Path(t.source).parent.name for t in takes]
    for side in SIDES:
        if side not in takes[0].bounds:
            continue
        minmax = [t.bounds[side].minmax_deg for t in takes]
        res = takes[0].bounds[side].resolution_deg
        values = np.concatenate(minmax)
        arm = {'frames': len(values), 'resolution': res,
               'blocked': float(np.mean(values > threshold)),
               'surely_blocked': float(np.mean(values > threshold + res)),
               'bound_p50': float(np.percentile(values, 50)),
               'bound_p95': float(np.percentile(values, 95)),
               'p95_floor': infeasible_floor(values - res)}
        # the per-frame minimiser itself as a retargeter (no speed bound, no hand): its p95s
        for segment, key in (('upper', 'upper_deg'), ('forearm', 'forearm_deg')):
            arm[f'at_bound_{segment}_p95'] = float(np.percentile(np.concatenate(
                [getattr(t.bounds[side], key) for t in takes]), 95))
        # both segments' p95 <= threshold is impossible for every retargeter
        arm['provably_infeasible'] = bool(arm['p95_floor'] > threshold)
        if ik is not None:
            own = np.concatenate([np.maximum(f.direction_deg[side + '_upper_arm'],
                                             f.direction_deg[side + '_forearm']) for f in ik])
            if len(own) != len(values):
                raise ValueError(f'the retargeter has {len(own)} frames, the bound {len(values)}')
            gap = own - values
            arm.update(ik_p50=float(np.percentile(own, 50)), ik_p95=float(np.percentile(own, 95)),
                       ik_blocked=float(np.mean(own > threshold)),
                       gap_p50=float(np.percentile(gap, 50)),
                       gap_p95=float(np.percentile(gap, 95)),
                       below_bound=int(np.sum(own < values - res - 1e-6)))
        out['arms'][side] = arm
        for name in sorted(set(classes)):
            chosen = np.concatenate([m for m, label in zip(minmax, classes) if label == name])
            out['classes'].setdefault(name, {})[side] = float(np.mean(chosen > threshold))
    return out
