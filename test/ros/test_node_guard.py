"""The node never publishes a blown-up state, and logs the cause once.

The blow-up is provoked as in ``test/unit/test_guard.py``: a hull far too light for its volume
(1 kg for the 4.5 m^3 torus) integrated with too few leapfrog sub-steps (2 per frame), so the
energy pumps up until the torus is thrown kilometres high; or a NaN injected through
``restore`` of a poisoned snapshot.  Each ``on_instability`` action (pause, hold, reset) keeps
the published poses finite and below the guard's height limit.
"""
from dataclasses import replace
import math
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
import rclpy.parameter  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.dynamics import guard  # noqa: E402
from ship_sim.dynamics import kernel  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402
from ship_sim.ros.node import ShipSimNode  # noqa: E402
from ship_sim.ros.parameters import parameter_overrides, WARN_PERIOD  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The settings of test/unit/test_guard.py.
CHEAP = {'ocean.grid_size': 64, 'solver.substeps': 20}
BLOW_UP = {'ocean.grid_size': 64, 'ship.mass': 1.0, 'solver.substeps': 2,
           'solver.method': 'leapfrog'}
NODE_FAST = {'status_period': 0.0, 'real_time_factor': 0.0, 'hull_rate': 0.0,
             'wave_height_rate': 0.0}
G = 9.8


def _blow_up_node(context, action):
    config = Config(dict(BLOW_UP, **NODE_FAST, on_instability=action))
    return ShipSimNode(context=context, parameter_overrides=parameter_overrides(config))


def _wait_for_match(node, listener, topic='pose', timeout=30.0):
    """Until DDS has matched the node's publisher and the listener (no callback runs here).

    The node steps only when the executor spins, so waiting here keeps it at frame 0: the
    listener then sees every frame, also when the hull blows up within the first ones.
    """
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if node.count_subscribers(topic) >= 1 and listener.count_publishers(topic) >= 1:
            return
        time.sleep(0.01)
    pytest.fail(f'{topic}: publisher and subscriber did not match within {timeout:g} s')


def _spin(executor, predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not predicate():
        executor.spin_once(timeout_sec=0.01)
    return predicate()


@pytest.mark.parametrize('action', ['pause', 'hold', 'reset'])
def test_node_never_publishes_a_blown_up_state(ros_context, action, capfd):
    node = _blow_up_node(ros_context, action)
    listener = rclpy.create_node('guard_listener', context=ros_context)
    poses = []
    listener.create_subscription(
        PoseStamped, 'pose', lambda msg: poses.append(
            (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, msg.pose.position.x,
             msg.pose.position.y, msg.pose.position.z, msg.pose.orientation.w)), STATE_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    executor.add_node(listener)
    try:
        _wait_for_match(node, listener)
        began = time.monotonic()
        if action == 'reset':   # stamps go back to 0 after each blow-up, again and again
            assert _spin(executor, lambda: node.statistics.instabilities >= 3)
            assert any(b[0] < a[0] for a, b in zip(poses, poses[1:]))
        elif action == 'pause':
            assert _spin(executor, lambda: node.paused)
        else:
            assert _spin(executor, lambda: node.instability is not None)
            assert 'rose to' in node.instability or 'speed' in node.instability
        frame = node.simulation.state.frame
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
        if action != 'reset':                       # held at the last good frame
            assert node.simulation.state.frame == frame
            assert max(p[0] for p in poses) <= frame / 20.0 + 1e-9
        assert len(poses) > 10
        values = np.array(poses)
        assert np.all(np.isfinite(values))
        bounds = guard.limits(guard.hull_size(node.simulation.hull.vertices), G)
        assert np.all(values[:, 3] < bounds.height)
        elapsed = time.monotonic() - began
        instabilities = node.statistics.instabilities
    finally:
        for item in (listener, node):
            executor.remove_node(item)
            item.destroy_node()
        executor.shutdown()
    logged = [line for line in capfd.readouterr().err.splitlines()
              if f"on_instability = '{action}'" in line]
    if action == 'reset':
        # 'reset' meets the blow-up again and again: the cause is logged once per WARN_PERIOD
        # (a loaded machine may need more than one period for the test), never once per event.
        assert 1 <= len(logged) <= 1 + int(elapsed / WARN_PERIOD), (elapsed, logged)
        assert len(logged) < instabilities, (instabilities, logged)
    else:
        assert len(logged) == 1, logged    # one blow-up, one line


def test_a_live_parameter_change_that_blows_up_is_caught(ros_context):
    """The light torus is fine at 20 sub-steps; ``solver.substeps: 1`` set live blows it up."""
    config = Config(dict(CHEAP, **NODE_FAST, **{'ship.mass': 1.0, 'on_instability': 'pause'}))
    node = ShipSimNode(context=ros_context, parameter_overrides=parameter_overrides(config))
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        assert _spin(executor, lambda: node.simulation.state.frame >= 100)
        assert not node.paused
        assert node.set_parameters([rclpy.parameter.Parameter('solver.substeps', value=1)]
                                   )[0].successful
        assert _spin(executor, lambda: node.paused, 120.0)
        held = node.simulation.state
        assert guard.check(held, node.simulation._limits) is None    # the last good frame
        assert np.all(np.isfinite(held.position))
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()


def test_node_refuses_a_poisoned_snapshot_without_publishing_it(ros_context):
    config = Config(dict(CHEAP, **NODE_FAST, on_instability='hold'))
    node = ShipSimNode(context=ros_context, parameter_overrides=parameter_overrides(config))
    listener = rclpy.create_node('guard_listener', context=ros_context)
    poses = []
    listener.create_subscription(PoseStamped, 'pose', lambda msg: poses.append(
        (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, msg.pose.position.x)),
        STATE_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    executor.add_node(listener)
    try:
        assert _spin(executor, lambda: len(poses) >= 20)
        node.paused = True
        snapshot = node.simulation.snapshot()
        poisoned = replace(snapshot, state=snapshot.state.copy())
        poisoned.state[kernel.S_POS] = math.inf
        node.simulation.restore(poisoned)
        node.paused = False
        assert _spin(executor, lambda: node.instability is not None)
        assert 'non-finite' in node.instability
        held = node.simulation.state
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
        assert node.simulation.state.frame == held.frame     # held, not stepped
        assert max(stamp for stamp, _ in poses) <= held.time + 1e-9
        assert all(math.isfinite(x) for _, x in poses)
    finally:
        for item in (listener, node):
            executor.remove_node(item)
            item.destroy_node()
        executor.shutdown()


def test_node_process_logs_the_cause_once_and_keeps_running(ros_domain):
    env = dict(os.environ, ROS_DOMAIN_ID=str(ros_domain),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    args = [sys.executable, '-m', 'ship_sim.ros.node', '--ros-args']
    for key, value in dict(BLOW_UP, **NODE_FAST, on_instability='hold').items():
        args += ['-p', f'{key}:={value}']
    process = subprocess.Popen(args, env=env, cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    try:
        lines = []
        end = time.monotonic() + 90.0
        while time.monotonic() < end:
            line = process.stdout.readline()
            if not line:
                break
            lines.append(line)
            if 'unstable' in line:
                break
        time.sleep(3.0)                            # held: it must not log again
        assert process.poll() is None, ''.join(lines)   # still running
    finally:
        process.terminate()
        try:
            output, _ = process.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            output, _ = process.communicate()
    text = ''.join(lines) + output
    assert 'Traceback' not in text, text
    unstable = [line for line in text.splitlines() if 'unstable' in line]
    assert len(unstable) == 1, text
    assert "on_instability = 'hold'" in unstable[0] and 'not published' in unstable[0]
