"""Linear hull manoeuvring derivatives and the propeller open-water curve, against their sources.

- The derivatives of builtin:box (an exact box: L, B, T from its dimensions and Archimedes,
  C_B = 1) are Clarke, Gedling & Hine's (1983, *Trans. RINA* 125) regression formulas,
  written out here from the paper as Fossen (2021, *Handbook of Marine Craft Hydrodynamics and
  Motion Control*, 2nd ed.) gives them; the sway force and yaw moment they give are the prime
  system's 1/2 rho L^2 U Y'_v v and 1/2 rho L^3 U N'_v v (Fossen 2021, App. D; U the forward
  speed at small drift); a
  ``vessel.derivative_*`` override replaces the formula.
- A propeller with the open-water line K_T(J) = K_T0 (1 - J/J_0): at full setting the box
  settles where the thrust rho n^2 D^4 K_T(J), J = (1 - w) V / (n D), n from the bollard pull
  rho n^2 D^4 K_T0, equals the ITTC-57 resistance (root by brentq here) within 2 %, and the
  acceleration never exceeds the bollard pull / mass.
"""
import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation

RHO = 1020.0
BOX = ['ship.mesh="builtin:box"', 'ocean.spectrum="flat"', 'hydrostatics.method="clipped"',
       'solver.frame_rate=5.0', 'solver.substeps=4', 'solver.method="leapfrog"',
       'vessel.wind_from_ocean=false', 'control.mode="actuators"']
BOLLARD = 2000.0       # N per stern propeller
KT0, J0, WAKE, DIAMETER = 0.45, 1.1, 0.2, 0.6


def _propellers(open_water=True):
    extra = ({'open_water': [KT0, J0], 'wake_fraction': WAKE} if open_water else {})
    return json.dumps([
        dict({'name': f'stern_{side}', 'type': 'thruster', 'position': [-4.5, y, 0.0],
              'direction': [1, 0, 0], 'max_forward': BOLLARD, 'max_reverse': BOLLARD,
              'time_constant': 0.5, 'diameter': DIAMETER}, **extra)
        for side, y in (('port', 1.0), ('starboard', -1.0))])


def _box(extra=()):
    return Simulation(Config.load([], BOX + [f'vessel.actuators={json.dumps(_propellers())}']
                                  + list(extra)))


def _clarke(length, beam, draft, block):
    s = math.pi * (draft / length) ** 2
    return {'yv': -s * (1.0 + 0.40 * block * beam / draft),
            'yr': -s * (-0.5 + 2.2 * beam / length - 0.080 * beam / draft),
            'nv': -s * (0.5 + 2.4 * draft / length),
            'nr': -s * (0.25 + 0.039 * beam / draft - 0.56 * beam / length)}


def test_box_derivatives_are_clarke_and_dimensional_in_the_prime_system():
    sim = _box()
    draft = sim.hull.total_mass / (RHO * 10.0 * 4.0)             # Archimedes, 10 m x 4 m box
    expected = _clarke(10.0, 4.0, draft, 1.0)
    c = sim.vessel.coefficients()
    assert c['block_coefficient'] == pytest.approx(1.0, rel=1e-6)
    for got, key in zip(c['derivatives'], ('yv', 'yr', 'nv', 'nr')):
        assert got == pytest.approx(expected[key], rel=1e-6)
    assert expected['yv'] < 0.0 and expected['nr'] < 0.0         # damping in sway and yaw
    # a small drift at forward speed u: Y = 1/2 rho L^2 u Y'_v v, N = 1/2 rho L^3 u N'_v v
    # (+ cross-flow drag, removed here; the box's COM is at midship)
    u, v = 2.0, 0.05
    speed = u
    y, n = sim.vessel.hull_lateral(u, v, 0.0)
    y_drag, n_drag = sim.vessel.crossflow(v, 0.0)
    assert y - y_drag == pytest.approx(0.5 * RHO * 100.0 * speed * expected['yv'] * v,
                                       rel=1e-6)
    assert n - n_drag == pytest.approx(0.5 * RHO * 1000.0 * speed * expected['nv'] * v,
                                       rel=1e-6, abs=1e-9)
    # a pure yaw rate: N = 1/2 rho L^4 U N'_r r
    r = 0.01
    y, n = sim.vessel.hull_lateral(u, 0.0, r)
    y_drag, n_drag = sim.vessel.crossflow(0.0, r)
    assert n - n_drag == pytest.approx(0.5 * RHO * 1.0e4 * u * expected['nr'] * r, rel=1e-6)
    assert y - y_drag == pytest.approx(0.5 * RHO * 1.0e3 * u * expected['yr'] * r, rel=1e-6)
    # an override replaces the formula, and the switch turns the linear terms off
    sim = _box(['vessel.derivative_yv=-0.02'])
    assert sim.vessel.coefficients()['derivatives'][0] == -0.02
    sim = _box(['vessel.linear_derivatives=false'])
    assert sim.vessel.hull_lateral(u, v, r) == sim.vessel.crossflow(v, r)
    # no forward speed, no lift: pure sway is cross-flow drag only
    assert _box().vessel.hull_lateral(0.0, 0.3, 0.0) == sim.vessel.crossflow(0.3, 0.0)


def _ittc(v, area, length, k=0.2, nu=1.1883e-6):
    cf = 0.075 / (math.log10(v * length / nu) - 2.0) ** 2
    return 0.5 * RHO * area * (1.0 + k) * cf * v * v


def _open_water_thrust(speed):
    """rho n^2 D^4 K_T(J) of one propeller at full setting, ship speed ``speed``."""
    n = math.sqrt(BOLLARD / (RHO * DIAMETER ** 4 * KT0))          # rev/s at the bollard pull
    advance = (1.0 - WAKE) * speed / (n * DIAMETER)
    return RHO * n * n * DIAMETER ** 4 * KT0 * max(1.0 - advance / J0, 0.0)


def test_open_water_curve_sets_the_terminal_speed_and_bollard_pull_bounds_acceleration():
    # surge only: a box barge is course-unstable under the linear derivatives (no skeg, no
    # rudder), and round-off would turn it away from the straight run
    sim = _box(['vessel.linear_derivatives=false'])
    geo = sim.vessel.geometry
    expected = brentq(lambda v: _ittc(v, geo.wetted_area, geo.waterline_length)
                      - 2.0 * _open_water_thrust(v), 0.1, 50.0)
    # the curve matters: thrust independent of speed would settle well above it
    constant = brentq(lambda v: _ittc(v, geo.wetted_area, geo.waterline_length)
                      - 2.0 * BOLLARD, 0.1, 50.0)
    assert constant > 1.2 * expected
    for name in ('stern_port', 'stern_starboard'):
        sim.vessel.command_thrust(name, BOLLARD)
    mass = sim.hull.total_mass
    speeds, worst = [0.0], 0.0
    for _ in range(int(300.0 * sim.frame_rate)):
        before = sim.state.velocity.copy()
        state = sim.step()
        speeds.append(state.velocity[0])
        accel = np.linalg.norm(state.velocity[:2] - before[:2]) * sim.frame_rate
        worst = max(worst, accel / (2.0 * BOLLARD / mass))
    assert speeds[-1] == pytest.approx(expected, rel=0.02)
    assert abs(speeds[-1] - speeds[-26]) < 1e-3 * expected      # steady: 5 s unchanged
    assert worst <= 1.0 + 1e-9                                  # a <= bollard pull / M
    delivered = sim.vessel.actuator_state()['stern_port']['force'][0]
    assert delivered == pytest.approx(_open_water_thrust(speeds[-1]), rel=0.02)
