"""
Draw a take or a generated motion: the actor as a stick figure above the OP3 (MuJoCo), PNG/GIF.

    MUJOCO_GL=egl python -m fhmm_ros.tools.render take.amc -o squat.png --gif squat.gif
    MUJOCO_GL=egl python -m fhmm_ros.tools.render --label squat1Reps -o squat_gen.png

A take (.amc) is retargeted (default IK, --retarget map for the map) and drawn beside the
actor at the same instants and from the same view. A library label draws the robot alone
performing that model's motion as the generator node commands it (its default method and
limits, fhmm_ros.core.trajectory): by default as executed by the simulated robot on a fixed
base (fhmm_ros.sim), with --executed command the commanded positions, with --executed free
the free-standing robot (which has no balance control). Exit status 0, or 2 on bad input.
"""
import argparse
import os
import sys


def parser():
    """Return the command-line parser."""
    p = argparse.ArgumentParser(prog='render', description=__doc__.split('\n')[1])
    p.add_argument('take', nargs='?', help='an .amc take (its skeleton found as for loading)')
    p.add_argument('--label', help='render the generated motion of this library model instead')
    p.add_argument('--library', default=None, help='library folder (default: the shipped one)')
    p.add_argument('-o', '--out', required=True, help='PNG strip to write')
    p.add_argument('--gif', default=None, help='also write an animated GIF')
    p.add_argument('--frames', type=int, default=6, help='instants in the strip (6)')
    p.add_argument('--size', type=int, default=180, help='panel size in pixels (180)')
    p.add_argument('--rate', type=float, default=30.0, help='frame rate for a take (30 Hz)')
    p.add_argument('--gif-step', type=int, default=2, help='every n-th frame in the GIF (2)')
    p.add_argument('--retarget', choices=('ik', 'map'), default='ik')
    p.add_argument('--title', default=None)
    p.add_argument('--executed', choices=('fixed', 'free', 'command'), default='fixed',
                   help='for --label: the simulated robot on a fixed base (default), '
                   'free-standing, or the commanded positions')
    return p


def take_motion(path, rate, method):
    """Return (positions, rate, AmcData, title) of a take."""
    from fhmm_ros.mocap import find_skeleton, load_motion
    from fhmm_ros.mocap.amc import read_amc
    from fhmm_ros.mocap.asf import read_asf
    skeleton = read_asf(find_skeleton(path))
    motion = load_motion(path, rate=rate, skeleton=skeleton, retarget=method)
    return motion.positions, rate, read_amc(path, skeleton), os.path.basename(str(path))


def generated_motion(label, library, executed='fixed'):
    """Return (positions, rate, None, title) of a library motion as the robot performs it."""
    from fhmm_ros.library import load_library
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.sim.robot_sim import RobotSim
    from fhmm_ros.sim.rollout import execute, generated, plan_of
    lib = load_library(library).without_tilt()
    robot = load_robot()
    missing = [n for n in robot.joint_names if n not in lib.joint_names]
    if missing:
        raise ValueError(f'library lacks joints {missing}')
    trajectory = generated(lib, robot, label)
    if executed == 'command':
        to_robot = [list(lib.joint_names).index(n) for n in robot.joint_names]
        return trajectory.positions[:, to_robot], lib.rate_hz, None, f'commanded: {label}'
    sim = RobotSim(robot.joint_names, fixed_base=executed == 'fixed')
    rollout = execute(sim, plan_of(trajectory, robot))
    base = 'fixed base' if executed == 'fixed' else 'free-standing'
    return (rollout.measured, lib.rate_hz, None,
            f'simulated OP3 ({base}) performing {label}')


def main(argv=None):
    """Render and write the files; exit status 0, 2 on bad input."""
    args = parser().parse_args(argv)
    if (args.take is None) == (args.label is None):
        parser().error('give either a take or --label')
    os.environ.setdefault('MUJOCO_GL', 'egl')
    import numpy as np
    from fhmm_ros.mocap import MocapError, render
    try:
        if args.take is not None:
            positions, rate, take, title = take_motion(args.take, args.rate, args.retarget)
        else:
            positions, rate, take, title = generated_motion(args.label, args.library,
                                                            args.executed)
    except (MocapError, ValueError, KeyError) as exc:
        print(f'render: error: {exc}', file=sys.stderr)
        return 2
    picks = np.linspace(0, len(positions) - 1, max(args.frames, 1)).round().astype(int)
    renderer = render.RobotRenderer(size=args.size)
    try:
        frames = render.render_frames(positions, rate, take=take, picks=picks,
                                      renderer=renderer)
        image = render.strip(frames, [f'{k / rate:.1f} s' for k in picks],
                             title=args.title or title)
        render.save_png(image, args.out)
        print(f'wrote {args.out} ({len(picks)} instants of {len(positions)} frames)')
        if args.gif:
            every = range(0, len(positions), max(args.gif_step, 1))
            render.save_gif(render.render_frames(positions, rate, take=take, picks=every,
                                                 renderer=renderer),
                            args.gif, fps=rate / max(args.gif_step, 1))
            print(f'wrote {args.gif}')
    finally:
        renderer.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
