"""
Forward kinematics of an Acclaim skeleton: where every bone starts and ends, frame by frame.

Written apart from the retargeters (it uses scipy's rotations, not fhmm_ros.mocap.kinematics)
so that it can judge them. Acclaim convention: a bone's `axis a b c XYZ` is the rotation
C = Rz(c) Ry(b) Rx(a) (rotations about fixed axes in the order written); its DOF values m, in
the order of its `dof` line, give M, again about fixed axes in that order; the bone's global
rotation is G = G_parent C M C^-1; it starts where its parent ends and ends at
start + G (direction * length). The root's rotation is C_root M_root C_root^-1 from its
`orientation`/`axis` and the RX/RY/RZ channels, its position the TX/TY/TZ channels. Lengths
stay in the file's units: the fidelity figures divide by limb lengths, so units cancel.
"""
import numpy as np
from scipy.spatial.transform import Rotation

from .asf import ROOT


def _fixed_axes(order, angles):
    """Rotations about fixed axes applied in `order` (e.g. 'xzy'), angles (T, n) in radians."""
    return Rotation.from_euler(order.lower(), angles)


class HumanPose:
    """Global bone rotations and bone end points of one take (T frames), skeleton axes."""

    def __init__(self, amc):
        self.skeleton = amc.skeleton
        self.amc = amc
        self.n_frames = amc.n_frames
        self.rotations = {}   # bone -> scipy Rotation (T,), global
        self.starts = {}      # bone -> (T, 3)
        self.ends = {}
        self._compute()

    def _local(self, bone):
        spec = self.skeleton.bones[bone]
        values = self.amc.channels.get(bone)
        frame = _fixed_axes(spec.axis_order, np.array([spec.axis]))
        columns = [i for i, d in enumerate(spec.dofs) if d.startswith('r')]
        if not columns or values is None:
            moving = Rotation.identity(self.n_frames)
        else:
            order = ''.join(spec.dofs[i][1] for i in columns)
            moving = _fixed_axes(order, values[:, columns])
        return frame * moving * frame.inv()

    def _compute(self):
        skeleton = self.skeleton
        root = skeleton.bones[ROOT]
        self.rotations[ROOT] = self._local(ROOT)
        values = self.amc.channels.get(ROOT)
        translation = np.zeros((self.n_frames, 3))
        if values is not None:
            for i, d in enumerate(root.dofs):
                if d in ('tx', 'ty', 'tz'):
                    translation[:, 'xyz'.index(d[1])] = values[:, i]
        self.starts[ROOT] = translation
        self.ends[ROOT] = translation
        pending = [b for b in skeleton.bones if b != ROOT]
        while pending:
            rest = []
            for bone in pending:
                parent = skeleton.parents[bone]
                if parent not in self.rotations:
                    rest.append(bone)
                    continue
                spec = skeleton.bones[bone]
                rotation = self.rotations[parent] * self._local(bone)
                self.rotations[bone] = rotation
                self.starts[bone] = self.ends[parent]
                self.ends[bone] = self.ends[parent] + rotation.apply(
                    np.asarray(spec.direction) * spec.length)
            pending = rest

    def direction(self, bone, frame):
        """Return unit vectors (T, 3) along a bone, in the frame of another (skeleton axes)."""
        vector = self.ends[bone] - self.starts[bone]
        local = self.rotations[frame].inv().apply(vector)
        return local / np.linalg.norm(local, axis=1, keepdims=True)

    def axis(self, bone, frame, axis):
        """Return bone `bone`'s local `axis` (3,) as seen in the frame of bone `frame` (T, 3)."""
        relative = self.rotations[frame].inv() * self.rotations[bone]
        return relative.apply(np.asarray(axis, dtype=float))

    def frame_axis(self, bone, axis):
        """Return a vector given in a bone's `axis` frame C (e.g. its rx axis) in rest axes."""
        spec = self.skeleton.bones[bone]
        frame = _fixed_axes(spec.axis_order, np.array([spec.axis]))
        return frame.apply(np.asarray(axis, dtype=float))[0]

    def point(self, bone, frame, origin):
        """Return the end of `bone` relative to the start of `origin`, in `frame`'s axes."""
        return self.rotations[frame].inv().apply(self.ends[bone] - self.starts[origin])
