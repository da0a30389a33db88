"""
Load test of the running recognizer: JointState at 100 Hz, 500 Hz and 1 kHz from another process.

Every cell runs three processes on this host: a publisher (this script, --role publisher)
sending the 20 OP3 joints of the default library's own generated motions, looped and
interpolated to the rate; the node under test (`python -m fhmm_ros.nodes.recognizer`, default
11-model library, publish_rate_hz 0 = one result per model frame); and this process, which
records the node's outputs and /diagnostics and samples its CPU and RSS with psutil.

Latency is end to end, per output message: receive time here - send time of the input that
produced it (both time.time_ns() on this host). In window mode that input is the one whose
stamp the output carries (stamps are the send times). In segment mode the publisher cuts the
stream into 1 s segments by a stamp jump (the stamp runs ahead of the send time by a known
offset), so a result is produced by the first input after the jump; the publisher records
every input's (stamp, send time) and the two are joined here.

Baseline, measured in the same run at the same rates: a relay node (--role relay) with the
recognizer's subscription QoS and outputs but no maths (it counts the input and republishes a
stamp every 1/30 s of stream time). The recognizer's CPU over the relay's is the maths and the
node's own Python; the core call alone (StreamRecognizer.push) and the whole callback called
directly on an in-process node, without any executor or DDS, are timed here too.

    python bench/recognizer_load.py [--duration 60] [--rates 100 500 1000]
        [--modes window segment] [--json out.json]
"""
import argparse
import array
import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

NS = 1_000_000_000
OUTPUT_GRID_HZ = 30.0           # the relay republishes at the model rate, like the recognizer
SEGMENT_S = 1.0                 # segment mode: stream seconds per segment
SEGMENT_JUMP_S = 1.0            # stamp jump between segments (> the recognizer's gap_s 0.5)
QOS_DEPTH = 100                 # the recognizer's default joint_states QoS (best effort)


# -- the stream -------------------------------------------------------------------------------
def motion_loop(rate_hz):
    """Return (joint names, (T, 20) positions at rate_hz): the library's motions, looped."""
    from fhmm_ros.library import load_library
    from fhmm_ros.mocap import load_robot
    from fhmm_ros.core.trajectory import generate, limits_for
    lib = load_library().without_tilt()     # the joints, as the robot and nodes see them
    lower, upper = limits_for(load_robot(), lib.joint_names)
    X = np.concatenate([generate(m.model, lib.rate_hz, lib.joint_names, lower, upper).positions
                        for m in lib])
    t_model = np.arange(len(X)) / lib.rate_hz
    t = np.arange(0.0, t_model[-1], 1.0 / rate_hz)
    return lib.joint_names, np.column_stack([np.interp(t, t_model, x) for x in X.T])


def ros_env(domain):
    """Return os.environ for the child processes: our own DDS domain, localhost only."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1')
    if 'VIRTUAL_ENV' in env:
        env.setdefault('AMENT_PREFIX_PATH', env['VIRTUAL_ENV'])
    return env


def best_effort(depth=QOS_DEPTH):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


def reliable(depth):
    from rclpy.qos import QoSProfile
    return QoSProfile(depth=depth)


# -- role: publisher --------------------------------------------------------------------------
def run_publisher(args):
    """Publish JointState at args.rate for args.duration s; save (stamp, send) ns per message."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from sensor_msgs.msg import JointState
    names, X = motion_loop(args.rate)
    rows = [array.array('d', row) for row in X]
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('load_publisher')
    pub = node.create_publisher(JointState, 'joint_states', reliable(QOS_DEPTH))
    end = time.monotonic() + 30.0
    while pub.get_subscription_count() == 0 and time.monotonic() < end:
        time.sleep(0.01)
    time.sleep(0.5)                  # let discovery settle both ways
    n = int(round(args.rate * args.duration))
    per_segment = int(round(args.rate * SEGMENT_S)) if args.segments else 0
    stamps = np.empty(n, dtype=np.int64)
    sent = np.empty(n, dtype=np.int64)
    late = np.empty(n, dtype=np.int64)       # how late this process woke for each send
    msg = JointState()
    msg.name = list(names)
    period = NS / args.rate
    offset = 0
    start = time.perf_counter_ns() + NS // 100
    print(json.dumps({'started': True}), flush=True)    # the orchestrator starts sampling
    for k in range(n):
        deadline = start + int(k * period)
        while True:
            left = deadline - time.perf_counter_ns()
            if left <= 0:
                break
            time.sleep(left / NS if left > 200_000 else 0)   # late sends go out at once
        if per_segment and k and k % per_segment == 0:
            offset += int(SEGMENT_JUMP_S * NS)
        now = time.time_ns()
        stamp = now + offset
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, NS)
        msg.position = rows[k % len(rows)]
        late[k] = time.perf_counter_ns() - deadline
        pub.publish(msg)
        stamps[k], sent[k] = stamp, now
    wall = (time.perf_counter_ns() - start) / NS
    np.savez(args.log, stamps=stamps, sent=sent)
    print(json.dumps({'sent': n, 'seconds': wall, 'rate': n / wall,
                      'late_ms_p99': float(np.percentile(late, 99)) / 1e6,
                      'late_ms_max': float(late.max()) / 1e6}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


# -- role: relay (baseline) -------------------------------------------------------------------
def run_relay(args):
    """Count joint_states and republish a stamp per 1/30 s of stream: rclpy with no maths."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.executors import ExternalShutdownException
    from sensor_msgs.msg import JointState
    rclpy.init()
    node = rclpy.create_node('load_baseline')
    state = {'received': 0, 'next': None}
    labels = [f'model{i}' for i in range(11)]
    zeros = [0.0] * len(labels)
    out = node.create_publisher(JointState, '~/log_likelihoods', reliable(10))
    diag = node.create_publisher(DiagnosticArray, '/diagnostics', reliable(10))

    def on_joint_state(msg):
        state['received'] += 1
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if state['next'] is None or stamp < state['next'] - 1.0:   # (re)start the grid
            state['next'] = stamp
        if stamp >= state['next']:
            state['next'] = max(state['next'] + 1.0 / OUTPUT_GRID_HZ, stamp - 1.0)
            result = JointState(name=labels, position=zeros, velocity=zeros)
            result.header.stamp = msg.header.stamp
            out.publish(result)

    def on_timer():
        count = str(state['received'])
        status = DiagnosticStatus(name=f'{node.get_fully_qualified_name()}: baseline', values=[
            KeyValue(key='messages_received', value=count),
            KeyValue(key='messages_accepted', value=count)])
        diag.publish(DiagnosticArray(status=[status]))

    node.create_subscription(JointState, 'joint_states', on_joint_state, best_effort())
    node.create_timer(1.0, on_timer)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()


# -- in-process timings -----------------------------------------------------------------------
def time_in_process(rate, mode, seconds=10.0):
    """Return (µs per message in StreamRecognizer.push, µs per Recognizer._on_joint_state)."""
    import rclpy
    from fhmm_ros.library import load_library
    from fhmm_ros.core.engine import StreamRecognizer
    from fhmm_ros.nodes.recognizer import Recognizer
    from rclpy.parameter import Parameter
    from sensor_msgs.msg import JointState
    names, X = motion_loop(rate)
    X = X[:int(rate * seconds)]
    stamps = 1000.0 + np.arange(len(X)) / rate
    rclpy.logging.set_logger_level('recognizer', rclpy.logging.LoggingSeverity.WARN)
    engine = StreamRecognizer(load_library().without_tilt(), mode=mode)
    t0 = time.perf_counter()
    for t, y in zip(stamps, X):
        engine.push(t, y)
    core = (time.perf_counter() - t0) / len(X)
    node = Recognizer(parameter_overrides=[Parameter('mode', value=mode),
                                           Parameter('publish_rate_hz', value=0.0)])
    msgs = []
    for t, y in zip(stamps, X):
        msg = JointState(name=list(names), position=array.array('d', y))
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(round(t * NS)), NS)
        msgs.append(msg)
    t0 = time.perf_counter()
    for msg in msgs:
        node._on_joint_state(msg)
    callback = (time.perf_counter() - t0) / len(msgs)
    node.destroy_node()
    return core * 1e6, callback * 1e6


# -- the orchestrator -------------------------------------------------------------------------
class Listener:
    """Record output stamps with their receive times, and the latest /diagnostics values."""

    def __init__(self):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import JointState
        self.node = rclpy.create_node('load_listener')
        self.lock = threading.Lock()
        self.outputs = []
        self.diagnostics = {}
        self.subs = {}
        for target in ('recognizer', 'load_baseline'):
            self.subs[target] = self.node.create_subscription(
                JointState, f'/{target}/log_likelihoods', self._on_output, reliable(1000))
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 100)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        try:
            self.executor.spin()
        except Exception:
            pass

    def _on_output(self, msg):
        now = time.time_ns()
        with self.lock:
            self.outputs.append((now, msg.header.stamp.sec * NS + msg.header.stamp.nanosec))

    def _on_diagnostics(self, msg):
        with self.lock:
            for status in msg.status:
                name = status.name.split(':')[0].lstrip('/')
                values = {kv.key: kv.value for kv in status.values}
                self.diagnostics.setdefault(name, []).append(values)

    def reset(self):
        with self.lock:
            self.outputs, self.diagnostics = [], {}

    def wait(self, condition, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if condition():
                return True
            time.sleep(0.05)
        return condition()

    def close(self):
        self.executor.shutdown(timeout_sec=5.0)
        self.thread.join(timeout=5.0)
        self.node.destroy_node()


def python_process(pid):
    """Return the psutil.Process running the node (the deepest python under pid)."""
    import psutil
    proc = psutil.Process(pid)
    for child in proc.children(recursive=True):
        if 'python' in child.name():
            proc = child
    return proc


def latencies(outputs, log, segments):
    """Join outputs to the inputs that produced them; return end-to-end delays in ms."""
    stamps, sent = log['stamps'], log['sent']
    received = np.array([o[0] for o in outputs], dtype=np.int64)
    out_stamps = np.array([o[1] for o in outputs], dtype=np.int64)
    idx = np.searchsorted(stamps, out_stamps)
    known = (idx < len(stamps)) & (stamps[np.minimum(idx, len(stamps) - 1)] == out_stamps)
    idx, received = idx[known], received[known]
    if segments:                     # produced by the next input (the stamp jump)
        keep = idx + 1 < len(stamps)  # the last segment is closed by silence: not counted
        idx, received = idx[keep] + 1, received[keep]
    return (received - sent[idx]) / 1e6


def run_cell(args, listener, target, mode, rate, env, workdir):
    """Stream one (target, mode, rate) cell; return its figures."""
    import psutil
    listener.reset()
    name = 'recognizer' if target == 'recognizer' else 'load_baseline'
    if target == 'recognizer':
        cmd = [sys.executable, '-m', 'fhmm_ros.nodes.recognizer', '--ros-args',
               '-p', f'mode:={mode}', '-p', 'publish_rate_hz:=0.0']
    else:
        cmd = [sys.executable, os.path.abspath(__file__), '--role', 'relay']
    log_path = os.path.join(workdir, f'{target}_{mode}_{rate}.log')
    node_env, cwd = env, None
    if target == 'recognizer' and args.checkout:      # e.g. the code before a change
        cwd = os.path.abspath(args.checkout)
        node_env = dict(env, PYTHONPATH=cwd)
    node = subprocess.Popen(cmd, env=node_env, cwd=cwd, stdout=open(log_path, 'w'),
                            stderr=subprocess.STDOUT, start_new_session=True)
    try:
        if not listener.wait(lambda: listener.diagnostics.get(name) and
                             listener.subs[name].get_publisher_count() > 0, 60.0):
            raise RuntimeError(f'{target} did not come up; see {log_path}')
        proc = python_process(node.pid)
        rss_idle = proc.memory_info().rss
        stream_log = os.path.join(workdir, f'stream_{target}_{mode}_{rate}.npz')
        pub_cmd = [sys.executable, os.path.abspath(__file__), '--role', 'publisher',
                   '--rate', str(rate), '--duration', str(args.duration), '--log', stream_log]
        if mode == 'segment' and target == 'recognizer':
            pub_cmd.append('--segments')
        publisher = subprocess.Popen(pub_cmd, env=env, stdout=subprocess.PIPE, text=True,
                                     start_new_session=True)
        publisher.stdout.readline()       # {"started": true}: the stream begins now
        samples = []                      # (t, cpu seconds, rss) once a second
        while publisher.poll() is None:
            times = proc.cpu_times()
            samples.append((time.monotonic(), times.user + times.system,
                            proc.memory_info().rss))
            time.sleep(1.0)
        times = proc.cpu_times()
        samples.append((time.monotonic(), times.user + times.system, proc.memory_info().rss))
        summary = json.loads(publisher.stdout.read().strip().splitlines()[-1])
        time.sleep(2.5)                   # the last diagnostics period, the last segment
        with listener.lock:
            diag = dict(listener.diagnostics[name][-1])
            periods = list(listener.diagnostics[name])
            outputs = list(listener.outputs)
    finally:
        try:
            os.killpg(node.pid, signal.SIGINT)
            node.wait(timeout=15)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(node.pid, signal.SIGKILL)
    with np.load(stream_log) as log:
        lat = latencies(outputs, {k: log[k] for k in log.files},
                        mode == 'segment' and target == 'recognizer')
    s = np.array(samples)
    t, cpu, rss = s[:, 0], s[:, 1], s[:, 2]
    head = max(1, min(5, len(t) // 4))    # CPU over the first and the last ~5 s
    warm = min(head, len(t) - 1)          # RSS from ~5 s into the stream (after warm-up)
    half = len(t) // 2
    callback_p99 = [float(p['latency_ms_p99']) for p in periods
                    if p.get('latency_ms_p99', 'n/a') != 'n/a']
    received = int(diag['messages_received'])
    return {
        'target': target, 'mode': mode, 'rate_hz': rate, 'seconds': summary['seconds'],
        'sent': summary['sent'], 'send_rate_hz': summary['rate'], 'received': received,
        'publisher_late_ms_p99': summary['late_ms_p99'],
        'publisher_late_ms_max': summary['late_ms_max'],
        'processed': int(diag['messages_accepted']), 'drops': summary['sent'] - received,
        'outputs': len(outputs), 'latency_n': len(lat),
        'latency_ms_p50': float(np.percentile(lat, 50)) if len(lat) else None,
        'latency_ms_p99': float(np.percentile(lat, 99)) if len(lat) else None,
        'latency_ms_max': float(np.max(lat)) if len(lat) else None,
        'callback_ms_p99_worst_period': max(callback_p99) if callback_p99 else None,
        'cpu_percent': 100 * (cpu[-1] - cpu[0]) / (t[-1] - t[0]),
        'cpu_percent_start': 100 * (cpu[head] - cpu[0]) / (t[head] - t[0]),
        'cpu_percent_end': 100 * (cpu[-1] - cpu[-1 - head]) / (t[-1] - t[-1 - head]),
        'rss_mb_idle': rss_idle / 2**20, 'rss_mb_first': rss[0] / 2**20,
        'rss_mb_start': rss[warm] / 2**20, 'rss_mb_end': rss[-1] / 2**20,
        'rss_growth_percent': 100 * (rss[-1] / rss[warm] - 1),
        'rss_growth_second_half_percent': 100 * (rss[-1] / rss[half] - 1),
        'load_avg_1min': os.getloadavg()[0], 'psutil': psutil.__version__,
    }


def fmt(v, spec):
    return 'n/a' if v is None else format(v, spec)


def print_table(rows, core):
    print(f'\n{"node":<11} {"mode":<8} {"rate":>5} {"sent":>7} {"recv":>7} {"proc":>7} '
          f'{"drops":>6} {"outs":>5} {"p50 ms":>7} {"p99 ms":>7} {"max ms":>7} {"cb p99":>7} '
          f'{"CPU%":>6} {"start":>6} {"end":>6} {"RSS MB":>13} {"growth":>7} {"2nd h":>6} '
          f'{"load":>5} {"late":>5}')
    for r in rows:
        node = 'recognizer' if r['target'] == 'recognizer' else 'baseline'
        mode = r['mode'] if r['target'] == 'recognizer' else '-'
        print(f'{node:<11} {mode:<8} {r["rate_hz"]:>5} {r["sent"]:>7} {r["received"]:>7} '
              f'{r["processed"]:>7} {r["drops"]:>6} {r["outputs"]:>5} '
              f'{fmt(r["latency_ms_p50"], ".2f"):>7} {fmt(r["latency_ms_p99"], ".2f"):>7} '
              f'{fmt(r["latency_ms_max"], ".1f"):>7} '
              f'{fmt(r["callback_ms_p99_worst_period"], ".2f"):>7} '
              f'{r["cpu_percent"]:>6.1f} {r["cpu_percent_start"]:>6.1f} '
              f'{r["cpu_percent_end"]:>6.1f} '
              f'{r["rss_mb_start"]:>6.1f}>{r["rss_mb_end"]:<6.1f} '
              f'{r["rss_growth_percent"]:>6.1f}% {r["rss_growth_second_half_percent"]:>5.1f}% '
              f'{r["load_avg_1min"]:>5.2f} {r["publisher_late_ms_p99"]:>5.2f}')
    print('\nCPU% = one core (whole stream; first and last ~5 s); RSS from ~5 s into the stream'
          '\nto its end, "2nd h" = growth over the second half; "cb p99" = the node\'s own'
          '\ncallback time, worst 1 s period; latency = output received - input sent;'
          '\n"late" = p99 of how late the publisher woke for its sends (ms): scheduling noise.'
          '\nRatios recognizer / baseline at the same rate:')
    base = {r['rate_hz']: r for r in rows if r['target'] == 'baseline'}
    for r in rows:
        b = base.get(r['rate_hz'])
        if r['target'] != 'recognizer' or b is None:
            continue
        c = core.get((r['mode'], r['rate_hz']))
        extra = ''
        if c:
            extra = (f'; in-process push {c[0]:.0f} us/msg ({c[0] * r["rate_hz"] / 1e4:.1f}% '
                     f'CPU), whole callback {c[1]:.0f} us/msg ({c[1] * r["rate_hz"] / 1e4:.1f}%)')
        print(f'  {r["mode"]:<8} {r["rate_hz"]:>5} Hz: CPU {r["cpu_percent"]:.1f}% vs '
              f'{b["cpu_percent"]:.1f}% ({r["cpu_percent"] / max(b["cpu_percent"], 1e-9):.1f}x)'
              f', p99 {fmt(r["latency_ms_p99"], ".2f")} vs '
              f'{fmt(b["latency_ms_p99"], ".2f")} ms{extra}')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--duration', type=float, default=60.0, help='seconds per cell')
    parser.add_argument('--rates', type=float, nargs='+', default=[100, 500, 1000])
    parser.add_argument('--modes', nargs='+', default=['window', 'segment'],
                        choices=['window', 'segment'])
    parser.add_argument('--no-baseline', action='store_true')
    parser.add_argument('--no-recognizer', action='store_true')
    parser.add_argument('--checkout', help='run the recognizer from the fhmm_ros package in '
                        'this folder (e.g. `git archive REV fhmm_ros | tar -x -C DIR`)')
    parser.add_argument('--domain', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', 150)))
    parser.add_argument('--json', help='also write the figures to this JSON file')
    parser.add_argument('--workdir', default='/tmp/fhmm_ros_load')
    parser.add_argument('--role', choices=['publisher', 'relay'], help=argparse.SUPPRESS)
    parser.add_argument('--rate', type=float, help=argparse.SUPPRESS)
    parser.add_argument('--log', help=argparse.SUPPRESS)
    parser.add_argument('--segments', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.role == 'publisher':
        return run_publisher(args)
    if args.role == 'relay':
        return run_relay(args)

    env = ros_env(args.domain)
    os.environ.update({k: env[k] for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')})
    os.makedirs(args.workdir, exist_ok=True)
    import platform
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    print(f'{platform.node()}: {os.cpu_count()} CPUs, {platform.platform()}, Python '
          f'{platform.python_version()}, numpy {np.__version__}; load average at start '
          f'{" ".join(f"{x:.2f}" for x in os.getloadavg())}; {args.duration:g} s per cell, '
          f'ROS_DOMAIN_ID {args.domain}', flush=True)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    core = {}
    for mode in args.modes:
        for rate in args.rates:
            core[(mode, int(rate))] = time_in_process(rate, mode)
    listener = Listener()
    rows = []
    try:
        for rate in [int(r) for r in args.rates]:
            cells = [] if args.no_baseline else [('baseline', 'window')]
            cells += [] if args.no_recognizer else [('recognizer', m) for m in args.modes]
            for target, mode in cells:
                row = run_cell(args, listener, target, mode, rate, env, args.workdir)
                rows.append(row)
                print(f'  {target} {mode} {rate} Hz: sent {row["sent"]}, processed '
                      f'{row["processed"]}, p99 {fmt(row["latency_ms_p99"], ".2f")} ms, CPU '
                      f'{row["cpu_percent"]:.1f}%', flush=True)
    finally:
        listener.close()
        rclpy.try_shutdown()
    print_table(rows, core)
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'rows': rows, 'in_process_us': {f'{m} {r}': v
                                                       for (m, r), v in core.items()},
                       'load_avg_start': os.getloadavg()}, f, indent=1)


if __name__ == '__main__':
    sys.exit(main())
