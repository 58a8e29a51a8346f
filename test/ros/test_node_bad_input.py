"""Bad input to the live node: one sentence, counted, never a traceback or a lost simulation.

* parameter sets (hypothesis over names and values): refused with one sentence or accepted
  exactly when :class:`Config` accepts them, counted, and the node keeps stepping;
* target messages (hypothesis over every field, NaN/Inf/1e300, zero or non-unit quaternions,
  wrong frame ids) through the subscription callbacks: refused exactly when the validation of
  :mod:`ship_sim.ros.telemetry` refuses them (``test/unit/test_bad_input.py`` checks that
  validation against the contract), counted; a flood of bad messages over DDS is counted and
  warned about throttled;
* a bad configuration given to the ``ship_sim_node`` process: exit 2, one ``error:`` line.
"""
import math
import pathlib
import subprocess
import sys
import time

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped  # noqa: E402, I100
from hypothesis import given, HealthCheck, settings, strategies as st  # noqa: E402
import numpy as np  # noqa: E402
from rclpy.exceptions import ParameterNotDeclaredException  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from ship_sim.config import PARAMETERS  # noqa: E402
from ship_sim.errors import ParameterError  # noqa: E402
from ship_sim.ros import telemetry  # noqa: E402
from ship_sim.ros.interfaces import TARGET_QOS  # noqa: E402
from ship_sim.ros.parameters import WARN_PERIOD  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]

FAST_NODE = {'ocean.grid_size': 16, 'solver.substeps': 5, 'status_period': 0.0,
             'real_time_factor': 0.0, 'hull_rate': 0.0, 'wave_height_rate': 0.0,
             'publish_rate': 0.0}
LIVE = [spec for spec in PARAMETERS if not spec.read_only]
NASTY = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 0.0, -1.0, 1e-320, 3,
                     True, '', 'x', '1.0', [], [math.nan] * 3, [1.0, 2.0], [1.0] * 3,
                     [1e300] * 3, ['a'] * 3]),
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
    st.text(max_size=8), st.lists(st.floats(allow_nan=True), max_size=4))


@pytest.fixture
def node_rig(rig):
    return rig.node(FAST_NODE), rig.executor


def _spin_frames(node, executor, frames=3, timeout=20.0) -> None:
    start = node.simulation.state.frame
    end = time.monotonic() + timeout
    while node.simulation.state.frame < start + frames and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)
    assert node.simulation.state.frame >= start + frames, 'the node stopped stepping'


def _ros_parameter(name, value):
    try:
        return Parameter(name, value=value)
    except (TypeError, ValueError):       # rclpy itself cannot represent it (mixed list)
        return None


def test_node_parameter_sets_refused_or_applied_like_config(node_rig, capfd):
    node, executor = node_rig
    started = time.monotonic()

    @settings(max_examples=150, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(spec=st.sampled_from(LIVE), value=NASTY)
    def check(spec, value):
        parameter = _ros_parameter(spec.name, value)
        if parameter is None:
            return
        before = node.config
        try:
            expected = before.replace({spec.name: parameter.value if not hasattr(
                parameter.value, 'tolist') else parameter.value.tolist()})
        except (ParameterError, TypeError):
            expected = None
        refused = node.statistics.rejected_parameters
        result = node.set_parameters([parameter])[0]
        assert node.statistics.rejected_parameters == refused + (1 if expected is None else 0)
        if expected is None:
            assert not result.successful, (spec.name, value)
            assert result.reason and '\n' not in result.reason, result.reason
            assert node.config is before and node.simulation.config == before
        else:
            assert result.successful, (spec.name, value, result.reason)
            assert node.config == expected and node.simulation.config == expected
            # back to the safe, fast settings for the next example
            assert node.set_parameters([Parameter(spec.name, value=_ros(before, spec))]
                                       )[0].successful
    check()
    _spin_frames(node, executor)
    assert np.all(np.isfinite(node.simulation.state.position))
    assert node.statistics.rejected_parameters > 10                 # the strategy refuses many
    refused = node.statistics.rejected_parameters                   # the path of ~/set_parameters*
    assert not node.set_parameters_atomically([Parameter('density', value=math.nan)]).successful
    assert node.statistics.rejected_parameters == refused + 1
    with pytest.raises(ParameterNotDeclaredException):   # an unknown name (the service
        node.set_parameters_atomically([Parameter('densty', value=1.0)])  # answers a reason)
    assert node.statistics.rejected_parameters == refused + 2
    warnings = [line for line in capfd.readouterr().err.splitlines()
                if 'refused parameter sets so far' in line]
    assert 1 <= len(warnings) <= 1 + (time.monotonic() - started) / 5.0, warnings  # throttled


def _ros(config, spec):
    value = config[spec.name]
    return list(value) if isinstance(value, tuple) else value


def _accepted(check, *args) -> bool:
    """Whether the validation of ship_sim.ros.telemetry accepts a target."""
    try:
        check(*args, 'odom')
    except telemetry.TargetRejected as error:
        assert str(error).endswith('.') and '\n' not in str(error)
        return False
    return True


# The strategies of test/unit/test_bad_input.py's validation tests.
FIELD = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                  st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 0.0, 1.0,
                                   0.5, 1e6, 1e6 + 1.0]))
FRAMES = st.one_of(st.sampled_from(['', 'odom', 'world', 'map', 'Odom', 'base_link', 'odom ']),
                   st.text(max_size=12))
UNIT = st.sampled_from([(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 0.0), (0.5, 0.5, 0.5, 0.5),
                        (0.0, 0.0, 0.7071067811865476, 0.7071067811865476),
                        (0.0, 0.0, 0.0, 1.0005), (0.0, 0.0, 0.0, 1.002), (1e300, 0, 0, 0),
                        (math.nan, 0.0, 0.0, 1.0)])


def test_node_refuses_pose_targets_exactly_as_validated(node_rig):
    node, executor = node_rig

    @settings(max_examples=300, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(position=st.tuples(FIELD, FIELD, FIELD),
           quaternion=st.one_of(UNIT, st.tuples(FIELD, FIELD, FIELD, FIELD)), frame=FRAMES)
    def check(position, quaternion, frame):
        ok = _accepted(telemetry.check_pose_target, position, quaternion, frame)
        msg = PoseStamped()
        msg.header.frame_id = frame
        (msg.pose.position.x, msg.pose.position.y, msg.pose.position.z) = position
        (msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z,
         msg.pose.orientation.w) = quaternion
        rejected = node.statistics.rejected_targets
        node._on_target_pose(msg)                    # the subscription callback itself
        assert node.statistics.rejected_targets == rejected + (0 if ok else 1)
    check()
    _spin_frames(node, executor)                     # pending good targets get applied
    assert np.all(np.isfinite(node.simulation.state.position))


def test_node_refuses_velocity_targets_exactly_as_validated(node_rig):
    node, executor = node_rig

    @settings(max_examples=200, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(linear=st.tuples(FIELD, FIELD, FIELD), angular=st.tuples(FIELD, FIELD, FIELD),
           frame=st.one_of(st.none(), FRAMES))
    def check(linear, angular, frame):
        ok = _accepted(telemetry.check_velocity_target, linear, angular, frame)
        twist = Twist()
        twist.linear.x, twist.linear.y, twist.linear.z = linear
        twist.angular.x, twist.angular.y, twist.angular.z = angular
        rejected = node.statistics.rejected_targets
        if frame is None:
            node._on_target_velocity(twist)
        else:
            stamped = TwistStamped(twist=twist)
            stamped.header.frame_id = frame
            node._on_target_velocity_stamped(stamped)
        assert node.statistics.rejected_targets == rejected + (0 if ok else 1), (
            linear, angular, frame)
    check()
    _spin_frames(node, executor)
    assert np.all(np.isfinite(node.simulation.state.velocity))


def test_a_flood_of_bad_messages_is_counted_and_warned_about_throttled(rig, capfd):
    node = rig.node(FAST_NODE, {'real_time_factor': 1.0})
    publisher = rig.client.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
    executor = rig.executor
    end = time.monotonic() + 10.0
    while node.count_subscribers('target_pose') == 0 and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)
    while publisher.get_subscription_count() == 0 and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)
    frame0 = node.simulation.state.frame
    sent = 0
    began = time.monotonic()
    end = began + 60.0
    # bad targets, 10 per spin, until the node has taken more than 100 (a loaded machine
    # drops some of a best-effort flood before the node sees them)
    while time.monotonic() < end and node.statistics.rejected_targets <= 100:
        for _ in range(10):
            msg = PoseStamped()
            msg.pose.position.x = math.nan
            msg.pose.orientation.w = 1.0
            publisher.publish(msg)
            sent += 1
        executor.spin_once(timeout_sec=0.001)
    for _ in range(50):
        executor.spin_once(timeout_sec=0.01)
    assert node.statistics.rejected_targets > 100, (node.statistics.rejected_targets, sent)
    assert node.statistics.rejected_targets <= sent
    assert node.simulation.state.frame > frame0 + 10     # it kept simulating
    assert np.all(np.isfinite(node.simulation.state.position))
    err = capfd.readouterr().err
    warnings = [line for line in err.splitlines() if 'rejected targets so far' in line]
    elapsed = time.monotonic() - began
    assert 1 <= len(warnings) <= 2 + int(elapsed / WARN_PERIOD), err[-2000:]  # one per 5 s


def test_the_node_process_refuses_a_bad_configuration_in_one_sentence(ros_env, tmp_path):
    malformed = tmp_path / 'malformed.yaml'       # rcl parses it in rclpy.init (RCLError)
    malformed.write_text('/**:\n  ros__parameters:\n    density: [1, 2\n')
    for args, words in ((['-p', 'density:=-1.0'], "'density'"),
                        (['-p', 'ship.mesh:=/nowhere.stl'], 'does not exist'),
                        (['-p', 'ocean.grid_size:=100'], 'power of two'),
                        (['--params-file', str(malformed)], 'malformed.yaml'),
                        (['-p', 'density'], "'-p density'")):
        result = subprocess.run([sys.executable, '-m', 'ship_sim.ros.node', '--ros-args'] + args,
                                env=ros_env, cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert result.returncode == 2, (args, result.stderr)
        assert 'Traceback' not in result.stderr, result.stderr
        errors = [line for line in result.stderr.splitlines() if 'error:' in line]
        assert len(errors) == 1 and words in errors[0], result.stderr
