"""The ROS adapter's rclpy-free modules, without ROS installed.

* :mod:`ship_sim.ros.telemetry` -- message numbers checked against scipy's rotations and
  hand-computed layouts, target validation;
* :mod:`ship_sim.ros.pacing` -- frames due, publishing instants;
* :mod:`ship_sim.ros.targets` -- topic targets against parameter targets;
* :mod:`ship_sim.ros.stepping` / :mod:`ship_sim.ros.status` -- stepping a stand-in simulation,
  the status report;
* :mod:`ship_sim.ros.arguments` -- the parameter names of ROS command lines;
* :mod:`ship_sim.ros.topics` -- the one topic table, and the bag ``ship-sim run`` writes
  (:mod:`ship_sim.io.bag`) read back against it.
"""
import math
import pathlib
import types

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import yaml

from ship_sim.config import Config
from ship_sim.errors import InstabilityError
from ship_sim.geometry import rotation
from ship_sim.io.bag import BagWriter
from ship_sim.ros import arguments, pacing, stepping, telemetry
from ship_sim.ros.status import ERROR, OK, RateMeter, Statistics, status_report, WARN
from ship_sim.ros.targets import TargetArbiter
from ship_sim.ros.telemetry import TargetRejected
from ship_sim.ros.topics import PUBLISHED, PUBLISHED_BY_NAME, SUBSCRIBED

RNG = np.random.default_rng(20261214)
ROOT = pathlib.Path(__file__).resolve().parents[2]


def _random_quaternions(count):
    return Rotation.random(count, random_state=7).as_quat()  # (x, y, z, w)


def test_rotation_matrix_matches_scipy():
    for quaternion in _random_quaternions(20):
        expected = Rotation.from_quat(quaternion).as_matrix()
        np.testing.assert_allclose(rotation.rotation_matrix(quaternion), expected, atol=1e-12)


def test_body_twist_is_world_vector_seen_from_the_body():
    for quaternion in _random_quaternions(20):
        velocity, spin = RNG.normal(size=3), RNG.normal(size=3)
        body_v, body_w = telemetry.body_twist(quaternion, velocity, spin)
        inverse = Rotation.from_quat(quaternion).inv()
        np.testing.assert_allclose(body_v, inverse.apply(velocity), atol=1e-12)
        np.testing.assert_allclose(body_w, inverse.apply(spin), atol=1e-12)


def test_body_twist_of_a_ship_heading_north():
    # Yawed +90 deg (bow to +y) and moving north at 2 m/s: 2 m/s forward along body x.
    body_v, _ = telemetry.body_twist(rotation.quaternion_from_yaw(math.pi / 2),
                                     [0.0, 2.0, 0.0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(body_v, [2.0, 0.0, 0.0], atol=1e-12)


def test_yaw_matches_scipy_fixed_axis_euler():
    for quaternion in _random_quaternions(50):
        roll_pitch_yaw = Rotation.from_quat(quaternion).as_euler('xyz')
        assert rotation.yaw_from_quaternion(quaternion) == pytest.approx(
            roll_pitch_yaw[2], abs=1e-9)
    # Not normalised: the same yaw.
    assert rotation.yaw_from_quaternion([0.0, 0.0, 2.0, 2.0]) == pytest.approx(math.pi / 2)


def test_world_points_and_draft():
    # Unit cube, COM at its centre, lifted so its bottom is 0.3 m below the surface.
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    points = telemetry.world_points(cube, [0.5, 0.5, 0.5], [10.0, 0.0, 0.2],
                                    rotation.quaternion_from_yaw(0.3))
    assert telemetry.draft(points, 0.0) == pytest.approx(0.3)
    assert telemetry.draft(points, 1.0) == pytest.approx(1.3)
    np.testing.assert_allclose(points.mean(axis=0), [10.0, 0.0, 0.2], atol=1e-12)


def test_odometry_covariance_is_a_tiny_positive_definite_diagonal():
    for covariance in (telemetry.ODOM_POSE_COVARIANCE, telemetry.ODOM_TWIST_COVARIANCE):
        matrix = np.array(covariance).reshape(6, 6)
        assert np.all(np.linalg.eigvalsh(matrix) > 0.0)
        assert np.allclose(matrix, np.diag(np.diag(matrix)))
        assert matrix.max() <= 1e-6


def test_grid_image_layout_is_north_up_rows_are_y_columns_are_x():
    n, patch = 8, 40.0
    x = np.arange(n) * patch / n
    y = np.arange(n) * patch / n
    grid = 0.01 * x[None, :] + 1.0 * y[:, None]  # heights tell x and y apart
    image = telemetry.grid_image(grid)
    assert (image.height, image.width, image.step, image.encoding) == (n, n, 4 * n, '32FC1')
    # Decode independently: row-major float32 in the stated byte order.
    dtype = '>f4' if image.is_bigendian else '<f4'
    raw = np.frombuffer(image.data, dtype=dtype).reshape(n, n)
    i, j = 5, 2  # cell (i, j) at x = j L/N = 10 m, y = i L/N = 25 m; row 0 is the north edge
    assert raw[n - 1 - i, j] == pytest.approx(0.01 * 10.0 + 25.0, rel=1e-6)
    np.testing.assert_allclose(
        telemetry.decode_grid_image(image.height, image.width, image.step, image.is_bigendian,
                                    image.data), grid, rtol=1e-6)
    assert isinstance(image.data, bytes) and len(image.data) == 4 * n * n


def test_grid_geometry_numbers():
    geometry = telemetry.grid_geometry(256, 400.0, -1.5)
    assert geometry.resolution == 1.5625
    assert (geometry.width, geometry.height) == (256, 256)
    assert geometry.origin == (0.0, 0.0, -1.5)


def test_hull_triangles_keep_the_mesh_area():
    vertices = RNG.normal(size=(30, 3))
    faces = RNG.integers(0, 30, size=(40, 3))
    points = telemetry.hull_triangles(vertices, faces)
    assert points.shape == (120, 3)
    corners = points.reshape(-1, 3, 3)
    area_points = 0.5 * np.linalg.norm(
        np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1)
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    area_mesh = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    np.testing.assert_allclose(area_points, area_mesh)


def test_valid_pose_target():
    yaw = 0.7
    target = telemetry.check_pose_target([10.0, -2.0, 0.5], rotation.quaternion_from_yaw(yaw),
                                         'world', 'world')
    np.testing.assert_array_equal(target.position, [10.0, -2.0, 0.5])
    assert target.yaw == pytest.approx(yaw)
    assert telemetry.check_pose_target([0, 0, 0], [0, 0, 0, 1], '', 'world').yaw == 0.0


@pytest.mark.parametrize('position, orientation, frame, fragment', [
    ([math.nan, 0.0, 0.0], [0, 0, 0, 1], 'world', 'finite'),
    ([0.0, math.inf, 0.0], [0, 0, 0, 1], 'world', 'finite'),
    ([1e300, 0.0, 0.0], [0, 0, 0, 1], 'world', 'within'),
    ([0.0, 0.0, 0.0], [0, 0, 0, 0], 'world', 'unit quaternion'),
    ([0.0, 0.0, 0.0], [0, 0, 0.5, 0.5], 'world', 'unit quaternion'),
    ([0.0, 0.0, 0.0], [0, 0, math.nan, 1], 'world', 'finite'),
    ([0.0, 0.0, 0.0], [0, 0, 0, 1], 'map', "frame 'world'"),
])
def test_invalid_pose_targets_are_rejected(position, orientation, frame, fragment):
    with pytest.raises(TargetRejected, match=fragment) as caught:
        telemetry.check_pose_target(position, orientation, frame, 'world')
    message = str(caught.value)
    assert message.endswith('.') and '\n' not in message


def test_velocity_targets():
    np.testing.assert_array_equal(
        telemetry.check_velocity_target([1.0, 2.0, 0.0], [0, 0, 0.1], None, 'world'),
        [1.0, 2.0, 0.0])
    telemetry.check_velocity_target([1.0, 0.0, 0.0], [0, 0, 0], 'world', 'world')
    with pytest.raises(TargetRejected, match='finite'):
        telemetry.check_velocity_target([math.nan, 0.0, 0.0], [0, 0, 0], None, 'world')
    with pytest.raises(TargetRejected, match='finite'):
        telemetry.check_velocity_target([0.0, 0.0, 0.0], [0, math.inf, 0], None, 'world')
    with pytest.raises(TargetRejected, match='at most'):
        telemetry.check_velocity_target([1e4, 0.0, 0.0], [0, 0, 0], None, 'world')
    with pytest.raises(TargetRejected, match="frame 'world'"):
        telemetry.check_velocity_target([1.0, 0.0, 0.0], [0, 0, 0], 'base_link', 'world')


# ------------------------------------------------------------------------------ pacing
def test_pacer_follows_wall_time_times_rtf():
    pacer = pacing.Pacer(frame_rate=20.0, real_time_factor=1.0)
    pacer.restart(wall=100.0, frame=7)
    assert pacer.due(100.0, 7) == 0
    assert pacer.due(100.049, 7) == 0
    assert pacer.due(100.05, 7) == 1
    assert pacer.due(101.0, 7) == 20
    assert pacer.due(101.0, 20) == 7
    assert pacer.due(101.0, 40) == 0          # ahead: nothing due, never negative
    assert pacer.achieved(101.0, 27) == pytest.approx(1.0)   # 20 frames at 20 fps in 1 s
    assert pacer.achieved(102.0, 17) == pytest.approx(0.25)  # fell behind: 10 frames in 2 s
    pacer.real_time_factor = 2.5
    pacer.restart(wall=0.0, frame=0)
    assert pacer.due(2.0, 0) == 100           # 2 s x 2.5 x 20 fps
    pacer.real_time_factor = 0.0
    assert pacer.due(0.0, 0) > 10**6          # as fast as possible


def test_publishing_instants_are_the_multiples_of_one_over_the_rate():
    # 20 fps frames at a 2 Hz rate: the frames ending at 0.5 s, 1.0 s, ... publish
    times = [k / 20.0 for k in range(41)]
    due = [t for t0, t in zip(times, times[1:]) if pacing.crossed(t0, t, 2.0)]
    assert due == pytest.approx([0.5, 1.0, 1.5, 2.0])
    config = Config({'publish_rate': 0.0, 'wave_height_rate': 2.0, 'hull_rate': 0.0})
    every = pacing.due_topics(0.05, 0.1, config)
    assert every == pacing.DueTopics(state=True, wave_height=False, hull=False)
    assert pacing.due_topics(0.45, 0.5, config).wave_height
    forced = pacing.due_topics(0.05, 0.1, config, force=True)
    assert forced == pacing.DueTopics(state=True, wave_height=True, hull=False)  # 0 = never
    slow = Config({'publish_rate': 4.0})
    assert [pacing.due_topics(t - 0.05, t, slow).state for t in (0.2, 0.25, 0.3)] == [
        False, True, False]


# ------------------------------------------------------------------------------ targets
def test_a_topic_target_waits_for_the_timer_and_times_out():
    arbiter = TargetArbiter()
    here = types.SimpleNamespace(position=(7.0, 8.0, 0.0))     # the ship now
    assert arbiter.take(heading_enabled=True, state=here) is None and not arbiter.active
    arbiter.offer_pose([1.0, 2.0, 0.0], rotation.quaternion_from_yaw(0.5), 'world', 'world',
                       sim_time=10.0)
    target = arbiter.take(heading_enabled=True, state=here)
    np.testing.assert_array_equal(target['position'], [1.0, 2.0, 0.0])
    np.testing.assert_array_equal(target['velocity'], [0.0, 0.0, 0.0])   # at rest there
    assert target['yaw'] == pytest.approx(0.5)
    assert arbiter.take(heading_enabled=True, state=here) is None   # handed over once
    assert arbiter.active                                           # but still overriding
    arbiter.offer_velocity([0.0, 1.0, 0.0], [0.0, 0.0, 0.0], None, 'world', sim_time=10.5)
    target = arbiter.take(heading_enabled=True, state=here)          # replaces, never adds
    np.testing.assert_array_equal(target['position'], [7.0, 8.0, 0.0])
    np.testing.assert_array_equal(target['velocity'], [0.0, 1.0, 0.0])
    assert target['yaw'] is None
    arbiter.offer_pose([3.0, 0.0, 0.0], [0, 0, 0, 1], '', 'world', sim_time=11.0)
    assert arbiter.take(heading_enabled=False, state=here)['yaw'] is None   # no heading PID
    assert not arbiter.expired(11.4, timeout=0.5) and arbiter.expired(11.6, timeout=0.5)
    assert not arbiter.expired(1e9, timeout=0.0)            # 0 = never
    with pytest.raises(TargetRejected):
        arbiter.offer_pose([math.nan, 0.0, 0.0], [0, 0, 0, 1], 'world', 'world', sim_time=12.0)
    assert arbiter.received_at == 11.0 and arbiter.pending is None  # a refusal changes nothing
    arbiter.clear()
    assert not arbiter.active and not arbiter.expired(1e9, timeout=0.5)


def test_a_target_parameter_replaces_an_active_topic_target():
    arbiter = TargetArbiter()
    assert not arbiter.replaced_by({'pid.target_position'})    # nothing to replace
    arbiter.offer_velocity([1.0, 0.0, 0.0], [0, 0, 0], 'world', 'world', sim_time=0.0)
    assert not arbiter.replaced_by({'density', 'pid.kp'})
    for name in ('pid.target_position', 'pid.target_velocity', 'pid.heading.target',
                 'pid.trajectory_times', 'pid.trajectory_positions'):
        assert arbiter.replaced_by({'density', name}), name


# ------------------------------------------------------------------------------ stepping
def _state(frame, position=(0.0, 0.0, 0.0)):
    zero = np.zeros(3)
    return types.SimpleNamespace(time=frame / 20.0, frame=frame, position=np.array(position),
                                 orientation=np.array([0.0, 0.0, 0.0, 1.0]), velocity=zero,
                                 angular_velocity=zero, force=zero, torque=zero)


class StandInSimulation:
    """Frames of a Simulation: step, snapshot, restore; a blow-up at a chosen frame."""

    def __init__(self, bad_frame=None, nan_frame=None):
        self.state = _state(0)
        self.bad_frame, self.nan_frame = bad_frame, nan_frame

    def snapshot(self):
        return self.state

    def restore(self, snapshot):
        self.state = snapshot

    def step(self, frames):
        frame = self.state.frame + frames
        if frame == self.bad_frame:
            raise InstabilityError(f'the speed reached 1e9 m/s at frame {frame}')
        self.state = _state(frame, (math.nan, 0.0, 0.0) if frame == self.nan_frame else
                            (frame, 0.0, 0.0))
        return self.state


def _stepper(simulation, wall):
    published = []
    stepper = stepping.Stepper(simulation, Statistics(), lambda s, t: published.append(
        (s.frame, t)), lambda: wall[0], period=0.05)
    return stepper, published


def test_stepping_publishes_good_frames_and_undoes_bad_ones():
    simulation = StandInSimulation(bad_frame=3, nan_frame=4)
    stepper, published = _stepper(simulation, [0.0])
    assert stepper.step() is None and stepper.step() is None
    assert published == [(1, 0.0), (2, 0.05)]                # (frame, previous time)
    assert 'speed' in stepper.step()                          # InstabilityError: the cause
    assert simulation.state.frame == 2 and stepper.last_good.frame == 2
    simulation.bad_frame = None
    assert stepper.step() is None                             # frame 3 after all
    assert stepper.step() == 'the position became non-finite'
    assert simulation.state.frame == 3 and len(published) == 3   # frame 4 never published
    statistics = stepper.statistics
    assert statistics.frames == 3 and statistics.frame_cost > 0.0
    assert statistics.step_seconds >= statistics.frame_cost > 0.0


def test_a_tick_steps_the_frames_due_and_reports_a_lag():
    simulation = StandInSimulation()
    wall = [1.0]
    stepper, published = _stepper(simulation, wall)
    pacer = pacing.Pacer(frame_rate=20.0, real_time_factor=1.0)
    pacer.restart(0.0, 0)
    assert stepper.advance(pacer, 1.0) == stepping.Tick()     # 20 frames due, all stepped
    assert simulation.state.frame == 20 and stepper.statistics.lag_events == 0
    wall[0] = 2.0                                             # a second passed meanwhile
    pacer.restart(0.0, 0)
    tick = stepper.advance(pacer, 1.0)                        # 0 due: already at frame 20
    assert tick == stepping.Tick() and simulation.state.frame == 20
    pacer.restart(0.0, 0)
    tick = stepper.advance(pacer, 1.5)                        # 10 due; 20 behind afterwards
    assert tick.problem is None and tick.lag == pytest.approx(30 / 20.0 / 2.0)
    assert stepper.statistics.lag_events == 1
    assert pacer.due(2.0, simulation.state.frame) == 0        # the schedule restarted: no burst
    broken = StandInSimulation(bad_frame=2)
    stepper, _ = _stepper(broken, [1.0])
    assert 'frame 2' in stepper.advance(pacer, 3.0).problem and broken.state.frame == 1


def test_a_tick_returns_within_its_budget():
    simulation = StandInSimulation()
    stepper, _ = _stepper(simulation, [0.0])
    stepper.period = 0.0                                      # no time at all: one frame
    pacer = pacing.Pacer(frame_rate=20.0, real_time_factor=0.0)   # unbounded frames due
    assert stepper.advance(pacer, 0.0) == stepping.Tick()
    assert simulation.state.frame == 1


# ------------------------------------------------------------------------------ status
def test_status_report_levels_and_values():
    statistics = Statistics(rejected_targets=3, lag_events=1, frame_cost=0.002)
    report = status_report(_state(40, (1.0, 2.0, 3.0)), 0.25, 0.95, 1.0, False, None,
                           statistics)
    assert report.level == OK and report.message == 'running'
    assert report.line == 't = 2.00 s  rtf = 0.95  position = (1.00, 2.00, 3.00) m  draft = ' \
        '0.250 m'
    assert report.values['rejected_targets'] == '3' and report.values['frame'] == '40'
    assert report.values['frame_cost_ms'] == '2.000'
    assert list(report.values) == [
        'sim_time', 'frame', 'real_time_factor', 'real_time_factor_target', 'paused',
        'frame_cost_ms', 'publish_cost_ms', 'lag_events', 'rejected_targets',
        'rejected_parameters', 'draft', 'position']
    slow = status_report(_state(40), 0.25, 0.5, 1.0, False, None, statistics)
    assert slow.level == WARN and slow.message == 'cannot keep pace'
    paused = status_report(_state(40), 0.25, 0.0, 1.0, True, None, statistics)
    assert paused.level == OK and paused.line.endswith('  [paused]')
    unstable = status_report(_state(40), 0.25, 0.0, 1.0, False, 'the speed reached', statistics)
    assert unstable.level == ERROR and unstable.message == 'the speed reached'
    assert unstable.line.endswith('  [unstable]')
    assert status_report(_state(40), 0.25, 0.0, 0.0, False, None, statistics).level == OK
    meter = RateMeter(wall=10.0, sim_time=0.0)
    assert not meter.due(10.5, 1.0) and meter.due(11.0, 1.0) and not meter.due(99.0, 0.0)
    assert meter.measure(12.0, 4.0) == pytest.approx(2.0) and meter.wall == 12.0


# ------------------------------------------------------------------------------ arguments
def test_parameter_names_of_ros_command_lines(tmp_path):
    params = tmp_path / 'p.yaml'
    params.write_text('/**:\n  ros__parameters:\n    ocean: {seed: 3}\n    densty: 1.0\n'
                      '/ship2/ship_sim:\n  ros__parameters:\n    gravity: 9.0\n')
    command = ['prog', '-p', 'outside:=1', '--ros-args', '-p', 'density:=1000', '--param',
               'pid.kd:=[1, 2]', '-r', '__ns:=/ship1', '-p', 'ship_sim:prefixed:=1',
               '--params-file', str(params), '--', 'args', '-p', 'after:=1',
               '--ros-args', '-p', 'hull_rate:=0.5']
    names = arguments.parameter_names(command, '/ship1/ship_sim')
    assert names == {'density', 'pid.kd', 'ocean.seed', 'densty', 'hull_rate'}
    assert 'gravity' in arguments.parameter_names(command, '/ship2/ship_sim')
    assert arguments.parameter_names(['--ros-args', '--params-file', str(tmp_path / 'none')],
                                     '/ship_sim') == set()   # rcl refuses it itself
    assert arguments.parameter_names(['--ros-args', '-p'], '/ship_sim') == set()


# ------------------------------------------------------------------------------ topics
def test_the_topic_table_is_the_readme_contract():
    names = [topic.name for topic in PUBLISHED]
    assert len(set(names)) == len(names) == 13
    assert {t.name for t in SUBSCRIBED} == {'target_pose', 'target_velocity',
                                            'target_velocity_stamped'}
    assert all(t.type.count('/msg/') == 1 for t in PUBLISHED + SUBSCRIBED)
    assert all(not t.qos.reliable and t.qos.depth == 10 for t in SUBSCRIBED)
    assert {t.name for t in PUBLISHED if t.qos.transient_local} == {
        'wave_height/info', 'hull', '/tf_static'}
    assert PUBLISHED_BY_NAME['pose'].qos.describe() == 'reliable, volatile, 10'
    assert PUBLISHED_BY_NAME['/tf'].qos.describe() == 'reliable, volatile, 100'
    assert PUBLISHED_BY_NAME['hull'].qos.describe() == 'reliable, transient local, 1'
    config = Config()
    for topic in PUBLISHED:      # every parameter the table names exists
        for name in (topic.rate, topic.requires):
            assert name is None or name in config, (topic.name, name)


def test_docs_describe_every_topic_of_the_table():
    """docs/ros.md's topic tables: each topic with its type and QoS, and the services."""
    page = (ROOT / 'docs' / 'ros.md').read_text()
    rows = {line.split('|')[1].strip().strip('`'): line for line in page.splitlines()
            if line.startswith('| `')}
    for topic in PUBLISHED + SUBSCRIBED:
        row = rows[topic.name]
        assert topic.type.replace('/msg/', '/') in row, topic.name
        if topic in PUBLISHED:
            assert ('latched' if topic.qos.transient_local else topic.qos.describe()) in row
    for service in ('~/reset', '~/set_paused', '~/step', '~/find_equilibrium'):
        assert service in rows, service


def _bag_topics(tmp_path, values, namespace='/'):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores
    writer = BagWriter(namespace=namespace)
    writer.open(str(tmp_path), types.SimpleNamespace(config=Config(values)))
    writer.close()
    metadata = yaml.safe_load((tmp_path / 'bag' / 'metadata.yaml').read_text())
    offered = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles'][0]
               for t in metadata['rosbag2_bagfile_information']['topics_with_message_count']}
    with AnyReader([tmp_path / 'bag'], default_typestore=get_typestore(Stores.ROS2_JAZZY)) \
            as reader:
        return {c.topic: c.msgtype for c in reader.connections}, offered


@pytest.mark.parametrize('values, namespace, left_out', [
    ({}, '/', set()),
    ({}, '/ship1', set()),
    ({'publish_clock': False, 'wave_height_rate': 0.0, 'hull_rate': 0.0}, '/',
     {'/clock', 'wave_height', 'wave_height/info', 'hull'}),
])
def test_the_bag_writer_records_the_node_topic_table(tmp_path, values, namespace, left_out):
    recorded, offered = _bag_topics(tmp_path, values, namespace)
    prefix = '' if namespace == '/' else namespace
    expected = {(t.name if t.name.startswith('/') else f'{prefix}/{t.name}'): t
                for t in PUBLISHED if t.recorded and t.name not in left_out}
    assert recorded == {name: t.type for name, t in expected.items()}
    assert '/diagnostics' not in recorded                    # wall-clock status: live only
    for name, topic in expected.items():
        qos = offered[name]
        assert (qos['reliability'] == 'reliable') == topic.qos.reliable, name
        assert (qos['durability'] == 'transient_local') == topic.qos.transient_local, name
