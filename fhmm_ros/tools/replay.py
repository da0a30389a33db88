"""
Play a rosbag2 on its topics with the recorded timing: `ros2 bag play` for machines without it.

    python -m fhmm_ros.tools.replay BAG [--rate-scale 1.0] [--loop] [--topics T ...]
        [--wait-subscribers N | --wait-subscribers TOPIC=N ...] [--wait-timeout S]
        [--delay S]

Messages are published as the CDR bytes stored in the bag (no decoding), on their recorded
topics, in bag-time order, each at start + (t - t_first) / rate_scale on the monotonic clock.
QoS: reliable, volatile, keep-last 100 on every topic. --wait-subscribers holds the start until
each topic has that many subscribers (up to --wait-timeout s), so none misses the first
messages: N for every topic, or per topic, e.g. --wait-subscribers /joint_states=2
--wait-subscribers /ground_truth/label=1 (topics not named are not waited for). A publisher
learns of a subscriber before that subscriber has matched it, and a best-effort subscriber
drops what arrives before it has (the recognizer's joint_states default): for those, add --delay 1
(a second for discovery to finish on both sides). Ctrl-C, SIGINT and SIGTERM stop playback
cleanly (exit status 0).
"""
import argparse
import importlib
import pathlib
import signal
import sys
import threading
import time

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rosbags.rosbag2 import Reader

_NS = 1e9
QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.VOLATILE)


class ReplayError(Exception):
    """A bag that cannot be replayed (missing, unreadable, unknown message type)."""


def message_class(msgtype):
    """Return the Python class of a ROS type name such as 'sensor_msgs/msg/JointState'."""
    package, kind, name = msgtype.split('/')
    try:
        return getattr(importlib.import_module(f'{package}.{kind}'), name)
    except (ImportError, AttributeError):
        raise ReplayError(f'message type {msgtype} is not available in this Python '
                          f'(install the {package} package)') from None


def bag_index(path, topics):
    """Return the bag's connections on the selected topics, checking that it can be read."""
    path = pathlib.Path(path)
    if not path.exists():
        raise ReplayError(f'{path}: no such bag')
    try:
        with Reader(path) as reader:
            connections = [c for c in reader.connections if not topics or c.topic in topics]
            count = sum(c.msgcount for c in connections)
    except Exception as exc:   # rosbags: ReaderError, storage errors on corrupt bags
        raise ReplayError(f'{path}: cannot read bag: {exc}') from None
    missing = sorted(set(topics or ()) - {c.topic for c in connections})
    if missing:
        raise ReplayError(f'{path}: no topic {missing[0]!r} in the bag')
    if not count:
        raise ReplayError(f'{path}: no messages to replay')
    return connections


class BagReplayer(Node):
    """One publisher per bag topic; plays raw messages against the monotonic clock."""

    def __init__(self, connections):
        super().__init__('bag_replay')
        self._by_topic = {}
        for c in connections:
            if c.topic not in self._by_topic:
                self._by_topic[c.topic] = self.create_publisher(
                    message_class(c.msgtype), c.topic, QOS)

    def wait_for_subscribers(self, count, timeout, stop):
        """
        Block until each topic has its subscribers, the timeout passes, or stop.

        count: one int for every topic, or {topic: int} (topics not named: no wait).
        """
        counts = count if isinstance(count, dict) else dict.fromkeys(self._by_topic, count)
        unknown = sorted(set(counts) - set(self._by_topic))
        if unknown:
            raise ReplayError(f'--wait-subscribers names topics {unknown} this replay does not '
                              f'publish ({sorted(self._by_topic)})')
        deadline = time.monotonic() + timeout
        while not stop.is_set():
            lacking = {t: n for t, n in counts.items()
                       if self._by_topic[t].get_subscription_count() < n}
            if not lacking:
                return True
            if time.monotonic() > deadline:
                self.get_logger().warning('starting without enough subscribers: ' + ', '.join(
                    f'{t} has {self._by_topic[t].get_subscription_count()} of {n}'
                    for t, n in sorted(lacking.items())))
                return False
            stop.wait(0.02)
        return False

    def play(self, path, rate_scale, loop, stop):
        """Publish the bag's messages with recorded timing; return how many were sent."""
        sent = 0
        start = time.monotonic()
        while not stop.is_set():
            first = last = None
            passed = 0
            with Reader(path) as reader:
                wanted = [c for c in reader.connections if c.topic in self._by_topic]
                for connection, ns, raw in reader.messages(wanted):
                    first = ns if first is None else first
                    delay = start + (ns - first) / _NS / rate_scale - time.monotonic()
                    if delay > 0 and stop.wait(delay):
                        return sent
                    self._by_topic[connection.topic].publish(bytes(raw))
                    sent += 1
                    passed += 1
                    last = ns
            if not loop or first is None:
                return sent
            # next pass starts one mean message interval after the last message
            gap = (last - first) / max(passed - 1, 1) / _NS
            start += (last - first) / _NS / rate_scale + gap / rate_scale
        return sent

    def flush(self, timeout=2.0):
        """Wait (bounded) until reliable subscribers have acknowledged what was sent."""
        for publisher in self._by_topic.values():
            publisher.wait_for_all_acked(Duration(seconds=timeout))


def wait_counts(items):
    """Parse --wait-subscribers: ['N'] -> N; ['TOPIC=N', ...] -> {TOPIC: N}."""
    if len(items) == 1 and '=' not in items[0]:
        return _count(items[0])
    counts = {}
    for item in items:
        topic, sep, n = item.rpartition('=')
        if not sep or not topic:
            raise argparse.ArgumentTypeError(f'expected N or TOPIC=N, got {item!r}')
        counts[topic] = _count(n)
    return counts


def _count(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected a subscriber count, got {text!r}') from None
    if value < 0:
        raise argparse.ArgumentTypeError(f'a subscriber count must be >= 0, got {value}')
    return value


def parser():
    """Build the command-line parser."""
    p = argparse.ArgumentParser(prog='replay', description='Publish a rosbag2 on its topics '
                                'with the recorded timing, as the stored CDR bytes.')
    p.add_argument('bag', metavar='BAG', help='rosbag2 folder (or .db3/.mcap file)')
    p.add_argument('--rate-scale', type=float, default=1.0,
                   help='playback speed factor (2 = twice as fast; default 1)')
    p.add_argument('--loop', action='store_true', help='play again from the start until stopped')
    p.add_argument('--topics', nargs='+', metavar='TOPIC', help='only these topics')
    p.add_argument('--wait-subscribers', action='append', metavar='N|TOPIC=N',
                   help='before starting, wait until each topic has N subscribers, or TOPIC '
                   'has N (repeat the option per topic); default 0')
    p.add_argument('--wait-timeout', type=float, default=10.0, metavar='S',
                   help='give up waiting for subscribers after S seconds (default 10)')
    p.add_argument('--delay', type=float, default=0.0, metavar='S',
                   help='extra seconds to wait before the first message (default 0)')
    return p


def main(argv=None):
    """Replay a bag; exit status 0 when done or stopped by a signal, 1 on a bad bag."""
    args = parser().parse_args(argv)
    try:
        args.wait_subscribers = wait_counts(args.wait_subscribers or ['0'])
    except argparse.ArgumentTypeError as exc:
        parser().error(f'--wait-subscribers: {exc}')
    if not args.rate_scale > 0:
        parser().error(f'--rate-scale must be positive, got {args.rate_scale}')
    stop = threading.Event()
    previous = {s: signal.signal(s, lambda *_: stop.set())
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        connections = bag_index(args.bag, args.topics)
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        try:
            node = BagReplayer(connections)
            topics = sorted({c.topic for c in connections})
            node.get_logger().info(f'replaying {args.bag} on {topics} at x{args.rate_scale:g}')
            node.wait_for_subscribers(args.wait_subscribers, args.wait_timeout, stop)
            if args.delay > 0:
                stop.wait(args.delay)
            sent = node.play(args.bag, args.rate_scale, args.loop, stop)
            node.flush()
            node.get_logger().info(f'sent {sent} messages' + (' (stopped)' if stop.is_set()
                                                              else ''))
            node.destroy_node()
        finally:
            rclpy.try_shutdown()
    except ReplayError as exc:
        print(f'replay: error: {exc}', file=sys.stderr)
        return 1
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return 0


if __name__ == '__main__':
    sys.exit(main())
