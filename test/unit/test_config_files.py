"""The parameter files in ``config/``: each loads for every node name a launch gives it, says in
a comment what it is, and every scenario layering builds a simulation."""
import pathlib

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIGS = sorted(str(p) for p in (ROOT / 'config').glob('*.yaml'))


# ------------------------------------------------------------------------------ pure parts
def test_every_config_file_loads_and_names_parameters():
    assert len(CONFIGS) >= 13
    for path in CONFIGS:
        for fqn in ('/ship_sim', '/ship1/ship_sim', '/ship2/ship_sim', '/ship3/ship_sim'):
            Config.load([path], node_fqn=fqn)  # raises on a typo or a bad value
        text = pathlib.Path(path).read_text()
        assert text.lstrip().startswith('#'), f'{path} needs a comment saying what it is'
    fleet = str(ROOT / 'config' / 'fleet.yaml')
    one = Config.load([fleet], node_fqn='/ship1/ship_sim')
    three = Config.load([fleet], node_fqn='/ship3/ship_sim')
    assert one['ship.initial_position'] != three['ship.initial_position']
    assert one['ocean.seed'] == three['ocean.seed']
    storm = Config.load([str(ROOT / 'config' / name) for name in
                         ('cargo.yaml', 'sea_storm.yaml', 'art_storm.yaml')])
    assert storm['ocean.spectrum'] == 'tma' and storm['density'] == 900.0
    assert storm['ocean.wind_speed'] == pytest.approx(30.0 / 3.6, abs=1e-3)
    assert storm['pid.kd'] == (1000.0, 1000.0, 1000.0)


@pytest.mark.parametrize('names', [
    ('torus', 'sea_storm', 'damping_both'), ('torus', 'sea_flat', 'damping_pid'),
    ('cargo', 'sea_mild', 'pid_animation'), ('cargo', 'cargo_nose_heavy', 'sea_flat'),
    ('cargo', 'sea_storm', 'art_storm')])
def test_scenario_layerings_build_a_simulation(names):
    config = Config.load([str(ROOT / 'config' / f'{name}.yaml') for name in names])
    simulation = Simulation(config)   # the ocean and hull accept them too
    assert np.all(np.isfinite(simulation.state.position))
    if 'pid_animation' in names:
        assert simulation.state.position[0] == -200.0   # starts at the first keyframe
