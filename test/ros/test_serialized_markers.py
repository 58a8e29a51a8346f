"""The hull and sea markers' serialised bytes (:mod:`ship_sim.ros.serialized`) read back by two
deserialisers: rclpy's (the message equal, field by field, to the message objects of
:func:`ship_sim.ros.markers.sea_marker` / :func:`~ship_sim.ros.markers.hull_marker` sent
through rclpy's own serialiser), and
rosbags' CDR reader (a second library, no rclpy code).  Not byte for byte: the middleware leaves
CDR's alignment padding uninitialised."""
import pytest

pytest.importorskip('rclpy')

from builtin_interfaces.msg import Time  # noqa: E402, I100
import numpy as np  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.ocean.surface import OceanSurface  # noqa: E402
from ship_sim.ros import markers  # noqa: E402
from ship_sim.ros.serialized import SerializedMessage  # noqa: E402

CONFIG = Config({'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
                 'ocean.significant_wave_height': 0.54, 'sea_view.size': 30.0})


def _rosbags(data: bytes):
    from rosbags.typesys import get_typestore, Stores
    return get_typestore(Stores.ROS2_JAZZY).deserialize_cdr(data, 'visualization_msgs/msg/Marker')


def _wire(message):
    """``message`` as a subscriber gets it from rclpy (float32 fields rounded)."""
    return deserialize_message(serialize_message(message), type(message))


def _stamped(marker, stamp):
    marker.header.stamp = stamp
    return marker


def test_the_sea_bytes_are_the_sea_marker_serialised_frame_after_frame():
    ocean = OceanSurface(CONFIG)
    serialized = None
    for t, center, stamp in ((0.0, (3.0, -7.0), Time(sec=0, nanosec=0)),
                             (1.25, (41.0, 12.5), Time(sec=1, nanosec=250_000_000)),
                             (2.5, (-60.0, 8.0), Time(sec=2_000_000_000, nanosec=999_999_999))):
        grid = ocean.sea_level + ocean.height_grid(t)
        points, colors = markers.sea_corners(grid, ocean, center, CONFIG)
        if serialized is None:        # one layout for all three frames: made once
            serialized = markers.serialized_sea(len(points), CONFIG, 'ship_sim')
        serialized.write('stamp', (stamp.sec, stamp.nanosec))
        serialized.write('points', points)
        serialized.write('colors', colors)
        data = serialized.data()
        message = _stamped(markers.sea_marker(grid, ocean, center, CONFIG, 'ship_sim'), stamp)
        assert deserialize_message(data, Marker) == _wire(message)   # every field equal
        read = _rosbags(data)
        assert (read.header.stamp.sec, read.header.stamp.nanosec) == (stamp.sec, stamp.nanosec)
        assert read.header.frame_id == CONFIG['frame_id'] and read.type == Marker.TRIANGLE_LIST
        assert (read.ns, read.id) == ('ship_sim', markers.SEA_ID)
        np.testing.assert_array_equal([(p.x, p.y, p.z) for p in read.points], points)
        np.testing.assert_array_equal([(c.r, c.g, c.b, c.a) for c in read.colors], colors)
        assert np.ptp(points[:, 2]) > 0.05 and len(points) % 3 == 0


def test_the_hull_bytes_are_the_hull_marker_serialised_with_its_stamp():
    hull = load_hull(CONFIG)
    serialized = markers.serialized_hull(hull, CONFIG, 'ship_sim')
    for stamp in (Time(sec=3, nanosec=5), Time(sec=70_000, nanosec=123_456_789)):
        serialized.write('stamp', (stamp.sec, stamp.nanosec))
        data = serialized.data()
        assert deserialize_message(data, Marker) == _wire(_stamped(
            markers.hull_marker(hull, CONFIG, 'ship_sim'), stamp))
        read = _rosbags(data)
        assert read.frame_locked and read.header.frame_id == CONFIG['child_frame_id']
        assert (read.header.stamp.sec, read.header.stamp.nanosec) == (stamp.sec, stamp.nanosec)
        expected = np.asarray(hull.render_vertices)[np.asarray(hull.render_faces)].reshape(-1, 3)
        np.testing.assert_array_equal([(p.x, p.y, p.z) for p in read.points], expected)


def test_a_block_the_message_does_not_hold_is_refused_in_one_sentence():
    def build(blocks):      # ignores its 'points' block: the bytes cannot hold it
        return Marker(ns='x')
    with pytest.raises(ValueError) as error:
        SerializedMessage(build, {'points': ((4, 3), np.float64)})
    assert "'points'" in str(error.value) and 'nowhere' in str(error.value)
    assert '\n' not in str(error.value)
