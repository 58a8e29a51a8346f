"""The sea around the ship as a triangle mesh for viewers (no rclpy here).

:func:`sea_mesh` cuts a square window of side ``sea_view.size`` out of the FFT height grid
(:meth:`ship_sim.dynamics.simulation.Simulation.wave_height_grid`), centred on the ship and
wrapped periodically, with one vertex every ``k`` grid nodes (``k`` = ``sea_view.resolution``
rounded to whole ocean cells, at least one).  Vertices sit exactly on grid nodes, so their
heights are the grid's own numbers (no interpolation) and the window snaps from node to node
as the ship moves, instead of sliding over the waves.  Grid layout (``ship_sim/ocean/
surface.py``): node (i, j) at world ``x = j L/N``, ``y = i L/N``.

:func:`height_colors` colours the vertices by height: deep blue in the troughs to pale foam on
the crests, scaled by the sea's significant wave height so colours do not flicker from frame
to frame.  The ROS sea marker (:mod:`ship_sim.ros.markers`) and the Rerun output
(:mod:`ship_sim.io.rerun_log`) both draw this mesh.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

# Colour ramp (r, g, b) from the trough (u = 0) to the crest (u = 1).
TROUGH_COLOR = (0.02, 0.16, 0.38)
CREST_COLOR = (0.80, 0.90, 0.97)
# Vertices per side are capped (a 513 x 513 window is 1.6 M marker points already).
MAX_VERTICES_PER_SIDE = 513


@dataclass(frozen=True)
class SeaMesh:
    """A triangulated patch of sea surface in the world frame."""

    vertices: np.ndarray     # (V, 3) world x, y, z (m), z incl. ocean.sea_level
    triangles: np.ndarray    # (T, 3) vertex indices, counter-clockwise seen from above (+z)
    rows: np.ndarray         # (n,) grid row index i (unwrapped) of each vertex row (along y)
    columns: np.ndarray      # (n,) grid column index j (unwrapped) of each vertex column (x)


def node_stride(resolution: float, cell_size: float) -> int:
    """Grid nodes between neighbouring vertices: ``resolution`` (m) in whole cells, >= 1."""
    return max(1, int(round(float(resolution) / float(cell_size)))) if resolution > 0 else 1


def vertices_per_side(size: float, resolution: float, cell_size: float) -> int:
    """Vertices along one side of a window of side ``size`` (m): 2 m + 1, m = ceil(size / 2 d)."""
    spacing = node_stride(resolution, cell_size) * float(cell_size)
    return 2 * int(math.ceil(0.5 * float(size) / spacing)) + 1


def sea_mesh(grid: np.ndarray, cell_size: float, center: Sequence[float], size: float,
             resolution: float) -> SeaMesh:
    """The window of ``grid`` (N x N heights incl. sea level, m) around ``center`` (x, y, m).

    ``size`` is the window's side (m; rounded up to whole vertex spacings), ``resolution``
    the vertex spacing (m; rounded to whole cells of ``cell_size``, 0 = one cell).
    """
    grid = np.asarray(grid)
    n = grid.shape[0]
    stride = node_stride(resolution, cell_size)
    spacing = stride * float(cell_size)
    half = (vertices_per_side(size, resolution, cell_size) - 1) // 2
    offsets = np.arange(-half, half + 1)
    columns = (int(round(float(center[0]) / spacing)) + offsets) * stride
    rows = (int(round(float(center[1]) / spacing)) + offsets) * stride
    heights = grid[np.ix_(rows % n, columns % n)]            # periodic patch
    x, y = np.meshgrid(columns * float(cell_size), rows * float(cell_size))
    vertices = np.column_stack([x.ravel(), y.ravel(), heights.ravel()]).astype(float)
    side = offsets.size
    corner = (np.arange(side - 1)[:, None] * side + np.arange(side - 1)[None, :]).ravel()
    # quad (a, b): v00 = corner, v01 = +x, v10 = +y, v11 = +x +y; two CCW triangles from above
    v00, v01, v10, v11 = corner, corner + 1, corner + side, corner + side + 1
    triangles = np.concatenate([np.column_stack([v00, v01, v11]),
                                np.column_stack([v00, v11, v10])]).astype(np.int64)
    return SeaMesh(vertices=vertices, triangles=triangles, rows=rows, columns=columns)


def height_colors(heights: np.ndarray, sea_level: float, significant_wave_height: float
                  ) -> np.ndarray:
    """(V, 3) colours in [0, 1]: the ramp at u = 1/2 + (z - sea_level) / (2 Hs), clipped."""
    scale = 2.0 * max(float(significant_wave_height), 1.0e-3)
    u = np.clip(0.5 + (np.asarray(heights, dtype=float) - float(sea_level)) / scale, 0.0, 1.0)
    trough, crest = np.asarray(TROUGH_COLOR), np.asarray(CREST_COLOR)
    return trough[None, :] + u[:, None] * (crest - trough)[None, :]
