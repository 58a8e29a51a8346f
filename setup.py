"""ament_python package setup for ship_sim (colcon in a ROS install, or pip in a venv)."""
from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'ship_sim'

# ROS 2 itself comes from the ROS install (colcon) or, in a plain venv, from the `ros`
# extra (the ros-jazzy-* wheels): never a hard requirement, or colcon users get a second ROS.
ros_wheels = [
    'ros-jazzy-rclpy[fastrtps]',
    'ros-jazzy-std-msgs',
    'ros-jazzy-std-srvs',
    'ros-jazzy-geometry-msgs',
    'ros-jazzy-nav-msgs',
    'ros-jazzy-sensor-msgs',
    'ros-jazzy-visualization-msgs',
    'ros-jazzy-diagnostic-msgs',
    'ros-jazzy-rosgraph-msgs',
    'ros-jazzy-domain-coordinator',
]

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    # the builtin hulls' seakeeping databases (ship-sim seakeeping --prepare)
    package_data={'ship_sim.seakeeping': ['data/*.nc']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        (os.path.join('share', package_name, 'config'),
         glob('config/*.yaml') + glob('config/*.rviz')),
        (os.path.join('share', package_name, 'launch'), glob('launch/*.launch.py')),
    ],
    python_requires='>=3.10',
    install_requires=[
        'setuptools',
        'numpy>=1.24',
        'scipy>=1.10',
        'trimesh>=4.0',
        'networkx>=3.0',  # trimesh.repair.fix_winding (inconsistently wound meshes)
        'numba>=0.59',
        'pyyaml>=6.0',
        'matplotlib>=3.7',
        'tqdm>=4.60',
        'rosbags>=0.10',
        'pymap3d>=3.0',  # the simulated GNSS: world ENU -> WGS-84 geodetic (enu2geodetic)
        # the builtin hulls' shipped hydrodynamic databases (hydrodynamics.model linear):
        # Capytaine's xarray datasets in NetCDF files, read without Capytaine
        'xarray>=2023.1',
        'h5netcdf>=1.3',
        'h5py>=3.8',
    ],
    extras_require={
        'ros': ros_wheels,
        'export': ['usd-core>=24.0', 'imageio>=2.30', 'imageio-ffmpeg>=0.4', 'pygltflib>=1.16'],
        'viewer': ['rerun-sdk>=0.46'],   # ship-sim run --rerun, rerun_path: .rrd recordings
        # ship-sim seakeeping --prepare: Capytaine's BEM solver
        'seakeeping': ['capytaine>=3.0'],
        'test': [
            'pytest>=7.0',
            'pytest-timeout>=2.1',
            'hypothesis>=6.0',
            'flake8>=7.0',
            'flake8-import-order>=0.18',
            'flake8-quotes>=3.3',
            'mcap>=1.1',
            'mcap-ros2-support>=0.5',
            'wavespectra>=4.0',
        ],
    },
    zip_safe=True,
    maintainer='ship_sim developers',
    maintainer_email='ship-sim@example.com',
    description='Rigid ships floating on a Tessendorf FFT ocean: ROS 2 node, CLI and library.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ship-sim = ship_sim.cli.main:main',
            'ship_sim_node = ship_sim.ros.node:main',
            'ship_sim_lifecycle_node = ship_sim.ros.lifecycle:main',
        ],
    },
)
