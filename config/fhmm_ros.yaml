# Parameters of the fhmm_ros nodes (every one is declared with a description: see
# `ros2 param describe /recognizer <name>` and docs/ros.md). Start with
#   ros2 run fhmm_ros recognizer --ros-args --params-file config/fhmm_ros.yaml
# or `ros2 launch fhmm_ros fhmm_ros.launch.py`, which passes this file to both nodes.
# Keys /**/recognizer and /**/generator reach the nodes in any namespace (imitation.launch.py
# runs them under /human and /robot).
/**/recognizer:
  ros__parameters:
    models_dir: ''            # '' = the default HDM05 library shipped inside the package
    mode: window              # window (sliding, mid-stream) | segment (since ~/reset or a gap)
                              # | continuous (switching model over the library, since start)
    window_s: 0.0             # window length, seconds; 0 = the library's calibrated one (0.5 s)
    window_scales: [0.0]      # window lengths scored together, x window_s; [0.0] = the library's
    label_map: true           # window mode: label by the library's label map, if it has one
    body_tilt: auto           # library observing the body tilt: auto (use body_tilt_x/y of
                              # joint_states if the first message has them) | on | off
                              # | imu (from sensor_msgs/Imu on imu, matched by stamp)
    imu_max_age_s: 0.1        # body_tilt imu: an Imu sample this near a joint_states stamp
    imu_mount_rpy: [0.0, 0.0, 0.0]   # body_tilt imu: the IMU frame in the base frame (rad)
    either_side: [library]    # classes scored led with either side (model + mirror image):
                              # [library] = as the library's calibration says (none shipped)
                              # | [none] | labels, e.g. [lieDownFloor, squat1Reps]
    n_filters: 4              # staggered filters: window spans 0.75 .. 1 x window_s
    publish_rate_hz: 10.0     # results per second of stream time (window, continuous); 0 = all
    threshold: -1.0e+9        # -1e9 = the library's calibrated threshold per mode -> "unknown"
    min_duration_s: 0.5       # stream time scored before a label is published
    gap_s: 0.5                # a stamp jump or silence longer than this ends a segment
    boundaries: gap           # segment mode: gap | labels (also cut where the window label changes)
                              # | switching (also where the switching model's label changes)
    hold_s: 0.3               # boundaries labels: how long a new label must hold
    log_period_s: 1.0         # INFO per segment; per window label change at most this often
    max_abs_position: 20.0    # |position| above this (rad) is refused as out_of_range
    diagnostics_period_s: 1.0
    qos:
      reliability: best_effort   # matches reliable and best-effort joint_states publishers
      depth: 100
    imu_qos:                  # the imu subscription (body_tilt imu)
      reliability: best_effort
      depth: 100
/**/generator:
  ros__parameters:
    models_dir: ''
    robot: ''                 # '' = ROBOTIS OP3 joint limits shipped inside the package
    method: barycenter        # barycenter | median | polyline | expected | viterbi | greedy (Fig. 6)
    cutoff_hz: 0.0            # optional low-pass of the generated path before shaping
    filter_order: 4
    max_velocity: 6.0         # rad/s; points stay below 90 % of it
    max_acceleration: 30.0    # rad/s^2, by finite differences of the points
    max_jerk: 600.0           # rad/s^3, by finite differences of the points
    lead_in_s: 1.0            # first point's time, or the shortest move from joint_states
    joint_states_timeout_s: 0.5   # plan the lead-in from joint_states this recent (0: never)
    imitate: false            # perform motions newly recognised on recognizer/label
    diagnostics_period_s: 1.0
