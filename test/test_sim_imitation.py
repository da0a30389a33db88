"""The closed loop as a ROS user runs it: human take -> nodes -> sim -> robot's recognizer."""
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros


def test_the_robot_imitates_recorded_human_takes(hdm05_root):
    proc = subprocess.run(
        [sys.executable, '-m', 'fhmm_ros.tools.imitation_demo', '--hdm05', str(hdm05_root),
         '--labels', 'squat1Reps', 'kickLFront1Reps'],
        capture_output=True, text=True, timeout=600)
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert 'Traceback' not in proc.stderr + proc.stdout
    out = proc.stdout
    assert 'human recognised 2/2; robot recognised as commanded 2/2' in out, out
    assert out.count(': imitated') == 2
    # 100 Hz joint_states from the sim: the demo saw an unbroken sequence, and the robot's
    # recognizer received at least as many (its count also holds any sent before the demo's
    # own subscription matched, so it may be higher)
    line = next(x for x in out.splitlines() if x.startswith('joint_states: '))
    published, seen, received = (int(w) for w in line.split() if w.isdigit())
    assert published == seen > 500, line
    assert received >= seen, line
    assert 'exit codes: human recognizer 0, generator 0, sim 0, robot recognizer 0' in out
