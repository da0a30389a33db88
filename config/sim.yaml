# Parameters of the simulated OP3 (`ros2 run fhmm_ros sim --ros-args --params-file
# config/sim.yaml`; `ros2 param describe /sim <name>`; docs/ros.md). The node name matches in
# any namespace.
/**/sim:
  ros__parameters:
    model_xml: ''               # '' = the OP3 MuJoCo model shipped inside the package
    robot: ''                   # '' = OP3 joint names and limits shipped inside the package
    fixed_base: false           # true: torso fixed in the air (a hung robot); false: stands
    real_time_factor: 1.0       # simulated seconds per wall-clock second
    rate_hz: 100.0              # joint_states and ~/base_pose per simulated second
    kp_scale: 1.0               # x the model's servo stiffness (kp 21.1 N m/rad)
    velocity_feedforward: true  # ctrl = q_ref + damping/kp * qdot_ref (no damping lag)
    self_collision: false       # the collision meshes are convex hulls, bulkier than links
    max_points: 100000          # trajectories with more points are refused
    diagnostics_period_s: 1.0
