"""launch/ship_sim.launch.py: started with ``launch`` where launch_ros and an installed ship_sim
exist (a colcon workspace), skipped cleanly elsewhere (the ros-jazzy-* wheels have no launch).

The launch file runs in its own process (a LaunchService), on an isolated domain; a client
here waits for the namespaced pose, then Ctrl-C must stop everything cleanly.
"""
import pathlib
import signal
import sys
import textwrap

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402


ROOT = pathlib.Path(__file__).resolve().parents[2]
LAUNCH_FILE = ROOT / 'launch' / 'ship_sim.launch.py'


def _require_launch():
    pytest.importorskip('launch_ros')
    # The repo's launch/ folder is importable as a namespace package: ask for the real one.
    launch = pytest.importorskip('launch')
    if not hasattr(launch, 'LaunchService'):
        pytest.skip('the launch package is not installed')
    packages = pytest.importorskip('ament_index_python.packages')
    try:
        packages.get_package_share_directory('ship_sim')
    except packages.PackageNotFoundError:
        pytest.skip('ship_sim is not installed in an ament workspace (colcon build)')


def test_launch_file_starts_a_namespaced_node(rig):
    _require_launch()
    script = textwrap.dedent(f'''
        import sys
        from launch import LaunchDescription, LaunchService
        from launch.actions import IncludeLaunchDescription
        from launch.launch_description_sources import PythonLaunchDescriptionSource
        arguments = {{'namespace': 'launched', 'params_files': 'torus.yaml,sea_flat.yaml',
                      'use_sim_time': 'true'}}
        service = LaunchService()
        service.include_launch_description(LaunchDescription([IncludeLaunchDescription(
            PythonLaunchDescriptionSource({str(LAUNCH_FILE)!r}),
            launch_arguments=arguments.items())]))
        sys.exit(service.run())
    ''')
    process = rig.run([sys.executable, '-c', script])
    poses = []
    rig.client.create_subscription(PoseStamped, '/launched/pose', poses.append, STATE_QOS)
    rig.spin_until(lambda: poses or not process.running(), 600.0)
    assert poses, 'no pose on /launched/pose'
    assert poses[-1].header.frame_id == 'odom'
    returncode, output = process.stop(signal.SIGINT, timeout=30.0)
    assert returncode == 0, output
