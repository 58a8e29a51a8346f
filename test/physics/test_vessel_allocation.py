"""Thrust allocation against independent solves.

- A feasible body wrench is reproduced exactly (to round-off) by the builtin box's three fixed
  thrusters and by the torus' four azimuths (thrust within every disc).
- An infeasible wrench saturates as the least-squares optimum: the allocator's weighted
  residual equals the minimum found by an independent solver (scipy's L-BFGS-B on the same
  bounded problem, and for a one-variable case the closed form).
- The Vessel turns an allocation into actuator commands that act at their mount points: a bow
  tunnel thruster alone yaws the ship towards its thrust and a thrust below the centre of
  mass rolls it.
"""
import math

import numpy as np
import pytest
from scipy.optimize import minimize

from ship_sim.config import Config
from ship_sim.dynamics import layout
from ship_sim.dynamics.simulation import Simulation
from ship_sim.hull.loading import load_hull
from ship_sim.vessel import allocation
from ship_sim.vessel.model import vessel_for


def _vessel(mesh):
    config = Config.load([], [f'ship.mesh="{mesh}"', 'ocean.spectrum="flat"',
                              'control.mode="actuators"',
                              'vessel.wind_from_ocean=false'])
    hull = load_hull(config)
    vessel = vessel_for(config, hull)
    vessel.pack(config, np.zeros(layout.PARAM_SIZE), np.eye(3))
    return vessel


def _fixed_variables(vessel):
    com = np.asarray(vessel.hull.center_of_mass)
    return [allocation.Variable(a.name, 'thrust',
                                allocation.column(np.asarray(a.position) - com, a.direction),
                                -a.max_reverse, a.max_forward) for a in vessel.actuators]


def test_feasible_wrench_is_reproduced_exactly_by_fixed_thrusters():
    vessel = _vessel('builtin:box')
    variables = _fixed_variables(vessel)
    limit = vessel.actuators[0].max_forward
    demand = np.array([0.8 * limit, 0.2 * limit, 0.5 * limit])
    result = allocation.solve(variables, demand, 10.0)
    assert not result.saturated
    assert np.allclose(result.achieved, demand, rtol=0, atol=1e-6 * limit)
    for v in variables:
        assert v.lower - 1e-9 <= result.values[(v.actuator, 'thrust')] <= v.upper + 1e-9


def test_feasible_wrench_is_reproduced_by_azimuths_within_their_discs():
    vessel = _vessel('builtin:torus')
    limit = vessel.actuators[0].max_forward
    demand = np.array([1.5 * limit, -1.0 * limit, 0.3 * limit])
    commands = vessel._allocate(demand, (0.0, 0.0))
    achieved = np.zeros(3)
    com = np.asarray(vessel.hull.center_of_mass)
    for a in vessel.actuators:
        thrust, angle = commands[a.name]
        assert 0.0 <= thrust <= a.max_forward * (1 + 1e-12)
        achieved += thrust * allocation.column(np.asarray(a.position) - com,
                                               (math.cos(angle), math.sin(angle)))
    assert not vessel.last_saturation
    assert np.allclose(achieved, demand, rtol=0, atol=1e-6 * limit)


def _independent_optimum(variables, demand, length):
    weight = np.array([1.0, 1.0, 1.0 / length])
    b = np.stack([v.column for v in variables], axis=1)

    def objective(u):
        r = weight * (b @ u - demand)
        return float(r @ r), 2.0 * (b.T @ (weight * r))
    bounds = [(v.lower, v.upper) for v in variables]
    best = min((minimize(objective, x0, jac=True, method='L-BFGS-B', bounds=bounds,
                         options={'ftol': 1e-15, 'gtol': 1e-12, 'maxiter': 10000})
                for x0 in (np.zeros(len(variables)), [v.upper for v in variables],
                           [v.lower for v in variables])), key=lambda r: r.fun)
    return best.fun


def test_infeasible_wrench_saturates_at_the_least_squares_optimum():
    vessel = _vessel('builtin:box')
    variables = _fixed_variables(vessel)
    limit = vessel.actuators[0].max_forward
    demand = np.array([5.0 * limit, 3.0 * limit, -2.0 * limit])
    result = allocation.solve(variables, demand, 10.0)
    assert result.saturated and result.at_limit
    weight = np.array([1.0, 1.0, 0.1])
    ours = float(np.sum((weight * (result.achieved - demand)) ** 2))
    theirs = _independent_optimum(variables, demand, 10.0)
    assert ours == pytest.approx(theirs, rel=1e-6)


def test_one_thruster_saturates_to_its_bound_in_closed_form():
    var = allocation.Variable('only', 'thrust', np.array([1.0, 0.0, 0.0]), -50.0, 100.0)
    result = allocation.solve([var], np.array([300.0, 10.0, 0.0]), 1.0)
    assert result.values[('only', 'thrust')] == pytest.approx(100.0, rel=1e-12)
    result = allocation.solve([var], np.array([-300.0, 0.0, 0.0]), 1.0)
    assert result.values[('only', 'thrust')] == pytest.approx(-50.0, rel=1e-12)


def test_thrust_acts_at_its_mount_point():
    config = Config.load([], ['ship.mesh="builtin:box"', 'ocean.spectrum="flat"',
                              'control.mode="actuators"',
                              'hydrostatics.method="clipped"', 'solver.frame_rate=10.0',
                              'solver.substeps=4', 'vessel.wind_from_ocean=false'])
    sim = Simulation(config)
    bow = next(a for a in sim.vessel.actuators if a.name == 'bow_tunnel')
    assert bow.position[0] > 0.0 and bow.position[2] < sim.hull.center_of_mass[2]
    sim.vessel.command_thrust('bow_tunnel', bow.max_forward)   # towards port (+y), at the bow
    state = sim.step(20)
    wrench = sim.vessel.wrench
    arm = np.asarray(bow.position) - sim.hull.center_of_mass
    assert np.allclose(wrench[3:], np.cross(arm, wrench[:3]), rtol=1e-12, atol=1e-9)
    body_rate = state.rotation_matrix().T @ state.angular_velocity
    assert body_rate[2] > 0.0            # bow pushed to port: turns counter-clockwise
    assert state.velocity[1] > 0.0
    # below the centre of mass a port-ward push rolls the ship: tau_x = -z F_y > 0
    assert wrench[3] > 0.0
