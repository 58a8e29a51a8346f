"""Determinism of the node: stepped by service, it publishes what ``ship-sim run`` writes.

A ``ship_sim_node`` process, paused, reset and advanced frame by frame with ``~/step``,
publishes at frame N exactly the float64 pose ``ship-sim run`` wrote for frame N (the
rough-sea run of ``test/rough_sea.py``; ``test/e2e/test_determinism.py`` compares two runs).
Real-time pacing decides how many frames run per wall second, never their content; that is
why the node comparison steps by service (``docs/robustness.md``, "Determinism").
"""
import numpy as np
import pytest
from rough_sea import FRAMES, run_trajectory as _run, SETTINGS

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.ros.frames import base_link_pose  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402


def test_node_stepped_by_service_matches_ship_sim_run_bit_for_bit(tmp_path, rig):
    reference = _run(tmp_path / 'run')
    center_of_mass = load_hull(Config(SETTINGS)).center_of_mass   # base_link = p - R c
    rows = np.loadtxt(tmp_path / 'run' / 'trajectory.csv', delimiter=',', skiprows=1)
    node_settings = dict(SETTINGS, status_period=0.0, hull_rate=0.0, wave_height_rate=0.0,
                         real_time_factor=1.0)
    process = rig.process(node_settings)
    client = rig.client
    poses = {}

    def on_pose(msg: PoseStamped) -> None:
        frame = round((msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec) * 20.0)
        p, q = msg.pose.position, msg.pose.orientation
        poses[frame] = np.array([p.x, p.y, p.z, q.x, q.y, q.z, q.w])
    client.create_subscription(PoseStamped, 'pose', on_pose, STATE_QOS)
    paused = rig.call(client.create_client(SetBool, '/ship_sim/set_paused'),
                      SetBool.Request(data=True), timeout=60.0)
    assert paused.success
    assert rig.call(client.create_client(Trigger, '/ship_sim/reset'), Trigger.Request(),
                    timeout=60.0).success
    step = client.create_client(Trigger, '/ship_sim/step')
    for frame in range(1, FRAMES + 1):
        reply = rig.call(step, Trigger.Request(), timeout=60.0)
        assert reply.success and reply.message.startswith(f'frame {frame},'), reply.message
    rig.spin_until(lambda: FRAMES in poses, 10.0)
    _, errors = process.stop(timeout=20.0)
    assert 'Traceback' not in errors, errors
    assert reference  # the run wrote something
    for frame in (FRAMES // 2, FRAMES):
        if frame not in poses:
            pytest.fail(f'no pose of frame {frame} received (got {sorted(poses)[-5:]})')
        row = rows[frame, 1:8]               # centre of mass x y z, qx qy qz qw, from repr
        origin, orientation = base_link_pose(row[:3], row[3:], center_of_mass)  # REP 105
        expected = np.concatenate([origin, orientation])
        assert poses[frame].tobytes() == expected.tobytes(), (frame, poses[frame], expected)
