"""
The generator's arrays without ROS: a model's motion made safe for a robot.

A generation method of core.generation gives a path at the model rate: 'barycenter' (the
default: T frames, T the training takes' mean length; the DTW average of 20 motions drawn from
the model given that it lasts T frames and ends where the training takes end), 'median' (each
chain in its posterior-median state under the same conditioning), 'expected' (the expected
output; it averages phases and flattens the motion), 'polyline' (the poses the median
path holds, joined by straight moves instead of jumps), 'viterbi' (the most likely joint
path of T frames to those ends) or 'greedy' (paper Fig. 6, its own length). The default was
chosen by the leave-one-performer-out comparison in docs/results.md
(fhmm_ros.tools.evaluate_generation). core.shaping turns the path into positions within the
joint limits, at rest over the first and last step, with bounded velocity, acceleration and
jerk (by finite differences), and velocities and accelerations consistent with them. The lead-
in from the robot's current pose is a separate minimum-jerk move (lead_in_from).
"""
from dataclasses import dataclass

from fhmm_ros.core import durations
from fhmm_ros.core.generation import (barycenter_generate, expected_generate, greedy_generate,
                                      median_generate, polyline_generate,
                                      viterbi_length_generate)
from fhmm_ros.core.shaping import lead_in, shape
import numpy as np

METHODS = ('barycenter', 'median', 'polyline', 'expected', 'viterbi', 'greedy')
DEFAULT_METHOD = 'barycenter'
LIMITS = {'max_velocity': 6.0, 'max_acceleration': 30.0, 'max_jerk': 600.0}


@dataclass(frozen=True)
class Trajectory:
    """Joint positions, velocities (T, J) at times (T,) s from the first point; accelerations."""

    joint_names: tuple
    positions: np.ndarray
    velocities: np.ndarray
    times: np.ndarray
    accelerations: np.ndarray = None

    @property
    def duration(self):
        """Return the time of the last point."""
        return float(self.times[-1])


def limits_for(robot, joint_names):
    """Return (lower, upper) arrays of the robot's limits in the order of joint_names."""
    index = [robot.index(n) for n in joint_names]     # KeyError names an unknown joint
    return robot.lower[index], robot.upper[index]


def timing(model, provenance=None):
    """Return (frames, end weights or None) a timed method uses for a model (core.durations)."""
    return (durations.typical_frames(model, provenance),
            durations.stored_end_weights(model, provenance))


def path(model, method=DEFAULT_METHOD, provenance=None):
    """Generate a model's unshaped motion (T, D) by one of METHODS."""
    if method == 'greedy':
        return greedy_generate(model)
    if method not in METHODS:
        raise ValueError(f'method must be one of {", ".join(METHODS)}, got {method!r}')
    frames, end = timing(model, provenance)
    timed = {'viterbi': viterbi_length_generate, 'median': median_generate,
             'polyline': polyline_generate, 'expected': expected_generate,
             'barycenter': barycenter_generate}[method]
    try:
        return timed(model, frames, end)
    except ValueError:     # no path of that length reaches the stored ends: drop the end
        return timed(model, frames, None)


def generate(model, rate_hz, joint_names, lower, upper, cutoff_hz=None, order=4,
             max_velocity=None, method=DEFAULT_METHOD, provenance=None, max_acceleration=None,
             max_jerk=None):
    """
    Return a model's motion as a Trajectory that a joint controller accepts.

    provenance: the library model's provenance (its stored durations and end states); None
    falls back to the model's expected duration and no end constraint. Limits left None take
    LIMITS; cutoff_hz low-passes the path first (None or 0: no filter). A model observing
    more than the positions (core.features: positions first, then velocities) gives its
    first len(joint_names) output columns.
    """
    X = path(model, method, provenance)[:, :len(joint_names)]
    s = shape(X, rate_hz, lower, upper,
              max_velocity=float(max_velocity or LIMITS['max_velocity']),
              max_acceleration=float(max_acceleration or LIMITS['max_acceleration']),
              max_jerk=float(max_jerk or LIMITS['max_jerk']), cutoff_hz=cutoff_hz, order=order)
    return Trajectory(tuple(joint_names), s.positions, s.velocities, s.times, s.accelerations)


def lead_in_from(current, trajectory, rate_hz, min_duration, max_velocity=None,
                 max_acceleration=None, max_jerk=None):
    """
    Return the trajectory preceded by a move from the current pose (J,), timed from zero.

    The move is minimum-jerk, at rest at both ends, as short as the limits allow but at least
    min_duration; its first point (the current pose, t = 0) is left out.
    """
    move = lead_in(current, trajectory.positions[0], rate_hz, min_duration,
                   max_velocity=float(max_velocity or LIMITS['max_velocity']),
                   max_acceleration=float(max_acceleration or LIMITS['max_acceleration']),
                   max_jerk=float(max_jerk or LIMITS['max_jerk']))
    start = move.duration
    acc = trajectory.accelerations
    if acc is None:
        acc = np.zeros_like(trajectory.positions)
    return Trajectory(trajectory.joint_names,
                      np.vstack([move.positions[1:-1], trajectory.positions]),
                      np.vstack([move.velocities[1:-1], trajectory.velocities]),
                      np.concatenate([move.times[1:-1], start + trajectory.times]),
                      np.vstack([move.accelerations[1:-1], acc]))
