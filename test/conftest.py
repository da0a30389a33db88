"""Test-wide set-up: isolate ROS traffic of this run and locate the shared data."""
import atexit
import os
import pathlib
import shutil
import tempfile

import pytest

# One DDS domain per test run, discovery limited to this host, so parallel runs never meet.
os.environ.setdefault('ROS_DOMAIN_ID', str(1 + os.getpid() % 200))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
# MuJoCo picks its OpenGL platform when first imported: headless EGL for every test.
os.environ.setdefault('MUJOCO_GL', 'egl')
# The generator's trajectory cache (fhmm_ros.library.cache) of this run: never the user's ~/.ros.
os.environ['FHMM_ROS_CACHE_DIR'] = tempfile.mkdtemp(prefix='fhmm_ros_test_cache_')
atexit.register(shutil.rmtree, os.environ['FHMM_ROS_CACHE_DIR'], ignore_errors=True)
if 'VIRTUAL_ENV' in os.environ:
    os.environ.setdefault('AMENT_PREFIX_PATH', os.environ['VIRTUAL_ENV'])

REPO = pathlib.Path(__file__).resolve().parents[1]


def _find_hdm05():
    """Locate HDM05: $FHMM_HDM05, else a `shared/data/hdm05` beside the checkout or above it."""
    if os.environ.get('FHMM_HDM05'):
        return pathlib.Path(os.environ['FHMM_HDM05'])
    candidates = [parent / 'shared' / 'data' / 'hdm05' for parent in REPO.parents]
    candidates.append(pathlib.Path('/work/shared/data/hdm05'))  # this machine's shared folder
    return next((c for c in candidates if (c / 'asf').is_dir()), candidates[0])


HDM05 = _find_hdm05()


@pytest.fixture(scope='session')
def hdm05_root():
    """Return the HDM05 subset in ../shared; skip the test when it is absent."""
    if not (HDM05 / 'asf').is_dir():
        pytest.skip(f'HDM05 data not found at {HDM05} (set FHMM_HDM05 to its folder)')
    return HDM05


def _copy_source(dst):
    """Copy the package sources (not .venv, build products or caches) to dst."""
    import shutil
    ignore = shutil.ignore_patterns('.venv', '.git', 'build', 'install', 'log', '__pycache__',
                                    '*.egg-info', '.pytest_cache', '.hypothesis', 'out')
    shutil.copytree(REPO, dst, ignore=ignore)


@pytest.fixture(scope='session')
def colcon_install(tmp_path_factory):
    """Build the package with `colcon build` in a temporary workspace; return its install dir."""
    import shutil
    import subprocess
    if shutil.which('colcon') is None:
        pytest.skip('colcon is not installed in this environment')
    ws = tmp_path_factory.mktemp('colcon_ws')
    _copy_source(ws / 'src' / 'fhmm_ros')
    proc = subprocess.run(['colcon', 'build', '--event-handlers', 'console_direct-'],
                          cwd=ws, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f'colcon build failed:\n{proc.stdout}\n{proc.stderr}'
    return ws / 'install'
