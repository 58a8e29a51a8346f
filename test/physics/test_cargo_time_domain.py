"""The builtin cargo ship in the time domain against the frequency domain of its shipped database.

``hydrodynamics.model: linear`` on config/cargo.yaml with the shipped database
(ship_sim/seakeeping/data/cargo.nc): the steady heave and pitch amplitudes in regular head
waves must lie within 10 % of the database's own frequency-domain RAO
(ship_sim/seakeeping/frequency.py, ``[-w^2 (M + A) - i w B + C] xi = X``) wherever it exceeds
10 % of its peak, and the free roll decay (lightly damped, zeta 0.034: its damped period is the
natural one within 0.1 %) must have the coupled natural roll period with added mass within
3 %.  Heave and pitch decays are not compared: at zeta 0.2 their frequency-dependent damping
shifts the decay period away from the undamped natural one (the box's test,
test/physics/test_cummins_decay.py, compares them with the complex root).  A slower test
(about a minute): the solver runs 10 sub-steps per frame.
"""
import math
import pathlib

import numpy as np
import pytest
from regular_waves import head_sea, pitch_angle, steady_heave_and_pitch  # test/physics/

from ship_sim import Config, Simulation
from ship_sim.seakeeping import database, frequency

ROOT = pathlib.Path(__file__).resolve().parents[2]
AMPLITUDE = 0.5
#: Head-sea periods (s) around the heave and pitch resonances (6.7 s, 6.6 s).
PERIODS = (6.0, 8.0, 11.0)
FAST = {'solver.substeps': 10, 'control.mode': 'force', 'pid.enabled': False,
        'pid.heading.enabled': False, 'damping.linear': 0.0, 'damping.angular': 0.0,
        'hydrodynamics.model': 'linear', 'hydrodynamics.roll_damping_method': 'given'}


@pytest.fixture(scope='module')
def cargo():
    config = Config.load([str(ROOT / 'config' / 'cargo.yaml')], []).replace(FAST)
    db, sentence = database.find(config)
    if db is None:
        pytest.fail(sentence)
    return config, db


def _roll(q):
    x, y, z, w = q
    return math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))


def steady_amplitudes(config, period):
    """Heave (m/m) and pitch (rad/m) amplitudes over the last three periods."""
    ocean, _, _ = head_sea(period, AMPLITUDE, gravity=config['gravity'])
    sim = Simulation(config, ocean=ocean)
    assert sim.hydrodynamics_note == ''
    ramp = 2.0 * period
    sim.hydrodynamics.excitation.ramp_time = ramp
    return steady_heave_and_pitch(sim, period, AMPLITUDE, ramp + 60.0)


@pytest.mark.parametrize('period', PERIODS)
def test_heave_and_pitch_raos_match_the_database(cargo, period):
    config, db = cargo
    dense = 2.0 * math.pi / np.linspace(4.0, 15.0, 120)
    peaks = np.array([np.abs(frequency.rao(db, w, math.pi))[[2, 4]] for w in dense]).max(axis=0)
    expected = np.abs(frequency.rao(db, 2.0 * math.pi / period, math.pi))[[2, 4]]
    measured = steady_amplitudes(config, period)
    # the figures of docs/seakeeping.md (`pytest -s` shows them)
    print(f'cargo T {period} s: heave {measured[0]:.4f} vs {expected[0]:.4f} m/m, pitch '
          f'{math.degrees(measured[1]):.4f} vs {math.degrees(expected[1]):.4f} deg/m')
    compared = 0
    for mode, (value, target, peak) in enumerate(zip(measured, expected, peaks)):
        if target > 0.1 * peak:
            compared += 1
            assert value == pytest.approx(target, rel=0.10), (('heave', 'pitch')[mode], period)
    assert compared > 0


def test_free_roll_decay_has_the_natural_roll_period(cargo):
    config, db = cargo
    calm = config.replace({'ocean.spectrum': 'flat'})
    rest = Simulation(calm).state                     # the calm-water equilibrium
    # released from a 3 degree heel at the equilibrium's height and trim
    sim = Simulation(calm.replace({
        'ship.start_at_equilibrium': False,
        'ship.initial_position': [0.0, 0.0, float(rest.position[2])],
        'ship.initial_orientation': [math.radians(3.0), pitch_angle(rest.orientation), 0.0]}))
    assert sim.hydrodynamics_note == ''
    expected = frequency.natural_periods(db)['roll']
    times, roll = [], []
    for _ in range(int(4.5 * expected * sim.frame_rate)):
        state = sim.step()
        times.append(state.time)
        roll.append(_roll(state.orientation))
    times, roll = np.array(times), np.array(roll) - np.mean(roll)
    crossings = times[1:][(roll[:-1] < 0.0) & (roll[1:] >= 0.0)]
    assert len(crossings) >= 3
    period = float(np.mean(np.diff(crossings)))
    assert period == pytest.approx(expected, rel=0.03)
