"""Simulation state -> plain numbers for ROS 2 messages (no rclpy here).

The node (:mod:`ship_sim.ros.publishing`) and the offline bag writer (:mod:`ship_sim.io.bag`)
both build their messages from these functions, so a live run and a recorded run carry the
same numbers:

* :func:`body_twist` -- the twist in the body frame (``child_frame_id``, REP 105);
* :data:`ODOM_POSE_COVARIANCE` / :data:`ODOM_TWIST_COVARIANCE` -- what a ground-truth
  simulator reports as uncertainty;
* :func:`grid_image` / :func:`grid_geometry` -- the wave-height grid as a north-up ``32FC1``
  image (row 0 = the northern edge) and the ``nav_msgs/MapMetaData`` numbers that anchor it
  in the world frame;
* :func:`hull_triangles` / :data:`HULL_COLOR` -- the render mesh as a ``Marker.TRIANGLE_LIST``
  point list, and its colour;
* :func:`check_pose_target` / :func:`check_velocity_target` -- validation of incoming targets
  (NaN and Inf cross DDS untouched, so every message is checked here).

Quaternions are ``(x, y, z, w)`` (ROS order) and rotate body -> world.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import sys
from typing import Optional, Sequence

import numpy as np

from ship_sim.errors import ShipSimError
from ship_sim.geometry.rotation import rotation_matrix, yaw_from_quaternion

# A ground-truth simulator knows its state exactly; an all-zero covariance is, however, not
# positive definite and filters that invert it (robot_localization) refuse it.  We report a
# tiny diagonal: 1e-9 m^2 for positions, 1e-9 rad^2 for angles, (m/s)^2 and (rad/s)^2 for the
# twist -- "known to about 30 micrometres", i.e. exact for any consumer.
GROUND_TRUTH_VARIANCE = 1.0e-9
ODOM_POSE_COVARIANCE: tuple[float, ...] = tuple(
    GROUND_TRUTH_VARIANCE if i % 7 == 0 else 0.0 for i in range(36))
ODOM_TWIST_COVARIANCE: tuple[float, ...] = ODOM_POSE_COVARIANCE

# Sanity bounds for incoming targets (anything beyond is a unit mistake or garbage).
MAX_TARGET_DISTANCE = 1.0e6   # m from the world origin
MAX_TARGET_SPEED = 1.0e3      # m/s (or rad/s for the ignored angular part)
QUATERNION_TOLERANCE = 1.0e-3  # allowed | |q| - 1 |

# The hull marker's colour (r, g, b, a): a light grey, opaque.
HULL_COLOR = (0.8, 0.8, 0.8, 1.0)


class TargetRejected(ShipSimError):
    """An incoming target message was refused (one sentence says why)."""


def body_twist(orientation: Sequence[float], velocity: Sequence[float],
               angular_velocity: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """World velocity (m/s) and angular velocity (rad/s) expressed in the body frame.

    ``v_body = R^T v_world`` and ``omega_body = R^T omega_world`` with ``R`` the body -> world
    rotation: what ``nav_msgs/Odometry.twist`` (in ``child_frame_id``) carries.
    """
    rotation = rotation_matrix(orientation)
    return (rotation.T @ np.asarray(velocity, dtype=float),
            rotation.T @ np.asarray(angular_velocity, dtype=float))


def world_points(model_points: np.ndarray, center_of_mass: Sequence[float],
                 position: Sequence[float], orientation: Sequence[float]) -> np.ndarray:
    """Model-frame points moved by the rigid transform (thesis 2.6): ``p + R (x - c)``."""
    rotation = rotation_matrix(orientation)
    offset = np.asarray(model_points, dtype=float) - np.asarray(center_of_mass, dtype=float)
    return offset @ rotation.T + np.asarray(position, dtype=float)


def draft(world_vertices: np.ndarray, sea_level: float) -> float:
    """Keel depth below the mean sea surface (m): ``sea_level - min z`` (negative = airborne)."""
    return float(sea_level - np.min(np.asarray(world_vertices)[:, 2]))


@dataclass(frozen=True)
class GridImage:
    """Fields of a ``sensor_msgs/Image`` (``32FC1``) holding a height grid."""

    height: int          # rows: image row r = grid row (y index) i = N - 1 - r
    width: int           # columns: image column = grid column (x index) j
    encoding: str
    is_bigendian: int
    step: int            # bytes per row
    data: bytes


def grid_image(grid: np.ndarray) -> GridImage:
    """Encode an (N, N) height grid (m; row i = y, column j = x) as a north-up ``32FC1`` image.

    An image's row 0 is its top (``sensor_msgs/Image``, every image viewer), so north (+y) is
    up when row r holds grid row N - 1 - r: image pixel (r, j) is world x = j L/N,
    y = (N - 1 - r) L/N, east to the right.  Row-major float32 in the machine's byte order
    (``is_bigendian`` says which), ready to assign to ``Image.data`` without a Python list.
    """
    values = np.asarray(grid, dtype=np.float32)
    if values.ndim != 2:
        raise ValueError(f'a height grid must be 2-D, got shape {values.shape}')
    values = np.ascontiguousarray(values[::-1])   # north-up: the last grid row on top
    rows, columns = values.shape
    return GridImage(height=rows, width=columns, encoding='32FC1',
                     is_bigendian=int(sys.byteorder == 'big'), step=4 * columns,
                     data=values.tobytes())


def decode_grid_image(height: int, width: int, step: int, is_bigendian: int,
                      data: bytes) -> np.ndarray:
    """Inverse of :func:`grid_image`: the (height, width) float32 grid (row i = y index) of a
    north-up ``32FC1`` image."""
    dtype = np.dtype('>f4' if is_bigendian else '<f4')
    rows = np.frombuffer(bytes(data), dtype=np.uint8).reshape(height, step)
    return rows[::-1, :4 * width].copy().view(dtype).reshape(height, width)


@dataclass(frozen=True)
class GridGeometry:
    """Numbers of the ``nav_msgs/MapMetaData`` published beside the grid."""

    resolution: float    # m per cell, L / N
    width: int           # cells along x (N)
    height: int          # cells along y (N)
    # world position of grid node (0, 0), the south-west corner (the image's bottom-left
    # pixel, row N - 1, column 0): (0, 0, sea_level)
    origin: tuple[float, float, float]


def grid_geometry(grid_size: int, patch_size: float, sea_level: float) -> GridGeometry:
    """Geometry of the periodic patch: cell (i, j) at world x = j L/N, y = i L/N."""
    return GridGeometry(resolution=float(patch_size) / int(grid_size), width=int(grid_size),
                        height=int(grid_size), origin=(0.0, 0.0, float(sea_level)))


def hull_triangles(world_vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Corner points (3 F, 3) of every face, in order: a ``Marker.TRIANGLE_LIST`` point list."""
    return np.asarray(world_vertices, dtype=float)[np.asarray(faces, dtype=np.int64)].reshape(
        -1, 3)


def _finite_vector(values: Sequence[float], what: str) -> np.ndarray:
    vector = np.asarray([float(v) for v in values], dtype=float)
    if not np.all(np.isfinite(vector)):
        raise TargetRejected(f'{what} must be finite, got {_fmt_vector(vector)}.')
    return vector


def _fmt_vector(vector: np.ndarray) -> str:
    return '[' + ', '.join(f'{v:g}' for v in vector) + ']'


def _check_frame(frame: str, expected_frame: str, what: str) -> None:
    if frame not in ('', expected_frame):
        raise TargetRejected(
            f"{what} must be in frame '{expected_frame}' (or empty), got {frame[:64]!r}.")


@dataclass(frozen=True)
class PoseTarget:
    """A validated target pose: centre-of-mass position (m, world) and yaw (rad)."""

    position: np.ndarray
    yaw: float


def check_pose_target(position: Sequence[float], orientation: Sequence[float], frame: str,
                      expected_frame: str, max_distance: float = MAX_TARGET_DISTANCE,
                      tolerance: float = QUATERNION_TOLERANCE) -> PoseTarget:
    """Validate a ``target_pose``; raise :class:`TargetRejected` with one sentence if bad.

    Checks: frame id ``expected_frame`` or empty; finite position within ``max_distance`` (m)
    of the origin; finite quaternion ``(x, y, z, w)`` with ``| |q| - 1 | <= tolerance``.
    """
    _check_frame(frame, expected_frame, 'target_pose')
    point = _finite_vector(position, 'target_pose position')
    distance = math.hypot(*point)
    if distance > max_distance:
        raise TargetRejected(
            f'target_pose position must lie within {max_distance:g} m of the origin, got '
            f'{distance:g} m.')
    quaternion = _finite_vector(orientation, 'target_pose orientation')
    norm = math.hypot(*quaternion)
    if abs(norm - 1.0) > tolerance:
        raise TargetRejected(
            f'target_pose orientation must be a unit quaternion, got norm {norm:g}.')
    return PoseTarget(position=point, yaw=yaw_from_quaternion(quaternion / norm))


def check_velocity_target(linear: Sequence[float], angular: Sequence[float], frame: Optional[str],
                          expected_frame: str, max_speed: float = MAX_TARGET_SPEED
                          ) -> np.ndarray:
    """Validate a ``target_velocity``; return the linear part (m/s, world) or raise.

    ``frame`` is ``None`` for an unstamped ``Twist``.  The angular part is not used (the
    heading controller steers yaw from ``target_pose``) but must be finite too.
    """
    if frame is not None:
        _check_frame(frame, expected_frame, 'target_velocity')
    velocity = _finite_vector(linear, 'target_velocity linear')
    _finite_vector(angular, 'target_velocity angular')
    speed = math.hypot(*velocity)
    if speed > max_speed:
        raise TargetRejected(
            f'target_velocity speed must be at most {max_speed:g} m/s, got {speed:g} m/s.')
    return velocity
