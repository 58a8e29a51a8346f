"""The node's 3-D markers for RViz and Foxglove (imports message packages, not rclpy).

* :func:`hull_marker` -- the render mesh as a ``TRIANGLE_LIST`` in ``child_frame_id``
  (``base_link``, the mesh origin), in mesh coordinates and ``frame_locked``: RViz re-places it
  with every transform of ``/tf``, so the hull moves at the pose rate although the marker itself
  is latched and only re-sent at ``hull_rate``.
* :func:`sea_marker` -- the sea around the ship (:func:`ship_sim.io.sea_view.sea_mesh`) as a
  ``TRIANGLE_LIST`` in ``frame_id`` (``odom``), one colour per vertex by height.

A triangle list repeats each shared vertex up to six times.  Each marker exists as a message
(:func:`hull_marker`, :func:`sea_marker`) and as serialised bytes of the same content
(:func:`serialized_hull`, :func:`serialized_sea`: :class:`ship_sim.ros.serialized.
SerializedMessage`), which the node publishes: the bytes are made once per layout and then only
their stamp, points and colours are rewritten, instead of converting thousands of ``Point``
objects for every message.
"""
from __future__ import annotations

from typing import Any, Mapping

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point
import numpy as np
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from ship_sim.io.sea_view import height_colors, sea_mesh
from ship_sim.ros import telemetry
from ship_sim.ros.serialized import SerializedMessage

# Marker ids within the node's namespace (``ns`` = node name).
HULL_ID = 0
SEA_ID = 1
#: ``builtin_interfaces/Time`` as one record: the header stamp's block in serialised markers.
STAMP = np.dtype([('sec', np.int32), ('nanosec', np.uint32)])


def _triangle_list(ns: str, marker_id: int) -> Marker:
    marker = Marker(ns=ns, id=marker_id, type=Marker.TRIANGLE_LIST, action=Marker.ADD)
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = marker.scale.z = 1.0
    marker.lifetime = Duration()            # 0: until replaced
    return marker


def _stamped(marker: Marker, stamp: np.ndarray) -> Marker:
    marker.header.stamp.sec = int(stamp['sec'])
    marker.header.stamp.nanosec = int(stamp['nanosec'])
    return marker


def hull_marker(hull: Any, config: Mapping[str, Any], ns: str) -> Marker:
    """The render mesh in ``child_frame_id``: mesh coordinates, identity pose, frame-locked."""
    marker = _triangle_list(ns, HULL_ID)
    marker.header.frame_id = config['child_frame_id']
    marker.frame_locked = True
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = telemetry.HULL_COLOR
    corners = telemetry.hull_triangles(hull.render_vertices, hull.render_faces)
    marker.points = [Point(x=x, y=y, z=z) for x, y, z in corners.tolist()]
    return marker


def serialized_hull(hull: Any, config: Mapping[str, Any], ns: str) -> SerializedMessage:
    """:func:`hull_marker` serialised, its block ``stamp`` (:data:`STAMP`) writable."""
    marker = hull_marker(hull, config, ns)
    return SerializedMessage(lambda blocks: _stamped(marker, blocks['stamp']),
                             {'stamp': ((), STAMP)})


def sea_corners(grid: np.ndarray, ocean: Any, center: Any, config: Mapping[str, Any]
                ) -> tuple[np.ndarray, np.ndarray]:
    """The sea window's triangle corners: points (3 T, 3) float64 in ``frame_id`` and their
    colours (3 T, 4) float32 (r, g, b, a), ``grid`` holding heights incl. sea level."""
    mesh = sea_mesh(grid, ocean.cell_size, center, config['sea_view.size'],
                    config['sea_view.resolution'])
    corners = mesh.triangles.ravel()
    colors = np.ones((corners.size, 4), dtype=np.float32)
    colors[:, :3] = height_colors(mesh.vertices[:, 2], ocean.sea_level, ocean.hs_grid)[corners]
    return mesh.vertices[corners], colors


def sea_message(points: np.ndarray, colors: np.ndarray, config: Mapping[str, Any],
                ns: str) -> Marker:
    """The sea marker of the corners :func:`sea_corners` returns, as a message."""
    marker = _triangle_list(ns, SEA_ID)
    marker.header.frame_id = config['frame_id']
    marker.color.a = 1.0
    marker.points = [Point(x=x, y=y, z=z) for x, y, z in points.tolist()]
    marker.colors = [ColorRGBA(r=r, g=g, b=b, a=a) for r, g, b, a in colors.tolist()]
    return marker


def sea_marker(grid: np.ndarray, ocean: Any, center: Any, config: Mapping[str, Any],
               ns: str) -> Marker:
    """The sea window of ``grid`` (heights incl. sea level) around ``center`` in ``frame_id``."""
    points, colors = sea_corners(grid, ocean, center, config)
    return sea_message(points, colors, config, ns)


def serialized_sea(corners: int, config: Mapping[str, Any], ns: str) -> SerializedMessage:
    """The sea marker of ``corners`` corners serialised, with writable blocks ``stamp``
    (:data:`STAMP`), ``points`` (corners, 3) float64 and ``colors`` (corners, 4) float32: what
    :func:`sea_corners` returns."""
    def build(blocks: Mapping[str, np.ndarray]) -> Marker:
        return _stamped(sea_message(blocks['points'], blocks['colors'], config, ns),
                        blocks['stamp'])
    return SerializedMessage(build, {'stamp': ((), STAMP), 'points': ((corners, 3), np.float64),
                                     'colors': ((corners, 4), np.float32)})
