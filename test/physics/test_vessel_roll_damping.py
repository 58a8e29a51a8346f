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

RHO, G = 1020.0, 9.8
BOX = {'ship.mesh': 'builtin:box', 'density': RHO, 'gravity': G, 'ocean.spectrum': 'flat',
       'ocean.grid_size': 4, 'ocean.wind_speed': 0.0, 'ocean.spreading': 'cos2s',
       'solver.substeps': 10,
       'control.mode': 'actuators', 'hydrodynamics.model': 'thesis',
       'hydrostatics.method': 'clipped'}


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


def decay_ratio(zeta, periods=4):
    """The box released from a 4 degree heel, actuators idle: measured fraction of critical
    from the logarithmic decrement of successive roll peaks."""
    calm = Config({**BOX, 'hydrodynamics.roll_damping': zeta})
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
