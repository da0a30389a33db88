"""Install fhmm_ros as an ament_python package (colcon) or a plain pip package."""
from glob import glob
import os

from setuptools import find_packages, setup

PACKAGE = 'fhmm_ros'


def _files(pattern):
    """Files matching a glob, relative to this folder, skipping directories."""
    return [p for p in glob(pattern, recursive=True) if os.path.isfile(p)]


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'bench']),
    package_data={PACKAGE: ['data/*.yaml', 'models/default/*', 'robots/robotis_op3/*',
                            'robots/robotis_op3/assets/*',
                            'robots/robotis_op3/assets/simplified_convex/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', _files('config/*.yaml')),
        ('share/' + PACKAGE + '/launch', _files('launch/*.py')),
        ('share/' + PACKAGE + '/msg_examples', _files('msg_examples/*.yaml')),
    ],
    install_requires=['setuptools', 'numpy', 'scipy', 'pyyaml'],
    zip_safe=True,
    maintainer='fhmm_ros maintainers',
    maintainer_email='maintainers@fhmm-ros.example.org',
    description='Factorial HMMs for robot imitation of human motion (ROS 2 Jazzy).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'demo = fhmm_ros.tools.demo:main',
            'train = fhmm_ros.tools.train:main',
            'classify = fhmm_ros.tools.classify:main',
            'recognizer = fhmm_ros.nodes.recognizer:main',
            'generator = fhmm_ros.nodes.generator:main',
            'sim = fhmm_ros.nodes.sim:main',
            'ros_demo = fhmm_ros.tools.ros_demo:main',
            'imitation_demo = fhmm_ros.tools.imitation_demo:main',
            'mocap2bag = fhmm_ros.tools.mocap2bag:main',
            'replay = fhmm_ros.tools.replay:main',
            'evaluate = fhmm_ros.tools.evaluate:main',
            'adapt = fhmm_ros.tools.adapt:main',
            'evaluate_hybrid = fhmm_ros.tools.evaluate_hybrid:main',
            'render = fhmm_ros.tools.render:main',
            'retarget_check = fhmm_ros.tools.retarget_check:main',
            'evaluate_generation = fhmm_ros.tools.evaluate_generation:main',
            'evaluate_lopo = fhmm_ros.tools.evaluate_lopo:main',
            'evaluate_library = fhmm_ros.tools.evaluate_library:main',
        ],
    },
)
