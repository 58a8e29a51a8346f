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
from ship_sim.geometry.mesh import clean_mesh, signed_volume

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


# --- cargo ship -----------------------------------------------------------------------------
# A procedural feeder container ship comparable to the thesis' 12,000 t "Maersk Arun": stations
# every ~1.3 m, each a superellipse half-section (boxy amidships, U/V-shaped at the ends), a fine
# raked bow, a run rising to a rounded overhanging stern, a flat deck and an aft deckhouse.

CARGO_LENGTH = 160.0  # m, over the deck, stern to stem
CARGO_BEAM = 26.0  # m
CARGO_DEPTH = 14.0  # m, keel to deck
CARGO_BASELINE = -4.3  # m, model z of the keel: the 12,000 t waterline is near z = 0
CARGO_MASS = 1.2e7  # kg, thesis §3
CARGO_EDGE = 1.3  # m, target triangle edge of the simulation mesh
CARGO_RENDER_EDGE = 5.0  # m, the coarse render mesh
BOW_RAKE = 9.0  # m, stem set back at the keel
STERN_RAKE = 5.0  # m, stern overhang
HOUSE = (0.09, 0.19, 9.0, 12.0)  # deckhouse: from, to (fraction of length), half width, height


def _smoothstep(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _station_shape(xi: float) -> tuple[float, float, float]:
    """Deck half-breadth a (m), keel height zk (m) and section exponent n at xi = x / L."""
    half = CARGO_BEAM / 2.0
    if xi >= 0.62:  # forebody: fine entrance, flared sections
        t = (xi - 0.62) / 0.38
        return half * (1.0 - t ** 2.0), 0.0, 10.0 - 7.5 * t ** 0.8
    if xi <= 0.30:  # afterbody: the run rises towards the stern
        s = (0.30 - xi) / 0.30
        return (half * (1.0 - s ** 3.5), 0.42 * CARGO_DEPTH * s ** 2.2,
                10.0 - 6.0 * s ** 1.5)
    return half, 0.0, 10.0  # parallel midbody


def _half_section(xi: float, edge: float) -> np.ndarray:
    """Port half-section (y, z) from the deck edge down to the keel, a point every ~edge m."""
    a, zk, n = _station_shape(xi)
    theta = np.linspace(0.5 * math.pi, 0.0, 400)
    sin, cos = np.sin(theta), np.cos(theta)
    sin[-1], cos[0] = 0.0, 0.0
    y = a * sin ** (2.0 / n)  # superellipse |y/a|^n + |(D - z)/(D - zk)|^n = 1
    z = CARGO_DEPTH - (CARGO_DEPTH - zk) * cos ** (2.0 / n)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    target = np.linspace(0.0, s[-1], max(1, int(round(s[-1] / edge))) + 1)
    return np.stack([np.interp(target, s, y), np.interp(target, s, z)], -1)


def _strip(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Triangulate the band between polylines a and b, always taking the shorter diagonal."""
    i = j = 0
    na, nb = len(a) - 1, len(b) - 1
    faces = []
    while i < na or j < nb:
        if i < na and (j == nb or np.sum((a[i + 1] - b[j]) ** 2)
                       <= np.sum((a[i] - b[j + 1]) ** 2)):
            faces.append((i, i + 1, na + 1 + j))
            i += 1
        else:
            faces.append((i, na + 2 + j, na + 1 + j))
            j += 1
    return np.concatenate([a, b]), np.array(faces, dtype=np.int64)


def _grid(origin: np.ndarray, du: np.ndarray, dv: np.ndarray, nu: int, nv: int
          ) -> tuple[np.ndarray, np.ndarray]:
    """A planar nu x nv grid of quads (two triangles each) spanned by du and dv."""
    uu, vv = np.meshgrid(np.linspace(0.0, 1.0, nu + 1), np.linspace(0.0, 1.0, nv + 1),
                         indexing='ij')
    points = origin + uu[..., None] * du + vv[..., None] * dv
    return points.reshape(-1, 3), _grid_faces(nu + 1, nv + 1, False, False)


def cargo_mesh(edge: float) -> tuple[np.ndarray, np.ndarray]:
    """Closed cargo-ship surface, triangles of edge ~``edge`` m, outward (not yet welded).

    The port half (y >= 0) is built and mirrored, so the mesh is exactly symmetric.
    """
    depth = CARGO_DEPTH
    n_st = max(8, int(round(CARGO_LENGTH / edge)))
    xs = np.linspace(0.0, CARGO_LENGTH, n_st + 1)
    i0, i1 = int(round(HOUSE[0] * n_st)), int(round(HOUSE[1] * n_st))
    w, house_height = HOUSE[2], HOUSE[3]
    k_mid = max(1, int(round(w / edge)))
    sections, decks = [], []
    for i, x in enumerate(xs):
        yz = _half_section(x / CARGO_LENGTH, edge)
        sections.append(np.column_stack([np.full(len(yz), x), yz]))
        a = yz[0, 0]
        if i0 <= i <= i1:  # half deck rows split at the deckhouse wall
            parts = [np.linspace(a, w, max(1, int(round((a - w) / edge))) + 1),
                     np.linspace(w, 0.0, k_mid + 1)]
        else:
            parts = [np.linspace(a, 0.0, max(1, int(round(a / edge))) + 1)]
        decks.append([np.column_stack([np.full(len(p), x), p, np.full(len(p), depth)])
                      for p in parts])
    pieces = []
    for i in range(n_st):
        pieces.append(_strip(sections[i + 1], sections[i]))  # side
        if i0 <= i < i1:
            pieces.append(_strip(decks[i][0], decks[i + 1][0]))  # deck beside the house
        else:
            pieces.append(_strip(*(np.concatenate([d[0]] + [p[1:] for p in d[1:]])
                                   for d in (decks[i], decks[i + 1]))))
    x0, x1 = xs[i0], xs[i1]
    nz, nx = max(1, int(round(house_height / edge))), i1 - i0
    along, up, across = (np.array([x1 - x0, 0.0, 0.0]), np.array([0.0, 0.0, house_height]),
                         np.array([0.0, -w, 0.0]))
    pieces += [_grid(np.array([x0, w, depth]), up, along, nz, nx),  # side wall
               _grid(np.array([x0, w, depth]), across, up, k_mid, nz),  # aft wall
               _grid(np.array([x1, w, depth]), up, across, nz, k_mid),  # front wall
               _grid(np.array([x0, w, depth + house_height]), across, along, k_mid, nx)]
    mirror = np.array([1.0, -1.0, 1.0])
    pieces += [(points * mirror, faces[:, ::-1]) for points, faces in pieces]  # starboard
    offsets = np.cumsum([0] + [len(p) for p, _ in pieces])
    vertices = np.concatenate([p for p, _ in pieces])
    faces = np.concatenate([f + o for (_, f), o in zip(pieces, offsets)])
    # Bow rake and stern overhang: a smooth shear of x with height (keeps coincident points
    # coincident, so the welded surface stays closed).
    xi = vertices[:, 0] / CARGO_LENGTH
    zn = np.clip(vertices[:, 2] / depth, 0.0, 1.0)
    vertices[:, 0] += (_smoothstep((0.09 - xi) / 0.09) * STERN_RAKE * (1.0 - zn)
                       - _smoothstep((xi - 0.70) / 0.30) * BOW_RAKE * (1.0 - zn) ** 1.5)
    vertices[:, 0] -= CARGO_LENGTH / 2.0  # midship at x = 0
    vertices[:, 2] += CARGO_BASELINE
    return vertices, faces


def _cargo_paintings(vertices: np.ndarray) -> dict[str, np.ndarray]:
    """Default (heavy low, slightly forward) and nose-heavy (thesis §3.6) vertex weights."""
    xi = np.clip(vertices[:, 0] / CARGO_LENGTH + 0.5, 0.0, 1.0)  # 0 stern .. 1 bow
    zn = np.clip((vertices[:, 2] - CARGO_BASELINE) / CARGO_DEPTH, 0.0, 1.0)  # 0 keel .. 1 deck
    low = 0.25 + 0.75 * (1.0 - zn) ** 2
    default = low * (0.75 + 0.25 * xi)
    nose = low * (0.1 + 0.9 * xi ** 4)
    return {'default': default / default.max(), 'nose_heavy': nose / nose.max(),
            'uniform': np.ones(len(vertices))}


@functools.lru_cache(maxsize=None)
def _cargo() -> BuiltinHull:
    vertices, faces, _ = clean_mesh(*cargo_mesh(CARGO_EDGE), None, 'builtin:cargo')
    render_v, render_f, _ = clean_mesh(*cargo_mesh(CARGO_RENDER_EDGE), None,
                                       'builtin:cargo render mesh')
    paintings = {k: _frozen(v, np.float64) for k, v in _cargo_paintings(vertices).items()}
    return BuiltinHull('builtin:cargo', _frozen(vertices, np.float64), _frozen(faces, np.int64),
                       _frozen(render_v, np.float64), _frozen(render_f, np.int64), CARGO_MASS,
                       paintings)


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
    if name == 'builtin:cargo':
        return _cargo()
    raise MeshError(f"ship.mesh '{name}' is not a built-in hull; expected one of "
                    f"{', '.join(BUILTIN_NAMES)} or a mesh file.")


# --- default actuators (control.mode actuators; format: ship_sim/vessel/actuators.py) --------

#: Full-power thrust of builtin:cargo's propeller at 15 knots, N: the ITTC-57 resistance (form
#: factor 0.2, wetted area 3,9xx m^2 from the mesh) at 15 knots, 218 kN, plus the rudder's drag
#: in the slipstream, so full power gives about 15 knots (docs/vessel.md).
CARGO_PROPELLER_THRUST = 2.25e5
#: Its open-water line K_T = K_T0 (1 - J / J_0), a straight line chosen for a four-bladed
#: screw of P/D ~ 1, not fitted to B-series tables (ship_sim/vessel/actuators.py), and
#: Taylor's wake fraction of a single screw, w = 0.5 C_B - 0.05 ~ 0.3 at C_B 0.72.
CARGO_OPEN_WATER = (0.45, 1.1)
CARGO_WAKE_FRACTION = 0.3
#: Its bollard pull, N: the setting that delivers CARGO_PROPELLER_THRUST at 15 knots,
#: T_b - (D sqrt(rho K_T0) / J_0) sqrt(T_b) (1 - w) V = 225 kN at rho 1020, D 4.5 m:
#: 588 kN (106 rpm, J = 0.68 at 15 knots).
CARGO_PROPELLER_BOLLARD = 5.88e5


def builtin_actuators(name: str, box: tuple, mass: float) -> list[dict]:
    """The default actuators of a built-in hull (model frame), [] for other meshes.

    ``box`` = (low (3,), high (3,)) is the hull's bounding box (after ``ship.scale``), so the
    mount points follow the scale; thrust scales with the cube of the length scale.
    """
    low, high = (np.asarray(b, float) for b in box)
    size = high - low
    if name == 'builtin:torus':
        # four azimuth thrusters under the ring at 45 deg, thesis torus 2 m across: 60 N each
        s = (size[0] / 3.0) ** 3
        radius = 0.5 * (0.5 * size[0] + 0.5 * size[0] / 3.0) / math.sqrt(2.0)
        z = low[2] + 0.1 * size[2]                   # under the 0.17 m draft at 500 kg
        return [{'name': f'azimuth_{tag}', 'type': 'azimuth',
                 'position': [sx * radius, sy * radius, z], 'max_forward': 60.0 * s,
                 'time_constant': 0.5, 'rate_limit': 1.5}
                for tag, sx, sy in (('fl', 1, 1), ('fr', 1, -1), ('rl', -1, 1),
                                    ('rr', -1, -1))]
    if name == 'builtin:box':
        # two stern thrusters (together 0.025 m/s^2 at full power) and a bow tunnel thruster
        thrust = 0.0125 * mass
        x_stern, x_bow = low[0] + 0.05 * size[0], high[0] - 0.1 * size[0]
        z = low[2] + 0.25 * size[2]
        return [
            {'name': 'stern_port', 'type': 'thruster', 'position': [x_stern, 0.25 * size[1], z],
             'direction': [1.0, 0.0, 0.0], 'max_forward': thrust, 'max_reverse': thrust,
             'time_constant': 1.0},
            {'name': 'stern_starboard', 'type': 'thruster',
             'position': [x_stern, -0.25 * size[1], z], 'direction': [1.0, 0.0, 0.0],
             'max_forward': thrust, 'max_reverse': thrust, 'time_constant': 1.0},
            {'name': 'bow_tunnel', 'type': 'thruster', 'position': [x_bow, 0.0, z],
             'direction': [0.0, 1.0, 0.0], 'max_forward': 0.5 * thrust,
             'max_reverse': 0.5 * thrust, 'time_constant': 1.0},
        ]
    if name == 'builtin:cargo':
        s = size[0] / CARGO_LENGTH
        keel = low[2]
        return [
            # fixed-pitch propeller, 4.5 m diameter, its shaft 2.3 m above the keel
            {'name': 'propeller', 'type': 'thruster',
             'position': [low[0] + 0.075 * size[0], 0.0, keel + 2.3 * s],
             'direction': [1.0, 0.0, 0.0], 'max_forward': CARGO_PROPELLER_BOLLARD * s ** 3,
             'max_reverse': 0.6 * CARGO_PROPELLER_THRUST * s ** 3, 'time_constant': 8.0,
             'diameter': 4.5 * s, 'open_water': list(CARGO_OPEN_WATER),
             'wake_fraction': CARGO_WAKE_FRACTION},
            # spade rudder in its slipstream: 1.8 % of L T, 35 deg, 2.3 deg/s (IMO SOLAS II-1)
            {'name': 'rudder', 'type': 'rudder',
             'position': [low[0] + 0.06 * size[0], 0.0, keel + 2.3 * s],
             'area': 11.5 * s * s, 'aspect_ratio': 1.6, 'stall_angle': math.radians(40.0),
             'max_angle': math.radians(35.0), 'rate_limit': math.radians(2.32),
             'propeller': 'propeller'},
            # bow tunnel thruster
            {'name': 'bow_thruster', 'type': 'thruster',
             'position': [high[0] - 0.1 * size[0], 0.0, keel + 2.0 * s],
             'direction': [0.0, 1.0, 0.0], 'max_forward': 1.5e5 * s ** 3,
             'max_reverse': 1.5e5 * s ** 3, 'time_constant': 3.0},
        ]
    return []
