"""The velocity loop through the actuators, against the thrust/resistance balance.

A 2 m/s surge target from rest: the ship cannot get there faster than full thrust against
the ITTC-57 resistance allows, t(V) = int_0^V M du / (T - R(u)) (integrated here by quad),
and gets there (98 %) within that time plus the loop's own settling (3 velocity time
constants) and the thrusters' lag; it then holds 2 m/s without overshooting by more than
2 %.  A world velocity target (``set_target(velocity=...)``) is tracked by the same loop, not
by the position gains: the ship keeps moving at it instead of stopping after a metre.
"""
import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation

RHO = 1020.0
THRUST = 2000.0
LAG = 0.5
TIME_CONSTANT = 2.0
ACTUATORS = json.dumps([
    {'name': f'stern_{side}', 'type': 'thruster', 'position': [-4.5, y, 0.0],
     'direction': [1, 0, 0], 'max_forward': THRUST, 'max_reverse': THRUST,
     'time_constant': LAG} for side, y in (('port', 1.0), ('starboard', -1.0))]
    + [{'name': 'bow', 'type': 'thruster', 'position': [4.5, 0.0, 0.0], 'direction': [0, 1, 0],
        'max_forward': THRUST, 'max_reverse': THRUST, 'time_constant': LAG}])


def _box():
    return Simulation(Config.load([], [
        'ship.mesh="builtin:box"', 'ocean.spectrum="flat"',
        'control.mode="actuators"', 'hydrostatics.method="clipped"',
        'solver.frame_rate=10.0', 'solver.substeps=4', 'solver.method="leapfrog"',
        'vessel.wind_from_ocean=false', f'vessel.actuators={json.dumps(ACTUATORS)}',
        f'vessel.velocity_time_constant={TIME_CONSTANT}']))


def _resistance(v, area, length):
    if v <= 0.0:
        return 0.0
    cf = 0.075 / (math.log10(max(v * length / 1.1883e-6, 1e5)) - 2.0) ** 2
    return 0.5 * RHO * area * 1.2 * cf * v * v


def test_surge_target_is_reached_as_fast_as_the_thrust_resistance_balance_allows():
    sim = _box()
    geo = sim.vessel.geometry
    mass = sim.hull.total_mass
    total = 2.0 * THRUST

    def fastest(v):
        return quad(lambda u: mass / (total - _resistance(u, geo.wetted_area,
                                                          geo.waterline_length)), 0.0, v)[0]
    sim.vessel.set_body_velocity_target(2.0, 0.0, 0.0)
    times, speeds = [], []
    for _ in range(int(90 * sim.frame_rate)):
        state = sim.step()
        times.append(state.time)
        speeds.append(state.velocity[0])
    speeds = np.array(speeds)
    reached = times[int(np.argmax(speeds >= 0.98 * 2.0))]
    assert speeds.max() >= 0.98 * 2.0
    assert reached >= fastest(0.98 * 2.0)                     # never faster than physics
    assert reached <= fastest(2.0) + 3.0 * TIME_CONSTANT + 2.0 * LAG
    assert speeds.max() <= 1.02 * 2.0
    assert speeds[-1] == pytest.approx(2.0, rel=0.01)
    assert abs(state.velocity[1]) < 1e-3


def test_world_velocity_target_is_tracked_by_the_velocity_loop():
    sim = _box()
    sim.set_target(velocity=(0.0, 0.3, 0.0))                   # 0.3 m/s to the north (+y)
    state = sim.step(int(100 * sim.frame_rate))
    assert state.velocity[1] == pytest.approx(0.3, rel=0.05)
    assert state.position[1] > 20.0                            # kept going, not 1 m and stop
    rot = state.rotation_matrix()
    # the heading it started with is held (it swings while the sway demand saturates the
    # thrusters at the start, then comes back with the station-keeping period)
    assert abs(math.atan2(rot[1, 0], rot[0, 0])) < 0.05


def test_hold_station_stops_and_returns_to_where_it_was_told():
    sim = _box()
    sim.vessel.set_body_velocity_target(1.0, 0.0, 0.0)
    state = sim.step(int(40 * sim.frame_rate))
    assert state.velocity[0] == pytest.approx(1.0, rel=0.02)
    sim.vessel.hold_station(sim)
    hold = state.position.copy()
    speed = state.velocity[0]
    mass = sim.hull.total_mass
    # the shortest stop at full astern thrust (resistance only helps), plus the thrust lag
    stopping = speed ** 2 / (2.0 * 2.0 * THRUST / mass) + speed * 2.0 * LAG
    excursion = 0.0
    for _ in range(int(200 * sim.frame_rate)):
        state = sim.step()
        excursion = max(excursion, state.position[0] - hold[0])
    assert excursion >= 0.9 * speed ** 2 / (2.0 * 2.0 * THRUST / mass)   # cannot stop sooner
    assert excursion <= 1.3 * stopping
    assert np.linalg.norm(state.position[:2] - hold[:2]) < 0.5
    assert np.linalg.norm(state.velocity[:2]) < 0.02


def test_stop_lets_the_thrusters_spin_down():
    sim = _box()
    sim.vessel.set_body_velocity_target(1.0, 0.0, 0.0)
    sim.step(int(10 * sim.frame_rate))
    assert sim.vessel.actuator_state()['stern_port']['thrust'] > 0.5 * THRUST
    sim.vessel.stop()
    sim.step(int(10 * LAG * sim.frame_rate))
    for values in sim.vessel.actuator_state().values():
        assert abs(values['thrust']) < 1e-3 * THRUST            # e^-10 of where it was
        assert values['command_thrust'] == 0.0
