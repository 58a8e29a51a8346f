"""`ship-sim ocean`: the --json / --omega / --time / --save contract."""
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from scipy import special

from ship_sim.cli import main as cli
from ship_sim.config import Config
from ship_sim.ocean.surface import OceanSurface

ROOT = pathlib.Path(__file__).resolve().parents[2]
SETS = ['--set', 'ocean.grid_size=64']


def run_json(capsys, *argv):
    assert cli.main(['ocean', '--json', *SETS, *argv]) == 0
    return json.loads(capsys.readouterr().out)


def ochi(w, hs):
    """Ochi & Hubble (1976) most-probable spectrum, written out (m^2 s/rad)."""
    total = 0.0
    for h, wm, lam in ((0.84 * hs, 0.70 * math.exp(-0.046 * hs), 3.0),
                       (0.54 * hs, 1.15 * math.exp(-0.039 * hs), 1.54 * math.exp(-0.062 * hs))):
        c = (4 * lam + 1) / 4
        total += 0.25 * (c * wm ** 4) ** lam / special.gamma(lam) * h ** 2 \
            / w ** (4 * lam + 1) * np.exp(-c * (wm / w) ** 4)
    return total


def test_json_keys_and_values(capsys, tmp_path):
    path = tmp_path / 'eta.npy'
    report = run_json(capsys, '--time', '4.5', '--omega', '0.5,0.7,1.2', '--save', str(path))
    for key in ('hs_spectral', 'hs_grid', 'hs_measured', 'peak_period', 'grid_size',
                'patch_size', 'omega', 'spectral_density'):
        assert key in report
    assert report['grid_size'] == 64 and report['patch_size'] == 400.0
    assert report['hs_spectral'] == pytest.approx(0.54, rel=1e-12)   # the default mild sea
    grid = np.load(path)
    assert report['hs_measured'] == pytest.approx(4 * np.std(grid), rel=1e-12)
    assert report['hs_grid'] == pytest.approx(0.54, rel=0.03)
    # the default Ochi spectrum is the most-probable family at Hs = 0.54 m, rescaled to 0.54
    w = np.array([0.5, 0.7, 1.2])
    scale = 1.0 / (0.84 ** 2 + 0.54 ** 2)
    np.testing.assert_allclose(report['spectral_density'], scale * ochi(w, 0.54), rtol=1e-10)
    assert report['omega'] == [0.5, 0.7, 1.2]
    # peak of that spectrum (dense search, independent of the library's optimiser)
    wg = np.linspace(0.3, 2.0, 200001)
    assert report['peak_period'] == pytest.approx(2 * math.pi / wg[np.argmax(ochi(wg, 0.54))],
                                                  rel=1e-5)


def test_save_layout_matches_sample(capsys, tmp_path):
    path = tmp_path / 'grid.npy'
    sets = [*SETS, '--set', 'ocean.sea_level=1.5', '--set', 'ocean.wind_direction=0.7']
    assert cli.main(['ocean', *sets, '--time', '2.0', '--save', str(path)]) == 0
    grid = np.load(path)
    assert grid.shape == (64, 64) and grid.dtype == np.float64
    ocean = OceanSurface(Config({'ocean.grid_size': 64, 'ocean.sea_level': 1.5,
                                 'ocean.wind_direction': 0.7}))
    cell = ocean.cell_size
    i, j = np.array([0, 3, 10, 40, 63]), np.array([5, 0, 33, 7, 62])
    np.testing.assert_allclose(grid[i, j], ocean.sample(j * cell, i * cell, 2.0), atol=1e-12)
    # and not transposed
    assert np.max(np.abs(grid[j, i] - ocean.sample(j * cell, i * cell, 2.0))) > 1e-3
    assert 'saved' in capsys.readouterr().out


def test_flat_sea(capsys):
    report = run_json(capsys, '--set', 'ocean.spectrum=flat', '--omega', '1.0')
    assert report['hs_spectral'] == report['hs_grid'] == report['hs_measured'] == 0.0
    assert report['spectral_density'] == [0.0]
    assert report['peak_period'] is None


def test_human_summary(capsys):
    assert cli.main(['ocean', *SETS]) == 0
    out = capsys.readouterr().out
    assert 'Hs spectral 0.5400 m' in out and 'peak period' in out


@pytest.mark.parametrize('argv, word', [
    (['--omega', '1,x'], '--omega'),
    (['--omega', '-1'], '--omega'),
    (['--time', 'inf'], '--time'),
    (['--set', 'ocean.patch_size=100'], "'ocean.patch_size'"),
    (['--set', 'ocean.grid_size=100'], "'ocean.grid_size'"),
    (['--set', 'ocean.choppiness=5'], "'ocean.choppiness'"),
    (['--save', '/nonexistent-dir/eta.npy'], '--save'),
])
def test_bad_values_one_sentence(capsys, argv, word):
    assert cli.main(['ocean', *SETS, *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and err.count('\n') == 0 and 'Traceback' not in err


def test_console_script_exit_status():
    exe = pathlib.Path(sys.executable).with_name('ship-sim')
    command = [str(exe)] if exe.exists() else [sys.executable, '-m', 'ship_sim.cli']
    ok = subprocess.run([*command, 'ocean', '--json', *SETS], cwd=ROOT, capture_output=True,
                        text=True)
    assert ok.returncode == 0 and json.loads(ok.stdout)['grid_size'] == 64
    bad = subprocess.run([*command, 'ocean', '--time', 'soon'], cwd=ROOT, capture_output=True,
                         text=True)
    assert bad.returncode == 2 and '--time' in bad.stderr
