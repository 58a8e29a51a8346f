"""The params-file resolution both launch files use (runs without launch/launch_ros)."""
import os
import pathlib
import py_compile

from ship_sim.config import Config
from ship_sim.ros.launch_support import config_dir, params_files

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_bare_names_resolve_into_the_package_config_dir():
    files = params_files('cargo.yaml, sea_storm.yaml')
    assert [os.path.basename(f) for f in files] == ['cargo.yaml', 'sea_storm.yaml']
    assert all(os.path.isfile(f) for f in files)
    assert os.path.samefile(config_dir(), ROOT / 'config')
    assert Config.load(files)['ocean.spectrum'] == 'tma'


def test_existing_and_absolute_paths_are_kept(tmp_path):
    mine = tmp_path / 'mine.yaml'
    mine.write_text('/**:\n  ros__parameters: {density: 900.0}\n')
    assert params_files(f'{mine} torus.yaml')[0] == str(mine)
    assert params_files('') == []


def test_launch_files_compile():
    for path in (ROOT / 'launch').glob('*.launch.py'):
        py_compile.compile(str(path), doraise=True)
