"""The ROS 2 node in-process: parameters, refused sets, targets, invalid messages, services.

Each test gets its own rclpy Context and DDS domain (test/ros/conftest.py's ``rig``); every wait
is a bounded ``spin_once`` loop.  Physics is checked against independent truth where the node
reports it (the torus' Archimedes draft, the ocean's own sampler for the published grid).
"""
import importlib.util
import math
import os
import pathlib
import time

import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402, I100
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped  # noqa: E402
from nav_msgs.msg import MapMetaData  # noqa: E402
import numpy as np  # noqa: E402
from rcl_interfaces.msg import ParameterType  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from scipy.optimize import brentq  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from ship_sim.config import Config, PARAMETERS  # noqa: E402
from ship_sim.geometry import rotation  # noqa: E402
from ship_sim.ros import telemetry  # noqa: E402
from ship_sim.ros.interfaces import LATCHED_QOS, STATE_QOS, TARGET_QOS  # noqa: E402
from ship_sim.ros.node import ShipSimNode  # noqa: E402
from ship_sim.ros.pacing import MAX_LAG_FRAMES  # noqa: E402
from ship_sim.ros.parameters import WARN_PERIOD  # noqa: E402
from ship_sim.ros.topics import PUBLISHED, SUBSCRIBED  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Cheap settings: the thesis torus, a small ocean grid, few sub-steps, no status lines.
FAST = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
        'solver.substeps': 20, 'status_period': 0.0, 'real_time_factor': 0.0,
        'hull_rate': 0.0, 'wave_height_rate': 0.0}
# A quick, mass-normalised PID (natural frequency 2 rad/s, critically damped): the thesis'
# PID force at the centre of mass (control.mode force), which no thruster limit holds back.
QUICK_PID = {'pid.enabled': True, 'pid.mass_normalized': True, 'pid.kp': [4.0, 4.0, 0.0],
             'pid.kd': [4.0, 4.0, 0.0], 'ocean.spectrum': 'flat',
             'ocean.significant_wave_height': 0.0, 'control.mode': 'force'}


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


# ------------------------------------------------------------------------------ parameters
def test_every_parameter_is_declared_with_type_range_and_read_only(rig):
    node = rig.node(FAST)
    kinds = {'double': ParameterType.PARAMETER_DOUBLE,
             'integer': ParameterType.PARAMETER_INTEGER,
             'bool': ParameterType.PARAMETER_BOOL, 'string': ParameterType.PARAMETER_STRING,
             'double_array': ParameterType.PARAMETER_DOUBLE_ARRAY}
    for spec in PARAMETERS:
        descriptor = node.describe_parameter(spec.name)
        assert descriptor.type == kinds[spec.kind], spec.name
        assert node.get_parameter(spec.name).type_.value == kinds[spec.kind], spec.name
        assert descriptor.read_only == spec.read_only, spec.name
        assert spec.description in descriptor.description
        if spec.unit:
            assert spec.unit in descriptor.description, spec.name
        if spec.kind == 'double' and spec.minimum is not None:
            assert descriptor.floating_point_range[0].from_value == spec.minimum
        if spec.kind == 'double' and spec.maximum is not None:
            assert descriptor.floating_point_range[0].to_value == spec.maximum
        if spec.kind == 'integer' and spec.minimum is not None:
            assert descriptor.integer_range[0].from_value == spec.minimum
            assert descriptor.integer_range[0].to_value == spec.maximum
        if spec.choices:
            assert all(choice in descriptor.additional_constraints for choice in spec.choices)
    assert node.get_name() == 'ship_sim'
    assert node.config == node.simulation.config


def test_integers_for_doubles_are_accepted_and_stored_as_doubles(rig):
    node = rig.node(FAST, cli_args=['--ros-args', '-p', 'density:=1000', '-p', 'pid.kd:=3',
                                    '-p', 'ship.initial_position:=[1, 2, 0]'])
    assert node.config['density'] == 1000.0
    density = node.get_parameter('density')
    assert density.type_ == Parameter.Type.DOUBLE and density.value == 1000.0
    assert node.config['pid.kd'] == (3.0, 3.0, 3.0)       # one number = all axes
    assert list(node.get_parameter('pid.kd').value) == [3.0, 3.0, 3.0]
    assert node.config['ship.initial_position'] == (1.0, 2.0, 0.0)
    # A live integer set is coerced too (pre-set callback), then validated and applied.
    assert node.set_parameters([Parameter('gravity', value=10)])[0].successful
    assert node.get_parameter('gravity').type_ == Parameter.Type.DOUBLE
    assert node.simulation.config['gravity'] == 10.0


def test_params_files_give_the_node_what_config_load_gives_ship_sim_run(rig):
    files = [str(ROOT / 'config' / name)
             for name in ('torus.yaml', 'sea_storm.yaml', 'damping_both.yaml')]
    args = ['--ros-args']
    for path in files:
        args += ['--params-file', path]
    node = rig.add(ShipSimNode(context=rig.context,
                               cli_args=args + ['-p', 'ocean.grid_size:=64']))
    expected = Config.load(files, ['ocean.grid_size=64'])
    assert node.config == expected


@pytest.mark.parametrize('name, value', [
    ('density', float('nan')),
    ('density', -5.0),
    ('density', 0.0),                 # range is exclusive at 0: the table's own check
    ('density', 'heavy'),
    ('gravity', float('inf')),
    ('pid.kp', [1.0, 2.0]),
    ('pid.kp', [1.0, float('nan'), 2.0]),
    ('solver.method', 'euler'),
    ('solver.substeps', 0),
    ('pid.trajectory_times', [1.0, 2.0]),   # inconsistent: positions stay empty
    ('ocean.seed', 5),                      # read-only while running
    ('ship.mesh', 'builtin:box'),
    ('solver.frame_rate', 30.0),
])
def test_refused_sets_give_a_reason_and_change_nothing(rig, name, value):
    node = rig.node(FAST)
    before = node.config
    value_before = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful
    assert result.reason and '\n' not in result.reason
    assert node.config is before and node.simulation.config == before
    assert _same(node.get_parameter(name).value, value_before)


def _same(a, b):
    return list(a) == list(b) if hasattr(a, '__len__') and not isinstance(a, str) else a == b


def test_atomic_set_is_validated_as_a_whole(rig):
    node = rig.node(FAST)
    result = node.set_parameters_atomically([
        Parameter('pid.trajectory_times', value=[0.0, 10.0]),
        Parameter('pid.trajectory_positions', value=[0.0, 0.0, 0.0, 5.0, 0.0, 0.0])])
    assert result.successful
    assert node.simulation.config['pid.trajectory_times'] == (0.0, 10.0)
    result = node.set_parameters_atomically([
        Parameter('damping.angular', value=0.01), Parameter('density', value=-1.0)])
    assert not result.successful
    assert node.config['damping.angular'] == 0.0      # nothing of a refused change applied


def test_live_parameters_change_the_running_simulation(rig):
    """density, pid.* and a publishing rate set on the running node take effect at once."""
    node = rig.node(FAST, {'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0,
                           'hydrostatics.method': 'clipped'})
    grids = []
    rig.client.create_subscription(Image, 'wave_height', grids.append, STATE_QOS)
    equilibrium = rig.client.create_client(Trigger, '/ship_sim/find_equilibrium')
    # density: the calm-water rest now displaces 500 kg of water twice as dense (Archimedes,
    # measured with this file's own clipping, not ship_sim's).
    assert node.set_parameters([Parameter('density', value=2040.0)])[0].successful
    assert rig.call(equilibrium, Trigger.Request()).success
    state, hull = node.simulation.state, node.simulation.hull
    world = telemetry.world_points(hull.vertices, hull.center_of_mass, state.position,
                                   state.orientation)
    assert volume_below_zero(world[hull.faces]) == pytest.approx(500.0 / 2040.0, rel=1e-3)
    # pid.*: gains, enable and target set live steer the ship 5 m along +x.
    start = node.simulation.state.position.copy()
    goal = start + np.array([5.0, 0.0, 0.0])
    assert node.set_parameters_atomically([
        Parameter('pid.enabled', value=True), Parameter('pid.mass_normalized', value=True),
        Parameter('pid.kp', value=[4.0, 4.0, 0.0]), Parameter('pid.kd', value=[4.0, 4.0, 0.0]),
        Parameter('pid.target_position', value=[float(v) for v in goal])]).successful
    assert rig.spin_until(
        lambda: (np.linalg.norm(node.simulation.state.position[:2] - goal[:2]) < 0.3
                 and np.linalg.norm(node.simulation.state.velocity[:2]) < 0.2), 240.0)
    # wave_height_rate: 0 (never) -> 20 Hz starts the grid.
    rig.spin_for(0.5)
    assert not grids
    assert node.set_parameters([Parameter('wave_height_rate', value=20.0)])[0].successful
    assert rig.spin_until(lambda: len(grids) >= 2, 60.0)


# ------------------------------------------------------------------------------ topics
@pytest.mark.parametrize('mode', ['force', 'auto'])
def test_the_node_offers_exactly_the_topic_table(rig, mode):
    """Publishers and subscriptions in the ROS graph = ship_sim.ros.topics (names, types, QoS);
    in the default auto mode the torus' four azimuths add the vessel's topics."""
    node = rig.node(FAST, {'control.mode': mode})
    expected = {('/' + t.name.lstrip('/'), t.type) for t in PUBLISHED}
    subscribed = {('/' + t.name, t.type) for t in SUBSCRIBED}
    if mode == 'auto':
        azimuths = [a.name for a in node.simulation.vessel.actuators]
        assert len(azimuths) == 4
        expected.add(('/actuators/state', 'sensor_msgs/msg/JointState'))
        subscribed.add(('/cmd_vel', 'geometry_msgs/msg/TwistStamped'))
        subscribed |= {(f'/thrusters/{name}/{what}', 'std_msgs/msg/Float64')
                       for name in azimuths for what in ('thrust', 'angle')}
    else:
        assert node.simulation.vessel is None
    if importlib.util.find_spec('tf2_msgs') is None:   # tools/build_tf2_msgs.py did not run
        expected -= {('/tf', 'tf2_msgs/msg/TFMessage'), ('/tf_static', 'tf2_msgs/msg/TFMessage')}
    assert rig.spin_until(lambda: expected <= _graph_topics(node, 'publisher'), 30.0)
    published = _graph_topics(node, 'publisher') - {
        ('/parameter_events', 'rcl_interfaces/msg/ParameterEvent'),
        ('/rosout', 'rcl_interfaces/msg/Log')}
    assert published == expected
    assert _graph_topics(node, 'subscriber') == subscribed
    for topic in PUBLISHED:
        for info in node.get_publishers_info_by_topic('/' + topic.name.lstrip('/')):
            if info.node_name != node.get_name():
                continue
            profile = info.qos_profile
            assert (profile.reliability == STATE_QOS.reliability) == topic.qos.reliable
            assert (profile.durability == LATCHED_QOS.durability) == topic.qos.transient_local


def _graph_topics(node, kind):
    query = (node.get_publisher_names_and_types_by_node if kind == 'publisher'
             else node.get_subscriber_names_and_types_by_node)
    return {(name, kind_) for name, types in query(node.get_name(), node.get_namespace())
            for kind_ in types}


def test_state_topics_and_wave_grid_match_the_ocean(rig):
    node = rig.node(FAST, {'wave_height_rate': 20.0, 'hull_rate': 20.0, 'real_time_factor': 1.0,
                           'ocean.significant_wave_height': 0.54})
    got = {}
    rig.client.create_subscription(Image, 'wave_height', lambda m: got.setdefault('grid', m),
                                   STATE_QOS)
    rig.client.create_subscription(MapMetaData, 'wave_height/info',
                                   lambda m: got.setdefault('info', m), LATCHED_QOS)
    rig.client.create_subscription(PoseStamped, 'pose', lambda m: got.setdefault('pose', m),
                                   STATE_QOS)
    rig.client.create_subscription(Marker, 'hull', lambda m: got.__setitem__('hull', m),
                                   LATCHED_QOS)
    assert rig.spin_until(lambda: {'grid', 'info', 'pose', 'hull'} <= set(got), 240.0)
    info, grid = got['info'], got['grid']
    ocean = node.simulation.ocean
    assert (info.width, info.height) == (64, 64)
    assert info.resolution == pytest.approx(400.0 / 64)
    assert (info.origin.position.x, info.origin.position.y) == (0.0, 0.0)
    assert grid.encoding == '32FC1' and grid.header.frame_id == 'odom'
    heights = telemetry.decode_grid_image(grid.height, grid.width, grid.step, grid.is_bigendian,
                                          grid.data)
    t = seconds(grid.header.stamp)
    # Independent of the image layout: the ocean's own sampler at cell (i, j) = (y, x).
    for i, j in ((0, 0), (3, 17), (40, 5), (63, 63)):
        x, y = j * info.resolution, i * info.resolution
        expected = float(ocean.sample(np.array([x]), np.array([y]), t)[0])
        assert heights[i, j] == pytest.approx(expected, abs=1e-5)
    assert np.std(heights) > 0.01  # a real sea, not zeros
    assert got['pose'].header.frame_id == 'odom'

    # The hull marker (REP 105): the render mesh in mesh coordinates, in base_link, identity
    # pose, frame-locked, so that TF moves it at pose rate (test/ros/test_markers.py has more).
    rig.spin_until(lambda: got.get('hull') is not None, 240.0)
    marker = got['hull']
    assert marker.type == Marker.TRIANGLE_LIST and marker.frame_locked
    assert marker.header.frame_id == node.config['child_frame_id'] == 'base_link'
    o = marker.pose.orientation
    assert (marker.pose.position.x, marker.pose.position.y, marker.pose.position.z,
            o.x, o.y, o.z, o.w) == (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    hull = node.simulation.hull
    body = np.array([(p.x, p.y, p.z) for p in marker.points])
    expected = hull.render_vertices[hull.render_faces].reshape(-1, 3)
    np.testing.assert_allclose(body, expected, atol=1e-9)


def test_targets_move_the_ship_and_invalid_ones_are_ignored(rig, capfd):
    node = rig.node(FAST, QUICK_PID)
    pose_pub = rig.client.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
    assert rig.spin_until(lambda: pose_pub.get_subscription_count() > 0, 240.0)

    def send(x, y, z, quaternion=(0.0, 0.0, 0.0, 1.0), frame='odom'):
        msg = PoseStamped()
        msg.header.frame_id = frame
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = x, y, z
        (msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z,
         msg.pose.orientation.w) = quaternion
        pose_pub.publish(msg)

    # Invalid targets: each is counted and changes nothing.
    bad = [(math.nan, 0.0, 0.0), (1e300, 0.0, 0.0), (5.0, 0.0, 0.0, (0.0, 0.0, 0.0, 0.0)),
           (5.0, 0.0, 0.0, (0.0, 0.0, 0.0, 1.0), 'map')]
    for count, args in enumerate(bad, start=1):
        assert rig.spin_until(
            lambda: (send(*args), node.statistics.rejected_targets >= count)[1], 20.0)
    rig.spin_for(1.0)              # let copies still in flight arrive
    rejected = node.statistics.rejected_targets
    # warned about, throttled (rclpy logs to stderr): one sentence, fewer lines than rejections
    warnings = [line for line in capfd.readouterr().err.splitlines()
                if 'rejected targets so far' in line]
    assert 1 <= len(warnings) < rejected, warnings
    assert 'target_pose' in warnings[0]
    rig.spin_until(lambda: node.simulation.state.time > 5.0, 240.0)
    assert node.statistics.rejected_targets == rejected            # counted once each, no more
    assert np.all(np.isfinite(node.simulation.state.position))
    assert abs(node.simulation.state.position[0]) < 0.2  # still at its start

    # A valid target 10 m away: the ship gets there (critically damped, ~3 s of sim time).
    start = node.simulation.state.position.copy()
    goal = start + np.array([10.0, 0.0, 0.0])
    send(*goal)
    assert rig.spin_until(
        lambda: (np.linalg.norm(node.simulation.state.position[:2] - goal[:2]) < 0.3
                 and np.linalg.norm(node.simulation.state.velocity[:2]) < 0.2), 240.0)
    assert node.statistics.rejected_targets == rejected


def test_target_yaw_steers_the_heading(rig):
    node = rig.node(FAST, dict(QUICK_PID, **{'pid.heading.enabled': True, 'pid.heading.kp': 4.0,
                                             'pid.heading.kd': 4.0}))
    pose_pub = rig.client.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
    msg = PoseStamped()
    msg.header.frame_id = 'odom'
    (msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z,
     msg.pose.orientation.w) = rotation.quaternion_from_yaw(math.pi / 2)

    def heading_north():
        pose_pub.publish(msg)
        yaw = rotation.yaw_from_quaternion(node.simulation.state.orientation)
        return abs(yaw - math.pi / 2) < 0.05
    assert rig.spin_until(heading_north, 240.0)


def test_velocity_target_and_timeout(rig):
    node = rig.node(FAST, dict(QUICK_PID, **{'pid.kp': [0.0, 0.0, 0.0], 'pid.target_timeout': 0.5,
                                             'real_time_factor': 4.0}))
    twist_pub = rig.client.create_publisher(Twist, 'target_velocity', TARGET_QOS)
    assert rig.spin_until(lambda: twist_pub.get_subscription_count() > 0, 240.0)
    msg = Twist()
    msg.linear.y = 1.0

    def moving_north():
        twist_pub.publish(msg)
        return node.simulation.state.velocity[1] > 0.9
    assert rig.spin_until(moving_north, 240.0)
    # No refresh: after pid.target_timeout the parameter target (0 m/s) is back.
    assert rig.spin_until(lambda: abs(node.simulation.state.velocity[1]) < 0.1, 240.0)

    # The stamped variant: a wrong frame is refused, the right one steers.
    stamped_pub = rig.client.create_publisher(TwistStamped, 'target_velocity_stamped', TARGET_QOS)
    assert rig.spin_until(lambda: stamped_pub.get_subscription_count() > 0, 240.0)
    stamped = TwistStamped()
    stamped.header.frame_id = 'base_link'
    stamped.twist.linear.x = -1.0
    assert rig.spin_until(lambda: (stamped_pub.publish(stamped),
                                   node.statistics.rejected_targets > 0)[1], 240.0)
    stamped.header.frame_id = 'odom'

    def moving_west():
        stamped_pub.publish(stamped)
        return node.simulation.state.velocity[0] < -0.9
    assert rig.spin_until(moving_west, 240.0)


def test_pacing_follows_wall_time_and_lag_never_jumps(rig, capfd):
    statuses = []
    rig.client.create_subscription(DiagnosticArray, '/diagnostics',
                                   lambda m: statuses.extend(m.status), STATE_QOS)
    node = rig.node(FAST, {'real_time_factor': 2.0, 'status_period': 0.5})
    rig.spin_until(lambda: node.simulation.state.frame > 0, 240.0)
    sim0, wall0 = node.simulation.state.time, time.monotonic()
    frames = []
    end = wall0 + 3.0
    while time.monotonic() < end:
        rig.executor.spin_once(timeout_sec=0.02)
        frames.append(node.simulation.state.frame)
        # never ahead of wall time x rtf: at wall0 the node may be up to MAX_LAG_FRAMES
        # behind its schedule (more restarts it), which it may catch up, plus the tick's frame
        assert (node.simulation.state.time - sim0
                <= 2.0 * (time.monotonic() - wall0)
                + (MAX_LAG_FRAMES + 1) / node.config['solver.frame_rate'])
    achieved = (node.simulation.state.time - sim0) / (time.monotonic() - wall0)
    assert 1.5 < achieved <= 2.05
    assert rig.spin_until(lambda: any(
        kv.key == 'real_time_factor' for st in statuses for kv in st.values), 10.0)
    # the simulation's status, and with actuators (the default auto mode) theirs
    assert {st.name for st in statuses} == {'/ship_sim: simulation'} | (
        set() if node.simulation.vessel is None else {'/ship_sim: actuators'})

    # An impossible factor: frames cannot keep pace, time falls behind without jumps.
    assert node.set_parameters([Parameter('real_time_factor', value=1000.0)])[0].successful
    frames = []
    end = time.monotonic() + 3.0
    while time.monotonic() < end:
        rig.executor.spin_once(timeout_sec=0.02)
        frames.append(node.simulation.state.frame)
    assert node.statistics.lag_events >= 1
    assert len(statuses) and any(st.level == DiagnosticStatus.WARN for st in statuses)
    # a throttled warning says so, with the factor achieved over the failed schedule; a lag
    # warning of the rtf-2 phase on a loaded machine mutes it for up to WARN_PERIOD, so wait
    err = []

    def warned() -> bool:
        err.extend(capfd.readouterr().err.splitlines())
        return any('cannot keep pace with real_time_factor 1000' in line for line in err)
    assert rig.spin_until(warned, 4.0 * WARN_PERIOD), err[-20:]
    warnings = [line for line in err if 'cannot keep pace with real_time_factor 1000' in line]
    assert 1 <= len(warnings) < node.statistics.lag_events, warnings
    achieved = float(warnings[0].split('achieved real-time factor ')[1].split(')')[0])
    assert 0.0 < achieved < 1000.0
    steps = np.diff(frames)
    assert steps.min() >= 0 and node.simulation.state.time < 1000.0 * 3.0


def test_use_sim_time_does_not_deadlock(rig):
    """The node publishes /clock and may itself run on it: its stepping timer is steady."""
    node = rig.node(FAST, {'real_time_factor': 2.0},
                    parameter_overrides=[Parameter('use_sim_time', value=True)])
    assert rig.spin_until(lambda: node.simulation.state.time >= 1.0, 240.0)
    # The node's ROS clock now follows the /clock it publishes itself.
    assert rig.spin_until(lambda: node.get_clock().now().nanoseconds >= 5e8, 60.0)
    assert node.get_clock().now().nanoseconds <= node.simulation.state.time * 1e9 + 1


def test_instability_is_never_published(rig):
    poses = []
    rig.client.create_subscription(PoseStamped, 'pose', poses.append, STATE_QOS)
    # A PID far too stiff for one sub-step per frame: leapfrog blows up within a few frames
    # (the thesis' PID force, control.mode force: thrusters would cap it at their limits).
    node = rig.node(FAST, {'pid.enabled': True, 'pid.mass_normalized': True, 'pid.kp': 1.0e6,
                           'pid.target_position': [5.0, 0.0, 0.0], 'solver.substeps': 1,
                           'solver.method': 'leapfrog', 'on_instability': 'pause',
                           'control.mode': 'force'})
    assert rig.spin_until(lambda: node.paused, 240.0)
    rig.spin_for(0.5)
    good = node.simulation.state   # the last good frame was restored
    assert np.all(np.isfinite(good.position)) and np.linalg.norm(good.velocity) < 1e3
    assert poses
    for pose in poses:
        p = pose.pose.position
        assert all(math.isfinite(v) and abs(v) < 1e7 for v in (p.x, p.y, p.z))
    # 'reset': back to frame 0 and running.
    assert node.set_parameters([Parameter('on_instability', value='reset')])[0].successful
    assert node.set_parameters([Parameter('pid.kp', value=[4.0, 4.0, 0.0])])[0].successful
    node.paused = False
    assert rig.spin_until(lambda: node.simulation.state.frame >= 5, 240.0)


# ------------------------------------------------------------------------------ services
def test_pause_step_reset_services(rig):
    # As fast as possible: the services must still be served between stepping slices.
    node = rig.node(FAST, {'real_time_factor': 0.0, 'ship.initial_position': [1.0, 2.0, 0.0]})
    paused = rig.client.create_client(SetBool, '/ship_sim/set_paused')
    step = rig.client.create_client(Trigger, '/ship_sim/step')
    reset = rig.client.create_client(Trigger, '/ship_sim/reset')
    assert rig.spin_until(lambda: node.simulation.state.frame >= 10, 240.0)

    started = time.monotonic()
    refused = rig.call(step, Trigger.Request())
    assert time.monotonic() - started < 10.0
    assert not refused.success and 'paused' in refused.message

    assert rig.call(paused, SetBool.Request(data=True)).success
    frame = node.simulation.state.frame
    rig.spin_for(1.0)
    assert node.simulation.state.frame == frame            # paused: time stands still

    result = rig.call(step, Trigger.Request())
    assert result.success and node.simulation.state.frame == frame + 1
    assert node.simulation.state.time == pytest.approx((frame + 1) / 20.0)

    result = rig.call(reset, Trigger.Request())
    assert result.success
    state = node.simulation.state
    assert state.frame == 0 and state.time == 0.0
    np.testing.assert_allclose(state.position, [1.0, 2.0, 0.0])
    assert rig.call(paused, SetBool.Request(data=False)).success
    assert rig.spin_until(lambda: node.simulation.state.frame >= 5, 240.0)


def test_find_equilibrium_reports_the_archimedes_draft(rig):
    node = rig.node(FAST, {'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0,
                           'real_time_factor': 1.0, 'hydrostatics.method': 'clipped'})
    service = rig.client.create_client(Trigger, '/ship_sim/find_equilibrium')
    result = rig.call(service, Trigger.Request())
    assert result.success, result.message
    draft = float(result.message.split('draft ')[1].split(' m')[0])
    state, hull = node.simulation.state, node.simulation.hull
    assert abs(state.velocity[2]) < 1e-9 and state.frame == 0
    # Archimedes, on the posed mesh (own clipping, not ship_sim's): the part below the surface
    # displaces the ship's mass of water (500 kg / 1020 kg/m^3).
    world = telemetry.world_points(hull.vertices, hull.center_of_mass, state.position,
                                   state.orientation)
    # (With the thesis' centroid rule the exact volume is ~6 % larger: its known error.)
    assert volume_below_zero(world[hull.faces]) == pytest.approx(500.0 / 1020.0, rel=1e-3)
    # The draft is the keel depth below the surface.
    assert draft == pytest.approx(-world[:, 2].min(), abs=1e-3)
    # and lies near the smooth torus' (R = 1 m, r = 0.5 m; physics.md), which the
    # 800-triangle mesh (8 % less volume) only approximates.
    big, small, volume = 1.0, 0.5, 500.0 / 1020.0

    def displaced(depth):
        a = small - depth
        c = math.sqrt(2.0 * small * depth - depth * depth)
        return 2.0 * math.pi * big * (small * small * math.acos(a / small) - a * c) - volume
    assert draft == pytest.approx(brentq(displaced, 1e-6, 2.0 * small - 1e-6), rel=0.15)


def volume_below_zero(corners):
    """Volume of a closed triangle surface below z = 0 (divergence theorem with F = (0, 0, z):
    the cap at z = 0 adds nothing, so V = sum of z_c n_z A over the clipped triangles)."""
    total = 0.0
    for triangle in corners:
        polygon = []
        for k in range(3):
            a, b = triangle[k], triangle[(k + 1) % 3]
            if a[2] <= 0.0:
                polygon.append(a)
            if (a[2] <= 0.0) != (b[2] <= 0.0):
                polygon.append(a + (b - a) * (a[2] / (a[2] - b[2])))
        for k in range(1, len(polygon) - 1):
            p, q, r = polygon[0], polygon[k], polygon[k + 1]
            area_normal = 0.5 * np.cross(q - p, r - p)     # outward winding
            total += area_normal[2] * (p[2] + q[2] + r[2]) / 3.0
    return total


def test_node_refuses_a_bad_configuration_with_one_sentence(ros_context):
    from ship_sim.errors import ShipSimError
    with pytest.raises(ShipSimError) as caught:
        ShipSimNode(context=ros_context,
                    cli_args=['--ros-args', '-p', 'ocean.grid_size:=100'])
    assert 'power of two' in str(caught.value)
    assert os.linesep not in str(caught.value)
