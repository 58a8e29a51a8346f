"""Cross-parameter checks: one explicit tuple, ``ship_sim.config.checks.CHECKS``, holds all.

That a check runs whatever was imported first is test_config.py's
``test_patch_check_runs_without_importing_the_ocean_first`` (a fresh interpreter).
"""
import pytest

from ship_sim.config import checks, Config
from ship_sim.errors import ParameterError


def test_checks_are_one_fixed_tuple_of_functions():
    assert isinstance(checks.CHECKS, tuple) and checks.CHECKS
    assert all(callable(check) for check in checks.CHECKS)
    assert len(set(checks.CHECKS)) == len(checks.CHECKS)
    defined = {name for name, value in vars(checks).items()
               if name.startswith('check_') and callable(value)}
    assert defined == {check.__name__ for check in checks.CHECKS}


def test_every_check_passes_the_defaults():
    values = dict(Config())
    assert [check(values) for check in checks.CHECKS] == [None] * len(checks.CHECKS)


@pytest.mark.parametrize('changes, sentence', [
    ({'ocean.patch_size': 1.0, 'ocean.spectrum': 'jonswap'},
     "parameter 'ocean.patch_size' expects at least 2 peak wavelengths (121.3 m) for this "
     'spectrum, got 1 m.'),
    ({'ocean.grid_size': 100}, "parameter 'ocean.grid_size' expects a power of two, got 100."),
    ({'ocean.ochi_parameters': [1.0, 2.0]},
     "parameter 'ocean.ochi_parameters' expects 6 numbers [Hs1, Hs2, wm1, wm2, lambda1, "
     'lambda2] or none, got 2.'),
    ({'ship.mesh': 'builtin:box', 'ship.box_size': [1.0e4, 1.0, 1.0]},
     "parameter 'ship.box_size' expects sides of at most 1e5 m within a factor 1000 of each "
     'other, got [10000, 1, 1].'),
    ({'pid.trajectory_times': [0.0, 1.0], 'pid.trajectory_positions': [1.0]},
     "parameter 'pid.trajectory_positions' expects 3 numbers (x y z) per entry of "
     "'pid.trajectory_times' (6), got 1."),
    ({'pid.trajectory_times': [1.0, 1.0], 'pid.trajectory_positions': [0.0] * 6},
     "parameter 'pid.trajectory_times' expects strictly increasing times."),
    ({'ocean.grid_size': 4},
     "parameter 'ocean.grid_size' expects at least 16 cells over 'ocean.patch_size' 400 m to "
     'resolve the 132 m peak wavelength (4 cells per wavelength), got 4.'),
    ({'ocean.spreading': 'mitsuyasu', 'ocean.wind_speed': 0.0,
      'ocean.significant_wave_height': 1.0},
     "ocean.spreading 'mitsuyasu' needs ocean.wind_speed > 0 (or choose 'cos2s')."),
])
def test_each_check_refuses_with_its_sentence(changes, sentence):
    with pytest.raises(ParameterError) as info:
        Config(changes)
    assert str(info.value) == sentence
