"""
Pictures of a motion: the actor as a stick figure beside the OP3 rendered by MuJoCo.

Both are drawn in one world frame (robot axes: x forward, y left, z up) through one orthographic
camera (same azimuth, elevation and extent): the stick figure by projecting the actor's joints
with the camera's own right/up vectors as MuJoCo reports them, the robot by mujoco.Renderer
(headless: MUJOCO_GL=egl). The robot's torso takes the orientation half way between the
actor's pelvis and thorax (the OP3 has no waist; IK matches its legs to the pelvis and its arms
to the thorax) and, scaled by standing height, the pelvis height, so a squat goes down and a
lie-down lies down on both sides; the heading of the first frame is turned to face the camera.

    frames = render_frames(positions, rate, take=amc)      # list of (human, robot) RGB arrays
    strip(frames, times).save('squat.png'); save_gif(frames, 'squat.gif', fps=10)

With no take (a generated motion), only the robot row is drawn, at the standing height.
"""
import os

import numpy as np
from scipy.spatial.transform import Rotation

from .human_fk import HumanPose
from .robot import load_robot, model_path
from .segments import BASIS

ROBOT_STANDING_HEIGHT = 0.30     # torso origin above the floor of the standing OP3 (model: 0.3)
LOOKAT = np.array([0.0, 0.0, 0.21])
EXTENT = 0.76                    # metres shown vertically
LEFT, RIGHT, MIDDLE = '#1f6fd1', '#d1361f', '#555555'
ROBOT_RGBA = (0.78, 0.76, 0.70, 1.0)


def _yaw_matrix(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _standing_height(skeleton):
    """Return the rest-pose height of the pelvis above the soles, in skeleton units."""
    drop = 0.0
    for bone in ('lhipjoint', 'lfemur', 'ltibia', 'lfoot'):
        spec = skeleton.bones.get(bone)
        if spec is not None:
            drop -= spec.direction[1] * spec.length
    return drop


class ActorFrames:
    """The actor's bone segments per frame in the robot's world frame, metres of the robot."""

    def __init__(self, amc, rate, source_rate=120.0):
        pose = HumanPose(amc)
        self.skeleton = amc.skeleton
        count = int(np.floor((amc.n_frames - 1) * rate / source_rate + 1e-9)) + 1
        self.index = np.minimum(np.round(np.arange(count) * source_rate / rate).astype(int),
                                amc.n_frames - 1)
        height = _standing_height(self.skeleton)
        self.scale = ROBOT_STANDING_HEIGHT / height if height > 0 else 1.0
        root = pose.starts['root'][self.index]
        # the robot's one torso stands for the actor's pelvis (legs) and thorax (arms): it
        # takes the rotation half way between them; the first frame's heading faces +x
        pelvis = pose.rotations['root'][self.index]
        bend = (pelvis.inv() * pose.rotations['thorax'][self.index]).as_rotvec()
        torso = (pelvis * Rotation.from_rotvec(0.5 * bend)).as_matrix()
        torso = BASIS @ torso @ BASIS.T
        forward = torso[0, :, 0]
        self.turn = _yaw_matrix(-np.arctan2(forward[1], forward[0]))
        self.torso = self.turn @ torso
        centre = root * np.array([1.0, 0.0, 1.0])       # keep height, drop the walk
        self.bones = []
        for bone in self.skeleton.bones:
            if bone == 'root':
                continue
            start = (pose.starts[bone][self.index] - centre) @ BASIS.T @ self.turn.T
            end = (pose.ends[bone][self.index] - centre) @ BASIS.T @ self.turn.T
            self.bones.append((bone, start * self.scale, end * self.scale))
        self.height = root[:, 1] * self.scale

    def __len__(self):
        """Return the number of frames."""
        return len(self.index)


class RobotRenderer:
    """The OP3 of scene.xml rendered by MuJoCo through a fixed orthographic camera."""

    def __init__(self, size=200, azimuth=150.0, elevation=-12.0, robot=None):
        os.environ.setdefault('MUJOCO_GL', 'egl')
        import mujoco
        self.mujoco = mujoco
        self.robot = load_robot() if robot is None else robot
        self.model = mujoco.MjModel.from_xml_path(str(model_path('scene.xml')))
        self.model.vis.global_.fovy = EXTENT       # the vertical extent, when orthographic
        # a lighter robot than the model's near-black, so its pose reads on the dark floor
        for m in range(self.model.nmat):
            if self.model.material(m).name == 'black':
                self.model.mat_rgba[m] = ROBOT_RGBA
        self.model.vis.headlight.ambient[:] = 0.45
        self.model.vis.headlight.diffuse[:] = 0.7
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, size, size)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.orthographic = 1
        self.camera.lookat[:] = LOOKAT
        self.camera.distance = 1.5
        self.camera.azimuth, self.camera.elevation = azimuth, elevation
        ids = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, n)
               for n in self.robot.joint_names]
        self.qpos_index = np.array([self.model.jnt_qposadr[i] for i in ids])
        self.size = size

    def close(self):
        """Release the OpenGL context."""
        self.renderer.close()

    def view_axes(self):
        """Return the camera's (right, up) unit vectors in the world, as MuJoCo renders."""
        self.mujoco.mj_kinematics(self.model, self.data)
        self.renderer.update_scene(self.data, self.camera)
        gl = self.renderer.scene.camera[0]
        forward, up = np.array(gl.forward), np.array(gl.up)
        right = np.cross(forward, up)
        return right / np.linalg.norm(right), up / np.linalg.norm(up)

    def render(self, q, orientation=None, height=ROBOT_STANDING_HEIGHT):
        """Return an RGB image (size, size, 3) of the robot at joint angles q."""
        self.data.qpos[:] = self.model.qpos0
        self.data.qpos[:3] = [0.0, 0.0, height]
        if orientation is not None:
            x, y, z, w = Rotation.from_matrix(orientation).as_quat()
            self.data.qpos[3:7] = [w, x, y, z]
        self.data.qpos[self.qpos_index] = q
        self.mujoco.mj_kinematics(self.model, self.data)
        self.renderer.update_scene(self.data, self.camera)
        return self.renderer.render().copy()


def draw_actor(actor, frame, right, up, size):
    """Return an RGB image (size, size, 3) of the stick figure, same view as the robot."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(size / 100, size / 100), dpi=100)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes([0, 0, 1, 1])
    centre = LOOKAT
    for bone, start, end in actor.bones:
        a, b = start[frame] - centre, end[frame] - centre
        colour = LEFT if bone.startswith('l') and bone != 'lowerback' else \
            RIGHT if bone.startswith('r') else MIDDLE
        ax.plot([a @ right, b @ right], [a @ up, b @ up], color=colour, lw=2.2,
                solid_capstyle='round')
    floor = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0], [-1, -1, 0]]) * 0.4
    floor = floor - centre
    ax.plot(floor @ right, floor @ up, color='#bbbbbb', lw=0.8)
    half = EXTENT / 2
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect('equal')
    ax.axis('off')
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def render_frames(positions, rate, take=None, picks=None, size=200, renderer=None,
                  source_rate=120.0):
    """
    Return [(actor image or None, robot image)] at frames `picks` (default: all).

    positions (T, J) at `rate` Hz; `take` is the AmcData they were retargeted from, if any.
    """
    positions = np.asarray(positions, dtype=float)
    picks = range(len(positions)) if picks is None else picks
    own = renderer is None
    renderer = RobotRenderer(size=size) if own else renderer
    try:
        actor = ActorFrames(take, rate, source_rate) if take is not None else None
        right, up = renderer.view_axes()
        out = []
        for k in picks:
            if actor is not None:
                j = min(k, len(actor) - 1)
                image = draw_actor(actor, j, right, up, renderer.size)
                robot = renderer.render(positions[k], actor.torso[j],
                                        max(actor.height[j], 0.08))
            else:
                image, robot = None, renderer.render(positions[k])
            out.append((image, robot))
        return out
    finally:
        if own:
            renderer.close()


def strip(frames, labels=(), title=None):
    """Return a PIL image: actor row above robot row (or robot only), one column a frame."""
    from PIL import Image, ImageDraw
    size = frames[0][1].shape[0]
    rows = 2 if frames[0][0] is not None else 1
    top = 16 if title else 0
    image = Image.new('RGB', (size * len(frames), size * rows + 14 + top), 'white')
    draw = ImageDraw.Draw(image)
    if title:
        draw.text((4, 2), title, fill='black')
    for i, (actor, robot) in enumerate(frames):
        if actor is not None:
            image.paste(Image.fromarray(actor), (i * size, top + 14))
        image.paste(Image.fromarray(robot), (i * size, top + 14 + (rows - 1) * size))
        if i < len(labels):
            draw.text((i * size + 4, top + 1), str(labels[i]), fill='black')
    return image


def save_png(image, path, colours=96):
    """Save a strip as a palette PNG (small files)."""
    image.quantize(colors=colours).save(path, optimize=True)


def save_gif(frames, path, fps=10.0):
    """Save the frames as an animated GIF, actor and robot side by side."""
    from PIL import Image
    pictures = []
    for actor, robot in frames:
        row = robot if actor is None else np.concatenate([actor, robot], axis=1)
        pictures.append(Image.fromarray(row).quantize(colors=96))
    pictures[0].save(path, save_all=True, append_images=pictures[1:],
                     duration=int(round(1000.0 / fps)), loop=0, optimize=True)
