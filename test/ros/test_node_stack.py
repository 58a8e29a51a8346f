"""What a stack integrator meets: the warm-up before the timer, ``/diagnostics`` on its own
period, the stamped twist (over DDS and in the bag of ``ship-sim run``), and parameter sets of
undeclared names refused with those names over the parameter services.
"""
import glob
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402, I100
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped  # noqa: E402
from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType  # noqa: E402
from rcl_interfaces.srv import SetParameters, SetParametersAtomically  # noqa: E402
import rclpy  # noqa: E402

from ship_sim.dynamics.simulation import Simulation  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
FAST = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 32, 'solver.substeps': 10,
        'status_period': 0.0, 'real_time_factor': 0.0, 'hull_rate': 0.0,
        'wave_height_rate': 0.0}


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


# ------------------------------------------------------------------------------ warm-up
class SlowFirstFrame(Simulation):
    """A Simulation whose first step costs a second, as the kernel's cold compile does."""

    steps = 0

    def step(self, frames=1):
        SlowFirstFrame.steps += 1
        if SlowFirstFrame.steps == 1:
            time.sleep(1.0)
        return super().step(frames)


def test_the_first_frame_is_paid_before_the_timer_and_never_a_lag_event(rig, capfd):
    SlowFirstFrame.steps = 0
    node = rig.node(FAST, {'real_time_factor': 1.0}, simulation_factory=SlowFirstFrame)
    assert SlowFirstFrame.steps == 1                 # stepped once while constructing...
    fresh = Simulation(node.config)
    assert node.simulation.state.frame == 0          # ... and undone, bit for bit
    for name in ('position', 'orientation', 'velocity', 'angular_velocity', 'force'):
        assert np.array_equal(getattr(node.simulation.state, name),
                              getattr(fresh.state, name)), name
    assert node.statistics.frames == 0 and node.statistics.frame_cost == 0.0
    assert rig.spin_until(lambda: node.simulation.state.frame >= 10, 60.0)
    assert node.statistics.lag_events == 0
    assert node.statistics.frame_cost < 0.5
    lines = capfd.readouterr().err.splitlines()
    started = [line for line in lines if 'started in' in line]
    assert len(started) == 1 and 'first frame' in started[0], lines
    assert float(started[0].split('of which ')[1].split(' s')[0]) >= 1.0
    assert not any('cannot keep pace' in line for line in lines)


def test_the_warm_up_changes_no_trajectory(rig):
    node = rig.node(FAST)
    rig.executor.remove_node(node)                       # step by hand, no timer
    offline = Simulation(node.config)
    for _ in range(5):
        node.stepper.step()
        offline.step(1)
    assert np.array_equal(node.simulation.state.position, offline.state.position)
    assert np.array_equal(node.simulation.state.orientation, offline.state.orientation)
    rig.executor.add_node(node)


# ------------------------------------------------------------------------------ diagnostics
def _diagnostics(rig, values, wait):
    received = []
    subscription = rig.client.create_subscription(DiagnosticArray, '/diagnostics',
                                                  received.append, STATE_QOS)
    node = rig.node(FAST, values)
    rig.spin_for(wait)
    rig.client.destroy_subscription(subscription)
    return node, received


def test_diagnostics_have_their_own_period(rig, capfd):
    node, received = _diagnostics(rig, {'status_period': 0.0, 'diagnostics_period': 0.2}, 2.0)
    assert len(received) >= 3, len(received)         # status_period 0 no longer silences them
    # the simulation's status, and with actuators (the default auto mode) theirs
    assert {st.name for msg in received for st in msg.status} == {'/ship_sim: simulation'} | (
        set() if node.simulation.vessel is None else {'/ship_sim: actuators'})
    assert not any(' rtf = ' in line for line in capfd.readouterr().err.splitlines())
    assert node.set_parameters([rclpy.parameter.Parameter(
        'diagnostics_period', value=0.0)])[0].successful
    count = len(received)
    rig.spin_for(1.0)
    assert len(received) == count                    # 0 = none


def test_status_lines_without_diagnostics(rig, capfd):
    _, received = _diagnostics(rig, {'status_period': 0.2, 'diagnostics_period': 0.0}, 1.5)
    assert received == []
    assert sum(' rtf = ' in line for line in capfd.readouterr().err.splitlines()) >= 2


# ------------------------------------------------------------------------------ twist_stamped
def test_twist_stamped_is_the_body_twist_stamped_like_the_pose(rig):
    poses, twists, stamped = {}, [], []
    rig.client.create_subscription(
        PoseStamped, '/pose', lambda m: poses.setdefault(seconds(m.header.stamp), m), STATE_QOS)
    rig.client.create_subscription(Twist, '/twist', twists.append, STATE_QOS)
    rig.client.create_subscription(TwistStamped, '/twist_stamped', stamped.append, STATE_QOS)
    rig.node(FAST, {'child_frame_id': 'hull_link', 'real_time_factor': 1.0})
    assert rig.spin_until(lambda: len(stamped) >= 5 and len(twists) >= 5, 60.0)
    by_stamp = {}
    for message in stamped:
        assert message.header.frame_id == 'hull_link'
        assert seconds(message.header.stamp) in poses   # each one stamped like a pose
        by_stamp[seconds(message.header.stamp)] = message.twist
    # the same numbers as the unstamped twist, in publication order
    for twist, message in zip(twists, stamped):
        for part in ('linear', 'angular'):
            ours, theirs = getattr(message.twist, part), getattr(twist, part)
            assert (ours.x, ours.y, ours.z) == (theirs.x, theirs.y, theirs.z)
    assert any(abs(t.linear.z) > 0.0 for t in by_stamp.values())


def test_ship_sim_run_records_twist_stamped(tmp_path):
    from mcap_ros2.reader import read_ros2_messages
    frames = 10
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(frames),
               '--out', str(tmp_path), '--quiet', '--set', 'ocean.grid_size=32',
               '--set', 'solver.substeps=10', '--set', 'child_frame_id=hull_link']
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    files = glob.glob(str(tmp_path / 'bag' / '*.mcap'))
    assert len(files) == 1
    messages = {}
    for message in read_ros2_messages(files[0]):
        if message.channel.topic in ('/twist', '/twist_stamped', '/pose'):
            messages.setdefault(message.channel.topic, []).append(message)
    stamped, twists, poses = messages['/twist_stamped'], messages['/twist'], messages['/pose']
    assert len(stamped) == len(twists) == len(poses) == frames + 1
    for ours, twist, pose in zip(stamped, twists, poses):
        assert ours.schema.name == 'geometry_msgs/msg/TwistStamped'
        assert ours.ros_msg.header.frame_id == 'hull_link'
        mine, theirs = ours.ros_msg.header.stamp, pose.ros_msg.header.stamp
        assert (mine.sec, mine.nanosec) == (theirs.sec, theirs.nanosec)
        assert ours.log_time_ns == pose.log_time_ns
        assert ours.ros_msg.twist.linear.z == twist.ros_msg.linear.z
        assert ours.ros_msg.twist.angular.x == twist.ros_msg.angular.x


# ------------------------------------------------------------------------------ parameters
def _call(rig, kind, name, request):
    return rig.call(rig.client.create_client(kind, name), request)


def test_undeclared_parameters_are_refused_with_their_names(rig):
    node = rig.node(FAST)
    unknown = ParameterMsg(name='foo.bar')
    unknown.value.type = ParameterType.PARAMETER_DOUBLE
    unknown.value.double_value = 1.0
    known = ParameterMsg(name='damping.angular')
    known.value.type = ParameterType.PARAMETER_DOUBLE
    known.value.double_value = 0.01

    response = _call(rig, SetParameters, '/ship_sim/set_parameters',
                     SetParameters.Request(parameters=[unknown]))
    result = response.results[0]
    assert not result.successful
    assert "undeclared parameter(s): ['foo.bar']" in result.reason, result.reason

    response = _call(rig, SetParametersAtomically,
                     '/ship_sim/set_parameters_atomically',
                     SetParametersAtomically.Request(parameters=[known, unknown]))
    assert not response.result.successful
    assert "['foo.bar']" in response.result.reason, response.result.reason
    assert node.config['damping.angular'] == 0.0       # nothing of the refused set applied
    assert node.statistics.rejected_parameters == 2
