"""
Retarget an Acclaim take to the robot by inverse kinematics, frame by frame, within the limits.

For each output frame the joint angles q minimise

    sum_s w_s |R_s(q) u_s - d_s|^2  +  sum_l w_l |p_l(q) - h_l|^2  +  lam^2 |q - q_prev|^2

subject to the joint limits of op3.yaml and |q - q_prev| <= max_speed / rate per joint, where
d_s is the actor's direction of segment s (fhmm_ros.mocap.segments: upper arm, forearm, thigh,
shank, foot and sole normal in the body frame, head facing and up) and R_s(q) u_s the
robot's, p_l and h_l the hand (wrist) and ankle positions relative to limb length (robot and
actor), and q_prev the previous frame's solution. The solver is a projected
Levenberg-Marquardt on the robot's own forward kinematics (fhmm_ros.mocap.robot_fk, checked
against MuJoCo) with analytic Jacobians
(d(R u)/dq_j = a_j x R u for each hinge axis a_j above the segment), warm-started from the
previous solution (frames go in chunks of `chunk` solved together from the previous chunk's
last frame, see IKRetargeter.solve), so the solution follows one branch through time; the first
frame is solved from a few seeds and the best is kept per limb.

The arm trade-off: the OP3 arm has 3 joints and its shoulder roll and elbow axes are parallel,
so upper arm and forearm always lie in a plane through the shoulder's lateral axis; a human
elbow bent forward with the arm down cannot be copied, and upper arm and forearm are then not
both reachable. What a viewer (and a task) sees is where the hand goes, so both directions keep
weight 1 and the hand position term (the length-weighted sum of both) gets `hand_weight`: the
solver gives up direction error where it moves the hand least. The default, 3, was chosen from
the hand's position error on performer bd only (retarget_check --performers bd --subset
--hand-weight W, W in 0, 1, 3, 10; table in docs/data.md): the largest weight that keeps every
arm direction's p95 within 6 deg of the direction-only solution (W = 0), while it cuts the
hand p95 by a third to a half.

The speed bound (default 15 rad/s, 0.5 rad per 30 Hz frame) keeps a branch change that the
limits force (e.g. an arm circling past the shoulder pitch limit) from becoming a jump.
"""
import numpy as np

from .errors import AmcError
from .kinematics import axis_frame, Pose
from .robot import load_robot
from .robot_fk import load_model, robot_tree
from .segments import (BASIS, check_bones, human_lengths, KNEE_AXIS, LIMBS, robot_segments,
                       SEGMENTS, sole_normal)
from .timebase import resample_regular

SKELETON_UP = np.array([0.0, 1.0, 0.0])
SKELETON_FORWARD = np.array([0.0, 0.0, 1.0])
DEFAULT_WEIGHTS = {'head': 0.5, 'head_up': 0.2, 'l_foot': 0.7, 'r_foot': 0.7, 'l_sole': 0.3,
                   'r_sole': 0.3}
HAND_WEIGHT = 3.0
ANKLE_WEIGHT = 0.5


def human_directions(amc):
    """
    Return {segment: (T, 3)} unit directions of the actor, body frame, robot axes.

    Computed with the retargeter's Acclaim rotations (fhmm_ros.mocap.kinematics); the fidelity
    check computes them again, independently, in fhmm_ros.mocap.human_fk.
    """
    pose = Pose(amc)
    bones = amc.skeleton.bones
    out = {}
    for s in SEGMENTS:
        rotation = pose.relative(s.frame, s.bone)
        if s.kind == 'facing':
            out[s.name] = (rotation @ SKELETON_FORWARD) @ BASIS.T
        elif s.kind == 'up':
            out[s.name] = (rotation @ SKELETON_UP) @ BASIS.T
        elif s.kind == 'sole':
            tibia = s.bone[0] + 'tibia'
            knee = pose.relative(s.frame, tibia) @ (axis_frame(bones[tibia]) @ KNEE_AXIS)
            foot = rotation @ np.asarray(bones[s.bone].direction)
            out[s.name] = sole_normal(foot, knee) @ BASIS.T
        else:
            out[s.name] = (rotation @ np.asarray(bones[s.bone].direction)) @ BASIS.T
    return out


def resample_directions(directions, source_rate, rate):
    """Resample unit directions like joint angles (exact picks for integer ratios), renormed."""
    out = {}
    for name, d in directions.items():
        r = resample_regular(d, source_rate, rate)
        norm = np.linalg.norm(r, axis=1, keepdims=True)
        out[name] = np.where(norm > 1e-12, r / np.maximum(norm, 1e-300), 0.0)
    return out


class IKRetargeter:
    """The solver for one robot; `solve` works on any actor's directions."""

    def __init__(self, robot=None, model=None, weights=None, hand_weight=HAND_WEIGHT,
                 ankle_weight=ANKLE_WEIGHT, smooth=0.02, max_speed=15.0, max_iter=12,
                 tol=1e-4, chunk=4):
        self.robot = load_robot() if robot is None else robot
        self.model = load_model() if model is None else model
        self.tree = robot_tree(self.model, self.robot)
        weights = dict(DEFAULT_WEIGHTS, **(weights or {}))
        self.segment_weights = np.array([weights.get(s.name, 1.0) for s in SEGMENTS])
        self.limb_weights = np.array([hand_weight if limb.endswith('hand') else ankle_weight
                                      for limb in LIMBS])
        self._ws = np.sqrt(self.segment_weights)[:, None]
        self._wl = np.sqrt(self.limb_weights)[:, None]
        self._eye = np.eye(len(self.robot.joint_names))
        self.smooth = float(smooth)
        self.max_speed = float(max_speed)
        self.max_iter = int(max_iter)
        self.tol = float(tol)
        self.chunk = int(chunk)
        # the chain (torso child) each joint belongs to, for per-limb seed choice
        chain = np.empty(len(self.robot.joint_names), dtype=int)
        for c, top in enumerate(self.tree.levels[0]):
            chain[self.tree.ancestors[:, top]] = c
        self.chains = chain
        self._segments = {}

    def segments(self, skeleton):
        """Return the robot segment vectors and limb lengths for an actor (cached per file)."""
        if skeleton.path not in self._segments:
            check_bones(skeleton)
            self._segments[skeleton.path] = robot_segments(self.tree, self.model, skeleton)
        return self._segments[skeleton.path]

    def seeds(self):
        """Return starting poses for the first frame: zero, arms down, arms down and bent."""
        names = self.robot.joint_names
        seeds = []
        for arm, elbow in ((0.0, 0.0), (1.3, 0.0), (1.3, 0.8)):
            q = np.zeros(len(names))
            q[names.index('l_sho_roll')], q[names.index('r_sho_roll')] = arm, -arm
            q[names.index('l_el')], q[names.index('r_el')] = -elbow, elbow
            seeds.append(self.robot.clamp(q))
        return seeds

    def _setup(self, segments, human_lengths):
        segs = segments
        names = [s.name for s in SEGMENTS]
        # limb position = combination matrix over segment directions
        mix = np.zeros((len(LIMBS), len(SEGMENTS)))
        human_mix = np.zeros_like(mix)
        for i, (limb, (a, b)) in enumerate(LIMBS.items()):
            la, lb = segs.lengths[limb]
            mix[i, names.index(a)], mix[i, names.index(b)] = la / (la + lb), lb / (la + lb)
            ha, hb = human_lengths[limb]
            human_mix[i, names.index(a)] = ha / (ha + hb)
            human_mix[i, names.index(b)] = hb / (ha + hb)
        moved = self.tree.ancestors[segs.joints]          # (S, J)
        seg_chain = self.chains[segs.joints]
        limb_chain = np.array([seg_chain[names.index(a)] for a, _ in LIMBS.values()])
        return mix, human_mix, moved, seg_chain, limb_chain

    def _residuals(self, q, target, target_pos, segs, mix, moved, q_ref, smooth):
        """Return residuals (B, R), Jacobians (B, R, J) and the direction/limb parts."""
        rot = self.tree.rotations(q)                                          # (B, J, 3, 3)
        v = (rot[:, segs.joints] @ segs.vectors[:, :, None])[..., 0]          # (B, S, 3)
        w = (rot @ self.tree.axes[:, :, None])[..., 0]                        # (B, J, 3)
        # d v_s / d q_j = w_j x v_s for the joints j above segment s, else 0: (B, S, 3, J)
        wt, vt = np.swapaxes(w, 1, 2)[:, None], v[..., None]
        dv = np.stack([wt[:, :, 1] * vt[:, :, 2] - wt[:, :, 2] * vt[:, :, 1],
                       wt[:, :, 2] * vt[:, :, 0] - wt[:, :, 0] * vt[:, :, 2],
                       wt[:, :, 0] * vt[:, :, 1] - wt[:, :, 1] * vt[:, :, 0]], axis=2)
        dv = dv * moved[:, None, :]
        r_dir = self._ws * (v - target)
        r_pos = self._wl * (mix @ v - target_pos)
        jac_dir = self._ws[:, :, None] * dv
        jac_pos = self._wl[:, :, None] * np.einsum('ls,bskj->blkj', mix, dv)
        n_frames, n = q.shape
        smooth = np.broadcast_to(np.asarray(smooth, dtype=float), (n_frames,))
        residual = np.concatenate([r_dir.reshape(n_frames, -1), r_pos.reshape(n_frames, -1),
                                   smooth[:, None] * (q - q_ref)], axis=1)
        jacobian = np.concatenate([jac_dir.reshape(n_frames, -1, n),
                                   jac_pos.reshape(n_frames, -1, n),
                                   smooth[:, None, None] * self._eye], axis=1)
        return residual, jacobian, r_dir, r_pos

    def _solve_batch(self, q, lo, hi, target, target_pos, segs, mix, moved, q_ref, smooth,
                     max_iter):
        """Projected Levenberg-Marquardt on B independent frames at once; returns q (B, J)."""
        q = np.clip(q, lo, hi)
        n_frames, n = q.shape
        mu = np.full(n_frames, 1e-3)
        active = np.ones(n_frames, dtype=bool)
        residual, jac, *_ = self._residuals(q, target, target_pos, segs, mix, moved, q_ref,
                                            smooth)
        cost = np.einsum('br,br->b', residual, residual)
        diag = np.arange(n)
        for _ in range(max_iter):
            grad = np.einsum('brj,br->bj', jac, residual)
            hess = np.swapaxes(jac, 1, 2) @ jac
            # bound-constrained: joints held at a bound by the gradient get no step
            held = ((q <= lo + 1e-12) & (grad > 0)) | ((q >= hi - 1e-12) & (grad < 0))
            hess[:, diag, diag] += mu[:, None] * (1.0 + hess[:, diag, diag])
            if held.any():
                hess = np.where(held[:, :, None] | held[:, None, :], 0.0, hess)
                hess[:, diag, diag] = np.where(held, 1.0, hess[:, diag, diag])
                grad = np.where(held, 0.0, grad)
            step = -np.linalg.solve(hess, grad[..., None])[..., 0]
            q_new = np.clip(q + step, lo, hi)
            res_new, jac_new, *_ = self._residuals(q_new, target, target_pos, segs, mix, moved,
                                                   q_ref, smooth)
            cost_new = np.einsum('br,br->b', res_new, res_new)
            better = (cost_new <= cost) & active
            moved_by = np.abs(q_new - q).max(axis=1)
            gain = cost - cost_new
            q = np.where(better[:, None], q_new, q)
            residual = np.where(better[:, None], res_new, residual)
            jac = np.where(better[:, None, None], jac_new, jac)
            done = better & ((moved_by < self.tol) | (gain < 1e-6 * cost))
            cost = np.where(better, cost_new, cost)
            mu = np.where(better, np.maximum(mu * 0.3, 1e-7), mu * 10.0)
            active &= ~done & (mu < 1e6)
            if not active.any():
                break
        return q

    def solve(self, directions, skeleton, rate, source=None, frame_numbers=None):
        """
        Return joint angles (T, J) for actor directions {segment: (T, 3)} at `rate` Hz.

        Frames are solved in chunks of `chunk` consecutive frames, all started from the last
        solution of the previous chunk (its warm start), which is also their smoothness
        reference; frame i of a chunk may move (i + 1) * max_speed / rate from it, and a last
        pass clips every frame to within max_speed / rate of its predecessor. Raises AmcError
        naming `source` and the frame when a target is not finite or the solver leaves a
        non-finite pose, so no NaN ever comes out.
        """
        segs = self.segments(skeleton)
        mix, human_mix, moved, seg_chain, limb_chain = self._setup(segs, human_lengths(skeleton))
        names = [s.name for s in SEGMENTS]
        targets = np.stack([directions[n] for n in names], axis=1)       # (T, S, 3)
        n_frames = len(targets)
        numbers = np.arange(n_frames) if frame_numbers is None else np.asarray(frame_numbers)
        bad = ~np.isfinite(targets).all(axis=(1, 2))
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise AmcError(source or skeleton.path, None, f'frame {numbers[k]}: a segment '
                           'direction is not finite; cannot retarget')
        targets_pos = np.einsum('ls,tsk->tlk', human_mix, targets)
        lower, upper = self.robot.lower, self.robot.upper
        out = np.empty((n_frames, len(lower)))
        if n_frames == 0:
            return out
        step = self.max_speed / float(rate)
        out[0] = self._first_frame(targets[0], targets_pos[0], segs, mix, moved, seg_chain,
                                   limb_chain)
        q = out[0]
        for start in range(1, n_frames, self.chunk):
            stop = min(start + self.chunk, n_frames)
            reach = step * np.arange(1, stop - start + 1)[:, None]
            lo, hi = np.maximum(lower, q - reach), np.minimum(upper, q + reach)
            guess = np.broadcast_to(q, lo.shape)
            block = self._solve_batch(guess, lo, hi, targets[start:stop],
                                      targets_pos[start:stop], segs, mix, moved, guess,
                                      self.smooth, self.max_iter)
            for i in range(len(block)):
                q = np.clip(block[i], q - step, q + step)
                out[start + i] = q
        if not np.isfinite(out).all():
            k = int(np.flatnonzero(~np.isfinite(out).all(axis=1))[0])
            raise AmcError(source or skeleton.path, None, f'frame {numbers[k]}: inverse '
                           'kinematics gave a non-finite pose')
        return out

    def _first_frame(self, target, target_pos, segs, mix, moved, seg_chain, limb_chain):
        """Solve the first frame from every seed and keep the best solution limb by limb."""
        # seeds[1] is the neutral pose (arms down), the tie-break below relies on it
        seeds = np.array(self.seeds())
        lower = np.broadcast_to(self.robot.lower, seeds.shape)
        upper = np.broadcast_to(self.robot.upper, seeds.shape)
        tiled = np.broadcast_to(target, (len(seeds),) + target.shape)
        tiled_pos = np.broadcast_to(target_pos, (len(seeds),) + target_pos.shape)
        solved = self._solve_batch(seeds, lower, upper, tiled, tiled_pos, segs, mix, moved,
                                   seeds, 0.0, 30)
        _, _, r_dir, r_pos = self._residuals(solved, tiled, tiled_pos, segs, mix, moved,
                                             solved, 0.0)
        n_chains = len(self.tree.levels[0])
        cost = np.zeros((len(seeds), n_chains))
        for b in range(len(seeds)):
            cost[b] = (np.bincount(seg_chain, (r_dir[b] ** 2).sum(1), minlength=n_chains)
                       + np.bincount(limb_chain, (r_pos[b] ** 2).sum(1), minlength=n_chains))
        # equivalent branches (an arm turned by pi about both shoulder axes) cost the same:
        # prefer the one nearer the neutral pose (arms hanging down)
        near = (solved - seeds[1]) ** 2
        for b in range(len(seeds)):
            cost[b] += 1e-4 * np.bincount(self.chains, near[b], minlength=n_chains)
        best = np.argmin(cost, axis=0)                    # seed per chain
        return solved[best[self.chains], np.arange(len(self.chains))]


_DEFAULT = {}


def default_retargeter():
    """Return a shared IKRetargeter for the default robot (built once per process)."""
    if 'ik' not in _DEFAULT:
        _DEFAULT['ik'] = IKRetargeter()
    return _DEFAULT['ik']


def retarget_ik(amc, rate, source_rate, retargeter=None):
    """Return the robot's joint angles (T_out, J) of a take at `rate` Hz by IK."""
    retargeter = default_retargeter() if retargeter is None else retargeter
    check_bones(amc.skeleton)
    directions = resample_directions(human_directions(amc), source_rate, rate)
    ratio = source_rate / rate
    picked = np.asarray(amc.frame_numbers)[
        np.minimum(np.round(np.arange(len(directions['head'])) * ratio).astype(int),
                   amc.n_frames - 1)] if amc.n_frames else None
    return retargeter.solve(directions, amc.skeleton, rate, source=amc.path,
                            frame_numbers=picked)
