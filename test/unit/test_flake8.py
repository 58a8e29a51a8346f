"""Code style: flake8 with the ament_flake8 settings (setup.cfg [flake8])."""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_flake8_clean():
    paths = [p for p in ('ship_sim', 'test', 'setup.py', 'launch', 'tools') if (ROOT / p).exists()]
    result = subprocess.run(
        [sys.executable, '-m', 'flake8', *paths],
        cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
