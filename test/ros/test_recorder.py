"""`ship-sim record` of a live `ship_sim_node` (both processes on an isolated ROS domain).

The bag is read back by rosbags and by the mcap ROS 2 decoder: the graph's type names, the
latched wave_height/info received although recording started late (adapted QoS), one pose
per simulated frame (stamps 1/frame_rate apart: none lost, none repeated), and the
publishers' offered QoS in metadata.yaml.
"""
import glob
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

pytest.importorskip('rclpy')

ROOT = pathlib.Path(__file__).resolve().parents[2]
FRAME_NS = 50_000_000  # 20 fps


@pytest.fixture
def live_node(rig):
    """A node process reporting its status; the environment of its domain, for the recorder."""
    process = rig.process(script='ship_sim_node', args=[
        '--params-file', str(ROOT / 'config' / 'torus.yaml'),
        '--params-file', str(ROOT / 'config' / 'sea_mild.yaml'),
        '-p', 'ocean.grid_size:=32', '-p', 'solver.substeps:=10', '-p', 'status_period:=0.5'])
    assert rig.spin_until(lambda: 't = ' in process.output() or not process.running(), 600.0)
    assert process.running(), process.output()
    assert 't = ' in process.output(), 'the node never reported a status'
    return rig.env


def test_record_a_live_node_and_read_it_back_twice(live_node, tmp_path):
    bag = tmp_path / 'bag'
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'record', 'pose', 'odom', '/clock',
         'wave_height/info', 'hull', '--out', str(bag), '--duration', '8'],
        cwd=ROOT, env=live_node, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr

    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores
    stamps, types, counts = [], {}, {}
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for connection, _, raw in reader.messages():
            counts[connection.topic] = counts.get(connection.topic, 0) + 1
            if connection.topic == '/pose':
                msg = reader.deserialize(raw, connection.msgtype)
                stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
    assert types == {'/pose': 'geometry_msgs/msg/PoseStamped', '/odom': 'nav_msgs/msg/Odometry',
                     '/clock': 'rosgraph_msgs/msg/Clock',
                     '/wave_height/info': 'nav_msgs/msg/MapMetaData',
                     '/hull': 'visualization_msgs/msg/Marker'}
    assert counts['/wave_height/info'] == 1   # latched: delivered to a late subscriber
    assert counts['/hull'] >= 1
    # 8 s of wall time at 20 fps real time, less the recorder's start and discovery on a
    # loaded machine: at least 2 s of frames
    assert len(stamps) > 40
    steps = np.diff(stamps)
    assert np.all(steps == FRAME_NS), np.unique(steps)  # one pose per frame, none lost

    from mcap_ros2.reader import read_ros2_messages
    (mcap_file,) = glob.glob(str(bag / '*.mcap'))
    decoded = [m for m in read_ros2_messages(mcap_file, topics=['/pose'])]
    assert [m.schema.name for m in decoded[:1]] == ['geometry_msgs/msg/PoseStamped']
    assert [m.ros_msg.header.stamp.sec * 10**9 + m.ros_msg.header.stamp.nanosec
            for m in decoded] == stamps
    log_times = [m.log_time_ns for m in decoded]
    assert np.all(np.diff(log_times) >= 0)

    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['version'] == 9 and metadata['storage_identifier'] == 'mcap'
    qos = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles'][0]
           for t in metadata['topics_with_message_count']}
    assert qos['/wave_height/info']['durability'] == 'transient_local'
    assert qos['/pose']['durability'] == 'volatile'
    assert qos['/pose']['reliability'] == 'reliable'


def test_ctrl_c_closes_a_complete_bag(live_node, tmp_path):
    bag = tmp_path / 'bag'
    err_path = tmp_path / 'record.err'
    with open(err_path, 'w') as err_file:
        process = subprocess.Popen(
            [sys.executable, '-m', 'ship_sim.cli', 'record', 'pose', '--out', str(bag)],
            cwd=ROOT, env=live_node, stdout=subprocess.PIPE, stderr=err_file, text=True)
        try:
            # wait until the recorder has discovered /pose (slow on a loaded machine), then
            # let it record for 3 s
            deadline = time.monotonic() + 60
            while (time.monotonic() < deadline and process.poll() is None
                   and 'recording /pose' not in err_path.read_text()):
                time.sleep(0.2)
            time.sleep(3.0)
            process.send_signal(signal.SIGINT)
            out, _ = process.communicate(timeout=30)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
    err = err_path.read_text()
    assert 'recording /pose' in err, err
    assert process.returncode == 0, err
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    (topic,) = metadata['topics_with_message_count']
    assert topic['topic_metadata']['name'] == '/pose' and topic['message_count'] > 10
    assert f"/pose: {topic['message_count']}" in out


def test_record_refuses_an_existing_bag_directory(tmp_path):
    pytest.importorskip('rclpy')
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'record', '--out', str(tmp_path),
         '--duration', '0.1'], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and 'exists already' in result.stderr
