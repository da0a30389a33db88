"""
Closed-loop imitation: human stream -> recognizer -> generator -> simulated OP3 -> recognizer.

    ros2 launch fhmm_ros imitation.launch.py [human_joint_states:=/joint_states]
        [human_mode:=segment] [fixed_base:=true] [real_time_factor:=1.0]

Then play a human recording, e.g. `ros2 bag play BAG` (or `ros2 run fhmm_ros replay BAG`) of
a bag written by `ros2 run fhmm_ros mocap2bag`. Topics: the human stream is read on
human_joint_states by /human/recognizer (label on /human/recognizer/label); /robot/generator
performs each newly recognised motion on /robot/joint_trajectory; /robot/sim executes it and
publishes /robot/joint_states, which /robot/recognizer labels on /robot/recognizer/label.
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue


def generate_launch_description():
    """Two recognizers, the generator (imitate) and the sim, with human and robot namespaces."""
    share = get_package_share_directory('fhmm_ros')
    params = LaunchConfiguration('params_file')
    return LaunchDescription([
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'fhmm_ros.yaml'),
                              description='YAML parameters of the recognizers and generator'),
        DeclareLaunchArgument('sim_params_file',
                              default_value=os.path.join(share, 'config', 'sim.yaml'),
                              description='YAML parameters of the sim'),
        DeclareLaunchArgument('human_joint_states', default_value='/joint_states',
                              description='the human (recorded) joint-state stream'),
        DeclareLaunchArgument('human_mode', default_value='segment',
                              description='human recognizer mode: segment (a label when the '
                                          'stream pauses or on /human/recognizer/reset) or '
                                          'window (a running label)'),
        DeclareLaunchArgument('fixed_base', default_value='true',
                              description='hang the robot (true) or let it stand (false)'),
        DeclareLaunchArgument('real_time_factor', default_value='1.0',
                              description='simulated seconds per wall-clock second'),
        Node(package='fhmm_ros', executable='recognizer', name='recognizer',
             namespace='human', output='screen',
             parameters=[params, {'mode': LaunchConfiguration('human_mode')}],
             remappings=[('joint_states', LaunchConfiguration('human_joint_states'))]),
        Node(package='fhmm_ros', executable='generator', name='generator', namespace='robot',
             parameters=[params, {'imitate': True}], output='screen',
             remappings=[('recognizer/label', '/human/recognizer/label')]),
        Node(package='fhmm_ros', executable='sim', name='sim', namespace='robot',
             parameters=[LaunchConfiguration('sim_params_file'), {
                 'fixed_base': ParameterValue(LaunchConfiguration('fixed_base'),
                                              value_type=bool),
                 'real_time_factor': ParameterValue(LaunchConfiguration('real_time_factor'),
                                                    value_type=float)}],
             output='screen'),
        Node(package='fhmm_ros', executable='recognizer', name='recognizer',
             namespace='robot', parameters=[params], output='screen'),
    ])
