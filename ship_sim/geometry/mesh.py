"""Triangle-mesh geometry and cleaning shared by the built-in and file hulls (thesis §2.1).

A simulation mesh must be closed, manifold and wound outward (the hydrostatic force of thesis
(2.19) integrates ``-rho g d n A`` over it).  :func:`clean_mesh` makes a raw mesh so or
refuses it with one :class:`~ship_sim.errors.MeshError` sentence.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from ship_sim.errors import MeshError


#: Relative tolerance (of the bounding-box diagonal) for welding coincident vertices.
WELD_TOLERANCE = 1e-9


def triangle_geometry(vertices: np.ndarray, faces: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return centroids (F, 3), unit normals (F, 3) and areas (F,) of a triangle mesh."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    double_area = np.linalg.norm(cross, axis=1)
    with np.errstate(invalid='ignore', divide='ignore'):
        normals = cross / double_area[:, None]
    return (a + b + c) / 3.0, normals, 0.5 * double_area


def weld(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Merge coincident vertices (first occurrence order kept): (vertices, faces, raw->new)."""
    low = vertices.min(axis=0)
    span = float(np.linalg.norm(vertices.max(axis=0) - low))
    tolerance = (span if span > 0.0 else 1.0) * WELD_TOLERANCE
    # keys relative to the lowest corner: at most 1 / WELD_TOLERANCE, never an int64 overflow
    keys = np.round((vertices - low) / tolerance).astype(np.int64)
    _, index, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(index)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    mapping = rank[inverse.reshape(-1)]
    return vertices[index[order]], mapping[faces], mapping


def clean_mesh(vertices: np.ndarray, faces: np.ndarray, weights: Optional[np.ndarray],
               what: str) -> tuple[np.ndarray, np.ndarray, Optional[np.ndarray]]:
    """Weld, drop degenerate/duplicate triangles, require a closed mesh, orient outward.

    ``weights`` (one per input vertex) follow the welding (merged vertices get the mean).
    Open meshes are refused (not patched): a filled hole would change the displaced volume.
    """
    import trimesh  # local: importing trimesh costs ~0.3 s, the torus and box never need it

    if faces.min() < 0 or faces.max() >= len(vertices):
        raise MeshError(f'{what} has triangles that index missing vertices.')
    vertices, faces, mapping = weld(vertices, faces)
    if weights is not None:
        counts = np.bincount(mapping, minlength=len(vertices))
        weights = np.bincount(mapping, weights=weights, minlength=len(vertices)) / counts
    # Degenerate: repeated vertex or (numerically) zero area.
    _, _, areas = triangle_geometry(vertices, faces)
    repeated = ((faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2])
                | (faces[:, 0] == faces[:, 2]))
    keep = ~repeated & (areas > 1e-12 * max(float(areas.max()), 1e-300))
    faces = faces[keep]
    # Duplicates: the same three vertices, in either winding.
    if len(faces):
        _, first = np.unique(np.sort(faces, axis=1), axis=0, return_index=True)
        faces = faces[np.sort(first)]
    if len(faces) < 4:
        raise MeshError(f'{what} has fewer than four non-degenerate triangles, so it cannot '
                        f'enclose a volume.')
    used = np.unique(faces)
    if len(used) != len(vertices):
        remap = -np.ones(len(vertices), dtype=np.int64)
        remap[used] = np.arange(len(used))
        vertices, faces = vertices[used], remap[faces]
        if weights is not None:
            weights = weights[used]
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    edges = np.sort(mesh.edges, axis=1)
    _, edge_counts = np.unique(edges, axis=0, return_counts=True)
    if np.any(edge_counts > 2):
        raise MeshError(f'{what} is non-manifold: {int(np.sum(edge_counts > 2))} edges are '
                        f'shared by more than two triangles.')
    open_edges = int(np.sum(edge_counts == 1))
    if open_edges:
        # Refused rather than patched: a silently filled hole changes the displaced volume.
        raise MeshError(f'{what} is not closed: it has {open_edges} boundary edges, and the '
                        f'hydrostatic force needs a watertight hull (close the holes in your '
                        f'modeller).')
    if mesh.is_winding_consistent:
        trimesh.repair.fix_inversion(mesh, multibody=True)  # cheap: flip inside-out bodies
    else:
        trimesh.repair.fix_normals(mesh, multibody=True)  # graph walk (networkx), slower
    faces = np.asarray(mesh.faces, dtype=np.int64)
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    if not mesh.is_winding_consistent:
        raise MeshError(f'{what} has a winding that could not be made consistent.')
    if signed_volume(vertices, faces) <= 0.0:
        raise MeshError(f'{what} encloses no positive volume after fixing its winding.')
    return vertices, faces, weights


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Return the signed volume (m^3) enclosed by a triangle mesh (positive when outward)."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum('ij,ij->i', a, np.cross(b, c)).sum() / 6.0)
