"""``ship-sim manoeuvring``: the vessel model's coefficients, as derived from the mesh.

Prints the hull quantities at the calm-water draft (wetted area, waterline length, lateral
profile, above-water areas), the surge resistance (ITTC-57 with the form factor, or the user
curve) at a few speeds, the cross-flow drag coefficients, the linear hull derivatives (Clarke
et al. 1983, or the ``vessel.derivative_*`` overrides), the wind areas and coefficients, the
actuators with their limits (and open-water lines), the speed at which the forward thrust
of the fixed thrusters along the bow (at that speed, on their open-water lines) equals the
resistance, and the viscous roll damping in use (``hydrodynamics.roll_damping*``) beside what
Ikeda's method gives from the hull form.  ``--json`` prints one object (SI units).  No
simulation is built (nothing is compiled).
"""
from __future__ import annotations

import argparse
import json

import numpy as np
from scipy.optimize import brentq

from ship_sim.config import Config
from ship_sim.dynamics import layout
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.hull.builtin import builtin_actuators
from ship_sim.hull.loading import load_hull
from ship_sim.vessel.actuators import parse_actuators
from ship_sim.vessel.model import Vessel

KNOT = 0.514444  # m/s


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--json', action='store_true',
                        help='Print the coefficients as one JSON object (SI units).')
    parser.add_argument('--speeds', default='2,4,6,8,10,12,14,16', metavar='KNOTS',
                        help='Comma-separated speeds (knots) of the resistance table.')


def report(config: Config, speeds_knots) -> dict:
    """The coefficients of the configured ship (see the module docstring)."""
    hull = load_hull(config)
    vertices = np.asarray(hull.vertices, float)
    box = (vertices.min(axis=0), vertices.max(axis=0))
    text = config['vessel.actuators']
    entries = (builtin_actuators(config['ship.mesh'], box, float(hull.total_mass))
               if not text.strip() else text)
    vessel = Vessel(config, hull, parse_actuators(entries, box))
    vessel.pack(config, np.zeros(layout.PARAM_SIZE), np.eye(3))
    c = vessel.coefficients()
    geo = vessel.geometry
    rho = float(config['density'])

    def ahead_at(speed):
        """Full forward thrust along the bow at ``speed``, N (open-water lines)."""
        total = sum(a.delivered_thrust(a.max_forward, a.advance_speed(speed * a.direction[0]),
                                       rho) * a.direction[0]
                    for a in vessel.actuators if a.kind == 'thruster' and a.direction[0] > 0.5)
        return total + sum(a.delivered_thrust(a.max_forward, a.advance_speed(speed), rho)
                           for a in vessel.actuators if a.kind == 'azimuth')
    ahead = ahead_at(0.0)
    full_speed = None
    if ahead > 0.0 and vessel.surge_resistance(100.0) > ahead_at(100.0):
        full_speed = brentq(lambda v: vessel.surge_resistance(v) - ahead_at(v), 0.0, 100.0)
    lateral_area = float(np.sum(geo.strip_draft) * geo.strip_width)
    try:                       # what Ikeda's method gives from this hull form (an estimate)
        ikeda = vessel.roll_damping(config.replace({'hydrodynamics.roll_damping_method':
                                                    'ikeda'}))
    except ShipSimError as error:
        ikeda = {'error': str(error)}
    return {
        'hull': hull.name, 'mass': float(hull.total_mass),
        'draft': geo.draft, 'wetted_area': c['wetted_area'],
        'waterline_length': c['waterline_length'], 'waterline_beam': geo.waterline_beam,
        'form_factor': c['form_factor'], 'kinematic_viscosity': c['viscosity'],
        'resistance_source': 'curve' if c['curve'] is not None else 'ITTC-57',
        'resistance': [{'speed': v * KNOT, 'knots': v,
                        'resistance': vessel.surge_resistance(v * KNOT)}
                       for v in speeds_knots],
        'crossflow_drag': c['crossflow_drag'], 'underwater_lateral_area': lateral_area,
        # Y = -Y_vv |v| v, N = -N_rr |r| r for pure sway / pure yaw (the strip sums)
        'sway_quadratic': float(np.sum(c['strip_coef'])),
        'yaw_quadratic': float(np.sum(c['strip_coef'] * np.abs(c['strip_x']) ** 3)),
        'block_coefficient': c['block_coefficient'],
        'linear_derivatives': c['linear_derivatives'],
        # Y'_v, Y'_r, N'_v, N'_r (prime system, about midship) and 1/2 rho L^n times them
        'derivatives': dict(zip(('Yv', 'Yr', 'Nv', 'Nr'), c['derivatives'])),
        'derivatives_dimensional': dict(zip(('Yv', 'Yr', 'Nv', 'Nr'),
                                            c['derivatives_dimensional'])),
        'midship_x': c['midship_x'],
        'frontal_windage_area': geo.frontal_area, 'lateral_windage_area': geo.lateral_area,
        'wind_coefficients': list(config['vessel.wind_coefficients']),
        'windage_centroid': list(c['wind_arm']),
        'actuators': [{'name': a.name, 'type': a.kind, 'position': list(a.position),
                       'max_forward': a.max_forward, 'max_reverse': a.max_reverse,
                       'area': a.area, 'open_water': list(a.open_water),
                       'wake_fraction': a.wake_fraction} for a in vessel.actuators],
        'forward_thrust': ahead,
        'forward_thrust_at_full_speed': ahead_at(full_speed) if full_speed else None,
        'full_thrust_speed': full_speed,
        # -(b1 + b2 |p|) p under hydrodynamics.model thesis (linear: its radiation block's)
        'roll_damping': vessel.roll_damping(), 'roll_damping_ikeda': ikeda,
    }


def _table(r: dict) -> str:
    dim = r['derivatives_dimensional']
    rows = [('hull', r['hull'], ''), ('mass', f"{r['mass']:.6g}", 'kg'),
            ('draft', f"{r['draft']:.4f}", 'm'),
            ('wetted area S', f"{r['wetted_area']:.6g}", 'm^2'),
            ('waterline length, beam', f"{r['waterline_length']:.4f}, "
                                       f"{r['waterline_beam']:.4f}", 'm'),
            ('form factor k', f"{r['form_factor']:g}", ''),
            ('surge resistance', r['resistance_source'], '')]
    rows += [(f"  at {row['knots']:g} kn", f"{row['resistance']:.6g}", 'N')
             for row in r['resistance']]
    rows += [('cross-flow C_D', f"{r['crossflow_drag']:g}", ''),
             ('underwater lateral area', f"{r['underwater_lateral_area']:.6g}", 'm^2'),
             ('sway quadratic Y_vv', f"{r['sway_quadratic']:.6g}", 'N s^2/m^2'),
             ('yaw quadratic N_rr', f"{r['yaw_quadratic']:.6g}", 'N m s^2'),
             ('block coefficient C_B', f"{r['block_coefficient']:.4f}", ''),
             ('linear derivatives', 'on (Clarke et al. 1983 unless overridden)'
              if r['linear_derivatives'] else 'off', ''),
             ("  Y'_v, Y'_r", f"{r['derivatives']['Yv']:.5g}, {r['derivatives']['Yr']:.5g}",
              'prime'),
             ("  N'_v, N'_r", f"{r['derivatives']['Nv']:.5g}, {r['derivatives']['Nr']:.5g}",
              'prime'),
             ('  Y_v, Y_r (times |u|)', f"{dim['Yv']:.5g}, {dim['Yr']:.5g}", 'kg/m, kg'),
             ('  N_v, N_r (times |u|)', f"{dim['Nv']:.5g}, {dim['Nr']:.5g}", 'kg, kg m'),
             ('windage frontal, lateral', f"{r['frontal_windage_area']:.6g}, "
                                          f"{r['lateral_windage_area']:.6g}", 'm^2'),
             ('wind c_x, c_y', ', '.join(f'{v:g}' for v in r['wind_coefficients']), '')]
    for a in r['actuators']:
        limit = (f"area {a['area']:g} m^2" if a['type'] == 'rudder' else
                 f"+{a['max_forward']:.4g} / -{a['max_reverse']:.4g} N")
        if a['open_water']:
            limit += (f", K_T = {a['open_water'][0]:g} (1 - J/{a['open_water'][1]:g}), "
                      f"w {a['wake_fraction']:g}")
        rows.append((f"actuator {a['name']}", f"{a['type']}, {limit}", ''))
    roll, ikeda = r['roll_damping'], r['roll_damping_ikeda']
    rows.append(('roll damping b1, b2', f"{roll['linear']:.5g}, {roll['quadratic']:.5g} "
                 f"({roll['method']}, zeta {roll['damping_ratio']:.3g})",
                 'N m s, N m s^2'))
    if 'error' in ikeda:
        rows.append(('  by Ikeda from the hull', ikeda['error'], ''))
    else:
        outside = ikeda['ikeda']['outside_validity']
        rows.append(('  by Ikeda from the hull', f"{ikeda['linear']:.5g}, "
                     f"{ikeda['quadratic']:.5g} (zeta {ikeda['damping_ratio']:.3g} at 10 deg"
                     + (f"; outside: {', '.join(outside)})" if outside else ')'),
                     'N m s, N m s^2'))
    if r['full_thrust_speed'] is not None:
        rows.append(('full ahead thrust -> speed', f"{r['forward_thrust']:.6g} N at rest, "
                     f"{r['forward_thrust_at_full_speed']:.6g} N at "
                     f"{r['full_thrust_speed']:.4f} m/s ({r['full_thrust_speed'] / KNOT:.2f} kn)",
                     ''))
    width = max(len(row[0]) for row in rows)
    return '\n'.join(f'{label:<{width}}  {value} {unit}'.rstrip() for label, value, unit in rows)


def run(args: argparse.Namespace, config: Config) -> int:
    try:
        speeds = [float(s) for s in args.speeds.split(',') if s.strip()]
    except ValueError:
        raise ParameterError(f'--speeds expects comma-separated numbers of knots, got '
                             f'{args.speeds!r}.') from None
    result = report(config, speeds)
    print(json.dumps(result) if args.json else _table(result))
    return 0
