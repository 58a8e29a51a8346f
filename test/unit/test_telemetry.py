"""telemetry: message numbers checked against scipy's rotations and hand-computed layouts."""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.geometry import rotation
from ship_sim.ros import telemetry
from ship_sim.ros.telemetry import TargetRejected

RNG = np.random.default_rng(20261214)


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


def test_grid_image_layout_rows_are_y_columns_are_x():
    n, patch = 8, 40.0
    x = np.arange(n) * patch / n
    y = np.arange(n) * patch / n
    grid = 0.01 * x[None, :] + 1.0 * y[:, None]  # heights tell x and y apart
    image = telemetry.grid_image(grid)
    assert (image.height, image.width, image.step, image.encoding) == (n, n, 4 * n, '32FC1')
    # Decode independently: row-major float32 in the stated byte order.
    dtype = '>f4' if image.is_bigendian else '<f4'
    raw = np.frombuffer(image.data, dtype=dtype).reshape(n, n)
    i, j = 5, 2  # cell (i, j) at x = j L/N = 10 m, y = i L/N = 25 m
    assert raw[i, j] == pytest.approx(0.01 * 10.0 + 25.0, rel=1e-6)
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
