"""Manoeuvring resistance of the vessel model against independent truth.

- The hull quantities the resistance is built from, for builtin:box at its Archimedes draft,
  against the box's exact geometry (draft M / (rho L B), wetted area L B + 2 (L + B) T,
  above-water areas).
- A constant thrust gives the terminal speed where thrust equals the ITTC-57 resistance
  1/2 rho S (1 + k) C_F V^2 (formula written out here, root by brentq) within 2 %, and with a
  user resistance curve the speed where the curve (interpolated here) equals the thrust.
- The bollard-pull limit: the acceleration never exceeds the total thrust / mass.
"""
import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation

RHO = 1020.0
THRUST = 2000.0        # N per stern thruster
BOX = ['ship.mesh="builtin:box"', 'ocean.spectrum="flat"', 'hydrostatics.method="clipped"',
       'solver.frame_rate=5.0', 'solver.substeps=4', 'solver.method="leapfrog"',
       'vessel.wind_from_ocean=false', 'control.mode="actuators"',
       'vessel.linear_derivatives=false']    # surge only: a box barge is course-unstable


def _thrusters(thrust=THRUST):
    # two stern thrusters at the height of the centre of mass, symmetric: no yaw, no sway
    return json.dumps([
        {'name': f'stern_{side}', 'type': 'thruster', 'position': [-4.5, y, 0.0],
         'direction': [1, 0, 0], 'max_forward': thrust, 'max_reverse': thrust,
         'time_constant': 0.5} for side, y in (('port', 1.0), ('starboard', -1.0))])


def _box(extra=()):
    return Simulation(Config.load([], BOX + [f'vessel.actuators={json.dumps(_thrusters())}']
                                  + list(extra)))


def test_box_geometry_is_the_exact_box():
    sim = _box()
    geo = sim.vessel.geometry
    mass = sim.hull.total_mass
    draft = mass / (RHO * 10.0 * 4.0)
    assert geo.draft == pytest.approx(draft, rel=1e-9)
    assert geo.wetted_area == pytest.approx(10.0 * 4.0 + 2.0 * 14.0 * draft, rel=1e-9)
    assert geo.waterline_length == pytest.approx(10.0, rel=1e-12)
    assert geo.frontal_area == pytest.approx(4.0 * (2.0 - draft), rel=1e-9)
    assert geo.lateral_area == pytest.approx(10.0 * (2.0 - draft), rel=1e-9)
    assert np.allclose(geo.strip_draft, draft, rtol=1e-9)


def _ittc_resistance(v, area, length, k=0.2, nu=1.1883e-6):
    cf = 0.075 / (math.log10(v * length / nu) - 2.0) ** 2
    return 0.5 * RHO * area * (1.0 + k) * cf * v * v


def _run_full_thrust(sim, seconds):
    for name in ('stern_port', 'stern_starboard'):
        sim.vessel.command_thrust(name, THRUST)
    mass = sim.hull.total_mass
    frames = int(seconds * sim.frame_rate)
    speeds = [sim.state.velocity[0]]
    worst = 0.0
    for _ in range(frames):
        before = sim.state.velocity.copy()
        state = sim.step()
        speeds.append(state.velocity[0])
        accel = np.linalg.norm(state.velocity[:2] - before[:2]) * sim.frame_rate
        worst = max(worst, accel / (2.0 * THRUST / mass))
    return np.array(speeds), worst


def test_constant_thrust_reaches_the_ittc_terminal_speed_and_never_beats_bollard_pull():
    sim = _box()
    geo = sim.vessel.geometry
    expected = brentq(lambda v: _ittc_resistance(v, geo.wetted_area, geo.waterline_length)
                      - 2.0 * THRUST, 0.1, 50.0)
    speeds, worst = _run_full_thrust(sim, 400.0)
    assert speeds[-1] == pytest.approx(expected, rel=0.02)
    assert abs(speeds[-1] - speeds[-26]) < 1e-3 * expected      # steady: 5 s unchanged
    assert worst <= 1.0 + 1e-9                                  # a <= sum T / M
    assert worst > 0.5                                          # the bound is tight at start


def test_user_resistance_curve_replaces_ittc():
    speeds = [1.0, 2.0, 3.0, 4.0]
    forces = [400.0, 1500.0, 3500.0, 6000.0]
    sim = _box([f'vessel.resistance_curve_speeds={json.dumps(speeds)}',
                f'vessel.resistance_curve_forces={json.dumps(forces)}'])
    expected = float(np.interp(2.0 * THRUST, forces, speeds))   # 4000 N: between 3 and 4
    result, _ = _run_full_thrust(sim, 120.0)
    assert result[-1] == pytest.approx(expected, rel=0.02)
