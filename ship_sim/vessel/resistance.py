"""Manoeuvring resistance and the hull quantities it needs, derived from the mesh at start-up.

At the upright calm-water waterline of the hull (draft from Archimedes: the level at which the
clipped submerged volume equals M / rho) the mesh gives: wetted area S, waterline length L,
the lateral profile T(x) (draft of each of ``STRIPS`` strips along x) and the above-water
frontal and lateral projected areas (for the wind).  Every derived coefficient can be
overridden by a ``vessel.*`` parameter.

- Surge (ITTC-57 friction line with a form factor; Fossen 2021 §6.4):
  X = -1/2 rho S (1 + k) C_F(Re) |u| u, C_F = 0.075 / (log10 Re - 2)^2, Re = |u| L / nu
  (Re at least ``MIN_REYNOLDS``); a user resistance curve R(U) (increasing, through 0 at
  U = 0; linear between its points, quadratic beyond the last) replaces it.
- Sway and yaw: cross-flow drag over the lateral profile (Faltinsen 2005, *Hydrodynamics of
  High-Speed Marine Vehicles*, §10.7), per strip of length dx at x_i:
  Y_i = -1/2 rho C_D T_i dx |v + x_i r| (v + x_i r), N = sum x_i Y_i, acting at half the
  strip's draft (so it rolls the ship, as it should).

- Sway and yaw, linear: the hull's lift from a drift angle and a yaw rate, the empirical
  derivatives of Clarke, Gedling & Hine (1983, *Trans. RINA* 125, 45-68; as given in Fossen
  2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., ch. 6) from the
  main dimensions L, B, T and C_B = volume / (L B T) (:func:`clarke_derivatives`), made
  dimensional with 1/2 rho L^2 |u| (Y_v), 1/2 rho L^3 |u| (Y_r, N_v), 1/2 rho L^4 |u| (N_r)
  about midship: the forward speed |u| is the prime system's U at the small drift angles the
  regression covers, and a hull's lift vanishes without it (pure sway is cross-flow drag
  only).  Linear lift plus the quadratic cross-flow drag is Fossen's manoeuvring model
  (2021, ch. 6): the linear terms dominate at the small drift angles and yaw rates of a
  turn at speed, the cross-flow drag at large drift and low speed (its slope at zero drift is
  zero, so the two do not count the same force twice).

All on the velocity relative to the current (:mod:`ship_sim.vessel.environment`).  Roll
viscous damping is not here (the hydrodynamics model has it).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ship_sim.errors import ParameterError
from ship_sim.hull.hydrostatics import hydrostatic_force

#: Number of strips of the lateral profile.
STRIPS = 40
#: Most points of a user resistance curve (they are packed for the kernel).
CURVE_POINTS = 16
#: Re below this is clamped (the ITTC-57 line is singular at Re = 100).
MIN_REYNOLDS = 1.0e5


@dataclass(frozen=True)
class HullGeometry:
    """What the manoeuvring model needs of the hull, model frame (x bow, y port, z up), m."""

    waterline_z: float           # model z of the calm-water waterline, upright
    draft: float                 # waterline - keel
    wetted_area: float           # m^2
    waterline_length: float      # m
    waterline_beam: float        # m
    strip_x: np.ndarray          # (STRIPS,) strip centres
    strip_draft: np.ndarray      # (STRIPS,) T(x_i)
    strip_width: float           # dx
    frontal_area: float          # above-water area projected on the y-z plane, m^2
    lateral_area: float          # above-water area projected on the x-z plane, m^2
    length_overall: float        # m
    volume: float                # displaced, m^3


def _submerged_volume(vertices, faces, level: float, density: float) -> float:
    return hydrostatic_force(vertices, faces, level, density, 1.0, 'clipped').submerged_volume


def hull_geometry(hull, density: float) -> HullGeometry:
    """Waterline, wetted area, lateral profile and windage areas of ``hull`` floating upright
    in calm water of ``density`` (its draft from Archimedes, by bisection)."""
    vertices = np.asarray(hull.vertices, float)
    faces = np.asarray(hull.faces)
    target = float(hull.total_mass) / density
    low, high = float(vertices[:, 2].min()), float(vertices[:, 2].max())
    if _submerged_volume(vertices, faces, high, density) <= target:
        level = high                              # sinks: the whole hull is under water
    else:
        a, b = low, high
        for _ in range(60):
            level = 0.5 * (a + b)
            if _submerged_volume(vertices, faces, level, density) < target:
                a = level
            else:
                b = level
        level = 0.5 * (a + b)
    corners = vertices[faces]                                  # (F, 3, 3)
    z = corners[:, :, 2]
    areas = np.asarray(hull.areas, float)
    # wetted area: each triangle's area times its fraction below the waterline, the fraction
    # estimated from its corner heights (exact for a triangle wholly wet or dry)
    zmin, zmax = z.min(axis=1), z.max(axis=1)
    span = np.maximum(zmax - zmin, 1e-300)
    fraction = np.clip((level - zmin) / span, 0.0, 1.0)
    wetted = float(np.sum(areas * fraction))
    # waterline points: corners below it and the crossings of edges with the plane
    points = [vertices[vertices[:, 2] <= level]]
    for i, j in ((0, 1), (1, 2), (2, 0)):
        za, zb = z[:, i], z[:, j]
        cross = (za - level) * (zb - level) < 0.0
        s = (level - za[cross]) / (zb[cross] - za[cross])
        points.append(corners[cross, i] + s[:, None] * (corners[cross, j] - corners[cross, i]))
    wet_points = np.concatenate(points)
    if len(wet_points) == 0:
        raise ParameterError(f"hull '{hull.name}' does not reach the water at its calm-water "
                             'draft; a floating hull was expected.')
    x_lo, x_hi = float(wet_points[:, 0].min()), float(wet_points[:, 0].max())
    length = max(x_hi - x_lo, 1e-9)
    beam = float(np.ptp(wet_points[:, 1]))
    # lateral profile: per strip the lowest point of every triangle under water overlapping it
    edges = np.linspace(x_lo, x_hi, STRIPS + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    cx = corners[:, :, 0]
    wet = zmin < level
    tri_lo, tri_hi, tri_z = cx.min(axis=1)[wet], cx.max(axis=1)[wet], zmin[wet]
    draft = np.zeros(STRIPS)
    for k in range(STRIPS):
        overlap = (tri_lo <= edges[k + 1]) & (tri_hi >= edges[k])
        if np.any(overlap):
            draft[k] = max(level - float(tri_z[overlap].min()), 0.0)
    # above-water projected areas: |n_x| (frontal) and |n_y| (lateral) of the dry parts,
    # halved (each projected area is seen from both sides of a closed surface)
    normals = np.asarray(hull.normals, float)
    dry = areas * (1.0 - fraction)
    frontal = 0.5 * float(np.sum(dry * np.abs(normals[:, 0])))
    lateral = 0.5 * float(np.sum(dry * np.abs(normals[:, 1])))
    return HullGeometry(
        waterline_z=level, draft=level - low, wetted_area=wetted, waterline_length=length,
        waterline_beam=beam, strip_x=centres, strip_draft=draft,
        strip_width=length / STRIPS, frontal_area=frontal, lateral_area=lateral,
        length_overall=float(np.ptp(vertices[:, 0])), volume=target)


def clarke_derivatives(length: float, beam: float, draft: float,
                       block: float) -> tuple[float, float, float, float]:
    """Y'_v, Y'_r, N'_v, N'_r (prime system, about midship) of Clarke, Gedling & Hine (1983).

    Regression of rotating-arm and planar-motion tests on the main dimensions; the sign
    convention (x bow, y to one side, z completing a right-handed frame) carries over to the
    model frame (x bow, y port, z up) unchanged: both flip y and the yaw axis together.
    """
    scale = math.pi * (draft / length) ** 2
    b_t, b_l, t_l = beam / draft, beam / length, draft / length
    return (-scale * (1.0 + 0.40 * block * b_t),
            -scale * (-0.5 + 2.2 * b_l - 0.080 * b_t),
            -scale * (0.5 + 2.4 * t_l),
            -scale * (0.25 + 0.039 * b_t - 0.56 * b_l))


def ittc57(reynolds: float) -> float:
    """ITTC-57 model-ship correlation line C_F = 0.075 / (log10 Re - 2)^2."""
    re = max(reynolds, MIN_REYNOLDS)
    return 0.075 / (math.log10(re) - 2.0) ** 2


def surge_resistance(speed: float, density: float, wetted_area: float, form_factor: float,
                     length: float, viscosity: float) -> float:
    """ITTC-57 frictional resistance with a form factor at ``speed`` m/s, N (>= 0)."""
    u = abs(speed)
    return 0.5 * density * wetted_area * (1.0 + form_factor) * ittc57(
        u * length / viscosity) * u * u


def check_curve(speeds, forces) -> tuple[np.ndarray, np.ndarray]:
    """A user resistance curve: speeds (m/s) and resistances (N), both increasing from > 0.

    Returns the curve with the point (0, 0) in front; one sentence on anything else.
    """
    speeds = np.asarray(speeds, float).reshape(-1)
    forces = np.asarray(forces, float).reshape(-1)
    name = "parameters 'vessel.resistance_curve_speeds' and 'vessel.resistance_curve_forces'"
    if speeds.size != forces.size:
        raise ParameterError(f'{name} expect the same number of entries, got {speeds.size} '
                             f'and {forces.size}.')
    if speeds.size > CURVE_POINTS - 1:
        raise ParameterError(f'{name} expect at most {CURVE_POINTS - 1} points, got '
                             f'{speeds.size}.')
    if not (np.all(np.isfinite(speeds)) and np.all(np.isfinite(forces))):
        raise ParameterError(f'{name} expect finite numbers.')
    s = np.concatenate([[0.0], speeds])
    f = np.concatenate([[0.0], forces])
    if np.any(np.diff(s) <= 0.0) or np.any(np.diff(f) <= 0.0):
        raise ParameterError(f'{name} expect a resistance curve increasing with speed (speeds '
                             'and resistances both strictly increasing from above 0), got '
                             f'speeds {speeds.tolist()} and resistances {forces.tolist()}.')
    return s, f


def curve_resistance(speed: float, speeds: np.ndarray, forces: np.ndarray) -> float:
    """R(|speed|) of a checked curve: linear between points, quadratic beyond the last."""
    u = abs(speed)
    if u >= speeds[-1]:
        return float(forces[-1] * (u / speeds[-1]) ** 2)
    return float(np.interp(u, speeds, forces))
