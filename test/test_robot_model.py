"""The OP3 MuJoCo model shipped in the package: loads, matches op3.yaml, installs with colcon."""
from fhmm_ros.mocap.robot import load_robot, model_path
import mujoco
import numpy as np


def _model():
    return mujoco.MjModel.from_xml_path(str(model_path()))


def test_shipped_model_has_the_20_joints_of_op3_yaml_in_order_with_the_same_axes():
    model, robot = _model(), load_robot()
    hinges = [model.joint(i) for i in range(model.njnt)
              if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]
    assert [j.name for j in hinges] == list(robot.joint_names)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    for j, axis in zip(hinges, robot.axes):
        world_axis = data.xaxis[j.id]          # body frames are aligned with the torso at zero
        assert np.allclose(world_axis, axis, atol=1e-6), j.name


def test_shipped_model_has_one_position_actuator_per_joint():
    model, robot = _model(), load_robot()
    names = [model.actuator(i).name for i in range(model.nu)]
    assert names == [f'{n}_act' for n in robot.joint_names]


def test_shipped_model_carries_its_licence():
    folder = model_path().parent
    assert 'Apache License' in (folder / 'LICENSE').read_text()
    assert 'mujoco_menagerie' in (folder / 'README.md').read_text()


def test_colcon_install_carries_the_robot_model(colcon_install):
    found = list(colcon_install.glob('fhmm_ros/lib/python3*/site-packages/fhmm_ros/robots/'
                                     'robotis_op3/scene.xml'))
    assert len(found) == 1
    model = mujoco.MjModel.from_xml_path(str(found[0]))
    assert model.nu == 20
