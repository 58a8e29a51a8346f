"""Hydrostatic pressure force on a triangulated hull: the plain numpy reference (thesis §2.3).

Two methods, selected by ``hydrostatics.method``:

``'centroid'`` (the thesis, 2.19)
    A triangle is wet when its centroid is below the surface, depth
    ``d_a = eta(x_a, y_a) - z_a > 0``; it then carries ``F_a = -rho g d_a A_a n_a`` at its
    centroid.  Partially wet triangles count fully or not at all, so the total is only as good as
    the triangles are small.
``'clipped'`` (thesis §4.2 "subdividing submerged triangles"; Kerner 2015)
    Every partially wet triangle is cut at the waterline (vertex depths from the local surface
    height under each vertex, crossing edges cut at ``t = d_i / (d_i - d_j)``; one vertex dry
    leaves a quad = two triangles, two dry leave one).  The depth is linear on each piece, so
    the force ``-rho g A d_c n`` and the moment, from ``int_T u v dA = A/12 (sum u_i v_i +
    9 u_c v_c)`` for linear ``u, v``, are exact for a planar surface (calm water).

Entry points (the dynamics kernel is tested against these to round-off)::

    hydrostatic_force(vertices, faces, surface, density, gravity, method='clipped',
                      about=None) -> HydrostaticResult
    hull_hydrostatics(hull, position, rotation, surface, density, gravity,
                      method='clipped') -> HydrostaticResult     # torque about the COM
    world_vertices(hull, position, rotation) -> (V, 3)           # p + R (v - c_model)

``surface`` is a number (calm water: the sea level) or a callable ``(x, y) -> heights``
including the sea level, e.g. ``lambda x, y: ocean.sample(x, y, t)``.  ``rotation`` is a 3x3
body-to-world matrix or an ``(x, y, z, w)`` quaternion.  The force is the pressure force only
(gravity ``M g`` is the caller's); the torque is about ``about`` (default: world origin).
Volumes, centre of buoyancy and waterplane moments come from the divergence theorem applied to
the wetted surface (closed hull assumed), so they need no waterline polygon: they are exact in
calm water with the clipped method and the centroid rule's approximation of the same integrals
otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

import numpy as np
from scipy.spatial.transform import Rotation

from ship_sim.errors import ParameterError

METHODS = ('centroid', 'clipped')

Surface = Union[float, Callable[[np.ndarray, np.ndarray], np.ndarray]]


@dataclass(frozen=True)
class HydrostaticResult:
    """Pressure load on the hull and the submerged-volume integrals behind it.

    All vectors are world frame.  ``submerged_volume`` is ``F_z / (rho g)`` (the displaced
    volume; exactly the geometric submerged volume in calm water for a closed hull) and
    ``center_of_buoyancy`` the centroid of that volume.  ``waterplane_*`` are the lid
    integrals ``int dA``, ``int (x, y) dA`` and ``int [[x x, x y], [x y, y y]] dA`` over the
    waterplane (world x, y; calm water), from ``-int_wet (...) n_z dA``.
    """

    force: np.ndarray            # (3,) N
    torque: np.ndarray           # (3,) N m about ``about``
    about: np.ndarray            # (3,) m
    submerged_volume: float      # m^3
    center_of_buoyancy: np.ndarray  # (3,) m (NaN when dry)
    wetted_area: float           # m^2
    waterplane_area: float       # m^2
    waterplane_first_moment: np.ndarray   # (2,) m^3
    waterplane_second_moment: np.ndarray  # (2, 2) m^4, about the world origin
    method: str

    @property
    def center_of_flotation(self) -> np.ndarray:
        """Centroid (x, y) of the waterplane, m (NaN when there is none)."""
        if self.waterplane_area <= 0.0:
            return np.full(2, np.nan)
        return self.waterplane_first_moment / self.waterplane_area

    def waterplane_inertia(self) -> np.ndarray:
        """Second moments of the waterplane about its centre of flotation (2, 2), m^4."""
        f = self.center_of_flotation
        return self.waterplane_second_moment - self.waterplane_area * np.outer(f, f)


def rotation_matrix(rotation) -> np.ndarray:
    """3x3 body-to-world matrix from a matrix or an (x, y, z, w) quaternion."""
    rot = np.asarray(rotation, dtype=float)
    if rot.shape == (3, 3):
        return rot
    if rot.shape == (4,):
        return Rotation.from_quat(rot).as_matrix()
    raise ParameterError(f'rotation expects a 3x3 matrix or an x, y, z, w quaternion, '
                         f'got shape {rot.shape}.')


def world_vertices(hull, position, rotation) -> np.ndarray:
    """Hull vertices in the world: ``p + R (v - c_model)`` with ``p`` the COM (thesis 2.6)."""
    rot = rotation_matrix(rotation)
    return (np.asarray(position, float)
            + (np.asarray(hull.vertices, float) - hull.center_of_mass) @ rot.T)


def surface_heights(surface: Surface, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Evaluate ``surface`` (a number or a callable ``(x, y) -> heights``) at the points."""
    if callable(surface):
        return np.broadcast_to(np.asarray(surface(x, y), dtype=float), np.shape(x))
    return np.full(np.shape(x), float(surface))


def _product_integral(area: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``int_T u v dA`` for u, v linear on each triangle: A/12 (sum u_i v_i + 9 u_c v_c).

    ``area`` (m,), ``u`` and ``v`` (m, 3) vertex values (or (m, 3, k) for k components).
    """
    if u.ndim == 3 and v.ndim == 2:
        v = v[:, :, None]
    if v.ndim == 3 and u.ndim == 2:
        u = u[:, :, None]
    uc = u.mean(axis=1)
    vc = v.mean(axis=1)
    total = (u * v).sum(axis=1) + 9.0 * uc * vc
    scale = area / 12.0
    return total * (scale[:, None] if total.ndim == 2 else scale)


def _triangle_frames(tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Areas (m,) and unit normals (m, 3) of triangles (m, 3, 3) from their winding."""
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    double = np.linalg.norm(cross, axis=1)
    normals = np.divide(cross, double[:, None], out=np.zeros_like(cross),
                        where=double[:, None] > 0.0)
    return 0.5 * double, normals


def clip_submerged(tri: np.ndarray, depth: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cut triangles at the waterline (Kerner 2015), vectorised over triangles.

    ``tri`` (F, 3, 3) vertices, ``depth`` (F, 3) vertex depths below the surface (> 0 wet).
    Returns the wet pieces (m, 3, 3), their vertex depths (m, 3; 0 on the cut) and the index
    of the parent triangle of each piece (m,).  Pieces keep the parent's winding.
    """
    wet = depth > 0.0
    count = wet.sum(axis=1)
    pieces, depths, parents = [], [], []

    full = np.nonzero(count == 3)[0]
    pieces.append(tri[full])
    depths.append(depth[full])
    parents.append(full)

    for n_wet in (1, 2):
        idx = np.nonzero(count == n_wet)[0]
        if idx.size == 0:
            continue
        # The odd vertex: the wet one (one wet) or the dry one (two wet); roll it to slot 0,
        # which keeps the cyclic order and so the winding.
        odd_mask = wet[idx] if n_wet == 1 else ~wet[idx]
        first = np.argmax(odd_mask, axis=1)
        order = (first[:, None] + np.arange(3)[None, :]) % 3
        v = np.take_along_axis(tri[idx], order[:, :, None], axis=1)
        d = np.take_along_axis(depth[idx], order, axis=1)
        # Cut edges 0-1 and 0-2 where the depth is zero: t = d_0 / (d_0 - d_j).
        t1 = d[:, 0] / (d[:, 0] - d[:, 1])
        t2 = d[:, 0] / (d[:, 0] - d[:, 2])
        p1 = v[:, 0] + t1[:, None] * (v[:, 1] - v[:, 0])
        p2 = v[:, 0] + t2[:, None] * (v[:, 2] - v[:, 0])
        zero = np.zeros_like(t1)
        if n_wet == 1:
            pieces.append(np.stack([v[:, 0], p1, p2], axis=1))
            depths.append(np.stack([d[:, 0], zero, zero], axis=1))
            parents.append(idx)
        else:
            # Quad p1, v1, v2, p2 (cyclic order) -> (p1, v1, v2) and (p1, v2, p2).
            pieces.append(np.stack([p1, v[:, 1], v[:, 2]], axis=1))
            depths.append(np.stack([zero, d[:, 1], d[:, 2]], axis=1))
            parents.append(idx)
            pieces.append(np.stack([p1, v[:, 2], p2], axis=1))
            depths.append(np.stack([zero, d[:, 2], zero], axis=1))
            parents.append(idx)
    return (np.concatenate(pieces, axis=0), np.concatenate(depths, axis=0),
            np.concatenate(parents, axis=0))


def hydrostatic_force(vertices: np.ndarray, faces: np.ndarray, surface: Surface,
                      density: float, gravity: float, method: str = 'clipped',
                      about=None) -> HydrostaticResult:
    """Pressure force and torque on a hull given in world coordinates (thesis 2.19).

    ``vertices`` (V, 3) world m, ``faces`` (F, 3) outward-wound indices, ``surface`` a number
    or ``(x, y) -> heights`` (incl. sea level, m), ``density`` kg/m^3, ``gravity`` m/s^2,
    ``about`` the torque reference point (default the world origin).
    """
    if method not in METHODS:
        raise ParameterError(f"hydrostatics method expects one of {', '.join(METHODS)}, "
                             f'got {method!r}.')
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    about = np.zeros(3) if about is None else np.asarray(about, dtype=float)
    rho_g = float(density) * float(gravity)
    tri = vertices[faces]                       # (F, 3, 3)
    area, normal = _triangle_frames(tri)

    if method == 'centroid':
        # thesis (2.19): the whole triangle at its centroid depth, if that is positive.
        cen = tri.mean(axis=1)
        d = surface_heights(surface, cen[:, 0], cen[:, 1]) - cen[:, 2]
        wet = d > 0.0
        a, n, c, d = area[wet], normal[wet], cen[wet], d[wet]
        load = (a * d)[:, None] * n                       # int d n dA, m^3
        force = -rho_g * load.sum(axis=0)
        torque = -rho_g * np.cross(c - about, load).sum(axis=0)
        vert_w = a * d * -n[:, 2]                         # int d (-n_z) dA per triangle
        volume = vert_w.sum()
        moment_xy = (vert_w[:, None] * c[:, :2]).sum(axis=0)
        moment_z = (vert_w * (c[:, 2] + 0.5 * d)).sum()
        lid_w = a * -n[:, 2]
        wp_area = lid_w.sum()
        wp_first = (lid_w[:, None] * c[:, :2]).sum(axis=0)
        xy = c[:, :2]
        wp_second = np.einsum('m,mi,mj->ij', lid_w, xy, xy)
        wetted = a.sum()
    else:
        depth = surface_heights(surface, tri[:, :, 0], tri[:, :, 1]) - tri[:, :, 2]
        pieces, d, parent = clip_submerged(tri, depth)
        a, _ = _triangle_frames(pieces)
        n = normal[parent]                                # parent's normal, exact direction
        dc = d.mean(axis=1)
        force = -rho_g * ((a * dc)[:, None] * n).sum(axis=0)
        # torque = -rho g sum (int (x - p) d dA) x n, the moment integral exact per piece.
        first = _product_integral(a, pieces - about, d)    # (m, 3) int (x - p) d dA
        torque = -rho_g * np.cross(first, n).sum(axis=0)
        nz = -n[:, 2]
        # Divergence theorem (lid at d = 0): V = int d (-n_z) dA,
        # V x_B = int x d (-n_z) dA,  V z_B = int (z d + d^2 / 2) (-n_z) dA.
        volume = (a * dc * nz).sum()
        xd = _product_integral(a, pieces[:, :, :2], d)     # (m, 2)
        moment_xy = (xd * nz[:, None]).sum(axis=0)
        zd = _product_integral(a, pieces[:, :, 2] + 0.5 * d, d)
        moment_z = (zd * nz).sum()
        # Waterplane lid integrals: int_lid f dA = -int_wet f n_z dA (div of (0, 0, f) = 0).
        wp_area = (a * nz).sum()
        wp_first = (a[:, None] * pieces[:, :, :2].mean(axis=1) * nz[:, None]).sum(axis=0)
        xy = pieces[:, :, :2]
        xx = _product_integral(a, xy, xy[:, :, [0, 0]])    # (int x x, int y x)
        yy = _product_integral(a, xy[:, :, [1]], xy[:, :, [1]])[:, 0]
        sxx = (xx[:, 0] * nz).sum()
        sxy = (xx[:, 1] * nz).sum()
        syy = (yy * nz).sum()
        wp_second = np.array([[sxx, sxy], [sxy, syy]])
        wetted = a.sum()

    if volume > 0.0:
        center = np.array([moment_xy[0] / volume, moment_xy[1] / volume, moment_z / volume])
    else:
        center = np.full(3, np.nan)
    return HydrostaticResult(
        force=np.asarray(force, float), torque=np.asarray(torque, float), about=about,
        submerged_volume=float(volume), center_of_buoyancy=center, wetted_area=float(wetted),
        waterplane_area=float(wp_area), waterplane_first_moment=np.asarray(wp_first, float),
        waterplane_second_moment=np.asarray(wp_second, float), method=method)


def hull_hydrostatics(hull, position, rotation, surface: Surface, density: float,
                      gravity: float, method: str = 'clipped') -> HydrostaticResult:
    """:func:`hydrostatic_force` of ``hull`` with its COM at ``position`` (torque about it)."""
    verts = world_vertices(hull, position, rotation)
    return hydrostatic_force(verts, hull.faces, surface, density, gravity, method,
                             about=np.asarray(position, float))
