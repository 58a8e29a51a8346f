"""Bad seakeeping input: each refusal is one sentence naming the input, never a traceback."""
import math
import sys

import numpy as np
import pytest

from ship_sim.cli.main import main
from ship_sim.config import Config
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.ocean.dispersion import wavenumber
from ship_sim.seakeeping import database, fit


def one_sentence(text):
    text = str(text)
    assert '\n' not in text and 'Traceback' not in text and text.endswith('.'), text
    return text


def regular(*items):
    return Config.load([], ['ocean.spectrum=regular', *items])


def test_a_patch_without_whole_wavelengths_names_the_patch_sizes_that_fit():
    with pytest.raises(ParameterError) as error:
        regular('ocean.wave_period=6.0', 'ocean.patch_size=400.0')
    text = one_sentence(error.value)
    assert "'ocean.patch_size' 400 m" in text and 'use ocean.patch_size' in text
    lam = 2.0 * math.pi / float(wavenumber(2.0 * math.pi / 6.0, 0.0, 9.8))
    suggested = float(text.split('use ocean.patch_size ')[1].split(' m')[0])
    assert suggested / lam == pytest.approx(round(suggested / lam), abs=1e-4)
    regular('ocean.wave_period=6.0', f'ocean.patch_size={suggested!r}')  # accepted


def test_an_oblique_direction_that_no_patch_can_hold_is_refused():
    with pytest.raises(ParameterError) as error:
        regular('ocean.wave_period=6.0', 'ocean.wave_direction=0.3')
    assert 'atan2(m, n)' in one_sentence(error.value)


@pytest.mark.parametrize('item', ['ocean.wave_period=0.1', 'ocean.wave_period=100.0',
                                  'ocean.wave_amplitude=-1.0', 'ocean.wave_amplitude=40.0'])
def test_period_or_amplitude_out_of_range(item):
    with pytest.raises(ParameterError) as error:
        regular(item)
    assert item.split('=')[0] in one_sentence(error.value)


def test_a_wave_steeper_than_breaking_is_refused():
    with pytest.raises(ParameterError) as error:
        regular('ocean.wave_period=2.0', 'ocean.wave_amplitude=2.0')
    assert 'breaking limit' in one_sentence(error.value)


@pytest.mark.parametrize('components, named', [
    ('[0.1, 5.0, 0.0]', 'quadruples'), ('[0.1, 0.2, 0.0, 0.0]', 'period'),
    ('[50.0, 8.0, 0.0, 0.0]', 'amplitude')])
def test_bad_extra_components(components, named):
    with pytest.raises(ParameterError) as error:
        regular('ocean.wave_period=8.0', 'ocean.patch_size=399.5',
                f'ocean.wave_components={components}')
    assert named in one_sentence(error.value)


def test_a_grid_too_coarse_for_the_wave_names_the_grid_size():
    lam = 2.0 * math.pi / float(wavenumber(2.0 * math.pi / 3.0, 0.0, 9.8))
    with pytest.raises(ParameterError) as error:
        regular('ocean.wave_period=3.0', 'ocean.wave_amplitude=0.1', 'ocean.grid_size=16',
                f'ocean.patch_size={40 * lam!r}')
    assert "'ocean.grid_size' expects at least" in one_sentence(error.value)


def test_missing_corrupt_and_foreign_database_files(tmp_path):
    with pytest.raises(database.DatabaseError) as error:
        database.load(tmp_path / 'none.nc', 'abc')
    assert 'does not exist' in one_sentence(error.value)
    corrupt = tmp_path / 'corrupt.nc'
    corrupt.write_bytes(b'not a netcdf file at all')
    with pytest.raises(database.DatabaseError) as error:
        database.load(corrupt, 'abc')
    assert 'not a readable NetCDF' in one_sentence(error.value)
    xr = pytest.importorskip('xarray')
    pytest.importorskip('h5netcdf')
    foreign = tmp_path / 'foreign.nc'
    xr.Dataset({'added_mass': (('omega',), np.ones(3))}, coords={'omega': [1.0, 2.0, 3.0]},
               attrs={'ship_sim_key': '0123', 'ship_sim_key_fields': '{"density": 1000.0}'}
               ).to_netcdf(foreign)
    with pytest.raises(database.DatabaseError) as error:
        database.load(foreign, 'abcd', {'density': 1020.0})
    text = one_sentence(error.value)
    assert 'another hull or sea' in text and 'density' in text
    no_key = tmp_path / 'no_key.nc'
    xr.Dataset({'added_mass': (('omega',), np.ones(3))}).to_netcdf(no_key)
    with pytest.raises(database.DatabaseError) as error:
        database.load(no_key, 'abcd')
    assert 'carries no ship_sim key' in one_sentence(error.value)


def test_a_user_mesh_without_database_says_how_to_make_one(tmp_path, monkeypatch):
    monkeypatch.setenv('SHIP_SIM_CACHE_DIR', str(tmp_path))
    config = Config.load([], ['ship.mesh=builtin:box', 'ship.box_size=[8.0, 4.0, 2.0]'])
    db, sentence = database.find(config)
    assert db is None and 'ship-sim seakeeping --prepare' in one_sentence(sentence)


def test_capytaine_not_installed_is_one_sentence(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, 'capytaine', None)   # import capytaine -> ImportError
    monkeypatch.setenv('SHIP_SIM_CACHE_DIR', str(tmp_path))
    with pytest.raises(database.CapytaineMissing) as error:
        database.solve(database.hull_problem(Config.load([], ['ship.mesh=builtin:box'])))
    assert 'Capytaine is not installed' in one_sentence(error.value)
    assert isinstance(error.value, ShipSimError)
    code = main(['seakeeping', '--prepare', '--set', 'ship.mesh=builtin:box',
                 '--set', 'ship.box_size=[8.0, 4.0, 2.0]'])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and 'Capytaine is not installed' in err[-1] and 'Traceback' not in err[-1]


def test_an_unstable_state_space_model_is_refused():
    with pytest.raises(fit.FitError) as error:
        fit.realise([2.0, 0.0], [1.0, -0.1, 1.0], pair=(2, 2))
    assert 'Heave-Heave' in one_sentence(error.value) and 'unstable' in str(error.value)


def test_without_the_seakeeping_extra_the_shipped_database_is_skipped_saying_why(monkeypatch):
    monkeypatch.setitem(sys.modules, 'xarray', None)
    db, sentence = database.find(Config.load([], ['ship.mesh=builtin:box']))
    assert db is None and 'needs xarray and h5netcdf' in one_sentence(sentence)
