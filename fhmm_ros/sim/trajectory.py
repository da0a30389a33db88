"""
The joint_trajectory_controller contract as a pure-numpy sampler (no ROS, no MuJoCo).

A trajectory is a start time (header.stamp; zero = when it is received) and points at
time_from_start. Between the start and the first point the setpoint moves from where the
previous command was to the first point; between points it is a cubic Hermite spline when
velocities are given (quintic when accelerations are given too) and linear otherwise; after
the last point it holds the last position at rest. A new trajectory replaces the running
one from its own start time (earlier parts keep running until then). A trajectory that does
not fit the robot is refused with a reason, and the setpoint is left alone.
"""
from dataclasses import dataclass

import numpy as np

# Every reason a trajectory can be refused for (the sim counts each on /diagnostics).
REASONS = ('empty', 'too_large', 'duplicate_joints', 'unknown_joints', 'missing_joints',
           'size_mismatch', 'non_finite', 'bad_times', 'beyond_limits', 'ends_in_past')


class Refused(ValueError):
    """A trajectory the controller will not execute; reason is one of REASONS."""

    def __init__(self, reason, detail):
        super().__init__(f'{reason}: {detail}')
        self.reason = reason
        self.detail = detail


@dataclass(frozen=True)
class Plan:
    """A validated trajectory in the robot's joint order: start (s), times (N,), arrays (N, J)."""

    start: float
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray = None        # None: linear interpolation
    accelerations: np.ndarray = None     # with velocities: quintic

    @property
    def end(self):
        """Return the absolute time of the last point."""
        return self.start + float(self.times[-1])


def validate(joint_names, times, positions, robot_joints, lower, upper, velocities=None,
             accelerations=None, start=0.0, max_points=100_000, max_duration=3600.0,
             tolerance=1e-6, max_speed=100.0, max_acceleration=1e4):
    """
    Return a Plan of a trajectory in the order of robot_joints, or raise Refused.

    joint_names and the per-point lists follow the message; velocities/accelerations are
    per-point lists that are all empty (not given) or all of one value per joint. Beyond
    the joint limits, absurd speeds (max_speed) and accelerations are refused too.
    """
    names = [str(n) for n in joint_names]
    n_points = len(times)
    if not names or not n_points:
        raise Refused('empty', f'{len(names)} joint names, {n_points} points')
    if n_points > max_points or len(names) > 10 * len(robot_joints):
        raise Refused('too_large', f'{n_points} points x {len(names)} joints (at most '
                      f'{max_points} points)')
    if len(set(names)) != len(names):
        raise Refused('duplicate_joints', sorted({n for n in names if names.count(n) > 1}))
    unknown = sorted(set(names) - set(robot_joints))
    if unknown:
        raise Refused('unknown_joints', unknown)
    missing = [n for n in robot_joints if n not in names]
    if missing:
        raise Refused('missing_joints', missing)
    order = [names.index(n) for n in robot_joints]
    q = _table(positions, n_points, len(names), 'positions', required=True)[:, order]
    v = _table(velocities, n_points, len(names), 'velocities')
    a = _table(accelerations, n_points, len(names), 'accelerations')
    t = np.asarray(times, dtype=float)
    arrays = [t, q] + [x for x in (v, a) if x is not None]
    if not all(np.isfinite(x).all() for x in arrays) or not np.isfinite(start):
        raise Refused('non_finite', 'a time, position, velocity or acceleration is NaN or inf')
    if t[0] < 0 or np.any(np.diff(t) <= 0):
        raise Refused('bad_times', 'time_from_start must be >= 0 and strictly increasing')
    if t[-1] > max_duration:
        raise Refused('too_large', f'lasts {t[-1]:.1f} s (at most {max_duration:g} s)')
    outside = (q < lower - tolerance) | (q > upper + tolerance)
    if outside.any():
        joints = sorted({robot_joints[j] for j in np.nonzero(outside)[1]})
        raise Refused('beyond_limits', f'positions outside the joint limits of {joints}')
    if (v is not None and np.abs(v).max() > max_speed) or \
            (a is not None and np.abs(a).max() > max_acceleration):
        raise Refused('beyond_limits', f'a velocity above {max_speed:g} rad/s or an '
                      f'acceleration above {max_acceleration:g} rad/s^2')
    if v is not None:
        v = v[:, order]
        a = a[:, order] if a is not None else None
    elif a is not None:
        a = None     # accelerations without velocities: interpolate positions linearly
    return Plan(float(start), t, q, v, a)


def _table(rows, n_points, n_joints, what, required=False):
    """Return rows (one list per point) as (N, n_joints), None when all empty, or refuse."""
    if rows is None:
        rows = [()] * n_points
    lengths = {len(r) for r in rows}
    if len(rows) != n_points:
        raise Refused('size_mismatch', f'{len(rows)} {what} lists for {n_points} points')
    if lengths == {0} and not required:
        return None
    if lengths != {n_joints}:
        raise Refused('size_mismatch', f'{what}: lengths {sorted(lengths)}, expected '
                      f'{n_joints} per point' + ('' if required else ' or none'))
    return np.array([list(r) for r in rows], dtype=float)


def hermite(q0, v0, q1, v1, h, s):
    """Cubic Hermite position and velocity at fraction s of a segment of duration h."""
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, \
        s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, \
        3 * s**2 - 2 * s
    q = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1
    v = (d00 * q0 + d10 * h * v0 + d01 * q1 + d11 * h * v1) / h
    return q, v


def quintic(q0, v0, a0, q1, v1, a1, h, s):
    """Quintic position and velocity matching position, velocity, acceleration at both ends."""
    # Coefficients of q(tau) = sum c_k tau^k on tau in [0, h] (the boundary conditions solved).
    c0, c1, c2 = q0, v0, a0 / 2
    dq = q1 - q0
    c3 = (20 * dq - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h**2) / (2 * h**3)
    c4 = (-30 * dq + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h**2) / (2 * h**4)
    c5 = (12 * dq - 6 * (v1 + v0) * h - (a0 - a1) * h**2) / (2 * h**5)
    tau = s * h
    q = c0 + c1 * tau + c2 * tau**2 + c3 * tau**3 + c4 * tau**4 + c5 * tau**5
    v = c1 + 2 * c2 * tau + 3 * c3 * tau**2 + 4 * c4 * tau**3 + 5 * c5 * tau**4
    return q, v


def sample_plan(plan, anchor_q, anchor_v, anchor_t, t):
    """
    Return (position, velocity) of a plan at absolute time t.

    Before the first point the setpoint goes from the anchor (the setpoint when the plan
    took over, at anchor_t) to the first point; after the last point it holds it at rest.
    """
    rel = t - plan.start
    times = plan.times
    if rel > times[-1]:
        return plan.positions[-1].copy(), np.zeros_like(plan.positions[-1])
    if rel == times[-1]:
        return plan.positions[-1].copy(), _point_velocity(plan, -1)
    if rel < times[0]:
        t0 = anchor_t - plan.start
        h = times[0] - t0
        if h <= 0:
            return plan.positions[0].copy(), _point_velocity(plan, 0)
        s = (rel - t0) / h
        if plan.velocities is not None:
            return hermite(anchor_q, anchor_v, plan.positions[0], plan.velocities[0], h, s)
        q = anchor_q + s * (plan.positions[0] - anchor_q)
        return q, (plan.positions[0] - anchor_q) / h
    i = int(np.searchsorted(times, rel, side='right')) - 1
    h = times[i + 1] - times[i]
    s = (rel - times[i]) / h
    q0, q1 = plan.positions[i], plan.positions[i + 1]
    if plan.velocities is None:
        return q0 + s * (q1 - q0), (q1 - q0) / h
    v0, v1 = plan.velocities[i], plan.velocities[i + 1]
    if plan.accelerations is None:
        return hermite(q0, v0, q1, v1, h, s)
    return quintic(q0, v0, plan.accelerations[i], q1, v1, plan.accelerations[i + 1], h, s)


def _point_velocity(plan, i):
    if plan.velocities is None:
        return np.zeros_like(plan.positions[i])
    return plan.velocities[i].copy()


class TrajectorySampler:
    """The setpoint of a joint_trajectory_controller over time, for J joints."""

    def __init__(self, hold_positions):
        self.hold = np.array(hold_positions, dtype=float)
        self.current = None          # (plan, anchor_q, anchor_v, anchor_t)
        self.pending = []            # plans starting later, by start time
        self._t = -np.inf            # time of the previous sample

    def submit(self, plan, now):
        """Accept a plan received at time now: it replaces everything from its start on."""
        if plan.end < now:
            raise Refused('ends_in_past', f'its last point was {now - plan.end:.3f} s ago')
        self.pending = [p for p in self.pending if p.start < plan.start] + [plan]

    def hold_here(self, positions):
        """Drop every trajectory and hold positions (e.g. at reset)."""
        self.hold = np.array(positions, dtype=float)
        self.current, self.pending = None, []

    @property
    def active(self):
        """Return whether a trajectory is being executed or waiting to start."""
        return bool(self.pending) or self.current is not None

    def _setpoint(self, t):
        if self.current is None:
            return self.hold.copy(), np.zeros_like(self.hold)
        plan, anchor_q, anchor_v, anchor_t = self.current
        return sample_plan(plan, anchor_q, anchor_v, anchor_t, t)

    def sample(self, t):
        """Return (position, velocity) setpoints at time t (non-decreasing between calls)."""
        while self.pending and self.pending[0].start <= t:
            plan = self.pending.pop(0)
            takeover = max(plan.start, self._t)     # the old setpoint there is the anchor
            q, v = self._setpoint(takeover)
            self.current = (plan, q, v, takeover)
        q, v = self._setpoint(t)
        if self.current is not None and t >= self.current[0].end:
            self.hold, self.current = self.current[0].positions[-1].copy(), None
        self._t = t
        return q, v
