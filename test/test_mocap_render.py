"""
Pictures: the OP3 rendered by MuJoCo (headless EGL) beside the actor's stick figure.

Skips when no headless OpenGL context can be made here.
"""
import os

from fhmm_ros.mocap.amc import read_amc
from fhmm_ros.mocap.asf import read_asf
from fhmm_ros.tools import render as render_tool
import numpy as np
import pytest
import tiny_mocap

os.environ.setdefault('MUJOCO_GL', 'egl')
FIXTURES = tiny_mocap.directory()


@pytest.fixture(scope='module')
def renderer():
    from fhmm_ros.mocap import render
    try:
        r = render.RobotRenderer(size=96)
    except Exception as exc:       # no EGL / GL library on this machine
        pytest.skip(f'no headless OpenGL context: {exc}')
    yield r
    r.close()


def test_robot_image_changes_with_the_pose_and_the_camera_is_orthonormal(renderer):
    zero = renderer.render(np.zeros(20))
    arms = np.zeros(20)
    arms[renderer.robot.joint_names.index('l_sho_roll')] = 1.3
    arms[renderer.robot.joint_names.index('r_sho_roll')] = -1.3
    down = renderer.render(arms)
    assert zero.shape == (96, 96, 3) and zero.dtype == np.uint8
    assert np.abs(zero.astype(int) - down.astype(int)).sum() > 1000
    right, up = renderer.view_axes()
    assert abs(right @ up) < 1e-6 and abs(np.linalg.norm(right) - 1) < 1e-6
    assert abs(right[2]) < 1e-6        # a level camera: its right vector is horizontal


def test_take_strip_has_an_actor_row_and_a_robot_row(renderer, tmp_path):
    from fhmm_ros.mocap import render
    skeleton = read_asf(FIXTURES / 'tiny.asf')
    amc = read_amc(FIXTURES / 'tiny_still.amc', skeleton)
    frames = render.render_frames(np.zeros((3, 20)), 120.0, take=amc, picks=[0, 2],
                                  renderer=renderer)
    assert len(frames) == 2 and frames[0][0].shape == (96, 96, 3)
    assert (frames[0][0] < 200).any()          # the stick figure drew something dark
    image = render.strip(frames, ['0 s', '1 s'], title='tiny')
    assert image.size == (2 * 96, 2 * 96 + 14 + 16)
    render.save_png(image, tmp_path / 'strip.png')
    render.save_gif(frames, tmp_path / 'anim.gif')
    assert (tmp_path / 'strip.png').stat().st_size > 0
    assert (tmp_path / 'anim.gif').stat().st_size > 0


def test_tool_writes_a_strip_of_a_take_and_rejects_bad_input(renderer, tmp_path, capsys):
    out = tmp_path / 'take.png'
    assert render_tool.main([str(FIXTURES / 'tiny_still.amc'), '-o', str(out), '--frames', '2',
                             '--size', '64', '--rate', '120']) == 0
    assert out.stat().st_size > 0
    assert render_tool.main([str(tmp_path / 'missing.amc'), '-o', str(out)]) == 2
    assert 'missing.amc' in capsys.readouterr().err
