"""Calm-water equilibrium and the hydrostatics report (thesis §3.5; textbook hydrostatics).

Entry point (``Simulation.find_equilibrium()`` and ``ship.start_at_equilibrium`` use it; the
thesis' simulated methods are in :mod:`ship_sim.dynamics.equilibrium`)::

    solve_equilibrium(config_or_hull, hull=None, *, force_method=None, density=None,
                      gravity=None, sea_level=None, position=None, yaw=None)
        -> EquilibriumReport
    calm_water_equilibrium(config, hull) -> EquilibriumReport   (at the origin, yaw 0, clipped;
        solved once per hull, density, gravity and sea level)

``config_or_hull`` is a :class:`~ship_sim.config.Config` (hull from ``load_hull`` unless
``hull`` is given; density, gravity, ``ocean.sea_level``, x, y from ``ship.initial_position``
and yaw from ``ship.initial_orientation`` are read from it) or a Hull (then the keyword
arguments or the parameter defaults apply).  The result's ``position`` (COM, world) and
``orientation`` (x, y, z, w quaternion, body -> world) are the pose to start from.

The solve root-finds heave z, roll and pitch (x, y and yaw kept) so that the pressure force
balances gravity and its moment about the centre of mass vanishes (centre of buoyancy under
G).  The exact ``'clipped'`` force is solved first; with ``force_method='centroid'`` the
thesis' rule is then solved from there (it is continuous but kinked: if the root finder
stalls, the exact attitude is kept and only the heave balanced, ``details['converged']``
False), so a simulation using that rule starts at rest in its own model.
``force_method=None`` means ``hydrostatics.method`` of the config (``'clipped'`` for a Hull).

The report quantities are always evaluated with the exact clipped integrals at the pose:
GM = KB + BM - KG with BM = I_wp / V about the centre of flotation; periods without added
mass: heave T3 = 2 pi sqrt(M / (rho g A_wp)), roll T4 = 2 pi k_xx / sqrt(g GM_T), pitch
likewise with k_yy and GM_L (k = sqrt(I / M) from the hull's inertia about the COM).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any, Optional
import weakref

import numpy as np
from scipy.optimize import brentq, root
from scipy.spatial.transform import Rotation

from ship_sim.config import Config, DEFAULTS
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.hull.hydrostatics import hull_hydrostatics, HydrostaticResult, world_vertices
from ship_sim.hull.loading import load_hull


# The keys of ``ship-sim hydrostatics --json``, in order.
REPORT_KEYS = ('mass', 'draft', 'displaced_volume', 'waterplane_area', 'center_of_mass',
               'center_of_buoyancy', 'gm_transverse', 'gm_longitudinal', 'heave_period',
               'roll_period', 'pitch_period')


@dataclass(frozen=True)
class EquilibriumReport:
    """Calm-water rest pose of a hull and its hydrostatic particulars (SI units, world frame)."""

    mass: float                    # kg
    draft: float                   # m, keel depth below the surface
    displaced_volume: float        # m^3
    waterplane_area: float         # m^2
    center_of_mass: np.ndarray     # (3,) m
    center_of_buoyancy: np.ndarray  # (3,) m
    gm_transverse: float           # m
    gm_longitudinal: float         # m
    heave_period: float            # s (nan if no waterplane)
    roll_period: float             # s (nan if GM_T <= 0: unstable)
    pitch_period: float            # s (nan if GM_L <= 0)
    position: np.ndarray           # (3,) COM, m
    orientation: np.ndarray        # (4,) x, y, z, w quaternion
    roll: float                    # rad
    pitch: float                   # rad
    yaw: float                     # rad
    kb: float                      # m, centre of buoyancy above the keel
    kg: float                      # m, centre of mass above the keel
    bm_transverse: float           # m
    bm_longitudinal: float         # m
    center_of_flotation: np.ndarray  # (2,) m, world x, y
    residual_force: np.ndarray     # (3,) N, pressure force + gravity (force_method)
    residual_torque: np.ndarray    # (3,) N m about the COM (force_method)
    method: str
    force_method: str
    details: dict = field(default_factory=dict)

    def rotation_matrix(self) -> np.ndarray:
        """Body-to-world rotation of the pose (3, 3)."""
        return Rotation.from_quat(self.orientation).as_matrix()

    def as_dict(self) -> dict[str, Any]:
        """The ``--json`` report: exactly :data:`REPORT_KEYS`; NaN (unstable, dry) is None."""
        out: dict[str, Any] = {}
        for key in REPORT_KEYS:
            value = getattr(self, key)
            if isinstance(value, np.ndarray):
                out[key] = ([float(v) for v in value] if np.all(np.isfinite(value))
                            else None)
            else:
                out[key] = float(value) if math.isfinite(value) else None
        return out


def _euler_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    # Fixed-axis x-y-z (REP 103): R = Rz(yaw) Ry(pitch) Rx(roll).
    return Rotation.from_euler('xyz', [roll, pitch, yaw]).as_matrix()


def environment(config_or_hull, hull, density, gravity, sea_level, position, yaw,
                force_method):
    if isinstance(config_or_hull, Config):
        config = config_or_hull
        if hull is None:
            hull = load_hull(config)
    else:
        config = None
        hull = config_or_hull if hull is None else hull
    values = config if config is not None else DEFAULTS
    density = float(values['density'] if density is None else density)
    gravity = float(values['gravity'] if gravity is None else gravity)
    sea_level = float(values['ocean.sea_level'] if sea_level is None else sea_level)
    xy = np.asarray(values['ship.initial_position'] if position is None else position,
                    float)[:2]
    yaw = float(values['ship.initial_orientation'][2] if yaw is None else yaw)
    if force_method is None:
        force_method = config['hydrostatics.method'] if config is not None else 'clipped'
    if force_method not in ('centroid', 'clipped'):
        raise ParameterError(f"force_method expects 'centroid' or 'clipped', got "
                             f'{force_method!r}.')
    if not hull.total_mass > 0.0:
        raise ParameterError(f"parameter 'ship.mass' expects a positive mass, got "
                             f'{hull.total_mass:g}.')
    return config, hull, density, gravity, sea_level, xy, yaw, force_method


def _solve_heave(hull, xy, rot, sea_level, density, gravity, method) -> float:
    """COM height where the vertical pressure force equals M g, attitude fixed (bisection)."""
    weight = hull.total_mass * gravity
    rel_z = ((hull.vertices - hull.center_of_mass) @ rot.T)[:, 2]
    z_dry = sea_level - rel_z.min()     # keel just touching the surface
    z_sunk = sea_level - rel_z.max()    # deck just under

    def excess(z: float) -> float:
        res = hull_hydrostatics(hull, [xy[0], xy[1], z], rot, sea_level, density, gravity,
                                method)
        return res.force[2] - weight

    full = excess(z_sunk)
    if full < 0.0:
        raise ShipSimError(
            f"parameter 'ship.mass' ({hull.total_mass:g} kg) is more than the hull can float "
            f'(it displaces at most {(full + weight) / gravity:g} kg of water); it sinks.')
    return brentq(excess, z_sunk, z_dry, xtol=1e-13, rtol=4 * np.finfo(float).eps,
                  maxiter=200)


def _solve_direct(hull, xy, yaw, sea_level, density, gravity, method='clipped',
                  start: Optional[tuple[float, float, float]] = None
                  ) -> tuple[tuple[float, float, float], bool]:
    """(z, roll, pitch) with zero net force and zero moment about G, and whether it converged.

    Both force methods are continuous in the pose (a centroid crossing the surface carries zero
    depth), the clipped one also smooth; the centroid rule's kinks can stop the root finder,
    which is then reported as not converged.
    """
    weight = hull.total_mass * gravity
    if start is None:
        z0 = _solve_heave(hull, xy, _euler_matrix(0.0, 0.0, yaw), sea_level, density, gravity,
                          method)
        start = (z0, 0.0, 0.0)
    extent = np.ptp(hull.vertices, axis=0)
    length = float(np.linalg.norm(extent))

    def residual(u: np.ndarray) -> np.ndarray:
        z, roll, pitch = u
        res = hull_hydrostatics(hull, [xy[0], xy[1], z], _euler_matrix(roll, pitch, yaw),
                                sea_level, density, gravity, method)
        return np.array([(res.force[2] - weight) / weight,
                         res.torque[0] / (weight * length),
                         res.torque[1] / (weight * length)])

    start = np.asarray(start, float)
    if np.max(np.abs(residual(start))) < 1e-13:
        return (float(start[0]), float(start[1]), float(start[2])), True
    sol = root(residual, start, method='hybr', options={'xtol': 1e-13})
    ok = bool(sol.success) and np.max(np.abs(sol.fun)) <= 1e-8
    return (float(sol.x[0]), float(sol.x[1]), float(sol.x[2])), ok


def hydrostatic_report(hull, position, orientation, density: float, gravity: float,
                       sea_level: float = 0.0, method: str = 'direct',
                       force_method: str = 'clipped',
                       details: Optional[dict] = None) -> EquilibriumReport:
    """The report of ``hull`` with its COM at ``position`` and ``orientation`` (x, y, z, w)."""
    position = np.asarray(position, float)
    quat = np.asarray(orientation, float)
    rot = Rotation.from_quat(quat)
    matrix = rot.as_matrix()
    res: HydrostaticResult = hull_hydrostatics(hull, position, matrix, sea_level, density,
                                               gravity, 'clipped')
    mass = float(hull.total_mass)
    volume = res.submerged_volume
    keel = float(world_vertices(hull, position, matrix)[:, 2].min())
    draft = sea_level - keel
    cob = res.center_of_buoyancy
    # Waterplane second moments about the centre of flotation, along the body's horizontal
    # longitudinal (x) and transverse (y) directions.
    inertia_wp = res.waterplane_inertia()
    axes = []
    for col in (0, 1):
        axis = matrix[:2, col]
        norm = np.linalg.norm(axis)
        axes.append(axis / norm if norm > 0 else axis)
    i_transverse = float(axes[1] @ inertia_wp @ axes[1])     # int (transverse offset)^2 dA
    i_longitudinal = float(axes[0] @ inertia_wp @ axes[0])
    bm_t = i_transverse / volume if volume > 0 else math.nan
    bm_l = i_longitudinal / volume if volume > 0 else math.nan
    kb = float(cob[2] - keel)
    kg = float(position[2] - keel)
    gm_t = kb + bm_t - kg                                    # GM = KB + BM - KG
    gm_l = kb + bm_l - kg
    a_wp = res.waterplane_area
    heave = 2 * math.pi * math.sqrt(mass / (density * gravity * a_wp)) if a_wp > 0 \
        else math.nan
    k_xx = math.sqrt(hull.inertia[0, 0] / mass)
    k_yy = math.sqrt(hull.inertia[1, 1] / mass)
    roll_t = 2 * math.pi * k_xx / math.sqrt(gravity * gm_t) if gm_t > 0 else math.nan
    pitch_t = 2 * math.pi * k_yy / math.sqrt(gravity * gm_l) if gm_l > 0 else math.nan
    roll, pitch, yaw = rot.as_euler('xyz')
    weight = np.array([0.0, 0.0, -mass * gravity])
    # The balance is judged in the force model that found the pose.
    own = res if force_method == 'clipped' else hull_hydrostatics(
        hull, position, matrix, sea_level, density, gravity, force_method)
    return EquilibriumReport(
        mass=mass, draft=draft, displaced_volume=volume, waterplane_area=a_wp,
        center_of_mass=position.copy(), center_of_buoyancy=cob, gm_transverse=gm_t,
        gm_longitudinal=gm_l, heave_period=heave, roll_period=roll_t, pitch_period=pitch_t,
        position=position.copy(), orientation=quat / np.linalg.norm(quat), roll=float(roll),
        pitch=float(pitch), yaw=float(yaw), kb=kb, kg=kg, bm_transverse=bm_t,
        bm_longitudinal=bm_l, center_of_flotation=res.center_of_flotation,
        residual_force=own.force + weight, residual_torque=own.torque, method=method,
        force_method=force_method, details=dict(details or {}))


def solve_equilibrium(config_or_hull, hull=None, *, force_method: Optional[str] = None,
                      density: Optional[float] = None, gravity: Optional[float] = None,
                      sea_level: Optional[float] = None, position=None,
                      yaw: Optional[float] = None) -> EquilibriumReport:
    """Calm-water rest pose by root finding (see the module docstring for the arguments)."""
    config, hull, density, gravity, sea_level, xy, yaw, force_method = environment(
        config_or_hull, hull, density, gravity, sea_level, position, yaw, force_method)
    (z, roll, pitch), ok = _solve_direct(hull, xy, yaw, sea_level, density, gravity)
    if not ok:
        raise ShipSimError(f"the calm-water equilibrium of '{hull.name}' was not found; the "
                           'hull may have no upright rest.')
    details = {'clipped_z': z, 'clipped_attitude': (roll, pitch), 'converged': True}
    if force_method == 'centroid':
        # Start from the exact pose; if the centroid rule's kinks stop the root finder, keep
        # the exact attitude and balance the heave only.
        pose, ok = _solve_direct(hull, xy, yaw, sea_level, density, gravity, 'centroid',
                                 start=(z, roll, pitch))
        if ok:
            z, roll, pitch = pose
        else:
            z = _solve_heave(hull, xy, _euler_matrix(roll, pitch, yaw), sea_level, density,
                             gravity, 'centroid')
        details['converged'] = ok
    quat = Rotation.from_euler('xyz', [roll, pitch, yaw]).as_quat()
    return hydrostatic_report(hull, [xy[0], xy[1], z], quat, density, gravity, sea_level,
                              'direct', force_method, details)


#: calm_water_equilibrium's solves: hull -> {(density, gravity, sea level): report}.
_CALM = weakref.WeakKeyDictionary()


def calm_water_equilibrium(config: Config, hull) -> EquilibriumReport:
    """``hull``'s calm-water equilibrium at the origin, yaw 0, with the exact clipped forces:
    the pose its seakeeping database is keyed by and Ikeda's hull form is measured at.  Solved
    once per hull (a Hull is immutable), density, gravity and ``ocean.sea_level``; the report
    is shared, not to be changed."""
    key = (float(config['density']), float(config['gravity']),
           float(config['ocean.sea_level']))
    solved = _CALM.setdefault(hull, {})
    if key not in solved:
        solved[key] = solve_equilibrium(config, hull, force_method='clipped',
                                        position=(0.0, 0.0), yaw=0.0)
    return solved[key]
