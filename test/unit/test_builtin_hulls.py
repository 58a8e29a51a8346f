"""Built-in hulls against analytic geometry, Archimedes and trimesh's own mesh checks."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq
import trimesh

from ship_sim.config import Config
from ship_sim.geometry.mesh import signed_volume, triangle_geometry
from ship_sim.hull import builtin as builtin_hulls
from ship_sim.hull.loading import load_hull

R, r = 1.0, 0.5  # thesis torus


def _trimesh(vertices, faces):
    return trimesh.Trimesh(np.asarray(vertices), np.asarray(faces), process=False)


def _submerged(vertices, faces, level):
    """Volume below z = level by trimesh's plane clipping + divergence theorem (m^3).

    V = -integral over the wet surface of (level - z) n_z dA; the waterplane lid adds nothing.
    """
    wet_v, wet_f = trimesh.intersections.slice_faces_plane(
        np.asarray(vertices), np.asarray(faces), np.array([0.0, 0.0, -1.0]),
        np.array([0.0, 0.0, level]))[:2]
    centroids, normals, areas = triangle_geometry(wet_v, wet_f)
    moments = areas * (centroids[:, 2] - level) * normals[:, 2]
    return moments.sum(), wet_v, (moments @ centroids[:, 0]) / moments.sum()


def test_torus_is_the_thesis_torus():
    hull = builtin_hulls.builtin_hull('builtin:torus')
    mesh = _trimesh(hull.vertices, hull.faces)
    assert len(hull.faces) == 800
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert hull.nominal_mass == 500.0
    # Lies flat: tube axis z.
    np.testing.assert_allclose(mesh.bounds[:, :2], [[-R - r, -R - r], [R + r, R + r]], atol=1e-9)
    assert 0.95 * r < mesh.bounds[1, 2] <= r and mesh.bounds[0, 2] == -mesh.bounds[1, 2]
    # An inscribed polyhedron is smaller than the torus.  Its tube cross-section is a polygon
    # with steps dv_k inscribed in the circle: area >= pi r^2 sinc(max dv); the ring is a
    # 40-gon: factor (40 / 2 pi) sin(2 pi / 40).  Bound both volume and area by those factors.
    exact_volume = 2.0 * math.pi ** 2 * R * r ** 2
    exact_area = 4.0 * math.pi ** 2 * R * r
    ring_points = hull.vertices[(np.abs(hull.vertices[:, 1]) < 1e-12)
                                & (hull.vertices[:, 0] > 0.0)]  # the tube ring at y = 0
    assert len(ring_points) == 10
    v = np.sort(np.arctan2(ring_points[:, 2], ring_points[:, 0] - R))
    max_step = np.max(np.diff(np.append(v, v[0] + 2 * math.pi)))
    ring = 40.0 / (2.0 * math.pi) * math.sin(2.0 * math.pi / 40.0)
    tube = math.sin(max_step) / max_step
    assert ring * tube ** 2 * exact_volume < mesh.volume < exact_volume
    assert ring * tube * exact_area < mesh.area < exact_area
    # Near-uniform triangles (equal-area tube rings).
    assert mesh.area_faces.max() / mesh.area_faces.min() < 2.0


def test_torus_inertia_matches_the_thin_shell_torus():
    # Surface density on a torus: dm = sigma r (R + r cos v) du dv, M = 4 pi^2 R r sigma.
    # I_zz = M (R^2 + 3 r^2 / 2), I_xx = I_yy = M (R^2 / 2 + 5 r^2 / 4).
    hull = load_hull(Config().replace({'ship.mesh': 'builtin:torus'}))
    m = hull.total_mass
    expected = np.array([m * (R ** 2 / 2 + 5 * r ** 2 / 4)] * 2 + [m * (R ** 2 + 1.5 * r ** 2)])
    # The 10-segment tube pulls centroids ~5 % of r inwards: a few per cent low.
    np.testing.assert_allclose(np.diag(hull.inertia), expected, rtol=0.04)
    assert np.all(np.diag(hull.inertia) < expected)


@pytest.mark.parametrize('size', [(10.0, 4.0, 2.0), (20.0, 6.0, 3.0), (2.0, 2.0, 2.0)])
def test_box_is_exact_and_evenly_triangulated(size):
    hull = builtin_hulls.builtin_hull('builtin:box', size)
    mesh = _trimesh(hull.vertices, hull.faces)
    length, beam, height = size
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(length * beam * height, rel=1e-12)
    assert mesh.area == pytest.approx(2 * (length * beam + length * height + beam * height),
                                      rel=1e-12)
    np.testing.assert_allclose(mesh.bounds, [[-length / 2, -beam / 2, -height / 2],
                                             [length / 2, beam / 2, height / 2]], atol=1e-12)
    assert 2000 <= len(hull.faces) <= 4000
    assert mesh.area_faces.max() / mesh.area_faces.min() < 2.0
    # Nominal mass floats it at half height (Archimedes at rho = 1020).
    assert hull.nominal_mass == pytest.approx(1020.0 * length * beam * height / 2.0)
    volume, _, _ = _submerged(hull.vertices, hull.faces, 0.0)
    assert 1020.0 * volume == pytest.approx(hull.nominal_mass, rel=1e-9)
    render = _trimesh(hull.render_vertices, hull.render_faces)
    assert render.is_watertight and render.volume == pytest.approx(mesh.volume)


@pytest.fixture(scope='module')
def cargo():
    return builtin_hulls.builtin_hull('builtin:cargo')


def test_cargo_is_a_closed_even_mesh(cargo):
    mesh = _trimesh(cargo.vertices, cargo.faces)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert signed_volume(cargo.vertices, cargo.faces) > 0.0
    assert mesh.volume > 0.0 and len(mesh.split(only_watertight=True)) == 1
    assert len(cargo.faces) >= 10000
    areas = mesh.area_faces
    low, high = np.percentile(areas, [1, 99])
    assert areas.max() / areas.min() < 10.0 and high / low < 2.0
    render = _trimesh(cargo.render_vertices, cargo.render_faces)
    assert render.is_watertight and len(render.faces) < len(cargo.faces) / 5
    np.testing.assert_allclose(render.bounds, mesh.bounds, atol=1.0)


def test_cargo_is_mirror_symmetric(cargo):
    mirrored = cargo.vertices * np.array([1.0, -1.0, 1.0])
    order = np.lexsort(cargo.vertices.T.round(9))
    np.testing.assert_allclose(mirrored[np.lexsort(mirrored.T.round(9))],
                               cargo.vertices[order], atol=1e-9)
    hull = load_hull(Config().replace({'ship.mesh': 'builtin:cargo'}))
    assert abs(hull.center_of_mass[1]) < 1e-9
    assert abs(hull.inertia[0, 1]) < 1e-9 * hull.inertia[0, 0]
    assert abs(hull.inertia[1, 2]) < 1e-9 * hull.inertia[0, 0]


def test_cargo_has_a_flat_deck_and_an_aft_deckhouse(cargo):
    """A deck, and a deckhouse (16 x 18 x 12 m, docs/physics.md) on the aft part of it."""
    verts = np.asarray(cargo.vertices)
    centroids, normals, areas = triangle_geometry(verts, np.asarray(cargo.faces))
    lo, hi = verts.min(axis=0), verts.max(axis=0)
    length, beam = hi[0] - lo[0], hi[1] - lo[1]
    deck = lo[2] + builtin_hulls.CARGO_DEPTH
    flat_up = normals[:, 2] > 1.0 - 1e-9
    on_deck = flat_up & (np.abs(centroids[:, 2] - deck) < 1e-6)
    # the deck: most of the length x beam rectangle (fine ends), minus the deckhouse foot
    assert 0.6 * length * beam < areas[on_deck].sum() < 0.95 * length * beam
    house = verts[verts[:, 2] > deck + 1e-6]
    assert len(house) > 0
    assert house[:, 2].max() == pytest.approx(deck + 12.0, abs=1e-6)
    assert np.ptp(house[:, 1]) == pytest.approx(18.0, abs=1e-6)
    assert 0.05 * length < house[:, 0].min() - lo[0] < house[:, 0].max() - lo[0] < 0.25 * length
    roof = flat_up & (np.abs(centroids[:, 2] - (deck + 12.0)) < 1e-6)
    assert 0.8 * 16.0 * 18.0 < areas[roof].sum() < 1.1 * 16.0 * 18.0


def test_cargo_dimensions_draft_and_block_coefficient(cargo):
    lo, hi = cargo.vertices.min(axis=0), cargo.vertices.max(axis=0)
    assert 150.0 <= hi[0] - lo[0] <= 180.0 and 25.0 <= hi[1] - lo[1] <= 28.0
    # Archimedes: the level where rho V = 12,000 t, by trimesh's clipping.
    target = cargo.nominal_mass / 1020.0
    assert cargo.nominal_mass == 1.2e7
    keel = lo[2]
    level = brentq(lambda z: _submerged(cargo.vertices, cargo.faces, z)[0] - target,
                   keel + 0.1, keel + 13.9)
    draft = level - keel
    _, wet, _ = _submerged(cargo.vertices, cargo.faces, level)
    wet_length, wet_beam = np.ptp(wet[:, 0]), np.ptp(wet[:, 1])
    block = target / (wet_length * wet_beam * draft)
    assert 3.0 < draft < builtin_hulls.CARGO_DEPTH - 5.0  # floats with freeboard
    assert 0.65 <= block <= 0.75
    assert abs(level) < 0.5  # model z = 0 is near the design waterline


def test_cargo_paintings_place_the_center_of_mass(cargo):
    def com(weights):
        hull = load_hull(Config().replace({'ship.mesh': 'builtin:cargo', 'ship.weights': weights}))
        assert hull.masses.sum() == pytest.approx(1.2e7, rel=1e-12)
        return hull.center_of_mass

    uniform, default, nose = com('uniform'), com(''), com('nose_heavy')
    assert default[2] < uniform[2] - 2.0  # heavier low
    assert default[0] > uniform[0] + 2.0  # slightly toward the bow
    assert nose[0] > default[0] + 10.0  # much further forward: trims by the head
    # The default sits near the centre of buoyancy lengthwise (small trim); nose-heavy does not.
    level = brentq(lambda z: _submerged(cargo.vertices, cargo.faces, z)[0] - 1.2e7 / 1020.0,
                   -4.0, 9.0)
    lcb = _submerged(cargo.vertices, cargo.faces, level)[2]
    assert abs(default[0] - lcb) < 0.02 * builtin_hulls.CARGO_LENGTH
    assert nose[0] - lcb > 0.1 * builtin_hulls.CARGO_LENGTH
    for name, weights in cargo.paintings.items():
        assert weights.shape == (len(cargo.vertices),), name
        assert weights.min() >= 0.0 and weights.max() == pytest.approx(1.0), name


def test_builtins_are_deterministic_and_read_only(cargo):
    builtin_hulls._cargo.cache_clear()
    again = builtin_hulls.builtin_hull('builtin:cargo')
    assert again is not cargo
    np.testing.assert_array_equal(again.vertices, cargo.vertices)
    np.testing.assert_array_equal(again.faces, cargo.faces)
    with pytest.raises(ValueError):
        again.vertices[0, 0] = 1.0
