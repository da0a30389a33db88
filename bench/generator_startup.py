"""
Start-up of the generator node: where the time goes, and cold vs warm trajectory cache.

Part 1 (in this process): the stages of the node's start-up for the default library, by
method: loading the library and robot, generating the paths, shaping them, building the
messages. Part 2 (the executable, as `ros2 run` starts it): a fresh process per run, its
cache folder empty (cold), filled by the previous run (warm) or switched off (cache:=false,
what every start did before the cache). A probe with a DDS participant of its own sends a
command every 50 ms from the moment the process is started (row 'probe at ready': from the
moment the node logged that it is ready) and times the first trajectory it gets back. The
last two rows are a discovery baseline: a trivial rclpy node answering every command at once,
started as is and sleeping first until as late as the warm generator was ready. Printed per
kind of start, s from launch: the node's own start-up (its constructor, from its log line),
when that line arrived (+ interpreter and imports), the first answer (+ DDS discovery), each
with its ratio to the cold start measured in the same run.

Usage: python bench/generator_startup.py [--repeat 3] [--method barycenter]
"""
import argparse
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time

from fhmm_ros.core.shaping import shape
from fhmm_ros.core.trajectory import LIMITS, limits_for, path, Trajectory
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
from fhmm_ros.nodes.generator import to_message

READY = re.compile(r'motions ready in ([0-9.]+) s \((\d+) reused, (\d+) generated')


def stages(method):
    """Return {stage: seconds} of the node's start-up work for one method, in this process."""
    t0 = time.perf_counter()
    lib = load_library().without_tilt()     # the joints, as the robot and nodes see them
    lower, upper = limits_for(load_robot(), lib.joint_names)
    t1 = time.perf_counter()
    paths = [path(m.model, method, m.provenance)[:, :len(lib.joint_names)] for m in lib]
    t2 = time.perf_counter()
    shaped = [shape(X, lib.rate_hz, lower, upper, **LIMITS) for X in paths]
    t3 = time.perf_counter()
    for s in shaped:
        to_message(Trajectory(lib.joint_names, s.positions, s.velocities, s.times,
                              s.accelerations), 1.0)
    t4 = time.perf_counter()
    return {'library + robot load': t1 - t0, 'generation (paths)': t2 - t1,
            'shaping': t3 - t2, 'messages': t4 - t3}


class Probe:
    """Send a command every 50 ms until a trajectory comes back; time it."""

    def __init__(self, namespace):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory
        # a context (DDS participant) of its own, new like the node's: as a user's fresh
        # `ros2 topic pub` would be; a long-lived participant can take a few s more to
        # discover a new one
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('startup_probe', namespace=namespace, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.publisher = self.node.create_publisher(String, 'generator/command', 10)
        self.message = String(data=load_library().labels[0])
        self.answered = None
        self.node.create_subscription(JointTrajectory, 'joint_trajectory', self._answer, 10)
        self.node.create_timer(0.05, lambda: self.publisher.publish(self.message))

    def _answer(self, _msg):
        if self.answered is None:
            self.answered = time.perf_counter()

    def wait(self, timeout):
        """Spin until the first trajectory or the timeout; return its time or None."""
        end = time.perf_counter() + timeout
        while self.answered is None and time.perf_counter() < end:
            self.executor.spin_once(timeout_sec=0.02)
        return self.answered

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.context.try_shutdown()


# The discovery baseline: an rclpy node that answers every command with an empty trajectory,
# after sleeping as long as the generator took to import and start.
TRIVIAL = """
import sys, time
time.sleep({delay})
import rclpy
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory
rclpy.init(args=sys.argv)
node = rclpy.create_node('generator')
pub = node.create_publisher(JointTrajectory, 'joint_trajectory', 10)
node.create_subscription(String, '~/command', lambda m: pub.publish(JointTrajectory()), 10)
node.get_logger().info('0 motions ready in 0.000 s (0 reused, 0 generated)')
try:
    rclpy.spin(node)
except BaseException:
    pass
"""


def generator_command(method, cache_dir, cache):
    """Return the generator's command line (before its --ros-args)."""
    return ([sys.executable, '-m', 'fhmm_ros.nodes.generator', '--ros-args', '-p',
             f'method:={method}', '-p', f'cache_dir:={cache_dir}', '-p',
             f'cache:={str(cache).lower()}'])


def trivial_command(delay):
    """Return the command line of the trivial node sleeping delay s first."""
    return [sys.executable, '-c', TRIVIAL.format(delay=max(0.0, delay)), '--ros-args']


def start_node(run, command, probe_at='launch', timeout=120.0):
    """
    Start a node; return its start-up s, s to its ready line and to the first answer.

    probe_at 'launch': the probe is made just before the process is started; 'ready': once
    the node has logged that it is ready (a command sent then meets a node already up).
    """
    namespace = f'/startup_bench_{os.getpid()}_{run}'
    lines, ready = [], threading.Event()

    def read(stream):
        for line in stream:
            lines.append((time.perf_counter(), line))
            if READY.search(line):
                ready.set()
    probe = Probe(namespace) if probe_at == 'launch' else None
    started = time.perf_counter()
    proc = subprocess.Popen(command + ['-r', f'__ns:={namespace}'], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    reader = threading.Thread(target=read, args=(proc.stderr,), daemon=True)
    reader.start()
    answered = None
    try:
        if probe is None and ready.wait(timeout):
            probe = Probe(namespace)
        if probe is not None:
            answered = probe.wait(timeout)
    finally:
        if probe is not None:
            probe.close()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        reader.join(timeout=5)
    found = [(t, READY.search(line)) for t, line in lines if READY.search(line)]
    if answered is None or not found:
        raise RuntimeError(f'the generator did not answer ({proc.returncode}):\n'
                           + ''.join(line for _, line in lines))
    logged, match = found[0]
    return {'node': float(match.group(1)), 'logged': logged - started,
            'answer': answered - started, 'reused': int(match.group(2)),
            'generated': int(match.group(3))}


def main(argv=None):
    """Print the stage table and the cold / warm / off start-up table."""
    p = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    p.add_argument('--repeat', type=int, default=3, help='runs of each kind (median shown)')
    p.add_argument('--method', default='barycenter', help='the method of part 2')
    args = p.parse_args(argv)
    os.environ.setdefault('ROS_DOMAIN_ID', str(1 + os.getpid() % 200))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'

    print('part 1: start-up stages in this process, s for the 11 default motions')
    print(f'{"stage":<22} {"barycenter":>11} {"median":>8}')
    table = {m: stages(m) for m in ('barycenter', 'median')}
    for stage in table['barycenter']:
        print(f'{stage:<22} {table["barycenter"][stage]:11.3f} {table["median"][stage]:8.3f}')
    print(f'{"total":<22} {sum(table["barycenter"].values()):11.3f} '
          f'{sum(table["median"].values()):8.3f}')

    runs = {kind: [] for kind in ('cold', 'warm', 'off', 'warm, probe at ready',
                                  'trivial node', 'trivial, as late as warm')}
    with tempfile.TemporaryDirectory(prefix='fhmm_ros_startup_') as tmp:
        cache_dir = os.path.join(tmp, 'cache')
        for r in range(args.repeat):     # interleaved, so load drifts hit every kind alike
            shutil.rmtree(cache_dir, ignore_errors=True)
            runs['cold'].append(start_node(f'c{r}', generator_command(args.method, cache_dir,
                                                                      True)))
            warm = generator_command(args.method, cache_dir, True)
            runs['warm'].append(start_node(f'w{r}', warm))
            runs['off'].append(start_node(f'o{r}', generator_command(args.method, cache_dir,
                                                                     False)))
            runs['warm, probe at ready'].append(start_node(f'r{r}', warm, 'ready'))
            runs['trivial node'].append(start_node(f't{r}', trivial_command(0.0)))
            late = runs['warm'][-1]['logged'] - runs['trivial node'][-1]['logged']
            runs['trivial, as late as warm'].append(start_node(f'l{r}', trivial_command(late)))
    print(f'\npart 2: the generator executable, method {args.method}, median of {args.repeat} '
          'runs, s from launch; ratio = to the cold start')
    columns = (('node', 'node start-up'), ('logged', 'ready logged'),
               ('answer', 'first answer'))
    print(f'{"start":<24} {"reused":>6} {"generated":>9}'
          + ''.join(f' {title:>14} {"ratio":>6}' for _, title in columns))
    median = {kind: {k: statistics.median(r[k] for r in results) for k, _ in columns}
              for kind, results in runs.items()}
    for kind, results in runs.items():
        print(f'{kind:<24} {results[-1]["reused"]:6d} {results[-1]["generated"]:9d}'
              + ''.join(f' {median[kind][k]:14.3f} {median[kind][k] / median["cold"][k]:6.2f}'
                        for k, _ in columns))
    print('\nwarm / cold: ' + ', '.join(f'{title} {median["warm"][k] / median["cold"][k]:.3f}'
                                        for k, title in columns))


if __name__ == '__main__':
    main()
