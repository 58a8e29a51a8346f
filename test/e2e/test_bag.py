"""The bag of `ship-sim run`, read back by rosbags, the mcap ROS 2 decoder and rclpy.

Checks the node's topic names and types, one pose per frame, strictly increasing stamps equal
to the log times (simulation time), the numbers against trajectory.csv (body twist via scipy),
the wave grids against an independently rebuilt ocean, and the offered QoS in metadata.yaml.
"""
import glob
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import yaml

from ship_sim.config import Config
from ship_sim.io.trajectory import load_trajectory

FRAMES = 30
SETTINGS = ['ocean.grid_size=32', 'solver.substeps=10', 'wave_height_rate=4.0',
            'hull_rate=2.0']
EXPECTED = {
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/pose': 'geometry_msgs/msg/PoseStamped',
    '/twist': 'geometry_msgs/msg/Twist',
    '/twist_stamped': 'geometry_msgs/msg/TwistStamped',
    '/odom': 'nav_msgs/msg/Odometry',
    '/wrench': 'geometry_msgs/msg/WrenchStamped',
    '/wave_height': 'sensor_msgs/msg/Image',
    '/wave_height/info': 'nav_msgs/msg/MapMetaData',
    '/hull': 'visualization_msgs/msg/Marker',
    '/tf': 'tf2_msgs/msg/TFMessage',
    '/tf_static': 'tf2_msgs/msg/TFMessage',
}


@pytest.fixture(scope='module')
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp('run')
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--params-file',
               'config/torus.yaml', '--params-file', 'config/sea_mild.yaml',
               '--frames', str(FRAMES), '--out', str(out), '--quiet']
    for setting in SETTINGS:
        command += ['--set', setting]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=root)
    assert result.returncode == 0, result.stderr
    return out


def _rosbags_messages(bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores
    messages = {}
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for connection, log_time, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                (log_time, reader.deserialize(raw, connection.msgtype), raw))
    return types, messages


def _stamp(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def test_rosbags_reads_the_node_topics_one_pose_per_frame(run_dir):
    types, messages = _rosbags_messages(run_dir / 'bag')
    assert types == EXPECTED
    trajectory = load_trajectory(str(run_dir / 'trajectory.csv'))
    assert trajectory.frames == FRAMES + 1
    for topic in ('/clock', '/pose', '/twist', '/odom', '/wrench', '/tf'):
        assert len(messages[topic]) == FRAMES + 1, topic
    times = np.array([t for t, _, _ in messages['/pose']])
    assert np.all(np.diff(times) > 0)
    assert np.array_equal(times, np.round(trajectory.time * 1e9).astype(np.int64))
    for topic in ('/pose', '/odom', '/wrench', '/wave_height', '/hull'):
        stamps = [_stamp(m) for _, m, _ in messages[topic]]
        assert stamps == [t for t, _, _ in messages[topic]], topic   # stamp = log time
        assert np.all(np.diff(stamps) > 0), topic
    clocks = [m.clock.sec * 10**9 + m.clock.nanosec for _, m, _ in messages['/clock']]
    assert clocks == list(times)
    # 1.5 s at 4 Hz: t = 0, 0.25, ..., 1.5; the hull at 2 Hz: 0, 0.5, 1.0, 1.5
    assert len(messages['/wave_height']) == 7
    assert len(messages['/hull']) == 4
    assert len(messages['/wave_height/info']) == 1


def test_message_numbers_match_the_trajectory(run_dir):
    _, messages = _rosbags_messages(run_dir / 'bag')
    trajectory = load_trajectory(str(run_dir / 'trajectory.csv'))
    config = Config.load([str(run_dir / 'params.yaml')])
    for k in (0, 11, FRAMES):
        pose = messages['/pose'][k][1].pose
        assert pose.position.z == pytest.approx(trajectory.position[k, 2], abs=1e-12)
        q = [pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w]
        assert np.allclose(q, trajectory.orientation[k], atol=1e-12)
        body = Rotation.from_quat(trajectory.orientation[k]).inv()
        twist = messages['/twist'][k][1]
        assert np.allclose([twist.linear.x, twist.linear.y, twist.linear.z],
                           body.apply(trajectory.velocity[k]), atol=1e-9)
        assert np.allclose([twist.angular.x, twist.angular.y, twist.angular.z],
                           body.apply(trajectory.angular_velocity[k]), atol=1e-9)
        odom = messages['/odom'][k][1]
        assert odom.header.frame_id == 'odom' and odom.child_frame_id == 'base_link'
        assert odom.twist.twist.linear.x == pytest.approx(twist.linear.x)
        wrench = messages['/wrench'][k][1]      # in center_of_mass axes (REP 105 body axes)
        assert wrench.header.frame_id == 'center_of_mass'
        force = wrench.wrench.force
        world_force = Rotation.from_quat(trajectory.orientation[k]).apply(
            [force.x, force.y, force.z])
        assert np.allclose(world_force, trajectory.force[k], rtol=1e-12,
                           atol=1e-12 * np.abs(trajectory.force[k]).max())
    # the wave grids: the same seeded ocean rebuilt here (north-up: row 0 = the largest y,
    # column j = x)
    from ship_sim.ocean.surface import OceanSurface
    ocean = OceanSurface(config)
    for log_time, image, _ in messages['/wave_height'][::3]:
        assert image.encoding == '32FC1' and image.height == image.width == 32
        grid = np.frombuffer(image.data.tobytes(), dtype='<f4' if not image.is_bigendian
                             else '>f4').reshape(32, 32)[::-1]
        truth = ocean.height_grid(log_time * 1e-9) + ocean.sea_level
        assert np.allclose(grid, truth, atol=1e-5)
    info = messages['/wave_height/info'][0][1]
    assert info.resolution == pytest.approx(400.0 / 32)
    assert info.width == info.height == 32
    # the hull marker: mesh coordinates in base_link, frame-locked, placed by /tf
    marker = messages['/hull'][1][1]
    assert marker.type == 11 and len(marker.points) % 3 == 0
    assert marker.header.frame_id == 'base_link' and marker.frame_locked
    assert (marker.pose.position.x, marker.pose.position.z, marker.pose.orientation.w) == \
        (0.0, 0.0, 1.0)


def test_mcap_ros2_decoder_reads_the_same_bag(run_dir):
    from mcap_ros2.reader import read_ros2_messages
    files = glob.glob(str(run_dir / 'bag' / '*.mcap'))
    assert len(files) == 1
    seen, last = {}, {}
    for message in read_ros2_messages(files[0]):
        topic = message.channel.topic
        assert message.schema.name == EXPECTED[topic]
        seen[topic] = seen.get(topic, 0) + 1
        assert message.log_time_ns > last.get(topic, -1)
        last[topic] = message.log_time_ns
        if topic == '/pose':
            stamp = message.ros_msg.header.stamp
            assert stamp.sec * 10**9 + stamp.nanosec == message.log_time_ns
    assert seen['/pose'] == FRAMES + 1 and seen['/wave_height'] == 7
    assert set(seen) == set(EXPECTED)


def test_rclpy_deserialises_the_recorded_bytes(run_dir):
    rclpy_serialization = pytest.importorskip('rclpy.serialization')
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Odometry
    from rosbags.typesys import get_typestore, Stores
    typestore = get_typestore(Stores.ROS2_JAZZY)
    _, messages = _rosbags_messages(run_dir / 'bag')
    for topic, cls in (('/pose', PoseStamped), ('/odom', Odometry)):
        _, ours, raw = messages[topic][7]
        theirs = rclpy_serialization.deserialize_message(bytes(raw), cls)
        # rclpy's own bytes (its padding bytes are not zeroed) decode to the same message
        again = typestore.deserialize_cdr(rclpy_serialization.serialize_message(theirs),
                                          ours.__msgtype__)
        assert bytes(typestore.serialize_cdr(again, ours.__msgtype__)) == bytes(raw), topic
        if topic == '/pose':
            assert theirs.pose.position.z == ours.pose.position.z
        else:
            assert theirs.twist.twist.linear.x == ours.twist.twist.linear.x
            assert theirs.child_frame_id == 'base_link'


def test_metadata_is_rosbag2_version_9_mcap_with_offered_qos(run_dir):
    metadata = yaml.safe_load((run_dir / 'bag' / 'metadata.yaml').read_text())
    info = metadata['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['starting_time']['nanoseconds_since_epoch'] == 0
    assert info['duration']['nanoseconds'] == int(round(FRAMES / 20.0 * 1e9))
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert topics['/pose']['message_count'] == FRAMES + 1
    for name, topic in topics.items():
        profiles = topic['topic_metadata']['offered_qos_profiles']
        assert len(profiles) == 1 and profiles[0]['reliability'] == 'reliable'
        latched = name in ('/wave_height/info', '/hull', '/tf_static')
        assert profiles[0]['durability'] == ('transient_local' if latched else 'volatile')
        assert topic['topic_metadata']['type_description_hash'].startswith('RIHS01_')


def test_no_bag_flag_skips_the_bag(tmp_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', '2', '--out', str(tmp_path),
         '--no-bag', '--no-plots', '--quiet', '--set', 'ocean.grid_size=16', '--set',
         'solver.substeps=2'], capture_output=True, text=True, timeout=300, cwd=root)
    assert result.returncode == 0, result.stderr
    assert not (tmp_path / 'bag').exists() and not (tmp_path / 'motion.png').exists()
    assert (tmp_path / 'summary.json').exists() and (tmp_path / 'trajectory.csv').exists()
