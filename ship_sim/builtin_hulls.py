"""Built-in hulls: the thesis torus, a parametric box barge and a procedural cargo ship.

Each built-in is a closed, outward-wound triangle mesh in the model frame (x bow, y port, z up,
metres) with a separate render mesh, a nominal mass (kg) and named vertex paintings
(thesis 2.21-2.23).  Generation is deterministic and cached; the returned arrays are read-only.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from typing import Mapping

import numpy as np

from ship_sim.errors import MeshError

#: Density the box's nominal mass is computed with (kg/m^3), the default ``density``.
BOX_REFERENCE_DENSITY = 1020.0

TORUS_MAJOR_RADIUS = 1.0  # m, thesis §3 torus
TORUS_MINOR_RADIUS = 0.5  # m
TORUS_MASS = 500.0  # kg


@dataclass(frozen=True)
class BuiltinHull:
    """One built-in hull: simulation mesh, render mesh, nominal mass and paintings."""

    name: str
    vertices: np.ndarray  # (V, 3) m, model frame
    faces: np.ndarray  # (F, 3) outward winding
    render_vertices: np.ndarray  # (Vr, 3) m
    render_faces: np.ndarray  # (Fr, 3)
    nominal_mass: float  # kg
    paintings: Mapping[str, np.ndarray]  # name -> (V,) weights in [0, 1]; 'default' included


def _frozen(array: np.ndarray, dtype) -> np.ndarray:
    out = np.ascontiguousarray(array, dtype=dtype)
    out.setflags(write=False)
    return out


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Return the signed volume (m^3) enclosed by a triangle mesh (positive when outward)."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum('ij,ij->i', a, np.cross(b, c)).sum() / 6.0)


def _orient_outward(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Flip all faces if the (consistently wound) mesh encloses a negative volume."""
    if signed_volume(vertices, faces) < 0.0:
        return faces[:, ::-1].copy()
    return faces


def _grid_faces(rows: int, cols: int, wrap_rows: bool, wrap_cols: bool) -> np.ndarray:
    """Two triangles per cell of a (rows x cols) vertex grid indexed ``i * cols + j``."""
    n_i = rows if wrap_rows else rows - 1
    n_j = cols if wrap_cols else cols - 1
    i, j = np.meshgrid(np.arange(n_i), np.arange(n_j), indexing='ij')
    i1 = (i + 1) % rows
    j1 = (j + 1) % cols
    v00 = i * cols + j
    v01 = i * cols + j1
    v10 = i1 * cols + j
    v11 = i1 * cols + j1
    # Alternate the diagonal in a checkerboard so the triangulation has no directional bias.
    flip = ((i + j) % 2).astype(bool)
    t1 = np.where(flip[..., None], np.stack([v00, v10, v11], -1), np.stack([v00, v10, v01], -1))
    t2 = np.where(flip[..., None], np.stack([v00, v11, v01], -1), np.stack([v01, v10, v11], -1))
    return np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)]).astype(np.int64)


# --- torus ----------------------------------------------------------------------------------


def torus_mesh(major: float, minor: float, n_major: int, n_minor: int,
               equal_area: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Triangulated torus lying flat (symmetry axis z): 2 * n_major * n_minor triangles.

    With ``equal_area`` the tube angles v_k solve R v + r sin v = 2 pi R k / n_minor, so every
    grid quad has (nearly) the same area although the outer rim is longer than the inner one.
    """
    u = 2.0 * math.pi * np.arange(n_major) / n_major
    target = 2.0 * math.pi * np.arange(n_minor) / n_minor
    v = target.copy()
    if equal_area:
        for _ in range(50):  # Newton on f(v) = R v + r sin v - R target
            v -= (major * v + minor * np.sin(v) - major * target) / (major + minor * np.cos(v))
    uu, vv = np.meshgrid(u, v, indexing='ij')
    ring = major + minor * np.cos(vv)
    vertices = np.stack([ring * np.cos(uu), ring * np.sin(uu), minor * np.sin(vv)], -1)
    faces = _grid_faces(n_major, n_minor, True, True)
    vertices = vertices.reshape(-1, 3)
    return vertices, _orient_outward(vertices, faces)


@functools.lru_cache(maxsize=None)
def _torus() -> BuiltinHull:
    vertices, faces = torus_mesh(TORUS_MAJOR_RADIUS, TORUS_MINOR_RADIUS, 40, 10)  # 800 tris
    render_v, render_f = torus_mesh(TORUS_MAJOR_RADIUS, TORUS_MINOR_RADIUS, 64, 24,
                                    equal_area=False)
    ones = _frozen(np.ones(len(vertices)), np.float64)
    return BuiltinHull('builtin:torus', _frozen(vertices, np.float64), _frozen(faces, np.int64),
                       _frozen(render_v, np.float64), _frozen(render_f, np.int64), TORUS_MASS,
                       {'default': ones, 'uniform': ones})


# --- box ------------------------------------------------------------------------------------


def box_mesh(size: tuple[float, float, float],
             target_triangles: int = 3000) -> tuple[np.ndarray, np.ndarray]:
    """Closed box centred at the origin with an even grid triangulation on every face."""
    length, beam, height = (float(s) for s in size)
    area = 2.0 * (length * beam + length * height + beam * height)
    edge = math.sqrt(2.0 * area / target_triangles)  # two triangles per edge x edge cell
    counts = [max(1, int(round(s / edge))) for s in (length, beam, height)]
    axes = [np.linspace(-s / 2.0, s / 2.0, n + 1) for s, n in zip((length, beam, height), counts)]
    pieces_v = []
    pieces_f = []
    offset = 0
    for normal_axis in range(3):
        a1, a2 = [k for k in range(3) if k != normal_axis]
        g1, g2 = np.meshgrid(axes[a1], axes[a2], indexing='ij')
        for side in (-1.0, 1.0):
            pts = np.zeros(g1.shape + (3,))
            pts[..., a1] = g1
            pts[..., a2] = g2
            pts[..., normal_axis] = side * (size[normal_axis] / 2.0)
            faces = _grid_faces(g1.shape[0], g1.shape[1], False, False)
            # (a1, a2, normal) right-handed for normal_axis 0 and 2 (y, z / x, y); x, z for y
            # is left-handed.  Make the winding outward for each face.
            right_handed = normal_axis != 1
            if (side > 0) != right_handed:
                faces = faces[:, ::-1]
            pieces_v.append(pts.reshape(-1, 3))
            pieces_f.append(faces + offset)
            offset += pts.shape[0] * pts.shape[1]
    vertices = np.concatenate(pieces_v)
    faces = np.concatenate(pieces_f)
    # Weld the shared edge vertices (identical coordinates by construction).
    unique, index, inverse = np.unique(vertices, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(index)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    vertices = unique[order]
    faces = rank[inverse.reshape(-1)][faces]
    return vertices, _orient_outward(vertices, faces)


@functools.lru_cache(maxsize=32)
def _box(size: tuple[float, float, float]) -> BuiltinHull:
    vertices, faces = box_mesh(size)
    render_v, render_f = box_mesh(size, target_triangles=12)
    ones = _frozen(np.ones(len(vertices)), np.float64)
    volume = size[0] * size[1] * size[2]
    return BuiltinHull('builtin:box', _frozen(vertices, np.float64), _frozen(faces, np.int64),
                       _frozen(render_v, np.float64), _frozen(render_f, np.int64),
                       0.5 * volume * BOX_REFERENCE_DENSITY, {'default': ones, 'uniform': ones})


# --- registry -------------------------------------------------------------------------------

BUILTIN_NAMES = ('builtin:torus', 'builtin:box', 'builtin:cargo')


def builtin_hull(name: str, box_size: tuple[float, float, float] = (10.0, 4.0, 2.0)
                 ) -> BuiltinHull:
    """Return the built-in hull called ``name`` (``builtin:torus``, ``box`` or ``cargo``)."""
    if name == 'builtin:torus':
        return _torus()
    if name == 'builtin:box':
        size = tuple(float(s) for s in box_size)
        if len(size) != 3 or not all(math.isfinite(s) and s > 0.0 for s in size):
            raise MeshError(f'ship.box_size must be three positive lengths in m, '
                            f'got {box_size!r}.')
        return _box(size)
    raise MeshError(f"ship.mesh '{name}' is not a built-in hull; expected one of "
                    f"{', '.join(BUILTIN_NAMES)} or a mesh file.")
