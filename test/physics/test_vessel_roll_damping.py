"""Viscous roll damping of a ship on its actuators under the thesis' hydrodynamics.

With ``hydrodynamics.model: thesis`` the vessel model applies -(b1 + b2 |p|) p about the roll
axis (ship_sim/dynamics/kernel/vessel.py), b1 = 2 zeta sqrt(C44 I44) for a given fraction zeta
of critical (no added mass: the thesis' model has none).  Truth: C44 = rho g V GM_T of the box
from its dimensions (Archimedes), and the damped free roll of linear theory, whose logarithmic
decrement delta per cycle gives zeta = delta / sqrt(4 pi^2 + delta^2).  With ``linear`` the
radiation block applies its own roll damping and the vessel's stays zero (not counted twice).
"""
import math

import numpy as np
import pytest

from ship_sim import Config, Simulation
from ship_sim.dynamics import layout
from ship_sim.errors import ParameterError
from ship_sim.seakeeping import ikeda

RHO, G = 1020.0, 9.8
BOX = {'ship.mesh': 'builtin:box', 'density': RHO, 'gravity': G, 'ocean.spectrum': 'flat',
       'ocean.grid_size': 4, 'ocean.wind_speed': 0.0, 'ocean.spreading': 'cos2s',
       'solver.substeps': 10,
       'control.mode': 'actuators', 'hydrodynamics.model': 'thesis',
       'hydrostatics.method': 'clipped', 'hydrodynamics.roll_damping_method': 'given'}


def _roll(q):
    x, y, z, w = q
    return math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))


def box_roll_stiffness(mass):
    """rho g V GM_T of the 10 x 4 x 2 m box floating level (KB = d/2, BM = B^2 / 12 d, KG = 1 m:
    the uniform painting's centre of mass at half the height)."""
    volume = mass / RHO
    draft = volume / (10.0 * 4.0)
    gm = draft / 2.0 + 4.0 ** 2 / (12.0 * draft) - 1.0
    return RHO * G * volume * gm


def decay_ratio(zeta, periods=4, method='given'):
    """The box released from a 4 degree heel, actuators idle: measured fraction of critical
    from the logarithmic decrement of successive roll peaks."""
    calm = Config({**BOX, 'hydrodynamics.roll_damping': zeta,
                   'hydrodynamics.roll_damping_method': method})
    rest = Simulation(calm.replace({'ship.start_at_equilibrium': True})).state
    sim = Simulation(calm.replace({'ship.initial_position': [0.0, 0.0, float(rest.position[2])],
                                   'ship.initial_orientation': [math.radians(4.0), 0.0, 0.0]}))
    sim.vessel.stop()                      # no thrust: the free roll
    roll = np.array([_roll(sim.step(1).orientation) for _ in range(int(periods * 3.7 * 20))])
    peaks = [roll[i] for i in range(1, len(roll) - 1)
             if roll[i] > roll[i - 1] and roll[i] >= roll[i + 1] and roll[i] > 0.0]
    delta = float(np.mean(np.log(np.array(peaks[:-1]) / np.array(peaks[1:]))))
    return delta / math.sqrt(4.0 * math.pi ** 2 + delta ** 2), sim


def test_given_fraction_of_critical_is_the_measured_decay():
    undamped, _ = decay_ratio(0.0)
    damped, sim = decay_ratio(0.05)
    coefficients = sim.vessel.roll_damping()
    stiffness = box_roll_stiffness(sim.hull.total_mass)
    assert coefficients['roll_stiffness'] == pytest.approx(stiffness, rel=0.01)
    inertia = float(np.asarray(sim.hull.inertia)[0, 0])
    assert coefficients['linear'] == pytest.approx(2 * 0.05 * math.sqrt(stiffness * inertia),
                                                   rel=0.01)
    assert sim.kernel_inputs()['params'][layout.P_ROLL_DAMPING] == coefficients['linear']
    # the figures of docs/vessel.md, "Roll" (`pytest -s` shows them)
    print(f'box free roll, fraction of critical: {damped:.4f} with zeta 0.05, {undamped:.2g} '
          f'without; C44 {coefficients["roll_stiffness"]:.6g} N m against {stiffness:.6g}')
    assert undamped < 0.005                # the thesis' model alone hardly damps roll
    assert damped - undamped == pytest.approx(0.05, rel=0.02)   # measured 0.0500


def test_the_linear_model_keeps_its_own_roll_damping():
    config = Config({**BOX, 'hydrodynamics.model': 'linear', 'hydrodynamics.roll_damping': 0.05})
    sim = Simulation(config)
    assert sim.hydrodynamics_note == ''                  # the shipped box database is used
    params = sim.kernel_inputs()['params']
    assert params[layout.PARAMS.span('roll_damping')].tolist() == [0.0, 0.0]
    assert params[layout.PARAM_SIZE + layout.H_ROLL_LINEAR] > 0.0   # the radiation block's


def test_by_default_the_damping_is_ikedas_from_the_hull_form():
    """roll_damping_method ikeda (the default): the box's b1 is Kato's laminar skin friction of
    Ikeda's method for its particulars (L 10, B 4, d 1 m, C_B = C_m = 1, OG 0: the fit's eddy
    part is negative on a box and set to 0), at w = sqrt(C44 / I44); its free roll then decays
    at the damping ratio b1 / 2 sqrt(C44 I44)."""
    assert Config()['hydrodynamics.roll_damping_method'] == 'ikeda'
    undamped, _ = decay_ratio(0.0)
    measured, sim = decay_ratio(0.0, method='ikeda')
    c = sim.vessel.roll_damping()
    stiffness = box_roll_stiffness(sim.hull.total_mass)
    inertia = float(np.asarray(sim.hull.inertia)[0, 0])
    draft = sim.hull.total_mass / RHO / 40.0
    form = ikeda.HullForm(length=10.0, beam=4.0, draft=draft, volume=40.0 * draft,
                          midship_area=4.0 * draft, og=draft - 1.0)
    friction = ikeda.friction_damping(form, math.sqrt(stiffness / inertia), math.radians(10.0),
                                      RHO, float(sim.config['vessel.kinematic_viscosity']))
    assert c['method'] == 'ikeda' and c['quadratic'] == 0.0
    assert c['linear'] == pytest.approx(friction, rel=0.02)
    predicted = friction / (2.0 * math.sqrt(stiffness * inertia))
    print(f'box free roll under Ikeda: {measured:.5f}, predicted {predicted:.5f}')
    assert measured - undamped == pytest.approx(predicted, rel=0.05)


def test_a_given_coefficient_replaces_only_its_own_part_of_ikedas():
    torus = {'ship.mesh': 'builtin:torus', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
             'control.mode': 'actuators', 'hydrodynamics.model': 'thesis'}
    derived = Simulation(Config(torus)).vessel.roll_damping()
    assert derived['linear'] > 0.0 and derived['quadratic'] > 0.0   # friction, eddy
    linear_given = Simulation(Config({**torus, 'hydrodynamics.roll_damping': 0.05})
                              ).vessel.roll_damping()
    assert linear_given['linear'] == pytest.approx(0.05 * derived['critical'], rel=1e-12)
    assert linear_given['quadratic'] == derived['quadratic']
    quadratic_given = Simulation(Config({**torus, 'hydrodynamics.roll_damping_quadratic': 7.0})
                                 ).vessel.roll_damping()
    assert quadratic_given['linear'] == derived['linear'] and quadratic_given['quadratic'] == 7.0


def test_a_hull_without_roll_stiffness_gets_none_from_ikeda_and_refuses_a_given_zeta(caplog):
    """A tall narrow box (10 x 1 x 4 m, GM_T < 0) starts with no derived damping and a note;
    a fraction of critical it cannot have is refused in one sentence naming the parameter."""
    tall = {**BOX, 'ship.box_size': [10.0, 1.0, 4.0], 'hydrodynamics.roll_damping_method': 'ikeda'}
    with caplog.at_level('WARNING'):
        sim = Simulation(Config(tall))
    c = sim.vessel.roll_damping()
    assert c['linear'] == 0.0 and 'GM_T' in c['note']
    assert any('no viscous roll damping from the hull form' in r.getMessage()
               for r in caplog.records)
    with pytest.raises(ParameterError, match=r'^parameter hydrodynamics.roll_damping .*GM_T'):
        Simulation(Config({**tall, 'hydrodynamics.roll_damping': 0.05}))
