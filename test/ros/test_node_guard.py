"""The node never publishes a blown-up state, and logs the cause once.

The blow-up is provoked as in ``test/unit/test_guard.py``: a hull far too light for its volume
(1 kg for the 4.5 m^3 torus) integrated with too few leapfrog sub-steps (2 per frame), so the
energy pumps up until the torus is thrown kilometres high; or a NaN injected through
``restore`` of a poisoned snapshot.  Each ``on_instability`` action (pause, hold, reset) keeps
the published poses finite and below the guard's height limit.
"""
from dataclasses import replace
import math
import time

import numpy as np
import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import rclpy  # noqa: E402
import rclpy.parameter  # noqa: E402

from ship_sim.dynamics import guard  # noqa: E402
from ship_sim.dynamics import kernel  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402
from ship_sim.ros.parameters import WARN_PERIOD  # noqa: E402

# The settings of test/unit/test_guard.py.
CHEAP = {'ocean.grid_size': 64, 'solver.substeps': 20}
BLOW_UP = {'ocean.grid_size': 64, 'ship.mass': 1.0, 'solver.substeps': 2,
           'solver.method': 'leapfrog', 'control.mode': 'force'}
NODE_FAST = {'status_period': 0.0, 'real_time_factor': 0.0, 'hull_rate': 0.0,
             'wave_height_rate': 0.0}
G = 9.8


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


@pytest.mark.parametrize('action', ['pause', 'hold', 'reset'])
def test_node_never_publishes_a_blown_up_state(rig, action, capfd):
    node = rig.node(BLOW_UP, NODE_FAST, {'on_instability': action})
    listener = rig.client
    poses = []
    listener.create_subscription(
        PoseStamped, 'pose', lambda msg: poses.append(
            (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, msg.pose.position.x,
             msg.pose.position.y, msg.pose.position.z, msg.pose.orientation.w)), STATE_QOS)
    _wait_for_match(node, listener)
    began = time.monotonic()
    if action == 'reset':   # stamps go back to 0 after each blow-up, again and again
        assert rig.spin_until(lambda: node.statistics.instabilities >= 3)
        assert any(b[0] < a[0] for a, b in zip(poses, poses[1:]))
    elif action == 'pause':
        assert rig.spin_until(lambda: node.paused)
    else:
        assert rig.spin_until(lambda: node.instability is not None)
        assert 'rose to' in node.instability or 'speed' in node.instability
    frame = node.simulation.state.frame
    rig.spin_for(1.0)
    if action != 'reset':                       # held at the last good frame
        assert node.simulation.state.frame == frame
        assert max(p[0] for p in poses) <= frame / 20.0 + 1e-9
    assert len(poses) > 10
    values = np.array(poses)
    assert np.all(np.isfinite(values))
    bounds = guard.limits(guard.hull_size(node.simulation.hull.vertices), G)
    assert np.all(values[:, 3] < bounds.height)
    err = []

    def logged_lines() -> list:
        err.extend(capfd.readouterr().err.splitlines())
        return [line for line in err if f"on_instability = '{action}'" in line]
    if action == 'reset':
        # a loaded machine may space the first blow-ups more than WARN_PERIOD apart (each is
        # then rightly logged): wait until one comes within the throttle's period
        rig.spin_until(lambda: node.statistics.instabilities > len(logged_lines()), 180.0)
    elapsed = time.monotonic() - began
    instabilities = node.statistics.instabilities
    logged = logged_lines()
    if action == 'reset':
        # 'reset' meets the blow-up again and again: the cause is logged once per WARN_PERIOD
        # (a loaded machine may need more than one period for the test), never once per event.
        assert 1 <= len(logged) <= 1 + int(elapsed / WARN_PERIOD), (elapsed, logged)
        assert len(logged) < instabilities, (instabilities, logged)
    else:
        assert len(logged) == 1, logged    # one blow-up, one line


def test_a_live_parameter_change_that_blows_up_is_caught(rig):
    """The light torus is fine at 20 sub-steps; ``solver.substeps: 1`` set live blows it up."""
    node = rig.node(CHEAP, NODE_FAST, {'ship.mass': 1.0, 'on_instability': 'pause'})
    assert rig.spin_until(lambda: node.simulation.state.frame >= 100)
    assert not node.paused
    assert node.set_parameters([rclpy.parameter.Parameter('solver.substeps', value=1)]
                               )[0].successful
    assert rig.spin_until(lambda: node.paused, 120.0)
    held = node.simulation.state
    assert guard.check(held, node.simulation._limits) is None    # the last good frame
    assert np.all(np.isfinite(held.position))


def test_node_refuses_a_poisoned_snapshot_without_publishing_it(rig):
    node = rig.node(CHEAP, NODE_FAST, {'on_instability': 'hold'})
    listener = rig.client
    poses = []
    listener.create_subscription(PoseStamped, 'pose', lambda msg: poses.append(
        (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, msg.pose.position.x)),
        STATE_QOS)
    assert rig.spin_until(lambda: len(poses) >= 20)
    node.paused = True
    snapshot = node.simulation.snapshot()
    poisoned = replace(snapshot, state=snapshot.state.copy())
    poisoned.state[kernel.S_POS] = math.inf
    node.simulation.restore(poisoned)
    node.paused = False
    assert rig.spin_until(lambda: node.instability is not None)
    assert 'non-finite' in node.instability
    held = node.simulation.state
    rig.spin_for(0.5)
    assert node.simulation.state.frame == held.frame     # held, not stepped
    assert max(stamp for stamp, _ in poses) <= held.time + 1e-9
    assert all(math.isfinite(x) for _, x in poses)


def test_node_process_logs_the_cause_once_and_keeps_running(rig):
    process = rig.process(dict(BLOW_UP, **NODE_FAST, on_instability='hold'))
    # generous: start-up compiles the kernel when its cache is stale (minutes when loaded)
    rig.spin_until(lambda: 'unstable' in process.output() or not process.running(), 600.0)
    rig.spin_for(3.0)                              # held: it must not log again
    assert process.running(), process.output()     # still running
    _, text = process.stop(timeout=20.0)
    assert 'Traceback' not in text, text
    unstable = [line for line in text.splitlines() if 'unstable' in line]
    assert len(unstable) == 1, text
    assert "on_instability = 'hold'" in unstable[0] and 'not published' in unstable[0]
