"""config/ship_sim.rviz against the node's contract: frames and topics with matching QoS.

RViz cannot run here; this checks what RViz would read: the fixed frame is the node's world
frame, the orbit camera follows the body frame, and every display subscribes to a topic of
the topic table with the type RViz's display expects and a QoS that connects (a latched
marker needs a transient-local subscriber to get the message sent before RViz started).
"""
import pathlib

import yaml

from ship_sim.config import Config
from ship_sim.ros.topics import PUBLISHED_BY_NAME

ROOT = pathlib.Path(__file__).resolve().parents[2]
DISPLAY_TYPES = {'rviz_default_plugins/Marker': 'visualization_msgs/msg/Marker',
                 'rviz_default_plugins/Pose': 'geometry_msgs/msg/PoseStamped',
                 'rviz_default_plugins/Odometry': 'nav_msgs/msg/Odometry',
                 'rviz_default_plugins/Image': 'sensor_msgs/msg/Image'}


def test_the_rviz_config_shows_the_node_topics_in_its_frames():
    rviz = yaml.safe_load((ROOT / 'config' / 'ship_sim.rviz').read_text())
    manager = rviz['Visualization Manager']
    config = Config()
    assert manager['Global Options']['Fixed Frame'] == config['frame_id']
    assert manager['Views']['Current']['Target Frame'] == config['child_frame_id']
    displays = {d['Class']: d for d in manager['Displays'] if 'Topic' not in d}
    assert 'rviz_default_plugins/TF' in displays
    topics = {}
    for display in manager['Displays']:
        if 'Topic' not in display:
            continue
        subscription = display['Topic']
        topic = PUBLISHED_BY_NAME[subscription['Value'].lstrip('/')]
        assert DISPLAY_TYPES[display['Class']] == topic.type, display['Name']
        assert subscription['Reliability Policy'] == 'Reliable'
        durability = 'Transient Local' if topic.qos.transient_local else 'Volatile'
        assert subscription['Durability Policy'] == durability, display['Name']
        topics[topic.name] = display
    assert set(topics) == {'sea', 'hull', 'pose', 'odom', 'wave_height'}
