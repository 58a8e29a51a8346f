"""Clipped hydrostatics at the centroid's price (``hydrostatics.waterline: level``) is exact.

- a heeled box in still water against Archimedes: the submerged cross-section clipped by
  plain 2-D polygon geometry here (Sutherland-Hodgman, shoelace), volume and centre of
  buoyancy, so force and torque about the COM to rounding; both waterlines;
- every builtin hull at a general pose against the plain-numpy reference
  (:func:`ship_sim.hull.hydrostatics.hull_hydrostatics`, exact in still water);
- the default (clipped, level) holds every builtin hull at rest on flat water: no drift.
"""
import pathlib

import numpy as np
import pytest

from ship_sim.config import Config, DEFAULTS
from ship_sim.dynamics.simulation import Simulation
from ship_sim.hull.hydrostatics import hull_hydrostatics

FLAT = {'ocean.spectrum': 'flat', 'ocean.grid_size': 4}
ROOT = pathlib.Path(__file__).resolve().parents[2]


def _clip_below(polygon: np.ndarray, level: float) -> np.ndarray:
    """The part of a convex polygon (K, 2: y, z) with z <= level (Sutherland-Hodgman)."""
    kept = []
    for k in range(len(polygon)):
        a, b = polygon[k], polygon[(k + 1) % len(polygon)]
        a_in, b_in = a[1] <= level, b[1] <= level
        if a_in:
            kept.append(a)
        if a_in != b_in:
            t = (level - a[1]) / (b[1] - a[1])
            kept.append(a + t * (b - a))
    return np.array(kept)


def _area_centroid(polygon: np.ndarray) -> tuple[float, np.ndarray]:
    """Shoelace area and centroid of a simple polygon (K, 2)."""
    y, z = polygon[:, 0], polygon[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cross = y * z1 - y1 * z
    area = 0.5 * cross.sum()
    return area, np.array([((y + y1) * cross).sum(), ((z + z1) * cross).sum()]) / (6 * area)


@pytest.mark.parametrize('waterline', ['level', 'corners'])
@pytest.mark.parametrize('heel, height', [(0.0, 0.3), (0.3, 0.2), (-0.45, -0.4)])
def test_heeled_box_matches_archimedes(waterline, heel, height):
    position = [1.5, -2.0, height]
    sim = Simulation(Config({'ship.mesh': 'builtin:box', **FLAT,
                             'hydrostatics.method': 'clipped',
                             'hydrostatics.waterline': waterline,
                             'ship.initial_position': position,
                             'ship.initial_orientation': [heel, 0.0, 0.0]}))
    local = np.asarray(sim.hull.vertices, float) - sim.hull.center_of_mass
    lo, hi = local.min(axis=0), local.max(axis=0)
    # the box's cross-section (y, z about the COM), heeled about x and placed in the world
    section = np.array([[lo[1], lo[2]], [hi[1], lo[2]], [hi[1], hi[2]], [lo[1], hi[2]]])
    c, s = np.cos(heel), np.sin(heel)
    world = section @ np.array([[c, s], [-s, c]]) + np.array(position[1:])
    area, (y_b, z_b) = _area_centroid(_clip_below(world, 0.0))
    rho_g = sim.config['density'] * sim.config['gravity']
    buoyancy = rho_g * (hi[0] - lo[0]) * area
    lever = np.array([position[0] + 0.5 * (lo[0] + hi[0]), y_b, z_b]) - position
    expected_torque = np.cross(lever, [0.0, 0.0, buoyancy])
    state = sim.state
    np.testing.assert_allclose(state.force, [0.0, 0.0, buoyancy], rtol=0, atol=1e-12 * buoyancy)
    np.testing.assert_allclose(state.torque, expected_torque, rtol=0, atol=1e-11 * buoyancy)


@pytest.mark.parametrize('mesh', ['builtin:box', 'builtin:torus', 'builtin:cargo'])
def test_level_waterline_equals_the_exact_integral_at_a_general_pose(mesh):
    position = {'builtin:box': [3.0, 1.0, 0.4], 'builtin:torus': [0.5, -1.0, 0.1],
                'builtin:cargo': [10.0, 4.0, 3.0]}[mesh]
    orientation = [0.2, -0.1, 0.7]
    sim = Simulation(Config({'ship.mesh': mesh, **FLAT, 'hydrostatics.method': 'clipped',
                             'hydrostatics.waterline': 'level',
                             'ship.initial_position': position,
                             'ship.initial_orientation': orientation}))
    state = sim.state
    ref = hull_hydrostatics(sim.hull, state.position, state.orientation, 0.0,
                            sim.config['density'], sim.config['gravity'], 'clipped')
    scale = np.abs(ref.force).max()
    assert scale > 1e3                                  # really wet
    np.testing.assert_allclose(state.force, ref.force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(state.torque, ref.torque, rtol=0, atol=1e-12 * scale * 100.0)
    assert state.wetted_area == pytest.approx(ref.wetted_area, rel=1e-12)


def test_default_is_clipped_with_the_level_waterline():
    assert DEFAULTS['hydrostatics.method'] == 'clipped'
    assert DEFAULTS['hydrostatics.waterline'] == 'level'


@pytest.mark.parametrize('mesh', ['builtin:box', 'builtin:torus', 'builtin:cargo'])
def test_default_holds_every_builtin_hull_at_rest_on_flat_water(mesh):
    """10 min of simulated time at equilibrium on flat water: < 1 mm of horizontal drift.

    The default force method; leapfrog with 4 sub-steps per frame instead of composition4 with
    100 (a hull at rest is at rest under any step; the centroid rule's waterline error drifted
    the cargo ship 16 m in 234 s);
    ``control.mode: force`` with the PID off: hydrostatics and gravity alone (the actuators
    mode adds the ocean's wind, which pushes the ship on flat water too).
    """
    config = Config.load([str(ROOT / 'config' / 'sea_flat.yaml')],
                         [f'ship.mesh={mesh}', 'ship.start_at_equilibrium=true',
                          'solver.method=leapfrog', 'solver.substeps=4',
                          'control.mode=force'])
    assert config['hydrostatics.method'] == DEFAULTS['hydrostatics.method']
    sim = Simulation(config)
    start = sim.state.position.copy()
    state = sim.step(int(600 * config['solver.frame_rate']))
    assert state.time == pytest.approx(600.0)
    assert np.hypot(*(state.position[:2] - start[:2])) < 1e-3
    assert abs(state.position[2] - start[2]) < 1e-3
