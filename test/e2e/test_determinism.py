"""Determinism: same parameters + seed -> bit-identical trajectories.

* two ``ship-sim run`` processes write byte-identical ``trajectory.csv`` files (floats are
  written with ``repr``, which round-trips float64 exactly), and another seed gives another
  trajectory (so the comparison can fail);
* a ``ship_sim_node`` process, paused, reset and advanced frame by frame with ``~/step``,
  publishes at frame N exactly the float64 pose ``ship-sim run`` wrote for frame N.

Real-time pacing decides how many frames run per wall second, never their content; that is
why the node comparison steps by service (README "Robustness, determinism and fleets").
"""
import os
import pathlib
import subprocess
import sys
import time

from geometry_msgs.msg import PoseStamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_srvs.srv import SetBool, Trigger

from ship_sim.ros.node import STATE_QOS

ROOT = pathlib.Path(__file__).resolve().parents[2]
# A rough sea (waves really move the hull), clipped forces and composition6: every code path
# whose floating-point order could differ between processes is exercised.
SETTINGS = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
            'ocean.significant_wave_height': 2.0, 'ocean.seed': 7, 'solver.substeps': 20,
            'solver.method': 'composition6', 'hydrostatics.method': 'clipped',
            'ship.initial_angular_velocity': [0.1, -0.2, 0.05]}
FRAMES = 60


def _run(out: pathlib.Path, **extra) -> bytes:
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES),
               '--quiet', '--out', str(out)]
    for key, value in dict(SETTINGS, **extra).items():
        command += ['--set', f'{key}={value}']
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return (out / 'trajectory.csv').read_bytes()


def test_two_processes_write_identical_trajectories(tmp_path):
    first = _run(tmp_path / 'a')
    second = _run(tmp_path / 'b')
    assert first == second
    rows = np.loadtxt(tmp_path / 'a' / 'trajectory.csv', delimiter=',', skiprows=1)
    assert len(rows) == FRAMES + 1 and np.ptp(rows[:, 3]) > 0.05   # the hull really moved
    other = _run(tmp_path / 'c', **{'ocean.seed': 8})
    assert other != first


def test_node_stepped_by_service_matches_ship_sim_run_bit_for_bit(
        tmp_path, ros_context, ros_domain):
    reference = _run(tmp_path / 'run')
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
        expected = rows[frame, 1:8]                 # x y z qx qy qz qw, float64 from repr
        assert poses[frame].tobytes() == expected.tobytes(), (frame, poses[frame], expected)
