"""The drawn sea (ship_sim/io/sea_view.py): a window of grid nodes around the ship.

Truth: the grid layout of ship_sim/ocean/surface.py (node (i, j) at x = j L/N, y = i L/N),
written here as an analytic field so every vertex height can be recomputed from its x, y;
geometry (every triangle counter-clockwise from above, the triangles tile the square).
"""
import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.io import rerun_log
from ship_sim.io.sea_view import CREST_COLOR, height_colors, sea_mesh, TROUGH_COLOR

N, L = 32, 64.0
CELL = L / N


def _field(x, y):
    """A periodic height field on the patch (period L in x and y), plus a sea level of 0.5."""
    return 0.5 + np.sin(2 * np.pi * x / L) + 0.3 * np.cos(4 * np.pi * y / L)


def _grid():
    j, i = np.meshgrid(np.arange(N), np.arange(N))
    return _field(j * CELL, i * CELL)          # row i = y, column j = x


@pytest.mark.parametrize('center, size, resolution', [
    ((0.0, 0.0), 10.0, 0.0),          # one cell between vertices
    ((17.3, -40.9), 20.0, 4.1),       # wraps below y = 0; 4.1 m -> two cells
    ((300.0, 250.0), 64.0, 6.0),      # far outside the patch: periodic
])
def test_vertices_sit_on_grid_nodes_with_the_fields_heights(center, size, resolution):
    mesh = sea_mesh(_grid(), CELL, center, size, resolution)
    x, y, z = mesh.vertices.T
    np.testing.assert_allclose(z, _field(x, y), atol=1e-12)
    stride = max(1, round(resolution / CELL)) if resolution else 1
    spacing = stride * CELL
    np.testing.assert_allclose(x / spacing, np.round(x / spacing), atol=1e-9)
    # the window covers size around the centre, to within one spacing
    assert x.min() <= center[0] - size / 2 + spacing and x.max() >= center[0] + size / 2 - spacing
    assert y.min() <= center[1] - size / 2 + spacing and y.max() >= center[1] + size / 2 - spacing
    assert abs((x.min() + x.max()) / 2 - center[0]) <= spacing / 2 + 1e-9
    corners = mesh.vertices[mesh.triangles]
    normal_z = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])[:, 2]
    assert np.all(normal_z > 0)                     # counter-clockwise seen from above
    area = 0.5 * normal_z.sum()
    assert area == pytest.approx((x.max() - x.min()) * (y.max() - y.min()), rel=1e-12)


def test_colours_run_from_trough_to_crest_with_height():
    heights = np.array([-5.0, -0.5, 0.0, 0.25, 0.5, 5.0])
    colors = height_colors(heights, sea_level=0.0, significant_wave_height=1.0)
    np.testing.assert_allclose(colors[0], TROUGH_COLOR)   # clipped below -Hs
    np.testing.assert_allclose(colors[-1], CREST_COLOR)   # clipped above +Hs
    np.testing.assert_allclose(colors[2], (np.add(TROUGH_COLOR, CREST_COLOR)) / 2)
    assert np.all(np.diff(colors[:, 2]) >= 0) and np.all(np.diff(colors[:, 0]) >= 0)
    flat = height_colors(np.zeros(3), 0.0, 0.0)           # a flat sea: no division by zero
    assert np.all(np.isfinite(flat))


def test_a_too_large_sea_window_is_one_sentence():
    with pytest.raises(ParameterError) as error:
        Config({'sea_view.size': 1.0e5, 'ocean.grid_size': 64})
    message = str(error.value)
    assert 'sea_view.size' in message and '513' in message and '\n' not in message
    Config({'sea_view.size': 1.0e5, 'sea_view.resolution': 500.0})   # coarse: accepted


def test_a_recording_without_rerun_sdk_is_one_sentence(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, 'rerun', None)        # import rerun -> ImportError
    with pytest.raises(ShipSimError) as error:
        rerun_log.import_rerun()
    assert 'rerun-sdk' in str(error.value) and 'viewer' in str(error.value)
