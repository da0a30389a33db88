"""The simulated OP3 (no ROS) tracks what the generator commands, and its model is as shipped."""
from fhmm_ros.library import load_library
from fhmm_ros.mocap import load_robot
from fhmm_ros.sim import rollout
from fhmm_ros.sim.robot_sim import RobotSim
from fhmm_ros.sim.rollout import execute, plan_of
import numpy as np
import pytest

mujoco = pytest.importorskip('mujoco')
LIB = load_library().without_tilt()   # the joints alone, as a robot streams them
ROBOT = load_robot()


def generated(label):
    """Return the trajectory the generator node publishes for label (its default settings)."""
    return rollout.generated(LIB, ROBOT, label)


def test_fixed_base_has_no_free_joint_and_hangs_clear_of_the_floor():
    sim = RobotSim(ROBOT.joint_names, fixed_base=True)
    assert sim.model.nq == sim.model.nv == len(ROBOT.joint_names)
    sim.step(500)
    assert sim.data.ncon == 0          # no floor contact, no torso-limb contact
    np.testing.assert_allclose(sim.positions(), 0.0, atol=0.02)


def test_free_base_keeps_the_free_joint():
    sim = RobotSim(ROBOT.joint_names)
    assert sim.model.nq == len(ROBOT.joint_names) + 7
    sim.step(1000)
    assert not sim.fallen()


def test_kp_scale_multiplies_the_servo_stiffness():
    stock = RobotSim(ROBOT.joint_names, fixed_base=True)
    stiff = RobotSim(ROBOT.joint_names, fixed_base=True, kp_scale=3.0)
    np.testing.assert_allclose(stiff.kp, 3.0 * stock.kp)
    np.testing.assert_allclose(stock.kp, 21.1)


def test_generated_motions_are_tracked_on_a_fixed_base():
    # The sim node's defaults: stock kp, velocity feed-forward, no self-collision.
    rms = {label: execute(RobotSim(ROBOT.joint_names, fixed_base=True,
                                   velocity_feedforward=True, self_collision=False),
                          plan_of(generated(label), ROBOT)).rms for label in LIB.labels}
    print({k: round(v, 3) for k, v in rms.items()})
    assert sum(v < 0.1 for v in rms.values()) >= len(rms) - 1, rms
    assert max(rms.values()) < 0.15, rms


def test_velocity_feedforward_reduces_the_lag():
    plan = plan_of(generated('squat1Reps'), ROBOT)
    plain = execute(RobotSim(ROBOT.joint_names, fixed_base=True, self_collision=False),
                    plan).rms
    forward = execute(RobotSim(ROBOT.joint_names, fixed_base=True, velocity_feedforward=True,
                               self_collision=False), plan).rms
    print(f'squat1Reps tracking RMS: {plain:.3f} rad without feed-forward, {forward:.3f} with')
    assert forward < 0.8 * plain, (plain, forward)


def test_a_free_standing_robot_kicking_without_balance_control_falls():
    # No balance controller: a human kick played on the standing robot knocks it over.
    sim = RobotSim(ROBOT.joint_names, velocity_feedforward=True, self_collision=False)
    assert execute(sim, plan_of(generated('kickLFront1Reps'), ROBOT), settle_s=1.0).fell
    assert sim.fallen()
