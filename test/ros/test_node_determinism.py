"""Determinism of the node: stepped by service, it publishes what ``ship-sim run`` writes.

A ``ship_sim_node`` process, paused, reset and advanced frame by frame with ``~/step``,
publishes at frame N exactly the float64 pose ``ship-sim run`` wrote for frame N (with the
settings of ``test/e2e/test_determinism.py``, where two runs are compared with each other).
Real-time pacing decides how many frames run per wall second, never their content; that is
why the node comparison steps by service (``docs/robustness.md``, "Determinism").
"""
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.ros.frames import base_link_pose  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The settings of test/e2e/test_determinism.py: a rough sea (waves really move the hull),
# clipped forces and composition6, so every code path whose floating-point order could differ
# between processes is exercised.
SETTINGS = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
            'ocean.significant_wave_height': 2.0, 'ocean.seed': 7, 'solver.substeps': 20,
            'solver.method': 'composition6', 'hydrostatics.method': 'clipped',
            'ship.initial_angular_velocity': [0.1, -0.2, 0.05]}
FRAMES = 60


def _run(out: pathlib.Path) -> bytes:
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES),
               '--quiet', '--out', str(out)]
    for key, value in SETTINGS.items():
        command += ['--set', f'{key}={value}']
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return (out / 'trajectory.csv').read_bytes()


def test_node_stepped_by_service_matches_ship_sim_run_bit_for_bit(
        tmp_path, ros_context, ros_domain):
    reference = _run(tmp_path / 'run')
    center_of_mass = load_hull(Config(SETTINGS)).center_of_mass   # base_link = p - R c
    rows = np.loadtxt(tmp_path / 'run' / 'trajectory.csv', delimiter=',', skiprows=1)
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_domain),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    command = [sys.executable, '-m', 'ship_sim.ros.node', '--ros-args']
    node_settings = dict(SETTINGS, status_period=0.0, hull_rate=0.0, wave_height_rate=0.0,
                         real_time_factor=1.0)
    for key, value in node_settings.items():
        command += ['-p', f'{key}:={value}']
    process = subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
    client = rclpy.create_node('determinism_client', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(client)
    poses = {}

    def on_pose(msg: PoseStamped) -> None:
        frame = round((msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec) * 20.0)
        p, q = msg.pose.position, msg.pose.orientation
        poses[frame] = np.array([p.x, p.y, p.z, q.x, q.y, q.z, q.w])
    client.create_subscription(PoseStamped, 'pose', on_pose, STATE_QOS)

    def call(client_, request, timeout=60.0):
        assert client_.wait_for_service(timeout_sec=timeout), 'node did not come up'
        future = client_.call_async(request)
        end = time.monotonic() + timeout
        while not future.done() and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
        assert future.done()
        return future.result()
    try:
        paused = call(client.create_client(SetBool, '/ship_sim/set_paused'),
                      SetBool.Request(data=True))
        assert paused.success
        assert call(client.create_client(Trigger, '/ship_sim/reset'), Trigger.Request()).success
        step = client.create_client(Trigger, '/ship_sim/step')
        for frame in range(1, FRAMES + 1):
            reply = call(step, Trigger.Request())
            assert reply.success and reply.message.startswith(f'frame {frame},'), reply.message
        end = time.monotonic() + 10.0
        while FRAMES not in poses and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
    finally:
        client.destroy_node()
        executor.shutdown()
        process.terminate()
        try:
            _, errors = process.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            _, errors = process.communicate()
    assert 'Traceback' not in errors, errors
    assert reference  # the run wrote something
    for frame in (FRAMES // 2, FRAMES):
        if frame not in poses:
            pytest.fail(f'no pose of frame {frame} received (got {sorted(poses)[-5:]})')
        row = rows[frame, 1:8]               # centre of mass x y z, qx qy qz qw, from repr
        origin, orientation = base_link_pose(row[:3], row[3:], center_of_mass)  # REP 105
        expected = np.concatenate([origin, orientation])
        assert poses[frame].tobytes() == expected.tobytes(), (frame, poses[frame], expected)
