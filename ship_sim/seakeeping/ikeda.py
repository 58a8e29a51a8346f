"""Viscous roll damping from the hull form: Ikeda's component method, simplified.

Ikeda, Himeno & Tanaka (1978, "A prediction method for ship roll damping", Univ. Osaka
Prefecture report 405; "Components of roll damping of ship at forward speed", J. SNAJ 143)
split the roll damping of a ship hull into friction, eddy, lift, bilge-keel and wave parts.
For conventional cargo ships Kawahara, Maekawa & Ikeda (2009/2011, "A simple prediction
formula of roll damping of conventional cargo ships on the basis of Ikeda's method and its
limitation", Contemporary Ideas on Ship Stability and Capsizing in Waves, Springer, 465-486)
gave the parts as functions of the main particulars L, B, d, C_B, C_m, OG (the roll axis G
below the still waterline O, positive downward), the roll frequency and the speed:

- friction (Kato's laminar skin friction, Ikeda 1978 eq. for B_F):
  r_f = d [(0.887 + 0.145 C_B)(1.7 + C_B B/d) - 2 OG/d] / pi,  S_f = L (1.75 d + C_B B),
  C_f = 1.328 (3.22 r_f^2 phi_a^2 / (T nu))^-1/2,  B_F = 4/(3 pi) rho S_f r_f^3 phi_a w C_f,
  times (1 + 4.1 U / (w L)) under way.  phi_a cancels: B_F is linear in the roll rate;
- eddy (Kawahara et al.'s fit of Ikeda's naked-hull eddy damping, zero speed):
  B_E = 4/(3 pi) rho L d^4 w phi_a C_R with C_R = A_E exp(B_E1 + B_E2 C_m^B_E3), equivalent
  to a quadratic moment -b2 |p| p with b2 = rho L d^4 C_R / 2 (equivalent linearisation
  B_eq = 8/(3 pi) b2 w phi_a);
- lift (Ikeda 1978): B_L = rho/2 S_L U k_N l_o l_R [1 + 1.4 OG/l_R + 0.7 OG^2/(l_o l_R)],
  S_L = L d, k_N = 2 pi d/L + kappa (4.1 B/L - 0.045), l_o = 0.3 d, l_R = 0.5 d, kappa 0,
  0.1, 0.3 for C_m <= 0.92, <= 0.97, above;
- bilge keels: none on the builtin hulls (0);
- wave: the potential-flow radiation damping B_44(w), which the time domain already holds in
  its radiation memory (the database), so it is not added again.

The main particulars are measured on the simulation mesh at its calm-water equilibrium
(:func:`hull_form`).  Kawahara et al.'s fit holds for 0.5 <= C_B <= 0.85, 2.5 <= B/d <= 4.5,
-1.5 <= OG/d <= 0.2, 0.9 <= C_m <= 0.99; outside it (a box: C_B = C_m = 1) the numbers are an
extrapolation, said so in :attr:`IkedaDamping.outside`.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ship_sim.errors import ShipSimError

#: Kawahara, Maekawa & Ikeda's range of validity: (name, low, high).
VALIDITY = (('C_B', 0.5, 0.85), ('B/d', 2.5, 4.5), ('OG/d', -1.5, 0.2), ('C_m', 0.9, 0.99))


@dataclass(frozen=True)
class HullForm:
    """Main particulars at the calm-water equilibrium (m, m^3)."""

    length: float        # L, waterline length
    beam: float          # B, waterline beam
    draft: float         # d
    volume: float        # displaced volume
    midship_area: float  # submerged section area at mid-length
    og: float            # OG, centre of mass below the waterline (negative: above)

    @property
    def block_coefficient(self) -> float:
        return self.volume / (self.length * self.beam * self.draft)

    @property
    def midship_coefficient(self) -> float:
        return self.midship_area / (self.beam * self.draft)


def _clip_below(points: np.ndarray, level: float) -> list:
    """The part z <= level of a planar polygon (Sutherland-Hodgman against one plane)."""
    kept = []
    count = len(points)
    for k in range(count):
        p, q = points[k], points[(k + 1) % count]
        p_in, q_in = p[2] <= level, q[2] <= level
        if p_in:
            kept.append(p)
        if p_in != q_in:
            s = (level - p[2]) / (q[2] - p[2])
            kept.append(p + s * (q - p))
    return kept


def hull_form(vertices: np.ndarray, faces: np.ndarray, center_of_mass, rotation: np.ndarray,
              com_height: float, sea_level: float) -> HullForm:
    """L, B, d, volume, midship section area and OG of a closed mesh (model frame) posed with
    its centre of mass at height ``com_height`` and attitude ``rotation``, x = y = 0."""
    world = (np.asarray(vertices, float) - np.asarray(center_of_mass, float)) @ rotation.T
    world[:, 2] += com_height - sea_level                 # waterline at z = 0
    pieces = []                                          # submerged polygons with normals
    for face in np.asarray(faces, np.int64):
        corners = world[face]
        if corners[:, 2].min() >= 0.0:
            continue
        normal = np.cross(corners[1] - corners[0], corners[2] - corners[0])
        norm = np.linalg.norm(normal)
        if norm == 0.0:
            continue
        polygon = _clip_below(corners, 0.0)
        if len(polygon) >= 3:
            pieces.append((np.array(polygon), normal / norm))
    if not pieces:
        raise ShipSimError('Ikeda roll damping: the hull is not in the water at its '
                           'equilibrium.')
    points = np.concatenate([p for p, _ in pieces])
    x_lo, x_hi = points[:, 0].min(), points[:, 0].max()
    volume = 0.0
    for polygon, normal in pieces:
        for k in range(1, len(polygon) - 1):            # fan: V = sum z n_z A (lid z = 0)
            a, b, c = polygon[0], polygon[k], polygon[k + 1]
            area = 0.5 * np.linalg.norm(np.cross(b - a, c - a))
            volume += (a[2] + b[2] + c[2]) / 3.0 * normal[2] * area
    # midship section: Green's theorem, area = |sum of y dz| along the cut of the wetted
    # surface by x = x_mid, each piece oriented by n x e_x (the waterline adds no y dz)
    x_mid = 0.5 * (x_lo + x_hi)
    section = 0.0
    for polygon, normal in pieces:
        side = polygon[:, 0] - x_mid
        cut = []
        for k in range(len(polygon)):
            p, q = polygon[k], polygon[(k + 1) % len(polygon)]
            if (side[k] < 0.0) != (side[(k + 1) % len(polygon)] < 0.0):
                s = -side[k] / (side[(k + 1) % len(polygon)] - side[k])
                cut.append(p + s * (q - p))
        if len(cut) != 2:
            continue
        p, q = cut
        direction = np.cross(normal, [1.0, 0.0, 0.0])
        if np.dot(q - p, direction) < 0.0:
            p, q = q, p
        section += 0.5 * (p[1] + q[1]) * (q[2] - p[2])
    og = -(com_height - sea_level)
    return HullForm(float(x_hi - x_lo), float(np.ptp(points[:, 1])), float(-points[:, 2].min()),
                    float(abs(volume)), float(abs(section)), float(og))


@dataclass(frozen=True)
class IkedaDamping:
    """The viscous roll damping parts (N m s/rad; the eddy part as its quadratic coefficient
    and as the equivalent linear damping at the amplitude ``roll_amplitude``)."""

    friction: float
    eddy_quadratic: float        # b2, N m s^2/rad^2
    eddy_equivalent: float       # 8/(3 pi) b2 w phi_a
    lift: float
    bilge_keel: float
    omega: float
    roll_amplitude: float
    outside: tuple               # the particulars outside Kawahara et al.'s range

    @property
    def linear(self) -> float:
        """b1 of the kernel's -(b1 + b2 |p|) p: friction + lift + bilge keels."""
        return self.friction + self.lift + self.bilge_keel

    def as_dict(self, critical: float = 0.0) -> dict:
        out = {'friction': self.friction, 'eddy_quadratic': self.eddy_quadratic,
               'eddy_equivalent': self.eddy_equivalent, 'lift': self.lift,
               'bilge_keel': self.bilge_keel, 'wave': 'in the radiation database',
               'omega': self.omega, 'roll_amplitude_deg': math.degrees(self.roll_amplitude),
               'outside_validity': list(self.outside)}
        if critical > 0.0:
            out['damping_ratio'] = (self.linear + self.eddy_equivalent) / critical
        return out


def friction_damping(form: HullForm, omega: float, roll_amplitude: float, density: float,
                     viscosity: float, speed: float = 0.0) -> float:
    """B_F (Kato's laminar skin friction as Ikeda 1978 writes it), N m s/rad."""
    d, b, cb = form.draft, form.beam, form.block_coefficient
    radius = d * ((0.887 + 0.145 * cb) * (1.7 + cb * b / d) - 2.0 * form.og / d) / math.pi
    surface = form.length * (1.75 * d + cb * b)
    period = 2.0 * math.pi / omega
    coefficient = 1.328 * (3.22 * radius ** 2 * roll_amplitude ** 2 / (period * viscosity)) ** -0.5
    zero_speed = (4.0 / (3.0 * math.pi) * density * surface * radius ** 3 * roll_amplitude
                  * omega * coefficient)
    return zero_speed * (1.0 + 4.1 * speed / (omega * form.length))


def eddy_coefficient(form: HullForm) -> float:
    """C_R of Kawahara, Maekawa & Ikeda's eddy formula (naked hull, zero speed)."""
    cb, cm, bd, ogd = (form.block_coefficient, form.midship_coefficient,
                       form.beam / form.draft, form.og / form.draft)
    amplitude = ((-0.0182 * cb + 0.0155) * (bd - 1.8) ** 3
                 + (-79.414 * cb ** 4 + 215.695 * cb ** 3 - 215.883 * cb ** 2 + 93.894 * cb
                    - 14.848))
    e1 = ((3.98 * cb - 5.1525) * (-0.2 * bd + 1.6) * ogd
          * ((0.9717 * cb ** 2 - 1.55 * cb + 0.723) * ogd + 0.04567 * cb + 0.9408))
    e2 = (0.25 * ogd + 0.95) * ogd - 219.2 * cb ** 3 + 443.7 * cb ** 2 - 283.3 * cb + 59.6
    e3 = -15.0 * cb * bd + 46.5 * cb + 11.2 * bd - 28.6
    exponent = e1 + e2 * cm ** e3
    if not exponent < 700.0:        # far outside the fit (e.g. B/d in the hundreds): no value
        return math.nan
    return amplitude * math.exp(exponent)


def lift_damping(form: HullForm, density: float, speed: float) -> float:
    """B_L (Ikeda 1978's hull lift), N m s/rad; zero at rest."""
    if speed == 0.0:
        return 0.0
    d, cm = form.draft, form.midship_coefficient
    kappa = 0.0 if cm <= 0.92 else (0.1 if cm <= 0.97 else 0.3)
    k_n = 2.0 * math.pi * d / form.length + kappa * (4.1 * form.beam / form.length - 0.045)
    l_o, l_r = 0.3 * d, 0.5 * d
    og = form.og
    return (0.5 * density * form.length * d * abs(speed) * k_n * l_o * l_r
            * (1.0 + 1.4 * og / l_r + 0.7 * og ** 2 / (l_o * l_r)))


def roll_damping(form: HullForm, omega: float, density: float, viscosity: float,
                 speed: float = 0.0, roll_amplitude: float = math.radians(10.0)
                 ) -> IkedaDamping:
    """Ikeda's viscous roll damping parts at roll frequency ``omega`` (rad/s)."""
    values = {'C_B': form.block_coefficient, 'B/d': form.beam / form.draft,
              'OG/d': form.og / form.draft, 'C_m': form.midship_coefficient}
    outside = tuple(f'{name} {values[name]:.3g} (range {low:g}-{high:g})'
                    for name, low, high in VALIDITY
                    if not low - 1e-9 <= values[name] <= high + 1e-9)
    eddy = 0.5 * density * form.length * form.draft ** 4 * eddy_coefficient(form)
    eddy = eddy if eddy > 0.0 else 0.0   # the fit's negative or undefined values: none
    return IkedaDamping(
        friction=friction_damping(form, omega, roll_amplitude, density, viscosity, speed),
        eddy_quadratic=eddy,
        eddy_equivalent=8.0 / (3.0 * math.pi) * eddy * omega * roll_amplitude,
        lift=lift_damping(form, density, speed), bilge_keel=0.0, omega=omega,
        roll_amplitude=roll_amplitude, outside=outside)


def calm_water_form(config, hull):
    """(hull form, equilibrium report): ``hull`` at its calm-water equilibrium (clipped
    forces, at the origin, yaw 0), the form measured there."""
    from scipy.spatial.transform import Rotation

    from ship_sim.hull.equilibrium import calm_water_equilibrium

    eq = calm_water_equilibrium(config, hull)
    rotation = Rotation.from_euler('xyz', [eq.roll, eq.pitch, 0.0]).as_matrix()
    form = hull_form(hull.vertices, hull.faces, hull.center_of_mass, rotation,
                     float(eq.position[2]), float(config['ocean.sea_level']))
    return form, eq


def configured_damping(config, form: HullForm, omega: float) -> IkedaDamping:
    """Ikeda's parts of ``form`` at roll frequency ``omega`` with the configured density,
    viscosity and ``hydrodynamics.ikeda_speed``."""
    return roll_damping(form, omega, float(config['density']),
                        float(config['vessel.kinematic_viscosity']),
                        float(config['hydrodynamics.ikeda_speed']))


def with_overrides(parts: 'IkedaDamping', given_linear: float, given_quadratic: float
                   ) -> tuple[float, float]:
    """(b1, b2) of -(b1 + b2 |p|) p under ``roll_damping_method: ikeda``: Ikeda's parts, each
    replaced by the user's where that one is given non-zero (``hydrodynamics.roll_damping``,
    as its b1, and ``hydrodynamics.roll_damping_quadratic``; 0 = from the hull form)."""
    linear = given_linear if given_linear > 0.0 else parts.linear
    quadratic = given_quadratic if given_quadratic > 0.0 else parts.eddy_quadratic
    return linear, quadratic


def report(config, db, natural_roll_period: float, hull=None) -> dict:
    """Ikeda's parts for ``ship-sim seakeeping --json``: at the database's coupled roll period,
    with the damping ratio (b1 + 8/(3 pi) b2 w phi_a) / (2 sqrt(C44 (I44 + A44(w)))) at
    10 degrees, and the hull form they were computed from."""
    from ship_sim.hull.loading import load_hull
    from ship_sim.seakeeping import frequency

    hull = load_hull(config) if hull is None else hull
    form, _ = calm_water_form(config, hull)
    omega = 2.0 * math.pi / natural_roll_period
    damping = configured_damping(config, form, omega)
    added, _ = frequency.coefficients(db, omega)
    critical = 2.0 * math.sqrt(max(db.stiffness[3, 3], 0.0) * (db.inertia[3, 3] + added[3, 3]))
    out = damping.as_dict(critical)
    out['hull_form'] = {'L': form.length, 'B': form.beam, 'd': form.draft,
                        'C_B': form.block_coefficient, 'C_m': form.midship_coefficient,
                        'OG': form.og}
    return out
