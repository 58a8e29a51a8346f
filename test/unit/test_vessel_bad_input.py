"""Bad vessel input: one sentence naming the input and what was expected, nothing lost.

Actuator lists with a missing or unknown field, a mount point outside the hull's bounding box,
negative or non-finite thrust limits, angles outside their range (in the list and as
commands), NaN/inf/absurd commands and velocity targets, unknown actuator names, a resistance
curve that is not increasing, a list that is not YAML.  A refused command leaves the
simulation as it was.
"""
import json
import math

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.vessel.actuators import parse_actuators

BOX = (np.array([-5.0, -2.0, -1.0]), np.array([5.0, 2.0, 1.0]))
GOOD = {'name': 'main', 'type': 'thruster', 'position': [-4.0, 0.0, -0.5],
        'direction': [1, 0, 0], 'max_forward': 1000.0}


def _one_sentence(text):
    assert '\n' not in text and 'Traceback' not in text
    assert text.endswith('.') and text.count('. ') == 0, text


def _refused(entry, *words):
    with pytest.raises(ParameterError) as info:
        parse_actuators(json.dumps([entry]), BOX)
    message = str(info.value)
    _one_sentence(message)
    assert "'vessel.actuators'" in message
    for word in words:
        assert word in message, message
    return message


def test_good_list_parses():
    (actuator,) = parse_actuators(json.dumps([GOOD]), BOX)
    assert actuator.name == 'main' and actuator.max_forward == 1000.0


def test_missing_field():
    entry = dict(GOOD)
    del entry['max_forward']
    _refused(entry, "'main'", "missing the field 'max_forward'")


def test_unknown_field():
    _refused(dict(GOOD, thrust=5.0), "'main'", "unknown field 'thrust'")


def test_unknown_type():
    _refused(dict(GOOD, type='jet'), "'type'", 'thruster, azimuth, rudder')


def test_mount_point_outside_the_bounding_box():
    _refused(dict(GOOD, position=[-6.0, 0.0, 0.0]), "'position'", 'bounding box')


@pytest.mark.parametrize('value', [-1.0, 'nan', 'inf', 1e12])
def test_bad_thrust_limit(value):
    _refused(dict(GOOD, max_forward=float(value)), "'max_forward'", 'finite number')


@pytest.mark.parametrize('curve, words', [
    ([0.45], ('[K_T0, J_0]',)), ('steep', ('[K_T0, J_0]',)),
    ([-0.1, 1.0], ('finite number',)), ([0.45, 'nan'], ('finite number',))])
def test_bad_open_water_line(curve, words):
    _refused(dict(GOOD, diameter=2.0, open_water=curve), "'open_water'", *words)


def test_open_water_line_needs_a_diameter_and_a_wake_fraction_below_one():
    _refused(dict(GOOD, open_water=[0.45, 1.1]), "'open_water'", "'diameter'")
    _refused(dict(GOOD, diameter=2.0, open_water=[0.45, 1.1], wake_fraction=1.5),
             "'wake_fraction'", 'finite number')


def test_negative_reverse_limit():
    _refused(dict(GOOD, max_reverse=-5.0), "'max_reverse'")


def test_azimuth_range_outside_a_turn():
    entry = {'name': 'az', 'type': 'azimuth', 'position': [0, 0, -0.5], 'max_forward': 10.0,
             'angle_range': [-4.0, 1.0]}
    _refused(entry, "'angle_range'", '[-3.14159, 3.14159]')


def test_rudder_angle_outside_range():
    entry = {'name': 'r', 'type': 'rudder', 'position': [-4.5, 0, -0.5], 'area': 1.0,
             'max_angle': 2.0}
    _refused(entry, "'max_angle'", '1.5708')


def test_rudder_propeller_must_be_a_thruster():
    entry = {'name': 'r', 'type': 'rudder', 'position': [-4.5, 0, -0.5], 'area': 1.0,
             'propeller': 'nothing'}
    _refused(entry, "'propeller'")


def test_duplicate_names_and_not_yaml():
    with pytest.raises(ParameterError, match='used twice'):
        parse_actuators(json.dumps([GOOD, GOOD]), BOX)
    with pytest.raises(ParameterError) as info:
        parse_actuators('[{name: a, type: thruster', BOX)
    _one_sentence(str(info.value))
    with pytest.raises(ParameterError, match='list of actuators'):
        parse_actuators('name: a', BOX)


def test_config_refuses_a_bad_list_and_a_curve_that_is_not_increasing():
    with pytest.raises(ParameterError) as info:
        Config.load([], [f'vessel.actuators={json.dumps(json.dumps([dict(GOOD, foo=1)]))}'])
    assert "unknown field 'foo'" in str(info.value)
    with pytest.raises(ParameterError) as info:
        Config.load([], ['vessel.resistance_curve_speeds=[1.0, 2.0, 3.0]',
                         'vessel.resistance_curve_forces=[100.0, 90.0, 300.0]'])
    _one_sentence(str(info.value))
    assert 'increasing' in str(info.value)


def test_mount_point_outside_the_hull_is_refused_when_the_ship_is_built():
    entry = dict(GOOD, position=[-6.0, 0.0, 0.0])           # the box is 10 m long
    with pytest.raises(ParameterError, match='bounding box'):
        Simulation(Config.load([], ['ship.mesh="builtin:box"', 'ocean.spectrum="flat"',
                                    'control.mode="actuators"',
                                    f'vessel.actuators={json.dumps(json.dumps([entry]))}']))


SHIP = json.dumps([
    {'name': 'propeller', 'type': 'thruster', 'position': [-4.5, 0.0, -0.5],
     'direction': [1, 0, 0], 'max_forward': 1000.0, 'max_reverse': 600.0, 'diameter': 0.5},
    {'name': 'rudder', 'type': 'rudder', 'position': [-4.9, 0.0, -0.5], 'area': 0.3,
     'max_angle': math.radians(35.0), 'propeller': 'propeller'}])


@pytest.fixture(scope='module')
def cargo():
    # a box with the cargo ship's kind of actuators: propeller + rudder
    return Simulation(Config.load([], ['ship.mesh="builtin:box"', 'ocean.spectrum="flat"',
                                       'control.mode="actuators"',
                                       'solver.substeps=2',
                                       f'vessel.actuators={json.dumps(SHIP)}']))


@pytest.mark.parametrize('call, args, words', [
    ('command_thrust', ('propeller', math.nan), ("'propeller'", 'finite number')),
    ('command_thrust', ('propeller', math.inf), ('finite number',)),
    ('command_thrust', ('propeller', 1e9), ('finite number in',)),
    ('command_thrust', ('nothing', 1.0), ("'nothing'", 'have: propeller')),
    ('command_thrust', ('rudder', 1.0), ("'rudder'",)),
    ('command_rudder', ('rudder', math.radians(50.0)), ("'rudder'", '0.610865')),
    ('command_rudder', ('rudder', 'left'), ('expects a number',)),
    ('command_azimuth', ('propeller', 0.1), ("'propeller'", 'azimuth')),
    ('set_body_velocity_target', (math.nan, 0.0, 0.0), ('surge',)),
    ('set_body_velocity_target', (1.0, 1e6, 0.0), ('sway',)),
    ('set_body_velocity_target', (1.0, 0.0, math.inf), ('yaw rate',)),
])
def test_bad_commands_are_one_sentence_and_change_nothing(cargo, call, args, words):
    vessel = cargo.vessel
    before = (dict(vessel._direct_thrust), dict(vessel._direct_angle),
              vessel.body_velocity_target)
    with pytest.raises(ShipSimError) as info:
        getattr(vessel, call)(*args)
    message = str(info.value)
    _one_sentence(message)
    for word in words:
        assert word in message, message
    assert (dict(vessel._direct_thrust), dict(vessel._direct_angle),
            vessel.body_velocity_target) == before
    cargo.step()                                             # the ship still runs
