"""Hydrostatic force (thesis 2.19 and waterline clipping) against independent truth.

References: trimesh's own plane slicing of the mesh (exact polyhedral submerged volume and
centroid), Archimedes in a tilted pressure field, the analytic torus segment (physics notes),
the wall-sided righting arm of a heeled box.  Measured tolerances are asserted for both force
methods so that a regression in either shows.
"""
import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import trimesh

from ship_sim.config import Config
from ship_sim.errors import ParameterError
from ship_sim.hull.builtin import box_mesh, torus_mesh
from ship_sim.hull.equilibrium import solve_equilibrium
from ship_sim.hull.hydrostatics import clip_submerged, hull_hydrostatics, hydrostatic_force
from ship_sim.hull.loading import load_hull

RHO = 1020.0   # kg/m^3
G = 9.8        # m/s^2


def sliced_volume(vertices, faces, origin, normal):
    """Volume and centroid of the mesh part on the -normal side of a plane (trimesh slicing).

    The open cut surface is closed by the cap in the plane; with the plane through the
    tetrahedra apex the cap's tetrahedra have zero volume, so summing signed tetrahedra of the
    sliced triangles about ``origin`` is the exact polyhedral volume.
    """
    v, f = trimesh.intersections.slice_faces_plane(
        np.asarray(vertices, float), np.asarray(faces), -np.asarray(normal, float),
        np.asarray(origin, float))[:2]
    tri = v[f] - origin
    six = np.einsum('ij,ij->i', tri[:, 0], np.cross(tri[:, 1], tri[:, 2]))
    volume = six.sum() / 6.0
    centroid = (six[:, None] * tri.sum(axis=1) / 4.0).sum(axis=0) / 6.0 / volume
    return volume, centroid + origin


@pytest.fixture(scope='module')
def torus():
    return load_hull(Config({'ship.mesh': 'builtin:torus'}))


@pytest.fixture(scope='module')
def box_hull():
    return load_hull(Config({'ship.mesh': 'builtin:box'}))


@settings(max_examples=25, deadline=None)
@given(st.floats(-0.6, 0.6), st.floats(-1.2, 1.2), st.floats(-0.7, 0.7), st.floats(-3.0, 3.0))
def test_clipped_volume_and_buoyancy_match_trimesh_slice(heave, roll, pitch, yaw):
    """Any pose of the thesis torus: clipped V and B equal the exact sliced polyhedron."""
    hull = load_hull(Config({'ship.mesh': 'builtin:torus'}))
    rot = Rotation.from_euler('xyz', [roll, pitch, yaw]).as_matrix()
    res = hull_hydrostatics(hull, [0.3, -0.2, heave], rot, 0.0, RHO, G, 'clipped')
    verts = (hull.vertices - hull.center_of_mass) @ rot.T + [0.3, -0.2, heave]
    volume, centroid = sliced_volume(verts, hull.faces, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    # trimesh classifies vertices within ~1e-8 m of the plane as on it: a vertex 1e-9 m off
    # the plane moves its answer by ~1e-9 m^3 (measured 6e-10), ours is exact.
    assert res.submerged_volume == pytest.approx(volume, rel=1e-11, abs=1e-8)
    if volume > 1e-3:
        np.testing.assert_allclose(res.center_of_buoyancy, centroid, atol=1e-8)
        # Calm water: the pressure force is vertical, rho g V, acting through B.
        np.testing.assert_allclose(res.force, [0.0, 0.0, RHO * G * volume],
                                   atol=1e-9 * RHO * G)
        np.testing.assert_allclose(res.torque, np.cross(centroid - [0.3, -0.2, heave],
                                                        res.force), atol=1e-8 * RHO * G)


def test_tilted_planar_surface_force_is_exact():
    """eta = a + b x + c y: F = rho g V (-b, -c, 1), V below the tilted plane (trimesh)."""
    hull = load_hull(Config({'ship.mesh': 'builtin:torus'}))
    a, b, c = 0.05, 0.08, -0.05
    rot = Rotation.from_euler('xyz', [0.1, -0.05, 0.3]).as_matrix()

    def surface(x, y):
        return a + b * np.asarray(x) + c * np.asarray(y)

    res = hull_hydrostatics(hull, [0.0, 0.0, 0.1], rot, surface, RHO, G, 'clipped')
    verts = (hull.vertices - hull.center_of_mass) @ rot.T + [0.0, 0.0, 0.1]
    normal = np.array([-b, -c, 1.0])
    volume, centroid = sliced_volume(verts, hull.faces, [0.0, 0.0, a], normal)
    np.testing.assert_allclose(res.force, RHO * G * volume * np.array([-b, -c, 1.0]),
                               rtol=1e-11, atol=1e-9)
    # -grad p = rho g (-b, -c, 1) uniform: the resultant acts through the volume centroid.
    np.testing.assert_allclose(res.torque, np.cross(centroid - [0.0, 0.0, 0.1], res.force),
                               atol=1e-8)


def test_fully_submerged_both_methods_are_exact(torus):
    """Submerged closed hull: F = rho g V_mesh; the centroid rule is exact there too."""
    volume = trimesh.Trimesh(torus.vertices, torus.faces, process=False).volume
    for method in ('centroid', 'clipped'):
        res = hull_hydrostatics(torus, [0.0, 0.0, -5.0], np.eye(3), 0.0, RHO, G, method)
        np.testing.assert_allclose(res.force, [0.0, 0.0, RHO * G * volume], rtol=1e-12,
                                   atol=1e-9)
        assert res.waterplane_area == pytest.approx(0.0, abs=1e-12)


def test_dry_hull_has_no_force(torus):
    for method in ('centroid', 'clipped'):
        res = hull_hydrostatics(torus, [0.0, 0.0, 5.0], np.eye(3), 0.0, RHO, G, method)
        assert np.all(res.force == 0.0) and res.submerged_volume == 0.0
        assert np.all(np.isnan(res.center_of_buoyancy))


def test_clip_pieces_keep_winding_and_cover_the_wet_area():
    tri = np.array([[[0.0, 0.0, -1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],     # one wet
                    [[0.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 1.0, -1.0]]])   # two wet
    depth = -tri[:, :, 2]
    pieces, d, parent = clip_submerged(tri, depth)
    assert sorted(parent.tolist()) == [0, 1, 1]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    cross = np.cross(pieces[:, 1] - pieces[:, 0], pieces[:, 2] - pieces[:, 0])
    assert np.all(np.einsum('ij,ij->i', cross, normal[parent]) > 0.0)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    full = 0.5 * np.linalg.norm(normal, axis=1)
    # The waterline halves both edges from the odd vertex: 1/4 wet in the first, 3/4 in the
    # second.
    assert area[parent == 0].sum() == pytest.approx(0.25 * full[0], rel=1e-14)
    assert area[parent == 1].sum() == pytest.approx(0.75 * full[1], rel=1e-14)
    assert np.all(d >= 0.0)


def test_torus_segment_formulas_converge_at_second_order():
    """Physics notes: R = 3, r = 0.8, d = 0.5 -> V = 10.1186 m^3, A_wp = 27.958 m^2."""
    major, minor, immersion = 3.0, 0.8, 0.5
    a = minor - immersion
    c = math.sqrt(2 * minor * immersion - immersion ** 2)
    segment = minor ** 2 * math.acos(a / minor) - a * c
    volume = 2 * math.pi * major * segment
    waterplane = 4 * math.pi * major * c
    assert volume == pytest.approx(10.1186, abs=1e-4)
    assert waterplane == pytest.approx(27.958, abs=1e-3)
    errors = {}
    for method in ('clipped', 'centroid'):
        for n in (32, 64):
            v, f = torus_mesh(major, minor, 3 * n, n)
            res = hydrostatic_force(v, f, -minor + immersion, RHO, G, method)
            errors[method, n] = (abs(res.submerged_volume / volume - 1),
                                 abs(res.waterplane_area / waterplane - 1))
    # Measured: clipped V -1.0e-2 (n=32) -> -2.5e-3 (n=64), order 2.0 (the polygonal tube's
    # own geometric error); A_wp 6.6e-3 -> 6.5e-4.  Centroid: V 1.15e-2 -> 2.5e-3, A_wp stalls
    # at 3.6e-3 (whole triangles on the waterline).
    assert errors['clipped', 64][0] < 3e-3
    assert math.log2(errors['clipped', 32][0] / errors['clipped', 64][0]) > 1.9
    assert errors['clipped', 64][1] < 1e-3
    assert errors['centroid', 64][1] > 2.5 * errors['clipped', 64][1]


def test_thesis_torus_archimedes_and_centroid_error(torus):
    """500 kg at rho = 1020 floats displacing 0.490 m^3 of its (polyhedral) volume."""
    rep = solve_equilibrium(torus, density=RHO, gravity=G, force_method='clipped')
    assert rep.displaced_volume == pytest.approx(torus.total_mass / RHO, rel=1e-12)
    assert rep.displaced_volume == pytest.approx(0.490, abs=5e-4)
    verts = (torus.vertices - torus.center_of_mass) + rep.position
    volume, _ = sliced_volume(verts, torus.faces, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    assert volume == pytest.approx(torus.total_mass / RHO, rel=1e-11)
    # The thesis' centroid rule at the same pose: measured -5.6 % buoyancy on the
    # 800-triangle torus.
    cen = hull_hydrostatics(torus, rep.position, np.eye(3), 0.0, RHO, G, 'centroid')
    error = cen.force[2] / (torus.total_mass * G) - 1.0
    assert -0.075 < error < -0.04
    # So its own equilibrium sits deeper: measured draft 0.1733 m vs 0.1666 m.
    own = solve_equilibrium(torus, density=RHO, gravity=G, force_method='centroid')
    assert own.details['clipped_z'] == pytest.approx(rep.position[2], abs=1e-12)
    assert 0.003 < own.draft - rep.draft < 0.012


@pytest.mark.parametrize('triangles, centroid_error', [(100, 0.068), (3000, 0.0036)])
def test_heeled_box_righting_arm_wall_sided(triangles, centroid_error):
    """GZ(phi) = sin phi (GM + BM tan^2 phi / 2) for a wall-sided box (deck edge dry)."""
    length, beam, height, draft = 10.0, 4.0, 2.0, 1.0
    v, f = box_mesh((length, beam, height), triangles)
    mass = RHO * length * beam * draft
    kg = height / 2.0                       # uniform shell: G at the box centre
    bm = beam ** 2 / (12 * draft)
    gm = draft / 2 + bm - kg
    for degrees in (5.0, 10.0, 20.0):       # deck edge immerses at atan(1/2) = 26.6 deg
        phi = math.radians(degrees)
        rot = Rotation.from_euler('x', phi).as_matrix()
        # Heeled about the waterplane centreline: the wall-sided volume is unchanged.
        verts = v @ rot.T
        expected = math.sin(phi) * (gm + 0.5 * bm * math.tan(phi) ** 2)
        exact = hydrostatic_force(verts, f, 0.0, RHO, G, 'clipped')
        assert exact.force[2] == pytest.approx(mass * G, rel=1e-13)
        assert -exact.torque[0] / (mass * G) == pytest.approx(expected, rel=1e-12)
        rule = hydrostatic_force(verts, f, 0.0, RHO, G, 'centroid')
        err = -rule.torque[0] / (mass * G) / expected - 1.0
        # Measured at 10 deg: -6.8 % on an 80-triangle box (the physics notes' "-6 %"),
        # -0.36 % on the 3004-triangle builtin:box.
        assert abs(err) < 1.3 * centroid_error
        if degrees == 10.0:
            assert abs(err) > 0.7 * centroid_error


def test_bad_method_is_refused(box_hull):
    with pytest.raises(ParameterError, match='method'):
        hull_hydrostatics(box_hull, [0, 0, 0], np.eye(3), 0.0, RHO, G, 'exact')
