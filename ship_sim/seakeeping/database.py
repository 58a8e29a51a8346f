"""A hull's hydrodynamic database: A(omega), B(omega), A_inf and X(omega, beta) from Capytaine.

Linear potential flow (Faltinsen, *Sea Loads on Ships and Offshore Structures*, ch. 3-5) for the
six rigid-body modes (surge, sway, heave, roll, pitch, yaw) about the centre of mass, solved by
Capytaine (an independent BEM code, the optional ``seakeeping`` extra) on the hull's BEM mesh at
its calm-water equilibrium (:func:`ship_sim.hull.equilibrium.solve_equilibrium`), with a lid on
the waterplane against irregular frequencies.

Frame and conventions (Capytaine's): the BEM frame is the world frame with the centre of mass at
x = y = 0, the ship's yaw 0 (model x, the bow, along +x) and the equilibrium heave, roll and
pitch; time factor ``e^{-i omega t}``; a wave of unit amplitude travelling to direction ``beta``
(counter-clockwise from the bow) has the elevation ``eta = cos(k (x cos beta + y sin beta) -
omega t)`` and exerts ``F(t) = Re{X(omega, beta) e^{-i omega t}}`` (N or N m per m of
amplitude); ``beta = pi`` is a head sea.

The dataset is Capytaine's own (``cpt.assemble_dataset``, written with
``capytaine.io.xarray.save_dataset_as_netcdf``) plus ``added_mass_inf`` and the attributes
``ship_sim_key`` (the cache key), ``ship_sim_key_fields`` (JSON of what the key hashes) and
``ship_sim_command`` (how it was made).  The key hashes the BEM mesh, the mass distribution
(mass, centre of mass, inertia), the equilibrium draft and attitude, density, gravity and depth;
a file whose key differs from the hull's is never used (:class:`DatabaseError`).  Files made by
others (a Capytaine NetCDF dataset without the key) come in through
:func:`read_user_coefficients`.
"""
from __future__ import annotations

from dataclasses import dataclass
import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

from ship_sim.config import Config
from ship_sim.errors import ShipSimError

#: Capytaine's names of the rigid-body modes, in the order of every 6-vector and 6x6 matrix here.
DOFS = ('Surge', 'Sway', 'Heave', 'Roll', 'Pitch', 'Yaw')
#: Folder of the databases shipped with the package for the builtin hulls.
DATA_DIR = Path(__file__).resolve().parent / 'data'
#: Builtin hull -> shipped database file (made by ``ship-sim seakeeping --prepare``).
SHIPPED = {'builtin:box': DATA_DIR / 'box.nc', 'builtin:cargo': DATA_DIR / 'cargo.nc',
           'builtin:torus': DATA_DIR / 'torus.nc'}
#: BEM panel edge of the builtin cargo ship (m): coarser than its 1.3 m simulation mesh.
CARGO_BEM_EDGE = 2.5
#: Triangles of the whole builtin box BEM mesh (about half of them wet).
BOX_BEM_TRIANGLES = 2200
#: Midpoint subdivisions of the builtin torus' 800-triangle simulation mesh for its BEM mesh
#: (3,200 triangles: 1,120 wet panels, a 364-panel lid): the same flat facets, so the same
#: displacement and waterplane at the simulation's equilibrium, but panels small enough for
#: waves up to 8.2 rad/s (Capytaine's rule: a wavelength of at least 8 panel radii; the
#: simulation mesh itself only up to 5.8 rad/s, and above that its B(omega) went negative).
TORUS_BEM_SUBDIVISIONS = 1
#: Default frequency band in units of sqrt(g / L) (L the hull's length) and its sample count.
BAND = (0.1, 8.0)
N_FREQUENCIES = 48
#: Hulls whose band and count differ: the torus' ring holds an interior free surface (a
#: moonpool) with its own resonances, each a sharp peak of B(omega) that needs several samples
#: (see docs/seakeeping.md); its band ends where its BEM mesh stops resolving the waves, 4.4
#: sqrt(g/L) = 7.95 rad/s, sampled every 0.1 rad/s.
BANDS = {'builtin:torus': ((0.1, 3.95), 71)}
#: Default wave headings: every 15 degrees.
N_HEADINGS = 24
#: Key format version (bump when the key's content changes).
KEY_VERSION = 1


class DatabaseError(ShipSimError):
    """A database file is missing, unreadable or made for another hull or sea."""


class CapytaineMissing(ShipSimError):
    """The optional Capytaine solver is not installed."""


def require_capytaine():
    """The capytaine module, or :class:`CapytaineMissing` (one sentence)."""
    try:
        import capytaine
    except ImportError:
        raise CapytaineMissing(
            'Capytaine is not installed (pip install ship_sim[seakeeping]), so no '
            'hydrodynamic database can be solved.') from None
    capytaine.set_logging('ERROR')
    return capytaine


@dataclass(frozen=True, eq=False)
class Database:
    """Frequency-domain coefficients of one hull, SI units, 6-mode order :data:`DOFS`."""

    omega: np.ndarray  # (W,) rad/s, increasing
    headings: np.ndarray  # (H,) rad, wave travel direction relative to the bow
    added_mass: np.ndarray  # (W, 6, 6) A(omega)
    radiation_damping: np.ndarray  # (W, 6, 6) B(omega)
    added_mass_inf: np.ndarray  # (6, 6) A(omega -> inf)
    excitation: np.ndarray  # (W, H, 6) complex X = Froude-Krylov + diffraction, per m
    froude_krylov: np.ndarray  # (W, H, 6) complex
    diffraction: np.ndarray  # (W, H, 6) complex
    inertia: np.ndarray  # (6, 6) rigid-body mass matrix about the centre of mass
    stiffness: np.ndarray  # (6, 6) linear hydrostatic stiffness C (Capytaine)
    rho: float
    g: float
    depth: float  # m, 0 = deep water
    key: str
    key_fields: dict
    source: str  # where it came from (a file path, or 'solved')
    dataset: Any  # the xarray.Dataset

    @property
    def mass(self) -> float:
        return float(self.inertia[0, 0])


# --- key --------------------------------------------------------------------------------------


def _round(values) -> list:
    return [float(f'{v:.9g}') for v in np.asarray(values, float).ravel()]


def _quantised(values, quantum: float) -> list:
    """``values`` rounded to multiples of ``quantum`` (no -0.0): round-off noise of the mass
    properties and the equilibrium solve must not change the key from one machine to another."""
    out = np.round(np.asarray(values, float) / quantum) * quantum + 0.0
    return _round(out)


def _digest(array: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()[:16]


def key_fields(mesh_vertices, mesh_faces, hull, pose, rho: float, g: float,
               depth: float) -> dict:
    """What the cache key hashes: BEM mesh, mass distribution, equilibrium pose, rho, g, depth.

    ``pose`` is (z of the centre of mass, roll, pitch) at the calm-water equilibrium.  Lengths
    are kept to a micrometre, angles to 1e-7 rad, the mass to 1e-7 and the inertia to 1e-6 of its
    largest entry.
    """
    vertices = np.round(np.asarray(mesh_vertices, float), 6) + 0.0
    inertia = np.asarray(hull.inertia, float)
    return {
        'version': KEY_VERSION,
        'mesh': _digest(vertices) + _digest(np.asarray(mesh_faces, np.int64)),
        'mesh_panels': int(len(mesh_faces)),
        'mass': _quantised([hull.total_mass], 1e-7 * hull.total_mass)[0],
        'center_of_mass': _quantised(hull.center_of_mass, 1e-6),
        'inertia': _quantised(inertia, 1e-6 * float(np.max(np.abs(inertia)))),
        'draft_pose': _quantised(pose[:1], 1e-6) + _quantised(pose[1:], 1e-7),
        'density': _round([rho])[0],
        'gravity': _round([g])[0],
        'depth': _round([depth])[0],
    }


def key_of(fields: dict) -> str:
    """The cache key: a short hash of :func:`key_fields`."""
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:20]


def _differences(expected: dict, found: dict) -> str:
    names = {'mesh': 'mesh', 'mesh_panels': 'mesh', 'mass': 'mass',
             'center_of_mass': 'mass distribution', 'inertia': 'mass distribution',
             'draft_pose': 'draft', 'density': 'density', 'gravity': 'gravity',
             'depth': 'depth', 'version': 'key version'}
    diff = sorted({names.get(k, k) for k in set(expected) | set(found)
                   if expected.get(k) != found.get(k)})
    return ', '.join(diff) or 'key'


# --- the hull's BEM problem ------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class HullProblem:
    """Everything a solve needs and the key it will carry."""

    name: str
    vertices: np.ndarray  # (V, 3) BEM mesh in the model frame
    faces: np.ndarray
    hull: Any  # ship_sim.hull.loading.Hull (the simulation hull: mass distribution)
    pose: tuple  # (z, roll, pitch) of the centre of mass at equilibrium
    rotation: np.ndarray  # (3, 3) body -> world at equilibrium (yaw 0)
    rho: float
    g: float
    depth: float
    length: float  # m, waterline length scale for the default band
    fields: dict
    key: str
    draft: float = 0.0  # m, keel depth below the still water at equilibrium


def bem_mesh(config: Config, hull) -> tuple[np.ndarray, np.ndarray]:
    """The BEM mesh of the configured hull (model frame): the builtins regenerated (box ~2,200
    triangles, cargo 2.5 m panels, coarser than their simulation meshes; the torus' own mesh
    subdivided, :data:`TORUS_BEM_SUBDIVISIONS`), files as loaded."""
    from ship_sim.geometry.mesh import clean_mesh
    from ship_sim.hull import builtin

    name = config['ship.mesh']
    scale = float(config['ship.scale'])
    if name == 'builtin:box':
        size = tuple(float(s) for s in config['ship.box_size'])
        vertices, faces = builtin.box_mesh(size, BOX_BEM_TRIANGLES)
        return vertices * scale, faces
    if name == 'builtin:cargo':
        vertices, faces, _ = clean_mesh(*builtin.cargo_mesh(CARGO_BEM_EDGE), None,
                                        'builtin:cargo BEM mesh')
        return vertices * scale, faces
    if name == 'builtin:torus':
        from trimesh import remesh
        vertices, faces = np.asarray(hull.vertices, float), np.asarray(hull.faces, np.int64)
        for _ in range(TORUS_BEM_SUBDIVISIONS):
            vertices, faces = remesh.subdivide(vertices, faces)
        return vertices, faces
    return np.asarray(hull.vertices), np.asarray(hull.faces)


def hull_problem(config: Config, hull=None, mesh=None) -> HullProblem:
    """The configured hull at its calm-water equilibrium (yaw 0, x = y = 0) and its key;
    ``mesh`` (vertices, faces in the model frame) replaces :func:`bem_mesh`."""
    from scipy.spatial.transform import Rotation

    from ship_sim.hull.equilibrium import calm_water_equilibrium
    from ship_sim.hull.loading import load_hull

    hull = load_hull(config) if hull is None else hull
    rho, g = float(config['density']), float(config['gravity'])
    depth = float(config['ocean.depth'])
    eq = calm_water_equilibrium(config, hull)
    roll, pitch, _ = eq.roll, eq.pitch, eq.yaw
    pose = (float(eq.position[2]), float(roll), float(pitch))
    rotation = Rotation.from_euler('xyz', [roll, pitch, 0.0]).as_matrix()
    vertices, faces = bem_mesh(config, hull) if mesh is None else mesh
    fields = key_fields(vertices, faces, hull, pose, rho, g, depth)
    length = float(np.ptp(np.asarray(hull.vertices)[:, 0]))
    return HullProblem(config['ship.mesh'], np.asarray(vertices, float),
                       np.asarray(faces, np.int64), hull, pose, rotation, rho, g, depth,
                       length, fields, key_of(fields), float(eq.draft))


def band(name: str) -> tuple[tuple[float, float], int]:
    """(band in units of sqrt(g / L), default frequency count) of the hull called ``name``."""
    return BANDS.get(name, (BAND, N_FREQUENCIES))


def default_frequencies(problem: HullProblem, count: Optional[int] = None) -> np.ndarray:
    """``count`` frequencies (default: the hull's, :func:`band`) evenly over its band times
    sqrt(g / L)."""
    (low, high), default_count = band(problem.name)
    scale = math.sqrt(problem.g / problem.length)
    return np.linspace(low * scale, high * scale, default_count if count is None else count)


def default_headings(count: int = N_HEADINGS) -> np.ndarray:
    return np.linspace(0.0, 2.0 * math.pi, count, endpoint=False)


def _rigid_inertia(problem: HullProblem) -> np.ndarray:
    """6x6 mass matrix about the centre of mass, world axes at the equilibrium attitude."""
    hull = problem.hull
    matrix = np.zeros((6, 6))
    matrix[:3, :3] = hull.total_mass * np.eye(3)
    matrix[3:, 3:] = problem.rotation @ np.asarray(hull.inertia) @ problem.rotation.T
    return matrix


def _floating_body(cpt, problem: HullProblem):
    com_world = np.array([0.0, 0.0, problem.pose[0]])
    com_model = np.asarray(problem.hull.center_of_mass)
    world = (problem.vertices - com_model) @ problem.rotation.T + com_world
    mesh = cpt.Mesh(world, problem.faces, name=problem.name)
    dofs = cpt.rigid_body_dofs(rotation_center=com_world)
    wet = cpt.FloatingBody(mesh=mesh, dofs=dofs, center_of_mass=com_world,
                           mass=problem.hull.total_mass, name=problem.name).immersed_part()
    lid = wet.mesh.generate_lid(z=0.0)
    body = cpt.FloatingBody(mesh=wet.mesh, lid_mesh=lid, dofs=dofs, center_of_mass=com_world,
                            mass=problem.hull.total_mass, name=problem.name)
    labels = {'influenced_dof': list(DOFS), 'radiating_dof': list(DOFS)}
    import xarray as xr
    body.inertia_matrix = xr.DataArray(_rigid_inertia(problem),
                                       dims=['influenced_dof', 'radiating_dof'], coords=labels)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=problem.rho, g=problem.g)
    return body


def solve(problem: HullProblem, omegas=None, headings=None, command: str = '',
          progress: Optional[Callable[[int, int], None]] = None):
    """Solve radiation (6 modes) and diffraction (all headings) at every frequency, and A_inf.

    ``progress(done, total)`` is called after each frequency.  Returns the xarray dataset
    (Capytaine's layout plus ``added_mass_inf`` and the ship_sim attributes).
    """
    cpt = require_capytaine()
    import xarray as xr

    omegas = default_frequencies(problem) if omegas is None else np.asarray(omegas, float)
    headings = default_headings() if headings is None else np.asarray(headings, float)
    body = _floating_body(cpt, problem)
    depth = problem.depth if problem.depth > 0.0 else np.inf
    solver = cpt.BEMSolver()
    common = {'body': body, 'rho': problem.rho, 'g': problem.g, 'water_depth': depth}
    results = []
    total = len(omegas) + 1
    for i, omega in enumerate(omegas):
        problems = [cpt.RadiationProblem(radiating_dof=d, omega=omega, **common) for d in DOFS]
        problems += [cpt.DiffractionProblem(wave_direction=b, omega=omega, **common)
                     for b in headings]
        results += solver.solve_all(problems, progress_bar=False, _check_wavelength=False)
        if progress is not None:
            progress(i + 1, total)
    # A_inf: the infinite-frequency limit (phi = 0 on the free surface) in deep water; the
    # bottom's effect on it is neglected at finite depth.
    inf_common = dict(common, water_depth=np.inf)
    inf_results = solver.solve_all([cpt.RadiationProblem(radiating_dof=d, omega=np.inf,
                                                         **inf_common) for d in DOFS],
                                   progress_bar=False, _check_wavelength=False)
    if progress is not None:
        progress(total, total)
    dataset = cpt.assemble_dataset(results)
    inf = np.array([[r.added_masses[j] for j in DOFS] for r in inf_results]).T  # [infl, rad]
    dataset['added_mass_inf'] = xr.DataArray(
        inf, dims=['influenced_dof', 'radiating_dof'],
        coords={'influenced_dof': list(DOFS), 'radiating_dof': list(DOFS)})
    dataset.attrs['ship_sim_key'] = problem.key
    dataset.attrs['ship_sim_key_fields'] = json.dumps(problem.fields, sort_keys=True)
    dataset.attrs['ship_sim_hull'] = problem.name
    dataset.attrs['ship_sim_panels'] = int(body.mesh.nb_faces)
    dataset.attrs['ship_sim_lid_panels'] = int(body.lid_mesh.nb_faces) if body.lid_mesh else 0
    dataset.attrs['ship_sim_command'] = command
    dataset.attrs['ship_sim_frame'] = ('world axes at the equilibrium attitude, yaw 0, centre '
                                       'of mass at x = y = 0; wave_direction from the bow')
    return dataset


# --- files ------------------------------------------------------------------------------------


def write(dataset, path) -> Path:
    """Write ``dataset`` as Capytaine NetCDF (complex values split) atomically."""
    from capytaine.io.xarray import save_dataset_as_netcdf

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f'.tmp{os.getpid()}')
    save_dataset_as_netcdf(str(tmp), dataset)
    os.replace(tmp, path)
    return path


def _open(path: Path):
    try:
        import xarray as xr
    except ImportError:
        raise CapytaineMissing(f"reading the seakeeping database '{path}' needs xarray and "
                               'h5netcdf (pip install xarray h5netcdf).') from None

    try:
        with xr.open_dataset(path, engine='h5netcdf') as handle:  # xarray's own: no plugin loaded
            dataset = handle.load()
    except (OSError, ValueError, RuntimeError, KeyError) as error:
        raise DatabaseError(f"database file '{path}' is not a readable NetCDF dataset "
                            f'({str(error).splitlines()[0][:120] if str(error) else "corrupt"}).'
                            ) from None
    # Capytaine writes complex values as a 'complex' axis (re, im): merged here by hand, not by
    # capytaine.io.xarray.merge_complex_values, whose import (all of Capytaine) would add a
    # second to every start of the linear model
    for name in list(dataset.data_vars):
        if 'complex' in dataset[name].dims:
            var = dataset[name]
            dataset[name] = var.sel(complex='re') + 1j * var.sel(complex='im')
    if 'complex' in dataset.dims:
        dataset = dataset.drop_dims('complex')
    return dataset


def _matrix(dataset, name: str, path) -> np.ndarray:
    if name not in dataset:
        raise DatabaseError(f"database file '{path}' has no '{name}'; expected a Capytaine "
                            'dataset with radiation and diffraction results.')
    var = dataset[name]
    order = [d for d in ('omega', 'wave_direction', 'influenced_dof', 'radiating_dof')
             if d in var.dims]
    var = var.transpose(*order)
    for dim in ('influenced_dof', 'radiating_dof'):
        if dim in var.dims:
            var = var.sel({dim: list(DOFS)})
    return np.asarray(var.values)


def from_dataset(dataset, source: str, expected_key: Optional[str] = None,
                 expected_fields: Optional[dict] = None) -> Database:
    """A :class:`Database` from a Capytaine dataset; ``expected_key`` checked if given (and
    ``expected_fields``, the hull's :func:`key_fields`, name what differs)."""
    found_key = str(dataset.attrs.get('ship_sim_key', ''))
    if expected_key is not None and found_key != expected_key:
        if not found_key:
            raise DatabaseError(f"database file '{source}' carries no ship_sim key, so it "
                                'cannot be trusted for this hull (read it with '
                                'read_user_coefficients to use it anyway).')
        try:
            found = json.loads(dataset.attrs.get('ship_sim_key_fields', '{}'))
        except ValueError:
            found = {}
        raise DatabaseError(f"database file '{source}' was made for another hull or sea "
                            f'(key {found_key}, expected {expected_key}; '
                            f'differs in: {_differences(expected_fields or {}, found)}).')
    try:
        omega = np.asarray(dataset['omega'].values, float)
        order = np.argsort(omega)
        dataset = dataset.isel(omega=order)
        omega = omega[order]
        headings = np.asarray(dataset['wave_direction'].values, float)
        added = _matrix(dataset, 'added_mass', source)
        damping = _matrix(dataset, 'radiation_damping', source)
        fk = _matrix(dataset, 'Froude_Krylov_force', source)
        diff = _matrix(dataset, 'diffraction_force', source)
        excitation = (_matrix(dataset, 'excitation_force', source) if 'excitation_force'
                      in dataset else fk + diff)
        inertia = _matrix(dataset, 'inertia_matrix', source)
        stiffness = _matrix(dataset, 'hydrostatic_stiffness', source)
        if 'added_mass_inf' in dataset:
            a_inf = _matrix(dataset, 'added_mass_inf', source)
        else:  # a user's file without the limit: the highest frequency stands in for it
            a_inf = added[-1]
        rho = float(dataset['rho'].values)
        g = float(dataset['g'].values)
        depth = float(dataset['water_depth'].values)
    except (KeyError, ValueError, IndexError) as error:
        raise DatabaseError(f"database file '{source}' is not a complete Capytaine dataset "
                            f'({type(error).__name__}: {str(error)[:80]}).') from None
    arrays = (added, damping, a_inf, excitation, inertia, stiffness)
    if not all(np.all(np.isfinite(a)) for a in arrays) or added.shape[1:] != (6, 6):
        raise DatabaseError(f"database file '{source}' holds NaN or incomplete coefficients "
                            '(expected all six rigid-body modes).')
    try:
        fields = json.loads(dataset.attrs.get('ship_sim_key_fields', '{}'))
    except ValueError:
        fields = {}
    return Database(omega, headings, added, damping, a_inf, excitation, fk, diff, inertia,
                    stiffness, rho, g, 0.0 if not math.isfinite(depth) else depth, found_key,
                    fields, str(source), dataset)


def load(path, expected_key: Optional[str] = None,
         expected_fields: Optional[dict] = None) -> Database:
    """Read a database file; :class:`DatabaseError` (one sentence) if missing, corrupt or, with
    ``expected_key``, made for another hull or sea."""
    path = Path(path)
    if not path.is_file():
        raise DatabaseError(f"database file '{path}' does not exist.")
    return from_dataset(_open(path), str(path), expected_key, expected_fields)


def read_user_coefficients(path, problem: Optional[HullProblem] = None) -> Database:
    """A user's own coefficients as a Capytaine NetCDF dataset (``.nc``), without the key check:
    the user vouches for the file.  Its modes and frame must be those of this module; a missing
    mass matrix is taken from ``problem``.  WAMIT or Nemoh output is first converted with
    Capytaine (``cpt.assemble_dataset`` of a ``bemio`` object, see docs/seakeeping.md)."""
    path = Path(path)
    if not path.exists():
        raise DatabaseError(f"coefficients file '{path}' does not exist.")
    if path.suffix.lower() not in ('.nc', '.netcdf', '.h5'):
        raise DatabaseError(f"coefficients file '{path}' has an unknown type; expected a "
                            'Capytaine NetCDF dataset (.nc).')
    dataset = _open(path)
    if problem is not None and 'inertia_matrix' not in dataset:
        import xarray as xr
        labels = {'influenced_dof': list(DOFS), 'radiating_dof': list(DOFS)}
        dataset['inertia_matrix'] = xr.DataArray(_rigid_inertia(problem), dims=list(labels),
                                                 coords=labels)
    return from_dataset(dataset, str(path), None)


# --- cache ------------------------------------------------------------------------------------


def cache_dir() -> Path:
    """``$SHIP_SIM_CACHE_DIR`` or ``$XDG_CACHE_HOME/ship_sim`` (``~/.cache/ship_sim``), then
    ``seakeeping/``."""
    root = os.environ.get('SHIP_SIM_CACHE_DIR')
    if not root:
        root = os.path.join(os.environ.get('XDG_CACHE_HOME') or os.path.expanduser('~/.cache'),
                            'ship_sim')
    return Path(root) / 'seakeeping'


def cache_path(problem: HullProblem) -> Path:
    return cache_dir() / f'{problem.key}.nc'


def candidates(problem: HullProblem) -> list[Path]:
    """Where a database for ``problem`` may be: the shipped file of a builtin, then the cache."""
    paths = [SHIPPED[problem.name]] if problem.name in SHIPPED else []
    return paths + [cache_path(problem)]


def find(config: Config, hull=None, problem: Optional[HullProblem] = None
         ) -> tuple[Optional[Database], str]:
    """The database of the configured hull, or None, and one sentence saying which was used or
    why none was (missing, corrupt or foreign files are reported and skipped, never used)."""
    problem = hull_problem(config, hull) if problem is None else problem
    reasons = []
    for path in candidates(problem):
        if not path.is_file():
            continue
        try:
            return load(path, problem.key, problem.fields), f"the seakeeping database '{path}'."
        except (DatabaseError, CapytaineMissing) as error:  # reported, never trusted
            reasons.append(str(error).rstrip('.'))
    reasons.append(f"no seakeeping database for '{problem.name}' with this mesh, mass, draft, "
                   f"density and depth (run 'ship-sim seakeeping --prepare')")
    return None, '; '.join(reasons) + '.'


def prepare(config: Config, hull=None, *, omegas=None, headings=None, out=None,
            command: str = '', progress=None, force: bool = False,
            problem: Optional[HullProblem] = None) -> tuple[Database, Path]:
    """Solve (unless a valid file is already there and not ``force``) and write the database;
    the cache path unless ``out``.  Returns the database and the file written or found."""
    problem = hull_problem(config, hull) if problem is None else problem
    path = Path(out) if out else cache_path(problem)
    if not force and path.is_file():
        try:
            return load(path, problem.key, problem.fields), path
        except DatabaseError:
            pass  # stale or corrupt: solve again and overwrite
    dataset = solve(problem, omegas, headings, command, progress)
    write(dataset, path)
    return load(path, problem.key), path
