"""The simulated robot without ROS: the trajectory controller's contract and MuJoCo stepping."""
