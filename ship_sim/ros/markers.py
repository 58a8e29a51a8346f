"""The node's 3-D markers for RViz and Foxglove (imports message packages, not rclpy).

* :func:`hull_marker` -- the render mesh as a ``TRIANGLE_LIST`` in ``child_frame_id``
  (``base_link``, the mesh origin), in mesh coordinates and ``frame_locked``: RViz re-places it
  with every transform of ``/tf``, so the hull moves at the pose rate although the marker itself
  is latched and only re-sent at ``hull_rate``.
* :func:`sea_marker` -- the sea around the ship (:func:`ship_sim.io.sea_view.sea_mesh`) as a
  ``TRIANGLE_LIST`` in ``frame_id`` (``odom``), one colour per vertex by height.

A triangle list repeats each shared vertex up to six times; the messages hold one ``Point``
(and one ``ColorRGBA``) per distinct vertex and reference it from every corner, which rclpy
serialises by value.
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

# Marker ids within the node's namespace (``ns`` = node name).
HULL_ID = 0
SEA_ID = 1


def _triangle_list(ns: str, marker_id: int) -> Marker:
    marker = Marker(ns=ns, id=marker_id, type=Marker.TRIANGLE_LIST, action=Marker.ADD)
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = marker.scale.z = 1.0
    marker.lifetime = Duration()            # 0: until replaced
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


def sea_marker(grid: np.ndarray, ocean: Any, center: Any, config: Mapping[str, Any],
               ns: str) -> Marker:
    """The sea window of ``grid`` (heights incl. sea level) around ``center`` in ``frame_id``."""
    mesh = sea_mesh(grid, ocean.cell_size, center, config['sea_view.size'],
                    config['sea_view.resolution'])
    colors = height_colors(mesh.vertices[:, 2], ocean.sea_level, ocean.hs_grid)
    points = [Point(x=x, y=y, z=z) for x, y, z in mesh.vertices.tolist()]
    rgba = [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in colors.tolist()]
    corners = mesh.triangles.ravel().tolist()
    marker = _triangle_list(ns, SEA_ID)
    marker.header.frame_id = config['frame_id']
    marker.color.a = 1.0
    marker.points = [points[k] for k in corners]
    marker.colors = [rgba[k] for k in corners]
    return marker
