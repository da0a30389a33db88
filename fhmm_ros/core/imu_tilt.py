"""
The body tilt of a joint-state stream from an IMU: sensor_msgs/Imu orientations matched by stamp.

A robot's joint_states carry no body tilt (core.tilt); its IMU's orientation does: the
IMU frame's orientation in a gravity-aligned world frame (sensor_msgs/Imu, quaternion
x, y, z, w). ImuTilt keeps the tilt of the recent IMU samples, seen from the base through the
IMU's mounting (mount_rpy: the IMU frame's roll, pitch, yaw in the base frame, URDF order:
R = Rz(yaw) Ry(pitch) Rx(roll)), and gives a joint sample the tilt at its stamp: interpolated
between the IMU samples either side of it, or the nearer one, if within max_age_s; otherwise
the sample is refused ('no_imu'). Refusals are Rejected (core.engine) with a reason key:
  IMU_REASONS of an IMU message: no orientation (covariance[0] == -1, the message's own
  convention), a zero or non-finite quaternion, a stamp not after the previous one (unless
  more than restart_s back: the source restarted, e.g. a bag played again, and the samples
  kept so far are dropped).
No ROS here: the recognizer node feeds it.
"""
import collections
import math

from fhmm_ros.core.engine import Rejected
from fhmm_ros.core.tilt import tilt_of_up, up_of_quaternion
import numpy as np

IMU_REASONS = ('imu_no_orientation', 'imu_invalid', 'imu_stamp_not_increasing')
NO_IMU = 'no_imu'      # the reason a joint sample is refused for: no IMU sample near its stamp


def rotation_of_rpy(roll, pitch, yaw):
    """Return the rotation matrix Rz(yaw) Ry(pitch) Rx(roll) (URDF / tf fixed-axis rpy)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class ImuTilt:
    """The recent IMU samples' tilt (base frame), looked up at a joint sample's stamp."""

    def __init__(self, max_age_s=0.1, mount_rpy=(0.0, 0.0, 0.0), restart_s=1.0,
                 capacity=1024):
        if not (math.isfinite(max_age_s) and max_age_s > 0):
            raise ValueError(f'max_age_s must be a positive number of seconds, got '
                             f'{max_age_s!r}')
        rpy = [float(x) for x in mount_rpy]
        if len(rpy) != 3 or not all(math.isfinite(x) for x in rpy):
            raise ValueError(f'mount_rpy must be three finite angles (rad), got {mount_rpy!r}')
        self.max_age_s, self.restart_s = float(max_age_s), float(restart_s)
        self.mount = rotation_of_rpy(*rpy)        # base <- IMU
        self.samples = collections.deque(maxlen=int(capacity))   # (stamp, tilt (2,))
        self.restarts = 0

    def clear(self):
        """Forget every IMU sample (the next one starts afresh)."""
        self.samples.clear()

    def push(self, stamp, orientation, covariance0=0.0):
        """
        Keep one IMU sample: its stamp (s), quaternion (x, y, z, w), orientation_covariance[0].

        Returns its tilt (2,) in the base frame; raises Rejected (IMU_REASONS) instead.
        """
        if covariance0 == -1.0:
            raise Rejected('imu_no_orientation', 'the Imu message has no orientation '
                           '(orientation_covariance[0] == -1)')
        stamp = float(stamp)
        if not math.isfinite(stamp):
            raise Rejected('imu_invalid', f'Imu stamp {stamp!r} is not finite')
        try:
            up = self.mount @ up_of_quaternion(*orientation)
        except ValueError as exc:
            raise Rejected('imu_invalid', str(exc)) from None
        if self.samples and stamp <= self.samples[-1][0]:
            last = self.samples[-1][0]
            if stamp >= last - self.restart_s:
                raise Rejected('imu_stamp_not_increasing', f'Imu stamp {stamp:.6f} is not '
                               f'after the previous one, {last:.6f}')
            self.samples.clear()                  # far back: the source started over
            self.restarts += 1
        tilt = tilt_of_up(up)
        self.samples.append((stamp, tilt))
        return tilt

    def at(self, stamp):
        """
        Return the tilt (2,) at a joint sample's stamp, or raise Rejected('no_imu').

        Between two kept IMU samples within max_age_s of the stamp: linear in time; else
        the nearer one within max_age_s.
        """
        after = None
        for sample in reversed(self.samples):     # the stamp is near the newest ones
            if sample[0] <= stamp:
                break
            after = sample
        else:
            sample = None
        near = [s for s in (sample, after) if s is not None
                and abs(s[0] - stamp) <= self.max_age_s]
        if not near:
            newest = f'the newest is at {self.samples[-1][0]:.3f} s' if self.samples \
                else 'none received yet'
            raise Rejected(NO_IMU, f'no Imu sample within {self.max_age_s:g} s of '
                           f'{stamp:.3f} s ({newest})')
        if len(near) == 1 or after[0] == sample[0]:
            return near[0][1].copy()
        w = (stamp - sample[0]) / (after[0] - sample[0])
        return (1.0 - w) * sample[1] + w * after[1]
