"""
Simulated seconds per wall-clock second of the OP3 sim, headless, on one core.

Runs the generator's motions of the default library through the trajectory sampler and the
MuJoCo model (setpoint sampled at every 2 ms physics step, as the sim node does), with a
fixed base and free-standing, and the physics alone. The baseline is real time: the wall
clock of the simulated duration, so ratio = simulated seconds / wall seconds (target >= 5).
Usage: OMP_NUM_THREADS=1 taskset -c 0 python bench/sim_speed.py [--labels squat1Reps ...]
"""
import argparse
import time

from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
from fhmm_ros.sim.robot_sim import RobotSim
from fhmm_ros.sim.rollout import execute, generated, plan_of


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--labels', nargs='*', default=['squat1Reps', 'kickLFront1Reps',
                                                        'throwBasketball'])
    args = parser.parse_args(argv)
    lib, robot = load_library().without_tilt(), load_robot()
    plans = [plan_of(generated(lib, robot, label), robot) for label in args.labels]
    print(f'{"setting":<34} {"simulated s":>12} {"wall s":>8} {"x real time":>12}')
    for name, fixed in (('fixed base, controller + physics', True),
                        ('free-standing, controller + physics', False)):
        simulated = wall = 0.0
        for plan in plans:
            sim = RobotSim(robot.joint_names, fixed_base=fixed, velocity_feedforward=True,
                           self_collision=False)
            t0 = time.perf_counter()
            simulated += execute(sim, plan).sim_seconds
            wall += time.perf_counter() - t0
        print(f'{name:<34} {simulated:12.1f} {wall:8.2f} {simulated / wall:12.1f}')
    sim = RobotSim(robot.joint_names, fixed_base=True, self_collision=False)
    n = 5000
    t0 = time.perf_counter()
    sim.step(n)
    wall = time.perf_counter() - t0
    print(f'{"fixed base, physics alone":<34} {n * sim.timestep:12.1f} {wall:8.2f} '
          f'{n * sim.timestep / wall:12.1f}')


if __name__ == '__main__':
    main()
