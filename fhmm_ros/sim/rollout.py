"""
Execute one trajectory on the simulated robot without ROS, and the per-class table.

The robot starts at rest in its zero pose, the setpoint follows the trajectory controller's
contract (fhmm_ros.sim.trajectory) and is applied at every physics step; the joints are read
at the trajectory's own point times, so that commanded and simulated positions compare point
by point and the simulated motion is at the library's rate, ready for recognition.
"""
from dataclasses import dataclass

import numpy as np

from .robot_sim import RobotSim
from .trajectory import TrajectorySampler, validate


@dataclass(frozen=True)
class Rollout:
    """Commanded and simulated positions (N, J) at the trajectory's points; falls."""

    times: np.ndarray
    commanded: np.ndarray
    measured: np.ndarray
    fell: bool
    sim_seconds: float

    @property
    def rms(self):
        """Return the RMS of simulated minus commanded positions over all joints and points."""
        return float(np.sqrt(np.mean((self.measured - self.commanded) ** 2)))


def generated(library, robot, label, **settings):
    """
    Return the trajectory the generator node computes for label (its defaults, or settings).

    The one place that mirrors the generator node's pipeline (core/trajectory.py, with the
    node's defaults: its method and limits, no extra low-pass, the model's stored timing): the
    tests, bench/sim_speed.py and the per-class table all take their motions from here.
    """
    from fhmm_ros.core.trajectory import DEFAULT_METHOD, generate, LIMITS, limits_for
    library = library.without_tilt()      # a robot performs joints, not the tilt
    lower, upper = limits_for(robot, library.joint_names)
    m = library[label]
    defaults = {'method': DEFAULT_METHOD, 'provenance': m.provenance, **LIMITS}
    return generate(m.model, library.rate_hz, library.joint_names, lower, upper,
                    **{**defaults, **settings})


def plan_of(trajectory, robot, lead_in_s=1.0, start=0.0):
    """Return the validated Plan of a generator Trajectory sent with a lead-in."""
    acc = getattr(trajectory, 'accelerations', None)
    return validate(trajectory.joint_names, trajectory.times + lead_in_s, trajectory.positions,
                    robot.joint_names, robot.lower, robot.upper,
                    velocities=trajectory.velocities,
                    accelerations=acc, start=start)


def execute(sim, plan, settle_s=0.5):
    """Run a plan from the sim's current time on; return the Rollout."""
    sampler = TrajectorySampler(sim.positions())
    sampler.submit(plan, sim.time)
    t0 = sim.time
    marks = plan.start + plan.times
    measured = np.empty_like(plan.positions)
    k, fell, dt = 0, False, sim.timestep
    end = plan.end + settle_s
    while sim.time + 0.5 * dt <= end:
        q, v = sampler.sample(sim.time)
        sim.command(q, v)
        sim.step()
        while k < len(marks) and sim.time + 0.5 * dt >= marks[k]:
            measured[k] = sim.positions()
            k += 1
        fell = fell or sim.fallen()
    return Rollout(plan.times, plan.positions, measured, fell, sim.time - t0)


def class_table(library, robot, lead_in_s=1.0, kp_scale=1.0, velocity_feedforward=True,
                generate_kwargs=None, labels=None):
    """
    Return one row per class: tracking RMS and recognition of the simulated motion.

    Each class's generated trajectory (as the generator node makes it) runs on a fixed-base
    robot without and with self-collision, and on a free-standing one; the simulated joints
    at the model rate are classified by the library, like a recognizer would over the motion.
    """
    columns = library.columns(robot.joint_names)
    rows = []
    for m in library:
        if labels is not None and m.label not in labels:
            continue
        trajectory = generated(library, robot, m.label, **(generate_kwargs or {}))
        plan = plan_of(trajectory, robot, lead_in_s)
        row = {'label': m.label, 'seconds': trajectory.duration,
               'commanded_as': library.classify(trajectory.positions)[0]}
        for key, fixed, collide in (('fixed', True, False), ('fixed_collide', True, True),
                                    ('free', False, False)):
            sim = RobotSim(robot.joint_names, fixed_base=fixed, kp_scale=kp_scale,
                           velocity_feedforward=velocity_feedforward, self_collision=collide)
            rollout = execute(sim, plan)
            row[f'{key}_rms'] = rollout.rms
            row[f'{key}_as'] = library.classify(rollout.measured[:, columns])[0]
            row[f'{key}_fell'] = rollout.fell
        rows.append(row)
    return rows


def format_table(rows):
    """Return the rows as a Markdown table with a totals line."""
    lines = ['| class | s | generated recognised as | RMS fixed (rad) | recognised fixed | '
             'RMS fixed, self-collision | recognised fixed, self-collision | '
             'RMS free | recognised free | fell (free) |',
             '|---|---|---|---|---|---|---|---|---|---|']

    def ok(row, key):
        return 'yes' if row[key] == row['label'] else f'no ({row[key]})'
    for r in rows:
        lines.append(f'| {r["label"]} | {r["seconds"]:.1f} | {ok(r, "commanded_as")} | '
                     f'{r["fixed_rms"]:.3f} | {ok(r, "fixed_as")} | '
                     f'{r["fixed_collide_rms"]:.3f} | {ok(r, "fixed_collide_as")} | '
                     f'{r["free_rms"]:.3f} | {ok(r, "free_as")} | '
                     f'{"yes" if r["free_fell"] else "no"} |')
    n = len(rows)

    def count(key):
        return sum(r[key] == r['label'] for r in rows)
    lines.append(f'| **total** | | {count("commanded_as")}/{n} | '
                 f'{sum(r["fixed_rms"] < 0.1 for r in rows)}/{n} < 0.1 | '
                 f'{count("fixed_as")}/{n} | '
                 f'{sum(r["fixed_collide_rms"] < 0.1 for r in rows)}/{n} < 0.1 | '
                 f'{count("fixed_collide_as")}/{n} | '
                 f'{sum(r["free_rms"] < 0.1 for r in rows)}/{n} < 0.1 | {count("free_as")}/{n}'
                 f' | {sum(r["free_fell"] for r in rows)}/{n} |')
    return '\n'.join(lines)
