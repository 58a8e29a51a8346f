"""The parameter model: ROS 2 params-file layering, --set parsing, one-sentence refusals."""
import subprocess
import sys

import pytest

from ship_sim.config import Config, DEFAULTS, PARAMETERS, read_params_file
from ship_sim.errors import ParameterError

PATCH_SENTENCE = ("parameter 'ocean.patch_size' expects at least 2 peak wavelengths "
                  '(121.3 m) for this spectrum, got 1 m.')


def test_defaults_are_valid_and_complete():
    config = Config()
    assert set(config) == {p.name for p in PARAMETERS}
    assert config['gravity'] == 9.8
    assert config['density'] == 1020.0
    assert isinstance(config['ocean.grid_size'], int)


def test_every_parameter_has_description_and_unit_field():
    for parameter in PARAMETERS:
        assert parameter.description.endswith('.'), parameter.name
        assert parameter.default is not None


def test_layering_wildcard_then_node_then_set(tmp_path):
    first = tmp_path / 'a.yaml'
    first.write_text(
        '/**:\n  ros__parameters:\n    density: 1000\n    ocean: {seed: 7, spectrum: tma}\n'
        'ship_sim:\n  ros__parameters:\n    ocean:\n      seed: 8\n'
        '/other_node:\n  ros__parameters:\n    ocean: {seed: 99}\n')
    second = tmp_path / 'b.yaml'
    second.write_text('/ship_sim:\n  ros__parameters:\n    gravity: 9.81\n')
    config = Config.load([str(first), str(second)], ['ship.initial_position=[0.0, 0.0, 1.0]'])
    assert config['density'] == 1000.0 and isinstance(config['density'], float)
    assert config['ocean.seed'] == 8
    assert config['ocean.spectrum'] == 'tma'
    assert config['gravity'] == 9.81
    assert config['ship.initial_position'] == (0.0, 0.0, 1.0)


def test_namespaced_sections(tmp_path):
    path = tmp_path / 'fleet.yaml'
    path.write_text('/**:\n  ros__parameters: {ocean: {seed: 3}}\n'
                    '/ship1/ship_sim:\n  ros__parameters: {ship: {initial_position: [1, 2, 0]}}\n'
                    '/ship2/ship_sim:\n  ros__parameters: {ship: {initial_position: [5, 6, 0]}}\n'
                    '/*/ship_sim:\n  ros__parameters: {density: 1025.0}\n')
    one = read_params_file(str(path), '/ship1/ship_sim')
    two = read_params_file(str(path), '/ship2/ship_sim')
    assert one['ship.initial_position'] == [1, 2, 0] and one['density'] == 1025.0
    assert two['ship.initial_position'] == [5, 6, 0] and two['ocean.seed'] == 3
    assert 'density' not in read_params_file(str(path), '/ship_sim')


@pytest.mark.parametrize('changes, fragment', [
    ({'densty': 1.0}, "unknown parameter 'densty'"),
    ({'density': -5.0}, "'density' expects a value > 0"),
    ({'density': float('nan')}, 'finite'),
    ({'density': 'heavy'}, "'density' expects a number"),
    ({'ocean.grid_size': 100}, 'power of two'),
    ({'ocean.grid_size': 2.5}, 'integer'),
    ({'ocean.spectrum': 'calm'}, 'expects one of flat, phillips'),
    ({'pid.kp': [1.0, 2.0]}, 'expects 3 numbers'),
    ({'pid.enabled': 'yes'}, 'true or false'),
    ({'pid.trajectory_times': [0.0, 1.0], 'pid.trajectory_positions': [1.0]}, 'x y z'),
])
def test_refusals_are_one_sentence(changes, fragment):
    with pytest.raises(ParameterError) as info:
        Config(changes)
    message = str(info.value)
    assert fragment in message
    assert message.endswith('.') and '\n' not in message


def test_scalar_gain_broadcasts_and_replace_validates():
    config = Config({'pid.kp': 5})
    assert config['pid.kp'] == (5.0, 5.0, 5.0)
    changed = config.replace({'density': 900.0})
    assert changed['density'] == 900.0 and config['density'] == 1020.0
    assert changed.changed(config) == {'density'}
    with pytest.raises(ParameterError):
        config.replace({'gravity': 0.0})


def test_params_yaml_round_trip(tmp_path):
    config = Config({'density': 900.0, 'pid.kd': [1.0, 2.0, 3.0], 'ocean.spectrum': 'tma'})
    path = tmp_path / 'out.yaml'
    path.write_text(config.to_params_yaml())
    assert Config.load([str(path)]) == config


@pytest.mark.parametrize('text, fragment', [
    ('/**: [1, 2\n', 'not valid YAML at line'),
    ('- 1\n- 2\n', "expects 'node_name: ros__parameters"),
    ('ship_sim: {density: 1.0}\n', "expects a 'ros__parameters' key"),
])
def test_bad_params_files(tmp_path, text, fragment):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ParameterError, match=fragment):
        read_params_file(str(path))
    with pytest.raises(ParameterError, match='does not exist'):
        read_params_file(str(tmp_path / 'missing.yaml'))


def test_cli_refuses_with_one_sentence():
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'ocean', '--set', 'ocean.wind_speed=-3'],
        capture_output=True, text=True)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "'ocean.wind_speed' expects a value >= 0" in lines[0]
    assert 'Traceback' not in result.stderr


def test_defaults_table_matches_declarations():
    for parameter in PARAMETERS:
        assert DEFAULTS[parameter.name] == parameter.coerce(parameter.default)


def test_patch_check_runs_without_importing_the_ocean_first():
    # a fresh interpreter: nothing but ship_sim.config imported before the Config is built
    result = subprocess.run(
        [sys.executable, '-c',
         'from ship_sim.config import Config; '
         "Config({'ocean.patch_size': 1.0, 'ocean.spectrum': 'jonswap'})"],
        capture_output=True, text=True)
    assert result.returncode != 0, 'a 1 m patch for a 121 m JONSWAP peak was accepted'
    assert result.stderr.strip().splitlines()[-1] == (
        'ship_sim.errors.ParameterError: ' + PATCH_SENTENCE)
