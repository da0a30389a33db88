# topic: /imu
# type: sensor_msgs/msg/Imu
# Recognizer input with body_tilt:=imu: the IMU's orientation in a gravity-aligned frame
# (here the base pitched 30 deg back: the body tilt is (0.5, 0)); only orientation is used.
#   ros2 topic pub --once /imu sensor_msgs/msg/Imu "$(cat msg_examples/imu.yaml)"
header:
  stamp: {sec: 0, nanosec: 0}   # zero: the recognizer times it on receipt
  frame_id: imu_link
orientation: {x: 0.0, y: -0.258819, z: 0.0, w: 0.965926}
orientation_covariance: [0.001, 0.0, 0.0, 0.0, 0.001, 0.0, 0.0, 0.0, 0.001]
angular_velocity: {x: 0.0, y: 0.0, z: 0.0}
angular_velocity_covariance: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # not given
linear_acceleration: {x: 0.0, y: 0.0, z: 0.0}
linear_acceleration_covariance: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # not given
