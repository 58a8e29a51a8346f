"""The 3-D view over DDS: the ``sea`` marker, the frame-locked ``hull`` marker, the north-up
``wave_height`` image, and the node's Rerun recording (``rerun_path``).

Truth: an ocean built here from the same parameters (``OceanSurface.sample`` at a vertex's
x, y: the ocean's own sampler, independent of any grid layout); the hull loaded here from
the same parameters (``load_hull``); the image decoded from its raw bytes with numpy.
"""
import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import numpy as np  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.geometry.rotation import rotation_matrix  # noqa: E402
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.ocean.surface import OceanSurface  # noqa: E402
from ship_sim.ros.interfaces import LATCHED_QOS, STATE_QOS  # noqa: E402

# The thesis torus on a small, real sea; the ship away from the origin so the sea window
# wraps around the periodic patch (y < 0).
FAST = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64, 'solver.substeps': 20,
        'status_period': 0.0, 'diagnostics_period': 0.0, 'real_time_factor': 1.0,
        'hull_rate': 0.0, 'wave_height_rate': 0.0, 'sea_view.rate': 0.0,
        'ocean.significant_wave_height': 0.54, 'ship.initial_position': [23.0, -31.0, 0.0]}


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def start(rig, values):
    """A node of FAST and ``values`` in the rig, and the Config the truth is built from."""
    config = Config(dict(FAST, **values))
    return rig.node(config), config


def _vertices(marker):
    return np.array([(p.x, p.y, p.z) for p in marker.points])


def test_sea_marker_matches_the_ocean_and_the_image_is_north_up(rig):
    seas, images = {}, {}
    for kind, name, store in ((Marker, 'sea', seas), (Image, 'wave_height', images)):
        rig.client.create_subscription(
            kind, name, lambda m, store=store: store.setdefault(seconds(m.header.stamp), m),
            STATE_QOS)
    node, config = start(rig, {'sea_view.rate': 4.0, 'wave_height_rate': 4.0,
                               'sea_view.size': 40.0})
    assert rig.spin_until(lambda: len(set(seas) & set(images)) >= 3, 240.0)
    assert node.publishing._marker_bytes['sea'][1] is not None     # sent as serialised bytes
    ocean = OceanSurface(config)
    cell = ocean.cell_size
    n = ocean.grid_size
    for t in sorted(set(seas) & set(images))[-2:]:
        sea, image = seas[t], images[t]
        assert sea.header.frame_id == config['frame_id'] == image.header.frame_id
        assert sea.type == Marker.TRIANGLE_LIST and not sea.frame_locked
        assert len(sea.points) % 3 == 0 and len(sea.colors) == len(sea.points) > 0
        points = _vertices(sea)
        x, y, z = points.T
        # every vertex on an ocean grid node, at the ocean's height there
        np.testing.assert_allclose(x / cell, np.round(x / cell), atol=1e-9)
        np.testing.assert_allclose(y / cell, np.round(y / cell), atol=1e-9)
        np.testing.assert_allclose(z, ocean.sample(x, y, t), atol=1e-5)
        assert np.ptp(z) > 0.05                               # a real sea, not a plane
        # the window: sea_view.size around the ship (its centre of mass), to within a cell
        assert np.ptp(x) >= 40.0 and np.ptp(x) <= 40.0 + 2 * cell
        center = config['ship.initial_position']       # x, y kept at equilibrium start
        assert abs(x.mean() - center[0]) < 3 * cell and abs(y.mean() - center[1]) < 3 * cell
        assert y.min() < 0.0                               # wrapped below y = 0
        # coloured by height: brighter (more red) where higher
        red = np.array([c.r for c in sea.colors])
        order = np.argsort(z, kind='stable')
        assert np.all(np.diff(red[order]) >= -1e-7) and red.max() > red.min()
        # the image, decoded from its bytes: north-up, row r = y index n - 1 - r, column = x
        assert (image.height, image.width, image.encoding) == (n, n, '32FC1')
        raw = np.frombuffer(bytes(image.data), dtype='>f4' if image.is_bigendian else '<f4')
        raw = raw.reshape(n, image.step // 4)[:, :n]
        for r, j in ((0, 0), (0, 17), (5, 40), (n - 1, 0), (n - 1, n - 1)):
            truth = ocean.sample(np.array([j * cell]), np.array([(n - 1 - r) * cell]), t)[0]
            assert raw[r, j] == pytest.approx(truth, abs=1e-5), (r, j)
        # ... so the marker's vertex (x, y) is the image's pixel (n - 1 - y/cell, x/cell)
        rows = (n - 1 - np.round(y / cell).astype(int) % n)
        columns = np.round(x / cell).astype(int) % n
        np.testing.assert_allclose(raw[rows, columns], z, atol=1e-5)


def test_hull_marker_is_latched_frame_locked_in_base_link(rig):
    poses = []
    rig.client.create_subscription(PoseStamped, 'pose', poses.append, STATE_QOS)
    node, config = start(rig, {'hull_rate': 0.01})     # sent at start, then once per 100 s
    assert rig.spin_until(lambda: len(poses) >= 5, 240.0)
    late = []                                       # a late subscriber still gets it
    rig.client.create_subscription(Marker, 'hull', late.append, LATCHED_QOS)
    assert rig.spin_until(lambda: late, 60.0)
    marker = late[0]
    assert node.publishing._marker_bytes['hull'][1] is not None    # sent as serialised bytes
    assert marker.header.frame_id == config['child_frame_id']
    assert marker.frame_locked and marker.type == Marker.TRIANGLE_LIST
    p, q = marker.pose.position, marker.pose.orientation
    assert (p.x, p.y, p.z, q.x, q.y, q.z, q.w) == (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    hull = load_hull(config)                        # the mesh, loaded here
    expected = np.asarray(hull.render_vertices)[np.asarray(hull.render_faces)].reshape(-1, 3)
    np.testing.assert_allclose(_vertices(marker), expected, atol=1e-12)   # mesh coordinates
    # placed by base_link's pose (what /tf carries), the points are the hull in the world:
    # the centre of mass (the model-frame point c) lands on the simulation's centre of mass
    node.paused = True                              # the last pose is then the current state
    rig.spin_for(0.5)
    pose = poses[-1].pose
    rotation = rotation_matrix([pose.orientation.x, pose.orientation.y, pose.orientation.z,
                                pose.orientation.w])
    origin = np.array([pose.position.x, pose.position.y, pose.position.z])
    placed_com = origin + rotation @ np.asarray(hull.center_of_mass)
    assert seconds(poses[-1].header.stamp) == pytest.approx(node.simulation.state.time)
    np.testing.assert_allclose(placed_com, node.simulation.state.position, atol=1e-9)


def test_a_too_large_sea_is_refused_in_one_sentence_and_the_sea_goes_on(rig):
    seas = []
    rig.client.create_subscription(Marker, 'sea', seas.append, STATE_QOS)
    node, _ = start(rig, {'sea_view.rate': 5.0})
    assert rig.spin_until(lambda: len(seas) >= 2, 240.0)
    result = node.set_parameters([Parameter('sea_view.size', value=1.0e5)])[0]
    assert not result.successful
    assert 'sea_view.size' in result.reason and '\n' not in result.reason
    assert node.config['sea_view.size'] == 50.0
    count = len(seas)
    assert rig.spin_until(lambda: len(seas) >= count + 2, 60.0)
    assert node.set_parameters([Parameter('sea_view.size', value=20.0)])[0].successful
    count = len(seas)
    assert rig.spin_until(lambda: len(seas) >= count + 2, 60.0)
    assert np.ptp(_vertices(seas[-1])[:, 0]) < 20.0 + 2 * node.simulation.ocean.cell_size


def test_the_node_writes_a_rerun_recording(rig, tmp_path):
    rerun = pytest.importorskip('rerun')
    path = tmp_path / 'node.rrd'
    poses = []
    rig.client.create_subscription(PoseStamped, 'pose', poses.append, STATE_QOS)
    node, _ = start(rig, {'rerun_path': str(path), 'sea_view.rate': 5.0})
    assert rig.spin_until(lambda: len(poses) >= 20, 240.0)
    frames = node.simulation.state.frame
    rig.destroy(node)                               # closes the recording
    rows = {}
    for chunk in rerun.chunk.RrdReader(str(path)).stream().to_chunks():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    assert {'/world/ship', '/world/ship/hull', '/world/sea', '/world/trajectory',
            '/world/force', '/plots/position', '/plots/force', '/plots/torque'} <= set(rows)
    assert rows['/world/ship'] == frames + 1       # frame 0 (published at start) onwards
