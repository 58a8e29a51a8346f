"""Mass distribution over the triangle centroids (thesis §2.4) and the rigid-body moments.

Every triangle centroid of the simulation mesh is a particle (thesis §2.1).  Its mass is either
proportional to the triangle area (uniform, thesis 2.20) or follows per-vertex weights an
artist painted on the mesh (thesis 2.21-2.23).  The centre of mass and the inertia tensor
(thesis 2.4) follow from those particles.  Pure numpy; inputs are validated.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from ship_sim.errors import MeshError


def _as_faces(faces: np.ndarray) -> np.ndarray:
    faces = np.asarray(faces)
    if faces.ndim != 2 or faces.shape[1] != 3 or faces.shape[0] == 0:
        raise MeshError(f'faces must be a non-empty (F, 3) index array, got shape {faces.shape}.')
    if not np.issubdtype(faces.dtype, np.integer):
        raise MeshError(f'faces must hold integer vertex indices, got dtype {faces.dtype}.')
    if faces.min() < 0:
        raise MeshError('faces must hold non-negative vertex indices.')
    return faces.astype(np.int64, copy=False)


def centroid_masses(faces: np.ndarray, areas: np.ndarray, total_mass: float,
                    vertex_weights: Optional[np.ndarray] = None) -> np.ndarray:
    """Return the (F,) centroid masses in kg; they sum to ``total_mass``.

    ``areas`` (m^2) are the triangle areas.  Without ``vertex_weights`` the mass is uniform by
    area (thesis 2.20); with them (one weight in [0, 1] per vertex) it follows the painting
    (thesis 2.21-2.23).
    """
    faces = _as_faces(faces)
    areas = np.asarray(areas, dtype=np.float64)
    if areas.shape != (faces.shape[0],):
        raise MeshError(f'areas must have one entry per face ({faces.shape[0]}), '
                        f'got shape {areas.shape}.')
    if not np.all(np.isfinite(areas)) or np.any(areas < 0.0):
        raise MeshError('triangle areas must be finite and non-negative.')
    total_area = float(areas.sum())
    if total_area <= 0.0:
        raise MeshError('the mesh has zero total area, so no mass can be distributed.')
    total_mass = float(total_mass)
    if not np.isfinite(total_mass) or total_mass <= 0.0:
        raise MeshError(f'the total mass must be a positive finite number of kg, '
                        f'got {total_mass!r}.')
    if vertex_weights is None:
        masses = total_mass * areas / total_area  # thesis (2.20)
    else:
        weights = np.asarray(vertex_weights, dtype=np.float64)
        if weights.ndim != 1 or weights.shape[0] <= faces.max():
            raise MeshError(f'vertex weights must be one number per vertex (at least '
                            f'{faces.max() + 1}), got shape {weights.shape}.')
        if not np.all(np.isfinite(weights)):
            raise MeshError('vertex weights must be finite numbers, found NaN or infinity.')
        if weights.min() < 0.0 or weights.max() > 1.0:
            raise MeshError(f'vertex weights must lie in [0, 1], found values from '
                            f'{weights.min():g} to {weights.max():g}.')
        per_face = weights[faces].sum(axis=1)  # W_a + W_b + W_c
        denominator = float(np.dot(areas, per_face))  # thesis (2.21): D
        if denominator <= 0.0:
            raise MeshError('vertex weights are zero on every triangle, so no mass can be '
                            'distributed.')
        normalised_sum = per_face * (total_area / denominator)  # thesis (2.22): W'_v
        masses = (total_mass / total_area) * normalised_sum * areas  # thesis (2.23)
    # The formulas sum to total_mass analytically; remove the round-off residue.
    masses *= total_mass / masses.sum()
    return masses


def center_of_mass(centroids: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """Return the (3,) mass-weighted mean of the centroid positions (same frame, m)."""
    centroids = np.asarray(centroids, dtype=np.float64)
    masses = np.asarray(masses, dtype=np.float64)
    if centroids.ndim != 2 or centroids.shape[1] != 3 or masses.shape != (centroids.shape[0],):
        raise MeshError(f'centroids (F, 3) and masses (F,) must match, got shapes '
                        f'{centroids.shape} and {masses.shape}.')
    total = masses.sum()
    if not np.isfinite(total) or total <= 0.0:
        raise MeshError('the centroid masses must have a positive finite sum.')
    return masses @ centroids / total


def inertia_tensor(centroids: np.ndarray, masses: np.ndarray,
                   center: np.ndarray) -> np.ndarray:
    """Return the (3, 3) inertia tensor in kg m^2 of the point masses about ``center``.

    thesis (2.4): I = sum_a m_a (|r_a|^2 1 - r_a r_a^T), r_a = c_a - center.
    """
    centroids = np.asarray(centroids, dtype=np.float64)
    masses = np.asarray(masses, dtype=np.float64)
    center = np.asarray(center, dtype=np.float64).reshape(3)
    if centroids.ndim != 2 or centroids.shape[1] != 3 or masses.shape != (centroids.shape[0],):
        raise MeshError(f'centroids (F, 3) and masses (F,) must match, got shapes '
                        f'{centroids.shape} and {masses.shape}.')
    r = centroids - center
    second = (r * masses[:, None]).T @ r  # sum m r r^T
    inertia = np.trace(second) * np.eye(3) - second  # thesis (2.4)
    return 0.5 * (inertia + inertia.T)
