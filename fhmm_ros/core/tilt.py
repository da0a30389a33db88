"""
The body's tilt as two observation channels beside the joints: which way is up, seen from it.

A joint-angle stream does not say whether the body stands or lies: lying on the floor has
nearly a standing person's joint angles. The tilt does. It is the world's up direction in the
body frame (REP 103 axes: x forward, y left, z up), of which the channels keep the x and y
components, named TILT_CHANNELS: (0, 0) upright, (+1, 0) lying on the back, (-1, 0) on the
front, (0, +-1) on a side. Unitless (cosines in [-1, 1]) and independent of the heading.
Where it comes from: a take's root (pelvis) orientation (fhmm_ros.mocap.tilt), or a
sensor_msgs/Imu orientation of the body in a gravity-aligned frame (tilt_of_quaternion).
"""
import numpy as np

TILT_CHANNELS = ('body_tilt_x', 'body_tilt_y')
WITHOUT_TILT = 'without_tilt'   # in a library's recognition record: the joints' calibration


def is_tilt(name):
    """Tell whether a channel name is one of the tilt channels."""
    return name in TILT_CHANNELS


def tilt_columns(names):
    """Return the indices of the tilt channels among channel names."""
    return tuple(i for i, n in enumerate(names) if is_tilt(n))


def joint_channels(names):
    """Return the names that are joints (every name but the tilt channels), in order."""
    return tuple(n for n in names if not is_tilt(n))


def tilt_of_up(up):
    """Return the tilt channels (..., 2) of world-up unit vectors (..., 3) in the body frame."""
    up = np.asarray(up, dtype=float)
    if up.shape[-1] != 3:
        raise ValueError(f'up directions must have 3 components, got shape {up.shape}')
    return up[..., :2].copy()


def tilt_of_rotation(rotation):
    """Return the tilt channels of body-to-world rotation matrices (..., 3, 3)."""
    rotation = np.asarray(rotation, dtype=float)
    return tilt_of_up(rotation[..., 2, :])         # R^T e_z: the last row of R


def up_of_quaternion(x, y, z, w):
    """
    Return the world's up direction (3,) in the frame of an orientation quaternion (x, y, z, w).

    The quaternion (sensor_msgs/Imu order: the frame in a gravity-aligned world frame) is
    normalised first; a zero or non-finite one raises ValueError (an Imu message with no
    orientation has covariance[0] == -1 and must not get here).
    """
    q = np.array([x, y, z, w], dtype=float)
    scale = np.max(np.abs(q))        # first: no overflow in the norm of a huge quaternion
    if not np.isfinite(scale) or scale == 0 or np.linalg.norm(q / scale) * scale < 1e-9:
        raise ValueError(f'orientation quaternion {q.tolist()} is zero or not finite')
    q /= scale
    x, y, z, w = q / np.linalg.norm(q)
    # the last row of the rotation matrix of (x, y, z, w)
    return np.array([2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)])


def tilt_of_quaternion(x, y, z, w):
    """Return the tilt channels (2,) of a body orientation quaternion (sensor_msgs/Imu order)."""
    return tilt_of_up(up_of_quaternion(x, y, z, w))
