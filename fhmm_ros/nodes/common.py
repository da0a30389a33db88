"""What the nodes share: declared parameters, QoS profiles, counters and a clean main()."""
import signal
import sys

from diagnostic_msgs.msg import DiagnosticArray, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions

RELIABILITY = {'reliable': ReliabilityPolicy.RELIABLE,
               'best_effort': ReliabilityPolicy.BEST_EFFORT}


def reliable_10():
    """Return the outputs' profile: reliable, volatile, keep last 10 (rviz, rqt match it)."""
    return QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


def __getattr__(name):
    """
    Give common.RELIABLE_10 as a new profile at each use.

    rclpy applies qos_overrides.* parameters by changing the profile it is given in place:
    one shared constant would carry one topic's override to every later topic in the process.
    """
    if name == 'RELIABLE_10':
        return reliable_10()
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')


class Parameters:
    """Declare a node's parameters with descriptors (description, range, read-only) once."""

    def __init__(self, node):
        self.node = node
        self.values = {}

    def declare(self, name, default, description, read_only=False, low=None, high=None,
                choices=None):
        """Declare one parameter and return its (validated) value."""
        descriptor = ParameterDescriptor(description=description, read_only=read_only)
        if choices:
            descriptor.additional_constraints = f'one of: {", ".join(choices)}'
        if low is not None and isinstance(default, float):
            descriptor.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                                  to_value=float(high))]
        elif low is not None and isinstance(default, int) and not isinstance(default, bool):
            descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high),
                                                     step=1)]
        value = self.node.declare_parameter(name, default, descriptor).value
        if choices and value not in choices:
            raise ValueError(f'parameter {name}: {value!r} is not one of {list(choices)}')
        self.values[name] = value
        return value

    def get(self, name):
        """Return the value read at start-up."""
        return self.values[name]


def declare_qos(params, prefix, what, reliability, depth):
    """Declare <prefix>.reliability and <prefix>.depth for one subscription."""
    params.declare(f'{prefix}.reliability', reliability, f'QoS reliability of the {what}',
                   read_only=True, choices=tuple(RELIABILITY))
    params.declare(f'{prefix}.depth', depth, f'QoS keep-last depth of the {what}',
                   read_only=True, low=1, high=100_000)


# Pass **OVERRIDABLE to create_publisher/create_subscription: the node then declares the
# standard read-only parameters qos_overrides.<topic>.<publisher|subscription>.<history|depth|
# reliability>, whose defaults are the profile given in the code.
OVERRIDABLE = {'qos_overriding_options': QoSOverridingOptions.with_default_policies()}


def qos_profile(params, prefix):
    """Return the QoSProfile declared under prefix (volatile, keep last)."""
    return QoSProfile(depth=params.get(f'{prefix}.depth'),
                      reliability=RELIABILITY[params.get(f'{prefix}.reliability')],
                      durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


class Counters:
    """Message counters with refusals by reason, and the refusals since the last look."""

    def __init__(self, reasons):
        self.received = self.accepted = self.published = self.segments = 0
        self.reasons = dict.fromkeys(reasons, 0)
        self._seen = 0

    def reject(self, reason):
        """Count one refused message."""
        self.reasons[reason] = self.reasons.get(reason, 0) + 1

    @property
    def rejected(self):
        """Return all refusals so far."""
        return sum(self.reasons.values())

    def period_rejects(self):
        """Return the refusals since the previous call."""
        new, self._seen = self.rejected - self._seen, self.rejected
        return new


def summary(prefix, values):
    """Return {prefix_mean, _p50, _p99, _max} of an array (n/a when empty)."""
    if not len(values):
        return {f'{prefix}_{k}': 'n/a' for k in ('mean', 'p50', 'p99', 'max')}
    import numpy as np
    return {f'{prefix}_mean': float(np.mean(values)),
            f'{prefix}_p50': float(np.percentile(values, 50)),
            f'{prefix}_p99': float(np.percentile(values, 99)),
            f'{prefix}_max': float(np.max(values))}


def text(value):
    """Format a diagnostic value."""
    return f'{value:.6g}' if isinstance(value, float) else str(value)


def publish_status(node, publisher, status, values):
    """Publish one DiagnosticStatus carrying values {key: value}, stamped now."""
    status.values = [KeyValue(key=k, value=text(v)) for k, v in values.items()]
    array = DiagnosticArray(status=[status])
    array.header.stamp = node.get_clock().now().to_msg()
    publisher.publish(array)


def _ignore_stop_signals():
    """
    Ignore further SIGINT/SIGTERM while the node stops.

    Under ros2 launch both the terminal's and launch's SIGINT reach the node; the second
    one must not interrupt destroy_node() with a KeyboardInterrupt traceback.
    """
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            signal.signal(sig, signal.SIG_IGN)
        except (ValueError, OSError):    # not the main thread: nothing to do
            pass


def _close(node):
    """Destroy the node and shut rclpy down, with stop signals ignored."""
    _ignore_stop_signals()
    if node is not None:
        node.destroy_node()
    rclpy.try_shutdown()      # restores the handlers rclpy replaced: ignore them again
    _ignore_stop_signals()


def run(node_class, args=None):
    """rclpy.init, spin a node until Ctrl-C/SIGTERM, shut down cleanly (exit 0, no trace)."""
    node = None
    status = 0
    spinning = False
    try:
        try:
            rclpy.init(args=args)
            node = node_class()
            spinning = True
            rclpy.spin(node)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception as exc:
            if spinning and not rclpy.ok():
                pass        # SIGTERM shut the context down in the middle of a spin: stopping
            elif isinstance(exc, (ValueError, OSError)):   # a bad library or parameter
                print(f'{node_class.__name__.lower()}: error: {exc}', file=sys.stderr)
                status = 1
            else:
                raise
        finally:
            _close(node)
    except KeyboardInterrupt:    # a second Ctrl-C that landed before the signals were ignored
        try:
            _close(node)
        except Exception:        # already half destroyed: nothing left worth reporting
            pass
    if status:
        sys.exit(status)
