"""Every node's executable exits 0 without a traceback on Ctrl-C (once or twice) and SIGTERM."""
import os
import signal
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from test_nodes_support import spin_until

pytestmark = pytest.mark.ros

NODES = ('recognizer', 'generator', 'sim')
SIGNALS = {'sigint': (signal.SIGINT,), 'sigint_twice': (signal.SIGINT, signal.SIGINT),
           'sigterm': (signal.SIGTERM,)}


@pytest.fixture(scope='module')
def watcher():
    """Return (executor, list of DiagnosticArray seen on /diagnostics)."""
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('sigint_watcher')
    seen = []
    node.create_subscription(DiagnosticArray, '/diagnostics', seen.append, 100)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    yield executor, seen
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()


@pytest.mark.parametrize('signals', SIGNALS.values(), ids=SIGNALS.keys())
@pytest.mark.parametrize('name', NODES)
def test_node_exits_cleanly_on_signals(watcher, name, signals):
    executor, seen = watcher
    namespace = f'/sigint_{name}_{len(signals)}_{signals[0].value}_{os.getpid()}'
    proc = subprocess.Popen(
        [sys.executable, '-m', f'fhmm_ros.nodes.{name}', '--ros-args', '-r', f'__ns:={namespace}',
         '-p', 'diagnostics_period_s:=0.2'],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        # Up = its own diagnostics arrived (the node is spinning with its timers running).
        up = spin_until(executor, lambda: any(s.name.startswith(f'{namespace}/{name}')
                                              for a in seen for s in a.status), timeout=60.0)
        assert up, f'{name} did not come up (exit code {proc.poll()})'
        for sig in signals:           # the second lands while the first is being handled
            os.killpg(proc.pid, sig)
            time.sleep(0.01)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert 'Traceback' not in err, err
    assert proc.returncode == 0, (proc.returncode, err)
