"""The simulated hull (thesis §2.1, §2.4, §2.6): a closed triangle mesh with centroid masses.

:func:`load_hull` turns the ``ship.*`` parameters into a :class:`Hull`: it reads a built-in or a
mesh file (OBJ, STL, PLY, GLB/glTF, OFF via trimesh), cleans it (polygons triangulated, scenes
concatenated, coincident vertices welded, degenerate and duplicate triangles dropped, winding
made consistent and outward), refuses what cannot be simulated (NaN, open or non-manifold
meshes), distributes the mass over the triangle centroids (thesis 2.20-2.23) and computes the
centre of mass and the inertia tensor (thesis 2.4).  Every refusal is a one-sentence
:class:`~ship_sim.errors.MeshError`.
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from typing import Optional

import numpy as np

from ship_sim.config import Config
from ship_sim.errors import MeshError
from ship_sim.geometry.mesh import clean_mesh, triangle_geometry, weld
from ship_sim.hull import builtin as builtin_hulls
from ship_sim.hull.mass import center_of_mass, centroid_masses, inertia_tensor

#: File extensions load_hull accepts for ship.mesh and ship.render_mesh.
MESH_EXTENSIONS = ('.obj', '.stl', '.ply', '.glb', '.gltf', '.off')
#: Extensions of per-vertex weight files for ship.weights.
WEIGHT_EXTENSIONS = ('.txt', '.csv', '.npy')
#: Rec. 709 luma coefficients: a painted vertex colour -> weight (white = 1, black = 0).
LUMA = np.array([0.2126, 0.7152, 0.0722])


@dataclass(frozen=True, eq=False)
class Hull:
    """A rigid hull: simulation mesh, centroid particles and masses, and a render mesh.

    Equality and hashing are by identity (arrays have no single truth value).
    """

    name: str
    vertices: np.ndarray  # (V, 3) float64, model frame (x bow, y port, z up), m
    faces: np.ndarray  # (F, 3) int64, outward (counter-clockwise) winding
    centroids: np.ndarray  # (F, 3) m, model frame
    normals: np.ndarray  # (F, 3) unit outward
    areas: np.ndarray  # (F,) m^2
    vertex_weights: np.ndarray  # (V,) painted weights in [0, 1] (ones if uniform)
    masses: np.ndarray  # (F,) kg, centroid masses (thesis 2.20-2.23), sum == total_mass
    total_mass: float  # kg
    center_of_mass: np.ndarray  # (3,) m, model frame
    inertia: np.ndarray  # (3, 3) kg m^2 about the COM, model-frame axes (thesis 2.4)
    render_vertices: np.ndarray  # (Vr, 3) m, model frame (the display/proxy mesh)
    render_faces: np.ndarray  # (Fr, 3)

    @property
    def volume(self) -> float:
        """Enclosed volume in m^3 (divergence theorem; positive for outward winding)."""
        return float(np.sum(self.areas * np.einsum('ij,ij->i', self.centroids,
                                                   self.normals)) / 3.0)


def _frozen(array: np.ndarray, dtype) -> np.ndarray:
    out = np.array(array, dtype=dtype, copy=True, order='C')
    out.setflags(write=False)
    return out


# --- reading files --------------------------------------------------------------------------

MAX_EXTENT = 1.0e6  # m, largest |vertex coordinate| of a mesh file after ship.scale


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return (text[0].rstrip('.') if text else type(error).__name__)[:200]


def _read_mesh_file(path: str, what: str) -> tuple[np.ndarray, np.ndarray, Optional[np.ndarray]]:
    """Read ``path`` with trimesh without merging: (vertices, faces, RGBA colours or None)."""
    import trimesh  # local: importing trimesh costs ~0.3 s, built-ins do not need it

    if os.path.isdir(path):
        raise MeshError(f"{what} file '{path}' is a folder; expected a mesh file.")
    if not os.path.isfile(path):
        raise MeshError(f"{what} file '{path}' does not exist.")
    extension = os.path.splitext(path)[1].lower()
    if extension not in MESH_EXTENSIONS:
        raise MeshError(f"{what} file '{path}' has an unsupported extension; expected one of "
                        f"{', '.join(MESH_EXTENSIONS)}.")
    if os.path.getsize(path) == 0:
        raise MeshError(f"{what} file '{path}' is empty.")
    try:
        loaded = trimesh.load(path, process=False)
    except Exception as error:  # trimesh raises many types on malformed files
        reason = _first_line(error).rstrip('!.')
        if isinstance(error, (ImportError, KeyError, IndexError)) or ' ' not in reason:
            reason = 'malformed content'  # trimesh's own message would mislead here
        raise MeshError(f"{what} file '{path}' could not be read as a mesh of type "
                        f'{extension[1:].upper()} ({reason}).') from None
    meshes = []
    if isinstance(loaded, trimesh.Scene):
        try:
            # Scenes (glTF, multi-object OBJ) are flattened with their node transforms.
            meshes = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)]
        except Exception as error:
            raise MeshError(f"{what} file '{path}' holds a scene that could not be flattened "
                            f'({_first_line(error)}).') from None
    elif isinstance(loaded, trimesh.Trimesh):
        meshes = [loaded]
    meshes = [m for m in meshes if len(m.faces) > 0]
    if not meshes:
        raise MeshError(f"{what} file '{path}' contains no triangles.")
    vertices, faces, colours = [], [], []
    offset = 0
    for mesh in meshes:
        vertices.append(np.asarray(mesh.vertices, dtype=np.float64))
        faces.append(np.asarray(mesh.faces, dtype=np.int64) + offset)
        offset += len(mesh.vertices)
        colour = None
        try:
            if mesh.visual.kind == 'vertex':
                colour = np.asarray(mesh.visual.vertex_colors, dtype=np.float64)
        except Exception:
            colour = None
        colours.append(colour)
    all_colours = None
    if all(c is not None and len(c) == len(v) for c, v in zip(colours, vertices)):
        all_colours = np.concatenate(colours)
    return np.concatenate(vertices), np.concatenate(faces), all_colours


def _read_weights_file(path: str) -> np.ndarray:
    if os.path.isdir(path):
        raise MeshError(f"ship.weights file '{path}' is a folder; expected a text or .npy file.")
    if not os.path.isfile(path):
        raise MeshError(f"ship.weights file '{path}' does not exist.")
    try:
        if path.lower().endswith('.npy'):
            weights = np.load(path, allow_pickle=False)
        else:
            with open(path, 'r', encoding='utf-8') as handle:
                text = handle.read().replace(',', ' ').replace(';', ' ')
            weights = np.array([float(token) for token in text.split()])
    except Exception as error:
        raise MeshError(f"ship.weights file '{path}' could not be read as one number per "
                        f'vertex ({_first_line(error)}).') from None
    return np.asarray(weights, dtype=np.float64).reshape(-1)


def _check_weights(weights: np.ndarray, source: str) -> np.ndarray:
    if not np.all(np.isfinite(weights)):
        raise MeshError(f'{source} contains NaN or infinite weights; expected numbers in [0, 1].')
    if weights.min() < 0.0 or weights.max() > 1.0:
        raise MeshError(f'{source} has weights from {weights.min():g} to {weights.max():g}; '
                        f'expected every weight in [0, 1].')
    if not np.any(weights > 0.0):
        raise MeshError(f'{source} has all weights zero; at least one vertex must carry mass.')
    return weights


# --- cleaning -------------------------------------------------------------------------------


# --- load_hull ------------------------------------------------------------------------------


def _render_mesh(config: Config, default: tuple[np.ndarray, np.ndarray],
                 scale: float) -> tuple[np.ndarray, np.ndarray]:
    name = config['ship.render_mesh']
    if not name:
        return default
    if name.startswith('builtin:'):
        built = builtin_hulls.builtin_hull(name, tuple(config['ship.box_size']))
        return built.render_vertices * scale, np.asarray(built.render_faces)
    vertices, faces, _ = _read_mesh_file(name, 'ship.render_mesh')
    if not np.all(np.isfinite(vertices)):
        raise MeshError(f"ship.render_mesh file '{name}' has NaN or infinite vertex "
                        f'coordinates.')
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise MeshError(f"ship.render_mesh file '{name}' has triangles that index missing "
                        f'vertices.')
    return vertices * scale, faces


def load_hull(config: Config) -> Hull:
    """Build the :class:`Hull` described by the ``ship.*`` parameters of ``config``."""
    name = config['ship.mesh']
    scale = float(config['ship.scale'])
    weights_spec = config['ship.weights']
    mass = float(config['ship.mass'])
    if not name:
        raise MeshError('ship.mesh is empty; expected a mesh file or builtin:torus, '
                        'builtin:box or builtin:cargo.')
    if name.startswith('builtin:'):
        built = builtin_hulls.builtin_hull(name, tuple(config['ship.box_size']))
        vertices = built.vertices * scale
        faces = np.asarray(built.faces)
        # A scaled built-in keeps its nominal density (mass grows with the volume).
        nominal = built.nominal_mass * scale ** 3
        if weights_spec == '':
            weights = built.paintings['default']
        elif weights_spec == 'vertex_colors':
            raise MeshError(f"ship.weights 'vertex_colors' needs a mesh file with vertex "
                            f"colours, but ship.mesh is the built-in '{name}'.")
        elif weights_spec in built.paintings:
            weights = built.paintings[weights_spec]
        elif weights_spec.lower().endswith(WEIGHT_EXTENSIONS):
            weights = _read_weights_file(weights_spec)
            if len(weights) != len(vertices):
                raise MeshError(f"ship.weights file '{weights_spec}' has {len(weights)} "
                                f"weights but '{name}' has {len(vertices)} vertices.")
        else:
            raise MeshError(_bad_painting(weights_spec, name, built.paintings))
        weights = _check_weights(np.asarray(weights, dtype=np.float64),
                                 f"ship.weights '{weights_spec or 'default'}'")
        render = (built.render_vertices * scale, np.asarray(built.render_faces))
    else:
        raw_vertices, raw_faces, colours = _read_mesh_file(name, 'ship.mesh')
        if not np.all(np.isfinite(raw_vertices)):
            raise MeshError(f"ship.mesh file '{name}' has NaN or infinite vertex coordinates.")
        extent = float(np.max(np.abs(raw_vertices), initial=0.0)) * scale
        if extent > MAX_EXTENT:  # 1e308 coordinates would overflow the geometry into NaN
            raise MeshError(f"ship.mesh file '{name}' has vertex coordinates up to {extent:.3g} m "
                            f'(after ship.scale = {scale:g}); expected a hull within '
                            f'{MAX_EXTENT:g} m of its origin.')
        nominal = 0.0
        raw_weights = None
        if weights_spec in ('', 'uniform'):
            raw_weights = None
        elif weights_spec == 'vertex_colors':
            if colours is None:
                raise MeshError(f"ship.weights is 'vertex_colors' but ship.mesh file '{name}' "
                                f'has no per-vertex colours.')
            raw_weights = _check_weights(colours[:, :3] @ LUMA / 255.0,
                                         f"the vertex colours of '{name}'")
        elif weights_spec.lower().endswith(WEIGHT_EXTENSIONS):
            raw_weights = _check_weights(_read_weights_file(weights_spec),
                                         f"ship.weights file '{weights_spec}'")
        else:
            raise MeshError(_bad_painting(weights_spec, name, {'uniform': None}))
        if raw_weights is not None and len(raw_weights) != len(raw_vertices):
            # Also accept weights in the welded vertex order (e.g. written from a Hull).
            welded, _, mapping = weld(raw_vertices, raw_faces)
            if len(raw_weights) != len(welded):
                raise MeshError(f"ship.weights '{weights_spec}' has {len(raw_weights)} weights "
                                f"but ship.mesh file '{name}' has {len(raw_vertices)} vertices "
                                f'as stored ({len(welded)} after welding).')
            raw_weights = raw_weights[mapping]
        vertices, faces, weights = clean_mesh(raw_vertices * scale, raw_faces, raw_weights,
                                              f"ship.mesh file '{name}'")
        if weights is None:
            weights = np.ones(len(vertices))
        else:
            weights = _check_weights(weights, f"ship.weights '{weights_spec}' after welding")
        render = (vertices, faces)
    if mass == 0.0:
        if nominal <= 0.0:
            raise MeshError(f"ship.mass is 0 but ship.mesh file '{name}' has no nominal mass; "
                            f'set ship.mass in kg.')
        mass = nominal
    render_vertices, render_faces = _render_mesh(config, render, scale)
    centroids, normals, areas = triangle_geometry(vertices, faces)
    uniform = bool(np.all(weights == 1.0))
    masses = centroid_masses(faces, areas, mass, None if uniform else weights)
    com = center_of_mass(centroids, masses)
    inertia = inertia_tensor(centroids, masses, com)
    return Hull(
        name=name,
        vertices=_frozen(vertices, np.float64),
        faces=_frozen(faces, np.int64),
        centroids=_frozen(centroids, np.float64),
        normals=_frozen(normals, np.float64),
        areas=_frozen(areas, np.float64),
        vertex_weights=_frozen(weights, np.float64),
        masses=_frozen(masses, np.float64),
        total_mass=float(mass),
        center_of_mass=_frozen(com, np.float64),
        inertia=_frozen(inertia, np.float64),
        render_vertices=_frozen(render_vertices, np.float64),
        render_faces=_frozen(render_faces, np.int64),
    )


def _bad_painting(spec: str, mesh: str, paintings) -> str:
    if spec == 'nose_heavy':
        return (f"ship.weights 'nose_heavy' is a painting of builtin:cargo only, not of "
                f"'{mesh}'.")
    names = sorted(set(paintings) - {'default'})
    options = ', '.join(repr(n) for n in names + ['vertex_colors'] if n)
    return (f"ship.weights '{spec}' is neither a painting of '{mesh}' ({options}) nor "
            'a .txt/.csv/.npy weight file.')
