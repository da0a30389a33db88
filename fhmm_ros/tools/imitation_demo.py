"""
The robot in the loop: a human take -> recognizer -> generator -> simulated OP3 -> recognizer.

    python -m fhmm_ros.tools.imitation_demo [--hdm05 DIR] [--labels squat1Reps ...]
        [--performer dg] [--free] [--speed 1]
    python -m fhmm_ros.tools.imitation_demo --table [--kp-scale 1] [--max-velocity 6]
                                                        # the per-class table (no ROS)

For each label, one HDM05 take (the first of --performer) is written to a temporary bag with
mocap2bag and played with replay on /joint_states. The nodes run as separate processes in
one process group, stopped with one SIGINT at the end:
  /human/recognizer  (segment mode) joint_states:=/joint_states -> /human/recognizer/label
  /robot/generator   imitate:=true, recognizer/label:=/human/recognizer/label
                     -> /robot/joint_trajectory
  /robot/sim         -> /robot/joint_states, /robot/sim/base_pose
  /robot/recognizer  (segment mode; reliable joint_states) on /robot/joint_states
                     -> /robot/recognizer/label
The demo ends the robot recognizer's segment (~/reset) when the motion starts (after the
generator's lead-in from the robot's pose: the motion's duration is known from the library)
and again at its last point, so it scores exactly the motion the robot performed, and prints
what each stage saw. The default library was trained on all HDM05 takes: the human
stage sees training data; the robot's motion is new to it.
"""
import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

from fhmm_ros.tools._args import find_hdm05
import numpy as np

NODE_ARGS = {
    'human recognizer': ('recognizer', '/human',
                         ['-r', 'joint_states:=/joint_states', '-p', 'mode:=segment']),
    'generator': ('generator', '/robot', ['-r', 'recognizer/label:=/human/recognizer/label',
                                          '-p', 'imitate:=true']),
    'sim': ('sim', '/robot', []),
    # reliable: the demo counts the sim's joint_states it received (best effort may drop some
    # on a loaded machine; the sim publishes them reliably)
    'robot recognizer': ('recognizer', '/robot', [
        '-p', 'mode:=segment',
        '-p', 'qos_overrides./robot/joint_states.subscription.reliability:=reliable']),
}


def stamp_s(msg):
    """Return a header stamp in seconds."""
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


class Pipeline:
    """The four nodes as processes in one process group, and a client node watching them."""

    def __init__(self, fixed_base=True, speed=1.0, log_dir=None):
        self.log_dir = pathlib.Path(log_dir or tempfile.mkdtemp(prefix='imitation_logs_'))
        self.procs, self.pgid, self.stopped = {}, None, set()
        for name, (executable, namespace, extra) in NODE_ARGS.items():
            args = [sys.executable, '-m', f'fhmm_ros.nodes.{executable}', '--ros-args',
                    '-r', f'__ns:={namespace}', '-p', 'diagnostics_period_s:=0.2'] + extra
            if executable == 'sim':
                args += ['-p', f'fixed_base:={str(fixed_base).lower()}',
                         '-p', f'real_time_factor:={speed}']
            self.procs[name] = self.start(name, args)
        self._client()

    def start(self, name, args):
        """Start one process in the pipeline's process group, its output in a log file."""
        log = open(self.log_dir / f'{name.replace(" ", "_")}.log', 'w')
        proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                                process_group=0 if self.pgid is None else self.pgid)
        self.pgid = proc.pid if self.pgid is None else self.pgid
        return proc

    def _client(self):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rclpy.signals import SignalHandlerOptions
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        from std_srvs.srv import Trigger
        from trajectory_msgs.msg import JointTrajectory
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node('imitation_demo')
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        self.truth, self.human_labels, self.trajectories = [], [], []
        self.robot_states, self.diagnostics = [], {}
        n = self.node
        n.create_subscription(String, '/ground_truth/label', lambda m: self.truth.append(m.data),
                              10)
        n.create_subscription(String, '/human/recognizer/label',
                              lambda m: self.human_labels.append(m.data), 10)
        n.create_subscription(JointTrajectory, '/robot/joint_trajectory', self._on_trajectory,
                              10)
        n.create_subscription(JointState, '/robot/joint_states', self._on_state,
                              QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        n.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 100)
        self.robot_reset = n.create_client(Trigger, '/robot/recognizer/reset')
        self.sim_reset = n.create_client(Trigger, '/robot/sim/reset')
        self.Trigger = Trigger

    def _on_trajectory(self, msg):
        now = stamp_s(self.robot_states[-1]) if self.robot_states else None
        self.trajectories.append((msg, now))

    def _on_state(self, msg):
        self.robot_states.append(msg)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            self.diagnostics[status.name.split(':')[0]] = values

    def diagnostic(self, node, key):
        """Return the last diagnostic value of a node (fully qualified name), or None."""
        return self.diagnostics.get(node, {}).get(key)

    def wait(self, condition, timeout):
        """Spin until condition() holds or timeout s pass; return condition()."""
        end = time.monotonic() + timeout
        while time.monotonic() < end and not condition():
            self.executor.spin_once(timeout_sec=0.01)
            for name, proc in self.procs.items():
                if name not in self.stopped and proc.poll() is not None:
                    raise RuntimeError(f'{name} exited with {proc.returncode}; see '
                                       f'{self.log_dir}')
        return condition()

    def call(self, client, timeout=10.0):
        """Call a Trigger service; return its response message (None on timeout)."""
        if not self.wait(client.service_is_ready, timeout):
            return None
        future = client.call_async(self.Trigger.Request())
        self.wait(future.done, timeout)
        return future.result().message if future.done() else None

    def ready(self, timeout=120.0):
        """Wait until every node reports on /diagnostics."""
        names = ('/human/recognizer', '/robot/generator', '/robot/sim', '/robot/recognizer')
        return self.wait(lambda: all(n in self.diagnostics for n in names), timeout)

    def stop(self):
        """SIGINT the process group once; return {name: exit code}."""
        self.executor.shutdown()
        self.node.destroy_node()
        import rclpy
        rclpy.try_shutdown()
        codes = {}
        if self.pgid is not None:
            try:
                os.killpg(self.pgid, signal.SIGINT)
            except ProcessLookupError:
                pass
        for name, proc in self.procs.items():
            try:
                codes[name] = proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                codes[name] = f'killed ({proc.wait()})'
        return codes


def write_bag(take, folder, rate_hz):
    """Write one take as a bag with mocap2bag; return its path."""
    from fhmm_ros.tools import mocap2bag
    bag = pathlib.Path(folder) / take.stem
    if mocap2bag.main([str(take), '--out', str(bag), '--rate', f'{rate_hz:g}']) != 0:
        raise RuntimeError(f'mocap2bag failed on {take}')
    return bag


def imitate_take(pipe, bag, truth, speed=1.0, free=False, motion_s=None):
    """Replay one take and follow it through the loop; return what each stage saw."""
    seen = {'truth': truth, 'human': None, 'commanded': None, 'robot': None, 'fell': None,
            'tracking_rms': None}
    n_labels, n_traj = len(pipe.human_labels), len(pipe.trajectories)
    falls0 = int(pipe.diagnostic('/robot/sim', 'falls') or 0)
    replay = pipe.start('replay', [sys.executable, '-m', 'fhmm_ros.tools.replay', str(bag),
                                   '--wait-subscribers', '1', '--rate-scale', f'{speed}'])
    try:
        if not pipe.wait(lambda: len(pipe.human_labels) > n_labels, 300.0):
            return seen
        seen['human'] = pipe.human_labels[n_labels]
        print(f'  human recognizer: {seen["human"]}')
        if not pipe.wait(lambda: len(pipe.trajectories) > n_traj, 5.0):
            print('  generator: no trajectory (unknown label, or the same label as the '
                  'previous take: the generator performs a newly recognised motion)')
            return seen
        msg, t_rx = pipe.trajectories[n_traj]
        seen['commanded'] = seen['human']
        tfs = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in msg.points]
        print(f'  generator: {len(msg.points)} points over {tfs[-1]:.2f} s on '
              f'/robot/joint_trajectory')
        # the motion itself follows the generator's lead-in from the robot's pose: its
        # duration is the library motion's (the same pipeline as the node's)
        first = max(tfs[0], tfs[-1] - (motion_s or {}).get(seen['commanded'], tfs[-1]))
        start, end = t_rx + first, t_rx + tfs[-1]
        pipe.wait(lambda: stamp_s(pipe.robot_states[-1]) >= start, first / speed + 30.0)
        pipe.call(pipe.robot_reset)      # the robot's segment starts with the motion
        errors = []
        done = False

        def finished():
            rms = pipe.diagnostic('/robot/sim', 'tracking_rms_rad')
            if rms not in (None, 'nan'):
                errors.append(float(rms))
            return stamp_s(pipe.robot_states[-1]) >= end
        done = pipe.wait(finished, (tfs[-1] - first) / speed + 30.0)
        answer = pipe.call(pipe.robot_reset)
        if done and answer and answer.startswith('segment ended: '):
            seen['robot'] = answer[len('segment ended: '):].split(' over ')[0]
        seen['tracking_rms'] = max(errors) if errors else None
        print(f'  sim: executed {end - start:.2f} s of motion' + (
            f', tracking RMS <= {seen["tracking_rms"]:.3f} rad (worst 0.2 s period)'
            if errors else ''))
        print(f'  robot recognizer: {answer}')
        if free:
            settle = stamp_s(pipe.robot_states[-1]) + 1.0
            pipe.wait(lambda: stamp_s(pipe.robot_states[-1]) >= settle, 30.0)
            pipe.wait(lambda: False, 0.5)            # one more diagnostics period
            seen['fell'] = int(pipe.diagnostic('/robot/sim', 'falls') or 0) > falls0
            print(f'  sim: {"fell" if seen["fell"] else "still standing"}; reset: '
                  f'{pipe.call(pipe.sim_reset)}')
        return seen
    finally:
        try:
            replay.wait(timeout=30)
        except subprocess.TimeoutExpired:
            replay.kill()
            replay.wait()


def count_drops(pipe):
    """
    Stop the sim; return joint_states (published while the demo listened, seen, received).

    Published counts the 10 ms steps between the first and last stamp the demo saw, seen the
    distinct ones it saw; the robot recognizer may have matched the sim before the demo did
    and count more.
    """
    pipe.stopped.add('sim')
    pipe.procs['sim'].send_signal(signal.SIGINT)
    pipe.procs['sim'].wait(timeout=30)
    stamps = np.array([stamp_s(m) for m in pipe.robot_states])
    steps = np.round((stamps - stamps[0]) / 0.01).astype(int)
    published = int(steps.max()) + 1         # every 10 ms of sim time since the first
    seen = len(set(steps))
    key = ('/robot/recognizer', 'messages_received')
    # the recognizer reports its count every diagnostics period: wait (bounded) until it has
    # reported every message the demo saw; a shortfall that persists is a drop
    pipe.wait(lambda: int(pipe.diagnostic(*key) or 0) >= seen, 10.0)
    return published, seen, int(pipe.diagnostic(*key) or 0)


def run(hdm05, labels, performer='dg', free=False, speed=1.0, out=sys.stdout):
    """Run the closed loop on one take per label; return (rows, exit codes, drops)."""
    from fhmm_ros.library import load_library
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.sim.rollout import generated
    lib = load_library()
    robot = load_robot()
    motion_s = {m.label: generated(lib, robot, m.label).duration for m in lib}
    rows, codes, drops = [], {}, None
    with tempfile.TemporaryDirectory(prefix='imitation_') as tmp:
        bags = []
        for label in labels:
            takes = sorted((pathlib.Path(hdm05) / label).glob(f'HDM_{performer}_*.amc'))
            if not takes:
                raise FileNotFoundError(f'no take of {performer} for {label} in {hdm05}')
            bags.append((label, takes[0], write_bag(takes[0], tmp, lib.rate_hz)))
        pipe = Pipeline(fixed_base=not free, speed=speed, log_dir=tmp)
        try:
            if not pipe.ready():
                raise RuntimeError(f'the nodes did not come up; logs in {tmp}')
            for label, take, bag in bags:
                print(f'{take.name}: a human performs {label}', file=out, flush=True)
                seen = imitate_take(pipe, bag, label, speed=speed, free=free,
                                    motion_s=motion_s)
                verdict = 'imitated' if seen['robot'] == seen['commanded'] is not None else \
                    'NOT imitated'
                print(f'  -> commanded {seen["commanded"]}, robot recognised as '
                      f'{seen["robot"]}: {verdict}', file=out, flush=True)
                rows.append(seen)
            drops = count_drops(pipe)
        finally:
            codes = pipe.stop()
    return rows, codes, drops


def parser():
    """Build the command-line parser."""
    p = argparse.ArgumentParser(prog='imitation_demo', description='Closed-loop imitation: '
                                'human take -> recognizer -> generator -> simulated OP3 -> '
                                'recognizer; or --table: the per-class robot table.')
    p.add_argument('--hdm05', default=None, help='HDM05 folder (default: ../shared/data/hdm05 '
                   'or $FHMM_HDM05)')
    p.add_argument('--labels', nargs='+', default=None, help='classes (default: all)')
    p.add_argument('--performer', default='dg', help='whose take to use (default dg)')
    p.add_argument('--free', action='store_true', help='free-standing robot (default: fixed '
                   'base)')
    p.add_argument('--speed', type=float, default=1.0, help='replay and simulation speed '
                   'factor (default 1: real time)')
    p.add_argument('--table', action='store_true', help='print the per-class table of the '
                   'generated motions run on the sim (no ROS) and exit')
    p.add_argument('--kp-scale', type=float, default=1.0, help='--table: servo stiffness '
                   'multiplier (default 1)')
    p.add_argument('--max-velocity', type=float, default=6.0, help="--table: the generator's "
                   "speed limit in rad/s (default 6, the node's default)")
    return p


def main(argv=None):
    """Run the demo (or the table); exit 0 when every stage ran, 1 otherwise."""
    args = parser().parse_args(argv)
    from fhmm_ros.library import load_library
    lib = load_library()
    labels = args.labels or list(lib.labels)
    if args.table:
        from fhmm_ros.mocap import load_robot
        from fhmm_ros.sim.rollout import class_table, format_table
        print(format_table(class_table(lib, load_robot(), kp_scale=args.kp_scale,
                                       generate_kwargs={'max_velocity': args.max_velocity},
                                       labels=labels)))
        return 0
    hdm05 = find_hdm05(args.hdm05)
    if hdm05 is None:
        print('imitation_demo: error: HDM05 not found; pass --hdm05 or set FHMM_HDM05',
              file=sys.stderr)
        return 1
    rows, codes, drops = run(hdm05, labels, performer=args.performer, free=args.free,
                             speed=args.speed)
    ok = sum(r['robot'] == r['commanded'] is not None for r in rows)
    human = sum(r['human'] == r['truth'] for r in rows)
    print(f'human recognised {human}/{len(rows)}; robot recognised as commanded {ok}/'
          f'{len(rows)}' + (f'; fell {sum(bool(r["fell"]) for r in rows)}/{len(rows)}'
                            if args.free else ''))
    if drops:
        print(f'joint_states: {drops[0]} published by the sim while the demo listened, '
              f'{drops[1]} seen by the demo, {drops[2]} received by the robot recognizer '
              f'(more when it subscribed before the demo)')
    print('exit codes: ' + ', '.join(f'{k} {v}' for k, v in codes.items()))
    return 0 if all(v == 0 for v in codes.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
